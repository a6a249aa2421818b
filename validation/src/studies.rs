//! REV runs for figure 7 and the four accuracy/cost studies: a run is a
//! [`RevSpec`] (packing size and seed, saturation, wall speed, time step, bridge law), an
//! energy-balance check is an [`EnergySpec`]; [`run_jobs`] runs a list of them on worker
//! threads (each simulation single-threaded, independent runs in parallel: the efficient
//! use of a few cores), longest first, identical jobs once.
//!
//! A tensile run is the seed's REV scene ([`caking_scene::seed::rev_tensile`], the shipped
//! `scenes/rev-tensile.toml`: seed section 3.2, physics.md sections 6-7) with the spec's
//! packing, saturation, bridge law, time step and speed ([`rev_scene`]), run through the
//! experiment runner as `caking run` runs it (a test checks the same bits as the protocol
//! sequenced by hand). An energy-balance run is the same scene with the dashpots and the
//! friction off and plain steps after the liquid phase ([`energy_scene`]), run through the
//! runner with an observer that integrates the capillary work step by step (a test checks
//! the same bits as the run sequenced by hand).
//!
//! The studies themselves (tables, plots, the choice of defaults) are in
//! [`crate::studies_report`].

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{Context, Result};
use caking_engine::protocol::{Equilibrium, LiquidReport, StressSample, TensileCurve};
use caking_engine::{Domain, Dynamics, Vec3};
use caking_packing::{pack, PackRequest, Packing, SizeDistribution};
use caking_scene::experiment::{Experiment, Observer};
use caking_scene::file::{
    FrictionTable, OutputTable, PackingTable, PhaseTable, RunTable, SceneFile, SphereTable,
};
use caking_scene::seed::rev_tensile;

/// The seed REV's packing table (the shipped scene's).
fn seed_packing_table() -> PackingTable {
    rev_tensile()
        .particles
        .packing
        .expect("the seed's REV is a generated packing")
}

/// The seed's particle radius [m] (section 3.2), as the shipped REV scene gives it.
pub fn radius() -> f64 {
    seed_packing_table().radius.expect("the seed's REV is monosized")
}

/// The seed's porosity [-], as the shipped REV scene gives it.
pub fn porosity() -> f64 {
    seed_packing_table().porosity
}

/// The bridge law of a run (the four of the bridge-law study).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Law {
    /// The seed's toroidal model, boundary force (seed eqs. 1-4).
    Toroidal,
    /// The exact Young-Laplace bridge itself ([`caking_capillary::exact`]), each bridge's
    /// force from its prepared interpolant of the exact solution.
    YoungLaplace,
    /// The exact Young-Laplace bridge, tabulated and interpolated
    /// ([`caking_capillary::tabulated`]).
    Tabulated,
    /// Willett et al. (2000) numeric fit with Willett's rupture gap, as YADE computes it.
    WillettNumeric,
}

impl Law {
    /// The four laws, in the order the report lists them (the toroidal law first: the
    /// others are compared with it).
    pub const ALL: [Law; 4] = [
        Law::Toroidal,
        Law::YoungLaplace,
        Law::Tabulated,
        Law::WillettNumeric,
    ];

    /// Name as in [`caking_capillary::LawKind`].
    pub fn name(self) -> &'static str {
        match self {
            Law::Toroidal => "toroidal",
            Law::YoungLaplace => "young-laplace",
            Law::Tabulated => "tabulated",
            Law::WillettNumeric => "willett-numeric",
        }
    }
}

/// How the REV comes to rest before the pull.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Rest {
    /// Between its two boundary layers, held fixed while it rests (the seed's REV "placed
    /// between two walls"; the shipped scene's fix_layers phase): its capillary contraction
    /// pulls on the layers, so the pull starts in tension.
    #[default]
    FixedLayers,
    /// Free: the REV rests with nothing held and contracts (no fix_layers phase); the
    /// layers are fixed only when the pull starts, so it starts free of stress.
    FreeLayers,
}

/// One REV pulled once: packing, liquid, numerics.
#[derive(Debug, Clone, PartialEq)]
pub struct RevSpec {
    /// Particles.
    pub particles: usize,
    /// Packing seed.
    pub seed: u64,
    /// Saturation degree nu [-].
    pub saturation: f64,
    /// Top-layer speed [m/s].
    pub velocity: f64,
    /// Time step [s].
    pub dt: f64,
    /// Bridge law.
    pub law: Law,
    /// End of the pull, displacement over R [-].
    pub max_displacement_ratio: f64,
    /// End earlier once softened below this fraction of the peak for 0.05 R
    /// ([`caking_engine::protocol::TensileOptions::stop_below_fraction`]).
    pub stop_below_fraction: Option<f64>,
    /// How the REV rests before the pull.
    pub rest: Rest,
}

/// Steps the equilibration of the seed's REV takes at dt = 2.5e-9 s (measured on 1 000
/// particles: about 2 500); used to order the jobs, longest first, and for the estimates.
const EQUILIBRATION_STEPS_AT_REF_DT: f64 = 2500.0;
/// The time step of that estimate [s].
const REF_DT: f64 = 2.5e-9;

impl RevSpec {
    /// Estimated particle-steps of the run (equilibration + pull), for scheduling and for
    /// the `--full` time estimate.
    pub fn estimated_cost(&self) -> f64 {
        let pull = self.max_displacement_ratio * radius() / (self.velocity * self.dt);
        let eq = EQUILIBRATION_STEPS_AT_REF_DT * REF_DT / self.dt;
        self.particles as f64 * (pull + eq)
    }
}

/// A conservative run of a free REV (no layers, no damping, no friction, no quench) for
/// the energy error of the time step: the bridges pull the spheres together and the
/// contacts bounce them, with nothing dissipated, so KE + E_elastic - W_capillary must stay
/// at its initial value; what it gains or loses is the integrator's error.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergySpec {
    /// Particles.
    pub particles: usize,
    /// Packing seed.
    pub seed: u64,
    /// Saturation degree nu [-].
    pub saturation: f64,
    /// Time step [s].
    pub dt: f64,
    /// Simulated time [s].
    pub duration: f64,
}

impl EnergySpec {
    /// Estimated particle-steps.
    pub fn estimated_cost(&self) -> f64 {
        self.particles as f64 * self.duration / self.dt
    }
}

/// A job of [`run_jobs`].
#[derive(Debug, Clone, PartialEq)]
pub enum Job {
    /// A tensile run.
    Rev(RevSpec),
    /// An energy-balance run.
    Energy(EnergySpec),
}

impl Job {
    /// Estimated particle-steps.
    pub fn estimated_cost(&self) -> f64 {
        match self {
            Job::Rev(s) => s.estimated_cost(),
            Job::Energy(s) => s.estimated_cost(),
        }
    }
}

/// What a tensile run gave.
#[derive(Debug, Clone)]
pub struct RevOutcome {
    /// The run.
    pub spec: RevSpec,
    /// Porosity of the packing's box [-].
    pub porosity: f64,
    /// Box height [m].
    pub height: f64,
    /// Critical time step pi sqrt(m*/K) of the simulation [s].
    pub critical_dt: f64,
    /// Liquid distribution.
    pub liquid: LiquidReport,
    /// Equilibration.
    pub equilibrium: Equilibrium,
    /// The curve.
    pub curve: TensileCurve,
    /// Rumpf, k form, with k and F at the peak [Pa] ([`crate::rumpf::strength_k`]).
    pub rumpf_k: f64,
    /// Rumpf, eps form, with F at the peak [Pa] ([`crate::rumpf::strength_eps`]).
    pub rumpf_eps: f64,
    /// Wall-clock time of build + distribute + equilibrate + pull [s] (one thread).
    pub wall_time_s: f64,
    /// Steps of equilibration + pull.
    pub steps: u64,
}

impl RevOutcome {
    /// Strength: the peak cross-section stress [Pa].
    pub fn strength(&self) -> f64 {
        self.curve.strength
    }

    /// Inertial number of the pull, I = (v / H) d sqrt(rho / sigma) (GDR MiDi 2004) with
    /// the strain rate v / H of the box height H, d = 2 R and sigma the strength; I << 1e-3
    /// is the quasi-static regime.
    pub fn inertial_number(&self) -> f64 {
        inertial_number(
            self.spec.velocity,
            self.height,
            rev_tensile().particles.density,
            self.strength(),
        )
    }
}

/// I = (v / H) d sqrt(rho / sigma), d = 2 [`radius`] (GDR MiDi 2004); `sigma` clamped to
/// 1e-30 Pa so that a zero strength gives a large, finite number.
pub fn inertial_number(velocity: f64, height: f64, density: f64, sigma: f64) -> f64 {
    velocity / height * 2.0 * radius() * (density / sigma.max(1e-30)).sqrt()
}

/// What an energy-balance run gave.
#[derive(Debug, Clone)]
pub struct EnergyOutcome {
    /// The run.
    pub spec: EnergySpec,
    /// Critical time step [s].
    pub critical_dt: f64,
    /// Kinetic + elastic energy at the start [J].
    pub initial: f64,
    /// Work of the capillary forces, trapezoidal per step [J].
    pub work_capillary: f64,
    /// Kinetic energy at the end [J].
    pub kinetic: f64,
    /// Elastic energy at the end [J].
    pub elastic: f64,
    /// Largest |E_0 + W - KE - E_el| over the run, sampled every 10 steps, over W at that
    /// time [-].
    pub max_relative_error: f64,
    /// The same at the end [-].
    pub final_relative_error: f64,
    /// Bridges that ruptured during the run.
    pub ruptures: u64,
    /// Wall-clock time [s].
    pub wall_time_s: f64,
}

/// What a job gave.
#[derive(Debug, Clone)]
pub enum Outcome {
    /// A tensile run.
    Rev(Box<RevOutcome>),
    /// An energy-balance run.
    Energy(EnergyOutcome),
}

impl Outcome {
    /// The tensile run, if it is one.
    pub fn rev(&self) -> Option<&RevOutcome> {
        match self {
            Outcome::Rev(r) => Some(r),
            Outcome::Energy(_) => None,
        }
    }

    /// The energy run, if it is one.
    pub fn energy(&self) -> Option<&EnergyOutcome> {
        match self {
            Outcome::Energy(e) => Some(e),
            Outcome::Rev(_) => None,
        }
    }

    /// Wall-clock time [s].
    pub fn wall_time_s(&self) -> f64 {
        match self {
            Outcome::Rev(r) => r.wall_time_s,
            Outcome::Energy(e) => e.wall_time_s,
        }
    }
}

/// The critical time step of the seed's REV, pi sqrt(m*/K_n) with m* = m / 2 the reduced
/// mass of two equal spheres of [`radius`] and the shipped scene's density and stiffness
/// (physics.md section 6; what `Simulation::time_step_check` reports) [s].
pub fn critical_step() -> f64 {
    let seed = rev_tensile();
    let stiffness = seed.contact.stiffness.expect("the seed's contact is linear");
    let m = seed.particles.density * 4.0 / 3.0 * std::f64::consts::PI * radius().powi(3);
    std::f64::consts::PI * (0.5 * m / stiffness).sqrt()
}

/// Steps between two samples of the tensile curve: one sample per [`SAMPLE_SPACING_RATIO`]
/// R of displacement, at least every step, at most every 5 000 steps. The spacing does not
/// depend on where the pull ends, so two runs that differ only in their end have the same
/// samples up to the shorter end.
pub fn sample_every(spec: &RevSpec) -> u64 {
    let steps = SAMPLE_SPACING_RATIO * radius() / (spec.velocity * spec.dt);
    (steps.round() as u64).clamp(1, 5000)
}

/// Displacement between two samples of a curve, over R (0.002: 300 samples over 0.6 R).
pub const SAMPLE_SPACING_RATIO: f64 = 0.002;

/// A packing of the seed's spheres at the seed's porosity, periodic in x and y, walled in z.
pub fn seed_packing(particles: usize, seed: u64) -> Result<Packing> {
    let request = PackRequest {
        count: particles,
        porosity: porosity(),
        sizes: SizeDistribution::Mono { radius: radius() },
        periodic: [true, true, false],
        seed,
    };
    let (p, _) = pack(&request, &mut |_| {}).context("packing the REV")?;
    Ok(p)
}

/// The seed's REV ([`caking_scene::seed::rev_tensile`], the shipped scene) with the spheres
/// and box of `packing`, time step `dt`, one thread.
fn seed_scene_on(packing: &Packing, dt: f64) -> SceneFile {
    let mut f = rev_tensile();
    f.simulation.dt = dt;
    f.simulation.threads = Some(1);
    let d = packing.domain();
    f.domain.min = Some(d.min.to_array());
    f.domain.max = Some(d.max.to_array());
    f.particles.packing = None;
    f.particles.spheres = Some(
        packing
            .centres()
            .iter()
            .zip(packing.radii())
            .map(|(&position, &radius)| SphereTable {
                position,
                radius,
                velocity: None,
            })
            .collect(),
    );
    f
}

/// The scene of a tensile spec on `packing`: the seed's REV ([`caking_scene::seed::rev_tensile`],
/// the shipped scene) with the packing's spheres and box, the spec's saturation, law, time
/// step, speed, end and sampling.
pub fn rev_scene(packing: &Packing, spec: &RevSpec) -> SceneFile {
    let mut f = seed_scene_on(packing, spec.dt);
    if let Some(c) = f.capillary.as_mut() {
        c.law = spec.law.name().to_string();
    }
    if let Some(l) = f.distribute_liquid_mut() {
        l.saturation = Some(spec.saturation);
        l.humidity = None;
    }
    if let Some(t) = f.tensile_mut() {
        t.velocity = spec.velocity;
        t.displacement_radii = spec.max_displacement_ratio;
        t.sample_every = Some(sample_every(spec));
        t.stop_below_fraction = spec.stop_below_fraction;
        t.stop_window_radii = None;
    }
    if spec.rest == Rest::FreeLayers {
        // The fix_layers phase goes; its layers are fixed when the pull starts.
        let mut thickness = None;
        f.phases.retain(|p| match p {
            PhaseTable::FixLayers(l) => {
                thickness = Some(l.layer_thickness_radii.unwrap_or(2.0));
                false
            }
            _ => true,
        });
        if let Some(t) = f.tensile_mut() {
            t.layer_thickness_radii = thickness;
        }
    }
    f
}

/// The experiment runner's observer of a study run: the displacement of every sample.
struct Progress<'a>(&'a mut dyn FnMut(f64));

impl Observer for Progress<'_> {
    fn tensile_sample(&mut self, sample: &StressSample) {
        (self.0)(sample.displacement_ratio);
    }
}

/// Runs one tensile spec on `packing` (which must be `seed_packing(spec.particles,
/// spec.seed)`; passed in so that callers can share it) through the experiment runner, as
/// `caking run` runs a scene; `progress` gets the displacement over R of every sample.
pub fn run_rev_on(packing: &Packing, spec: &RevSpec, progress: &mut dyn FnMut(f64)) -> Result<RevOutcome> {
    let t = Instant::now();
    let name = std::path::Path::new("study-rev.toml");
    let scene = caking_scene::seed::lower_value(name, std::path::Path::new("."), &rev_scene(packing, spec))?;
    let mut experiment = Experiment::new(&scene, Some(1))?;
    let outcome = experiment.run(&mut Progress(progress))?;
    let sim = experiment.sim();
    let (Some(liquid), Some(equilibrium), Some(tensile)) =
        (outcome.state.liquid, outcome.state.equilibrium, outcome.tensile)
    else {
        anyhow::bail!("the REV scene has a liquid, an equilibrate and a tensile phase");
    };
    let curve = tensile.curve;
    let r = packing.mean_radius();
    let pk = curve.peak_sample();
    let porosity = packing.porosity();
    let rumpf_k = crate::rumpf::strength_k(porosity, pk.coordination, pk.mean_bridge_force, 2.0 * r)?;
    let rumpf_eps = crate::rumpf::strength_eps(porosity, pk.mean_bridge_force, 2.0 * r)?;
    Ok(RevOutcome {
        spec: spec.clone(),
        porosity,
        height: packing.domain().lengths()[2],
        critical_dt: sim.time_step_check().critical,
        liquid,
        equilibrium,
        curve,
        rumpf_k,
        rumpf_eps,
        wall_time_s: t.elapsed().as_secs_f64(),
        steps: outcome.steps,
    })
}

/// Packs and runs one tensile spec.
pub fn run_rev(spec: &RevSpec, progress: &mut dyn FnMut(f64)) -> Result<RevOutcome> {
    let packing = seed_packing(spec.particles, spec.seed)?;
    run_rev_on(&packing, spec, progress)
}

/// The scene of an energy-balance spec on `packing`: the seed's REV with the packing, the
/// spec's step and saturation (toroidal bridges), the dashpots and the friction off (normal
/// and tangential damping ratios 0, friction coefficient 0), then plain steps for the
/// spec's duration with a series row after every step (where the work is summed).
pub fn energy_scene(packing: &Packing, spec: &EnergySpec) -> SceneFile {
    let mut f = seed_scene_on(packing, spec.dt);
    f.contact.damping_ratio = Some(0.0);
    f.friction = Some(FrictionTable {
        coefficient: 0.0,
        stiffness_ratio: None,
        damping_ratio: Some(0.0),
    });
    if let Some(c) = f.capillary.as_mut() {
        c.law = "toroidal".into();
    }
    f.phases.retain(|p| matches!(p, PhaseTable::DistributeLiquid(_)));
    if let Some(l) = f.distribute_liquid_mut() {
        l.saturation = Some(spec.saturation);
        l.humidity = None;
    }
    f.phases.push(PhaseTable::Run(RunTable {
        steps: energy_steps(spec),
    }));
    f.output = Some(OutputTable {
        csv_every: Some(1),
        vtk_every: None,
        checkpoint_every: None,
    });
    f
}

/// Steps of an energy-balance run: its duration over its step, rounded.
fn energy_steps(spec: &EnergySpec) -> u64 {
    (spec.duration / spec.dt).round() as u64
}

/// The experiment runner's observer of an energy-balance run: from the state after the
/// liquid phase (the last row of that phase), the capillary work summed per step as
/// (F_old + F_new) / 2 . dx (trapezoidal, the integrator's order), dx the minimum-image
/// displacement of the step; the balance's relative error sampled every 10 steps and at the
/// last.
struct EnergyBalance {
    domain: Domain,
    steps: u64,
    /// Kinetic + elastic energy after the liquid phase [J].
    initial: f64,
    /// Live bridges after the liquid phase.
    bridges: usize,
    first_step: u64,
    position: Vec<Vec3>,
    capillary: Vec<Vec3>,
    work: f64,
    max_relative_error: f64,
}

impl EnergyBalance {
    fn new(domain: Domain, steps: u64) -> Self {
        EnergyBalance {
            domain,
            steps,
            initial: 0.0,
            bridges: 0,
            first_step: 0,
            position: Vec::new(),
            capillary: Vec::new(),
            work: 0.0,
            max_relative_error: 0.0,
        }
    }

    /// |E_0 + W - KE - E_el| of the state `sim` [J].
    fn error(&self, sim: &dyn Dynamics) -> f64 {
        let o = sim.observe();
        (self.initial + self.work - o.kinetic_energy - o.elastic_energy).abs()
    }
}

impl Observer for EnergyBalance {
    // `u64::is_multiple_of` needs Rust 1.87; the workspace's rust-version is 1.85.
    #[allow(clippy::manual_is_multiple_of)]
    fn series(&mut self, sim: &dyn Dynamics, phase: &str) -> Result<(), String> {
        if phase == "distribute_liquid" {
            // Before and after the liquid phase: the row after it is the start.
            let o = sim.observe();
            self.initial = o.kinetic_energy + o.elastic_energy;
            self.bridges = sim.bridges().len();
            self.first_step = sim.step();
            self.position = sim.particles().position.clone();
            self.capillary = sim.capillary_forces();
            return Ok(());
        }
        let position = &sim.particles().position;
        let capillary = sim.capillary_forces();
        for i in 0..position.len() {
            let dx = self.domain.min_image(position[i] - self.position[i]);
            self.work += 0.5 * (self.capillary[i] + capillary[i]).dot(dx);
        }
        self.position.clone_from(position);
        self.capillary = capillary;
        let step = sim.step() - self.first_step;
        if (step % 10 == 0 || step == self.steps) && self.work > 0.0 {
            self.max_relative_error = self.max_relative_error.max(self.error(sim) / self.work);
        }
        Ok(())
    }
}

/// The energy-balance run of `spec` (toroidal bridges; [`energy_scene`]) through the
/// experiment runner: E_0 + W_capillary - KE - E_elastic with W summed per step by the
/// observer ([`EnergyBalance`]). Bridges form by condensation only at the liquid phase, so
/// the ruptures are the bridges lost since. The engine's own account (`[simulation]
/// energy`) is not used: it starts at construction, before the liquid phase places the
/// bridges.
pub fn run_energy(spec: &EnergySpec) -> Result<EnergyOutcome> {
    let t = Instant::now();
    let packing = seed_packing(spec.particles, spec.seed)?;
    let name = std::path::Path::new("study-energy.toml");
    let scene =
        caking_scene::seed::lower_value(name, std::path::Path::new("."), &energy_scene(&packing, spec))?;
    let mut experiment = Experiment::new(&scene, Some(1))?;
    let mut balance = EnergyBalance::new(scene.domain, energy_steps(spec));
    experiment.run(&mut balance)?;
    let sim = experiment.sim().as_dynamics();
    let o = sim.observe();
    let work = balance.work;
    let err = balance.error(sim);
    Ok(EnergyOutcome {
        spec: spec.clone(),
        critical_dt: sim.time_step_check().critical,
        initial: balance.initial,
        work_capillary: work,
        kinetic: o.kinetic_energy,
        elastic: o.elastic_energy,
        max_relative_error: balance.max_relative_error,
        final_relative_error: if work > 0.0 { err / work } else { f64::INFINITY },
        ruptures: balance
            .bridges
            .checked_sub(sim.bridges().len())
            .context("bridges formed after the liquid phase (condensation forms them only there)")?
            as u64,
        wall_time_s: t.elapsed().as_secs_f64(),
    })
}

/// Runs one job.
pub fn run_job(job: &Job) -> Result<Outcome> {
    Ok(match job {
        Job::Rev(s) => Outcome::Rev(Box::new(run_rev(s, &mut |_| {})?)),
        Job::Energy(s) => Outcome::Energy(run_energy(s)?),
    })
}

/// Runs longer than this many particle-steps (about 15 minutes on one quiet core) report
/// the start of their pull and then their progress every 0.05 R of displacement or every
/// 10 minutes, when logging.
pub const LONG_RUN_COST: f64 = 9e8;

/// [`run_job`], with progress lines on stderr for long runs when `log`.
fn run_job_logged(job: &Job, log: bool) -> Result<Outcome> {
    match job {
        Job::Rev(s) if log && s.estimated_cost() > LONG_RUN_COST => {
            let t = Instant::now();
            let name = describe(job);
            let (mut next, mut last) = (0.0, 0.0);
            let run = run_rev(s, &mut |d| {
                let now = t.elapsed().as_secs_f64();
                if d >= next || now - last >= 600.0 {
                    eprintln!(
                        "    {name}: {}d/R = {d:.4} after {now:.0} s",
                        if d == 0.0 { "equilibrated, pulling; " } else { "" }
                    );
                    while next <= d {
                        next += 0.05;
                    }
                    last = now;
                }
            })?;
            Ok(Outcome::Rev(Box::new(run)))
        }
        _ => run_job(job),
    }
}

/// One line naming a job, for the log.
pub fn describe(job: &Job) -> String {
    match job {
        Job::Rev(s) => format!(
            "{} particles seed {} nu {:.4} v {:e} m/s dt {:e} s {}",
            s.particles,
            s.seed,
            s.saturation,
            s.velocity,
            s.dt,
            s.law.name()
        ),
        Job::Energy(s) => format!(
            "energy balance {} particles nu {:.4} dt {:e} s for {:e} s",
            s.particles, s.saturation, s.dt, s.duration
        ),
    }
}

/// Runs `jobs` on `workers` threads, each job single-threaded, the costliest first
/// ([`Job::estimated_cost`]), identical jobs once; the outcomes come back in the order of
/// `jobs`. With `log`, a line per finished job goes to stderr. The first error ends the
/// pool (the jobs already running finish) and is returned.
pub fn run_jobs(jobs: &[Job], workers: usize, log: bool) -> Result<Vec<Outcome>> {
    let mut unique: Vec<Job> = Vec::new();
    let index: Vec<usize> = jobs
        .iter()
        .map(|j| match unique.iter().position(|u| u == j) {
            Some(k) => k,
            None => {
                unique.push(j.clone());
                unique.len() - 1
            }
        })
        .collect();
    let mut order: Vec<usize> = (0..unique.len()).collect();
    order.sort_by(|&a, &b| unique[b].estimated_cost().total_cmp(&unique[a].estimated_cost()));
    let next = AtomicUsize::new(0);
    let failed = std::sync::atomic::AtomicBool::new(false);
    let results: Mutex<Vec<Option<Result<Outcome>>>> = Mutex::new((0..unique.len()).map(|_| None).collect());
    let started = Instant::now();
    let done = AtomicUsize::new(0);
    std::thread::scope(|s| {
        for _ in 0..workers.max(1) {
            s.spawn(|| loop {
                if failed.load(Ordering::SeqCst) {
                    break;
                }
                let k = next.fetch_add(1, Ordering::SeqCst);
                if k >= order.len() {
                    break;
                }
                let job = &unique[order[k]];
                let r = run_job_logged(job, log).with_context(|| describe(job));
                if r.is_err() {
                    failed.store(true, Ordering::SeqCst);
                }
                if log {
                    let d = done.fetch_add(1, Ordering::SeqCst) + 1;
                    match &r {
                        Ok(Outcome::Rev(o)) => eprintln!(
                            "  [{d}/{}, {:.0} s] {}: strength {:.0} Pa, {:.0} s",
                            unique.len(),
                            started.elapsed().as_secs_f64(),
                            describe(job),
                            o.strength(),
                            o.wall_time_s
                        ),
                        Ok(Outcome::Energy(o)) => eprintln!(
                            "  [{d}/{}, {:.0} s] {}: error {:.2e}, {:.0} s",
                            unique.len(),
                            started.elapsed().as_secs_f64(),
                            describe(job),
                            o.max_relative_error,
                            o.wall_time_s
                        ),
                        Err(e) => eprintln!("  {}: failed: {e:#}", describe(job)),
                    }
                }
                results.lock().expect("no panic while holding the lock")[order[k]] = Some(r);
            });
        }
    });
    let mut unique_results = Vec::with_capacity(unique.len());
    for r in results.into_inner().expect("workers done") {
        match r {
            Some(Ok(o)) => unique_results.push(o),
            Some(Err(e)) => return Err(e),
            None => anyhow::bail!("a job did not run (an earlier job failed)"),
        }
    }
    Ok(index.into_iter().map(|k| unique_results[k].clone()).collect())
}

/// Worker threads for [`run_jobs`]: the machine's available parallelism (2 here).
pub fn default_workers() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Mean and sample standard deviation (n - 1; 0 for one value) [same unit].
pub fn mean_std(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    // The campaign's points use the same function, so that they are these means to the bit.
    let (mean, std) = caking_scene::campaign::mean_std(values);
    (mean, std.unwrap_or(0.0))
}

/// The cheapest option whose value is within `tolerance` (relative) of `reference`: from
/// `(cost, value)` pairs, the index of the least cost with |value / reference - 1| <=
/// tolerance (with 1e-12 of slack for the rounding of the ratio), or `None`.
pub fn cheapest_within(options: &[(f64, f64)], reference: f64, tolerance: f64) -> Option<usize> {
    options
        .iter()
        .enumerate()
        .filter(|(_, (_, v))| (v / reference - 1.0).abs() <= tolerance + 1e-12)
        .min_by(|a, b| a.1 .0.total_cmp(&b.1 .0))
        .map(|(k, _)| k)
}
