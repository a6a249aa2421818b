//! The box of a packing or a simulation: bounds, a boundary per axis, minimum image and
//! wrapping.

use crate::vec3::Vec3;

/// What bounds a [`Domain`] along one axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Boundary {
    /// Periodic: centres wrap into `[min, max)` and separations take the minimum image.
    Periodic,
    /// Open: the bounds only size the cell grid; particles may leave them, and nothing
    /// confines them but what a scene adds (kinematic layers of particles). The engine's
    /// non-periodic axes are open.
    Open,
    /// Two flat walls at `min` and `max`: every whole sphere lies in `[min, max]`. The
    /// packing's non-periodic axes are walled; the engine's box has no walls of its own
    /// (its planar walls are separate objects) and refuses them.
    Walled,
}

impl Boundary {
    /// Whether the axis is periodic.
    #[inline]
    pub fn is_periodic(self) -> bool {
        self == Boundary::Periodic
    }

    /// Per axis: periodic where `periodic` is true, `otherwise` elsewhere.
    pub fn periodic_or(periodic: [bool; 3], otherwise: Boundary) -> [Boundary; 3] {
        periodic.map(|p| if p { Boundary::Periodic } else { otherwise })
    }
}

/// A box that cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// A corner coordinate is NaN or infinite.
    #[error("domain.{corner}[{axis}] = {value} must be finite")]
    NotFinite {
        /// `min` or `max`.
        corner: &'static str,
        /// Axis index (0, 1, 2 for x, y, z).
        axis: usize,
        /// The offending coordinate [m].
        value: f64,
        /// The box's lower bound on that axis [m].
        min: f64,
        /// The box's upper bound on that axis [m].
        max: f64,
    },
    /// The upper corner is not above the lower one on some axis.
    #[error("domain.max[{axis}] = {max} must be greater than domain.min[{axis}] = {min}")]
    Empty {
        /// Axis index (0, 1, 2 for x, y, z).
        axis: usize,
        /// Lower bound [m].
        min: f64,
        /// Upper bound [m].
        max: f64,
    },
}

/// An axis-aligned box [m] with a [`Boundary`] per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    /// Lower corner [m].
    pub min: Vec3,
    /// Upper corner [m].
    pub max: Vec3,
    /// The boundary along each axis (x, y, z).
    pub boundary: [Boundary; 3],
}

impl Domain {
    /// A box periodic along the axes marked `true` and open along the others (the engine's
    /// box): finite bounds with max > min on every axis.
    pub fn new(min: Vec3, max: Vec3, periodic: [bool; 3]) -> Result<Self, GeometryError> {
        Self::with_boundary(min, max, Boundary::periodic_or(periodic, Boundary::Open))
    }

    /// A box with the given boundary per axis: finite bounds with max > min on every axis.
    pub fn with_boundary(min: Vec3, max: Vec3, boundary: [Boundary; 3]) -> Result<Self, GeometryError> {
        for axis in 0..3 {
            let (lo, hi) = (min[axis], max[axis]);
            for (corner, value) in [("min", lo), ("max", hi)] {
                if !value.is_finite() {
                    return Err(GeometryError::NotFinite {
                        corner,
                        axis,
                        value,
                        min: lo,
                        max: hi,
                    });
                }
            }
            if hi <= lo {
                return Err(GeometryError::Empty {
                    axis,
                    min: lo,
                    max: hi,
                });
            }
        }
        Ok(Domain { min, max, boundary })
    }

    /// The cube `[0, side]^3` [m] with the given boundary per axis.
    pub fn cube(side: f64, boundary: [Boundary; 3]) -> Result<Self, GeometryError> {
        Self::with_boundary(Vec3::ZERO, Vec3::new(side, side, side), boundary)
    }

    /// Whether each axis is periodic.
    #[inline]
    pub fn periodic(&self) -> [bool; 3] {
        self.boundary.map(Boundary::is_periodic)
    }

    /// Edge lengths [m].
    #[inline(always)]
    pub fn lengths(&self) -> Vec3 {
        self.max - self.min
    }

    /// Box volume [m^3].
    pub fn volume(&self) -> f64 {
        let l = self.lengths();
        l.x * l.y * l.z
    }

    /// The minimum image of a separation vector `d` [m]: along each periodic axis of
    /// length L, the `d - k L` (k an integer) of smallest magnitude, so |result| <= L/2.
    /// At an exact tie (|d - k L| = L/2 for two k) the image keeps the sign of `d`, so
    /// `min_image(-d) == -min_image(d)` bit for bit, and a separation already within
    /// [-L/2, L/2] is returned unchanged. The result is exact (no rounding): `d - L` and
    /// `d + L` are exact for |d| in (L/2, 1.5 L], the fast path every separation of
    /// positions inside the box takes; farther separations go through `%`, also exact.
    // Always inlined: called per pair per step in the engine's loops, across a crate
    // boundary.
    #[inline(always)]
    pub fn min_image(&self, mut d: Vec3) -> Vec3 {
        let l = self.lengths();
        if self.boundary[0].is_periodic() {
            d.x = fold(d.x, l.x);
        }
        if self.boundary[1].is_periodic() {
            d.y = fold(d.y, l.y);
        }
        if self.boundary[2].is_periodic() {
            d.z = fold(d.z, l.z);
        }
        d
    }

    /// Minimum-image separation `b - a` of two points given as arrays [m] (the packing's
    /// layout): [`Domain::min_image`] of the component differences.
    #[inline]
    pub fn separation(&self, a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        self.min_image(Vec3::from_array(b) - Vec3::from_array(a))
            .to_array()
    }

    /// Position `p` [m] wrapped into `[min, max)` along periodic axes (other axes
    /// untouched): unchanged when already inside (a comparison per axis), otherwise
    /// moved by a whole number of periods, landing on `min` where rounding would put it on
    /// `max` or just below `min`.
    #[inline]
    pub fn wrap(&self, mut p: Vec3) -> Vec3 {
        let l = self.lengths();
        if self.boundary[0].is_periodic() {
            p.x = wrap1(p.x, self.min.x, self.max.x, l.x);
        }
        if self.boundary[1].is_periodic() {
            p.y = wrap1(p.y, self.min.y, self.max.y, l.y);
        }
        if self.boundary[2].is_periodic() {
            p.z = wrap1(p.z, self.min.z, self.max.z, l.z);
        }
        p
    }

    /// The first periodic axis shorter than twice `range` [m] (where the minimum image
    /// would no longer be the only image within `range`), if any.
    pub fn axis_too_short(&self, range: f64) -> Option<usize> {
        let l = self.lengths();
        (0..3).find(|&a| self.boundary[a].is_periodic() && 2.0 * range >= l[a])
    }
}

/// One coordinate of [`Domain::min_image`] along a periodic axis of length `l`.
#[inline(always)]
fn fold(x: f64, l: f64) -> f64 {
    let half = 0.5 * l;
    if x > half {
        let y = x - l;
        if y <= half {
            y
        } else {
            fold_far(x, l)
        }
    } else if x < -half {
        let y = x + l;
        if y >= -half {
            y
        } else {
            fold_far(x, l)
        }
    } else {
        x
    }
}

/// [`fold`] for |x| > 1.5 l: `%` is exact and keeps the sign of `x`, and the last step
/// subtracts within a factor of two (exact by Sterbenz's lemma).
#[cold]
fn fold_far(x: f64, l: f64) -> f64 {
    let r = x % l;
    if r > 0.5 * l {
        r - l
    } else if r < -0.5 * l {
        r + l
    } else {
        r
    }
}

/// One coordinate of [`Domain::wrap`] along a periodic axis.
#[inline(always)]
fn wrap1(x: f64, min: f64, max: f64, l: f64) -> f64 {
    let u = x - min;
    if (0.0..l).contains(&u) {
        return x;
    }
    let w = x - l * (u / l).floor();
    if (min..max).contains(&w) {
        w
    } else {
        min
    }
}
