//! The peer codes' closed-form bridge laws, as YADE 2023.02a and LIGGGHTS-PUBLIC 3.8.0 compute them.
//!
//! # YADE (`pkg/dem/ViscoelasticCapillarPM.cpp`, `Law2_ScGeom_ViscElCapPhys_Basic`)
//!
//! Conventions of YADE's `ViscElCapPhys` laws, which the functions below follow:
//! - R is `phys.R = 2 R1 R2 / (R1 + R2)` for two spheres (the sphere's radius against a
//!   wall), [`BridgeInput::effective_radius`].
//! - The gap is `s = -geom.penetrationDepth`, the surface-to-surface distance [m].
//! - `Vb` is the bridge volume [m^3]; `theta` is given to YADE in degrees and converted to
//!   radians (`theta * M_PI / 180`) before any formula; every function here takes radians.
//! - Rupture: `critDist = (1 + theta/2)((Vb/R^3)^(1/3) + 0.1 (Vb/R^3)^(2/3)) R`
//!   ([`crate::rupture::willett`]) for EVERY `CapillarType`.
//! - The capillary force acts only while `0 < s < critDist`: a bridge forms on touching
//!   contact (`penetrationDepth >= 0`) and, while the spheres overlap, only the
//!   visco-elastic contact force acts. The law types here answer at s = 0 too, with the
//!   s -> 0+ limit of the formula, so that the force is continuous at contact; a
//!   YADE-faithful engine mode applies no capillary force at s = 0.
//!
//! # LIGGGHTS (`src/cohesion_model_easo_capillary_viscous.h`, `..._washino_capillary_viscous.h`)
//!
//! Only the capillary part of the two cohesion models (their viscous terms are separate
//! effects). LIGGGHTS must run these models in `units cgs` (physics.md, peers.md); the
//! formulas are dimensionally consistent, so they are written here in SI, except for one
//! threshold: a bridge whose `volBond1000` = 1000 x (bond volume in run units) is below
//! 1e-14 exerts no force. In cgs that is a bond volume below 1e-17 cm^3 =
//! [`LIGGGHTS_MIN_BOND_VOLUME`] = 1e-23 m^3, which the laws answer as
//! [`NoBridgeReason::NoLiquid`]. (In SI units the same threshold, 1e-17 m^3, silently
//! zeroes every micrometre bridge: the reason LIGGGHTS runs in cgs.)
//!
//! - `easo/capillary/viscous`: Soulie et al. (2006) eqs. 13-14 with the two radii:
//!   `F = pi gamma sqrt(Ri Rj) (exp(A s / R2 + B) + C)`, R2 = max(Ri, Rj), V* = V / R2^3,
//!   `A = -1.1 V*^-0.53`, `B = (-0.148 ln V* - 0.96) theta^2 - 0.0082 ln V* + 0.48`,
//!   `C = 0.0018 ln V* + 0.078`. While overlapping, the s = 0 value (constant). Bond volume:
//!   each particle gives `0.5 V_liquid,i (1 - sqrt(1 - Rj^2/(Ri+Rj)^2))`
//!   ([`easo_bond_volume`]; 0.134 x liquid fraction x particle volume for equal spheres).
//!   Rupture: `s >= (1 + theta/2) V^(1/3)` (Lian; LIGGGHTS writes `cbrt(volBond1000) 0.1`),
//!   the bridge forming only after contact. (The neighbour cut-off
//!   `(maxSeparationDistanceRatio - 1)(Ri + Rj)` can end it earlier: a scene setting, not
//!   part of the law.)
//! - `washino/capillary/viscous`: Rabinovich et al. (2005) with `R_eff = Ri Rj / (Ri + Rj)`
//!   (R/2 for equal spheres): `F = 2 pi R_eff gamma [cos theta / (1 + s / (2 d_sp)) +
//!   sin alpha sin(alpha + theta)]`, `d_sp = (s/2)(-1 + sqrt(1 + 2V/(pi R_eff s^2)))`,
//!   `alpha = sqrt((s/R_eff)(-1 + sqrt(1 + 2V/(pi R_eff s^2))))`. While overlapping
//!   (`dist < 0`): `F = 2 pi R_eff gamma cos theta (1 - dist sqrt(pi R_eff / (2 V)))`
//!   ([`washino_force_overlap`]), so the force JUMPS at contact (from 2 pi R_eff gamma cos
//!   theta to the s -> 0+ limit, which keeps the sin alpha term). Bond volume
//!   `lbVolumeFraction (V_liquid,i + V_liquid,j)`, default fraction 0.05
//!   ([`washino_bond_volume`]). Stateless: forms and breaks at `s = (1 + theta/2) V^(1/3)`.
//!   The law answers s = 0 with LIGGGHTS's touching value 2 pi R_eff gamma cos theta (the
//!   `surfacesIntersect` branch; LIGGGHTS's `surfacesClose` branch is 0 x inf = NaN there).
//!
//! **The contact-angle trap.** LIGGGHTS reads `contactAngle` in degrees and converts it to
//! radians; both models then use `contactAngleEff = 0.5 *
//! contactAngle[itype] * contactAngle[jtype]` (a product of radians, not a mean): for
//! equal materials that is theta^2 / 2, not theta. The laws here take ONE contact angle
//! and use it as is, i.e. what LIGGGHTS intended; to reproduce a LIGGGHTS run with
//! theta != 0, pass [`liggghts_effective_contact_angle`]`(theta_i, theta_j)`. Compare at
//! theta = 0 where the two agree.
//!
//! Checked against the codes themselves: `tests/data/yade_pairs.py` (YADE 2023.02a, 552
//! bridges, all six types) and `tests/data/liggghts_pairs.py` (LIGGGHTS 3.8.0, easo and
//! washino, equal and unequal spheres, theta 0 and 30 deg) wrote the CSV files that
//! `tests/laws.rs` compares with: largest relative differences 7e-16 (YADE) and 2e-10
//! (LIGGGHTS, which writes 4/3 as 1.333333333).
//!
//! Every plain function below is the raw formula, without input checks, as the peer code
//! evaluates it: it can return NaN or infinity exactly where the peer's formula does (e.g.
//! Weigert's asin argument above 1). The law types check their inputs and answer such
//! cases, and negative (repulsive) values, with [`NoBridgeReason::OutsideLawDomain`].

use std::f64::consts::PI;

use crate::error::CapillaryError;
use crate::law::{BridgeForce, BridgeInput, BridgeLaw, BridgeOutcome, NoBridgeReason};
use crate::prepared::{BridgeSpec, ClosedKind, Form, Prepared};
use crate::rupture::RuptureRule;

/// Bond volume [m^3] below which LIGGGHTS's easo and washino models exert no force, for a
/// run in `units cgs` (`volBond1000 < 1e-14`, i.e. 1e-17 cm^3).
pub const LIGGGHTS_MIN_BOND_VOLUME: f64 = 1e-23;

/// Willett et al. (2000) numeric fit, as YADE's `Willett_numeric_f` [N].
///
/// `ln(F / (2 pi R gamma)) = f1 - f2 exp(f3 ln S + f4 ln^2 S)`, `S = (s/2) / sqrt(V/R)`,
/// with f1..f4 polynomials in `ln(V/R^3)` whose coefficients are quadratic in theta [rad]
/// (Willett 2000, appendix; coefficients as in YADE). `radius` R [m] (effective),
/// `gap` s [m], `volume` V [m^3], `contact_angle` theta [rad], `surface_tension` [N/m].
/// At s = 0 (where YADE applies no capillary force) the s -> 0+ limit of the exponential
/// term is used: 0 when f4 < 0 (the fit's range), so F = 2 pi R gamma exp(f1).
#[inline]
pub fn willett_numeric_force(
    radius: f64,
    gap: f64,
    volume: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    let r = radius;
    let [f1, f2, f3, f4] = willett_numeric_coefficients(volume / (r * r * r), contact_angle);
    let s_pl = (gap / 2.0) / (volume / r).sqrt();
    let growth = if s_pl > 0.0 {
        let ls = s_pl.ln();
        (f3 * ls + f4 * ls * ls).exp()
    } else {
        // Limit of exp(f3 x + f4 x^2) as x = ln S -> -infinity.
        match (f4.partial_cmp(&0.0), f3.partial_cmp(&0.0)) {
            (Some(std::cmp::Ordering::Less), _) => 0.0,
            (Some(std::cmp::Ordering::Greater), _) => f64::INFINITY,
            (_, Some(std::cmp::Ordering::Greater)) => 0.0,
            (_, Some(std::cmp::Ordering::Less)) => f64::INFINITY,
            _ => 1.0,
        }
    };
    let ln_fs = f1 - f2 * growth;
    ln_fs.exp() * 2.0 * PI * r * surface_tension
}

/// The coefficients f1..f4 of [`willett_numeric_force`] for `volume_ratio` V/R^3 [-] and
/// `contact_angle` theta [rad] (Willett 2000, appendix; YADE's `Willett_numeric_f`).
pub fn willett_numeric_coefficients(volume_ratio: f64, contact_angle: f64) -> [f64; 4] {
    let th1 = contact_angle;
    let th2 = contact_angle * contact_angle;
    let l = volume_ratio.ln();
    let f1 = (-0.44507 + 0.050832 * th1 - 1.1466 * th2)
        + (-0.1119 - 0.000411 * th1 - 0.1490 * th2) * l
        + (-0.012101 - 0.0036456 * th1 - 0.01255 * th2) * l * l
        + (-0.0005 - 0.0003505 * th1 - 0.00029076 * th2) * l * l * l;
    let f2 = (1.9222 - 0.57473 * th1 - 1.2918 * th2)
        + (-0.0668 - 0.1201 * th1 - 0.22574 * th2) * l
        + (-0.0013375 - 0.0068988 * th1 - 0.01137 * th2) * l * l;
    let f3 = (1.268 - 0.01396 * th1 - 0.23566 * th2)
        + (0.198 + 0.092 * th1 - 0.06418 * th2) * l
        + (0.02232 + 0.02238 * th1 - 0.009853 * th2) * l * l
        + (0.0008585 + 0.001318 * th1 - 0.00053 * th2) * l * l * l;
    let f4 = (-0.010703 + 0.073776 * th1 - 0.34742 * th2)
        + (0.03345 + 0.04543 * th1 - 0.09056 * th2) * l
        + (0.0018574 + 0.004456 * th1 - 0.006257 * th2) * l * l;
    [f1, f2, f3, f4]
}

/// Whether V/R^3 = `volume_ratio`, the scaled gap S = (s/2)/sqrt(V/R) = `scaled_gap` [-] and
/// `contact_angle` [rad] lie where Willett's numeric fit describes a bridge: f4 < 0 and
/// f2 > 0, so that the force falls from its contact value exp(f1) 2 pi R gamma as the gap
/// opens, and S below the fit's turning point ln S = -f3 / (2 f4), past which the polynomial
/// in ln S turns and the force would rise again. Outside (at theta = 0: V/R^3 below 1.1e-8 or
/// above 1.37) the polynomials are extrapolated far from Willett's data: the force is 0 at
/// contact and grows with the gap (V* = 1e-12 gave 23.8 x 2 pi R gamma just inside rupture).
pub fn willett_numeric_in_range(volume_ratio: f64, scaled_gap: f64, contact_angle: f64) -> bool {
    let [_, f2, f3, f4] = willett_numeric_coefficients(volume_ratio, contact_angle);
    f4 < 0.0 && f2 > 0.0 && (scaled_gap <= 0.0 || scaled_gap.ln() <= -f3 / (2.0 * f4))
}

/// Willett et al. (2000) analytic approximation (their eqs. 12-13), as YADE's
/// `Willett_analytic_f` [N]: `F = 2 pi R gamma cos theta / (1 + 2.1 S + 10 S^2)`,
/// `S = (s/2) / sqrt(V/R)`. Inputs as [`willett_numeric_force`]. At s = 0:
/// 2 pi R gamma cos theta.
#[inline]
pub fn willett_analytic_force(
    radius: f64,
    gap: f64,
    volume: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    let s_pl = (gap / 2.0) / (volume / radius).sqrt();
    let f_star = contact_angle.cos() / (1.0 + 2.1 * s_pl + 10.0 * s_pl.powi(2));
    f_star * (2.0 * PI * radius * surface_tension)
}

/// The parts of Weigert & Ripperger (1999) as YADE's `Weigert_f` computes them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeigertBridge {
    /// Capillary force [N] (their eq. 21).
    pub force: f64,
    /// Filling angle beta [rad] (their eq. 15, from the volume).
    pub filling_angle: f64,
    /// Suction Pk = gamma (1/r1 - 1/r2) [Pa] (their eq. 22).
    pub suction: f64,
}

/// Weigert & Ripperger (1999), as YADE's `Weigert_f`, with its intermediate values.
///
/// `Ca = 1 + 6 s / (2R)`, `Ct = 1 + 1.1 sin theta`,
/// `beta = asin((V / (0.12 Ca Ct (2R)^3))^(1/4))`,
/// `r1 = (2R (1 - cos beta) + s) / (2 cos(beta + theta))`,
/// `r2 = R sin beta + r1 (sin(beta + theta) - 1)`, `Pk = gamma (1/r1 - 1/r2)`,
/// `F = (pi/4)(2R)^2 sin^2 beta Pk + 2 pi R gamma sin beta sin(beta + theta)`.
/// Inputs as [`willett_numeric_force`]. NaN fields where YADE gets NaN (asin argument
/// above 1: large volumes at small gaps).
pub fn weigert(
    radius: f64,
    gap: f64,
    volume: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> WeigertBridge {
    let r = radius;
    let a = gap;
    let ca = 1.0 + 6.0 * a / (r * 2.0);
    let ct = 1.0 + 1.1 * contact_angle.sin();
    let beta = (volume / (0.12 * ca * ct * (2.0 * r).powi(3)))
        .powf(1.0 / 4.0)
        .asin();
    // 1 - cos(beta) written as 2 sin^2(beta / 2): no cancellation at small beta (tiny
    // volumes), where YADE's literal form cost up to 13712 ulps against yade-mpfr150.
    let one_minus_cos = 2.0 * (0.5 * beta).sin().powi(2);
    let r1 = (2.0 * r * one_minus_cos + a) / (2.0 * (beta + contact_angle).cos());
    let r2 = r * beta.sin() + r1 * ((beta + contact_angle).sin() - 1.0);
    let pk = surface_tension * (1.0 / r1 - 1.0 / r2);
    let force = PI / 4.0 * (2.0 * r).powi(2) * beta.sin().powi(2) * pk
        + surface_tension * PI * 2.0 * r * beta.sin() * (beta + contact_angle).sin();
    WeigertBridge {
        force,
        filling_angle: beta,
        suction: pk,
    }
}

/// Weigert & Ripperger (1999) force [N], as YADE's `Weigert_f` (see [`weigert`]).
#[inline]
pub fn weigert_force(radius: f64, gap: f64, volume: f64, contact_angle: f64, surface_tension: f64) -> f64 {
    weigert(radius, gap, volume, contact_angle, surface_tension).force
}

/// The Rabinovich quantities for gap `h` > 0: (`h / (2 d_sp)`, `alpha`), written as YADE
/// writes them, with the s -> 0 limits (0 and `(2V/(pi R^3))^(1/4)`) where `h^2`
/// underflows. `d_sp = (h/2)(-1 + sqrt(1 + 2V/(pi R h^2)))` (Rabinovich 2005 eq. 20),
/// `alpha = sqrt((h/R)(-1 + sqrt(1 + 2V/(pi R h^2))))` (eq. A3).
fn rabinovich_terms(radius: f64, h: f64, volume: f64) -> (f64, f64) {
    let x = 2.0 * volume / (PI * radius * h * h);
    if h > 0.0 && x.is_finite() {
        // sqrt(1 + x) - 1 written as x / (1 + sqrt(1 + x)): the same value without the
        // cancellation that YADE's literal form suffers at small x (tiny volumes near
        // rupture), which cost up to 2261 ulps against yade-mpfr150.
        let root_minus_one = x / (1.0 + (1.0 + x).sqrt());
        let dsp = h / 2.0 * root_minus_one;
        let alpha = (h / radius * root_minus_one).sqrt();
        (h / (2.0 * dsp), alpha)
    } else {
        let alpha0 = (2.0 * volume / (PI * radius)).sqrt().sqrt() / radius.sqrt();
        (0.0, alpha0)
    }
}

/// Rabinovich et al. (2005) force [N], as YADE's `Rabinovich_f` for s > 0:
/// `F = 2 pi R gamma cos theta / (1 + s/(2 d_sp)) + 2 pi R gamma sin alpha sin(theta + alpha)`
/// with d_sp (their eq. 20) and alpha (eq. A3) from the volume (see module docs).
/// Inputs as [`willett_numeric_force`].
///
/// At s = 0 this returns the s -> 0+ limit, alpha -> (2V/(pi R^3))^(1/4), so the force is
/// continuous at contact. YADE's own s = 0 branch sets alpha = 0 (giving 2 pi R gamma cos
/// theta), but YADE never applies it: its capillary force acts only for s > 0.
#[inline]
pub fn rabinovich_force(radius: f64, gap: f64, volume: f64, contact_angle: f64, surface_tension: f64) -> f64 {
    let r = radius;
    let (ratio, alpha) = rabinovich_terms(r, gap, volume);
    let mut f_c = -(2.0 * PI * r * surface_tension * contact_angle.cos()) / (1.0 + ratio);
    f_c -= 2.0 * PI * r * surface_tension * alpha.sin() * (contact_angle + alpha).sin();
    -f_c
}

/// Lambert et al. (2008) force [N] (their eq. 65, the first term of Rabinovich), as YADE's
/// `Lambert_f`: `F = 2 pi R gamma cos theta / (1 + s/(2 d_sp))`; 2 pi R gamma cos theta at
/// s = 0. Inputs as [`willett_numeric_force`].
#[inline]
pub fn lambert_force(radius: f64, gap: f64, volume: f64, contact_angle: f64, surface_tension: f64) -> f64 {
    let (ratio, _) = rabinovich_terms(radius, gap, volume);
    (2.0 * PI * radius * surface_tension * contact_angle.cos()) / (1.0 + ratio)
}

/// Soulie et al. (2006) force [N], as YADE's `Soulie_f` (equal radii R):
/// `F = pi gamma R (c + exp(a s/R + b))`, `V* = V/R^3`, `a = -1.1 V*^-0.53`,
/// `b = (-0.148 ln V* - 0.96) theta^2 - 0.0082 ln V* + 0.48`, `c = 0.0018 ln V* + 0.078`.
/// Inputs as [`willett_numeric_force`].
#[inline]
pub fn soulie_force(radius: f64, gap: f64, volume: f64, contact_angle: f64, surface_tension: f64) -> f64 {
    let r = radius;
    let v_star = volume / (r * r * r);
    let ln_v = v_star.ln();
    let a = -1.1 * v_star.powf(-0.53);
    let b = (-0.148 * ln_v - 0.96) * contact_angle * contact_angle - 0.0082 * ln_v + 0.48;
    let c = 0.0018 * ln_v + 0.078;
    PI * surface_tension * (r * r).sqrt() * (c + (a * gap / r + b).exp())
}

/// LIGGGHTS `easo/capillary/viscous` capillary force [N] (Soulie fit with both radii; see
/// module docs): `F = pi gamma sqrt(R1 R2) (exp(A s/R2 + B) + C)` with R2 = max(R1, R2),
/// V* = V/R2^3. `gap` s [m] >= 0 (overlap: pass 0, LIGGGHTS's constant overlap value),
/// `volume` V [m^3] the bond volume, `contact_angle` [rad] the effective angle,
/// `surface_tension` [N/m].
#[inline]
pub fn easo_force(
    radius1: f64,
    radius2: f64,
    gap: f64,
    volume: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    let r_big = if radius1 >= radius2 { radius1 } else { radius2 };
    let r_inv = 1.0 / r_big;
    let v_scaled = volume * r_inv * r_inv * r_inv;
    let ln_v = v_scaled.ln();
    let a = -1.1 * v_scaled.powf(-0.53);
    let b = (-0.148 * ln_v - 0.96) * contact_angle * contact_angle - 0.0082 * ln_v + 0.48;
    let c = 0.0018 * ln_v + 0.078;
    PI * surface_tension * (radius1 * radius2).sqrt() * ((a * gap / r_big + b).exp() + c)
}

/// LIGGGHTS `washino/capillary/viscous` capillary force [N] at `gap` s >= 0 [m]
/// (Rabinovich with R_eff = R1 R2 / (R1 + R2); see module docs). At s = 0 it returns
/// LIGGGHTS's touching value 2 pi R_eff gamma cos theta (its overlap branch at zero
/// overlap); for s > 0 the separated branch. Other inputs as [`easo_force`].
#[inline]
pub fn washino_force(
    radius1: f64,
    radius2: f64,
    gap: f64,
    volume: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    WashinoBridge::new(radius1, radius2, volume, contact_angle, surface_tension).force(gap)
}

/// One bridge of [`washino_force`]: what does not depend on the gap (the effective radius,
/// the touching value, the prefactors), computed once, so that a prepared bridge pays only
/// for the gap's part. [`washino_force`] is this, so the bits are the same by construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WashinoBridge {
    pub(crate) r_eff: f64,
    pub(crate) volume: f64,
    pub(crate) contact_angle: f64,
    /// 2 V [m^3].
    pub(crate) two_volume: f64,
    /// pi R_eff [m].
    pub(crate) pi_r_eff: f64,
    /// 2 pi R_eff gamma [N].
    pub(crate) scale: f64,
    pub(crate) cos_theta: f64,
    /// The force at s <= 0 [N].
    pub(crate) touching: f64,
}

impl WashinoBridge {
    /// The bridge of `volume` [m^3] between spheres of `radius1`, `radius2` [m].
    #[inline]
    pub fn new(radius1: f64, radius2: f64, volume: f64, contact_angle: f64, surface_tension: f64) -> Self {
        let r_eff = radius1 * radius2 / (radius1 + radius2);
        // At theta = 0 (the usual case) cos theta = 1 exactly: skip the call, same bits.
        let cos_theta = if contact_angle == 0.0 {
            1.0
        } else {
            contact_angle.cos()
        };
        WashinoBridge {
            r_eff,
            volume,
            contact_angle,
            two_volume: 2.0 * volume,
            pi_r_eff: PI * r_eff,
            scale: 2.0 * PI * r_eff * surface_tension,
            cos_theta,
            touching: washino_force_overlap(radius1, radius2, 0.0, volume, contact_angle, surface_tension),
        }
    }

    /// The force [N] at `gap` s [m] (s <= 0: the touching value).
    #[inline(always)]
    pub fn force(&self, gap: f64) -> f64 {
        if gap <= 0.0 {
            return self.touching;
        }
        let dist = gap;
        let prefactor = -1.0 + (1.0 + self.two_volume / (self.pi_r_eff * dist * dist)).sqrt();
        let (ratio, alpha) = if prefactor.is_finite() {
            let d_sp_sp = 0.5 * dist * prefactor;
            (dist / (2.0 * d_sp_sp), (dist / self.r_eff * prefactor).sqrt())
        } else {
            rabinovich_terms(self.r_eff, dist, self.volume)
        };
        // At theta = 0 sin(alpha + theta) = sin alpha exactly: one call, same bits. The
        // sines are `lane_math`'s (within 2 ulps of libm's), so that four bridges take one
        // vector series (`Prepared::force4`) with these bits.
        let sin_alpha = crate::lane_math::sin(alpha);
        let sin_alpha_theta = if self.contact_angle == 0.0 {
            sin_alpha
        } else {
            crate::lane_math::sin(alpha + self.contact_angle)
        };
        self.scale * (self.cos_theta / (1.0 + ratio) + sin_alpha * sin_alpha_theta)
    }
}

/// LIGGGHTS `washino/capillary/viscous` capillary force [N] while the spheres overlap by
/// `overlap` >= 0 [m] (`dist = -overlap`): `F = 2 pi R_eff gamma cos theta (1 - dist
/// sqrt(pi R_eff / (2 V)))`, growing with the overlap. Other inputs as [`easo_force`].
#[inline]
pub fn washino_force_overlap(
    radius1: f64,
    radius2: f64,
    overlap: f64,
    volume: f64,
    contact_angle: f64,
    surface_tension: f64,
) -> f64 {
    let r_eff = radius1 * radius2 / (radius1 + radius2);
    let dist = -overlap;
    // cos 0 = 1 exactly: the usual theta = 0 skips the call, same bits.
    let cos_theta = if contact_angle == 0.0 {
        1.0
    } else {
        contact_angle.cos()
    };
    2.0 * PI * r_eff * surface_tension * cos_theta * (1.0 - dist * (PI * r_eff / (2.0 * volume)).sqrt())
}

/// LIGGGHTS's effective contact angle [rad] of two particle types: `0.5 theta_i theta_j`,
/// the 3.8.0 formula (a bug: the intended mean is `(theta_i + theta_j)/2`). Pass its value
/// as the law's contact angle to reproduce a LIGGGHTS run.
pub fn liggghts_effective_contact_angle(theta_i: f64, theta_j: f64) -> f64 {
    0.5 * theta_i * theta_j
}

/// LIGGGHTS easo bond volume [m^3] from the particles' radii [m] and liquid contents
/// (`surfaceLiquidContent`, a volume FRACTION of the particle): each particle gives
/// `0.5 (4/3 pi Ri^3 c_i)(1 - sqrt(1 - Rj^2 / (Ri + Rj)^2))`.
pub fn easo_bond_volume(radius1: f64, radius2: f64, liquid_content1: f64, liquid_content2: f64) -> f64 {
    let sum = radius1 + radius2;
    let v1 = 4.0 / 3.0 * PI * radius1.powi(3) * liquid_content1;
    let v2 = 4.0 / 3.0 * PI * radius2.powi(3) * liquid_content2;
    0.5 * v1 * (1.0 - (1.0 - radius2 * radius2 / (sum * sum)).sqrt())
        + 0.5 * v2 * (1.0 - (1.0 - radius1 * radius1 / (sum * sum)).sqrt())
}

/// LIGGGHTS washino bond volume [m^3]: `volume_fraction (4/3 pi R1^3 c1 + 4/3 pi R2^3 c2)`
/// (`lbVolumeFraction`, default 0.05), from radii [m] and liquid contents (fractions).
pub fn washino_bond_volume(
    radius1: f64,
    radius2: f64,
    liquid_content1: f64,
    liquid_content2: f64,
    volume_fraction: f64,
) -> f64 {
    let v1 = 4.0 / 3.0 * PI * radius1.powi(3) * liquid_content1;
    let v2 = 4.0 / 3.0 * PI * radius2.powi(3) * liquid_content2;
    (v1 + v2) * volume_fraction
}

/// The common answer of a closed-form law: checks, rupture, then the formula's value (a
/// non-finite or negative value is outside the law's domain).
#[inline]
fn closed_form_outcome(
    input: &BridgeInput,
    rupture: Result<f64, CapillaryError>,
    min_volume: f64,
    force: impl FnOnce() -> (f64, Option<f64>, Option<f64>),
) -> Result<BridgeOutcome, CapillaryError> {
    input.validate()?;
    closed_form_checked(input, rupture, min_volume, force)
}

/// [`closed_form_outcome`] without the input checks (the caller made them).
#[inline(always)]
fn closed_form_checked(
    input: &BridgeInput,
    rupture: Result<f64, CapillaryError>,
    min_volume: f64,
    force: impl FnOnce() -> (f64, Option<f64>, Option<f64>),
) -> Result<BridgeOutcome, CapillaryError> {
    if input.volume == 0.0 || input.volume < min_volume {
        return Ok(BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid));
    }
    let s_c = rupture?;
    if input.gap >= s_c || s_c.is_nan() {
        return Ok(BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture));
    }
    let (f, filling_angle, suction) = force();
    // A bridge's force is positive and bounded: zero, negative, non-finite or past the
    // bound is the formula outside its domain, never a bridge.
    if !(f > 0.0 && f <= force_bound(input)) {
        return Ok(BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain));
    }
    Ok(BridgeOutcome::Bridge(BridgeForce {
        force: f,
        filling_angle,
        suction,
    }))
}

/// The largest force [N] of a closed-form bridge with the fixed inputs of `input`:
/// [`MAX_FORCE_OVER_2PI_R_GAMMA`] 2 pi R gamma, R the effective radius.
#[inline(always)]
fn force_bound(input: &BridgeInput) -> f64 {
    MAX_FORCE_OVER_2PI_R_GAMMA * 2.0 * PI * input.effective_radius() * input.surface_tension
}

/// Largest force of a closed-form bridge over 2 pi R gamma (R the effective radius): twice
/// the exact bridge's largest force, 2 pi R gamma (its s = 0, V -> 0 limit at theta = 0;
/// physics.md section 3). The fits stay below it wherever they describe a bridge:
/// Rabinovich's and washino's contact-line term sin alpha sin(alpha + theta) adds at most
/// 1 to cos theta, Soulie reaches 1.4 at V* = 1e-30, Willett numeric exp(f1) <= 1.8 in its
/// range. A value past it is a formula extrapolated out of its domain.
pub const MAX_FORCE_OVER_2PI_R_GAMMA: f64 = 2.0;

/// YADE's rupture rule for an input (Willett 2000 with the effective radius).
fn yade_rupture(input: &BridgeInput) -> Result<f64, CapillaryError> {
    RuptureRule::Willett.gap(input.volume, input.effective_radius(), input.contact_angle)
}

/// LIGGGHTS's rupture rule for an input (Lian 1993).
fn liggghts_rupture(input: &BridgeInput) -> Result<f64, CapillaryError> {
    RuptureRule::Lian.gap(input.volume, input.effective_radius(), input.contact_angle)
}

/// One closed-form law: a unit struct whose `BridgeLaw` impl combines a force formula,
/// a rupture rule and a minimum bond volume through [`closed_form_outcome`]; its prepared
/// form ([`ClosedKind`]) holds the checked inputs and the rupture gap, and evaluates the same
/// formula through [`prepared_force`].
macro_rules! closed_form_law {
    ($(#[$doc:meta])* $name:ident, $law_name:literal, $rupture:expr, $min_volume:expr, $force:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
        pub struct $name;

        impl $name {
            const FORCE: fn(&BridgeInput) -> (f64, Option<f64>, Option<f64>) = $force;
            const RUPTURE: fn(&BridgeInput) -> Result<f64, CapillaryError> = $rupture;
            const MIN_VOLUME: f64 = $min_volume;
        }

        impl BridgeLaw for $name {
            fn name(&self) -> &'static str {
                $law_name
            }

            fn rupture_gap(&self, input: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
                input.validate()?;
                Self::RUPTURE(input).map(Some)
            }

            fn evaluate(&self, input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
                closed_form_outcome(input, Self::RUPTURE(input), Self::MIN_VOLUME, || Self::FORCE(input))
            }

            fn prepare(&self, spec: &BridgeSpec) -> Result<Prepared, CapillaryError> {
                let input = spec.at(0.0);
                input.validate()?;
                let rupture = Self::RUPTURE(&input)?;
                // No liquid (evaluate's first answer): zero force until rupture, decided once.
                if input.volume == 0.0 || input.volume < Self::MIN_VOLUME {
                    return Ok(Prepared::new(rupture, Form::Zero));
                }
                Ok(Prepared::new(
                    rupture,
                    Form::closed(ClosedKind::$name, input, force_bound(&input)),
                ))
            }
        }
    };
}

/// The force of a prepared closed form [N] at `gap` [m]: the law's formula on `input` (its
/// fixed inputs, checked when prepared) at that gap, with [`closed_form_checked`]'s rules
/// (`None`: beyond the rupture gap `rupture_gap` [m]; zero for no liquid or outside the law's
/// domain). The same bits as the law's `evaluate`.
#[inline(always)]
pub(crate) fn prepared_force(
    kind: ClosedKind,
    input: &BridgeInput,
    bound: f64,
    gap: f64,
    rupture_gap: f64,
) -> Option<f64> {
    let input = BridgeInput { gap, ..*input };
    // Each arm calls its law's formula directly, so that it inlines into the engine's loop.
    match kind {
        ClosedKind::WillettNumeric => prepared_checked(&input, rupture_gap, bound, WillettNumeric::FORCE),
        ClosedKind::WillettAnalytic => prepared_checked(&input, rupture_gap, bound, WillettAnalytic::FORCE),
        ClosedKind::Rabinovich => prepared_checked(&input, rupture_gap, bound, Rabinovich::FORCE),
        ClosedKind::Lambert => prepared_checked(&input, rupture_gap, bound, Lambert::FORCE),
        ClosedKind::Soulie => prepared_checked(&input, rupture_gap, bound, Soulie::FORCE),
        ClosedKind::Weigert => prepared_checked(&input, rupture_gap, bound, Weigert::FORCE),
        ClosedKind::Easo => prepared_checked(&input, rupture_gap, bound, Easo::FORCE),
        // The engine's washino bridges are prepared as [`WashinoBridge`]s (Form::Washino).
        ClosedKind::Washino => prepared_checked(&input, rupture_gap, bound, Washino::FORCE),
    }
}

/// The force of a prepared washino bridge [N] at `gap` [m], with the rules of
/// [`prepared_force`]; the same bits.
#[inline(always)]
pub(crate) fn prepared_washino(
    bridge: &WashinoBridge,
    bound: f64,
    gap: f64,
    rupture_gap: f64,
) -> Option<f64> {
    checked(gap, rupture_gap, bound, || bridge.force(gap))
}

/// The per-step part of [`closed_form_checked`] for a prepared bridge (its volume checked
/// and its force bound computed when it was prepared): `None` from the rupture gap on, the
/// formula's force where it is a bridge's, 0 where the formula leaves its domain.
#[inline(always)]
fn prepared_checked(
    input: &BridgeInput,
    rupture_gap: f64,
    bound: f64,
    force: fn(&BridgeInput) -> (f64, Option<f64>, Option<f64>),
) -> Option<f64> {
    checked(input.gap, rupture_gap, bound, || force(input).0)
}

/// `None` from the rupture gap on, else `force()` where it is a bridge's force (positive,
/// within `bound`), 0 where the formula leaves its domain.
#[inline(always)]
fn checked(gap: f64, rupture_gap: f64, bound: f64, force: impl FnOnce() -> f64) -> Option<f64> {
    if gap >= rupture_gap || rupture_gap.is_nan() {
        return None;
    }
    let f = force();
    Some(if f > 0.0 && f <= bound { f } else { 0.0 })
}

/// A YADE ViscElCap law: YADE's rupture rule, no minimum volume.
macro_rules! yade_law {
    ($(#[$doc:meta])* $name:ident, $law_name:literal, $force:expr) => {
        closed_form_law!($(#[$doc])* $name, $law_name, yade_rupture, 0.0, $force);
    };
}

yade_law!(
    /// Willett et al. (2000) numeric fit as YADE computes it ([`willett_numeric_force`]);
    /// YADE's rupture rule ([`crate::rupture::willett`]). The best closed form (+-3 % of exact).
    /// Outside the fit's range ([`willett_numeric_in_range`]) the answer is
    /// [`NoBridgeReason::OutsideLawDomain`].
    WillettNumeric,
    "willett-numeric",
    |i| {
        let r = i.effective_radius();
        let scaled_gap = (i.gap / 2.0) / (i.volume / r).sqrt();
        if !willett_numeric_in_range(i.volume / (r * r * r), scaled_gap, i.contact_angle) {
            return (f64::NAN, None, None);
        }
        (willett_numeric_force(r, i.gap, i.volume, i.contact_angle, i.surface_tension), None, None)
    }
);

yade_law!(
    /// Willett et al. (2000) analytic approximation as YADE computes it
    /// ([`willett_analytic_force`]); YADE's rupture rule ([`crate::rupture::willett`]).
    WillettAnalytic,
    "willett-analytic",
    |i| {
        let r = i.effective_radius();
        (willett_analytic_force(r, i.gap, i.volume, i.contact_angle, i.surface_tension), None, None)
    }
);

yade_law!(
    /// Rabinovich et al. (2005) as YADE computes it ([`rabinovich_force`], continuous at
    /// s = 0); YADE's rupture rule ([`crate::rupture::willett`]). Reports Rabinovich's
    /// half-filling angle alpha.
    Rabinovich,
    "rabinovich",
    |i| {
        let r = i.effective_radius();
        let (_, alpha) = rabinovich_terms(r, i.gap, i.volume);
        (rabinovich_force(r, i.gap, i.volume, i.contact_angle, i.surface_tension), Some(alpha), None)
    }
);

yade_law!(
    /// Lambert et al. (2008) as YADE computes it ([`lambert_force`]); YADE's rupture rule
    /// ([`crate::rupture::willett`]).
    Lambert,
    "lambert",
    |i| {
        let r = i.effective_radius();
        (lambert_force(r, i.gap, i.volume, i.contact_angle, i.surface_tension), None, None)
    }
);

yade_law!(
    /// Soulie et al. (2006) as YADE computes it ([`soulie_force`], with YADE's effective
    /// radius for both spheres); YADE's rupture rule ([`crate::rupture::willett`]).
    Soulie,
    "soulie",
    |i| {
        let r = i.effective_radius();
        (soulie_force(r, i.gap, i.volume, i.contact_angle, i.surface_tension), None, None)
    }
);

yade_law!(
    /// Weigert & Ripperger (1999) as YADE computes it ([`weigert`]); YADE's rupture rule
    /// ([`crate::rupture::willett`]). Where YADE's value is NaN (asin argument above 1: large
    /// volumes at small gaps) or negative (large contact angles and volumes), the answer is
    /// [`NoBridgeReason::OutsideLawDomain`]. Reports beta and Pk as filling angle and suction.
    Weigert,
    "weigert",
    |i| {
        let r = i.effective_radius();
        let w = weigert(r, i.gap, i.volume, i.contact_angle, i.surface_tension);
        (w.force, Some(w.filling_angle), Some(w.suction))
    }
);

closed_form_law!(
    /// LIGGGHTS `easo/capillary/viscous` capillary force as LIGGGHTS 3.8.0 computes it
    /// ([`easo_force`]), with the Lian rupture rule ([`crate::rupture::lian`]) and LIGGGHTS's
    /// minimum bond volume ([`LIGGGHTS_MIN_BOND_VOLUME`], in cgs). One contact angle, used
    /// as is (see the module's note on LIGGGHTS's `0.5 theta_i theta_j`).
    Easo,
    "easo",
    liggghts_rupture,
    LIGGGHTS_MIN_BOND_VOLUME,
    |i| (easo_force(i.radius1, i.radius2, i.gap, i.volume, i.contact_angle, i.surface_tension), None, None)
);

closed_form_law!(
    /// LIGGGHTS `washino/capillary/viscous` capillary force as LIGGGHTS 3.8.0 computes it
    /// ([`washino_force`]: Rabinovich with R_eff = R1 R2 / (R1 + R2)), with the Lian rupture
    /// rule ([`crate::rupture::lian`]) and LIGGGHTS's minimum bond volume. At s = 0 the touching
    /// value 2 pi R_eff gamma cos theta: the force jumps at contact, as in LIGGGHTS.
    Washino,
    "washino",
    liggghts_rupture,
    LIGGGHTS_MIN_BOND_VOLUME,
    |i| (washino_force(i.radius1, i.radius2, i.gap, i.volume, i.contact_angle, i.surface_tension), None, None)
);
