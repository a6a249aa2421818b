//! What accuracy costs in time (the accuracy/cost studies): four studies on the seed's REV, each a table
//! and an SVG plot in the report with the wall time of every run, and the choice of the figure-7
//! defaults from them (strength within [`CRITERION`] of the converged value at the least cost):
//! - wall speed: from the seed's 1e-4 m/s up to speeds where the strength departs, with
//!   the inertial number of each (on a small REV, since a run costs 1 / v);
//! - time step: fractions of the critical step pi sqrt(m*/K); strength, and the energy
//!   error of a conservative free REV ([`crate::studies::EnergySpec`]);
//! - bridge law: toroidal (seed), exact Young-Laplace, its table, Willett numeric on the same
//!   REV ([`crate::law_study`]);
//! - REV size: several packings per size, mean and scatter of the strength.
//!
//! [`rev_sections`] runs figure 7 and the studies in one pool of workers, so that both
//! cores stay busy to the end.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};

use crate::fig7::{figure7_section, Fig7Config, DEFAULT_DT, DEFAULT_VELOCITY, NU_REF, SEEDS};
use crate::fig7_budget::StudyStrengths;
use crate::plot::{line_plot, Curve, PlotSpec};
use crate::report::{Check, Report};
use crate::studies::{
    cheapest_within, default_workers, describe, mean_std, run_jobs, EnergyOutcome, EnergySpec, Job, Law,
    Outcome, RevOutcome, RevSpec,
};
use crate::table::{significant, Table};

/// The accuracy asked of the defaults: strength within 2 % of the converged value.
pub const CRITERION: f64 = 0.02;

/// Settings of the four studies.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyConfig {
    /// Saturation of every study but the law study's extra points.
    pub saturation: f64,
    /// Packing seed of the single-packing studies.
    pub seed: u64,
    /// Particles of the speed study's REV.
    pub speed_particles: usize,
    /// Speeds of the speed study [m/s] (the slowest is the converged reference).
    pub speeds: Vec<f64>,
    /// End of the speed study's pulls, displacement over R: past the peak (which the
    /// figure-7 curves reach by 0.1 R), short of the softening figure 7 needs, since a run
    /// costs 1 / v.
    pub speed_max_displacement_ratio: f64,
    /// Time steps of the time-step study's tensile runs, as multiples of [`DEFAULT_DT`]
    /// (the smallest is the reference).
    pub dt_factors: Vec<f64>,
    /// Time steps of the energy-balance runs, as multiples of [`DEFAULT_DT`].
    pub energy_dt_factors: Vec<f64>,
    /// Particles of the time-step and law studies (relative effects on one packing; the
    /// size study says what the size itself moves).
    pub particles: usize,
    /// Particles of the energy-balance runs.
    pub energy_particles: usize,
    /// Duration of each energy-balance run, in critical steps.
    pub energy_critical_steps: f64,
    /// Saturations of the law study.
    pub law_saturations: Vec<f64>,
    /// REV sizes and packings per size.
    pub sizes: Vec<(usize, usize)>,
}

impl StudyConfig {
    /// The studies of `cargo xtask validate` (sized for 15 minutes on 2 cores).
    pub fn quick() -> Self {
        StudyConfig {
            saturation: 4.0 * NU_REF,
            seed: SEEDS[0],
            speed_particles: 100,
            speed_max_displacement_ratio: 0.15,
            speeds: vec![1e-4, 1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0],
            dt_factors: vec![0.25, 0.5, 1.0, 2.0],
            energy_dt_factors: vec![0.25, 0.5, 1.0, 2.0, 4.0, 8.0],
            particles: 1000,
            energy_particles: 500,
            energy_critical_steps: 100.0,
            law_saturations: vec![NU_REF, 4.0 * NU_REF, 20.0 * NU_REF],
            sizes: vec![(1000, 3), (2500, 3), (5000, 3)],
        }
    }

    /// The `--full` studies: the speed study on the default REV size, more packings, and
    /// the 10 000- and 20 000-particle size points.
    pub fn full() -> Self {
        StudyConfig {
            speed_particles: 1000,
            dt_factors: vec![0.125, 0.25, 0.5, 1.0, 2.0, 4.0],
            sizes: vec![(1000, 5), (2500, 5), (5000, 4), (10_000, 3), (20_000, 2)],
            ..Self::quick()
        }
    }

    fn spec(
        &self,
        particles: usize,
        seed: u64,
        saturation: f64,
        velocity: f64,
        dt: f64,
        law: Law,
    ) -> RevSpec {
        RevSpec {
            particles,
            seed,
            saturation,
            velocity,
            dt,
            law,
            max_displacement_ratio: crate::fig7::MAX_DISPLACEMENT_RATIO,
            stop_below_fraction: Some(crate::fig7::STOP_BELOW_FRACTION),
            rest: crate::studies::Rest::FixedLayers,
        }
    }

    /// Speed-study jobs, one per speed.
    pub fn speed_jobs(&self) -> Vec<Job> {
        self.speeds
            .iter()
            .map(|&v| {
                Job::Rev(RevSpec {
                    max_displacement_ratio: self.speed_max_displacement_ratio,
                    stop_below_fraction: None,
                    ..self.spec(
                        self.speed_particles,
                        self.seed,
                        self.saturation,
                        v,
                        DEFAULT_DT,
                        Law::Toroidal,
                    )
                })
            })
            .collect()
    }

    /// Time-step jobs: the tensile runs, then the energy-balance runs.
    pub fn dt_jobs(&self) -> Vec<Job> {
        let mut jobs: Vec<Job> = self
            .dt_factors
            .iter()
            .map(|&f| {
                Job::Rev(self.spec(
                    self.particles,
                    self.seed,
                    self.saturation,
                    DEFAULT_VELOCITY,
                    f * DEFAULT_DT,
                    Law::Toroidal,
                ))
            })
            .collect();
        let critical = crate::studies::critical_step();
        jobs.extend(self.energy_dt_factors.iter().map(|&f| {
            Job::Energy(EnergySpec {
                particles: self.energy_particles,
                seed: self.seed,
                saturation: self.saturation,
                dt: f * DEFAULT_DT,
                duration: self.energy_critical_steps * critical,
            })
        }));
        jobs
    }

    /// Law-study jobs, law-major.
    pub fn law_jobs(&self) -> Vec<Job> {
        let mut jobs = Vec::new();
        for law in Law::ALL {
            for &nu in &self.law_saturations {
                jobs.push(Job::Rev(self.spec(
                    self.particles,
                    self.seed,
                    nu,
                    DEFAULT_VELOCITY,
                    DEFAULT_DT,
                    law,
                )));
            }
        }
        jobs
    }

    /// Size-study jobs, size-major, seeds [`SEEDS`] in order (then further seeds).
    pub fn size_jobs(&self) -> Vec<Job> {
        let mut jobs = Vec::new();
        for &(n, seeds) in &self.sizes {
            for s in 0..seeds {
                let seed = SEEDS.get(s).copied().unwrap_or(SEEDS[0] + s as u64);
                jobs.push(Job::Rev(self.spec(
                    n,
                    seed,
                    self.saturation,
                    DEFAULT_VELOCITY,
                    DEFAULT_DT,
                    Law::Toroidal,
                )));
            }
        }
        jobs
    }

    /// Every job: speed, time step, law, size (in that order; [`studies_section`] splits
    /// the outcomes the same way).
    pub fn jobs(&self) -> Vec<Job> {
        let mut j = self.speed_jobs();
        j.extend(self.dt_jobs());
        j.extend(self.law_jobs());
        j.extend(self.size_jobs());
        j
    }
}

/// A relative change as a signed percentage, two decimals.
pub(crate) fn pct(x: f64) -> String {
    format!("{:+.2} %", 100.0 * x)
}

/// The four studies from the outcomes of [`StudyConfig::jobs`] (same order): CSV and SVG
/// under `out/studies/`, the checks of the defaults, and the section with the
/// justification of the defaults.
pub fn studies_section(
    out: &Path,
    report: &mut Report,
    (cfg, fig7): (&StudyConfig, &Fig7Config),
    outcomes: &[Outcome],
) -> Result<()> {
    let dir = out.join("studies");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let crate::fig7_budget::StudyOutcomes {
        speed,
        dt: dt_runs,
        energy,
        law: laws,
        size: sizes,
    } = cfg.split(outcomes)?;
    let mut checks = Vec::new();
    let mut md = String::new();

    // Wall speed.
    let slowest = speed
        .iter()
        .min_by(|a, b| a.spec.velocity.total_cmp(&b.spec.velocity))
        .context("a speed")?;
    let s0 = slowest.strength();
    let mut t = Table::new(&[
        "velocity_m_s",
        "peak_stress_pa",
        "departure",
        "inertial_number",
        "peak_displacement_ratio",
        "steps",
        "wall_time_s",
    ]);
    md.push_str(&format!(
        "### Wall speed\n\n{} particles (packing {}, box height {:.1} R), nu = {:.2} %, dt = {:e} s, toroidal; \
         the converged value is the slowest speed's, {} m/s (the seed's). Departure = strength / \
         strength at {} m/s - 1. Pulls end at {} R (past every peak, see the check). The small REV has a shorter box than figure 7's, so at one speed its \
         strain rate and inertial number are higher: its departures bound those of the figure-7 REV.\n\n\
         | speed [m/s] | strength [Pa] | departure | inertial number | peak at d/R | steps | wall time [s] |\n\
         |---|---|---|---|---|---|---|\n",
        cfg.speed_particles,
        cfg.seed,
        slowest.height / crate::studies::radius(),
        100.0 * cfg.saturation,
        DEFAULT_DT,
        slowest.spec.velocity,
        slowest.spec.velocity,
        cfg.speed_max_displacement_ratio
    ));
    for r in &speed {
        let dep = r.strength() / s0 - 1.0;
        t.push(vec![
            r.spec.velocity,
            r.strength(),
            dep,
            r.inertial_number(),
            r.curve.peak_sample().displacement_ratio,
            r.steps as f64,
            r.wall_time_s,
        ]);
        md.push_str(&format!(
            "| {} | {} | {} | {:.1e} | {:.3} | {} | {:.1} |\n",
            r.spec.velocity,
            significant(r.strength(), 4),
            pct(dep),
            r.inertial_number(),
            r.curve.peak_sample().displacement_ratio,
            r.steps,
            r.wall_time_s
        ));
    }
    t.write_csv(&dir.join("speed.csv"))?;
    line_plot(
        &dir.join("speed.svg"),
        &PlotSpec {
            title: "Wall speed: strength departure from the slowest speed",
            x_label: "top-layer speed [m/s]",
            y_label: "strength / strength(slowest) - 1 [%]",
            x_log: true,
            y_log: false,
        },
        &[
            Curve {
                label: format!("{} particles", cfg.speed_particles),
                points: speed
                    .iter()
                    .map(|r| (r.spec.velocity, 100.0 * (r.strength() / s0 - 1.0)))
                    .collect(),
                dashed: false,
                colour: 0,
            },
            Curve {
                label: "+2 %".into(),
                points: vec![(cfg.speeds[0], 2.0), (*cfg.speeds.last().unwrap_or(&1.0), 2.0)],
                dashed: true,
                colour: 3,
            },
            Curve {
                label: "-2 %".into(),
                points: vec![(cfg.speeds[0], -2.0), (*cfg.speeds.last().unwrap_or(&1.0), -2.0)],
                dashed: true,
                colour: 3,
            },
        ],
    )?;
    md.push_str("\n![speed](studies/speed.svg)\n\n");
    let mut sorted: Vec<&&RevOutcome> = speed.iter().collect();
    sorted.sort_by(|a, b| a.spec.velocity.total_cmp(&b.spec.velocity));
    checks.push(Check::new(
        format!(
            "studies: every speed-study peak lies inside its pull (ends at {} R)",
            cfg.speed_max_displacement_ratio
        ),
        speed.iter().all(|r| r.curve.peak + 1 < r.curve.samples.len()),
        speed
            .iter()
            .map(|r| format!("{:.3}", r.curve.peak_sample().displacement_ratio))
            .collect::<Vec<_>>()
            .join(", ")
            + " R",
    ));
    let default_speed = speed.iter().find(|r| r.spec.velocity == DEFAULT_VELOCITY);
    if let Some(d) = default_speed {
        let dep = d.strength() / s0 - 1.0;
        checks.push(Check::new(
            format!(
                "studies: default speed {DEFAULT_VELOCITY} m/s within 2 % of the seed's {} m/s ({} particles)",
                slowest.spec.velocity, cfg.speed_particles
            ),
            dep.abs() <= CRITERION,
            format!("{} (inertial number {:.1e})", pct(dep), d.inertial_number()),
        ));
    }

    // Time step.
    let finest = dt_runs
        .iter()
        .min_by(|a, b| a.spec.dt.total_cmp(&b.spec.dt))
        .context("a time step")?;
    let sf = finest.strength();
    let mut t = Table::new(&[
        "dt_s",
        "dt_over_critical",
        "peak_stress_pa",
        "departure",
        "equilibrated",
        "equilibration_time_s",
        "energy_error_max",
        "energy_error_final",
        "steps",
        "wall_time_s",
        "energy_wall_time_s",
    ]);
    md.push_str(&format!(
        "### Time step\n\n{} particles (packing {}), nu = {:.2} %, {} m/s, toroidal; critical step \
         pi sqrt(m*/K_n) = {:.3e} s; reference = the smallest step. Energy error: a free REV of {} \
         particles at the same saturation with the dashpots, the friction and the quench off (nothing \
         dissipates), run for {} critical steps after the liquid is spread: max over the run of \
         |E_0 + W_capillary - KE - E_elastic| / W_capillary, W summed trapezoidally per step. \
         `equilibrated`: KE < 1e-6 N_b F R was reached within the time limit (1e-4 s).\n\n\
         | dt [s] | dt / critical | strength [Pa] | departure | equilibrated | energy error | steps | wall time [s] | energy run wall time [s] |\n\
         |---|---|---|---|---|---|---|---|---|\n",
        cfg.particles,
        cfg.seed,
        100.0 * cfg.saturation,
        DEFAULT_VELOCITY,
        finest.critical_dt,
        cfg.energy_particles,
        cfg.energy_critical_steps
    ));
    let mut dep_curve = Vec::new();
    let mut energy_curve = Vec::new();
    let mut dts: Vec<f64> = dt_runs.iter().map(|r| r.spec.dt).collect();
    dts.extend(energy.iter().map(|e| e.spec.dt));
    dts.sort_by(f64::total_cmp);
    dts.dedup();
    let critical = finest.critical_dt;
    for dt in dts {
        let r = dt_runs.iter().find(|r| r.spec.dt == dt);
        let e = energy.iter().find(|e| e.spec.dt == dt);
        let frac = dt / critical;
        let dep = r.map(|r| r.strength() / sf - 1.0);
        let nan = f64::NAN;
        t.push(vec![
            dt,
            frac,
            r.map_or(nan, |r| r.strength()),
            dep.unwrap_or(nan),
            r.map_or(nan, |r| f64::from(u8::from(r.equilibrium.converged))),
            r.map_or(nan, |r| r.equilibrium.time),
            e.map_or(nan, |e| e.max_relative_error),
            e.map_or(nan, |e| e.final_relative_error),
            r.map_or(nan, |r| r.steps as f64),
            r.map_or(nan, |r| r.wall_time_s),
            e.map_or(nan, |e| e.wall_time_s),
        ]);
        md.push_str(&format!(
            "| {:e} | {:.4} | {} | {} | {} | {} | {} | {} | {} |\n",
            dt,
            frac,
            r.map_or("-".into(), |r| significant(r.strength(), 4)),
            dep.map_or("-".into(), pct),
            r.map_or("-", |r| if r.equilibrium.converged { "yes" } else { "no" }),
            e.map_or("-".into(), |e| format!("{:.2e}", e.max_relative_error)),
            r.map_or("-".into(), |r| r.steps.to_string()),
            r.map_or("-".into(), |r| format!("{:.1}", r.wall_time_s)),
            e.map_or("-".into(), |e| format!("{:.1}", e.wall_time_s)),
        ));
        // The reference itself (departure 0) has no place on a log axis.
        if let Some(d) = dep.filter(|d| *d != 0.0) {
            dep_curve.push((frac, 100.0 * d.abs()));
        }
        if let Some(e) = e {
            energy_curve.push((frac, 100.0 * e.max_relative_error.max(1e-9)));
        }
    }
    // First-order extrapolation to dt -> 0 from the two finest steps (the strength moves
    // about in proportion to dt in this study: the dashpot and friction forces depend on
    // the half-step velocity, which makes the scheme first order in them).
    let mut by_dt: Vec<&&RevOutcome> = dt_runs.iter().collect();
    by_dt.sort_by(|a, b| a.spec.dt.total_cmp(&b.spec.dt));
    let extrapolated = if by_dt.len() >= 2 {
        let (a, b) = (by_dt[0], by_dt[1]);
        let ratio = b.spec.dt / a.spec.dt;
        Some(a.strength() + (a.strength() - b.strength()) / (ratio - 1.0))
    } else {
        None
    };
    if let Some(x) = extrapolated {
        md.push_str(&format!(
            "\nFirst-order extrapolation to dt -> 0 from the two finest steps: {} Pa; the default \
             step's strength departs from it by {}.\n",
            significant(x, 4),
            dt_runs
                .iter()
                .find(|r| r.spec.dt == DEFAULT_DT)
                .map_or("(not run)".into(), |r| pct(r.strength() / x - 1.0))
        ));
    }
    t.write_csv(&dir.join("timestep.csv"))?;
    line_plot(
        &dir.join("timestep.svg"),
        &PlotSpec {
            title: "Time step: strength departure and energy error",
            x_label: "dt / critical step",
            y_label: "[%] (log)",
            x_log: true,
            y_log: true,
        },
        &[
            Curve {
                label: "|strength departure from the finest step|".into(),
                points: dep_curve,
                dashed: false,
                colour: 0,
            },
            Curve {
                label: "energy error, free conservative REV".into(),
                points: energy_curve,
                dashed: false,
                colour: 1,
            },
        ],
    )?;
    md.push_str("\n![time step](studies/timestep.svg)\n\n");
    if let Some(d) = dt_runs.iter().find(|r| r.spec.dt == DEFAULT_DT) {
        let dep = d.strength() / sf - 1.0;
        checks.push(Check::new(
            format!(
                "studies: default dt {DEFAULT_DT:e} s within 2 % of dt = {:e} s",
                finest.spec.dt
            ),
            dep.abs() <= CRITERION,
            pct(dep),
        ));
    }
    // Velocity Verlet is second order: halving dt divides the energy error by about 4.
    let mut sorted_e: Vec<&&EnergyOutcome> = energy.iter().collect();
    sorted_e.sort_by(|a, b| a.spec.dt.total_cmp(&b.spec.dt));
    if sorted_e.len() >= 2 {
        let (a, b) = (sorted_e[sorted_e.len() - 2], sorted_e[sorted_e.len() - 1]);
        checks.push(Check::new(
            "studies: energy error grows with the time step (velocity Verlet, second order)",
            sorted_e
                .windows(2)
                .all(|w| w[1].max_relative_error > w[0].max_relative_error),
            sorted_e
                .iter()
                .map(|e| format!("{:.1e}", e.max_relative_error))
                .collect::<Vec<_>>()
                .join(" < ")
                + &format!(
                    " (last ratio {:.1} for dt x {:.0})",
                    b.max_relative_error / a.max_relative_error,
                    b.spec.dt / a.spec.dt
                ),
        ));
    }

    crate::law_study::law_section(cfg, &laws, &dir, &mut md, &mut checks)?;

    // REV size.
    let mut t = Table::new(&[
        "particles",
        "packings",
        "mean_peak_stress_pa",
        "std_pa",
        "standard_error_pa",
        "min_pa",
        "max_pa",
        "mean_wall_time_s",
    ]);
    md.push_str(&format!(
        "### REV size\n\nnu = {:.2} %, {} m/s, dt = {:e} s, toroidal; packings with seeds {:?}... \
         (the first ones are figure 7's). std: sample standard deviation between packings; \
         standard error = std / sqrt(packings).\n\n\
         | particles | packings | mean strength [Pa] | std | standard error | min-max [Pa] | vs largest size | mean wall time per run [s] |\n\
         |---|---|---|---|---|---|---|---|\n",
        100.0 * cfg.saturation,
        DEFAULT_VELOCITY,
        DEFAULT_DT,
        &SEEDS[..3]
    ));
    let mut k = 0;
    let mut size_rows = Vec::new();
    for &(n, seeds) in &cfg.sizes {
        let group = &sizes[k..k + seeds];
        k += seeds;
        let s: Vec<f64> = group.iter().map(|r| r.strength()).collect();
        let (mean, std) = mean_std(&s);
        let wall = group.iter().map(|r| r.wall_time_s).sum::<f64>() / seeds as f64;
        size_rows.push((n, seeds, mean, std, s, wall));
    }
    let largest = size_rows.last().context("a size")?.clone();
    for (n, seeds, mean, std, s, wall) in &size_rows {
        let se = std / (*seeds as f64).sqrt();
        let lo = s.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        t.push(vec![*n as f64, *seeds as f64, *mean, *std, se, lo, hi, *wall]);
        md.push_str(&format!(
            "| {n} | {seeds} | {} | {} ({:.1} %) | {} | {}-{} | {} | {:.1} |\n",
            significant(*mean, 4),
            significant(*std, 3),
            100.0 * std / mean,
            significant(se, 3),
            significant(lo, 4),
            significant(hi, 4),
            pct(mean / largest.2 - 1.0),
            wall
        ));
    }
    t.write_csv(&dir.join("size.csv"))?;
    let pts = |f: &dyn Fn(f64, f64) -> f64| {
        size_rows
            .iter()
            .map(|r| (r.0 as f64, f(r.2, r.3) / 1e3))
            .collect::<Vec<_>>()
    };
    let mut size_curves = vec![
        Curve {
            label: "mean".into(),
            points: pts(&|m, _| m),
            dashed: false,
            colour: 0,
        },
        Curve {
            label: "mean +- std".into(),
            points: pts(&|m, s| m + s),
            dashed: true,
            colour: 0,
        },
        Curve {
            label: "mean +- std ".into(),
            points: pts(&|m, s| m - s),
            dashed: true,
            colour: 0,
        },
    ];
    let most = size_rows.iter().map(|r| r.4.len()).max().unwrap_or(0);
    for k in 0..most {
        size_curves.push(Curve {
            label: format!("packing {}", k + 1),
            points: size_rows
                .iter()
                .filter_map(|r| r.4.get(k).map(|s| (r.0 as f64, s / 1e3)))
                .collect(),
            dashed: true,
            colour: 1 + k,
        });
    }
    line_plot(
        &dir.join("size.svg"),
        &PlotSpec {
            title: "REV size: strength over packings",
            x_label: "particles",
            y_label: "strength [kPa]",
            x_log: true,
            y_log: false,
        },
        &size_curves,
    )?;
    md.push_str("\n![size](studies/size.svg)\n\n");

    // Defaults.
    let speed_choice = cheapest_within(
        &speed
            .iter()
            .map(|r| (r.wall_time_s, r.strength()))
            .collect::<Vec<_>>(),
        s0,
        CRITERION,
    )
    .map(|k| speed[k]);
    let dt_choice = cheapest_within(
        &dt_runs
            .iter()
            .filter(|r| r.equilibrium.converged)
            .map(|r| (r.wall_time_s, r.strength()))
            .collect::<Vec<_>>(),
        sf,
        CRITERION,
    )
    .and_then(|k| dt_runs.iter().filter(|r| r.equilibrium.converged).nth(k));
    let size_choice = cheapest_within(
        &size_rows.iter().map(|r| (r.5, r.2)).collect::<Vec<_>>(),
        largest.2,
        CRITERION,
    )
    .map(|k| &size_rows[k]);
    let default_size = size_rows.iter().find(|r| r.0 == fig7.particles); // figure 7's size
    let default_dt_run = dt_runs.iter().find(|r| r.spec.dt == DEFAULT_DT);
    md.push_str("### The defaults of `cargo xtask validate` and why\n\n");
    md.push_str(&format!(
        "Criterion: strength within {:.0} % of the converged value at the least cost; the cost of a \
         run is its wall time (one thread).\n\n",
        100.0 * CRITERION
    ));
    let speed_deps: Vec<f64> = sorted.iter().map(|r| r.strength() / s0 - 1.0).collect();
    let below_default: Vec<f64> = sorted
        .iter()
        .zip(&speed_deps)
        .filter(|(r, _)| r.spec.velocity <= DEFAULT_VELOCITY)
        .map(|(_, d)| d.abs())
        .collect();
    md.push_str(&format!(
        "- **Speed {DEFAULT_VELOCITY} m/s.** On the {}-particle REV the cheapest speed within 2 % of the \
         seed's {} m/s is {} m/s; at or below the default the departures stay within {:.1} % (they are not \
         monotone: a REV of {} particles has only a few hundred bridges, and the order in which they \
         break changes with the speed), and above it they grow ({} at {} m/s). The default departs by {} \
         at inertial number {}; figure 7's taller REV has a lower strain rate at the same speed, and its \
         own check at half the speed is in the figure-7 section. A run's pull costs 1 / v: at the seed's \
         speed it is {:.0} times dearer.\n",
        cfg.speed_particles,
        slowest.spec.velocity,
        speed_choice.map_or("none".into(), |r| r.spec.velocity.to_string()),
        100.0 * below_default.iter().copied().fold(0.0, f64::max),
        cfg.speed_particles,
        sorted
            .iter()
            .find(|r| r.spec.velocity > DEFAULT_VELOCITY)
            .map_or("-".into(), |r| pct(r.strength() / s0 - 1.0)),
        sorted
            .iter()
            .find(|r| r.spec.velocity > DEFAULT_VELOCITY)
            .map_or("-".into(), |r| r.spec.velocity.to_string()),
        default_speed.map_or("(not run)".into(), |r| pct(r.strength() / s0 - 1.0)),
        default_speed.map_or("-".into(), |r| format!("{:.1e}", r.inertial_number())),
        DEFAULT_VELOCITY / slowest.spec.velocity
    ));
    md.push_str(&format!(
        "- **Time step {DEFAULT_DT:e} s ({:.3} of critical).** Its strength departs by {} from dt = {:e} s \
         and by {} from the first-order extrapolation to dt -> 0; the cheapest equilibrating step within 2 % \
         of the finest is {} s. Twice the default does not equilibrate within the time limit (the REV does \
         not come to rest, as the engine's protocol tests note), so it is not a candidate however cheap. \
         The energy error of the conservative REV grows about as dt^2 ({:.1e} at the default).\n",
        DEFAULT_DT / finest.critical_dt,
        default_dt_run.map_or("(not run)".into(), |r| pct(r.strength() / sf - 1.0)),
        finest.spec.dt,
        match (default_dt_run, extrapolated) {
            (Some(r), Some(x)) => pct(r.strength() / x - 1.0),
            _ => "-".into(),
        },
        dt_choice.map_or("none".into(), |r| format!("{:e}", r.spec.dt)),
        energy
            .iter()
            .find(|e| e.spec.dt == DEFAULT_DT)
            .map_or(f64::NAN, |e| e.max_relative_error),
    ));
    md.push_str(&crate::law_study::law_choice(cfg, &laws));
    if let Some(d) = default_size {
        let (n7, k7) = (fig7.particles, fig7.seeds.len());
        let se_d = d.3 / (d.1 as f64).sqrt();
        let se_l = largest.3 / (largest.1 as f64).sqrt();
        let smaller: Vec<String> = size_rows
            .iter()
            .filter(|r| r.0 < d.0)
            .map(|r| format!("{} at {}", pct(r.2 / largest.2 - 1.0), r.0))
            .collect();
        md.push_str(&format!(
            "- **Size {n7} particles (figure 7's), {k7} packings per saturation.** The cheapest size whose mean \
             strength is within 2 % of the mean at {} particles is {}. Its mean differs by {} \
             (standard errors {:.1} % and {:.1} % of the two means){}. One packing scatters by {:.1} % (std) \
             at {} particles and {:.1} % at {}, so one packing per saturation does not resolve the smaller \
             gains of figure 7; {k7} packings per saturation is what the budget holds. A {}-particle run costs \
             {:.1} times a {}-particle one.\n",
            largest.0,
            size_choice.map_or("none".into(), |r| format!("{} particles", r.0)),
            pct(d.2 / largest.2 - 1.0),
            100.0 * se_d / d.2,
            100.0 * se_l / largest.2,
            if smaller.is_empty() {
                String::new()
            } else {
                format!("; smaller REVs are stronger ({})", smaller.join(", "))
            },
            100.0 * d.3 / d.2,
            d.0,
            100.0 * largest.3 / largest.2,
            largest.0,
            largest.0,
            largest.5 / d.5,
            d.0
        ));
        let speed_term = default_speed
            .filter(|_| fig7.velocity == DEFAULT_VELOCITY)
            .map(|r| r.strength() / s0 - 1.0);
        let combined = speed_term.unwrap_or(0.0)
            + default_dt_run.map_or(0.0, |r| r.strength() / extrapolated.unwrap_or(sf) - 1.0)
            + (d.2 / largest.2 - 1.0);
        md.push_str(&format!(
            "- **Together.** Each setting is within 2 % on its own. If the departures simply added \
             (speed {}, time step {} from the extrapolation, size {}), the default figure-7 strength \
             would lie {} from the converged value; the size and seed terms are themselves uncertain by their \
             standard errors (about 1-2 %). Halving the step (next row of the time-step table) shrinks the time-step term but \
             doubles the cost of every run, which the 15-minute budget does not hold.\n",
            speed_term.map_or(format!("at figure 7's {} m/s: its own check, not added", fig7.velocity), pct),
            default_dt_run.zip(extrapolated).map_or("-".into(), |(r, x)| pct(r.strength() / x - 1.0)),
            pct(d.2 / largest.2 - 1.0),
            pct(combined)
        ));
    }
    if let (Some(d), Some(c)) = (default_size, size_choice) {
        checks.push(Check::new(
            format!(
                "studies: figure 7's size {} is at least the cheapest size within 2 % of {} particles",
                fig7.particles, largest.0
            ),
            d.0 >= c.0,
            format!(
                "cheapest within 2 %: {} particles; its mean {}",
                c.0,
                pct(d.2 / largest.2 - 1.0)
            ),
        ));
    }
    report.checks(checks);
    report.section(
        "What accuracy costs: wall speed, time step, bridge law, REV size",
        &md,
    );
    Ok(())
}

/// Figure 7 and the four studies, all runs in one pool of [`default_workers`] threads:
/// validate's figure 7 (or `--quick`'s) and studies, or with `full` the paper-speed
/// campaign ([`Fig7Config::full`], [`StudyConfig::full`]), with the figure-7 overrides of
/// `options`; without the `studies` section in `--only`, figure 7 alone.
pub fn rev_sections(out: &Path, report: &mut Report, options: &crate::ValidateOptions) -> Result<()> {
    let full = options.full;
    let fig7_only = !options.runs("studies");
    let fig7 = Fig7Config::for_validate(options)?;
    let studies = StudyConfig::for_validate(full, fig7.particles)?;
    let f_jobs = fig7.jobs();
    let mut jobs = f_jobs.clone();
    if !fig7_only {
        jobs.extend(studies.jobs());
    }
    let workers = default_workers();
    let mut unique: Vec<&Job> = Vec::new();
    for j in &jobs {
        if !unique.contains(&j) {
            unique.push(j);
        }
    }
    let cost: f64 = unique.iter().map(|j| j.estimated_cost()).sum();
    let longest = unique.iter().map(|j| j.estimated_cost()).fold(0.0, f64::max);
    // Per run on 2 workers, quiet: 4.47e6 (2026-12-18); the cost section reports the rate measured.
    let rate = 4e6;
    eprintln!(
        "[validate] figure 7{}: {} runs, about {:.2e} particle-steps: ~{:.0} min on {workers} workers \
         at {rate:.1e} particle-steps/s each (longest run ~{:.0} min)",
        if fig7_only { "" } else { " and the four studies" },
        unique.len(),
        cost,
        (cost / workers as f64).max(longest) / rate / 60.0,
        longest / rate / 60.0
    );
    if full {
        for j in unique.iter().filter(|j| j.estimated_cost() / rate > 3600.0) {
            eprintln!(
                "  long run (~{:.1} h): {}",
                j.estimated_cost() / rate / 3600.0,
                describe(j)
            );
        }
    }
    let t0 = Instant::now();
    let outcomes = run_jobs(&jobs, workers, true)?;
    let wall = t0.elapsed().as_secs_f64();
    // Cost actually spent, once per distinct job: run time, particle-steps, and the
    // estimate those jobs had, to calibrate the estimate of the other campaign.
    let (mut cpu, mut spent, mut estimated) = (0.0, 0.0, 0.0);
    let mut seen: Vec<&Job> = Vec::new();
    for (j, o) in jobs.iter().zip(&outcomes) {
        if !seen.contains(&j) {
            seen.push(j);
            cpu += o.wall_time_s();
            estimated += j.estimated_cost();
            spent += match o {
                Outcome::Rev(r) => r.spec.particles as f64 * r.steps as f64,
                Outcome::Energy(e) => e.spec.particles as f64 * (e.spec.duration / e.spec.dt).round(),
            };
        }
    }
    let measured_rate = spent / cpu;
    let calibration = spent / estimated;
    let other = if full {
        Fig7Config::quick()
    } else {
        Fig7Config::full()
    };
    let other_studies = if full {
        StudyConfig::quick()
    } else {
        StudyConfig::full()
    };
    let mut other_jobs = other.jobs();
    other_jobs.extend(other_studies.jobs());
    let mut other_unique: Vec<&Job> = Vec::new();
    for j in &other_jobs {
        if !other_unique.contains(&j) {
            other_unique.push(j);
        }
    }
    let other_cost: f64 = other_unique.iter().map(|j| j.estimated_cost()).sum::<f64>() * calibration;
    let other_longest = other_unique
        .iter()
        .map(|j| j.estimated_cost())
        .fold(0.0, f64::max)
        * calibration;
    let other_hours = (other_cost / workers as f64).max(other_longest) / measured_rate / 3600.0;
    // The studies' strengths, for figure 7's error budget.
    let strengths = if fig7_only {
        None
    } else {
        Some(StudyStrengths::from_outcomes(
            &studies.split(&outcomes[f_jobs.len()..])?,
        ))
    };
    figure7_section(out, report, &fig7, &outcomes[..f_jobs.len()], strengths.as_ref())?;
    crate::failure_plane::sections(&out.join("fig7"), report, &fig7, &outcomes[..f_jobs.len()])?;
    if !fig7_only {
        studies_section(out, report, (&studies, &fig7), &outcomes[f_jobs.len()..])?;
    }
    report.section(
        "Cost of the REV runs",
        &format!(
            "{} distinct runs (figure 7{}; a run shared between studies is run once) in {:.0} s on \
             {workers} workers, {:.0} s of runs in all ({:.2} runs at a time on average), {:.2e} \
             particle-steps: {:.2e} particle-steps per second per run (load average {} at the end). \
             At that rate the {} campaign ({} runs, about {:.1e} particle-steps, the estimate scaled by \
             this campaign's spent / estimated = {:.2}) would take about {:.1} h on {workers} workers \
             (its longest run {:.1} h).\n",
            unique.len(),
            if fig7_only { "" } else { " and the studies" },
            wall,
            cpu,
            cpu / wall,
            spent,
            measured_rate,
            load_average(),
            if full { "default" } else { "`--full`" },
            other_unique.len(),
            other_cost,
            calibration,
            other_hours,
            other_longest / measured_rate / 3600.0
        ),
    );
    Ok(())
}

/// The 1-minute load average from /proc/loadavg ("unknown" elsewhere): the machine is
/// shared, so every timing says how loaded it was.
pub fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().map(str::to_string))
        .unwrap_or_else(|| "unknown".into())
}
