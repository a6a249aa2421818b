//! The step's pass over the candidate pairs: each pair's separation is computed once, then
//! its contact force ([`ContactPass`]) and, where the pair has a liquid bridge, the bridge's
//! force, in the same loop.
//!
//! The capillary stage owns its bridges, so it drives the pass
//! ([`crate::capillary::Wetting::compute`]): it walks the candidate pairs with a cursor on
//! its bridges (both sorted by (i, j)), hands each pair's separation to the contact stage's
//! [`PairPass`] and evaluates the pair's bridge with the same separation. A scene without
//! bridges runs [`each_pair`], the contact pass alone. Before, the bridge loop was a second
//! pass that computed every bridge's separation again (its minimum image, its square root
//! and the loads of both centres).

use crate::contact::{ContactLaw, PairGeometry, TorqueArm};
use crate::domain::Domain;
use crate::exec::Exec;
use crate::particles::Particles;
use crate::sim::PairForce;
use crate::vec3::Vec3;

/// What a pass over the candidate pairs computes for one pair, given its separation.
pub trait PairPass: Sync {
    /// Per-pair output.
    type Force: Send;
    /// Per-pair state carried from step to step.
    type History: Send;
    /// The pair (i, j)'s output, from the minimum-image separation `d` = x_j - x_i [m] and
    /// its square `dist2` = |d|^2 [m^2].
    fn pair(
        &self,
        i: usize,
        j: usize,
        d: Vec3,
        dist2: f64,
        force: &mut Self::Force,
        history: &mut Self::History,
    );
}

/// Runs `pass` over the candidate pairs `pairs`, each writing its own `force` and `history`
/// element (the pass of a scene without bridges).
#[inline(always)]
pub(crate) fn each_pair<P: PairPass>(
    exec: &Exec,
    domain: &Domain,
    position: &[Vec3],
    pairs: &[(u32, u32)],
    pass: &P,
    force: &mut [P::Force],
    history: &mut [P::History],
) {
    exec.for_each_mut2(
        force,
        history,
        #[inline(always)]
        |k, f, h| {
            let (i, j) = (pairs[k].0 as usize, pairs[k].1 as usize);
            let d = domain.min_image(position[j] - position[i]);
            pass.pair(i, j, d, d.norm2(), f, h);
        },
    );
}

/// The contact stage's part of the pass: the contact law of a touching pair (and the
/// distant force of a law that has one).
pub(crate) struct ContactPass<'a, C: ContactLaw> {
    pub(crate) particles: &'a Particles,
    pub(crate) law: &'a C,
    pub(crate) dt: f64,
}

impl<C: ContactLaw> PairPass for ContactPass<'_, C> {
    type Force = PairForce<C::Arm>;
    type History = C::History;

    #[inline(always)]
    fn pair(&self, i: usize, j: usize, d: Vec3, dist2: f64, out: &mut Self::Force, hist: &mut Self::History) {
        let (particles, law) = (self.particles, self.law);
        let (ri, rj) = (particles.radius[i], particles.radius[j]);
        let sum = ri + rj;
        if dist2 >= sum * sum {
            *hist = C::History::default();
            *out = PairForce::<C::Arm>::default();
            if C::DISTANT {
                let dist = dist2.sqrt();
                let f = law.distant(dist - sum, ri * rj / sum);
                if f != 0.0 {
                    out.force = d * (f / dist);
                }
            }
            return;
        }
        let (vel, ang) = (&particles.velocity, &particles.angular_velocity);
        let dist = dist2.sqrt();
        let normal = d * (1.0 / dist);
        let (mi, mj) = (particles.mass[i], particles.mass[j]);
        let g = PairGeometry {
            normal,
            overlap: sum - dist,
            // The spin term (R_i w_i + R_j w_j) x n is normal to n: only a tangential law
            // can see it, so a frictionless law does not compute it.
            relative_velocity: if <C::Arm as TorqueArm>::ON {
                vel[i] - vel[j] + (ang[i] * ri + ang[j] * rj).cross(normal)
            } else {
                vel[i] - vel[j]
            },
            reduced_mass: mi * mj / (mi + mj),
            reduced_radius: ri * rj / sum,
        };
        let (mut force, tangential) = law.pair(&g, hist, self.dt);
        if C::DISTANT {
            force += normal * law.distant(0.0, g.reduced_radius);
        }
        *out = PairForce {
            force,
            arm: C::Arm::from_arm(normal.cross(tangential)),
        };
    }
}
