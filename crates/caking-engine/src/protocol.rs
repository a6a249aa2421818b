//! The seed's REV protocol (section 3.2, physics.md section 7) on a [`Simulation`]:
//! [`distribute_liquid`] (saturation degree to bridge volumes), [`equilibrate`] (run to a
//! minimum of kinetic energy), and [`tensile`] (bottom layer fixed, top layer pulled up),
//! with the stress measures of the tensile curve.
//!
//! The tensile test itself (layers, stress measures, the pull) is in [`crate::tensile`],
//! re-exported here.

use caking_capillary::BridgeLaw;

use crate::capillary::{CapillaryStage, Formation, VolumeRule, Wetting};
use crate::contact::ContactLaw;
use crate::error::{require_positive, EngineError};
use crate::particles::Motion;
use crate::sim::Simulation;

pub use crate::census::{census, PlaneCensus, RumpfFactors};
pub use crate::tensile::{
    measure, tensile, tensile_observed, Layers, Pull, Role, StressSample, TensileCurve, TensileOptions,
};

/// What [`distribute_liquid`] did.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LiquidReport {
    /// Saturation degree nu [-].
    pub saturation: f64,
    /// Pore volume V_pores = box volume - solid volume [m^3].
    pub pore_volume: f64,
    /// Number of bridges formed N_b (every pair with gap <= cut-off).
    pub bridges: usize,
    /// Volume per bridge V_b = nu V_pores / N_b [m^3].
    pub volume_per_bridge: f64,
    /// Liquid given to the bridges, N_b V_b [m^3] (= nu V_pores).
    pub liquid: f64,
    /// Bridges that ruptured at once, in the first force evaluation: pairs within the
    /// cut-off whose gap exceeds the law's rupture gap for V_b (the toroidal law has no
    /// bridge there). Their liquid is counted as released, so bridges + released = nu
    /// V_pores still holds.
    pub ruptured_at_once: usize,
    /// Liquid of those bridges [m^3].
    pub liquid_released_at_once: f64,
}

/// Spreads the liquid of saturation degree `saturation` (nu = liquid / pore volume) equally
/// over every pair with gap <= `cutoff_ratio` R* (the seed: 0.3), replacing any bridges the
/// stage had: V_b = nu V_pores / N_b, V_pores = box volume - solid volume (seed section 3.2;
/// physics.md section 7). This reuses the stage's own condensation rule
/// ([`Formation::Condensation`] with [`VolumeRule::Saturation`]), then recomputes the forces.
///
/// Errors: a saturation or cut-off that is not positive and finite, a cut-off beyond the
/// neighbour search's range (the search was sized for the stage's cut-off when the
/// simulation was built), no pair within the cut-off, or a non-positive pore volume.
pub fn distribute_liquid<C: ContactLaw, L: BridgeLaw>(
    sim: &mut Simulation<C, CapillaryStage<L>>,
    saturation: f64,
    cutoff_ratio: f64,
) -> Result<LiquidReport, EngineError> {
    require_positive("distribute_liquid.saturation", saturation)?;
    require_positive("distribute_liquid.cutoff_ratio", cutoff_ratio)?;
    let r_max = sim.particles.max_radius();
    if cutoff_ratio * r_max > sim.neighbours.range * (1.0 + 1e-12) {
        return Err(EngineError::InvalidParameter {
            name: "distribute_liquid.cutoff_ratio".into(),
            value: cutoff_ratio,
            requirement: "within the neighbour range the simulation was built with (the capillary \
                          stage's condensation cut-off)",
        });
    }
    // A fresh pair list of every pair within the condensation range for the current
    // positions, then the stage's condensation rule.
    sim.neighbours.widen();
    sim.compute_forces()?;
    sim.wetting.params.formation = Formation::Condensation { cutoff_ratio };
    sim.wetting.params.volume = VolumeRule::Saturation(saturation);
    sim.wetting.remove_all_bridges();
    sim.wetting
        .initialise(&sim.domain, &sim.particles, &sim.neighbours)?;
    sim.narrow_neighbours();
    let formed = sim.wetting.bridges().len();
    let liquid = sim.wetting.bridges().iter().map(|b| b.volume).sum();
    let ruptures = sim.wetting.ruptures();
    sim.compute_forces()?;
    Ok(LiquidReport {
        saturation,
        pore_volume: sim.domain.volume() - sim.particles.solid_volume(),
        bridges: formed,
        volume_per_bridge: sim.wetting.volume_per_bridge(),
        liquid,
        ruptured_at_once: (sim.wetting.ruptures() - ruptures) as usize,
        liquid_released_at_once: sim.wetting.released_liquid(),
    })
}

/// Mean bridge force magnitude over the live bridges of the last step [N] (0 with none).
pub fn mean_bridge_force<C: ContactLaw, W: Wetting>(sim: &Simulation<C, W>) -> f64 {
    let e = sim.wetting.evaluations();
    if e.is_empty() {
        0.0
    } else {
        e.iter().map(|x| x.magnitude).sum::<f64>() / e.len() as f64
    }
}

/// The capillary energy scale E_cap = N_b F_mean R_mean [J]: the work of every bridge force
/// over one radius, against which the kinetic energy is judged.
pub fn capillary_energy_scale<C: ContactLaw, W: Wetting>(sim: &Simulation<C, W>) -> f64 {
    let p = &sim.particles;
    let r_mean = p.radius.iter().sum::<f64>() / p.len() as f64;
    sim.wetting.evaluations().len() as f64 * mean_bridge_force(sim) * r_mean
}

/// Settings of [`equilibrate`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EquilibrateOptions {
    /// Threshold on the kinetic energy relative to [`capillary_energy_scale`]: converged when
    /// KE < `relative_threshold` x N_b F_mean R_mean over a whole window. Default 1e-6.
    pub relative_threshold: f64,
    /// Time limit [s].
    pub max_time: f64,
    /// Length of the window over which the kinetic energy must stay below the threshold,
    /// in critical time steps ([`Simulation::time_step_check`]); a single low sample could be
    /// the turning point of a collective oscillation. Default 20.
    pub window_critical_steps: f64,
    /// Steps between kinetic-energy samples. Default 10.
    pub check_every: u64,
    /// Relaxation time tau of a global viscous quench applied during this phase only, in
    /// critical time steps: after every step the free particles' velocities are multiplied
    /// by exp(-dt/tau) (a drag -m v / tau). The drag vanishes at rest, so it does not move
    /// the equilibria; without it particles held by bridges alone (no contact, hence no
    /// dashpot) oscillate undamped and the kinetic energy of a 300-particle REV stays near
    /// 1e-5 E_cap. Default `Some(50.0)`; `None`: no quench. (Cundall's local damping,
    /// [`crate::sim::NumericalDamping`], was tried here and made the wet REV noisier, not quieter.)
    pub quench_critical_steps: Option<f64>,
}

impl Default for EquilibrateOptions {
    fn default() -> Self {
        EquilibrateOptions {
            relative_threshold: 1e-6,
            max_time: 1e-4,
            window_critical_steps: 20.0,
            check_every: 10,
            quench_critical_steps: Some(50.0),
        }
    }
}

/// How [`equilibrate`] ended.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Equilibrium {
    /// Whether the kinetic energy stayed below the threshold over a whole window.
    pub converged: bool,
    /// Steps run.
    pub steps: u64,
    /// Simulated time run [s].
    pub time: f64,
    /// Kinetic energy at the end [J].
    pub kinetic_energy: f64,
    /// Threshold at the end, `relative_threshold` x E_cap [J].
    pub threshold: f64,
    /// Live bridges at the end.
    pub bridges: usize,
    /// Mean bridge force at the end [N].
    pub mean_bridge_force: f64,
}

/// Runs until the kinetic energy of the free particles stays below `relative_threshold` x
/// N_b F_mean R_mean (both taken from the current state) for a window of
/// `window_critical_steps` critical steps, or until `max_time`; the seed starts its tensile
/// test "once the REV reaches its equilibrium (minimum of kinetic energy)". A dry state
/// (no bridge force) counts as converged only at zero kinetic energy.
pub fn equilibrate<C: ContactLaw, W: Wetting>(
    sim: &mut Simulation<C, W>,
    options: &EquilibrateOptions,
) -> Result<Equilibrium, EngineError> {
    equilibrate_observed(sim, options, &mut |_| {})
}

/// One kinetic-energy sample of [`equilibrate_observed`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RestSample {
    /// Simulated time since the phase started [s].
    pub time: f64,
    /// Kinetic energy of the free particles [J].
    pub kinetic_energy: f64,
    /// The threshold at this sample [J].
    pub threshold: f64,
}

/// [`equilibrate`], with every kinetic-energy sample passed to `progress` (a progress bar).
pub fn equilibrate_observed<C: ContactLaw, W: Wetting>(
    sim: &mut Simulation<C, W>,
    options: &EquilibrateOptions,
    progress: &mut dyn FnMut(&RestSample),
) -> Result<Equilibrium, EngineError> {
    require_positive("equilibrate.relative_threshold", options.relative_threshold)?;
    require_positive("equilibrate.max_time", options.max_time)?;
    require_positive("equilibrate.window_critical_steps", options.window_critical_steps)?;
    if options.check_every == 0 {
        return Err(EngineError::InvalidParameter {
            name: "equilibrate.check_every".into(),
            value: 0.0,
            requirement: "at least 1",
        });
    }
    if let Some(q) = options.quench_critical_steps {
        require_positive("equilibrate.quench_critical_steps", q)?;
    }
    run_to_rest(sim, options, progress)
}

/// Multiplies the free particles' velocities by `factor`.
fn quench<C: ContactLaw, W: Wetting>(sim: &mut Simulation<C, W>, factor: f64) {
    let p = &mut sim.particles;
    for i in 0..p.len() {
        if let Motion::Free = p.motion[i] {
            p.velocity[i] *= factor;
            p.angular_velocity[i] *= factor;
        }
    }
}

fn run_to_rest<C: ContactLaw, W: Wetting>(
    sim: &mut Simulation<C, W>,
    options: &EquilibrateOptions,
    progress: &mut dyn FnMut(&RestSample),
) -> Result<Equilibrium, EngineError> {
    let mut rest = Rest::start(sim, options);
    loop {
        let (sample, end) = rest.sample(sim, options)?;
        progress(&sample);
        if let Some(e) = end {
            return Ok(e);
        }
    }
}

/// An equilibration in progress, between two kinetic-energy samples: what the rest of the
/// phase depends on beyond the simulation's state, so that a checkpoint holding it resumes
/// [`equilibrate`] with the same bits.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rest {
    /// Simulated time at the start of the phase [s].
    pub start_time: f64,
    /// Step at the start of the phase.
    pub start_step: u64,
    /// Time [s] since which the kinetic energy has stayed below the threshold, if it has.
    pub below_since: Option<f64>,
    /// The window [s]: `window_critical_steps` critical steps of the state at the start.
    pub window: f64,
    /// Velocity factor of the quench per step, exp(-dt / tau) (from the critical step at the
    /// start), if it acts.
    pub quench_factor: Option<f64>,
}

impl Rest {
    /// Starts an equilibration at the current state; the critical step of this state sets
    /// the window and the quench for the whole phase (the options are checked by
    /// [`equilibrate_observed`]).
    pub fn start<C: ContactLaw, W: Wetting>(sim: &Simulation<C, W>, options: &EquilibrateOptions) -> Rest {
        let critical = sim.time_step_check().critical;
        Rest {
            start_time: sim.time,
            start_step: sim.step,
            below_since: None,
            window: options.window_critical_steps * critical,
            quench_factor: options
                .quench_critical_steps
                .map(|q| (-sim.dt / (q * critical)).exp()),
        }
    }

    /// Runs `check_every` steps (with the quench) and samples the kinetic energy; the
    /// [`Equilibrium`] once the phase has ended (converged, or the time limit reached).
    pub fn sample<C: ContactLaw, W: Wetting>(
        &mut self,
        sim: &mut Simulation<C, W>,
        options: &EquilibrateOptions,
    ) -> Result<(RestSample, Option<Equilibrium>), EngineError> {
        let quench_factor = self.quench_factor;
        let steps: Result<(), EngineError> = sim.exec.handle().install(|| {
            (0..options.check_every).try_for_each(|s| {
                // The bridges' evaluations are read after the loop: its last step's.
                sim.wetting.record_evaluations(s + 1 == options.check_every);
                sim.advance_unsettled()?;
                if let Some(f) = quench_factor {
                    // The quench scales the velocities of the end of the step.
                    sim.finish_kick();
                    quench(sim, f);
                }
                Ok(())
            })
        });
        sim.settle();
        steps?;
        let ke = sim.particles.kinetic_energy();
        let threshold = options.relative_threshold * capillary_energy_scale(sim);
        let sample = RestSample {
            time: sim.time - self.start_time,
            kinetic_energy: ke,
            threshold,
        };
        let mut converged = false;
        if ke < threshold || (threshold == 0.0 && ke == 0.0) {
            let since = *self.below_since.get_or_insert(sim.time);
            converged = sim.time - since >= self.window;
        } else {
            self.below_since = None;
        }
        let end = (converged || sim.time - self.start_time >= options.max_time).then(|| Equilibrium {
            converged,
            steps: sim.step - self.start_step,
            time: sim.time - self.start_time,
            kinetic_energy: ke,
            threshold,
            bridges: sim.wetting.evaluations().len(),
            mean_bridge_force: mean_bridge_force(sim),
        });
        Ok((sample, end))
    }
}

/// What [`distribute_humidity`] did.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HumidityReport {
    /// Relative humidity (water activity) a_w [-].
    pub humidity: f64,
    /// Kelvin suction Dp = -(R_g T / V_m) ln a_w [Pa] (seed eq. 2; physics.md section 5).
    pub suction: f64,
    /// Kelvin radius r_c = 2 gamma / Dp [m] (infinite at a_w = 1).
    pub kelvin_radius: f64,
    /// Pairs with gap <= cut-off; those where no toroidal bridge exists at this suction
    /// (gap too wide for the meniscus curvature) get none.
    pub pairs_within_cutoff: usize,
    /// The liquid placed: `saturation` is the resulting degree, liquid / pore volume, and
    /// `volume_per_bridge` the mean bridge volume.
    pub liquid: LiquidReport,
}

/// Liquid in equilibrium with a humidity `humidity` (a_w in (0, 1]): every pair with gap
/// s <= `cutoff_ratio` R* gets a bridge of the volume that a toroidal bridge (seed eqs. 1-4)
/// has at the Kelvin suction Dp = -(R_g T / V_m) ln a_w (seed eq. 2, physics.md section 5)
/// at its current gap, replacing any bridges the stage had; from then on each bridge keeps
/// its volume (the seed's fixed-volume rule), so the suction of a stretched bridge drifts
/// from the Kelvin value as in a fast (undrained) test.
///
/// Choices: the toroidal shape gives the volume whatever law the stage evaluates the force
/// with (the Kelvin volume is a property of the equilibrium meniscus, and the toroidal model
/// is the seed's); between unequal spheres the equal-sphere solution at the Derjaguin radius
/// R* = 2 R_i R_j / (R_i + R_j) is used; an overlapping pair (s < 0) is taken at s = 0; R_g T /
/// V_m comes from `liquid` (its surface tension is not used: the stage's gamma sets the
/// meniscus). A pair with no toroidal bridge at this suction gets none. At a_w = 1 (zero
/// suction) every bridge fills its whole condensation window. Validity: the Kelvin radius
/// r_c = 2 gamma / Dp is 4.7 nm at a_w = 0.8 and 1.5 nm at 0.5 (water, 25 C); a continuum
/// meniscus a few molecules across is a rough model, so below a_w ~ 0.8 the volumes (then
/// only on touching pairs) are indicative. The seed's saturations correspond to a_w =
/// 0.994-0.9997 (physics.md section 5).
///
/// Errors: a humidity outside (0, 1], a cut-off as in [`distribute_liquid`], no bridge at all.
pub fn distribute_humidity<C: ContactLaw, L: BridgeLaw>(
    sim: &mut Simulation<C, CapillaryStage<L>>,
    humidity: f64,
    liquid: &caking_capillary::kelvin::Liquid,
    cutoff_ratio: f64,
) -> Result<HumidityReport, EngineError> {
    use caking_capillary::{BridgeInput, SuctionLaw};
    crate::error::require_humidity("distribute_liquid.humidity", humidity)?;
    require_positive("distribute_liquid.cutoff_ratio", cutoff_ratio)?;
    let r_max = sim.particles.max_radius();
    if cutoff_ratio * r_max > sim.neighbours.range * (1.0 + 1e-12) {
        return Err(EngineError::InvalidParameter {
            name: "distribute_liquid.cutoff_ratio".into(),
            value: cutoff_ratio,
            requirement: "within the neighbour range the simulation was built with (the capillary \
                          stage's condensation cut-off)",
        });
    }
    let suction = liquid
        .suction_from_activity(humidity)
        .map_err(|_| EngineError::InvalidParameter {
            name: "distribute_liquid.humidity".into(),
            value: humidity,
            requirement: "a finite Kelvin suction",
        })?
        .max(0.0);
    let gamma = sim.wetting.params.surface_tension;
    let theta = sim.wetting.params.contact_angle;
    let kelvin_radius = if suction > 0.0 {
        2.0 * gamma / suction
    } else {
        f64::INFINITY
    };
    sim.neighbours.widen();
    sim.compute_forces()?;
    let shape = caking_capillary::toroidal::Toroidal::boundary();
    let p = &sim.particles;
    let mut bridges = Vec::new();
    let mut within = 0;
    for &(i, j) in &sim.neighbours.pairs {
        let (iu, ju) = (i as usize, j as usize);
        let (ri, rj) = (p.radius[iu], p.radius[ju]);
        let r_star = 2.0 * ri * rj / (ri + rj);
        let d = sim.domain.min_image(p.position[ju] - p.position[iu]);
        let gap = d.norm() - ri - rj;
        if gap > cutoff_ratio * r_star {
            continue;
        }
        within += 1;
        let bridge = shape
            .at_suction(r_star, gap.max(0.0), suction, theta, gamma)
            .map_err(|source| EngineError::BridgeLaw { i: iu, j: ju, source })?;
        let Some(b) = bridge else { continue };
        let input = BridgeInput {
            radius1: ri,
            radius2: rj,
            gap: 0.0,
            volume: b.volume,
            contact_angle: theta,
            surface_tension: gamma,
        };
        let rupture = sim
            .wetting
            .law
            .rupture_gap(&input)
            .map_err(|source| EngineError::BridgeLaw { i: iu, j: ju, source })?
            .unwrap_or(f64::INFINITY);
        bridges.push(crate::capillary::Bridge {
            i: i.min(j),
            j: i.max(j),
            volume: b.volume,
            rupture_gap: rupture,
            hint: f64::NAN,
        });
    }
    if bridges.is_empty() {
        return Err(EngineError::InvalidSetup(format!(
            "distribute_liquid: at humidity {humidity} (Kelvin suction {suction:e} Pa) no pair of the {within} \
             within the cut-off holds a toroidal bridge"
        )));
    }
    bridges.sort_by_key(|b| (b.i, b.j));
    let formed = bridges.len();
    let total: f64 = bridges.iter().map(|b| b.volume).sum();
    let pores = sim.domain.volume() - sim.particles.solid_volume();
    if pores <= 0.0 {
        return Err(EngineError::InvalidSetup(format!(
            "distribute_liquid: pore volume {pores:e} m^3 is not positive (box volume minus solid volume)"
        )));
    }
    sim.wetting.params.formation = Formation::Condensation { cutoff_ratio };
    let n = sim.particles.len();
    sim.wetting.restore(bridges, 0.0, n)?;
    sim.narrow_neighbours();
    let ruptures = sim.wetting.ruptures();
    sim.compute_forces()?;
    Ok(HumidityReport {
        humidity,
        suction,
        kelvin_radius,
        pairs_within_cutoff: within,
        liquid: LiquidReport {
            saturation: total / pores,
            pore_volume: pores,
            bridges: formed,
            volume_per_bridge: total / formed as f64,
            liquid: total,
            ruptured_at_once: (sim.wetting.ruptures() - ruptures) as usize,
            liquid_released_at_once: sim.wetting.released_liquid(),
        },
    })
}

/// A wetting stage that the liquid phases can fill: implemented by [`CapillaryStage`] (any
/// law), and by [`crate::capillary::NoCapillary`] and [`crate::suction::ConstantSuctionStage`],
/// where they are an error (a dry scene has no bridges to fill; at constant suction the
/// humidity sets the liquid).
pub trait LiquidStage: Wetting + Sized {
    /// [`distribute_liquid`] on a simulation with this stage.
    fn distribute_saturation<C: ContactLaw>(
        sim: &mut Simulation<C, Self>,
        saturation: f64,
        cutoff_ratio: f64,
    ) -> Result<LiquidReport, EngineError>;
    /// [`distribute_humidity`] on a simulation with this stage.
    fn distribute_humidity<C: ContactLaw>(
        sim: &mut Simulation<C, Self>,
        humidity: f64,
        liquid: &caking_capillary::kelvin::Liquid,
        cutoff_ratio: f64,
    ) -> Result<HumidityReport, EngineError>;
}

impl<L: BridgeLaw> LiquidStage for CapillaryStage<L> {
    fn distribute_saturation<C: ContactLaw>(
        sim: &mut Simulation<C, Self>,
        saturation: f64,
        cutoff_ratio: f64,
    ) -> Result<LiquidReport, EngineError> {
        distribute_liquid(sim, saturation, cutoff_ratio)
    }
    fn distribute_humidity<C: ContactLaw>(
        sim: &mut Simulation<C, Self>,
        humidity: f64,
        liquid: &caking_capillary::kelvin::Liquid,
        cutoff_ratio: f64,
    ) -> Result<HumidityReport, EngineError> {
        distribute_humidity(sim, humidity, liquid, cutoff_ratio)
    }
}

fn dry_error() -> EngineError {
    EngineError::InvalidSetup(
        "distribute_liquid: the simulation has no capillary stage (a scene needs a [capillary] table)".into(),
    )
}

impl LiquidStage for crate::capillary::NoCapillary {
    fn distribute_saturation<C: ContactLaw>(
        _: &mut Simulation<C, Self>,
        _: f64,
        _: f64,
    ) -> Result<LiquidReport, EngineError> {
        Err(dry_error())
    }
    fn distribute_humidity<C: ContactLaw>(
        _: &mut Simulation<C, Self>,
        _: f64,
        _: &caking_capillary::kelvin::Liquid,
        _: f64,
    ) -> Result<HumidityReport, EngineError> {
        Err(dry_error())
    }
}

fn suction_error() -> EngineError {
    EngineError::InvalidSetup(
        "distribute_liquid: the capillary stage holds a constant suction (humidity), which sets each \
         bridge's liquid itself"
            .into(),
    )
}

impl<L: caking_capillary::SuctionLaw + BridgeLaw> LiquidStage for crate::suction::ConstantSuctionStage<L> {
    fn distribute_saturation<C: ContactLaw>(
        _: &mut Simulation<C, Self>,
        _: f64,
        _: f64,
    ) -> Result<LiquidReport, EngineError> {
        Err(suction_error())
    }
    fn distribute_humidity<C: ContactLaw>(
        _: &mut Simulation<C, Self>,
        _: f64,
        _: &caking_capillary::kelvin::Liquid,
        _: f64,
    ) -> Result<HumidityReport, EngineError> {
        Err(suction_error())
    }
}

/// The protocol phases on a simulation whose types are chosen at run time (the scene
/// crate's [`Protocol`] object): each method calls the generic function of this module of
/// the same name.
pub trait Protocol: crate::dynamics::Dynamics {
    /// [`distribute_liquid`].
    fn distribute_saturation(
        &mut self,
        saturation: f64,
        cutoff_ratio: f64,
    ) -> Result<LiquidReport, EngineError>;
    /// [`distribute_humidity`].
    fn distribute_humidity(
        &mut self,
        humidity: f64,
        liquid: &caking_capillary::kelvin::Liquid,
        cutoff_ratio: f64,
    ) -> Result<HumidityReport, EngineError>;
    /// [`equilibrate_observed`].
    fn equilibrate(
        &mut self,
        options: &EquilibrateOptions,
        progress: &mut dyn FnMut(&RestSample),
    ) -> Result<Equilibrium, EngineError>;
    /// [`Rest::sample`].
    fn rest_sample(
        &mut self,
        rest: &mut Rest,
        options: &EquilibrateOptions,
    ) -> Result<(RestSample, Option<Equilibrium>), EngineError>;
    /// [`Rest::start`].
    fn rest_start(&self, options: &EquilibrateOptions) -> Rest;
    /// [`Layers::fix`].
    fn fix_layers(&mut self, thickness: f64) -> Result<Layers, EngineError>;
    /// [`tensile_observed`], the simulation seen through [`crate::dynamics::Dynamics`].
    fn tensile(
        &mut self,
        layers: &Layers,
        options: &TensileOptions,
        observe: &mut dyn FnMut(&StressSample, &dyn crate::dynamics::Dynamics),
    ) -> Result<TensileCurve, EngineError>;
    /// [`Pull::start`]: the tensile test's first sample, the top layer set moving.
    fn pull_start(&mut self, layers: &Layers, options: &TensileOptions) -> Result<Pull, EngineError>;
    /// [`Pull::sample`]: the next sample; `true` once the pull has ended.
    fn pull_sample(
        &mut self,
        pull: &mut Pull,
        layers: &Layers,
        options: &TensileOptions,
    ) -> Result<bool, EngineError>;
    /// [`Pull::curve`].
    fn pull_curve(&self, pull: &Pull) -> TensileCurve;
    /// [`Layers::reapply`].
    fn reapply_layers(&mut self, layers: &Layers) -> Result<(), EngineError>;
    /// [`Layers::set_moving`].
    fn set_layers_moving(&mut self, layers: &Layers, velocity: f64);
    /// Mean particle radius [m].
    fn mean_radius(&self) -> f64;
    /// Liquid in the bridges and liquid released by ruptures [m^3].
    fn liquid(&self) -> (f64, f64);
    /// The same simulation as a [`crate::dynamics::Dynamics`] object.
    fn as_dynamics(&self) -> &dyn crate::dynamics::Dynamics;
    /// The same simulation, boxed as a [`crate::dynamics::Dynamics`] object.
    fn into_dynamics(self: Box<Self>) -> Box<dyn crate::dynamics::Dynamics>;
}

impl<C: ContactLaw + 'static, W: LiquidStage + 'static> Protocol for Simulation<C, W>
where
    C::History: crate::checkpoint::HistoryIo,
{
    fn distribute_saturation(
        &mut self,
        saturation: f64,
        cutoff_ratio: f64,
    ) -> Result<LiquidReport, EngineError> {
        W::distribute_saturation(self, saturation, cutoff_ratio)
    }
    fn distribute_humidity(
        &mut self,
        humidity: f64,
        liquid: &caking_capillary::kelvin::Liquid,
        cutoff_ratio: f64,
    ) -> Result<HumidityReport, EngineError> {
        W::distribute_humidity(self, humidity, liquid, cutoff_ratio)
    }
    fn equilibrate(
        &mut self,
        options: &EquilibrateOptions,
        progress: &mut dyn FnMut(&RestSample),
    ) -> Result<Equilibrium, EngineError> {
        equilibrate_observed(self, options, progress)
    }
    fn rest_sample(
        &mut self,
        rest: &mut Rest,
        options: &EquilibrateOptions,
    ) -> Result<(RestSample, Option<Equilibrium>), EngineError> {
        rest.sample(self, options)
    }
    fn rest_start(&self, options: &EquilibrateOptions) -> Rest {
        Rest::start(self, options)
    }
    fn fix_layers(&mut self, thickness: f64) -> Result<Layers, EngineError> {
        Layers::fix(self, thickness)
    }
    fn tensile(
        &mut self,
        layers: &Layers,
        options: &TensileOptions,
        observe: &mut dyn FnMut(&StressSample, &dyn crate::dynamics::Dynamics),
    ) -> Result<TensileCurve, EngineError> {
        tensile_observed(self, layers, options, &mut |s, sim| observe(s, sim))
    }
    fn pull_start(&mut self, layers: &Layers, options: &TensileOptions) -> Result<Pull, EngineError> {
        Pull::start(self, layers, options)
    }
    fn pull_sample(
        &mut self,
        pull: &mut Pull,
        layers: &Layers,
        options: &TensileOptions,
    ) -> Result<bool, EngineError> {
        pull.sample(self, layers, options)
    }
    fn pull_curve(&self, pull: &Pull) -> TensileCurve {
        pull.curve(self)
    }
    fn reapply_layers(&mut self, layers: &Layers) -> Result<(), EngineError> {
        layers.reapply(self)
    }
    fn set_layers_moving(&mut self, layers: &Layers, velocity: f64) {
        layers.set_moving(self, velocity)
    }
    fn mean_radius(&self) -> f64 {
        crate::tensile::mean_radius(self)
    }
    fn liquid(&self) -> (f64, f64) {
        (
            self.wetting.bridges().iter().map(|b| b.volume).sum(),
            self.wetting.released_liquid(),
        )
    }
    fn as_dynamics(&self) -> &dyn crate::dynamics::Dynamics {
        self
    }
    fn into_dynamics(self: Box<Self>) -> Box<dyn crate::dynamics::Dynamics> {
        self
    }
}
