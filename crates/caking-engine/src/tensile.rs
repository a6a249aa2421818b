//! The seed's tensile test (section 3.2, physics.md section 7): two kinematic boundary
//! [`Layers`], the stress measures of a state ([`measure`]) and the pull itself, either in
//! one call ([`tensile`], [`tensile_observed`]) or sample by sample through a [`Pull`],
//! whose state a checkpoint can keep so that a killed test resumes with the same bits.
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

use serde::{Deserialize, Serialize};

use crate::capillary::Wetting;
use crate::census::{census, PlaneCensus};
use crate::contact::ContactLaw;
use crate::error::{require_positive, EngineError};
use crate::particles::Motion;
use crate::protocol::mean_bridge_force;
use crate::sim::Simulation;
use crate::vec3::Vec3;

/// Role of a particle in the tensile test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Role {
    /// Free particle of the sample.
    Free,
    /// Member of the fixed bottom layer.
    Bottom,
    /// Member of the driven top layer.
    Top,
}

/// The two kinematic boundary layers of the tensile test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
        if sim.domain.boundary[2].is_periodic() {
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

    /// Makes these layers kinematic again on a simulation rebuilt from the same scene and
    /// restored from a checkpoint (which keeps positions and velocities, not the groups):
    /// the two groups are added in the order [`Layers::fix`] added them, so they get the same
    /// indices, and every layer particle joins its group.
    ///
    /// Errors: a simulation with another particle count, or whose next groups would not
    /// have the recorded indices (it was not built from the same scene).
    pub fn reapply<C: ContactLaw, W: Wetting>(&self, sim: &mut Simulation<C, W>) -> Result<(), EngineError> {
        let p = &mut sim.particles;
        if self.role.len() != p.len() {
            return Err(EngineError::InvalidSetup(format!(
                "tensile: layers for {} particles, simulation has {}",
                self.role.len(),
                p.len()
            )));
        }
        let (bottom, top) = (p.add_group(Vec3::ZERO), p.add_group(Vec3::ZERO));
        if (bottom, top) != (self.bottom_group, self.top_group) {
            return Err(EngineError::InvalidSetup(format!(
                "tensile: the layers' groups were {} and {}, the rebuilt simulation gives {bottom} and {top}",
                self.bottom_group, self.top_group
            )));
        }
        for (i, r) in self.role.iter().enumerate() {
            match r {
                Role::Bottom => p.set_kinematic(i, bottom)?,
                Role::Top => p.set_kinematic(i, top)?,
                Role::Free => {}
            }
        }
        Ok(())
    }

    /// Sets the top layer moving up at `velocity` [m/s] and the bottom one at rest (the
    /// group velocities; particles already moving keep their velocity until the next kick).
    pub fn set_moving<C: ContactLaw, W: Wetting>(&self, sim: &mut Simulation<C, W>, velocity: f64) {
        let p = &mut sim.particles;
        p.group_velocity[self.top_group] = Vec3::new(0.0, 0.0, velocity);
        p.group_velocity[self.bottom_group] = Vec3::ZERO;
    }
}

/// Settings of [`tensile`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    /// The failure-plane census at the peak ([`crate::census`]).
    #[serde(default)]
    pub peak_census: Option<PlaneCensus>,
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
        if let Some(f_lower) = lower_z_force(&p.position, z_mid, i, j, f_on_i) {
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

/// For a pair i-j crossing the plane z = `plane_z` (one centre below, one at or above it),
/// the z-force on the lower particle given the z-force `f_on_i` [N] on i; `None` for a pair
/// on one side.
#[inline]
pub(crate) fn lower_z_force(position: &[Vec3], plane_z: f64, i: usize, j: usize, f_on_i: f64) -> Option<f64> {
    let (zi, zj) = (position[i].z, position[j].z);
    ((zi < plane_z) != (zj < plane_z)).then_some(if zi < zj { f_on_i } else { -f_on_i })
}

pub(crate) fn mean_radius<C: ContactLaw, W: Wetting>(sim: &Simulation<C, W>) -> f64 {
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
    let mut pull = Pull::start(sim, layers, options)?;
    observe(pull.last(), sim);
    loop {
        let done = pull.sample(sim, layers, options)?;
        observe(pull.last(), sim);
        if done {
            return Ok(pull.curve(sim));
        }
    }
}

fn check_options(options: &TensileOptions) -> Result<(), EngineError> {
    require_positive("tensile.velocity", options.velocity)?;
    require_positive("tensile.max_displacement_ratio", options.max_displacement_ratio)?;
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
    Ok(())
}

/// A tensile test in progress, between two samples: everything beyond the simulation's own
/// state that the rest of the pull depends on, so that a checkpoint holding it (and
/// [`Layers::reapply`] on the restored simulation) resumes the test with the same bits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pull {
    /// Samples so far (the first at zero displacement).
    pub samples: Vec<StressSample>,
    /// Index of the largest cross-section stress so far.
    pub peak: usize,
    /// That stress [Pa].
    pub strength: f64,
    /// Displacement [m] since which the stress has stayed below the early-end fraction of
    /// the peak, if it has.
    pub below_since: Option<f64>,
    /// Simulated time at the start of the pull [s].
    pub start_time: f64,
    /// Step at the start of the pull.
    pub start_step: u64,
    /// Top-layer velocity [m/s].
    pub velocity: f64,
    /// The failure-plane census at the peak so far (absent in checkpoints written before
    /// it existed; taken again at the next peak).
    #[serde(default)]
    pub peak_census: Option<PlaneCensus>,
}

impl Pull {
    /// Starts the pull: the top layer moves at `options.velocity`, the bottom one rests, and
    /// the first sample (zero displacement) is taken.
    pub fn start<C: ContactLaw, W: Wetting>(
        sim: &mut Simulation<C, W>,
        layers: &Layers,
        options: &TensileOptions,
    ) -> Result<Pull, EngineError> {
        check_options(options)?;
        if layers.role.len() != sim.particles.len() {
            return Err(EngineError::InvalidSetup(format!(
                "tensile: layers for {} particles, simulation has {}",
                layers.role.len(),
                sim.particles.len()
            )));
        }
        layers.set_moving(sim, options.velocity);
        let p = &mut sim.particles;
        for i in 0..p.len() {
            if let Motion::Kinematic { group } = p.motion[i] {
                p.velocity[i] = p.group_velocity[group];
            }
        }
        let mut first = measure(sim, layers, 0.0, true);
        first.time = 0.0;
        Ok(Pull {
            peak_census: Some(census(sim, layers, 0.0)),
            strength: first.cross_section,
            samples: vec![first],
            peak: 0,
            below_since: None,
            start_time: sim.time,
            start_step: sim.step,
            velocity: options.velocity,
        })
    }

    /// The latest sample.
    pub fn last(&self) -> &StressSample {
        &self.samples[self.samples.len() - 1]
    }

    /// Runs `sample_every` steps and takes a sample; `true` once the pull has ended (the
    /// displacement reached, or the curve softened for the early end).
    pub fn sample<C: ContactLaw, W: Wetting>(
        &mut self,
        sim: &mut Simulation<C, W>,
        layers: &Layers,
        options: &TensileOptions,
    ) -> Result<bool, EngineError> {
        let r = mean_radius(sim);
        sim.run(options.sample_every)?;
        let t = sim.time - self.start_time;
        let d = options.velocity * t;
        let mut s = measure(sim, layers, d, true);
        s.time = t;
        self.samples.push(s);
        if s.cross_section > self.strength {
            self.strength = s.cross_section;
            self.peak = self.samples.len() - 1;
            self.below_since = None;
            self.peak_census = Some(census(sim, layers, d));
        }
        if d >= options.max_displacement_ratio * r {
            return Ok(true);
        }
        if let Some(f) = options.stop_below_fraction {
            if self.peak > 0 && s.cross_section < f * self.strength {
                let since = *self.below_since.get_or_insert(d);
                if d - since >= options.stop_window_ratio * r {
                    return Ok(true);
                }
            } else {
                self.below_since = None;
            }
        }
        Ok(false)
    }

    /// The curve of the samples so far.
    pub fn curve<C: ContactLaw, W: Wetting>(&self, sim: &Simulation<C, W>) -> TensileCurve {
        let l = sim.domain.lengths();
        TensileCurve {
            samples: self.samples.clone(),
            peak: self.peak,
            strength: self.strength,
            area: l.x * l.y,
            velocity: self.velocity,
            radius: mean_radius(sim),
            steps: sim.step - self.start_step,
            peak_census: self.peak_census,
        }
    }
}
