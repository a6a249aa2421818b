//! The study machinery on tiny REVs (tens to hundreds of particles): a run through the
//! experiment runner gives the bits of the protocol sequenced by hand, and an energy-balance
//! run the bits of the conservative run stepped by hand; the job pool gives the sequential
//! results in job order and runs identical jobs once, the energy error of the conservative REV falls with the
//! time step as velocity Verlet's should, the other laws run, the helpers match hand
//! values, and the studies section writes its tables and plots (and figure 7's budget reads
//! the studies' runs in their order).

use caking_capillary::closed_form::WillettNumeric;
use caking_capillary::exact::YoungLaplace;
use caking_capillary::tabulated::TabulatedExact;
use caking_capillary::toroidal::Toroidal;
use caking_capillary::BridgeLaw;
use caking_engine::protocol::{
    distribute_liquid, equilibrate, tensile, EquilibrateOptions, Equilibrium, Layers, LiquidReport,
    TensileCurve, TensileOptions,
};
use caking_engine::{
    CapillaryParams, CapillaryStage, Composed, Coulomb, Domain, Formation, LinearSpringDashpot, Particles,
    Settings, Simulation, Sphere, Vec3, VolumeRule,
};
use caking_packing::Packing;
use caking_scene::seed::rev_tensile;
use caking_validation::fig7::{Fig7Config, NU_REF};
use caking_validation::fig7_budget::{Measured, StudyStrengths};
use caking_validation::report::Report;
use caking_validation::studies::{
    cheapest_within, critical_step, inertial_number, mean_std, run_energy, run_job, run_jobs, run_rev_on,
    sample_every, seed_packing, EnergySpec, Job, Law, Rest, RevSpec,
};
use caking_validation::studies_report::{studies_section, StudyConfig};
use rstest::rstest;

/// The seed REV's contact law and capillary stage type for bridge law `L`.
type Rev<L> = Simulation<Composed<LinearSpringDashpot, Coulomb>, CapillaryStage<L>>;

/// The seed's REV built by hand on the engine, the reference the runner is checked against:
/// the spheres and box of `packing` with the shipped scene's values (density, periodicity,
/// linear contact, friction with the scene's defaults K_t/K_n = 2/7 and tangential damping
/// ratio 1, surface tension, contact angle, condensation cut-off), bridges of `law` at
/// `saturation`, time step `dt`, one thread; `conservative` switches the dashpots and the
/// friction off.
fn build_rev<L: BridgeLaw>(
    packing: &Packing,
    law: L,
    saturation: f64,
    dt: f64,
    conservative: bool,
) -> Rev<L> {
    let seed = rev_tensile();
    let capillary = seed.capillary.expect("the seed's REV is wet");
    let friction = seed.friction.expect("the seed's REV has friction");
    let d = packing.domain();
    let domain = Domain::new(d.min, d.max, seed.domain.periodic.expect("given")).unwrap();
    let spheres: Vec<Sphere> = packing
        .centres()
        .iter()
        .zip(packing.radii())
        .map(|(c, &r)| Sphere::at_rest(Vec3::new(c[0], c[1], c[2]), r, seed.particles.density))
        .collect();
    let (normal_damping, mu, tangential_damping) = if conservative {
        (0.0, 0.0, 0.0)
    } else {
        (
            seed.contact.damping_ratio.expect("given"),
            friction.coefficient,
            friction.damping_ratio.unwrap_or(1.0),
        )
    };
    let contact = Composed {
        normal: LinearSpringDashpot::new(seed.contact.stiffness.expect("given"), normal_damping).unwrap(),
        tangential: Coulomb::new(
            mu,
            friction.stiffness_ratio.unwrap_or(2.0 / 7.0),
            tangential_damping,
        )
        .unwrap(),
    };
    let stage = CapillaryStage::new(
        law,
        CapillaryParams {
            surface_tension: capillary.surface_tension.expect("given"),
            contact_angle: capillary.contact_angle_deg.expect("given").to_radians(),
            formation: Formation::Condensation {
                cutoff_ratio: cutoff_ratio(),
            },
            volume: VolumeRule::Saturation(saturation),
            viscous_damping: 0.0,
        },
    )
    .unwrap();
    let settings = Settings::new(dt);
    Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        contact,
        stage,
        settings,
    )
    .unwrap()
}

/// The shipped scene's condensation cut-off over R.
fn cutoff_ratio() -> f64 {
    rev_tensile()
        .capillary
        .and_then(|c| c.cutoff_ratio)
        .expect("given")
}

fn spec(particles: usize, seed: u64, law: Law) -> RevSpec {
    RevSpec {
        particles,
        seed,
        saturation: 4.0 * NU_REF,
        velocity: 0.2,
        dt: 2.5e-9,
        law,
        max_displacement_ratio: 0.3,
        stop_below_fraction: None,
        rest: Rest::FixedLayers,
    }
}

/// The protocol sequenced by hand on a built REV, as the studies ran it before they went
/// through the experiment runner: liquid, layers, rest, pull.
fn by_hand<L: BridgeLaw>(
    mut sim: Rev<L>,
    packing: &Packing,
    s: &RevSpec,
) -> (LiquidReport, Equilibrium, TensileCurve, f64) {
    let liquid = distribute_liquid(&mut sim, s.saturation, cutoff_ratio()).unwrap();
    let layers = Layers::fix(&mut sim, 2.0 * packing.mean_radius()).unwrap();
    let eq = equilibrate(&mut sim, &EquilibrateOptions::default()).unwrap();
    let options = TensileOptions {
        velocity: s.velocity,
        max_displacement_ratio: s.max_displacement_ratio,
        stop_below_fraction: None,
        stop_window_ratio: 0.05,
        sample_every: sample_every(s),
    };
    let curve = tensile(&mut sim, &layers, &options, &mut |_| {}).unwrap();
    (liquid, eq, curve, sim.time_step_check().critical)
}

/// A study run goes through the experiment runner (the shipped scene with the spec's
/// packing, saturation, law, step and speed), as `caking run` runs a scene; the protocol
/// sequenced by hand on the REV built by hand ([`build_rev`], the studies' path before)
/// gives the same
/// liquid, equilibrium and curve, bit for bit, on a 200-particle REV. So figure 7 and the
/// studies, which call [`run_rev_on`], give the numbers they gave before.
#[rstest]
#[case(Law::Toroidal)]
#[case(Law::YoungLaplace)]
#[case(Law::Tabulated)]
#[case(Law::WillettNumeric)]
fn the_runner_gives_the_bits_of_the_protocol_sequenced_by_hand(#[case] law: Law) {
    let s = RevSpec {
        max_displacement_ratio: 0.1,
        ..spec(200, 11, law)
    };
    let packing = seed_packing(200, 11).unwrap();
    let ours = run_rev_on(&packing, &s, &mut |_| {}).unwrap();
    let theirs = match law {
        Law::Toroidal => by_hand(
            build_rev(&packing, Toroidal::boundary(), s.saturation, s.dt, false),
            &packing,
            &s,
        ),
        Law::YoungLaplace => by_hand(
            build_rev(&packing, YoungLaplace, s.saturation, s.dt, false),
            &packing,
            &s,
        ),
        Law::Tabulated => {
            let law = TabulatedExact::shared().clone();
            by_hand(build_rev(&packing, law, s.saturation, s.dt, false), &packing, &s)
        }
        Law::WillettNumeric => by_hand(
            build_rev(&packing, WillettNumeric, s.saturation, s.dt, false),
            &packing,
            &s,
        ),
    };
    assert!(ours.curve.samples.len() > 5);
    assert_eq!(ours.liquid, theirs.0);
    assert_eq!(ours.equilibrium, theirs.1);
    assert_eq!(ours.curve, theirs.2);
    assert_eq!(ours.critical_dt, theirs.3);
}

/// The energy balance of `spec` stepped by hand on the conservative REV built by hand (the
/// studies' path before they went through the runner): liquid, then steps with the
/// capillary work summed per step as (F_old + F_new) / 2 . dx. Returns (critical step,
/// initial energy, work, kinetic and elastic energy at the end, largest and final relative
/// error, ruptures).
fn energy_by_hand(spec: &EnergySpec) -> (f64, f64, f64, f64, f64, f64, f64, u64) {
    let packing = seed_packing(spec.particles, spec.seed).unwrap();
    let mut sim = build_rev(&packing, Toroidal::boundary(), spec.saturation, spec.dt, true);
    distribute_liquid(&mut sim, spec.saturation, cutoff_ratio()).unwrap();
    let forces = |sim: &Rev<Toroidal>| -> Vec<Vec3> { sim.capillary_forces() };
    let ruptures0 = sim.wetting().ruptures();
    let o = sim.observe();
    let initial = o.kinetic_energy + o.elastic_energy;
    let (mut work, mut max_rel) = (0.0, 0.0f64);
    let mut f_old = forces(&sim);
    let steps = (spec.duration / spec.dt).round() as u64;
    for step in 1..=steps {
        let x_old = sim.particles.position.clone();
        sim.advance().unwrap();
        let f_new = forces(&sim);
        for i in 0..sim.particles.len() {
            let dx = sim.domain().min_image(sim.particles.position[i] - x_old[i]);
            work += 0.5 * (f_old[i] + f_new[i]).dot(dx);
        }
        f_old = f_new;
        if (step % 10 == 0 || step == steps) && work > 0.0 {
            let o = sim.observe();
            max_rel = max_rel.max((initial + work - o.kinetic_energy - o.elastic_energy).abs() / work);
        }
    }
    let o = sim.observe();
    let err = (initial + work - o.kinetic_energy - o.elastic_energy).abs();
    (
        sim.time_step_check().critical,
        initial,
        work,
        o.kinetic_energy,
        o.elastic_energy,
        max_rel,
        err / work,
        sim.wetting().ruptures() - ruptures0,
    )
}

/// An energy-balance run goes through the experiment runner (the shipped scene with the
/// dashpots and the friction off, the liquid, then plain steps, the work summed by an
/// observer); the run stepped by hand on the REV built by hand gives the same energies,
/// errors and ruptures, bit for bit, on a 40-particle REV whose bridges rupture.
#[test]
fn the_runner_gives_the_bits_of_the_energy_balance_stepped_by_hand() {
    let spec = EnergySpec {
        particles: 40,
        seed: 4,
        saturation: 4.0 * NU_REF,
        dt: 1e-8,
        duration: 20.0 * critical_step(),
    };
    let ours = run_energy(&spec).unwrap();
    let theirs = energy_by_hand(&spec);
    assert!(theirs.7 > 0, "the case has ruptures");
    assert!(ours.work_capillary > 0.0);
    assert_eq!(
        (
            ours.critical_dt,
            ours.initial,
            ours.work_capillary,
            ours.kinetic,
            ours.elastic,
            ours.max_relative_error,
            ours.final_relative_error,
            ours.ruptures
        ),
        theirs
    );
}

/// The pool returns what sequential runs give, in job order, and a repeated job is the same
/// outcome (run once).
#[test]
fn job_pool_matches_sequential_runs_in_order() {
    let jobs = vec![
        Job::Rev(spec(40, 1, Law::Toroidal)),
        Job::Rev(spec(50, 2, Law::Toroidal)),
        Job::Rev(spec(40, 1, Law::Toroidal)),
        Job::Energy(EnergySpec {
            particles: 40,
            seed: 1,
            saturation: 4.0 * NU_REF,
            dt: 2.5e-9,
            duration: 5.0 * critical_step(),
        }),
    ];
    let pooled = run_jobs(&jobs, 2, false).unwrap();
    assert_eq!(pooled.len(), 4);
    for (job, out) in jobs.iter().zip(&pooled) {
        let alone = run_job(job).unwrap();
        match (alone.rev(), out.rev()) {
            (Some(a), Some(b)) => {
                assert_eq!(a.spec, b.spec);
                assert_eq!(a.strength(), b.strength());
                assert_eq!(a.steps, b.steps);
            }
            (None, None) => {
                let (a, b) = (alone.energy().unwrap(), out.energy().unwrap());
                assert_eq!(a.work_capillary, b.work_capillary);
            }
            _ => panic!("outcome kind differs from its job"),
        }
    }
    // The repeated job is the first job's outcome (same wall time: run once).
    assert_eq!(
        pooled[0].rev().unwrap().wall_time_s,
        pooled[2].rev().unwrap().wall_time_s
    );
}

/// A free REV with nothing dissipating conserves KE + E_elastic - W_capillary up to the
/// integrator's error, which falls as the step shrinks (velocity Verlet: second order).
#[test]
fn energy_error_of_the_conservative_rev_falls_with_the_step() {
    let run = |dt: f64| {
        run_energy(&EnergySpec {
            particles: 40,
            seed: 4,
            saturation: 4.0 * NU_REF,
            dt,
            duration: 20.0 * critical_step(),
        })
        .unwrap()
    };
    let (coarse, fine) = (run(1e-8), run(2.5e-9));
    // The bridges did work (the spheres were pulled together).
    assert!(coarse.work_capillary > 0.0 && fine.work_capillary > 0.0);
    // At 0.04 of the critical step the balance closes to well under 1 % (velocity Verlet's
    // error ~ (omega dt)^2 / 8 ~ 2e-3 of the energy in a contact, far less on average).
    assert!(fine.max_relative_error < 1e-2, "{}", fine.max_relative_error);
    // Four times the step: second order gives 16x the error; rupture steps add a first-order
    // part, so only a factor 2 is asked.
    assert!(
        coarse.max_relative_error > 2.0 * fine.max_relative_error,
        "{} vs {}",
        coarse.max_relative_error,
        fine.max_relative_error
    );
}

/// The three other laws of the bridge-law study run on the same tiny REV and give a finite,
/// positive strength different from the toroidal one.
#[rstest]
#[case(Law::YoungLaplace)]
#[case(Law::Tabulated)]
#[case(Law::WillettNumeric)]
fn other_laws_run_on_the_same_rev(#[case] law: Law) {
    let packing = seed_packing(40, 11).unwrap();
    let tor = run_rev_on(&packing, &spec(40, 11, Law::Toroidal), &mut |_| {}).unwrap();
    let other = run_rev_on(&packing, &spec(40, 11, law), &mut |_| {}).unwrap();
    assert!(other.strength().is_finite() && other.strength() > 0.0);
    assert_ne!(other.strength(), tor.strength());
    assert_eq!(other.liquid.bridges, tor.liquid.bridges);
}

#[test]
fn critical_step_and_inertial_number_match_hand_values() {
    // pi sqrt(m / 2 / K), m = 1500 x 4/3 pi (2.285e-6)^3 = 7.4964e-14 kg, K = 100 N/m:
    // pi sqrt(3.7482e-16) = 6.0822e-8 s (by hand, 5 figures).
    assert!((critical_step() / 6.0822e-8 - 1.0).abs() < 1e-4);
    let packing = seed_packing(40, 1).unwrap();
    let sim = build_rev(&packing, Toroidal::boundary(), NU_REF, 2.5e-9, false);
    // The engine computes the same formula: rounding only.
    assert!((sim.time_step_check().critical / critical_step() - 1.0).abs() < 1e-12);
    // I = (v / H) d sqrt(rho / sigma): 0.1 m/s, H = 1e-4 m, d = 4.57e-6 m, rho = 1500,
    // sigma = 1.5e4 Pa: 1e3 x 4.57e-6 x 0.31623 = 1.4452e-3.
    assert!((inertial_number(0.1, 1e-4, 1500.0, 1.5e4) / 1.4452e-3 - 1.0).abs() < 1e-4);
}

#[rstest]
#[case(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0], 5.0, 2.138_089_935)] // sqrt(32 / 7)
#[case(&[3.0], 3.0, 0.0)]
#[case(&[1.0, 3.0], 2.0, std::f64::consts::SQRT_2)]
fn mean_and_sample_std(#[case] v: &[f64], #[case] mean: f64, #[case] std: f64) {
    let (m, s) = mean_std(v);
    // Hand values to 10 figures.
    assert!((m - mean).abs() < 1e-9 && (s - std).abs() < 1e-9, "{m} {s}");
}

#[rstest]
// (cost, value), reference 100, 2 %: the cheapest within 2 % is the 98.5 at cost 2.
#[case(&[(8.0, 100.0), (4.0, 101.0), (2.0, 98.5), (1.0, 90.0)], Some(2))]
#[case(&[(1.0, 90.0), (2.0, 110.0)], None)]
#[case(&[(3.0, 102.0), (3.5, 100.0)], Some(0))] // exactly 2 % counts
fn cheapest_within_two_percent(#[case] options: &[(f64, f64)], #[case] expected: Option<usize>) {
    assert_eq!(cheapest_within(options, 100.0, 0.02), expected);
}

/// The studies section on tiny REVs writes its four tables and plots and the defaults'
/// justification.
#[test]
fn studies_section_writes_tables_plots_and_defaults() {
    let cfg = StudyConfig {
        saturation: 4.0 * NU_REF,
        seed: 7,
        speed_particles: 40,
        speeds: vec![0.05, 0.1, 0.4],
        speed_max_displacement_ratio: 0.2,
        dt_factors: vec![0.5, 1.0, 2.0],
        energy_dt_factors: vec![1.0, 2.0],
        particles: 40,
        energy_particles: 40,
        energy_critical_steps: 5.0,
        law_saturations: vec![NU_REF, 4.0 * NU_REF],
        sizes: vec![(40, 2), (60, 2)],
    };
    let jobs = cfg.jobs();
    assert_eq!(jobs.len(), 3 + 3 + 2 + Law::ALL.len() * 2 + 4);
    let outcomes = run_jobs(&jobs, 2, false).unwrap();
    let dir = std::env::temp_dir().join(format!("caking-studies-test-{}", std::process::id()));
    let mut report = Report::default();
    // Figure 7 at the study's smaller size: the size check judges it.
    let fig7 = Fig7Config {
        particles: 40,
        ..Fig7Config::quick()
    };
    studies_section(&dir, &mut report, (&cfg, &fig7), &outcomes).unwrap();
    // Figure 7's budget reads each study's tensile runs, in the order of its jobs.
    let strengths = StudyStrengths::from_outcomes(&cfg.split(&outcomes).unwrap());
    let jobs_of = |m: &[Measured]| m.iter().map(|m| Job::Rev(m.spec.clone())).collect::<Vec<_>>();
    assert_eq!(jobs_of(&strengths.speed), cfg.speed_jobs());
    assert_eq!(jobs_of(&strengths.dt), cfg.dt_jobs()[..cfg.dt_factors.len()]);
    assert_eq!(jobs_of(&strengths.law), cfg.law_jobs());
    assert_eq!(jobs_of(&strengths.size), cfg.size_jobs());
    let size_start = jobs.len() - strengths.size.len();
    for (k, m) in strengths.size.iter().enumerate() {
        assert_eq!(m.strength, outcomes[size_start + k].rev().unwrap().strength());
    }
    for f in [
        "speed.csv",
        "speed.svg",
        "timestep.csv",
        "timestep.svg",
        "laws.csv",
        "laws.svg",
        "size.csv",
        "size.svg",
    ] {
        assert!(std::fs::metadata(dir.join("studies").join(f)).is_ok(), "{f}");
    }
    let size = std::fs::read_to_string(dir.join("studies/size.csv")).unwrap();
    // Header and one row per size.
    assert_eq!(size.lines().count(), 3);
    let report_path = dir.join("REPORT.md");
    report.write(&report_path, "test").unwrap();
    let md = std::fs::read_to_string(&report_path).unwrap();
    assert!(md.contains("### Wall speed") && md.contains("### The defaults"));
    // The default speed (0.1 m/s) and step are in this study, so their checks are made.
    assert!(md.contains("studies: default speed") && md.contains("studies: default dt"));
    assert!(md.contains("studies: figure 7's size 40 is at least the cheapest size"));
    // At the speed study's default speed, its departure is the speed term of the defaults' sum.
    assert!(["+", "-"]
        .iter()
        .any(|sign| md.contains(&format!("If the departures simply added (speed {sign}"))));
    // A figure 7 at another speed (the seed REV's 0.025 m/s) has its own speed check: the
    // speed study's departure at 0.1 m/s is not its term.
    let slower = Fig7Config {
        velocity: 0.025,
        ..fig7.clone()
    };
    let mut report = Report::default();
    studies_section(&dir, &mut report, (&cfg, &slower), &outcomes).unwrap();
    report.write(&report_path, "test").unwrap();
    let md = std::fs::read_to_string(&report_path).unwrap();
    assert!(
        md.contains("(speed at figure 7's 0.025 m/s: its own check, not added, time step"),
        "{md}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
