//! The seed's figure 7: tensile curves of the capillary REV at six saturation degrees
//! 0.64 % x {1, 2, 4, 8, 12, 20}, the strength against saturation over several packings
//! (mean and scatter), and Rumpf's strength from the simulation's own coordination number
//! and mean bridge force (physics.md sections 7-8; [`crate::rumpf`]). Nothing is tuned to
//! the seed's 30 %.
//!
//! Protocol ([`caking_engine::protocol`], run by [`crate::studies`]): a caking-packing
//! packing at porosity 0.5, periodic in x and y, walled in z (the engine's box is then
//! open in z); liquid spread over the pairs within 0.3 R; layers of one diameter at the
//! bottom and top made kinematic; equilibrate (KE < 1e-6 N_b F R); pull the top layer at a
//! constant speed. The defaults ([`Fig7Config::quick`]) are chosen from the accuracy/cost
//! studies ([`crate::studies_report`]), which justify them in the report.

use std::path::Path;

use anyhow::{Context, Result};
use caking_scene::campaign::Campaign;

use crate::fig7_budget::{self, SaturationBudget, StudyStrengths};
use crate::plot::{line_plot, Curve, PlotSpec};
use crate::report::{Check, Report};
use crate::studies::{mean_std, Job, Law, Outcome, Rest, RevOutcome, RevSpec};
pub use crate::studies::{porosity, radius, run_rev_on, seed_packing};
use crate::table::{significant, Table};

/// The seed's reference saturation degree (0.64 %).
pub const NU_REF: f64 = 0.0064;
/// Multiples of the reference saturation in figure 7.
pub const MULTIPLES: [f64; 6] = [1.0, 2.0, 4.0, 8.0, 12.0, 20.0];
/// Packing seeds of the figure-7 REVs (the first is the one whose curves are plotted and
/// on which the studies run).
pub const SEEDS: [u64; 5] = [20261214, 20261215, 20261216, 20261217, 20261218];

/// The default top-layer speed of `cargo xtask validate` [m/s]; see
/// [`crate::studies_report`] for the evidence (within 2 % of the slowest speed).
pub const DEFAULT_VELOCITY: f64 = 0.1;
/// The default time step [s] (0.041 of the critical step); see [`crate::studies_report`].
pub const DEFAULT_DT: f64 = 2.5e-9;
/// The REV size of the quick figure ([`Fig7Config::quick`], `cargo xtask validate --quick`)
/// and of the comparison of the rests: the smallest whose mean strength is within 2 % of the
/// 5 000-sphere one (1 000 particles are 8.5 % stronger than 5 000); see
/// [`crate::studies_report`]. At the seed's [`SEED_PARTICLES`], validate's figure 7, these
/// settings do not hold: there 0.1 m/s is 2.95 % above 0.05 m/s and five of eighteen curves
/// have not softened to 80 % of their peak by 0.6 R (`--fig7-particles 10000 --fig7-seeds
/// 3`, 2026-12-17); [`Fig7Config::seed_rev`] gives the settings that do.
pub const DEFAULT_PARTICLES: usize = 2500;
/// The seed's REV: 10 000 spheres.
pub const SEED_PARTICLES: usize = 10_000;
/// Packings per saturation by default.
pub const DEFAULT_SEEDS: usize = 2;
/// End of every pull, displacement over R [-].
pub const MAX_DISPLACEMENT_RATIO: f64 = 0.6;
/// Every pull ends once the stress has stayed below this fraction of its peak for 0.05 R
/// (softened; the figure-7 check asks for 80 %).
pub const STOP_BELOW_FRACTION: f64 = 0.7;

/// Settings of one figure-7 study.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig7Config {
    /// Particles in the REV.
    pub particles: usize,
    /// Top-layer speed of the curves [m/s].
    pub velocity: f64,
    /// Time step [s].
    pub dt: f64,
    /// Packing seeds; every saturation is run on each.
    pub seeds: Vec<u64>,
    /// Speed of the convergence check on the first packing at
    /// [`Fig7Config::check_saturation`] [m/s].
    pub check_velocity: f64,
    /// Saturation of the speed check.
    pub check_saturation: f64,
    /// End of each pull, displacement over R.
    pub max_displacement_ratio: f64,
    /// Packings (the first of `seeds`) run again resting free, each compared with its own
    /// run between fixed layers ([`crate::failure_plane`]).
    pub free_rest_seeds: usize,
    /// Where that comparison runs: `None` on figure 7's own REV (the free runs paired with
    /// figure 7's), else on a REV of its own, run both ways.
    pub rest_rev: Option<RestRev>,
}

/// A REV of its own for the comparison of the rests ([`crate::failure_plane`]), where
/// figure 7's is too dear to run a second time: every saturation on the first
/// [`Fig7Config::free_rest_seeds`] packings, between fixed layers and free, at this size,
/// speed and end of the pull (the law, time step and softened end are figure 7's).
#[derive(Debug, Clone, PartialEq)]
pub struct RestRev {
    /// Particles.
    pub particles: usize,
    /// Top-layer speed [m/s].
    pub velocity: f64,
    /// End of each pull, displacement over R.
    pub max_displacement_ratio: f64,
}

impl RestRev {
    /// The default figure's REV: [`DEFAULT_PARTICLES`] at [`DEFAULT_VELOCITY`] to
    /// [`MAX_DISPLACEMENT_RATIO`], the settings the studies justify for that size.
    pub fn default_figure() -> Self {
        RestRev {
            particles: DEFAULT_PARTICLES,
            velocity: DEFAULT_VELOCITY,
            max_displacement_ratio: MAX_DISPLACEMENT_RATIO,
        }
    }
}

impl Fig7Config {
    /// The quick figure (`cargo xtask validate --quick`, 195 s in all on 2026-12-18):
    /// [`DEFAULT_PARTICLES`] particles at [`DEFAULT_VELOCITY`] and [`DEFAULT_DT`],
    /// [`DEFAULT_SEEDS`] packings, checked against half the speed; every packing also
    /// resting free.
    pub fn quick() -> Self {
        Fig7Config {
            particles: DEFAULT_PARTICLES,
            velocity: DEFAULT_VELOCITY,
            dt: DEFAULT_DT,
            seeds: SEEDS[..DEFAULT_SEEDS].to_vec(),
            check_velocity: 0.5 * DEFAULT_VELOCITY,
            check_saturation: 4.0 * NU_REF,
            max_displacement_ratio: MAX_DISPLACEMENT_RATIO,
            free_rest_seeds: DEFAULT_SEEDS,
            rest_rev: None,
        }
    }

    /// The figure 7 of `cargo xtask validate` with `options`: `--full`'s, `--quick`'s or
    /// the campaign file's ([`Fig7Config::from_fig7_campaign`], the seed's REV, which
    /// `--seed-rev` also names), then the `--fig7-*` overrides.
    pub fn for_validate(options: &crate::ValidateOptions) -> Result<Self> {
        let mut fig7 = if options.full {
            Fig7Config::full()
        } else if options.quick {
            Fig7Config::quick()
        } else {
            Fig7Config::from_fig7_campaign()?
        };
        if let Some(n) = options.fig7_particles {
            fig7.particles = n;
        }
        if let Some(v) = options.fig7_velocity {
            fig7.velocity = v;
            // The check runs at half the speed (the seed's 1e-4 m/s bounds it in `--full`).
            fig7.check_velocity = match (options.full, v > 1e-4) {
                (true, true) => (0.5 * v).max(1e-4),
                _ => 0.5 * v,
            };
        }
        if let Some(k) = options.fig7_seeds {
            fig7.seeds = SEEDS[..k].to_vec();
        }
        if let Some(r) = options.fig7_displacement {
            fig7.max_displacement_ratio = r;
        }
        if let Some(k) = options.fig7_free_rest {
            fig7.free_rest_seeds = k;
        }
        Ok(fig7)
    }

    /// The seed's REV, validate's figure 7 (`cargo xtask validate`; the campaign file's, a
    /// test checks): [`SEED_PARTICLES`] particles, three packings, 0.025 m/s checked
    /// against 0.0125 m/s, pulls to 1 R; the rests compared on
    /// the default figure's 2 500-sphere REV ([`RestRev::default_figure`], two packings: a
    /// free rest of the 10 000-sphere REV costs about 4.5 min per packing). The
    /// 43.8 R tall REV needs the slower speed (0.05 m/s is 2.38 % above 0.025 m/s) and the
    /// longer pull (four curves had not softened to 80 % by 0.6 R). Measured 2026-12-17 on
    /// the 2-core machine, `--only fig7`: 44 of 44 checks passed, 871 s of runs, 0.025 m/s
    /// within 0.07 % of 0.0125 m/s.
    pub fn seed_rev() -> Self {
        Fig7Config {
            particles: SEED_PARTICLES,
            velocity: 0.025,
            dt: DEFAULT_DT,
            seeds: SEEDS[..3].to_vec(),
            check_velocity: 0.0125,
            check_saturation: 4.0 * NU_REF,
            max_displacement_ratio: 1.0,
            free_rest_seeds: DEFAULT_SEEDS,
            rest_rev: Some(RestRev::default_figure()),
        }
    }

    /// The paper-speed campaign of `--full`: 10 000 particles, three packings, the six curves
    /// at 1e-3 m/s and the speed check at the seed's 1e-4 m/s (pulling all eighteen at 1e-4
    /// m/s would take about 10 times longer, some 150 hours on 2 cores; `--fig7-velocity
    /// 1e-4` asks for it).
    pub fn full() -> Self {
        Fig7Config {
            particles: SEED_PARTICLES,
            velocity: 1e-3,
            dt: DEFAULT_DT,
            seeds: SEEDS[..3].to_vec(),
            check_velocity: 1e-4,
            check_saturation: 4.0 * NU_REF,
            max_displacement_ratio: MAX_DISPLACEMENT_RATIO,
            free_rest_seeds: 1,
            rest_rev: None,
        }
    }

    /// The run of one saturation on one packing.
    pub fn spec(&self, saturation: f64, seed: u64, velocity: f64) -> RevSpec {
        RevSpec {
            particles: self.particles,
            seed,
            saturation,
            velocity,
            dt: self.dt,
            law: Law::Toroidal,
            max_displacement_ratio: self.max_displacement_ratio,
            stop_below_fraction: Some(STOP_BELOW_FRACTION),
            rest: Rest::FixedLayers,
        }
    }

    /// Every job of the study: each saturation on each packing, then the speed check, then
    /// each saturation on each packing resting free ([`crate::failure_plane::free_rest_jobs`]).
    pub fn jobs(&self) -> Vec<Job> {
        let mut jobs = Vec::new();
        for &seed in &self.seeds {
            for m in MULTIPLES {
                jobs.push(Job::Rev(self.spec(m * NU_REF, seed, self.velocity)));
            }
        }
        jobs.push(Job::Rev(self.spec(
            self.check_saturation,
            self.seeds[0],
            self.check_velocity,
        )));
        jobs.extend(crate::failure_plane::free_rest_jobs(self));
        jobs
    }
}

/// The campaign file of figure 7 (`campaigns/fig7.toml`), built in: `cargo xtask validate`
/// takes figure 7's settings from it ([`Fig7Config::from_campaign`]).
pub const FIG7_CAMPAIGN: &str = include_str!("../../campaigns/fig7.toml");
/// The name its errors carry.
pub const FIG7_CAMPAIGN_NAME: &str = "campaigns/fig7.toml";

impl Fig7Config {
    /// The figure 7 of `cargo xtask validate`: [`Fig7Config::from_campaign`] on the
    /// built-in [`FIG7_CAMPAIGN`] (a test checks that it gives [`Fig7Config::seed_rev`]).
    pub fn from_fig7_campaign() -> Result<Self> {
        Self::from_campaign(Path::new(FIG7_CAMPAIGN_NAME), FIG7_CAMPAIGN)
    }

    /// Figure 7's settings from its campaign file: the packings (the runs of the first
    /// saturation), the particle count, the speed, time step and end of the pull. The file
    /// must keep figure 7's shape: its runs, in order, are the scenes [`crate::studies::rev_scene`] builds for
    /// [`Fig7Config::jobs`]' tensile runs (the seeds crossed with [`MULTIPLES`] x [`NU_REF`],
    /// the toroidal law, one thread, the sampling of [`crate::studies::sample_every`], the
    /// softened end), on generated packings of the seed's spheres; an error names the run
    /// that differs. The rests are compared on the file's REV up to [`DEFAULT_PARTICLES`],
    /// on every packing; above that size on the default figure's REV
    /// ([`RestRev::default_figure`]), on [`DEFAULT_SEEDS`] packings, since a free rest of the
    /// larger REV costs as much as its run again.
    pub fn from_campaign(name: &Path, text: &str) -> Result<Self> {
        let c = Campaign::from_text(name, text)?;
        let runs = c.expand()?;
        let n = MULTIPLES.len();
        anyhow::ensure!(
            !runs.is_empty() && runs.len() % n == 0,
            "{}: {} runs, not packings x the {n} saturations of figure 7",
            name.display(),
            runs.len()
        );
        let mut first = runs[0].scene.clone();
        let packing = first
            .particles
            .packing
            .clone()
            .context("figure 7's runs generate their packing")?;
        let tensile = first
            .tensile_mut()
            .context("figure 7's runs have a tensile phase")?
            .clone();
        let seeds = runs
            .iter()
            .step_by(n)
            .map(|r| r.scene.particles.packing.as_ref().map_or(0, |p| p.seed))
            .collect();
        let cfg = Fig7Config {
            particles: packing.count,
            velocity: tensile.velocity,
            dt: first.simulation.dt,
            seeds,
            check_velocity: 0.5 * tensile.velocity,
            check_saturation: 4.0 * NU_REF,
            max_displacement_ratio: tensile.displacement_radii,
            free_rest_seeds: runs.len() / n,
            rest_rev: None,
        };
        let cfg = if cfg.particles > DEFAULT_PARTICLES {
            Fig7Config {
                free_rest_seeds: DEFAULT_SEEDS.min(cfg.seeds.len()),
                rest_rev: Some(RestRev::default_figure()),
                ..cfg
            }
        } else {
            cfg
        };
        let mut specs = crate::study_campaigns::tensile_specs(cfg.jobs());
        specs.truncate(runs.len());
        crate::study_campaigns::check_runs(name, &runs, &specs, "figure 7")?;
        Ok(cfg)
    }
}

/// The curve of a run as a table (stresses in Pa).
pub fn curve_table(run: &RevOutcome) -> Table {
    let mut t = Table::new(&[
        "displacement_ratio",
        "cross_section_pa",
        "cross_section_capillary_pa",
        "reaction_top_pa",
        "reaction_bottom_pa",
        "love_weber_zz_pa",
        "bridges",
        "coordination",
        "mean_bridge_force_n",
        "kinetic_energy_j",
    ]);
    for s in &run.curve.samples {
        t.push(vec![
            s.displacement_ratio,
            s.cross_section,
            s.cross_section_capillary,
            s.reaction_top,
            s.reaction_bottom,
            s.love_weber_zz,
            s.bridges as f64,
            s.coordination,
            s.mean_bridge_force,
            s.kinetic_energy,
        ]);
    }
    t
}

/// One saturation over the packings.
#[derive(Debug, Clone)]
pub struct SaturationRow {
    /// Saturation degree.
    pub saturation: f64,
    /// Strength of each packing [Pa], in seed order.
    pub strengths: Vec<f64>,
    /// Mean and sample standard deviation of the strength [Pa].
    pub mean: f64,
    /// Sample standard deviation [Pa].
    pub std: f64,
    /// Means over the packings of Rumpf k form, Rumpf eps form [Pa], k, F [N], wall time
    /// per run [s].
    pub rumpf_k: f64,
    /// See `rumpf_k`.
    pub rumpf_eps: f64,
    /// See `rumpf_k`.
    pub coordination: f64,
    /// See `rumpf_k`.
    pub force: f64,
    /// See `rumpf_k`.
    pub wall_time_s: f64,
}

impl SaturationRow {
    /// Standard error of the mean strength: std / sqrt(packings) [Pa] (0 with one packing).
    pub fn standard_error(&self) -> f64 {
        self.std / (self.strengths.len() as f64).sqrt()
    }
}

/// Groups the runs (seed-major, six saturations per seed, as [`Fig7Config::jobs`]) by
/// saturation.
pub fn saturation_rows(runs: &[&RevOutcome], seeds: usize) -> Vec<SaturationRow> {
    let mean = |f: &dyn Fn(&RevOutcome) -> f64, m: usize| {
        (0..seeds).map(|s| f(runs[s * MULTIPLES.len() + m])).sum::<f64>() / seeds as f64
    };
    (0..MULTIPLES.len())
        .map(|m| {
            let strengths: Vec<f64> = (0..seeds)
                .map(|s| runs[s * MULTIPLES.len() + m].strength())
                .collect();
            let (mu, sd) = mean_std(&strengths);
            SaturationRow {
                saturation: runs[m].spec.saturation,
                strengths,
                mean: mu,
                std: sd,
                rumpf_k: mean(&|r| r.rumpf_k, m),
                rumpf_eps: mean(&|r| r.rumpf_eps, m),
                coordination: mean(&|r| r.curve.peak_sample().coordination, m),
                force: mean(&|r| r.curve.peak_sample().mean_bridge_force, m),
                wall_time_s: mean(&|r| r.wall_time_s, m),
            }
        })
        .collect()
}

/// `strength.csv`: per saturation the mean over the packings of the strength, Rumpf, k, F
/// and the wall time, then the packing count with the sample standard deviation between
/// packings and the standard error of the mean (std / sqrt(packings); 0 with one packing),
/// then the other parts of the error budget ([`crate::fig7_budget::CSV_COLUMNS`]).
fn write_strength_csv(path: &Path, rows: &[SaturationRow], budget: &[SaturationBudget]) -> Result<()> {
    let mut strength = Table::new(&[
        "saturation",
        "peak_stress_pa",
        "rumpf_k_pa",
        "rumpf_eps_pa",
        "coordination",
        "mean_bridge_force_n",
        "wall_time_s",
        "packings",
        "std_pa",
        "standard_error_pa",
    ]);
    for r in rows {
        strength.push(vec![
            r.saturation,
            r.mean,
            r.rumpf_k,
            r.rumpf_eps,
            r.coordination,
            r.force,
            r.wall_time_s,
            r.strengths.len() as f64,
            r.std,
            r.standard_error(),
        ]);
    }
    let cells: Vec<Vec<String>> = budget.iter().map(fig7_budget::csv_cells).collect();
    strength.write_csv_with(path, &fig7_budget::CSV_COLUMNS, &cells)
}

/// Figure 7 with Rumpf from the outcomes of [`Fig7Config::jobs`] (same order): writes
/// `out/fig7/strength.csv` (means over the packings, with the error budget from `studies`,
/// the strengths of this run's studies, [`crate::fig7_budget`]; `None`: its study parts are
/// absent), `strength_by_seed.csv`, one curve CSV per saturation and packing, `speed.csv`,
/// the plots, and adds the checks and the section to `report`.
pub fn figure7_section(
    out: &Path,
    report: &mut Report,
    cfg: &Fig7Config,
    outcomes: &[Outcome],
    studies: Option<&StudyStrengths>,
) -> Result<()> {
    let runs: Vec<&RevOutcome> = outcomes
        .iter()
        .map(|o| o.rev().context("figure 7 jobs are tensile runs"))
        .collect::<Result<_>>()?;
    let n_seeds = cfg.seeds.len();
    let (main, checks) = runs.split_at(n_seeds * MULTIPLES.len());
    let dir = out.join("fig7");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let rows = saturation_rows(main, n_seeds);

    // Speed check on the first packing.
    let reference = main
        .iter()
        .find(|r| r.spec.saturation == cfg.check_saturation && r.spec.seed == cfg.seeds[0])
        .context("the check saturation is one of the six")?;
    let measured = |r: &RevOutcome| fig7_budget::Measured {
        spec: r.spec.clone(),
        strength: r.strength(),
    };
    let own_speed = checks.first().map(|c| fig7_budget::SpeedCheck {
        default: measured(reference),
        slower: measured(c),
    });
    let budget = fig7_budget::budget(cfg, studies, own_speed.as_ref());
    write_strength_csv(&dir.join("strength.csv"), &rows, &budget)?;
    let mut by_seed = Table::new(&[
        "seed",
        "saturation",
        "peak_stress_pa",
        "rumpf_k_pa",
        "rumpf_eps_pa",
        "coordination",
        "mean_bridge_force_n",
        "peak_displacement_ratio",
        "wall_time_s",
    ]);
    let mut curves = Vec::new();
    for run in main {
        let pk = run.curve.peak_sample();
        by_seed.push(vec![
            run.spec.seed as f64,
            run.spec.saturation,
            run.strength(),
            run.rumpf_k,
            run.rumpf_eps,
            pk.coordination,
            pk.mean_bridge_force,
            pk.displacement_ratio,
            run.wall_time_s,
        ]);
        let name = if run.spec.seed == cfg.seeds[0] {
            format!("curve_nu_{:.4}.csv", run.spec.saturation)
        } else {
            format!("curve_nu_{:.4}_seed_{}.csv", run.spec.saturation, run.spec.seed)
        };
        curve_table(run).write_csv(&dir.join(name))?;
        if run.spec.seed == cfg.seeds[0] {
            curves.push(Curve {
                label: format!("nu = {:.2} %", 100.0 * run.spec.saturation),
                points: run
                    .curve
                    .samples
                    .iter()
                    .map(|s| (s.displacement_ratio, s.cross_section / 1e3))
                    .collect(),
                dashed: false,
                colour: curves.len(),
            });
        }
    }
    by_seed.write_csv(&dir.join("strength_by_seed.csv"))?;
    line_plot(
        &dir.join("curves.svg"),
        &PlotSpec {
            title: "Tensile curves (seed fig. 7): cross-section stress, first packing",
            x_label: "displacement / R",
            y_label: "stress [kPa]",
            x_log: false,
            y_log: false,
        },
        &curves,
    )?;
    let series = |label: String, y: &dyn Fn(&SaturationRow) -> f64, dashed: bool, colour: usize| Curve {
        label,
        points: rows.iter().map(|r| (100.0 * r.saturation, y(r) / 1e3)).collect(),
        dashed,
        colour,
    };
    let mut strength_curves = vec![
        series(format!("DEM, mean of {n_seeds} packings"), &|r| r.mean, false, 0),
        series("Rumpf, k form".into(), &|r| r.rumpf_k, true, 1),
        series("Rumpf, eps form".into(), &|r| r.rumpf_eps, true, 2),
    ];
    if n_seeds > 1 {
        strength_curves.push(series("DEM, mean - std".into(), &|r| r.mean - r.std, true, 0));
        strength_curves.push(series("DEM, mean + std".into(), &|r| r.mean + r.std, true, 0));
    }
    line_plot(
        &dir.join("strength.svg"),
        &PlotSpec {
            title: "Tensile strength against saturation",
            x_label: "saturation degree [%]",
            y_label: "strength [kPa]",
            x_log: false,
            y_log: false,
        },
        &strength_curves,
    )?;

    let speed_rows = write_speed_csv(&dir.join("speed.csv"), reference, checks.first().copied())?;
    let check_run = checks.first().copied().unwrap_or(reference);
    let speed_diff = (reference.strength() / check_run.strength() - 1.0).abs();

    // Checks.
    let mut list = Vec::new();
    let means: Vec<f64> = rows.iter().map(|r| r.mean).collect();
    list.push(Check::new(
        format!("fig7: mean strength of {n_seeds} packings increases with saturation (seed fig. 7)"),
        means.windows(2).all(|w| w[1] > w[0]),
        means
            .iter()
            .map(|p| significant(*p, 4))
            .collect::<Vec<_>>()
            .join(" < ")
            + " Pa",
    ));
    for (s, seed) in cfg.seeds.iter().enumerate() {
        let own: Vec<f64> = rows.iter().map(|r| r.strengths[s]).collect();
        list.push(Check::new(
            format!("fig7: strength of packing {seed} increases with saturation"),
            own.windows(2).all(|w| w[1] > w[0]),
            own.iter()
                .map(|p| significant(*p, 4))
                .collect::<Vec<_>>()
                .join(" < ")
                + " Pa",
        ));
    }
    for run in main {
        let pk = run.curve.peak_sample();
        let last = run.curve.samples.last().expect("a curve has samples");
        list.push(Check::new(
            format!(
                "fig7: curve at nu = {:.2} %, packing {}, rises (by 10 % of the peak), peaks inside and softens (to 80 % of the peak)",
                100.0 * run.spec.saturation,
                run.spec.seed
            ),
            run.curve.rises_peaks_softens(0.1, 0.2),
            format!(
                "start {:.0} Pa, peak {:.0} Pa at d/R = {:.3}, end {:.0} Pa at d/R = {:.3}",
                run.curve.samples[0].cross_section,
                run.strength(),
                pk.displacement_ratio,
                last.cross_section,
                last.displacement_ratio
            ),
        ));
        list.push(Check::new(
            format!(
                "fig7: REV at nu = {:.2} %, packing {}, reached equilibrium (KE < 1e-6 N_b F R)",
                100.0 * run.spec.saturation,
                run.spec.seed
            ),
            run.equilibrium.converged,
            format!(
                "KE {:.2e} J, threshold {:.2e} J after {:.2e} s",
                run.equilibrium.kinetic_energy, run.equilibrium.threshold, run.equilibrium.time
            ),
        ));
    }
    list.push(Check::new(
        "fig7: DEM/Rumpf reported for every saturation (finite, positive)",
        rows.iter()
            .all(|r| (r.mean / r.rumpf_k).is_finite() && r.mean / r.rumpf_k > 0.0 && r.rumpf_eps > 0.0),
        rows.iter()
            .map(|r| format!("{:.2}", r.mean / r.rumpf_k))
            .collect::<Vec<_>>()
            .join(", "),
    ));
    list.push(Check::new(
        format!(
            "fig7: strength at {} m/s within 2 % of {} m/s (quasi-static; the studies' criterion)",
            reference.spec.velocity, check_run.spec.velocity
        ),
        speed_diff <= crate::studies_report::CRITERION,
        format!(
            "{:.0} Pa vs {:.0} Pa: {:.2} %",
            reference.strength(),
            check_run.strength(),
            100.0 * speed_diff
        ),
    ));
    report.checks(list);

    // Section.
    let first = main[0];
    let mut body = format!(
        "{} particles (R = {} um, porosity {}, periodic in x and y, open in z, box height {:.1} R), \
         {n_seeds} packings (seeds {:?}), each at every saturation; top layer pulled at {} m/s \
         (layers of one diameter; inertial number {:.1e} at nu = 2.56 %), dt = {:e} s ({:.3} of the \
         critical step), toroidal bridges within 0.3 R, K_n = 100 N/m, friction 0.3. The step and size \
         are judged by the accuracy/cost studies (next section), the speed by its check below. Strength = peak of \
         the cross-section stress (the seed's measure); Rumpf with k = 2 N_b / N and the mean bridge \
         force at the peak, porosity {:.4} (the box's). Nothing is tuned. The table gives the mean over \
         the packings; std is the sample standard deviation between packings and `range` their \
         lowest and highest strength. `start` is the first packing's stress at zero displacement: \
         the REV equilibrates between its two fixed layers, so its capillary contraction leaves it \
         in tension before the pull. `ruptured at once` (first packing): pairs within 0.3 R whose \
         gap exceeds the toroidal rupture gap for the bridge volume (their liquid counts as \
         released). Wall time: mean per run, one thread each, two runs at a time.\n\n\
         | saturation [%] | start [Pa] | DEM peak, mean [Pa] | std [Pa] | range [Pa] | Rumpf k [Pa] | DEM / Rumpf k | Rumpf eps [Pa] | DEM / Rumpf eps | k | F [N] | bridges formed | ruptured at once | wall time [s] |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        cfg.particles,
        radius() * 1e6,
        porosity(),
        first.height / radius(),
        cfg.seeds,
        cfg.velocity,
        reference.inertial_number(),
        cfg.dt,
        cfg.dt / first.critical_dt,
        first.porosity
    );
    for (m, r) in rows.iter().enumerate() {
        let run0 = main[m];
        let lo = r.strengths.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = r.strengths.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        body.push_str(&format!(
            "| {:.2} | {} | {} | {} | {}-{} | {} | {:.2} | {} | {:.2} | {:.2} | {} | {} | {} | {:.0} |\n",
            100.0 * r.saturation,
            significant(run0.curve.samples[0].cross_section, 4),
            significant(r.mean, 4),
            significant(r.std, 3),
            significant(lo, 4),
            significant(hi, 4),
            significant(r.rumpf_k, 4),
            r.mean / r.rumpf_k,
            significant(r.rumpf_eps, 4),
            r.mean / r.rumpf_eps,
            r.coordination,
            significant(r.force, 4),
            run0.liquid.bridges,
            run0.liquid.ruptured_at_once,
            r.wall_time_s
        ));
    }
    body.push_str(&fig7_budget::report_md(&rows, &budget));
    body.push_str(&scatter_md(&rows, n_seeds));
    body.push_str(&format!(
        "\nSpeed check (packing {}, nu = {:.2} %):\n\n| speed [m/s] | peak [Pa] | inertial number | wall time [s] |\n|---|---|---|---|\n",
        cfg.seeds[0],
        100.0 * cfg.check_saturation
    ));
    for run in &speed_rows {
        body.push_str(&format!(
            "| {} | {} | {:.1e} | {:.0} |\n",
            run.spec.velocity,
            significant(run.strength(), 4),
            run.inertial_number(),
            run.wall_time_s
        ));
    }
    body.push_str(
        "\n![tensile curves](fig7/curves.svg)\n\n![strength](fig7/strength.svg)\n\n\
         Series: `fig7/strength.csv` (means over the packings, with the error budget's parts), `fig7/strength_by_seed.csv`, \
         `fig7/curve_nu_*.csv` (first packing; `_seed_N` for the others), `fig7/speed.csv`.\n",
    );
    report.section(
        "Seed figure 7: REV tensile strength against saturation, and Rumpf",
        &body,
    );
    Ok(())
}

/// `speed.csv`: figure 7's run at the check saturation on the first packing and the speed
/// check's run, by speed; returns them in that order.
fn write_speed_csv<'a>(
    path: &Path,
    reference: &'a RevOutcome,
    check: Option<&'a RevOutcome>,
) -> Result<Vec<&'a RevOutcome>> {
    let mut speed_rows: Vec<&RevOutcome> = vec![reference];
    speed_rows.extend(check);
    speed_rows.sort_by(|a, b| a.spec.velocity.total_cmp(&b.spec.velocity));
    let mut speed = Table::new(&["velocity_m_s", "peak_stress_pa", "inertial_number", "wall_time_s"]);
    for run in &speed_rows {
        speed.push(vec![
            run.spec.velocity,
            run.strength(),
            run.inertial_number(),
            run.wall_time_s,
        ]);
    }
    speed.write_csv(path)?;
    Ok(speed_rows)
}

/// The table of the scatter between packings against the gain between neighbouring
/// saturations.
fn scatter_md(rows: &[SaturationRow], n_seeds: usize) -> String {
    let mut md = String::from(
        "\nScatter between packings against the gain between neighbouring saturations (mean \
         strengths; `resolved` when the gain exceeds twice the standard error of the difference, \
         sqrt(std_a^2 + std_b^2) / sqrt(packings)):\n\n\
         | from [%] | to [%] | gain of the mean | std between packings (relative, larger of the two) | resolved |\n|---|---|---|---|---|\n",
    );
    for w in rows.windows(2) {
        let gain = w[1].mean / w[0].mean - 1.0;
        let rel = (w[0].std / w[0].mean).max(w[1].std / w[1].mean);
        let se = ((w[0].std.powi(2) + w[1].std.powi(2)) / n_seeds as f64).sqrt();
        let resolved = n_seeds > 1 && (w[1].mean - w[0].mean) > 2.0 * se;
        md.push_str(&format!(
            "| {:.2} | {:.2} | {:+.1} % | {:.1} % | {} |\n",
            100.0 * w[0].saturation,
            100.0 * w[1].saturation,
            100.0 * gain,
            100.0 * rel,
            if n_seeds < 2 {
                "one packing"
            } else if resolved {
                "yes"
            } else {
                "no"
            }
        ));
    }
    md
}
