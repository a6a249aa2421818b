//! The box that holds a packing: bounds, periodic axes, minimum-image separations and wrapping.

use crate::PackingError;

/// Axis names, for messages.
pub(crate) const AXES: [char; 3] = ['x', 'y', 'z'];

/// An axis-aligned box, periodic or bounded by flat walls along each axis.
///
/// Along a periodic axis a sphere centre lies in `[min, max)` and separations follow the
/// minimum-image convention; along a wall axis the whole sphere lies in `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// Lower corner [m].
    pub min: [f64; 3],
    /// Upper corner [m].
    pub max: [f64; 3],
    /// Whether each axis (x, y, z) is periodic; a non-periodic axis is bounded by two walls.
    pub periodic: [bool; 3],
}

impl Domain {
    /// A box with the given corners; errors if a side is not finite and positive.
    pub fn new(min: [f64; 3], max: [f64; 3], periodic: [bool; 3]) -> Result<Self, PackingError> {
        for k in 0..3 {
            if !min[k].is_finite() || !max[k].is_finite() || max[k] <= min[k] {
                return Err(PackingError::invalid(
                    "box",
                    format!("{} .. {} along {}", min[k], max[k], AXES[k]),
                    "the box corners must be finite with max > min",
                ));
            }
        }
        Ok(Domain { min, max, periodic })
    }

    /// A cube `[0, side]^3` [m].
    pub fn cube(side: f64, periodic: [bool; 3]) -> Result<Self, PackingError> {
        Self::new([0.0; 3], [side; 3], periodic)
    }

    /// Side lengths [m].
    pub fn lengths(&self) -> [f64; 3] {
        [
            self.max[0] - self.min[0],
            self.max[1] - self.min[1],
            self.max[2] - self.min[2],
        ]
    }

    /// Volume [m^3].
    pub fn volume(&self) -> f64 {
        let l = self.lengths();
        l[0] * l[1] * l[2]
    }

    /// Separation vector `b - a` [m], by the minimum-image convention along periodic axes.
    #[inline]
    pub fn separation(&self, a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        let mut d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        for (k, dk) in d.iter_mut().enumerate() {
            if self.periodic[k] {
                let l = self.max[k] - self.min[k];
                *dk -= l * (*dk / l).round();
            }
        }
        d
    }

    /// The point moved into `[min, max)` along periodic axes (other axes untouched) [m].
    #[inline]
    pub fn wrap(&self, mut p: [f64; 3]) -> [f64; 3] {
        for (k, pk) in p.iter_mut().enumerate() {
            if self.periodic[k] {
                let l = self.max[k] - self.min[k];
                let mut x = *pk - self.min[k];
                x -= l * (x / l).floor();
                // Rounding can give exactly l for a tiny negative x.
                if x >= l {
                    x -= l;
                }
                if x < 0.0 {
                    x = 0.0;
                }
                *pk = self.min[k] + x;
            }
        }
        p
    }

    /// Checks that a range (largest centre distance of interest) fits the minimum-image rule.
    pub(crate) fn check_range(&self, range: f64) -> Result<(), PackingError> {
        let l = self.lengths();
        for k in 0..3 {
            if self.periodic[k] && 2.0 * range >= l[k] {
                return Err(PackingError::BoxTooSmall {
                    axis: AXES[k],
                    side: l[k],
                    range,
                });
            }
        }
        Ok(())
    }
}
