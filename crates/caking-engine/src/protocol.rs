//! The seed's REV protocol (section 3.2, physics.md section 7) on a [`Simulation`]:
//! [`distribute_liquid`] (saturation degree to bridge volumes), [`equilibrate`] (run to a
//! minimum of kinetic energy), and [`tensile`] (bottom layer fixed, top layer pulled up),
//! with the stress measures of the tensile curve.
//!
//! Geometry: the box must be open (not periodic) along z; x and y may be periodic. The
//! boundary layers are kinematic groups ([`Particles::add_group`]): the particles whose
//! centre lies within `layer_thickness` of the box bottom (top) follow the fixed (moving)
//! wall, as in the seed ("the particles of both lower and upper sides are subjected to the
//! same kinematic conditions as the fixed and mobile walls").
//!
//! Stress measures of one state, tension positive, A = L_x L_y the box cross-section:
//! - **cross-section** (the seed's): the z-resultant of the forces (bridge + contact) that
//!   the particles above the plane z = z_mid exert on those below, over A; z_mid is the
//!   middle between the two layers' current reference heights;
//! - **reactions**: the z-force on the driven (top) layer from the particles outside it,
//!   over A (sign flipped so that tension is positive), and likewise for the fixed layer;
//! - **Love-Weber** sigma_zz of [`Simulation::observe`] (box volume).
//!
//! At quasi-static equilibrium, with no gravity and no walls, the force balance of the slab
//! between any two horizontal planes makes the three first measures equal; the inertia of
//! the sample makes them differ in a dynamic test, which is how the test speed is judged.
//!
//! [`Particles::add_group`]: crate::particles::Particles::add_group

use caking_capillary::BridgeLaw;

use crate::capillary::{CapillaryStage, Formation, VolumeRule, Wetting};
use crate::contact::ContactLaw;
use crate::error::{require_positive, EngineError};
use crate::particles::Motion;
use crate::sim::Simulation;
use crate::vec3::Vec3;

/// What [`distribute_liquid`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    // A fresh pair list for the current positions, then the stage's condensation rule.
    sim.compute_forces()?;
    sim.wetting.params.formation = Formation::Condensation { cutoff_ratio };
    sim.wetting.params.volume = VolumeRule::Saturation(saturation);
    sim.wetting.restore(Vec::new(), 0.0, sim.particles.len())?;
    sim.wetting
        .initialise(&sim.domain, &sim.particles, &sim.neighbours)?;
    let formed = sim.wetting.bridges().len();
    let liquid = sim.wetting.bridges().iter().map(|b| b.volume).sum();
    let ruptures = sim.wetting.ruptures;
    sim.compute_forces()?;
    Ok(LiquidReport {
        saturation,
        pore_volume: sim.domain.volume() - sim.particles.solid_volume(),
        bridges: formed,
        volume_per_bridge: sim.wetting.volume_per_bridge(),
        liquid,
        ruptured_at_once: (sim.wetting.ruptures - ruptures) as usize,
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
#[derive(Debug, Clone, Copy, PartialEq)]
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
#[derive(Debug, Clone, Copy, PartialEq)]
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
#[derive(Debug, Clone, Copy, PartialEq)]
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
    let window = options.window_critical_steps * sim.time_step_check().critical;
    let (t0, s0) = (sim.time, sim.step);
    let mut below_since: Option<f64> = None;
    let mut converged = false;
    let (mut ke, mut threshold);
    let factor = options
        .quench_critical_steps
        .map(|q| (-sim.dt / (q * sim.time_step_check().critical)).exp());
    loop {
        for _ in 0..options.check_every {
            sim.advance()?;
            if let Some(f) = factor {
                quench(sim, f);
            }
        }
        ke = sim.particles.kinetic_energy();
        threshold = options.relative_threshold * capillary_energy_scale(sim);
        progress(&RestSample {
            time: sim.time - t0,
            kinetic_energy: ke,
            threshold,
        });
        if ke < threshold || (threshold == 0.0 && ke == 0.0) {
            let since = *below_since.get_or_insert(sim.time);
            if sim.time - since >= window {
                converged = true;
                break;
            }
        } else {
            below_since = None;
        }
        if sim.time - t0 >= options.max_time {
            break;
        }
    }
    Ok(Equilibrium {
        converged,
        steps: sim.step - s0,
        time: sim.time - t0,
        kinetic_energy: ke,
        threshold,
        bridges: sim.wetting.evaluations().len(),
        mean_bridge_force: mean_bridge_force(sim),
    })
}

/// Role of a particle in the tensile test.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Free particle of the sample.
    Free,
    /// Member of the fixed bottom layer.
    Bottom,
    /// Member of the driven top layer.
    Top,
}

/// The two kinematic boundary layers of the tensile test.
#[derive(Debug, Clone, PartialEq)]
pub struct Layers {
    /// Role of each particle.
    pub role: Vec<Role>,
    /// Kinematic group of the bottom layer.
    pub bottom_group: usize,
    /// Kinematic group of the top layer.
    pub top_group: usize,
    /// Particles in the bottom layer.
    pub bottom_count: usize,
    /// Particles in the top layer.
    pub top_count: usize,
    /// Reference height of the bottom layer (box bottom) [m].
    pub z_bottom: f64,
    /// Reference height of the top layer at fixing time (box top) [m].
    pub z_top: f64,
    /// Layer thickness [m].
    pub thickness: f64,
}

impl Layers {
    /// Makes the particles whose centre is within `thickness` of the box bottom (top) a
    /// kinematic group at rest (both groups start at rest; [`tensile`] sets the top one
    /// moving). Particles already kinematic are left in their group and counted as free
    /// for the stress measures only if outside both layers.
    ///
    /// Errors: `thickness` not positive, a box periodic in z, an empty layer, or layers that
    /// overlap (thickness over half the box height).
    pub fn fix<C: ContactLaw, W: Wetting>(
        sim: &mut Simulation<C, W>,
        thickness: f64,
    ) -> Result<Self, EngineError> {
        require_positive("tensile.layer_thickness", thickness)?;
        if sim.domain.periodic[2] {
            return Err(EngineError::InvalidSetup(
                "tensile: the box must not be periodic along z (the layers are its bottom and top)".into(),
            ));
        }
        let (z_bottom, z_top) = (sim.domain.min.z, sim.domain.max.z);
        if 2.0 * thickness >= z_top - z_bottom {
            return Err(EngineError::InvalidParameter {
                name: "tensile.layer_thickness".into(),
                value: thickness,
                requirement: "less than half the box height",
            });
        }
        let p = &mut sim.particles;
        let bottom_group = p.add_group(Vec3::ZERO);
        let top_group = p.add_group(Vec3::ZERO);
        let mut role = vec![Role::Free; p.len()];
        let (mut nb, mut nt) = (0, 0);
        for (i, r) in role.iter_mut().enumerate() {
            let z = p.position[i].z;
            if z - z_bottom <= thickness {
                p.set_kinematic(i, bottom_group)?;
                *r = Role::Bottom;
                nb += 1;
            } else if z_top - z <= thickness {
                p.set_kinematic(i, top_group)?;
                *r = Role::Top;
                nt += 1;
            }
        }
        if nb == 0 || nt == 0 {
            return Err(EngineError::InvalidSetup(format!(
                "tensile: empty layer (bottom {nb}, top {nt} particles) for thickness {thickness:e} m"
            )));
        }
        Ok(Layers {
            role,
            bottom_group,
            top_group,
            bottom_count: nb,
            top_count: nt,
            z_bottom,
            z_top,
            thickness,
        })
    }
}

/// Settings of [`tensile`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TensileOptions {
    /// Velocity of the top layer along +z [m/s] (the seed: 1e-4).
    pub velocity: f64,
    /// Displacement of the top layer at which the test ends, over the mean radius [-].
    pub max_displacement_ratio: f64,
    /// End earlier once, after the peak, the cross-section stress has stayed below this
    /// fraction of the peak for `stop_window_ratio` (softened); `None`: run to the end.
    pub stop_below_fraction: Option<f64>,
    /// Displacement over the radius during which the stress must stay below
    /// `stop_below_fraction` x peak before the early end [-].
    pub stop_window_ratio: f64,
    /// Steps between samples of the curve.
    pub sample_every: u64,
}

impl Default for TensileOptions {
    fn default() -> Self {
        TensileOptions {
            velocity: 1e-4,
            max_displacement_ratio: 1.0,
            stop_below_fraction: None,
            stop_window_ratio: 0.05,
            sample_every: 50,
        }
    }
}

/// The stress measures of one state of the tensile test (tension positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StressSample {
    /// Time since the start of the pull [s].
    pub time: f64,
    /// Displacement of the top layer [m].
    pub displacement: f64,
    /// Displacement over the mean radius [-].
    pub displacement_ratio: f64,
    /// Cross-section stress at z_mid (bridges + contacts) [Pa].
    pub cross_section: f64,
    /// Bridge part of the cross-section stress [Pa] (the seed's "resultant of capillary
    /// force acting on the cross section").
    pub cross_section_capillary: f64,
    /// Reaction on the driven (top) layer over the area [Pa].
    pub reaction_top: f64,
    /// Reaction on the fixed (bottom) layer over the area [Pa].
    pub reaction_bottom: f64,
    /// Love-Weber sigma_zz [Pa] (box volume).
    pub love_weber_zz: f64,
    /// Live bridges.
    pub bridges: usize,
    /// Coordination number k = 2 N_b / N (bridges per particle, each bridge counted at
    /// both ends) [-].
    pub coordination: f64,
    /// Mean bridge force [N].
    pub mean_bridge_force: f64,
    /// Kinetic energy of the free particles [J].
    pub kinetic_energy: f64,
}

/// A tensile curve and its peak.
#[derive(Debug, Clone, PartialEq)]
pub struct TensileCurve {
    /// Samples in order (the first at zero displacement).
    pub samples: Vec<StressSample>,
    /// Index of the sample with the largest cross-section stress.
    pub peak: usize,
    /// Strength: the peak cross-section stress [Pa].
    pub strength: f64,
    /// Cross-section area A = L_x L_y [m^2].
    pub area: f64,
    /// Top-layer velocity [m/s].
    pub velocity: f64,
    /// Mean radius [m].
    pub radius: f64,
    /// Steps run.
    pub steps: u64,
}

impl TensileCurve {
    /// The sample at the peak.
    pub fn peak_sample(&self) -> &StressSample {
        &self.samples[self.peak]
    }

    /// Whether the curve rises to an interior peak and softens: the peak exceeds the first
    /// sample by `rise` x peak, is not the last sample, and the last sample is below
    /// `(1 - soften)` x peak.
    pub fn rises_peaks_softens(&self, rise: f64, soften: f64) -> bool {
        let first = self.samples[0].cross_section;
        let last = self.samples[self.samples.len() - 1].cross_section;
        self.strength > 0.0
            && self.strength - first >= rise * self.strength
            && self.peak + 1 < self.samples.len()
            && last <= (1.0 - soften) * self.strength
    }
}

/// The stress measures of the current state (from the forces of the last step).
/// `displacement` is the top layer's displacement since it was fixed [m]; z_mid is
/// (z_bottom + z_top + displacement) / 2.
pub fn measure<C: ContactLaw, W: Wetting>(
    sim: &Simulation<C, W>,
    layers: &Layers,
    displacement: f64,
    with_love_weber: bool,
) -> StressSample {
    let p = &sim.particles;
    let l = sim.domain.lengths();
    let area = l.x * l.y;
    let z_mid = 0.5 * (layers.z_bottom + layers.z_top + displacement);
    let role = &layers.role;
    // Accumulators: force on the lower particle from the upper across z_mid, force on the
    // top layer and on the bottom layer from outside.
    let (mut cross, mut cross_cap, mut top, mut bottom) = (0.0, 0.0, 0.0, 0.0);
    let mut add = |i: usize, j: usize, f_on_i: f64, capillary: bool| {
        let (zi, zj) = (p.position[i].z, p.position[j].z);
        if (zi < z_mid) != (zj < z_mid) {
            // Force on the lower particle, z component.
            let f_lower = if zi < zj { f_on_i } else { -f_on_i };
            cross += f_lower;
            if capillary {
                cross_cap += f_lower;
            }
        }
        match (role[i], role[j]) {
            (Role::Top, r) if r != Role::Top => top += f_on_i,
            (r, Role::Top) if r != Role::Top => top -= f_on_i,
            _ => {}
        }
        match (role[i], role[j]) {
            (Role::Bottom, r) if r != Role::Bottom => bottom += f_on_i,
            (r, Role::Bottom) if r != Role::Bottom => bottom -= f_on_i,
            _ => {}
        }
    };
    for (k, &(i, j)) in sim.neighbours.pairs.iter().enumerate() {
        let pf = &sim.pair_force[k];
        if pf.touching() {
            add(i as usize, j as usize, pf.force.z, false);
        }
    }
    let evals = sim.wetting.evaluations();
    for (&(i, j), e) in sim.wetting.last_pairs().iter().zip(evals) {
        add(i as usize, j as usize, e.force.z, true);
    }
    let n_b = evals.len();
    StressSample {
        time: 0.0,
        displacement,
        displacement_ratio: displacement / mean_radius(sim),
        cross_section: cross / area,
        cross_section_capillary: cross_cap / area,
        reaction_top: -top / area,
        reaction_bottom: bottom / area,
        love_weber_zz: if with_love_weber {
            sim.observe().stress[2][2]
        } else {
            f64::NAN
        },
        bridges: n_b,
        coordination: 2.0 * n_b as f64 / p.len() as f64,
        mean_bridge_force: mean_bridge_force(sim),
        kinetic_energy: p.kinetic_energy(),
    }
}

fn mean_radius<C: ContactLaw, W: Wetting>(sim: &Simulation<C, W>) -> f64 {
    sim.particles.radius.iter().sum::<f64>() / sim.particles.len() as f64
}

/// The tensile test: the top layer moves up at `velocity` (the bottom layer stays fixed)
/// until its displacement reaches `max_displacement_ratio` x R (or the curve has softened,
/// see [`TensileOptions::stop_below_fraction`]); a sample every `sample_every` steps, each
/// passed to `progress`. The strength is the peak cross-section stress (the seed).
pub fn tensile<C: ContactLaw, W: Wetting>(
    sim: &mut Simulation<C, W>,
    layers: &Layers,
    options: &TensileOptions,
    progress: &mut dyn FnMut(&StressSample),
) -> Result<TensileCurve, EngineError> {
    tensile_observed(sim, layers, options, &mut |s, _| progress(s))
}

/// [`tensile`], with the simulation passed to `observe` beside each sample (read-only), so
/// that a caller can snapshot the state at the peak (e.g. [`Simulation::vtu`]) while the
/// test runs. The first call is at zero displacement.
pub fn tensile_observed<C: ContactLaw, W: Wetting>(
    sim: &mut Simulation<C, W>,
    layers: &Layers,
    options: &TensileOptions,
    observe: &mut dyn FnMut(&StressSample, &Simulation<C, W>),
) -> Result<TensileCurve, EngineError> {
    let v = require_positive("tensile.velocity", options.velocity)?;
    let max_ratio = require_positive("tensile.max_displacement_ratio", options.max_displacement_ratio)?;
    if let Some(f) = options.stop_below_fraction {
        if !(f.is_finite() && f > 0.0 && f < 1.0) {
            return Err(EngineError::InvalidParameter {
                name: "tensile.stop_below_fraction".into(),
                value: f,
                requirement: "in (0, 1)",
            });
        }
    }
    if options.sample_every == 0 {
        return Err(EngineError::InvalidParameter {
            name: "tensile.sample_every".into(),
            value: 0.0,
            requirement: "at least 1",
        });
    }
    if layers.role.len() != sim.particles.len() {
        return Err(EngineError::InvalidSetup(format!(
            "tensile: layers for {} particles, simulation has {}",
            layers.role.len(),
            sim.particles.len()
        )));
    }
    let r = mean_radius(sim);
    let l = sim.domain.lengths();
    let area = l.x * l.y;
    let p = &mut sim.particles;
    p.group_velocity[layers.top_group] = Vec3::new(0.0, 0.0, v);
    p.group_velocity[layers.bottom_group] = Vec3::ZERO;
    for i in 0..p.len() {
        if let Motion::Kinematic { group } = p.motion[i] {
            p.velocity[i] = p.group_velocity[group];
        }
    }
    let (t0, s0) = (sim.time, sim.step);
    let mut samples = Vec::new();
    let mut first = measure(sim, layers, 0.0, true);
    first.time = 0.0;
    observe(&first, sim);
    samples.push(first);
    let (mut peak, mut strength) = (0, first.cross_section);
    let mut below_since: Option<f64> = None;
    loop {
        sim.run(options.sample_every)?;
        let t = sim.time - t0;
        let d = v * t;
        let mut s = measure(sim, layers, d, true);
        s.time = t;
        observe(&s, sim);
        samples.push(s);
        if s.cross_section > strength {
            strength = s.cross_section;
            peak = samples.len() - 1;
            below_since = None;
        }
        if d >= max_ratio * r {
            break;
        }
        if let Some(f) = options.stop_below_fraction {
            if peak > 0 && s.cross_section < f * strength {
                let since = *below_since.get_or_insert(d);
                if d - since >= options.stop_window_ratio * r {
                    break;
                }
            } else {
                below_since = None;
            }
        }
    }
    Ok(TensileCurve {
        samples,
        peak,
        strength,
        area,
        velocity: v,
        radius: r,
        steps: sim.step - s0,
    })
}

/// The seed's REV materials and numerics (seed section 3.2; physics.md sections 6-7):
/// linear spring-dashpot K_n = 100 N/m at critical damping, Coulomb friction, toroidal
/// bridges (seed eqs. 1-4, 6) formed by condensation within 0.3 R, water.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeedRevParams {
    /// Density [kg/m^3] (the seed: 1500).
    pub density: f64,
    /// Normal stiffness K_n [N/m] (physics.md section 6: 100).
    pub stiffness: f64,
    /// Normal and tangential damping ratio (the seed: 1, critical).
    pub damping_ratio: f64,
    /// Friction coefficient (0.3, as the shipped seed-rev-wet scene).
    pub friction: f64,
    /// Surface tension [N/m] (water: 0.072).
    pub surface_tension: f64,
    /// Contact angle [rad] (0).
    pub contact_angle: f64,
    /// Condensation cut-off over R (the seed: 0.3).
    pub cutoff_ratio: f64,
    /// Time step [s]: 2.5e-9 = 0.04 of pi sqrt(m*/K_n) (at 5e-9 the frictional wet REV
    /// does not come to rest; see the protocol tests).
    pub dt: f64,
    /// Worker threads.
    pub threads: usize,
}

impl Default for SeedRevParams {
    fn default() -> Self {
        SeedRevParams {
            density: 1500.0,
            stiffness: 100.0,
            damping_ratio: 1.0,
            friction: 0.3,
            surface_tension: 0.072,
            contact_angle: 0.0,
            cutoff_ratio: 0.3,
            dt: 2.5e-9,
            threads: 1,
        }
    }
}

/// The simulation type of the seed's REV.
pub type SeedRev = Simulation<
    crate::contact::Composed<crate::contact::LinearSpringDashpot, crate::contact::Coulomb>,
    CapillaryStage<caking_capillary::toroidal::Toroidal>,
>;

/// Builds the seed's REV from sphere centres and radii [m] in `domain` (which must be open
/// in z for [`tensile`]), wetted at `saturation` by the stage's condensation rule.
pub fn seed_rev(
    centres: &[Vec3],
    radii: &[f64],
    domain: crate::domain::Domain,
    saturation: f64,
    params: &SeedRevParams,
) -> Result<SeedRev, EngineError> {
    use crate::capillary::CapillaryParams;
    use crate::contact::{Composed, Coulomb, LinearSpringDashpot};
    if centres.len() != radii.len() {
        return Err(EngineError::InvalidSetup(format!(
            "seed_rev: {} centres but {} radii",
            centres.len(),
            radii.len()
        )));
    }
    let spheres: Vec<crate::particles::Sphere> = centres
        .iter()
        .zip(radii)
        .map(|(&c, &r)| crate::particles::Sphere::at_rest(c, r, params.density))
        .collect();
    let particles = crate::particles::Particles::new(&spheres)?;
    let contact = Composed {
        normal: LinearSpringDashpot::new(params.stiffness, params.damping_ratio)?,
        tangential: Coulomb::new(params.friction, 2.0 / 7.0, params.damping_ratio)?,
    };
    let stage = CapillaryStage::new(
        caking_capillary::toroidal::Toroidal::boundary(),
        CapillaryParams {
            surface_tension: params.surface_tension,
            contact_angle: params.contact_angle,
            formation: Formation::Condensation {
                cutoff_ratio: params.cutoff_ratio,
            },
            volume: VolumeRule::Saturation(saturation),
            viscous_damping: 0.0,
        },
    )?;
    let settings = crate::sim::Settings {
        dt: params.dt,
        skin: None,
        gravity: None,
        damping: None,
        walls: vec![],
        threads: params.threads,
        energy: false,
    };
    Simulation::new(particles, domain, contact, stage, settings)
}

/// What [`distribute_humidity`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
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
    if !(humidity.is_finite() && humidity > 0.0 && humidity <= 1.0) {
        return Err(EngineError::InvalidParameter {
            name: "distribute_liquid.humidity".into(),
            value: humidity,
            requirement: "in (0, 1] (relative humidity as a fraction)",
        });
    }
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
    let ruptures = sim.wetting.ruptures;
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
            ruptured_at_once: (sim.wetting.ruptures - ruptures) as usize,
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
    /// [`Layers::fix`].
    fn fix_layers(&mut self, thickness: f64) -> Result<Layers, EngineError>;
    /// [`tensile_observed`], the simulation seen through [`crate::dynamics::Dynamics`].
    fn tensile(
        &mut self,
        layers: &Layers,
        options: &TensileOptions,
        observe: &mut dyn FnMut(&StressSample, &dyn crate::dynamics::Dynamics),
    ) -> Result<TensileCurve, EngineError>;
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
    fn mean_radius(&self) -> f64 {
        mean_radius(self)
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
