//! Exact axisymmetric Young-Laplace pendular bridge between two equal spheres: the reference
//! against which every other bridge law is measured (physics.md section 3).
//!
//! # Model
//!
//! The bridge is symmetric about the mid-plane between the spheres. Lengths are in units of
//! the sphere radius R and pressures in units of gamma / R inside the solver; the public SI
//! functions convert. The meridian (x along the axis from the mid-plane, y its distance from
//! the axis) is integrated by arc length from the neck (x = 0, y = y0, tangent angle phi = 0):
//!
//! ```text
//! dx/ds = cos phi,   dy/ds = sin phi,   dphi/ds = u* + cos(phi) / y
//! ```
//!
//! where u* = Dp R / gamma is the dimensionless suction (Dp = p_gas - p_liquid, positive for a
//! concave bridge). The profile meets the sphere where phi = pi/2 - psi - theta with
//! y = sin psi (psi the filling angle, theta the contact angle); the sphere centre is then at
//! x + cos psi, so the HALF gap is h = x + cos psi - 1 and the gap s = 2 h R.
//!
//! - Force (constant along the profile, attraction positive):
//!   F / (gamma R) = 2 pi y0 + pi y0^2 u* = 2 pi sin psi sin(psi + theta) + pi u* sin^2 psi.
//! - Volume: V / R^3 = 2 * integral(pi y^2 dx) - 2 pi a^2 (3 - a) / 3, a = 1 - cos psi
//!   (the two wetted spherical caps).
//!
//! The integrator is an adaptive Dormand-Prince 5(4) Runge-Kutta scheme; the contact is located
//! by Newton iteration on the length of the last step. The variational equations (derivatives
//! of the state with respect to y0 and u*) are integrated alongside, so every shot also returns
//! the exact Jacobian of (half gap, volume) with respect to (y0, u*), which the Newton solves
//! use.
//!
//! # Branches and rupture
//!
//! At a fixed volume the solutions form a curve in (y0, u*); along it the gap first grows as
//! the neck thins (the stable, physical branch), reaches a maximum (the rupture gap, a fold)
//! and then shrinks again (the unstable branch). Near rupture two solutions share a gap and a
//! cold Newton solve can land on the unstable one (physics.md: V/R^3 = 0.01, s = 0.2 R gives
//! F/(2 pi R gamma) = 0.039 there, against 0.0925 on the physical branch). The physical
//! solution is found by CONTINUATION from contact: the volume curve is followed from the
//! contact solution (s = 0) towards thinner necks, each point warm-started from the previous
//! one, until the target gap is bracketed; the fold is where dh/dy0 along the curve changes
//! sign, located by a bracketed root. A solution is on the physical branch exactly when
//! dh/dy0 < 0 along the volume curve ([`Shot::gap_slope`]).
//!
//! # Unequal spheres
//!
//! The solver is for equal spheres. For unequal radii the [`BridgeLaw`] implementation uses
//! the effective radius R = 2 R1 R2 / (R1 + R2) (physics.md section 1, the convention of the
//! closed-form fits): this is an approximation, not an exact unequal-sphere solution.
//!
//! Sources: Lian, Thornton & Adams, J. Colloid Interface Sci. 161 (1993) 138; Willett et al.,
//! Langmuir 16 (2000) 9396 (same equations, numerical profiles); physics.md section 3.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Matrix2, Vector2};

use crate::error::{require_finite, require_non_negative, require_positive, CapillaryError};
use crate::law::{
    BridgeForce, BridgeInput, BridgeLaw, BridgeOutcome, NoBridgeReason, SuctionBridge, SuctionLaw,
};

/// Exact (Young-Laplace) pendular bridge law: the reference of every other law.
///
/// Uses [`ExactSolver::default`]. Unequal spheres: effective radius (see the module docs).
#[derive(Debug, Clone, Copy, Default)]
pub struct YoungLaplace;

/// One solved exact bridge, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactBridge {
    /// Filling (half-filling) angle psi [rad].
    pub filling_angle: f64,
    /// Neck radius (radius of the bridge at the mid-plane) [m].
    pub neck_radius: f64,
    /// Suction Dp = p_gas - p_liquid [Pa] (positive for a concave bridge).
    pub suction: f64,
    /// Capillary force [N], attraction positive: F = 2 pi gamma y0 + pi y0^2 Dp.
    pub force: f64,
    /// Liquid volume [m^3].
    pub volume: f64,
    /// Surface-to-surface gap s [m].
    pub gap: f64,
    /// Whether the solution lies on the physical (stable) branch of its volume curve: the
    /// gap grows as the neck thins (dh/dy0 < 0 at fixed volume).
    pub physical_branch: bool,
}

/// The result of one shot: the meridian integrated from the neck to the contact line, in
/// units of R (lengths), R^3 (volume), gamma / R (suction) and gamma R (force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shot {
    /// Neck radius y0 / R.
    pub neck_radius: f64,
    /// Dimensionless suction u* = Dp R / gamma.
    pub suction: f64,
    /// Contact angle theta [rad].
    pub contact_angle: f64,
    /// Filling angle psi [rad].
    pub filling_angle: f64,
    /// Half gap h / R = x_c + cos psi - 1 (the full gap is s = 2 h).
    pub half_gap: f64,
    /// Volume V / R^3.
    pub volume: f64,
    /// Force F / (gamma R) from the neck: 2 pi y0 + pi y0^2 u*.
    pub force: f64,
    /// Force F / (gamma R) from the contact line: 2 pi sin psi sin(psi + theta) +
    /// pi u* sin^2 psi (equal to [`Shot::force`] up to the integration error).
    pub force_contact_line: f64,
    /// d(half gap)/d(y0, u*).
    pub d_half_gap: [f64; 2],
    /// d(volume)/d(y0, u*).
    pub d_volume: [f64; 2],
    /// Arc length of the half meridian, neck to contact, / R.
    pub arc_length: f64,
}

impl Shot {
    /// Slope dh/dy0 of the half gap along the curve of constant volume,
    /// h_y0 - h_u V_y0 / V_u: negative on the physical branch, zero at rupture (the fold),
    /// positive on the unstable branch.
    pub fn gap_slope(&self) -> f64 {
        self.d_half_gap[0] - self.d_half_gap[1] * self.d_volume[0] / self.d_volume[1]
    }

    /// F / (2 pi R gamma), the usual normalisation (Willett, YADE).
    pub fn force_normalised(&self) -> f64 {
        self.force / (2.0 * PI)
    }

    /// Converts to SI for spheres of `radius` [m] and surface tension `surface_tension` [N/m].
    pub fn to_si(&self, radius: f64, surface_tension: f64) -> ExactBridge {
        ExactBridge {
            filling_angle: self.filling_angle,
            neck_radius: self.neck_radius * radius,
            suction: self.suction * surface_tension / radius,
            force: self.force * surface_tension * radius,
            volume: self.volume * radius.powi(3),
            gap: 2.0 * self.half_gap * radius,
            physical_branch: self.gap_slope() < 0.0,
        }
    }
}

/// Numerical settings of the exact solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactSolver {
    /// Relative tolerance of the adaptive Runge-Kutta integration (per step, on x, y, phi and
    /// the volume integral). The default 1e-11 converges the force to about 1e-9 relative.
    pub rtol: f64,
}

impl Default for ExactSolver {
    fn default() -> Self {
        Self { rtol: 1e-11 }
    }
}

const N: usize = 12;
type State = [f64; N];

/// Largest number of Runge-Kutta steps of one shot before it is declared a failure.
const MAX_STEPS: usize = 20_000;

// Dormand-Prince 5(4) tableau.
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Right-hand side: meridian (x, y, phi, q = integral pi y^2 dx) and its derivatives with
/// respect to y0 (indices 4..8) and u* (indices 8..12).
#[inline]
fn rhs(z: &State, u: f64) -> State {
    let (s, c) = z[2].sin_cos();
    let iy = 1.0 / z[1];
    let y = z[1];
    let mut d = [0.0; N];
    d[0] = c;
    d[1] = s;
    d[2] = u + c * iy;
    d[3] = PI * y * y * c;
    for k in 0..2 {
        let o = 4 + 4 * k;
        let (yy, pp) = (z[o + 1], z[o + 2]);
        d[o] = -s * pp;
        d[o + 1] = c * pp;
        d[o + 2] = if k == 1 { 1.0 } else { 0.0 } - s * iy * pp - c * iy * iy * yy;
        d[o + 3] = PI * (2.0 * y * c * yy - y * y * s * pp);
    }
    d
}

#[inline]
fn axpy(z: &State, h: f64, terms: &[(f64, &State)]) -> State {
    let mut out = *z;
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = 0.0;
        for (w, k) in terms {
            acc += w * k[i];
        }
        *o += h * acc;
    }
    out
}

/// One Dormand-Prince step from `z` (derivative `k1`) of length `h`: the 5th-order state, its
/// derivative (FSAL) and the error estimate.
fn dp_step(z: &State, k1: &State, h: f64, u: f64) -> (State, State, State) {
    let k2 = rhs(&axpy(z, h, &[(A21, k1)]), u);
    let k3 = rhs(&axpy(z, h, &[(A31, k1), (A32, &k2)]), u);
    let k4 = rhs(&axpy(z, h, &[(A41, k1), (A42, &k2), (A43, &k3)]), u);
    let k5 = rhs(&axpy(z, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]), u);
    let k6 = rhs(
        &axpy(z, h, &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]),
        u,
    );
    let znew = axpy(z, h, &[(B1, k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)]);
    let k7 = rhs(&znew, u);
    let mut err = [0.0; N];
    for i in 0..N {
        err[i] = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
    }
    (znew, k7, err)
}

/// Contact condition g = phi + asin(y) + theta - pi/2 (zero where the meridian meets the
/// sphere at the contact angle) and its arc-length derivative.
#[inline]
fn contact_fn(z: &State, dz: &State, theta: f64) -> (f64, f64) {
    let y = z[1];
    let c = (1.0 - y * y).max(0.0).sqrt();
    let g = z[2] + y.asin() + theta - FRAC_PI_2;
    let gd = dz[2] + dz[1] / c;
    (g, gd)
}

fn shot_failure(detail: String) -> CapillaryError {
    CapillaryError::NoConvergence {
        solver: "young-laplace shot",
        detail,
    }
}

fn solve_failure(solver: &'static str, detail: String) -> CapillaryError {
    CapillaryError::NoConvergence { solver, detail }
}

/// One point of the profile, for [`ExactSolver::profile_points`].
type ProfileSink<'a> = Option<&'a mut Vec<[f64; 2]>>;

impl ExactSolver {
    /// A solver with relative integration tolerance `rtol` (in [1e-14, 1e-4]).
    pub fn new(rtol: f64) -> Result<Self, CapillaryError> {
        let rtol = require_positive("rtol", rtol)?;
        if !(1e-14..=1e-4).contains(&rtol) {
            return Err(CapillaryError::OutOfRange {
                name: "rtol",
                value: rtol,
                requirement: "in [1e-14, 1e-4]",
            });
        }
        Ok(Self { rtol })
    }

    /// Integrates the meridian from the neck (radius `neck_radius` = y0 / R, suction
    /// `suction` = u* = Dp R / gamma) to the contact line for contact angle `contact_angle`
    /// [rad], in units of R and gamma (see the module docs for the equations).
    ///
    /// Errors when the profile never meets a sphere (it reaches the axis, y > R, or turns
    /// back) or the integration does not finish.
    pub fn shoot(&self, neck_radius: f64, suction: f64, contact_angle: f64) -> Result<Shot, CapillaryError> {
        self.shoot_inner(neck_radius, suction, contact_angle, None, 0.0)
    }

    fn shoot_inner(
        &self,
        y0: f64,
        u: f64,
        theta: f64,
        mut sink: ProfileSink<'_>,
        max_step: f64,
    ) -> Result<Shot, CapillaryError> {
        if !(y0 > 0.0 && y0 < 1.0) || !u.is_finite() || !theta.is_finite() {
            return Err(shot_failure(format!(
                "neck radius y0 = {y0} must be in (0, 1) R, suction u* = {u} and theta = {theta} finite"
            )));
        }
        let rtol = self.rtol;
        let mut z: State = [0.0; N];
        z[1] = y0;
        z[5] = 1.0; // dy/dy0 at the neck
        let mut k = rhs(&z, u);
        let (g0, _) = contact_fn(&z, &k, theta);
        let sign0 = g0.signum();
        // Absolute error floors: lengths scale with y0, the volume integral with y0^4 at most.
        let atol = [
            rtol * y0 * 1e-2,
            rtol * y0 * 1e-2,
            rtol * 1e-2,
            rtol * PI * y0.powi(4) * 1e-3,
        ];
        let curv = (u + 1.0 / y0).abs();
        let mut h = 0.05 * y0.min(1.0 / curv.max(1e-300));
        if max_step > 0.0 {
            h = h.min(max_step);
        }
        let mut s = 0.0;
        if let Some(v) = sink.as_deref_mut() {
            v.push([0.0, y0]);
        }
        if g0 == 0.0 {
            return Ok(self.finish(y0, u, theta, &z, &k, 0.0));
        }
        let mut steps = 0;
        loop {
            steps += 1;
            if steps > MAX_STEPS {
                return Err(shot_failure(format!(
                    "no contact after {MAX_STEPS} steps (y0 = {y0}, u* = {u}, theta = {theta})"
                )));
            }
            let (zn, kn, err) = dp_step(&z, &k, h, u);
            let mut en = 0.0f64;
            for i in 0..4 {
                let sc = atol[i] + rtol * z[i].abs().max(zn[i].abs());
                en = en.max((err[i] / sc).abs());
            }
            if !en.is_finite() || zn[1] <= 0.0 {
                // Reached the axis or produced garbage: retry shorter, give up when tiny.
                h *= 0.25;
                if h < 1e-14 * y0 {
                    return Err(shot_failure(format!(
                        "profile reaches the axis (y0 = {y0}, u* = {u}, theta = {theta})"
                    )));
                }
                continue;
            }
            if en > 1.0 {
                h *= (0.9 * en.powf(-0.2)).max(0.2);
                continue;
            }
            // Accepted step. Check for the contact within it.
            let crosses_top = zn[1] >= 1.0;
            let (gn, _) = if crosses_top {
                (sign0, 0.0)
            } else {
                contact_fn(&zn, &kn, theta)
            };
            if crosses_top || gn.signum() != sign0 || gn == 0.0 {
                let (ze, ke, se) = self.locate_contact(&z, &k, h, u, theta, sign0)?;
                s += se;
                if let Some(v) = sink.as_deref_mut() {
                    v.push([ze[0], ze[1]]);
                }
                return Ok(self.finish(y0, u, theta, &ze, &ke, s));
            }
            if zn[2].abs() >= FRAC_PI_2 {
                return Err(shot_failure(format!(
                    "profile turns back before meeting the sphere (y0 = {y0}, u* = {u}, theta = {theta})"
                )));
            }
            s += h;
            z = zn;
            k = kn;
            if let Some(v) = sink.as_deref_mut() {
                v.push([z[0], z[1]]);
            }
            h *= (0.9 * en.max(1e-10).powf(-0.2)).min(5.0);
            if max_step > 0.0 {
                h = h.min(max_step);
            }
        }
    }

    /// Newton iteration on the length of the last step for the contact condition g = 0.
    fn locate_contact(
        &self,
        z: &State,
        k: &State,
        h: f64,
        u: f64,
        theta: f64,
        sign0: f64,
    ) -> Result<(State, State, f64), CapillaryError> {
        // Bracket [lo, hi] on the step length: g has sign0 at lo, the other sign at hi (or
        // y >= 1 there).
        let (g_lo0, gd_lo0) = contact_fn(z, k, theta);
        let mut lo = 0.0;
        let mut hi = h;
        let mut sigma = if gd_lo0 != 0.0 {
            (-g_lo0 / gd_lo0).clamp(0.0, h)
        } else {
            0.5 * h
        };
        if sigma <= 0.0 || sigma >= h {
            sigma = 0.5 * h;
        }
        for _ in 0..80 {
            let (zs, ks, _) = dp_step(z, k, sigma, u);
            if zs[1] >= 1.0 || zs[1] <= 0.0 {
                hi = sigma;
                sigma = 0.5 * (lo + hi);
                continue;
            }
            let (g, gd) = contact_fn(&zs, &ks, theta);
            if g == 0.0 || (hi - lo) <= 1e-15 * h.max(sigma) {
                return Ok((zs, ks, sigma));
            }
            if g.signum() == sign0 {
                lo = sigma;
            } else {
                hi = sigma;
            }
            let mut next = if gd != 0.0 { sigma - g / gd } else { f64::NAN };
            if !(next > lo && next < hi) {
                next = 0.5 * (lo + hi);
            }
            if (next - sigma).abs() <= 1e-15 * h && g.abs() < 1e-13 {
                let (zs, ks, _) = dp_step(z, k, next, u);
                return Ok((zs, ks, next));
            }
            sigma = next;
        }
        let y = z[1];
        if y < 1.0 {
            // Converged by bracket width only.
            let (zs, ks, _) = dp_step(z, k, 0.5 * (lo + hi), u);
            if zs[1] < 1.0 {
                return Ok((zs, ks, 0.5 * (lo + hi)));
            }
        }
        Err(shot_failure(format!(
            "profile reaches y = R before meeting the sphere (u* = {u}, theta = {theta})"
        )))
    }

    /// Geometry, force and Jacobian at the contact point `ze` (derivative `ke`).
    fn finish(&self, y0: f64, u: f64, theta: f64, ze: &State, ke: &State, arc: f64) -> Shot {
        let x = ze[0];
        let y = ze[1];
        let q = ze[3];
        let c = (1.0 - y * y).max(0.0).sqrt();
        let psi = y.atan2(c);
        // a = 1 - cos psi written without cancellation.
        let a = y * y / (1.0 + c);
        let half_gap = x - a;
        let cap = PI * a * a * (3.0 - a) / 3.0;
        let volume = 2.0 * (q - cap);
        let force = 2.0 * PI * y0 + PI * y0 * y0 * u;
        let force_contact_line = 2.0 * PI * y * (psi + theta).sin() + PI * u * y * y;
        // Total derivatives: the contact point moves with the parameters.
        let (_, gd) = contact_fn(ze, ke, theta);
        let mut d_half_gap = [0.0; 2];
        let mut d_volume = [0.0; 2];
        for kk in 0..2 {
            let o = 4 + 4 * kk;
            let gp = ze[o + 2] + ze[o + 1] / c;
            let ds = -gp / gd;
            let dx = ze[o] + ke[0] * ds;
            let dy = ze[o + 1] + ke[1] * ds;
            let dq = ze[o + 3] + ke[3] * ds;
            d_half_gap[kk] = dx - (y / c) * dy;
            d_volume[kk] = 2.0 * (dq - PI * a * (2.0 - a) * (y / c) * dy);
        }
        Shot {
            neck_radius: y0,
            suction: u,
            contact_angle: theta,
            filling_angle: psi,
            half_gap,
            volume,
            force,
            force_contact_line,
            d_half_gap,
            d_volume,
            arc_length: arc,
        }
    }

    /// Points (x, y) / R of the half meridian from the neck (x = 0, the mid-plane) to the
    /// contact line, at least `points` of them, for plotting. The sphere's centre is at
    /// x = 1 + h.
    pub fn profile_points(&self, shot: &Shot, points: usize) -> Result<Vec<[f64; 2]>, CapillaryError> {
        let n = points.clamp(2, 100_000);
        let max_step = shot.arc_length.max(1e-300) / (n as f64 - 1.0);
        let mut out = Vec::with_capacity(n + 8);
        self.shoot_inner(
            shot.neck_radius,
            shot.suction,
            shot.contact_angle,
            Some(&mut out),
            max_step,
        )?;
        Ok(out)
    }

    /// Raw 2-D Newton solve, in units of R: the bridge of volume `volume` (V / R^3) at gap
    /// `gap` (s / R) and contact angle `contact_angle` [rad], started from `guess` =
    /// (y0 / R, u*). Damped by a backtracking line search on the scaled residual
    /// ((h - s/2) / sqrt(V), (V - V_target) / V_target).
    ///
    /// Either branch can result: check [`Shot::gap_slope`] (negative = physical). This is
    /// what a cold solve does; [`ExactSolver::volume_controlled`] follows the physical branch.
    pub fn solve_newton(
        &self,
        volume: f64,
        gap: f64,
        contact_angle: f64,
        guess: (f64, f64),
    ) -> Result<Shot, CapillaryError> {
        let v = require_positive("volume", volume)?;
        let h_t = 0.5 * require_non_negative("gap", gap)?;
        let theta = require_finite("contact_angle", contact_angle)?;
        let lh = v.sqrt();
        let resid = |sh: &Shot| Vector2::new((sh.half_gap - h_t) / lh, (sh.volume - v) / v);
        let mut p = Vector2::new(guess.0, guess.1);
        let mut cur = self.shoot(p[0], p[1], theta)?;
        let mut r = resid(&cur);
        for _ in 0..60 {
            if r.amax() < 1e-12 {
                return Ok(cur);
            }
            let j = Matrix2::new(
                cur.d_half_gap[0] / lh,
                cur.d_half_gap[1] / lh,
                cur.d_volume[0] / v,
                cur.d_volume[1] / v,
            );
            let Some(ji) = j.try_inverse() else {
                return Err(solve_failure(
                    "young-laplace newton",
                    format!("singular Jacobian at y0 = {}, u* = {}", p[0], p[1]),
                ));
            };
            let dp = -(ji * r);
            let mut alpha = 1.0;
            // Keep the neck radius positive and below R.
            while p[0] + alpha * dp[0] <= 0.3 * p[0] || p[0] + alpha * dp[0] >= 1.0 {
                alpha *= 0.5;
            }
            let norm = r.norm();
            let mut accepted = false;
            for _ in 0..40 {
                let q = p + alpha * dp;
                if let Ok(sh) = self.shoot(q[0], q[1], theta) {
                    let rn = resid(&sh);
                    if rn.norm() < (1.0 - 1e-4 * alpha) * norm || rn.amax() < 1e-12 {
                        p = q;
                        cur = sh;
                        r = rn;
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        if r.amax() < 1e-12 {
            return Ok(cur);
        }
        Err(solve_failure(
            "young-laplace newton",
            format!(
                "residual {:.3e} at y0 = {}, u* = {} (V/R^3 = {v}, s/R = {gap}, theta = {theta})",
                r.amax(),
                p[0],
                p[1]
            ),
        ))
    }

    /// The point of the volume curve with neck radius `y0`: solves V(y0, u*) = `v` for u* by
    /// safeguarded Newton from `u_guess`.
    fn on_volume(&self, y0: f64, v: f64, theta: f64, u_guess: f64) -> Result<Shot, CapillaryError> {
        let mut u = u_guess;
        let mut cur = None;
        // Find a starting point that shoots.
        for _ in 0..60 {
            match self.shoot(y0, u, theta) {
                Ok(sh) => {
                    cur = Some(sh);
                    break;
                }
                Err(_) => u = u + (1.0 / y0).max(u.abs()) * 0.5,
            }
        }
        let Some(mut cur) = cur else {
            return Err(solve_failure(
                "young-laplace volume curve",
                format!("no profile at y0 = {y0} (V/R^3 = {v})"),
            ));
        };
        // Bracket in u: V decreases with u* at fixed neck.
        let mut lo = f64::NEG_INFINITY; // V(lo) > v
        let mut hi = f64::INFINITY; // V(hi) < v
        for _ in 0..100 {
            let r = (cur.volume - v) / v;
            if r.abs() < 1e-13 {
                return Ok(cur);
            }
            if r > 0.0 {
                lo = lo.max(u);
            } else {
                hi = hi.min(u);
            }
            let dv = cur.d_volume[1];
            let mut un = if dv != 0.0 {
                u - (cur.volume - v) / dv
            } else {
                f64::NAN
            };
            if !(un > lo && un < hi) || !un.is_finite() {
                un = if lo.is_finite() && hi.is_finite() {
                    0.5 * (lo + hi)
                } else if r > 0.0 {
                    u + (1.0 / y0).max(u.abs()).max(1.0)
                } else {
                    u - (1.0 / y0).max(u.abs()).max(1.0) * 0.5
                };
            }
            if (un - u).abs() <= 1e-15 * (u.abs() + 1.0 / y0) {
                return Ok(cur);
            }
            let mut step = un - u;
            let mut next = None;
            for _ in 0..40 {
                match self.shoot(y0, u + step, theta) {
                    Ok(sh) => {
                        next = Some(sh);
                        break;
                    }
                    Err(_) => {
                        if step < 0.0 {
                            lo = lo.max(u + step);
                        }
                        step *= 0.5;
                    }
                }
            }
            let Some(sh) = next else { break };
            u += step;
            cur = sh;
        }
        Err(solve_failure(
            "young-laplace volume curve",
            format!(
                "V(y0 = {y0}, u*) = {v} not solved (last u* = {u}, V = {})",
                cur.volume
            ),
        ))
    }

    /// The contact (s = 0) solution for volume `volume` (V / R^3) and contact angle
    /// `contact_angle` [rad], in units of R: a cold 2-D Newton solve from the toroidal
    /// approximation, checked to lie on the physical branch.
    pub fn contact_solution(&self, volume: f64, contact_angle: f64) -> Result<Shot, CapillaryError> {
        let v = require_positive("volume", volume)?;
        let theta = require_finite("contact_angle", contact_angle)?;
        let (y0g, ug) = toroidal_guess(v, theta);
        let mut last_err = None;
        for scale in [1.0, 1.1, 0.9, 1.25, 0.8, 1.5] {
            let y0 = (y0g * scale).min(0.999);
            match self.solve_newton(v, 0.0, theta, (y0, ug)) {
                Ok(sh) if sh.gap_slope() < 0.0 => return Ok(sh),
                Ok(_) => {}
                Err(e) => last_err = Some(e),
            }
            // Second chance: solve on the volume curve for this neck, then Newton.
            if let Ok(pt) = self.on_volume(y0, v, theta, ug) {
                if let Ok(sh) = self.solve_newton(v, 0.0, theta, (pt.neck_radius, pt.suction)) {
                    if sh.gap_slope() < 0.0 {
                        return Ok(sh);
                    }
                }
            }
        }
        Err(last_err.unwrap_or_else(|| {
            solve_failure(
                "young-laplace contact",
                format!("no physical contact solution for V/R^3 = {v}, theta = {theta}"),
            )
        }))
    }

    /// Follows the physical branch of volume `volume` (V / R^3) from contact, answering the
    /// gaps `gaps` (s / R, any order): `None` past rupture. Units of R (see [`Shot`]).
    pub fn curve_star(
        &self,
        volume: f64,
        contact_angle: f64,
        gaps: &[f64],
    ) -> Result<Vec<Option<Shot>>, CapillaryError> {
        for &g in gaps {
            require_non_negative("gap", g)?;
        }
        let mut walker = Walker::start(self, volume, contact_angle)?;
        let mut order: Vec<usize> = (0..gaps.len()).collect();
        order.sort_by(|&a, &b| gaps[a].total_cmp(&gaps[b]));
        let mut out = vec![None; gaps.len()];
        for i in order {
            out[i] = walker.advance_to(0.5 * gaps[i])?;
        }
        Ok(out)
    }

    /// The rupture solution (the fold of the volume curve, where the gap is largest) for
    /// volume `volume` (V / R^3) and contact angle `contact_angle` [rad], in units of R. Its
    /// full gap 2 h is the rupture gap s_c / R.
    pub fn rupture_star(&self, volume: f64, contact_angle: f64) -> Result<Shot, CapillaryError> {
        let mut walker = Walker::start(self, volume, contact_angle)?;
        walker.find_fold()
    }

    /// Suction-controlled bridge in units of R: suction `suction` (u* = Dp R / gamma), gap
    /// `gap` (s / R), contact angle [rad]. Returns the stable solution (the larger neck: at
    /// fixed suction the gap first grows and then shrinks as the neck thins, the physical
    /// root is the one where it falls with the neck radius), `None` where the gap exceeds the
    /// largest gap that this suction allows.
    pub fn suction_star(
        &self,
        suction: f64,
        gap: f64,
        contact_angle: f64,
    ) -> Result<Option<Shot>, CapillaryError> {
        let u = require_finite("suction", suction)?;
        let h_t = 0.5 * require_non_negative("gap", gap)?;
        let theta = require_finite("contact_angle", contact_angle)?;
        // March the neck radius down from just below cos theta (where h < 0) until h >= h_t.
        let y_top = (theta.cos() * (1.0 - 1e-6)).min(0.999_999);
        let mut prev: Option<Shot> = None;
        let mut y0 = y_top;
        while y0 > 1e-7 {
            match self.shoot(y0, u, theta) {
                Ok(sh) => {
                    if sh.half_gap >= h_t {
                        if let Some(p) = prev {
                            return self.suction_bisect(u, theta, h_t, sh, p).map(Some);
                        }
                        // Already above at the top: the root is closer to cos theta.
                        return Ok(Some(sh));
                    }
                    // Past the gap maximum without reaching h_t: locate the maximum
                    // between this neck and the previous one (bisection on dh/dy0).
                    if let Some(p) = prev {
                        if sh.d_half_gap[0] > 0.0 {
                            let (mut lo, mut hi) = (sh.neck_radius, y0 / 0.93 / 0.93);
                            hi = hi.min(y_top);
                            let mut top = p;
                            for _ in 0..60 {
                                let mid = 0.5 * (lo + hi);
                                let m = self.shoot(mid, u, theta)?;
                                if m.half_gap > top.half_gap {
                                    top = m;
                                }
                                if m.d_half_gap[0] > 0.0 {
                                    lo = mid;
                                } else {
                                    hi = mid;
                                }
                                if hi - lo <= 1e-12 * hi {
                                    break;
                                }
                            }
                            if top.half_gap >= h_t {
                                return self.suction_bisect(u, theta, h_t, top, p).map(Some);
                            }
                            return Ok(None);
                        }
                    }
                    prev = Some(sh);
                }
                Err(_) => {
                    if prev.is_some() {
                        // Profiles stop existing below this neck: no bridge.
                        return Ok(None);
                    }
                }
            }
            y0 *= 0.93;
        }
        Ok(None)
    }

    /// Safeguarded Newton on h(y0; u*) = h_t between `a` (h >= h_t, smaller neck) and `b`.
    fn suction_bisect(&self, u: f64, theta: f64, h_t: f64, a: Shot, b: Shot) -> Result<Shot, CapillaryError> {
        let (mut lo, mut hi) = (a.neck_radius, b.neck_radius);
        let mut cur = b;
        let scale = (b.neck_radius * b.neck_radius).max(1e-300);
        for _ in 0..100 {
            let r = cur.half_gap - h_t;
            if r.abs() <= 1e-13 * scale || (hi - lo) <= 1e-15 * hi {
                return Ok(cur);
            }
            let mut next = cur.neck_radius - r / cur.d_half_gap[0];
            if !(next > lo && next < hi) || !next.is_finite() {
                next = 0.5 * (lo + hi);
            }
            let sh = self.shoot(next, u, theta)?;
            if sh.half_gap >= h_t {
                lo = next;
            } else {
                hi = next;
            }
            cur = sh;
        }
        Ok(cur)
    }

    /// Volume-controlled bridge in SI on the physical branch (continuation from contact):
    /// spheres of `radius` [m] at `gap` [m], liquid `volume` [m^3], `contact_angle` [rad],
    /// `surface_tension` [N/m]. `None` past rupture.
    pub fn volume_controlled(
        &self,
        radius: f64,
        gap: f64,
        volume: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> Result<Option<ExactBridge>, CapillaryError> {
        let r = self.force_curve(radius, volume, contact_angle, surface_tension, &[gap])?;
        Ok(r[0])
    }

    /// Suction-controlled bridge in SI: spheres of `radius` [m] at `gap` [m], suction
    /// `suction` = p_gas - p_liquid [Pa], `contact_angle` [rad], `surface_tension` [N/m].
    /// The stable solution, `None` where none exists.
    pub fn suction_controlled(
        &self,
        radius: f64,
        gap: f64,
        suction: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> Result<Option<ExactBridge>, CapillaryError> {
        let radius = require_positive("radius", radius)?;
        let gap = require_non_negative("gap", gap)?;
        let suction = require_finite("suction", suction)?;
        let gamma = require_positive("surface_tension", surface_tension)?;
        let theta = check_theta(contact_angle)?;
        let sh = self.suction_star(suction * radius / gamma, gap / radius, theta)?;
        Ok(sh.map(|s| {
            let mut b = s.to_si(radius, gamma);
            b.gap = gap;
            b
        }))
    }

    /// Rupture gap s_c [m] of a bridge of `volume` [m^3] between spheres of `radius` [m] at
    /// `contact_angle` [rad]: the largest gap with a solution. Zero for zero volume.
    pub fn rupture_gap(&self, radius: f64, volume: f64, contact_angle: f64) -> Result<f64, CapillaryError> {
        let radius = require_positive("radius", radius)?;
        let volume = require_non_negative("volume", volume)?;
        let theta = check_theta(contact_angle)?;
        if volume == 0.0 {
            return Ok(0.0);
        }
        let sh = self.rupture_star(volume / radius.powi(3), theta)?;
        Ok(2.0 * sh.half_gap * radius)
    }

    /// Force curve of one bridge along a gap sweep, in SI, on the physical branch: spheres of
    /// `radius` [m], liquid `volume` [m^3], `contact_angle` [rad], `surface_tension` [N/m],
    /// at each of `gaps` [m] (any order; sorted internally and followed by continuation).
    /// `None` past rupture.
    pub fn force_curve(
        &self,
        radius: f64,
        volume: f64,
        contact_angle: f64,
        surface_tension: f64,
        gaps: &[f64],
    ) -> Result<Vec<Option<ExactBridge>>, CapillaryError> {
        let radius = require_positive("radius", radius)?;
        let volume = require_positive("volume", volume)?;
        let gamma = require_positive("surface_tension", surface_tension)?;
        let theta = check_theta(contact_angle)?;
        let mut star = Vec::with_capacity(gaps.len());
        for &g in gaps {
            star.push(require_non_negative("gap", g)? / radius);
        }
        let shots = self.curve_star(volume / radius.powi(3), theta, &star)?;
        Ok(shots
            .iter()
            .zip(gaps)
            .map(|(s, &g)| {
                s.map(|s| {
                    let mut b = s.to_si(radius, gamma);
                    b.gap = g; // exact to the solve tolerance; report the gap asked for
                    b
                })
            })
            .collect())
    }

    /// Meridian of a solved bridge in SI, for plotting: points (x, y) [m] from the mid-plane
    /// (x = 0) to the contact line on the sphere of `radius` [m] (centre at x = R + s/2), at
    /// least `points` of them.
    pub fn profile(
        &self,
        radius: f64,
        bridge: &ExactBridge,
        contact_angle: f64,
        surface_tension: f64,
        points: usize,
    ) -> Result<Vec<[f64; 2]>, CapillaryError> {
        let radius = require_positive("radius", radius)?;
        let gamma = require_positive("surface_tension", surface_tension)?;
        let theta = check_theta(contact_angle)?;
        let y0 = bridge.neck_radius / radius;
        let u = bridge.suction * radius / gamma;
        let sh = self.shoot(y0, u, theta)?;
        let pts = self.profile_points(&sh, points)?;
        Ok(pts.into_iter().map(|[x, y]| [x * radius, y * radius]).collect())
    }
}

/// Contact angle accepted by the exact solver: finite, in [0, pi/2).
fn check_theta(theta: f64) -> Result<f64, CapillaryError> {
    let theta = require_finite("contact_angle", theta)?;
    if !(0.0..FRAC_PI_2).contains(&theta) {
        return Err(CapillaryError::OutOfRange {
            name: "contact_angle",
            value: theta,
            requirement: "in [0, pi/2) rad",
        });
    }
    Ok(theta)
}

/// Initial guess (y0, u*) at contact from the toroidal approximation (seed eqs. 1-3,
/// physics.md section 2) at zero gap: bisection of the toroidal volume for the filling angle.
fn toroidal_guess(v: f64, theta: f64) -> (f64, f64) {
    let radii = |psi: f64| {
        let rho1 = (1.0 - psi.cos()) / (psi + theta).cos();
        let rho2 = psi.sin() - rho1 * (1.0 - (psi + theta).sin());
        (rho1, rho2)
    };
    let vol = |psi: f64| {
        let a = psi + theta;
        let (rho1, rho2) = radii(psi);
        let zc = 1.0 - psi.cos();
        let big_a = rho1 + rho2;
        2.0 * PI
            * (big_a * big_a * zc - big_a * (zc * rho1 * a.sin() + rho1 * rho1 * (FRAC_PI_2 - a))
                + rho1 * rho1 * zc
                - zc.powi(3) / 3.0)
            - (2.0 * PI / 3.0) * (1.0 - psi.cos()).powi(2) * (2.0 + psi.cos())
    };
    let mut lo = 1e-9;
    let mut hi = (FRAC_PI_2 - theta - 0.02).min(1.3).max(2e-9);
    // Shrink hi to where the neck is still positive.
    while radii(hi).1 <= 0.0 && hi > 2.0 * lo {
        hi *= 0.9;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if vol(mid) < v {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let psi = 0.5 * (lo + hi);
    let (rho1, rho2) = radii(psi);
    let y0 = rho2.clamp(1e-12, 0.99);
    (y0, 1.0 / rho1 - 1.0 / y0)
}

/// Continuation along the curve of constant volume, from contact towards thinner necks.
struct Walker<'a> {
    solver: &'a ExactSolver,
    v: f64,
    theta: f64,
    /// Last point with h <= every target still to come (physical branch).
    prev: Shot,
    /// A point with a thinner neck and h >= the current target, if known (physical branch).
    ahead: Option<Shot>,
    /// The fold, once located.
    fold: Option<Shot>,
    /// A point past the fold (gap slope > 0), bracketing it with `prev`.
    past: Option<Shot>,
}

impl<'a> Walker<'a> {
    fn start(solver: &'a ExactSolver, volume: f64, contact_angle: f64) -> Result<Self, CapillaryError> {
        let v = require_positive("volume", volume)?;
        let theta = check_theta(contact_angle)?;
        let c = solver.contact_solution(v, theta)?;
        Ok(Self {
            solver,
            v,
            theta,
            prev: c,
            ahead: None,
            fold: None,
            past: None,
        })
    }

    /// The curve point at neck `y0`, warm-started by linear prediction from `from`.
    fn point(&self, y0: f64, from: &Shot) -> Result<Shot, CapillaryError> {
        let du_dy0 = -from.d_volume[0] / from.d_volume[1];
        let ug = from.suction + du_dy0 * (y0 - from.neck_radius);
        self.solver.on_volume(y0, self.v, self.theta, ug)
    }

    /// Steps the neck down from `prev` until the target half gap is bracketed or the fold is
    /// passed.
    fn advance_to(&mut self, h_t: f64) -> Result<Option<Shot>, CapillaryError> {
        if h_t <= self.prev.half_gap {
            // At contact, or a repeated target: prev solves it to the tolerance.
            return Ok(Some(self.prev));
        }
        loop {
            if let Some(f) = self.fold {
                if h_t > f.half_gap {
                    return Ok(None);
                }
                let hi = match self.ahead {
                    Some(a) if a.half_gap >= h_t => a,
                    _ => f,
                };
                let sol = self.root(h_t, hi, self.prev)?;
                self.prev = sol;
                return Ok(Some(sol));
            }
            if let Some(a) = self.ahead {
                if a.half_gap >= h_t {
                    let sol = self.root(h_t, a, self.prev)?;
                    self.prev = sol;
                    return Ok(Some(sol));
                }
                self.prev = a;
                self.ahead = None;
            }
            // Step the neck radius down.
            let p = self.prev;
            let slope = p.gap_slope();
            let mut y_next = if slope < 0.0 {
                p.neck_radius + 1.3 * (h_t - p.half_gap) / slope
            } else {
                0.8 * p.neck_radius
            };
            y_next = y_next.clamp(0.8 * p.neck_radius, p.neck_radius * (1.0 - 1e-4));
            let mut tries = 0;
            let q = loop {
                match self.point(y_next, &p) {
                    Ok(q) => break q,
                    Err(e) => {
                        tries += 1;
                        if tries > 30 {
                            return Err(e);
                        }
                        y_next = p.neck_radius - 0.5 * (p.neck_radius - y_next);
                    }
                }
            };
            if q.gap_slope() >= 0.0 {
                self.past = Some(q);
                self.fold = Some(self.refine_fold(q, p)?);
                continue;
            }
            self.ahead = Some(q);
        }
    }

    /// Walks to the fold and returns it.
    fn find_fold(&mut self) -> Result<Shot, CapillaryError> {
        if let Some(f) = self.fold {
            return Ok(f);
        }
        let r = self.advance_to(f64::INFINITY)?;
        debug_assert!(r.is_none());
        self.fold.ok_or_else(|| {
            solve_failure(
                "young-laplace rupture",
                format!("fold not found (V/R^3 = {}, theta = {})", self.v, self.theta),
            )
        })
    }

    /// The fold between `a` (thinner neck, gap slope >= 0) and `b` (gap slope < 0): root of
    /// the gap slope by the Illinois variant of regula falsi.
    fn refine_fold(&self, a: Shot, b: Shot) -> Result<Shot, CapillaryError> {
        let (mut pa, mut pb) = (a, b);
        let (mut fa, mut fb) = (a.gap_slope(), b.gap_slope());
        let mut side = 0;
        let mut best = if fa.abs() < fb.abs() { pa } else { pb };
        for _ in 0..100 {
            let (ya, yb) = (pa.neck_radius, pb.neck_radius);
            if (yb - ya).abs() <= 1e-11 * yb {
                break;
            }
            let mut y = (ya * fb - yb * fa) / (fb - fa);
            if !(y > ya && y < yb) {
                y = 0.5 * (ya + yb);
            }
            let from = if (y - ya).abs() < (y - yb).abs() { pa } else { pb };
            let q = self.point(y, &from)?;
            let fq = q.gap_slope();
            if fq.abs() < best.gap_slope().abs() {
                best = q;
            }
            if fq == 0.0 {
                return Ok(q);
            }
            if fq > 0.0 {
                pa = q;
                fa = fq;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                pb = q;
                fb = fq;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
        }
        // The largest gap of the bracket: at the fold h is flat, so either end is accurate.
        let top = [pa, pb, best]
            .into_iter()
            .max_by(|x, y| x.half_gap.total_cmp(&y.half_gap))
            .unwrap_or(best);
        Ok(top)
    }

    /// The physical solution with half gap `h_t` between `a` (thinner neck, h >= h_t) and `b`
    /// (h <= h_t): safeguarded Newton in y0 along the volume curve.
    fn root(&self, h_t: f64, a: Shot, b: Shot) -> Result<Shot, CapillaryError> {
        let (mut pa, mut pb) = (a, b);
        let lh = self.v.sqrt();
        // Start from the end nearer in h.
        let mut cur = if (b.half_gap - h_t).abs() <= (a.half_gap - h_t).abs() {
            b
        } else {
            a
        };
        for _ in 0..200 {
            let r = cur.half_gap - h_t;
            if r.abs() <= 1e-14 * lh {
                return Ok(cur);
            }
            let (ya, yb) = (pa.neck_radius, pb.neck_radius);
            if (yb - ya) <= 4e-16 * yb {
                return Ok(cur);
            }
            let slope = cur.gap_slope();
            let mut y = if slope < 0.0 {
                cur.neck_radius - r / slope
            } else {
                f64::NAN
            };
            if !(y > ya && y < yb) {
                // Secant on the bracket, then bisection if that fails too.
                let (fa, fb) = (pa.half_gap - h_t, pb.half_gap - h_t);
                y = (ya * fb - yb * fa) / (fb - fa);
                if !(y > ya + 0.01 * (yb - ya) && y < yb - 0.01 * (yb - ya)) {
                    y = 0.5 * (ya + yb);
                }
            }
            let from = if (y - ya).abs() < (y - yb).abs() { pa } else { pb };
            let q = self.point(y, &from)?;
            if q.half_gap >= h_t {
                pa = q;
            } else {
                pb = q;
            }
            cur = q;
        }
        Ok(cur)
    }
}

impl BridgeLaw for YoungLaplace {
    fn name(&self) -> &'static str {
        "young-laplace"
    }

    fn rupture_gap(&self, input: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
        input.validate()?;
        let r = input.effective_radius();
        ExactSolver::default()
            .rupture_gap(r, input.volume, input.contact_angle)
            .map(Some)
    }

    fn evaluate(&self, input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
        input.validate()?;
        if input.volume == 0.0 {
            return Ok(BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid));
        }
        let r = input.effective_radius();
        let b = ExactSolver::default().volume_controlled(
            r,
            input.gap,
            input.volume,
            input.contact_angle,
            input.surface_tension,
        )?;
        Ok(match b {
            Some(b) => BridgeOutcome::Bridge(BridgeForce {
                force: b.force,
                filling_angle: Some(b.filling_angle),
                suction: Some(b.suction),
            }),
            None => BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture),
        })
    }
}

impl SuctionLaw for YoungLaplace {
    fn at_suction(
        &self,
        radius: f64,
        gap: f64,
        suction: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> Result<Option<SuctionBridge>, CapillaryError> {
        let b = ExactSolver::default().suction_controlled(
            radius,
            gap,
            suction,
            contact_angle,
            surface_tension,
        )?;
        Ok(b.map(|b| SuctionBridge {
            force: b.force,
            filling_angle: b.filling_angle,
            volume: b.volume,
        }))
    }
}
