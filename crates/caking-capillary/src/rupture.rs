//! Rupture-distance rules of the closed-form laws (Lian 1993, Willett 2000; physics.md section 4).
//!
//! A liquid bridge that keeps its volume V stretches until it breaks at the rupture gap
//! s_c (surface-to-surface). The closed-form laws take s_c from one of two fits; the
//! toroidal and exact laws compute their own (see [`crate::toroidal::rupture_gap`]).

use crate::error::{require_finite, require_non_negative, require_positive, CapillaryError};

/// Lian, Thornton & Adams (1993), J. Colloid Interface Sci. 161, 138, eq. 31:
/// `s_c = (1 + theta/2) V^(1/3)` [m], for `volume` V [m^3] and contact angle theta [rad].
///
/// Independent of the radius. LIGGGHTS's `easo` and `washino` use it (as
/// `(1 + 0.5 theta) cbrt(1000 V) 0.1`, the same number).
pub fn lian(volume: f64, contact_angle: f64) -> f64 {
    (1.0 + 0.5 * contact_angle) * volume.cbrt()
}

/// Willett et al. (2000), Langmuir 16, 9396, eq. 15 (full gap):
/// `s_c / R = (1 + theta/2) [(V/R^3)^(1/3) + 0.1 (V/R^3)^(2/3)]`, returned in metres, for
/// `volume` V [m^3], effective `radius` R [m] and contact angle theta [rad].
///
/// YADE's `Law2_ScGeom_ViscElCapPhys_Basic::critDist` applies this rule to every
/// `CapillarType`; within -1.3..+0.5 % of the exact rupture gap at theta = 0 (physics.md).
/// (YADE writes `pow(V*, 1/3.0)` and `pow(V*, 2.0/3.0)`; `cbrt` and its square agree with
/// them to a few ulps, far inside the 1e-9 of a YADE comparison, at a fraction of the cost.)
pub fn willett(volume: f64, radius: f64, contact_angle: f64) -> f64 {
    let v_star = volume / (radius * radius * radius);
    let v13 = v_star.cbrt();
    let s_star = (1.0 + 0.5 * contact_angle) * (v13 + 0.1 * v13 * v13);
    s_star * radius
}

/// Which rupture rule a closed-form law applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RuptureRule {
    /// [`lian`]: `(1 + theta/2) V^(1/3)`.
    Lian,
    /// [`willett`]: `(1 + theta/2) [(V/R^3)^(1/3) + 0.1 (V/R^3)^(2/3)] R`.
    Willett,
}

impl RuptureRule {
    /// Rupture gap [m] by this rule, with inputs checked: `volume` [m^3] >= 0, `radius`
    /// [m] > 0, `contact_angle` [rad] finite; all finite.
    pub fn gap(self, volume: f64, radius: f64, contact_angle: f64) -> Result<f64, CapillaryError> {
        require_non_negative("volume", volume)?;
        require_positive("radius", radius)?;
        require_finite("contact_angle", contact_angle)?;
        Ok(match self {
            RuptureRule::Lian => lian(volume, contact_angle),
            RuptureRule::Willett => willett(volume, radius, contact_angle),
        })
    }
}
