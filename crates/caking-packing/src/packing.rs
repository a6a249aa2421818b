//! The packing itself: a box and the centres and radii of its spheres, with its invariants.

use crate::{Boundary, Domain, PackingError};

/// Axis names, for messages.
pub(crate) const AXES: [char; 3] = ['x', 'y', 'z'];

/// Checks that a range (largest centre distance of interest) fits the minimum-image rule
/// on every periodic axis of `domain`.
pub(crate) fn check_range(domain: &Domain, range: f64) -> Result<(), PackingError> {
    match domain.axis_too_short(range) {
        Some(k) => Err(PackingError::BoxTooSmall {
            axis: AXES[k],
            side: domain.lengths()[k],
            range,
        }),
        None => Ok(()),
    }
}

/// Relative tolerance on "inside a wall" when a packing is built from outside data
/// (a file written by another tool may round a touching sphere by a few ulps).
const WALL_TOLERANCE: f64 = 1e-9;

/// Spheres in a box.
///
/// Invariants, checked by [`Packing::new`]: as many radii as centres, at least one sphere,
/// every value finite, every radius positive; along a wall axis every sphere lies inside
/// the walls (to a relative `1e-9` of its radius); along a periodic axis every centre lies
/// in `[min, max]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Packing {
    domain: Domain,
    centres: Vec<[f64; 3]>,
    radii: Vec<f64>,
    seed: Option<u64>,
}

impl Packing {
    /// A packing from its parts; errors name the first sphere that breaks an invariant.
    pub fn new(
        domain: Domain,
        centres: Vec<[f64; 3]>,
        radii: Vec<f64>,
        seed: Option<u64>,
    ) -> Result<Self, PackingError> {
        if centres.len() != radii.len() {
            return Err(PackingError::InvalidPacking(format!(
                "{} centres but {} radii",
                centres.len(),
                radii.len()
            )));
        }
        if centres.is_empty() {
            return Err(PackingError::InvalidPacking("no spheres".into()));
        }
        if let Some(k) = domain.boundary.iter().position(|&b| b == Boundary::Open) {
            return Err(PackingError::InvalidPacking(format!(
                "the box is open along {}: a packing's box is periodic or walled on every axis",
                AXES[k]
            )));
        }
        for (i, (c, &r)) in centres.iter().zip(&radii).enumerate() {
            if !(r.is_finite() && r > 0.0) {
                return Err(PackingError::InvalidPacking(format!(
                    "sphere {i}: radius {r} is not positive"
                )));
            }
            for k in 0..3 {
                if !c[k].is_finite() {
                    return Err(PackingError::InvalidPacking(format!(
                        "sphere {i}: {} = {}",
                        AXES[k], c[k]
                    )));
                }
            }
        }
        if let Some(i) = first_outside(&domain, &centres, &radii) {
            let (c, r) = (centres[i], radii[i]);
            return Err(PackingError::InvalidPacking(format!(
                "sphere {i} (centre ({:e}, {:e}, {:e}) m, radius {r:e} m) is outside the box \
                 (walls: the whole sphere must be inside; periodic axes: the centre)",
                c[0], c[1], c[2]
            )));
        }
        Ok(Packing {
            domain,
            centres,
            radii,
            seed,
        })
    }

    /// The box.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// Sphere centres [m].
    pub fn centres(&self) -> &[[f64; 3]] {
        &self.centres
    }

    /// Sphere radii [m].
    pub fn radii(&self) -> &[f64] {
        &self.radii
    }

    /// The seed that generated the packing, if known.
    pub fn seed(&self) -> Option<u64> {
        self.seed
    }

    /// Number of spheres (at least one).
    pub fn len(&self) -> usize {
        self.radii.len()
    }

    /// Always false: a packing has at least one sphere (kept for the `len` convention).
    pub fn is_empty(&self) -> bool {
        self.radii.is_empty()
    }

    /// Total sphere volume `sum 4/3 pi r^3` [m^3] (overlaps, at most 1e-3 R, are ignored).
    pub fn solid_volume(&self) -> f64 {
        self.radii.iter().map(|r| sphere_volume(*r)).sum()
    }

    /// Porosity `1 - V_solid / V_box` [-], from the box and the radii only.
    pub fn porosity(&self) -> f64 {
        1.0 - self.solid_volume() / self.domain.volume()
    }

    /// Mean radius [m].
    pub fn mean_radius(&self) -> f64 {
        self.radii.iter().sum::<f64>() / self.len() as f64
    }
}

/// Volume of a sphere of radius `r`: `4/3 pi r^3` [m^3].
#[inline]
pub(crate) fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r * r * r
}

/// The first sphere outside the box: past a wall (beyond a relative `1e-9` of its radius) or,
/// along a periodic axis, with its centre outside `[min, max]`.
pub(crate) fn first_outside(domain: &Domain, centres: &[[f64; 3]], radii: &[f64]) -> Option<usize> {
    centres.iter().zip(radii).position(|(c, &r)| {
        (0..3).any(|k| {
            let (lo, hi, x) = (domain.min[k], domain.max[k], c[k]);
            if domain.boundary[k].is_periodic() {
                x < lo || x > hi
            } else {
                let slack = WALL_TOLERANCE * r;
                x - r < lo - slack || x + r > hi + slack
            }
        })
    })
}
