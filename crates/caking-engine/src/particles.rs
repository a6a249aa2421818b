//! Particle state, stored as a structure of arrays of f64 (spheres of any size).

use crate::error::{require_finite, require_positive, EngineError};
use crate::vec3::Vec3;

/// How a particle moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// Newton's laws (velocity Verlet).
    Free,
    /// Kinematic: moves with the velocity of group `group` whatever the forces (the seed's
    /// tensile layers); its angular velocity is held at zero.
    Kinematic {
        /// Index into [`Particles::group_velocity`].
        group: usize,
    },
}

/// One sphere as given by a user (for building [`Particles`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Centre [m].
    pub position: Vec3,
    /// Radius [m].
    pub radius: f64,
    /// Translational velocity [m/s].
    pub velocity: Vec3,
    /// Angular velocity [rad/s].
    pub angular_velocity: Vec3,
    /// Density [kg/m^3].
    pub density: f64,
}

impl Sphere {
    /// A sphere at rest.
    pub fn at_rest(position: Vec3, radius: f64, density: f64) -> Self {
        Sphere {
            position,
            radius,
            velocity: Vec3::ZERO,
            angular_velocity: Vec3::ZERO,
            density,
        }
    }
}

/// All particles, structure of arrays. Index = particle id.
#[derive(Debug, Clone, PartialEq)]
pub struct Particles {
    /// Centres [m].
    pub position: Vec<Vec3>,
    /// Velocities [m/s].
    pub velocity: Vec<Vec3>,
    /// Angular velocities [rad/s].
    pub angular_velocity: Vec<Vec3>,
    /// Total force of the current step [N].
    pub force: Vec<Vec3>,
    /// Total torque of the current step [N m].
    pub torque: Vec<Vec3>,
    /// Radii [m].
    pub radius: Vec<f64>,
    /// Masses m = 4/3 pi R^3 rho [kg].
    pub mass: Vec<f64>,
    /// Inverse masses [1/kg].
    pub inv_mass: Vec<f64>,
    /// Inverse moments of inertia 1/(2/5 m R^2) [1/(kg m^2)].
    pub inv_inertia: Vec<f64>,
    /// How each particle moves.
    pub motion: Vec<Motion>,
    /// Velocities of the kinematic groups [m/s].
    pub group_velocity: Vec<Vec3>,
}

impl Particles {
    /// Validated particles from spheres (radius and density positive, all finite).
    pub fn new(spheres: &[Sphere]) -> Result<Self, EngineError> {
        if spheres.is_empty() {
            return Err(EngineError::InvalidSetup("no particles".into()));
        }
        let n = spheres.len();
        let mut p = Particles {
            position: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            angular_velocity: Vec::with_capacity(n),
            force: vec![Vec3::ZERO; n],
            torque: vec![Vec3::ZERO; n],
            radius: Vec::with_capacity(n),
            mass: Vec::with_capacity(n),
            inv_mass: Vec::with_capacity(n),
            inv_inertia: Vec::with_capacity(n),
            motion: vec![Motion::Free; n],
            group_velocity: Vec::new(),
        };
        for (id, s) in spheres.iter().enumerate() {
            let r = require_positive(&format!("particle {id} radius"), s.radius)?;
            let rho = require_positive(&format!("particle {id} density"), s.density)?;
            for a in 0..3 {
                require_finite(&format!("particle {id} position"), s.position[a])?;
                require_finite(&format!("particle {id} velocity"), s.velocity[a])?;
                require_finite(&format!("particle {id} angular velocity"), s.angular_velocity[a])?;
            }
            let m = 4.0 / 3.0 * std::f64::consts::PI * r * r * r * rho;
            p.position.push(s.position);
            p.velocity.push(s.velocity);
            p.angular_velocity.push(s.angular_velocity);
            p.radius.push(r);
            p.mass.push(m);
            p.inv_mass.push(1.0 / m);
            p.inv_inertia.push(1.0 / (0.4 * m * r * r));
        }
        Ok(p)
    }

    /// Number of particles.
    #[inline]
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are no particles (never true for a validated set).
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Adds a kinematic group moving at `velocity` [m/s]; returns its index.
    pub fn add_group(&mut self, velocity: Vec3) -> usize {
        self.group_velocity.push(velocity);
        self.group_velocity.len() - 1
    }

    /// Makes particle `id` kinematic, following group `group`.
    pub fn set_kinematic(&mut self, id: usize, group: usize) -> Result<(), EngineError> {
        if group >= self.group_velocity.len() || id >= self.len() {
            return Err(EngineError::InvalidSetup(format!(
                "no particle {id} or group {group}"
            )));
        }
        self.motion[id] = Motion::Kinematic { group };
        self.velocity[id] = self.group_velocity[group];
        self.angular_velocity[id] = Vec3::ZERO;
        Ok(())
    }

    /// Largest radius [m].
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().copied().fold(0.0, f64::max)
    }

    /// Smallest mass [kg].
    pub fn min_mass(&self) -> f64 {
        self.mass.iter().copied().fold(f64::INFINITY, f64::min)
    }

    /// Total solid volume sum 4/3 pi R^3 [m^3].
    pub fn solid_volume(&self) -> f64 {
        self.radius
            .iter()
            .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
            .sum()
    }

    /// Translational + rotational kinetic energy of the free particles [J].
    pub fn kinetic_energy(&self) -> f64 {
        let mut e = 0.0;
        for i in 0..self.len() {
            if let Motion::Free = self.motion[i] {
                e += 0.5 * self.mass[i] * self.velocity[i].norm2()
                    + 0.5 / self.inv_inertia[i] * self.angular_velocity[i].norm2();
            }
        }
        e
    }
}

/// What a half kick reads (forces, torques, inverse masses, kinematic groups), borrowed
/// beside the velocities and positions it and the drift write.
pub(crate) struct Kick<'a> {
    force: &'a [Vec3],
    torque: &'a [Vec3],
    motion: &'a [Motion],
    inv_mass: &'a [f64],
    inv_inertia: &'a [f64],
    group_velocity: &'a [Vec3],
}

impl<'a> Kick<'a> {
    /// The kick's view of `p`, and its velocities, angular velocities and positions.
    #[allow(clippy::type_complexity)]
    pub(crate) fn split(p: &'a mut Particles) -> (Self, &'a mut [Vec3], &'a mut [Vec3], &'a mut [Vec3]) {
        let kick = Kick {
            force: &p.force,
            torque: &p.torque,
            motion: &p.motion,
            inv_mass: &p.inv_mass,
            inv_inertia: &p.inv_inertia,
            group_velocity: &p.group_velocity,
        };
        (kick, &mut p.velocity, &mut p.angular_velocity, &mut p.position)
    }

    /// Half kick of particle `i` by `h` [s]: a free particle's velocities gain F h / m and
    /// T h / I; a kinematic one takes its group's velocity and no spin.
    #[inline(always)]
    pub(crate) fn apply(&self, i: usize, h: f64, v: &mut Vec3, w: &mut Vec3) {
        match self.motion[i] {
            Motion::Free => {
                *v += self.force[i] * (self.inv_mass[i] * h);
                *w += self.torque[i] * (self.inv_inertia[i] * h);
            }
            Motion::Kinematic { group } => {
                *v = self.group_velocity[group];
                *w = Vec3::ZERO;
            }
        }
    }
}
