//! The seed's toroidal liquid bridge between two equal spheres (seed eqs. 1-4, physics.md section 2).
//!
//! The meridian of the bridge is approximated by an arc of a circle of radius rho1 (the
//! meridional principal radius), whose lowest point, on the mid-plane, is the neck of
//! radius rho2. With R the sphere radius, psi the filling (half-filling) angle, theta the
//! contact angle and h the HALF gap (`gap = s = 2h`, the seed's `2h`):
//!
//! ```text
//! rho1 = (R (1 - cos psi) + h) / cos(psi + theta)                                   (seed eq. 3)
//! rho2 = R sin psi - rho1 (1 - sin(psi + theta))                                    (seed eq. 3)
//! Dp   = gamma (1/rho1 - 1/rho2)              suction, p_gas - p_liquid          (seed eqs. 1-2)
//! F_boundary = 2 pi R gamma sin psi [sin(psi + theta) + (R/2) sin psi (1/rho1 - 1/rho2)]  (seed eq. 4)
//! F_gorge    = pi gamma rho2 (1 + rho2/rho1)
//! ```
//!
//! Every function here takes the surface-to-surface `gap` s in metres and halves it
//! internally; all quantities are SI (m, m^3, rad, N/m, N, Pa).
//!
//! The condensation window: a bridge needs a positive neck and a non-negative suction,
//! rho2 >= rho1 > 0. Writing `rho2 >= rho1` without the division by cos(psi + theta),
//!
//! ```text
//! h <= H(psi) = R sin psi cos(psi + theta) / (2 - sin(psi + theta)) - R (1 - cos psi),
//! ```
//!
//! so the window at half gap h is `{psi : H(psi) >= h}` = [psi_min, psi_max]. H is zero
//! at psi = 0, rises to a single maximum at the peak angle psi_p(theta) and falls below
//! zero before psi = pi/2 - theta. The window closes at the gap `2 H(psi_p)` (0.30940 R
//! at theta = 0, the seed's "2h* > 0.3 stops condensation"). Working with H avoids the
//! pole of 1/rho2 inside (0, psi_min) that a root finder bracketing (0, pi/2) would find.
//!
//! The volume V(psi) is increasing on the window, so the filling angle for a given liquid
//! volume is a bracketed root on [psi_min, psi_max]; no root means no bridge (the volume is
//! outside [V(psi_min), V(psi_max)]). For a bridge that keeps its liquid this is the
//! toroidal rupture, and [`rupture_gap`] finds the largest gap where a bridge still exists.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::error::{require_finite, require_non_negative, require_positive, CapillaryError};
use crate::law::{BridgeForce, BridgeInput, BridgeOutcome, NoBridgeReason};

mod law;

/// `1 - cos x` without the cancellation of the direct form at small x.
#[inline]
fn one_minus_cos(x: f64) -> f64 {
    let s = (0.5 * x).sin();
    2.0 * s * s
}

/// Principal radii (rho1, rho2) in units of R, for the half gap `hs = h / R`.
#[inline]
fn reduced_radii(hs: f64, psi: f64, theta: f64) -> (f64, f64) {
    let a = psi + theta;
    let rho1 = (one_minus_cos(psi) + hs) / a.cos();
    let rho2 = psi.sin() - rho1 * (1.0 - a.sin());
    (rho1, rho2)
}

/// Volume in units of R^3 for the half gap `hs = h / R` (closed form of physics.md).
#[inline]
fn reduced_volume(hs: f64, psi: f64, theta: f64) -> f64 {
    let a = psi + theta;
    let (sin_a, cos_a) = a.sin_cos();
    let omc = one_minus_cos(psi);
    let z_c = hs + omc;
    let rho1 = z_c / cos_a;
    let rho2 = psi.sin() - rho1 * (1.0 - sin_a);
    let big_a = rho1 + rho2;
    let lens = 2.0
        * PI
        * (big_a * big_a * z_c - big_a * (z_c * rho1 * sin_a + rho1 * rho1 * (FRAC_PI_2 - a))
            + rho1 * rho1 * z_c
            - z_c * z_c * z_c / 3.0);
    let caps = (2.0 * PI / 3.0) * omc * omc * (3.0 - omc);
    lens - caps
}

/// H(psi) / R: the largest half gap (in units of R) at which psi lies in the window.
#[inline]
fn reduced_window_half_gap(psi: f64, theta: f64) -> f64 {
    let a = psi + theta;
    let (sin_a, cos_a) = a.sin_cos();
    psi.sin() * cos_a / (2.0 - sin_a) - one_minus_cos(psi)
}

/// dH/dpsi / R.
#[inline]
fn reduced_window_half_gap_slope(psi: f64, theta: f64) -> f64 {
    let a = psi + theta;
    let (sin_a, cos_a) = a.sin_cos();
    let d = 2.0 - sin_a;
    ((psi + a).cos() * d + psi.sin() * cos_a * cos_a) / (d * d) - psi.sin()
}

/// Reduced suction Dp R / gamma = 1/rho1 - 1/rho2 (rho in units of R).
#[inline]
fn reduced_suction(hs: f64, psi: f64, theta: f64) -> f64 {
    let (rho1, rho2) = reduced_radii(hs, psi, theta);
    1.0 / rho1 - 1.0 / rho2
}

/// Boundary force / (2 pi R gamma) (seed eq. 4).
#[inline]
fn reduced_boundary_force(hs: f64, psi: f64, theta: f64) -> f64 {
    let (rho1, rho2) = reduced_radii(hs, psi, theta);
    let sin_psi = psi.sin();
    sin_psi * ((psi + theta).sin() + 0.5 * sin_psi * (1.0 / rho1 - 1.0 / rho2))
}

/// Gorge force / (2 pi R gamma).
#[inline]
fn reduced_gorge_force(hs: f64, psi: f64, theta: f64) -> f64 {
    let (rho1, rho2) = reduced_radii(hs, psi, theta);
    0.5 * rho2 * (1.0 + rho2 / rho1)
}

/// Principal radii of the toroidal bridge (seed eq. 3).
///
/// `rho1 = (R (1 - cos psi) + s/2) / cos(psi + theta)` (meridional radius) and
/// `rho2 = R sin psi - rho1 (1 - sin(psi + theta))` (neck radius), both in metres, for
/// spheres of `radius` R [m] at surface-to-surface `gap` s [m], filling angle psi [rad]
/// and contact angle theta [rad]. No input checks: rho2 is negative below the window and
/// rho1 infinite at psi + theta = pi/2.
pub fn principal_radii(radius: f64, gap: f64, filling_angle: f64, contact_angle: f64) -> (f64, f64) {
    let (r1, r2) = reduced_radii(0.5 * gap / radius, filling_angle, contact_angle);
    (r1 * radius, r2 * radius)
}

/// Boundary (seed eq. 4) capillary force [N], attraction positive:
/// `F = 2 pi R gamma sin psi [sin(psi + theta) + (R/2) sin psi (1/rho1 - 1/rho2)]`.
///
/// Inputs as [`principal_radii`], plus `surface_tension` gamma [N/m]. The seed evaluates
/// the force on the wetted circle of the sphere; the force is negative (repulsive) outside
/// the condensation window. At s = 0 and psi -> 0 it tends to 2 pi R gamma cos theta.
pub fn boundary_force(
    radius: f64,
    gap: f64,
    filling_angle: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    2.0 * PI
        * radius
        * surface_tension
        * reduced_boundary_force(0.5 * gap / radius, filling_angle, contact_angle)
}

/// Gorge (neck) capillary force [N]: `F = pi gamma rho2 (1 + rho2/rho1)`, the surface
/// tension on the neck circle plus the suction on the neck area
/// (2 pi rho2 gamma + pi rho2^2 Dp). Inputs as [`boundary_force`].
pub fn gorge_force(
    radius: f64,
    gap: f64,
    filling_angle: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    2.0 * PI
        * radius
        * surface_tension
        * reduced_gorge_force(0.5 * gap / radius, filling_angle, contact_angle)
}

/// Liquid volume of the toroidal bridge [m^3] (physics.md section 2, closed form).
///
/// With a = psi + theta, z_c = h + R(1 - cos psi) = rho1 cos a and A = rho1 + rho2 the
/// distance from the axis to the centre of the meridian arc, the liquid between the
/// contact planes is `2 pi [A^2 z_c - A (z_c rho1 sin a + rho1^2 (pi/2 - a)) + rho1^2 z_c
/// - z_c^3/3]`, from which the two wetted caps `(2 pi / 3) R^3 (1 - cos psi)^2 (2 + cos psi)`
/// are subtracted. Inputs as [`principal_radii`].
pub fn volume(radius: f64, gap: f64, filling_angle: f64, contact_angle: f64) -> f64 {
    radius * radius * radius * reduced_volume(0.5 * gap / radius, filling_angle, contact_angle)
}

/// Suction Dp = p_gas - p_liquid = gamma (1/rho1 - 1/rho2) [Pa] (seed eqs. 1-2: twice
/// gamma / r_c). Positive inside the condensation window, zero on its edges.
pub fn suction(radius: f64, gap: f64, filling_angle: f64, contact_angle: f64, surface_tension: f64) -> f64 {
    surface_tension / radius * reduced_suction(0.5 * gap / radius, filling_angle, contact_angle)
}

/// The largest gap [m] at which the filling angle psi [rad] still lies in the condensation
/// window: `2 H(psi)`, `H(psi) = R sin psi cos(psi+theta) / (2 - sin(psi+theta)) - R(1 - cos psi)`
/// (rho2 = rho1 solved for h). Negative where psi is in no window at all.
pub fn window_gap_limit(radius: f64, filling_angle: f64, contact_angle: f64) -> f64 {
    2.0 * radius * reduced_window_half_gap(filling_angle, contact_angle)
}

/// The filling angle [rad] at which the condensation window closes, psi_p(theta): the
/// maximum of H(psi) (see [`window_gap_limit`]), found as the root of dH/dpsi on
/// (0, pi/2 - theta). 30 deg at theta = 0. Independent of the radius.
pub fn window_peak_angle(contact_angle: f64) -> f64 {
    // The engine asks again and again for the same contact angle: remember the last one
    // per thread (a pure function of theta, so the cache cannot change an answer).
    thread_local! {
        static LAST: std::cell::Cell<(u64, f64)> = const { std::cell::Cell::new((u64::MAX, f64::NAN)) };
    }
    let key = contact_angle.to_bits();
    let (last_key, last_psi) = LAST.with(|c| c.get());
    if last_key == key {
        return last_psi;
    }
    let psi = compute_window_peak_angle(contact_angle);
    LAST.with(|c| c.set((key, psi)));
    psi
}

fn compute_window_peak_angle(contact_angle: f64) -> f64 {
    let theta = contact_angle;
    let hi = FRAC_PI_2 - theta;
    // dH/dpsi = cos(theta)/(2 - sin theta) > 0 at psi = 0 and -(cos theta + sin psi) < 0 at
    // psi = pi/2 - theta, so the bracket is valid for every theta in [0, pi/2).
    let f = |p: f64| reduced_window_half_gap_slope(p, theta);
    let (fa, fb) = (f(0.0), f(hi));
    brent_root(f, 0.0, hi, fa, fb, 4.0 * f64::EPSILON, f64::MIN_POSITIVE, 200).unwrap_or(0.5 * hi)
}

/// Gap [m] at which the condensation window closes: `2 H(psi_p)`, where H is the window
/// half-gap limit of [`window_gap_limit`]. At theta = 0 this is `2 (2/sqrt 3 - 1) R =
/// 0.30940 R` (merging at psi = 30 deg); 0.3007 R at 10 deg, 0.2754 R at 20 deg, 0.2361 R
/// at 30 deg (physics.md section 2).
pub fn window_closing_gap(radius: f64, contact_angle: f64) -> f64 {
    let psi_p = window_peak_angle(contact_angle);
    2.0 * radius * reduced_window_half_gap(psi_p, contact_angle).max(0.0)
}

/// The reduced window [psi_min, psi_max] for half gap `hs = h/R` (None when closed), given
/// the peak angle.
fn reduced_window(hs: f64, theta: f64, psi_p: f64) -> Option<(f64, f64)> {
    let h_max = reduced_window_half_gap(psi_p, theta);
    if hs > h_max || hs.is_nan() || h_max.is_nan() {
        return None;
    }
    let f = |p: f64| reduced_window_half_gap(p, theta) - hs;
    let f_peak = h_max - hs;
    let psi_min = if hs == 0.0 {
        0.0
    } else {
        // f(0) = -hs < 0 <= f(psi_p).
        brent_root(
            f,
            0.0,
            psi_p,
            -hs,
            f_peak,
            4.0 * f64::EPSILON,
            f64::MIN_POSITIVE,
            200,
        )?
    };
    let hi = FRAC_PI_2 - theta;
    // f(pi/2 - theta) = -(1 - sin theta) - hs < 0.
    let psi_max = brent_root(
        f,
        psi_p,
        hi,
        f_peak,
        f(hi),
        4.0 * f64::EPSILON,
        f64::MIN_POSITIVE,
        200,
    )?;
    Some((psi_min, psi_max))
}

/// Condensation window (psi_min, psi_max) [rad] at `gap` [m]: the filling angles where
/// rho2 >= rho1 > 0 (seed fig. 2). `None` where the window is closed (gap beyond
/// [`window_closing_gap`]) or the inputs are not finite with radius > 0, gap >= 0 and
/// theta in [0, pi/2). At s = 0, theta = 0: (0, atan(4/3) = 53.1301 deg).
pub fn condensation_window(radius: f64, gap: f64, contact_angle: f64) -> Option<(f64, f64)> {
    if !(radius > 0.0 && radius.is_finite() && gap >= 0.0 && gap.is_finite()) {
        return None;
    }
    if !(0.0..FRAC_PI_2).contains(&contact_angle) {
        return None;
    }
    reduced_window(
        0.5 * gap / radius,
        contact_angle,
        window_peak_angle(contact_angle),
    )
}

fn check_geometry(radius: f64, gap: f64, contact_angle: f64) -> Result<(), CapillaryError> {
    require_positive("radius", radius)?;
    require_non_negative("gap", gap)?;
    check_contact_angle(contact_angle)
}

fn check_contact_angle(contact_angle: f64) -> Result<(), CapillaryError> {
    let theta = require_finite("contact_angle", contact_angle)?;
    if !(0.0..FRAC_PI_2).contains(&theta) {
        return Err(CapillaryError::OutOfRange {
            name: "contact_angle",
            value: theta,
            requirement: "in [0, pi/2) rad",
        });
    }
    Ok(())
}

/// Quartic root of the reduced volume: nearly linear in psi at contact (V ~ psi^4), which
/// keeps the bracketed root fast from V* = 1e-12 to 0.1.
#[inline]
fn volume_root_function(hs: f64, psi: f64, theta: f64, target_root4: f64) -> f64 {
    reduced_volume(hs, psi, theta).max(0.0).sqrt().sqrt() - target_root4
}

/// Filling angle in the window for reduced (hs, vs); None when the volume is outside the
/// window's volume range.
fn reduced_filling_angle(hs: f64, vs: f64, theta: f64, psi_p: f64) -> Result<Option<f64>, CapillaryError> {
    let Some((psi_min, psi_max)) = reduced_window(hs, theta, psi_p) else {
        return Ok(None);
    };
    let target = vs.sqrt().sqrt();
    let f = |p: f64| volume_root_function(hs, p, theta, target);
    let (f_lo, f_hi) = (f(psi_min), f(psi_max));
    if f_lo > 0.0 || f_hi < 0.0 {
        return Ok(None);
    }
    brent_root(
        f,
        psi_min,
        psi_max,
        f_lo,
        f_hi,
        4.0 * f64::EPSILON,
        f64::MIN_POSITIVE,
        200,
    )
    .map(Some)
    .ok_or_else(|| CapillaryError::NoConvergence {
        solver: "toroidal filling angle",
        detail: format!(
            "no convergence on [{psi_min}, {psi_max}] for V/R^3 = {vs}, s/R = {}",
            2.0 * hs
        ),
    })
}

/// Filling angle psi [rad] of a toroidal bridge of `volume` V [m^3] between equal spheres
/// of `radius` R [m] at `gap` s [m] with contact angle theta [rad].
///
/// Solved by Brent's bracketed root (on V^(1/4), nearly linear in psi) on the condensation
/// window [psi_min, psi_max], where V(psi) is increasing (the seed's "iterative
/// algorithm"). `Ok(None)`: no bridge (window closed, or V outside [V(psi_min), V(psi_max)],
/// or V = 0). Errors name a negative or non-finite input or a contact angle outside [0, pi/2).
pub fn filling_angle(
    radius: f64,
    gap: f64,
    volume: f64,
    contact_angle: f64,
) -> Result<Option<f64>, CapillaryError> {
    check_geometry(radius, gap, contact_angle)?;
    require_non_negative("volume", volume)?;
    if volume == 0.0 {
        return Ok(None);
    }
    let vs = volume / (radius * radius * radius);
    reduced_filling_angle(
        0.5 * gap / radius,
        vs,
        contact_angle,
        window_peak_angle(contact_angle),
    )
}

/// As [`filling_angle`], warm-started from `hint`, the filling angle [rad] of the same
/// bridge at the previous step (NaN or out of range: no hint, a cold solve).
///
/// From the hint, secant steps on V^(1/4) converge in two or three evaluations when the gap
/// has moved little. The result is accepted only if it converged and lies in the window
/// (H(psi) >= h, where V is increasing and the root is unique); otherwise, and whenever the
/// bridge may not exist, the cold bracketed solve decides. Same answers as
/// [`filling_angle`] to rounding.
pub fn filling_angle_warm(
    radius: f64,
    gap: f64,
    volume: f64,
    contact_angle: f64,
    hint: f64,
) -> Result<Option<f64>, CapillaryError> {
    check_geometry(radius, gap, contact_angle)?;
    require_non_negative("volume", volume)?;
    if volume == 0.0 {
        return Ok(None);
    }
    let vs = volume / (radius * radius * radius);
    let hs = 0.5 * gap / radius;
    if let Some(psi) = warm_secant(hs, vs, contact_angle, hint) {
        return Ok(Some(psi));
    }
    reduced_filling_angle(hs, vs, contact_angle, window_peak_angle(contact_angle))
}

/// Secant iteration from the hint; Some only when converged inside the window.
fn warm_secant(hs: f64, vs: f64, theta: f64, hint: f64) -> Option<f64> {
    let hi = FRAC_PI_2 - theta;
    if !(hint > 0.0 && hint < hi) {
        return None;
    }
    let target = vs.sqrt().sqrt();
    let f = |p: f64| volume_root_function(hs, p, theta, target);
    let mut x0 = hint;
    let mut f0 = f(x0);
    let mut x1 = hint * (1.0 + 1e-7);
    let mut f1 = f(x1);
    for _ in 0..12 {
        if f1 == f0 {
            break;
        }
        let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        if !(x2 > 0.0 && x2 < hi) {
            return None;
        }
        let step = (x2 - x1).abs();
        x0 = x1;
        f0 = f1;
        x1 = x2;
        f1 = f(x1);
        // Converged when the step is at rounding level, or the residual is (V^(1/4) to a
        // few ulps of the target: the next step would be below the rounding of psi).
        if step <= 8.0 * f64::EPSILON * x1 || f1.abs() <= 2.0 * f64::EPSILON * target {
            // Converged: accept only a root inside the window (where the root is unique).
            return (reduced_window_half_gap(x1, theta) >= hs).then_some(x1);
        }
    }
    None
}

/// Rupture gap [m] of a toroidal bridge that keeps its `volume` V [m^3]: the largest gap at
/// which V lies in [V(psi_min(s)), V(psi_max(s))].
///
/// V(psi_min(s)) increases from 0 at contact to V_c at the closing gap, where the window
/// collapses to psi_p and V(psi_max(s)) meets it. Small volumes (V <= V_c) rupture where
/// V(psi_min(s)) = V; larger ones where V(psi_max(s)) = V. Both are bracketed roots in the
/// gap (Brent), to rounding. Returns 0 where no bridge exists at any gap (V above the
/// largest window volume, about V* = 0.098 at theta = 0) and for V = 0.
pub fn rupture_gap(radius: f64, volume: f64, contact_angle: f64) -> Result<f64, CapillaryError> {
    require_positive("radius", radius)?;
    require_non_negative("volume", volume)?;
    check_contact_angle(contact_angle)?;
    if volume == 0.0 {
        return Ok(0.0);
    }
    let theta = contact_angle;
    let psi_p = window_peak_angle(theta);
    let vs = volume / (radius * radius * radius);
    let hs_close = reduced_window_half_gap(psi_p, theta).max(0.0);
    let v_close = reduced_volume(hs_close, psi_p, theta);
    // Window-edge volumes at half gap hs (the window is open on [0, hs_close]).
    let edge_volumes = |hs: f64| -> (f64, f64) {
        let hs = hs.min(hs_close);
        match reduced_window(hs, theta, psi_p) {
            Some((lo, hi)) => (
                reduced_volume(hs, lo, theta).max(0.0),
                reduced_volume(hs, hi, theta),
            ),
            None => (v_close, v_close),
        }
    };
    let no_convergence = || CapillaryError::NoConvergence {
        solver: "toroidal rupture gap",
        detail: format!("V/R^3 = {vs}, theta = {theta}"),
    };
    let tol = 4.0 * f64::EPSILON;
    let v_max_contact = edge_volumes(0.0).1;
    let hs_rupture = if vs <= v_close {
        // Only the lower edge binds: V(psi_min(s)) rises from 0 to v_close.
        let f = |hs: f64| edge_volumes(hs).0.sqrt().sqrt() - vs.sqrt().sqrt();
        let (fa, fb) = (f(0.0), f(hs_close));
        brent_root(f, 0.0, hs_close, fa, fb, tol, f64::MIN_POSITIVE, 300).ok_or_else(no_convergence)?
    } else {
        // Only the upper edge binds: V(psi_max(s)) rises, then falls to v_close < V.
        let g = |hs: f64| edge_volumes(hs).1 - vs;
        let start = if vs <= v_max_contact {
            0.0
        } else {
            let peak = golden_max(|hs| edge_volumes(hs).1, 0.0, hs_close, 1e-13);
            if g(peak) < 0.0 {
                return Ok(0.0);
            }
            peak
        };
        let (fa, fb) = (g(start), g(hs_close));
        brent_root(g, start, hs_close, fa, fb, tol, f64::MIN_POSITIVE, 300).ok_or_else(no_convergence)?
    };
    Ok(2.0 * hs_rupture * radius)
}

/// Filling angle [rad] of the toroidal bridge at a prescribed `suction` Dp [Pa] (>= 0),
/// gap [m], contact angle [rad] and surface tension [N/m] between spheres of `radius` [m].
///
/// The suction gamma (1/rho1 - 1/rho2) is zero on both window edges when s > 0 and has a
/// single maximum in between, so two filling angles share each suction; the physical one
/// is the larger (the branch continuous with the contact solution, where the suction falls
/// from infinity at psi = 0 to zero at psi_max). `Ok(None)`: no bridge at this suction and
/// gap (window closed or the suction above the window's maximum).
pub fn filling_angle_at_suction(
    radius: f64,
    gap: f64,
    suction: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> Result<Option<f64>, CapillaryError> {
    check_geometry(radius, gap, contact_angle)?;
    require_non_negative("suction", suction)?;
    require_positive("surface_tension", surface_tension)?;
    let theta = contact_angle;
    let hs = 0.5 * gap / radius;
    let Some((psi_min, psi_max)) = reduced_window(hs, theta, window_peak_angle(theta)) else {
        return Ok(None);
    };
    let us = suction * radius / surface_tension;
    if us == 0.0 {
        return Ok(Some(psi_max));
    }
    let f = |p: f64| reduced_suction(hs, p, theta);
    let peak = golden_max(f, psi_min, psi_max, 1e-14);
    let g = |p: f64| us - f(p);
    let g_peak = g(peak);
    if g_peak > 0.0 || g_peak.is_nan() {
        return Ok(None);
    }
    // us - f(psi_max) = us > 0.
    brent_root(
        g,
        peak,
        psi_max,
        g_peak,
        us,
        4.0 * f64::EPSILON,
        f64::MIN_POSITIVE,
        200,
    )
    .map(Some)
    .ok_or_else(|| CapillaryError::NoConvergence {
        solver: "toroidal filling angle at suction",
        detail: format!("u* = {us}, s/R = {}", 2.0 * hs),
    })
}

/// Which force of the toroidal bridge a [`Toroidal`] law reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceMethod {
    /// The seed's eq. 4, evaluated on the wetted circle of the sphere ([`boundary_force`]).
    Boundary,
    /// Evaluated at the neck ([`gorge_force`]); closer to the exact solution away from contact.
    Gorge,
}

/// The seed's toroidal bridge law (volume-controlled) and its suction-controlled variant.
///
/// For unequal spheres the law uses the effective radius R = 2 R1 R2 / (R1 + R2) in the
/// equal-sphere formulas (physics.md section 1; exact for equal spheres, the usual
/// Derjaguin-style approximation otherwise). Rupture is the volume leaving the window
/// ([`rupture_gap`]); beyond it the outcome is
/// [`NoBridgeReason::OutsideCondensationWindow`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Toroidal {
    /// Boundary (seed) or gorge force.
    pub method: ForceMethod,
}

impl Toroidal {
    /// The seed's law: boundary force (seed eq. 4).
    pub const fn boundary() -> Self {
        Self {
            method: ForceMethod::Boundary,
        }
    }

    /// Gorge (neck) force.
    pub const fn gorge() -> Self {
        Self {
            method: ForceMethod::Gorge,
        }
    }

    fn force(&self, radius: f64, gap: f64, psi: f64, theta: f64, gamma: f64) -> f64 {
        match self.method {
            ForceMethod::Boundary => boundary_force(radius, gap, psi, theta, gamma),
            ForceMethod::Gorge => gorge_force(radius, gap, psi, theta, gamma),
        }
    }

    fn outcome(&self, input: &BridgeInput, radius: f64, psi: Option<f64>) -> BridgeOutcome {
        match psi {
            None => BridgeOutcome::NoBridge(NoBridgeReason::OutsideCondensationWindow),
            Some(psi) => BridgeOutcome::Bridge(BridgeForce {
                force: self.force(radius, input.gap, psi, input.contact_angle, input.surface_tension),
                filling_angle: Some(psi),
                suction: Some(suction(
                    radius,
                    input.gap,
                    psi,
                    input.contact_angle,
                    input.surface_tension,
                )),
            }),
        }
    }
}

impl Default for Toroidal {
    fn default() -> Self {
        Self::boundary()
    }
}

/// Brent's bracketed root (Brent 1973, "Algorithms for minimization without derivatives",
/// ch. 4): inverse quadratic interpolation and secant steps, falling back to bisection, so
/// it never leaves [a, b] and converges at least as fast as bisection. `fa = f(a)` and
/// `fb = f(b)` must have opposite signs (or one be zero). Stops when the bracket is below
/// `rel_tol |x| + abs_tol`. None when the bracket is invalid or `max_iter` is exceeded.
#[allow(clippy::too_many_arguments)]
pub(crate) fn brent_root<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    fa: f64,
    fb: f64,
    rel_tol: f64,
    abs_tol: f64,
    max_iter: usize,
) -> Option<f64> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    if fa == 0.0 {
        return Some(a);
    }
    if fb == 0.0 {
        return Some(b);
    }
    if !(fa.is_finite() && fb.is_finite()) || (fa > 0.0) == (fb > 0.0) {
        return None;
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iter {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 0.5 * (rel_tol * b.abs() + abs_tol);
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Some(b);
        }
        if e.abs() < tol || fa.abs() <= fb.abs() {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < 3.0 * m * q - (tol * q).abs() && p < (0.5 * e * q).abs() {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return None;
        }
    }
    None
}

/// Golden-section search for the maximum of a unimodal function on [lo, hi], to a bracket
/// of `rel_tol` times the interval. Returns the best point seen.
pub(crate) fn golden_max<F: FnMut(f64) -> f64>(mut f: F, lo: f64, hi: f64, rel_tol: f64) -> f64 {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut a, mut b) = (lo, hi);
    let width = (hi - lo).abs();
    let mut x1 = b - INV_PHI * (b - a);
    let mut x2 = a + INV_PHI * (b - a);
    let mut f1 = f(x1);
    let mut f2 = f(x2);
    for _ in 0..200 {
        if (b - a).abs() <= rel_tol * width {
            break;
        }
        if f1 >= f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - INV_PHI * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + INV_PHI * (b - a);
            f2 = f(x2);
        }
    }
    if f1 >= f2 {
        x1
    } else {
        x2
    }
}
