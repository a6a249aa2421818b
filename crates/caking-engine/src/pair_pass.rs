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

use crate::contact::{ContactLaw, PairGeometry, PairGeometry4, TorqueArm};
use crate::domain::Domain;
use crate::exec::Exec;
use crate::lanes::{gather, greater, negate, select, Lanes, Vec3x4, LANES};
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

    /// [`PairPass::pair`] of the four consecutive pairs of `group`; by default pair by pair.
    #[inline(always)]
    fn pair4(
        &self,
        group: &PairGroup,
        force: &mut [Self::Force; LANES],
        history: &mut [Self::History; LANES],
    ) {
        for (l, (f, h)) in force.iter_mut().zip(history.iter_mut()).enumerate() {
            let (i, j) = group.ij[l];
            self.pair(i, j, group.d[l], group.dist2[l], f, h);
        }
    }
}

/// Four consecutive candidate pairs, as the pass hands them to [`PairPass::pair4`]: their
/// indices, separations d = x_j - x_i and squares |d|^2, and per lane the radii, |d| and
/// the unit normal d / |d| (computed as [`crate::capillary::normal_and_gap`] does, so the
/// contact stage and the bridges share them, with that function's bits).
#[derive(Debug, Clone, Copy)]
pub struct PairGroup {
    /// (i, j) of each pair.
    pub ij: [(usize, usize); LANES],
    /// Minimum-image separations [m].
    pub d: [Vec3; LANES],
    /// Their squares [m^2].
    pub dist2: [f64; LANES],
    /// R_i [m].
    pub ri: Lanes,
    /// R_j [m].
    pub rj: Lanes,
    /// |d| [m].
    pub dist: Lanes,
    /// d / |d|, as d (1 / |d|).
    pub normal: Vec3x4,
}

impl PairGroup {
    /// The group of pairs `ij` at separations `d` (squares `dist2`), radii from `radius`.
    #[inline(always)]
    pub fn new(ij: [(usize, usize); LANES], d: [Vec3; LANES], dist2: [f64; LANES], radius: &[f64]) -> Self {
        Self::of_lanes(ij, Vec3x4::gather(|l| d[l]), Lanes::new(dist2), radius)
    }

    /// [`PairGroup::new`] from the separations and their squares as lanes.
    #[inline(always)]
    pub fn of_lanes(ij: [(usize, usize); LANES], d: Vec3x4, dist2: Lanes, radius: &[f64]) -> Self {
        let dist = dist2.sqrt();
        PairGroup {
            ri: gather(|l| radius[ij[l].0]),
            rj: gather(|l| radius[ij[l].1]),
            normal: d * (Lanes::splat(1.0) / dist),
            dist,
            ij,
            d: d.lanes(),
            dist2: dist2.to_array(),
        }
    }

    /// The group of pairs `ij` of particles at `position`: the separations x_j - x_i in
    /// lanes, their minimum images ([`min_image4`]) and squares ([`Vec3::norm2`]'s sum).
    #[inline(always)]
    pub fn at(
        ij: [(usize, usize); LANES],
        position: &[Vec3],
        radius: &[f64],
        domain: &Domain,
        periods: &[Option<f64>; 3],
    ) -> Self {
        let d = Vec3x4::gather(|l| position[ij[l].1]) - Vec3x4::gather(|l| position[ij[l].0]);
        let d = min_image4(domain, periods, d);
        Self::of_lanes(ij, d, d.norm2(), radius)
    }

    /// The surface gap |d| - R_i - R_j of each pair [m].
    #[inline(always)]
    pub fn gap(&self) -> Lanes {
        self.dist - self.ri - self.rj
    }
}

/// The period of each axis of `domain` where it is periodic, for [`min_image4`].
pub(crate) fn periods(domain: &Domain) -> [Option<f64>; 3] {
    let l = domain.lengths();
    [0, 1, 2].map(|a| domain.boundary[a].is_periodic().then_some(l[a]))
}

/// [`Domain::min_image`] of four separations, `periods` the domain's ([`periods`]). Along a
/// periodic axis of period L, a lane beyond L/2 moves by one period, with the subtraction
/// or addition the scalar fold makes (so the same bits); a group with a lane still beyond
/// L/2 after that (more than 1.5 L apart, never for positions inside the box) takes the
/// scalar minimum image lane by lane.
#[inline(always)]
pub(crate) fn min_image4(domain: &Domain, periods: &[Option<f64>; 3], d: Vec3x4) -> Vec3x4 {
    let fold = |x: Lanes, l: f64| -> (Lanes, bool) {
        let (period, half) = (Lanes::splat(l), Lanes::splat(0.5 * l));
        let up = greater(x, half);
        let down = greater(negate(half), x);
        let y = select(up, x - period, select(down, x + period, x));
        let far = (up & greater(y, half)) | (down & greater(negate(half), y));
        (y, far.any())
    };
    let mut out = d;
    let mut far = false;
    for (axis, component) in [&mut out.x, &mut out.y, &mut out.z].into_iter().enumerate() {
        if let Some(l) = periods[axis] {
            let (y, beyond) = fold(*component, l);
            *component = y;
            far |= beyond;
        }
    }
    if far {
        return Vec3x4::gather(|l| domain.min_image(d.lane(l)));
    }
    out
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

    /// Four pairs with the vector form of the law ([`ContactLaw::pair4`]) where some of
    /// them touch: every lane is computed and the touching ones are kept; the other lanes
    /// take [`ContactPass::pair`] (zero force, a cleared history, a distant force).
    #[inline(always)]
    fn pair4(&self, g: &PairGroup, out: &mut [Self::Force; LANES], hist: &mut [Self::History; LANES]) {
        let (particles, law) = (self.particles, self.law);
        let sum = g.ri + g.rj;
        let reach = sum.to_array();
        let touching: [bool; LANES] = std::array::from_fn(|l| g.dist2[l] < reach[l] * reach[l]);
        if !touching.iter().any(|&t| t) {
            for l in 0..LANES {
                let (i, j) = g.ij[l];
                self.pair(i, j, g.d[l], g.dist2[l], &mut out[l], &mut hist[l]);
            }
            return;
        }
        let (vel, ang, mass) = (&particles.velocity, &particles.angular_velocity, &particles.mass);
        let (i, j) = (|l: usize| g.ij[l].0, |l: usize| g.ij[l].1);
        let relative = Vec3x4::gather(|l| vel[i(l)]) - Vec3x4::gather(|l| vel[j(l)]);
        let (mi, mj) = (gather(|l| mass[i(l)]), gather(|l| mass[j(l)]));
        let geometry = PairGeometry4 {
            normal: g.normal,
            overlap: sum - g.dist,
            relative_velocity: if <C::Arm as TorqueArm>::ON {
                let spin = Vec3x4::gather(|l| ang[i(l)]) * g.ri + Vec3x4::gather(|l| ang[j(l)]) * g.rj;
                relative + spin.cross(g.normal)
            } else {
                relative
            },
            reduced_mass: mi * mj / (mi + mj),
            reduced_radius: g.ri * g.rj / sum,
        };
        let mut updated = *hist;
        let (force, tangential) = law.pair4(&geometry, &mut updated, self.dt);
        let arm = g.normal.cross(tangential);
        // Each lane's results go straight to its outputs, read from the law's vectors:
        // copied first into per-lane arrays (one tuple for the group), they went through
        // the stack in pieces, and wide reloads of the narrow stores stalled.
        for l in 0..LANES {
            if touching[l] {
                let mut f = force.lane(l);
                if C::DISTANT {
                    f += g.normal.lane(l) * law.distant(0.0, geometry.reduced_radius.as_array_ref()[l]);
                }
                out[l].force = f;
                out[l].arm = C::Arm::from_arm(arm.lane(l));
                hist[l] = updated[l];
            } else if !C::DISTANT {
                // What `pair` writes for a pair apart, without its tests again.
                out[l] = PairForce::<C::Arm>::default();
                hist[l] = C::History::default();
            } else {
                let (i, j) = g.ij[l];
                self.pair(i, j, g.d[l], g.dist2[l], &mut out[l], &mut hist[l]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Composed, Coulomb, Hertz, LinearSpringDashpot, Off, VanDerWaals, WithVdw};
    use crate::particles::Sphere;
    use rstest::rstest;

    const R: f64 = 2.285e-6;

    /// Eight spheres in pairs (0, 1), (2, 3), ...: overlapping, just apart, exactly at
    /// contact and far, with polydisperse radii, spins and velocities.
    fn particles() -> Particles {
        let spheres: Vec<Sphere> = (0..16)
            .map(|p| {
                let t = p as f64;
                let radius = R * (1.0 + 0.13 * (t * 0.7).sin());
                let mut s = Sphere::at_rest(Vec3::new(t * 1e-5, 0.0, 0.0), radius, 1500.0);
                s.velocity = Vec3::new((t * 1.3).sin(), (t * 0.4).cos(), -0.2 * t) * 1e-2;
                s.angular_velocity = Vec3::new((t * 2.1).cos(), 0.3 * t, (t * 0.9).sin()) * 1e3;
                s
            })
            .collect();
        Particles::new(&spheres).unwrap()
    }

    /// Separations of four pairs: `kind` picks which touch (bit l set: lane l overlaps).
    fn separations(p: &Particles, ij: [(usize, usize); LANES], kind: u32, depth: f64) -> [Vec3; LANES] {
        std::array::from_fn(|l| {
            let (i, j) = ij[l];
            let sum = p.radius[i] + p.radius[j];
            let gap = if kind >> l & 1 == 1 {
                -depth * sum
            } else {
                0.05 * sum * l as f64
            };
            let dir = Vec3::new(0.6, -0.48 + 0.1 * l as f64, 0.64);
            dir * ((sum + gap) / dir.norm())
        })
    }

    /// The bits of everything a pass wrote (`{:?}` of an f64 names its bits, the sign of a
    /// zero included).
    fn bits<T: std::fmt::Debug>(v: &T) -> String {
        format!("{v:?}")
    }

    /// `pair4` writes, for each of four pairs, exactly what `pair` writes: for every mix of
    /// touching and separated lanes, at three depths (one at exact contact), from a history
    /// that sticks and from one that slides.
    fn check<C: ContactLaw>(law: C, stored: impl Fn(usize, bool) -> C::History) {
        let p = particles();
        let pass = ContactPass {
            particles: &p,
            law: &law,
            dt: 2.5e-9,
        };
        let ij = [(0, 1), (2, 3), (4, 9), (6, 15)];
        for kind in 0..16u32 {
            for depth in [1e-4, 3e-3, 0.0] {
                for slide in [false, true] {
                    let d = separations(&p, ij, kind, depth);
                    let dist2 = d.map(|v| v.norm2());
                    let mut out4 = [PairForce::<C::Arm>::default(); LANES];
                    let mut hist4: [C::History; LANES] = std::array::from_fn(|l| stored(l, slide));
                    let (mut out1, mut hist1) = (out4, hist4);
                    pass.pair4(&PairGroup::new(ij, d, dist2, &p.radius), &mut out4, &mut hist4);
                    for l in 0..LANES {
                        pass.pair(ij[l].0, ij[l].1, d[l], dist2[l], &mut out1[l], &mut hist1[l]);
                    }
                    let case = format!("touching lanes {kind:04b}, depth {depth}, sliding {slide}");
                    assert_eq!(bits(&out4), bits(&out1), "{case}");
                    assert_eq!(bits(&hist4), bits(&hist1), "{case}");
                }
            }
        }
    }

    /// A stored tangential displacement: none in lane 0, else one that sticks or slides.
    fn displacement(l: usize, slide: bool) -> Vec3 {
        let scale = if slide { 1e-6 } else { 1e-12 };
        Vec3::new(0.3 * l as f64, -0.7, 0.1 + l as f64) * (scale * l.min(1) as f64)
    }

    #[rstest]
    #[case::linear_coulomb(100.0, 0.3)]
    #[case::linear_coulomb_stiff(1e4, 0.5)]
    #[case::linear_coulomb_frictionless_limit(100.0, 0.0)]
    fn the_batched_linear_coulomb_pass_has_the_bits_of_the_pair_pass(
        #[case] stiffness: f64,
        #[case] mu: f64,
    ) {
        let law = Composed {
            normal: LinearSpringDashpot::new(stiffness, 1.0).unwrap(),
            tangential: Coulomb::new(mu, 2.0 / 7.0, 1.0).unwrap(),
        };
        check(law, displacement);
    }

    #[test]
    fn the_batched_hertz_coulomb_pass_has_the_bits_of_the_pair_pass() {
        let law = Composed {
            normal: Hertz::new(1e9, 0.3).unwrap(),
            tangential: Coulomb::new(0.3, 2.0 / 7.0, 1.0).unwrap(),
        };
        check(law, displacement);
    }

    #[test]
    fn the_batched_pass_with_van_der_waals_has_the_bits_of_the_pair_pass() {
        let law = WithVdw {
            contact: Composed {
                normal: LinearSpringDashpot::new(100.0, 1.0).unwrap(),
                tangential: Coulomb::new(0.3, 2.0 / 7.0, 1.0).unwrap(),
            },
            // A range that reaches some of the separated lanes and not others.
            vdw: VanDerWaals::new(1e-20, 4e-10, 5e-7).unwrap(),
        };
        check(law, displacement);
    }

    /// The four-lane minimum image has the bits of [`Domain::min_image`] lane by lane: inside
    /// half a period, just beyond it on either side, at exactly half a period, across the
    /// box, beyond 1.5 periods (the scalar fallback) and on open axes; a group's
    /// separations and squares ([`PairGroup::at`]) are those of the scalar pass.
    #[rstest]
    #[case::periodic([true; 3])]
    #[case::mixed([true, false, true])]
    #[case::open([false; 3])]
    fn the_four_lane_minimum_image_has_the_bits_of_the_scalar_one(#[case] periodic: [bool; 3]) {
        let domain = Domain::new(Vec3::new(-1.0, 0.0, 2.0), Vec3::new(3.0, 5.0, 2.5), periodic).unwrap();
        let l = domain.lengths();
        let periods = periods(&domain);
        let cases = |a: usize| -> Vec<f64> {
            let p = l[a];
            vec![
                0.0,
                -0.0,
                0.1 * p,
                -0.3 * p,
                0.5 * p,
                -0.5 * p,
                0.5 * p * (1.0 + 1e-15),
                -0.5 * p * (1.0 + 1e-15),
                0.97 * p,
                -0.99 * p,
                1.4 * p,
                -1.6 * p,
                3.7 * p,
            ]
        };
        let (xs, ys, zs) = (cases(0), cases(1), cases(2));
        let separations: Vec<Vec3> = (0..xs.len() * 4)
            .map(|k| {
                Vec3::new(
                    xs[k % xs.len()],
                    ys[(k / 3) % ys.len()],
                    zs[(k * 7 / 5) % zs.len()],
                )
            })
            .collect();
        let bits = |v: Vec3| v.to_array().map(f64::to_bits);
        for group in separations.chunks_exact(LANES) {
            let four = min_image4(&domain, &periods, Vec3x4::gather(|l| group[l]));
            for (l, &d) in group.iter().enumerate() {
                assert_eq!(bits(four.lane(l)), bits(domain.min_image(d)), "separation {d:?}");
            }
        }
        // A group of pairs of particles placed across the box.
        let p = particles();
        let position: Vec<Vec3> = (0..p.len())
            .map(|k| {
                Vec3::new(
                    -1.0 + 0.27 * k as f64,
                    4.9 - 0.31 * k as f64,
                    2.0 + 0.03 * k as f64,
                )
            })
            .collect();
        let ij = [(0, 15), (2, 3), (4, 9), (7, 14)];
        let group = PairGroup::at(ij, &position, &p.radius, &domain, &periods);
        for (l, &(i, j)) in ij.iter().enumerate() {
            let d = domain.min_image(position[j] - position[i]);
            assert_eq!(bits(group.d[l]), bits(d));
            assert_eq!(group.dist2[l].to_bits(), d.norm2().to_bits());
        }
    }

    /// The group's normal and gap are [`crate::capillary::normal_and_gap`]'s, lane by lane.
    #[test]
    fn the_group_normal_and_gap_have_the_bits_of_one_pair() {
        let p = particles();
        let ij = [(0, 1), (2, 3), (4, 9), (6, 15)];
        let d = separations(&p, ij, 0b0101, 3e-3);
        let group = PairGroup::new(ij, d, d.map(|v| v.norm2()), &p.radius);
        for (l, &(i, j)) in ij.iter().enumerate() {
            let (n, s) = crate::capillary::normal_and_gap(d[l], d[l].norm2(), p.radius[i], p.radius[j]);
            assert_eq!(bits(&group.normal.lane(l)), bits(&n));
            assert_eq!(group.gap().to_array()[l].to_bits(), s.to_bits());
        }
    }

    #[test]
    fn the_batched_frictionless_pass_has_the_bits_of_the_pair_pass() {
        let law = Composed {
            normal: LinearSpringDashpot::new(100.0, 1.0).unwrap(),
            tangential: Off,
        };
        check(law, |_, _| ());
    }
}
