//! The simulation box: bounds, periodic axes, minimum image and wrapping.

use crate::error::{require_finite, EngineError};
use crate::vec3::Vec3;

/// An axis-aligned box [m], periodic in any subset of its axes.
///
/// Non-periodic axes are open: the bounds only size the cell grid (particles may leave
/// them; walls confine them where a scene wants confinement).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// Lower corner [m].
    pub min: Vec3,
    /// Upper corner [m].
    pub max: Vec3,
    /// Periodicity per axis.
    pub periodic: [bool; 3],
}

impl Domain {
    /// A validated box: finite bounds with max > min on every axis.
    pub fn new(min: Vec3, max: Vec3, periodic: [bool; 3]) -> Result<Self, EngineError> {
        for a in 0..3 {
            require_finite("domain.min", min[a])?;
            require_finite("domain.max", max[a])?;
            if max[a] <= min[a] {
                return Err(EngineError::InvalidParameter {
                    name: format!("domain.max[{a}]"),
                    value: max[a],
                    requirement: "greater than domain.min on the same axis",
                });
            }
        }
        Ok(Domain { min, max, periodic })
    }

    /// Edge lengths [m].
    #[inline]
    pub fn lengths(&self) -> Vec3 {
        self.max - self.min
    }

    /// Box volume [m^3].
    pub fn volume(&self) -> f64 {
        let l = self.lengths();
        l.x * l.y * l.z
    }

    /// Minimum-image form of a separation vector `d` [m] (periodic axes only), for
    /// separations of positions inside the box or within one box length of it
    /// (|d| < 1.5 L): one comparison per side instead of a division and a rounding.
    #[inline]
    pub fn min_image(&self, mut d: Vec3) -> Vec3 {
        let l = self.lengths();
        #[inline(always)]
        fn fold(x: f64, l: f64) -> f64 {
            if x > 0.5 * l {
                x - l
            } else if x < -0.5 * l {
                x + l
            } else {
                x
            }
        }
        if self.periodic[0] {
            d.x = fold(d.x, l.x);
        }
        if self.periodic[1] {
            d.y = fold(d.y, l.y);
        }
        if self.periodic[2] {
            d.z = fold(d.z, l.z);
        }
        d
    }

    /// Position `p` wrapped into the box along periodic axes (a comparison per axis for a
    /// position already inside, the usual case; a floor otherwise).
    #[inline]
    pub fn wrap(&self, mut p: Vec3) -> Vec3 {
        let l = self.lengths();
        #[inline(always)]
        fn wrap1(x: f64, min: f64, l: f64) -> f64 {
            let u = x - min;
            if (0.0..l).contains(&u) {
                x
            } else {
                x - l * (u / l).floor()
            }
        }
        if self.periodic[0] {
            p.x = wrap1(p.x, self.min.x, l.x);
        }
        if self.periodic[1] {
            p.y = wrap1(p.y, self.min.y, l.y);
        }
        if self.periodic[2] {
            p.z = wrap1(p.z, self.min.z, l.z);
        }
        p
    }
}
