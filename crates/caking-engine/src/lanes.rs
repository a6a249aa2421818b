//! Four pairs at once: [`Lanes`] (one `f64` per pair, a `wide::f64x4`) and [`Vec3x4`] (a
//! [`Vec3`] per pair, structure of arrays), for the batched contact pass
//! ([`crate::contact::ContactLaw::pair4`]).
//!
//! Every operation is the one [`Vec3`] does, lane by lane, in the same order (`dot` is
//! x x' + y y' + z z' summed left to right, `cross` the same products and differences), and
//! the vector add, multiply, divide and square root round as the scalar ones do (IEEE 754,
//! no fused multiply-add), so a lane gives the bits of the scalar code for its pair. A
//! branch of the scalar code becomes a [`Lanes::select`] of both results.

use crate::vec3::Vec3;
use std::ops::{Add, Div, Mul, Neg, Sub};
use wide::CmpGt;

/// One `f64` per lane.
pub type Lanes = wide::f64x4;

/// The number of lanes: caking-capillary's, whose prepared forms answer four bridges at
/// once ([`caking_capillary::Prepared::force4`]).
pub const LANES: usize = caking_capillary::prepared::LANES;

/// Per-lane choice of a mask (all bits set or none, from a comparison) between two values.
#[inline(always)]
pub fn select(mask: Lanes, if_set: Lanes, otherwise: Lanes) -> Lanes {
    mask.blend(if_set, otherwise)
}

/// `-x` per lane: the sign bit flipped, as the scalar negation does (`wide`'s `-x` is
/// 0 - x, which turns -0 into +0 and +0 stays +0).
#[inline(always)]
pub fn negate(x: Lanes) -> Lanes {
    x ^ Lanes::splat(-0.0)
}

/// `f64::max(x, 0.0)` per lane: x where x > 0, else +0 (a NaN lane gives 0, as `max`
/// does).
#[inline(always)]
pub fn positive_part(x: Lanes) -> Lanes {
    let zero = Lanes::splat(0.0);
    select(greater(x, zero), x, zero)
}

/// Lanes where `a > b`.
#[inline(always)]
pub fn greater(a: Lanes, b: Lanes) -> Lanes {
    a.cmp_gt(b)
}

/// The lanes of `f(l)` for l = 0..4.
#[inline(always)]
pub fn gather(f: impl Fn(usize) -> f64) -> Lanes {
    Lanes::new([f(0), f(1), f(2), f(3)])
}

/// A vector per lane, structure of arrays.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vec3x4 {
    /// x of each lane.
    pub x: Lanes,
    /// y of each lane.
    pub y: Lanes,
    /// z of each lane.
    pub z: Lanes,
}

impl Vec3x4 {
    /// The lanes of `f(l)` for l = 0..4.
    #[inline(always)]
    pub fn gather(f: impl Fn(usize) -> Vec3) -> Self {
        let v = [f(0), f(1), f(2), f(3)];
        Vec3x4 {
            x: Lanes::new([v[0].x, v[1].x, v[2].x, v[3].x]),
            y: Lanes::new([v[0].y, v[1].y, v[2].y, v[3].y]),
            z: Lanes::new([v[0].z, v[1].z, v[2].z, v[3].z]),
        }
    }

    /// Lane `l` as a [`Vec3`].
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Vec3 {
        Vec3::new(
            self.x.as_array_ref()[l],
            self.y.as_array_ref()[l],
            self.z.as_array_ref()[l],
        )
    }

    /// The four lanes as [`Vec3`]s.
    #[inline(always)]
    pub fn lanes(&self) -> [Vec3; LANES] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        [0, 1, 2, 3].map(|l| Vec3::new(x[l], y[l], z[l]))
    }

    /// [`Vec3::dot`] per lane.
    #[inline(always)]
    pub fn dot(self, o: Vec3x4) -> Lanes {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// [`Vec3::cross`] per lane.
    #[inline(always)]
    pub fn cross(self, o: Vec3x4) -> Vec3x4 {
        Vec3x4 {
            x: self.y * o.z - self.z * o.y,
            y: self.z * o.x - self.x * o.z,
            z: self.x * o.y - self.y * o.x,
        }
    }

    /// [`Vec3::norm2`] per lane.
    #[inline(always)]
    pub fn norm2(self) -> Lanes {
        self.dot(self)
    }

    /// Per lane, `if_set` where `mask` is set, else `otherwise`.
    #[inline(always)]
    pub fn select(mask: Lanes, if_set: Vec3x4, otherwise: Vec3x4) -> Vec3x4 {
        Vec3x4 {
            x: select(mask, if_set.x, otherwise.x),
            y: select(mask, if_set.y, otherwise.y),
            z: select(mask, if_set.z, otherwise.z),
        }
    }
}

impl Add for Vec3x4 {
    type Output = Vec3x4;
    #[inline(always)]
    fn add(self, o: Vec3x4) -> Vec3x4 {
        Vec3x4 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}

impl Sub for Vec3x4 {
    type Output = Vec3x4;
    #[inline(always)]
    fn sub(self, o: Vec3x4) -> Vec3x4 {
        Vec3x4 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

impl Neg for Vec3x4 {
    type Output = Vec3x4;
    #[inline(always)]
    fn neg(self) -> Vec3x4 {
        Vec3x4 {
            x: negate(self.x),
            y: negate(self.y),
            z: negate(self.z),
        }
    }
}

impl Mul<Lanes> for Vec3x4 {
    type Output = Vec3x4;
    #[inline(always)]
    fn mul(self, s: Lanes) -> Vec3x4 {
        Vec3x4 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
}

impl Div<Lanes> for Vec3x4 {
    type Output = Vec3x4;
    #[inline(always)]
    fn div(self, s: Lanes) -> Vec3x4 {
        Vec3x4 {
            x: self.x / s,
            y: self.y / s,
            z: self.z / s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A vector per lane with no two components alike.
    fn sample(l: usize, k: f64) -> Vec3 {
        let t = (l as f64 + 1.0) * k;
        Vec3::new(t.sin() * 1e-6, (1.7 * t).cos() * 3e-7, (t * t).ln_1p() * -2e-6)
    }

    /// Every lane gives the bits of the scalar [`Vec3`] operation on its own pair.
    #[test]
    fn every_lane_has_the_bits_of_the_scalar_operation() {
        let (a, b) = (
            Vec3x4::gather(|l| sample(l, 0.37)),
            Vec3x4::gather(|l| sample(l, 1.91)),
        );
        let zeros = Vec3x4::gather(|l| Vec3::new(0.0, -0.0, if l % 2 == 0 { 0.0 } else { -0.0 }));
        let s = gather(|l| 0.3 + l as f64 * 1.37e-3);
        for l in 0..LANES {
            let (va, vb, vs) = (sample(l, 0.37), sample(l, 1.91), 0.3 + l as f64 * 1.37e-3);
            assert_eq!(a.dot(b).to_array()[l].to_bits(), va.dot(vb).to_bits());
            assert_eq!(a.norm2().to_array()[l].to_bits(), va.norm2().to_bits());
            let bits = |v: Vec3| v.to_array().map(f64::to_bits);
            assert_eq!(bits(a.cross(b).lane(l)), bits(va.cross(vb)));
            assert_eq!(bits((a + b).lane(l)), bits(va + vb));
            assert_eq!(bits((a - b).lane(l)), bits(va - vb));
            assert_eq!(bits((-a).lane(l)), bits(-va));
            assert_eq!(bits((-zeros).lane(l)), bits(-zeros.lane(l)), "the sign of a zero");
            assert_eq!(bits((a * s).lane(l)), bits(va * vs));
            assert_eq!(bits((a / s).lane(l)), bits(va / vs));
            assert_eq!(s.sqrt().to_array()[l].to_bits(), vs.sqrt().to_bits());
        }
    }

    /// A selection takes each lane from the side its mask names.
    #[test]
    fn a_selection_takes_each_lane_from_the_side_its_mask_names() {
        let a = gather(|l| l as f64);
        let mask = greater(a, Lanes::splat(1.5));
        assert_eq!(
            select(mask, a, Lanes::splat(-1.0)).to_array(),
            [-1.0, -1.0, 2.0, 3.0]
        );
        assert_eq!(
            positive_part(gather(|l| l as f64 - 1.5)).to_array(),
            [0.0, 0.0, 0.5, 1.5]
        );
    }
}
