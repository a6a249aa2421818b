//! The seed's figure 7: tensile curves of the capillary REV at six saturation degrees
//! 0.64 % x {1, 2, 4, 8, 12, 20}, the strength against saturation, and Rumpf's strength
//! from the simulation's own coordination number and mean bridge force (physics.md
//! sections 7-8; [`crate::rumpf`]). Nothing is tuned to the seed's 30 %.
//!
//! Protocol ([`caking_engine::protocol`]): a caking-packing packing at porosity 0.5,
//! periodic in x and y, walled in z (the engine's box is then open in z); liquid spread
//! over the pairs within 0.3 R; layers of one diameter at the bottom and top made
//! kinematic; equilibrate (KE < 1e-6 N_b F R); pull the top layer at a constant speed. The
//! quasi-static speed is checked by pulling one saturation at two speeds.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use caking_engine::protocol::{
    distribute_liquid, equilibrate, seed_rev, tensile, EquilibrateOptions, Equilibrium, Layers, LiquidReport,
    SeedRevParams, TensileCurve, TensileOptions,
};
use caking_engine::{Domain, Vec3};
use caking_packing::{pack, PackRequest, Packing, SizeDistribution};

use crate::plot::{line_plot, Curve, PlotSpec};
use crate::report::{Check, Report};
use crate::table::{significant, Table};

/// The seed's particle radius [m] (section 3.2).
pub const RADIUS: f64 = 2.285e-6;
/// The seed's porosity.
pub const POROSITY: f64 = 0.5;
/// The seed's reference saturation degree (0.64 %).
pub const NU_REF: f64 = 0.0064;
/// Multiples of the reference saturation in figure 7.
pub const MULTIPLES: [f64; 6] = [1.0, 2.0, 4.0, 8.0, 12.0, 20.0];

/// Settings of one figure-7 study.
#[derive(Debug, Clone, PartialEq)]
pub struct Fig7Config {
    /// Particles in the REV.
    pub particles: usize,
    /// Top-layer speed of the six curves [m/s].
    pub velocity: f64,
    /// Speeds of the convergence check at [`Fig7Config::check_saturation`] [m/s].
    pub check_velocities: Vec<f64>,
    /// Saturation of the speed check.
    pub check_saturation: f64,
    /// End of each pull, displacement over R.
    pub max_displacement_ratio: f64,
    /// Packing seed.
    pub seed: u64,
}

impl Fig7Config {
    /// The quick study of `cargo xtask validate`: 1 000 particles at 0.1 m/s (inertial
    /// number ~3e-3), checked against 0.05 m/s.
    pub fn quick() -> Self {
        Fig7Config {
            particles: 1000,
            velocity: 0.1,
            check_velocities: vec![0.05],
            check_saturation: 4.0 * NU_REF,
            max_displacement_ratio: 0.6,
            seed: 20261214,
        }
    }

    /// A larger study: 2 000 particles at 0.05 m/s, checked against 0.1 and 0.025 m/s.
    pub fn standard() -> Self {
        Fig7Config {
            particles: 2000,
            velocity: 0.05,
            check_velocities: vec![0.1, 0.025],
            check_saturation: 4.0 * NU_REF,
            max_displacement_ratio: 0.8,
            seed: 20261214,
        }
    }
}

/// One REV pulled at one saturation.
#[derive(Debug, Clone)]
pub struct RevRun {
    /// Saturation degree nu.
    pub saturation: f64,
    /// Top-layer speed [m/s].
    pub velocity: f64,
    /// Particles.
    pub particles: usize,
    /// Liquid distribution.
    pub liquid: LiquidReport,
    /// Equilibration.
    pub equilibrium: Equilibrium,
    /// The curve.
    pub curve: TensileCurve,
    /// Rumpf, k form, with k and F at the peak [Pa].
    pub rumpf_k: f64,
    /// Rumpf, eps form, with F at the peak [Pa].
    pub rumpf_eps: f64,
    /// Wall-clock time of distribute + equilibrate + pull [s].
    pub wall_time_s: f64,
}

/// A packing of the seed's spheres at porosity 0.5, periodic in x and y, walled in z.
pub fn seed_packing(particles: usize, seed: u64) -> Result<Packing> {
    let request = PackRequest {
        count: particles,
        porosity: POROSITY,
        sizes: SizeDistribution::Mono { radius: RADIUS },
        periodic: [true, true, false],
        seed,
    };
    let (p, _) = pack(&request, &mut |_| {}).context("packing the REV")?;
    Ok(p)
}

/// Distributes, equilibrates and pulls the REV of `packing` at `saturation`.
pub fn run_rev(
    packing: &Packing,
    saturation: f64,
    velocity: f64,
    max_displacement_ratio: f64,
    progress: &mut dyn FnMut(f64),
) -> Result<RevRun> {
    let t = Instant::now();
    let d = packing.domain();
    let domain = Domain::new(
        Vec3::new(d.min[0], d.min[1], d.min[2]),
        Vec3::new(d.max[0], d.max[1], d.max[2]),
        [true, true, false],
    )?;
    let centres: Vec<Vec3> = packing
        .centres()
        .iter()
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect();
    let params = SeedRevParams::default();
    let mut sim = seed_rev(&centres, packing.radii(), domain, saturation, &params)?;
    let liquid = distribute_liquid(&mut sim, saturation, params.cutoff_ratio)?;
    let r = packing.mean_radius();
    let layers = Layers::fix(&mut sim, 2.0 * r)?;
    let equilibrium = equilibrate(&mut sim, &EquilibrateOptions::default())?;
    let options = TensileOptions {
        velocity,
        max_displacement_ratio,
        stop_below_fraction: None,
        stop_window_ratio: 0.05,
        sample_every: 50,
    };
    let curve = tensile(&mut sim, &layers, &options, &mut |s| {
        progress(s.displacement_ratio)
    })?;
    let pk = curve.peak_sample();
    let porosity = packing.porosity();
    let rumpf_k = crate::rumpf::strength_k(porosity, pk.coordination, pk.mean_bridge_force, 2.0 * r)?;
    let rumpf_eps = crate::rumpf::strength_eps(porosity, pk.mean_bridge_force, 2.0 * r)?;
    Ok(RevRun {
        saturation,
        velocity,
        particles: packing.len(),
        liquid,
        equilibrium,
        curve,
        rumpf_k,
        rumpf_eps,
        wall_time_s: t.elapsed().as_secs_f64(),
    })
}

/// The curve of a run as a table (stresses in Pa).
pub fn curve_table(run: &RevRun) -> Table {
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

/// Runs `jobs` (saturation, velocity) on two worker threads (the machine's cores), each
/// simulation single-threaded; results in job order.
fn run_all(packing: &Packing, jobs: &[(f64, f64)], max_ratio: f64) -> Result<Vec<RevRun>> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: std::sync::Mutex<Vec<Option<Result<RevRun>>>> =
        std::sync::Mutex::new((0..jobs.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                if k >= jobs.len() {
                    break;
                }
                let (nu, v) = jobs[k];
                let r = run_rev(packing, nu, v, max_ratio, &mut |_| {});
                if let Ok(run) = &r {
                    eprintln!(
                        "  fig7: nu {:.4} v {} m/s: strength {:.0} Pa, {:.0} s",
                        nu, v, run.curve.strength, run.wall_time_s
                    );
                }
                results.lock().expect("no panics while holding the lock")[k] = Some(r);
            });
        }
    });
    results
        .into_inner()
        .expect("workers done")
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}

/// Figure 7 with Rumpf: runs the study (quick or standard), writes `out/fig7/strength.csv`,
/// one curve CSV per saturation, `speed.csv`, the plots, and adds the checks and the
/// section to `report`.
pub fn figure7_section(out: &Path, report: &mut Report, quick: bool) -> Result<()> {
    let cfg = if quick {
        Fig7Config::quick()
    } else {
        Fig7Config::standard()
    };
    let dir = out.join("fig7");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
    let t0 = Instant::now();
    let packing = seed_packing(cfg.particles, cfg.seed)?;
    let pack_s = t0.elapsed().as_secs_f64();
    let mut jobs: Vec<(f64, f64)> = MULTIPLES.iter().map(|m| (m * NU_REF, cfg.velocity)).collect();
    jobs.extend(cfg.check_velocities.iter().map(|&v| (cfg.check_saturation, v)));
    let runs = run_all(&packing, &jobs, cfg.max_displacement_ratio)?;
    let (main, checks) = runs.split_at(MULTIPLES.len());

    let mut strength = Table::new(&[
        "saturation",
        "peak_stress_pa",
        "rumpf_k_pa",
        "rumpf_eps_pa",
        "coordination",
        "mean_bridge_force_n",
        "wall_time_s",
    ]);
    let mut curves = Vec::new();
    for (k, run) in main.iter().enumerate() {
        let pk = run.curve.peak_sample();
        strength.push(vec![
            run.saturation,
            run.curve.strength,
            run.rumpf_k,
            run.rumpf_eps,
            pk.coordination,
            pk.mean_bridge_force,
            run.wall_time_s,
        ]);
        curve_table(run).write_csv(&dir.join(format!("curve_nu_{:.4}.csv", run.saturation)))?;
        curves.push(Curve {
            label: format!("nu = {:.2} %", 100.0 * run.saturation),
            points: run
                .curve
                .samples
                .iter()
                .map(|s| (s.displacement_ratio, s.cross_section / 1e3))
                .collect(),
            dashed: false,
            colour: k,
        });
    }
    strength.write_csv(&dir.join("strength.csv"))?;
    line_plot(
        &dir.join("curves.svg"),
        &PlotSpec {
            title: "Tensile curves (seed fig. 7): cross-section stress",
            x_label: "displacement / R",
            y_label: "stress [kPa]",
            x_log: false,
            y_log: false,
        },
        &curves,
    )?;
    let col = |name: &str| strength.column(name).expect("column exists");
    let (nu, peak, rk, re) = (
        col("saturation"),
        col("peak_stress_pa"),
        col("rumpf_k_pa"),
        col("rumpf_eps_pa"),
    );
    let series = |label: &str, y: &[f64], dashed: bool, colour: usize| Curve {
        label: label.into(),
        points: nu.iter().zip(y).map(|(&x, &y)| (100.0 * x, y / 1e3)).collect(),
        dashed,
        colour,
    };
    line_plot(
        &dir.join("strength.svg"),
        &PlotSpec {
            title: "Tensile strength against saturation",
            x_label: "saturation degree [%]",
            y_label: "strength [kPa]",
            x_log: false,
            y_log: false,
        },
        &[
            series("DEM (peak cross-section stress)", &peak, false, 0),
            series("Rumpf, k form", &rk, true, 1),
            series("Rumpf, eps form", &re, true, 2),
        ],
    )?;

    // Speed check: the main speed and the check speeds at one saturation.
    let reference = main
        .iter()
        .find(|r| r.saturation == cfg.check_saturation)
        .context("the check saturation is one of the six")?;
    let mut speed = Table::new(&["velocity_m_s", "peak_stress_pa", "inertial_number", "wall_time_s"]);
    let height = packing.domain().lengths()[2];
    let inertial = |run: &RevRun| {
        // I = strain rate x d x sqrt(rho / sigma) (GDR MiDi 2004), sigma the strength.
        let rate = run.velocity / height;
        rate * 2.0 * RADIUS * (SeedRevParams::default().density / run.curve.strength.max(1e-30)).sqrt()
    };
    let mut speed_rows = vec![reference];
    speed_rows.extend(checks.iter());
    speed_rows.sort_by(|a, b| a.velocity.total_cmp(&b.velocity));
    for run in &speed_rows {
        speed.push(vec![
            run.velocity,
            run.curve.strength,
            inertial(run),
            run.wall_time_s,
        ]);
    }
    speed.write_csv(&dir.join("speed.csv"))?;
    let slowest = speed_rows[0];
    let speed_diff = (reference.curve.strength / slowest.curve.strength - 1.0).abs();

    // Checks.
    let mut list = Vec::new();
    let increasing = peak.windows(2).all(|w| w[1] > w[0]);
    list.push(Check::new(
        "fig7: strength increases with saturation (six saturations, seed fig. 7)",
        increasing,
        peak.iter()
            .map(|p| significant(*p, 4))
            .collect::<Vec<_>>()
            .join(" < ")
            + " Pa",
    ));
    for run in main {
        let pk = run.curve.peak_sample();
        let last = run.curve.samples.last().expect("a curve has samples");
        list.push(Check::new(
            format!(
                "fig7: curve at nu = {:.2} % rises (by 10 % of the peak), peaks inside and softens (to 80 % of the peak)",
                100.0 * run.saturation
            ),
            run.curve.rises_peaks_softens(0.1, 0.2),
            format!(
                "start {:.0} Pa, peak {:.0} Pa at d/R = {:.3}, end {:.0} Pa at d/R = {:.3}",
                run.curve.samples[0].cross_section,
                run.curve.strength,
                pk.displacement_ratio,
                last.cross_section,
                last.displacement_ratio
            ),
        ));
        list.push(Check::new(
            format!(
                "fig7: REV at nu = {:.2} % reached equilibrium (KE < 1e-6 N_b F R)",
                100.0 * run.saturation
            ),
            run.equilibrium.converged,
            format!(
                "KE {:.2e} J, threshold {:.2e} J after {:.2e} s",
                run.equilibrium.kinetic_energy, run.equilibrium.threshold, run.equilibrium.time
            ),
        ));
    }
    list.push(Check::new(
        format!(
            "fig7: strength at {} m/s within 5 % of the slowest speed {} m/s (quasi-static)",
            reference.velocity, slowest.velocity
        ),
        speed_diff <= 0.05,
        format!(
            "{:.0} Pa vs {:.0} Pa: {:.1} %",
            reference.curve.strength,
            slowest.curve.strength,
            100.0 * speed_diff
        ),
    ));
    report.checks(list);

    // Section.
    let mut body = format!(
        "{} particles (R = {} um, porosity {}, periodic in x and y, open in z), one packing \
         (seed {}) for every saturation, packed in {:.1} s; top layer pulled at {} m/s \
         (layers of one diameter), dt = {:e} s, toroidal bridges within 0.3 R, K_n = 100 N/m, \
         friction 0.3. Strength = peak of the cross-section stress (the seed's measure); Rumpf \
         with k = 2 N_b / N and the mean bridge force at the peak, porosity {} (the box's). \
         Nothing is tuned. `start` is the stress at zero displacement: the REV equilibrates \
         between its two fixed layers, so its capillary contraction leaves it in tension \
         before the pull. `ruptured at once`: pairs within 0.3 R whose gap exceeds the \
         toroidal rupture gap for the bridge volume (their liquid counts as released).\n\n\
         | saturation [%] | start [Pa] | DEM peak [Pa] | Rumpf k [Pa] | DEM / Rumpf k | Rumpf eps [Pa] | DEM / Rumpf eps | k | F [N] | bridges formed | ruptured at once | wall time [s] |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|\n",
        cfg.particles,
        RADIUS * 1e6,
        POROSITY,
        cfg.seed,
        pack_s,
        cfg.velocity,
        SeedRevParams::default().dt,
        packing.porosity()
    );
    for run in main {
        let pk = run.curve.peak_sample();
        body.push_str(&format!(
            "| {:.2} | {} | {} | {} | {:.2} | {} | {:.2} | {:.2} | {} | {} | {} | {:.0} |\n",
            100.0 * run.saturation,
            significant(run.curve.samples[0].cross_section, 4),
            significant(run.curve.strength, 4),
            significant(run.rumpf_k, 4),
            run.curve.strength / run.rumpf_k,
            significant(run.rumpf_eps, 4),
            run.curve.strength / run.rumpf_eps,
            pk.coordination,
            significant(pk.mean_bridge_force, 4),
            run.liquid.bridges,
            run.liquid.ruptured_at_once,
            run.wall_time_s
        ));
    }
    body.push_str("\nSpeed check (same packing):\n\n| speed [m/s] | peak [Pa] | inertial number | wall time [s] |\n|---|---|---|---|\n");
    for run in &speed_rows {
        body.push_str(&format!(
            "| {} | {} | {:.1e} | {:.0} |\n",
            run.velocity,
            significant(run.curve.strength, 4),
            inertial(run),
            run.wall_time_s
        ));
    }
    body.push_str(
        "\n![tensile curves](fig7/curves.svg)\n\n![strength](fig7/strength.svg)\n\n\
         Series: `fig7/strength.csv`, `fig7/curve_nu_*.csv`, `fig7/speed.csv`.\n",
    );
    body.push_str(&format!(
        "\nStudy wall time {:.0} s on 2 workers.\n",
        t0.elapsed().as_secs_f64()
    ));
    report.section(
        "Seed figure 7: REV tensile strength against saturation, and Rumpf",
        &body,
    );
    Ok(())
}
