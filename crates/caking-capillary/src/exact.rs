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
//! The meridian is integrated BACKWARDS, from the contact line (parameters: filling angle psi
//! and suction u*; there y = sin psi and phi = pi/2 - psi - theta) to the mid-plane (phi = 0,
//! where y = y0): this chart covers the whole solution family smoothly, whereas shooting from
//! the neck in (y0, u*) breaks down for theta > 0 where the contact point stops being a
//! transversal crossing. The integrator is an adaptive Dormand-Prince 5(4) Runge-Kutta scheme;
//! the mid-plane is located by Newton iteration on the length of the last step. The
//! variational equations (derivatives of the state with respect to psi and u*) are integrated
//! alongside, so every shot also returns the exact Jacobian of (half gap, volume) with respect
//! to (psi, u*), which the Newton solves use.
//!
//! # Branches and rupture
//!
//! At a fixed volume the solutions form a curve in (psi, u*); along it the gap first grows
//! (the stable, physical branch), reaches a maximum (the rupture gap, a fold where the
//! Jacobian d(h, V)/d(psi, u*) is singular) and then shrinks again (the unstable branch).
//! Near rupture two solutions share a gap and a cold Newton solve can land on the unstable
//! one (physics.md: V/R^3 = 0.01, s = 0.2 R gives F/(2 pi R gamma) = 0.039 there, against
//! 0.0925 on the physical branch). The physical solution is found by CONTINUATION from
//! contact: pseudo-arclength continuation follows the volume curve from the contact solution
//! (s = 0) in the direction of growing gap, each point warm-started from the previous one,
//! until the target gap is bracketed (then a warm Newton solve, checked to stay inside the
//! bracket, or regula falsi along it); the fold is where the gap stops growing along the
//! curve, located by a bracketed root.
//!
//! # Unequal spheres
//!
//! The solver is for equal spheres. For unequal radii the [`crate::BridgeLaw`] implementation uses
//! the effective radius R = 2 R1 R2 / (R1 + R2) (physics.md section 1, the convention of the
//! closed-form fits): this is an approximation, not an exact unequal-sphere solution.
//!
//! Sources: Lian, Thornton & Adams, J. Colloid Interface Sci. 161 (1993) 138; Willett et al.,
//! Langmuir 16 (2000) 9396 (same equations, numerical profiles); physics.md section 3.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Matrix2, Vector2};

use crate::error::{require_finite, require_non_negative, require_positive, CapillaryError};

mod law;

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
    /// Capillary force [N], attraction positive:
    /// F = 2 pi gamma R sin psi sin(psi + theta) + pi R^2 Dp sin^2 psi.
    pub force: f64,
    /// Liquid volume [m^3].
    pub volume: f64,
    /// Surface-to-surface gap s [m].
    pub gap: f64,
}

/// The result of one shot: the meridian integrated from the contact line (filling angle psi,
/// suction u*) back to the mid-plane, in units of R (lengths), R^3 (volume), gamma / R
/// (suction) and gamma R (force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shot {
    /// Filling angle psi [rad].
    pub filling_angle: f64,
    /// Dimensionless suction u* = Dp R / gamma.
    pub suction: f64,
    /// Contact angle theta [rad].
    pub contact_angle: f64,
    /// Neck radius y0 / R (radius of the bridge at the mid-plane).
    pub neck_radius: f64,
    /// Half gap h / R = x_c + cos psi - 1 (the full gap is s = 2 h).
    pub half_gap: f64,
    /// Volume V / R^3.
    pub volume: f64,
    /// Force F / (gamma R) at the contact line: 2 pi sin psi sin(psi + theta) + pi u* sin^2 psi.
    pub force: f64,
    /// Force F / (gamma R) at the neck: 2 pi y0 + pi y0^2 u* (equal to [`Shot::force`] up to
    /// the integration error: a self-consistency check).
    pub force_neck: f64,
    /// d(half gap)/d(psi, u*).
    pub d_half_gap: [f64; 2],
    /// d(volume)/d(psi, u*).
    pub d_volume: [f64; 2],
    /// Arc length of the half meridian, contact to mid-plane, / R.
    pub arc_length: f64,
}

impl Shot {
    /// Jacobian determinant d(h, V)/d(psi, u*): zero at rupture (the fold of the curve of
    /// constant volume).
    pub fn jacobian_det(&self) -> f64 {
        self.d_half_gap[0] * self.d_volume[1] - self.d_half_gap[1] * self.d_volume[0]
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
        }
    }
}

/// Numerical settings of the exact solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactSolver {
    /// Relative tolerance of the adaptive Runge-Kutta integration (per step, on x, y, phi and
    /// the volume integral). The default 1e-11 converges the force to better than 1e-8
    /// relative (tests/exact.rs checks this by refinement).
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
/// Newton tolerance on the scaled residuals ((h - h_t) / sqrt(V), (V - V_t) / V_t).
const NEWTON_TOL: f64 = 1e-12;

// Dormand-Prince 5(4) tableau (Hairer, Norsett & Wanner, Solving ODEs I, table 5.2).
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

/// Right-hand side in the backward arc length tau (from the contact line towards the
/// mid-plane): meridian (x, y, phi, q = integral pi y^2 dx) and its derivatives with respect
/// to psi (indices 4..8) and u* (indices 8..12).
#[inline]
fn rhs(z: &State, u: f64) -> State {
    let (s, c) = z[2].sin_cos();
    let y = z[1];
    let iy = 1.0 / y;
    let mut d = [0.0; N];
    d[0] = -c;
    d[1] = -s;
    d[2] = -(u + c * iy);
    d[3] = -PI * y * y * c;
    for k in 0..2 {
        let o = 4 + 4 * k;
        let (yy, pp) = (z[o + 1], z[o + 2]);
        d[o] = s * pp;
        d[o + 1] = -c * pp;
        d[o + 2] = -((if k == 1 { 1.0 } else { 0.0 }) - s * iy * pp - c * iy * iy * yy);
        d[o + 3] = -PI * (2.0 * y * c * yy - y * y * s * pp);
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

/// Newton iteration on the length of the last step for the mid-plane condition phi = 0,
/// bracketed by [0, h] (phi has sign `sign0` at 0 and the other sign at h).
fn locate_midplane(z: &State, k: &State, h: f64, u: f64, sign0: f64) -> (State, State, f64) {
    let mut lo = 0.0;
    let mut hi = h;
    let mut sigma = if k[2] != 0.0 { -z[2] / k[2] } else { 0.5 * h };
    if !(sigma > 0.0 && sigma < h) {
        sigma = 0.5 * h;
    }
    let mut best = None;
    for _ in 0..60 {
        let (zs, ks, _) = dp_step(z, k, sigma, u);
        let g = zs[2];
        best = Some((zs, ks, sigma));
        if g == 0.0 || g.abs() < 1e-15 || hi - lo <= 1e-16 * h {
            break;
        }
        if g.signum() == sign0 {
            lo = sigma;
        } else {
            hi = sigma;
        }
        let mut next = if ks[2] != 0.0 { sigma - g / ks[2] } else { f64::NAN };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        sigma = next;
    }
    best.unwrap_or_else(|| {
        let (zs, ks, _) = dp_step(z, k, sigma, u);
        (zs, ks, sigma)
    })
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

/// Where [`ExactSolver::shoot_inner`] records profile points, if anywhere.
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

    /// Integrates the meridian from the contact line (filling angle `filling_angle` [rad],
    /// where y = sin psi and phi = pi/2 - psi - theta) back to the mid-plane (phi = 0) at
    /// suction `suction` = u* = Dp R / gamma and contact angle `contact_angle` [rad], in units
    /// of R and gamma (see the module docs for the equations).
    ///
    /// Errors when the profile never reaches a mid-plane (it reaches the axis or turns over)
    /// or the integration does not finish.
    pub fn shoot(
        &self,
        filling_angle: f64,
        suction: f64,
        contact_angle: f64,
    ) -> Result<Shot, CapillaryError> {
        self.shoot_inner(filling_angle, suction, contact_angle, None, 0.0)
    }

    fn shoot_inner(
        &self,
        psi: f64,
        u: f64,
        theta: f64,
        mut sink: ProfileSink<'_>,
        max_step: f64,
    ) -> Result<Shot, CapillaryError> {
        let valid = psi > 0.0 && psi < FRAC_PI_2 && u.is_finite() && theta.is_finite();
        if !valid {
            return Err(shot_failure(format!(
                "filling angle psi = {psi} must be in (0, pi/2), suction u* = {u} and theta = {theta} finite"
            )));
        }
        let rtol = self.rtol;
        let (sp, cp) = psi.sin_cos();
        let mut z: State = [0.0; N];
        z[1] = sp;
        z[2] = FRAC_PI_2 - psi - theta;
        z[5] = cp; // dy/dpsi
        z[6] = -1.0; // dphi/dpsi
        let mut k = rhs(&z, u);
        let sign0 = z[2].signum();
        let l = sp;
        // Absolute error floors: lengths scale with sin psi, the volume integral with its fourth
        // power at most.
        let atol = [
            rtol * l * 1e-2,
            rtol * l * 1e-2,
            rtol * 1e-2,
            rtol * PI * l.powi(4) * 1e-3,
        ];
        let curv = k[2].abs();
        let mut h = 0.05 * l.min(1.0 / curv.max(1e-300));
        if max_step > 0.0 {
            h = h.min(max_step);
        }
        if let Some(v) = sink.as_deref_mut() {
            v.push([z[0], z[1]]);
        }
        if z[2] == 0.0 {
            return Ok(self.finish(psi, u, theta, &z, &k, 0.0));
        }
        let mut arc = 0.0;
        let mut steps = 0;
        loop {
            steps += 1;
            if steps > MAX_STEPS {
                return Err(shot_failure(format!(
                    "no mid-plane after {MAX_STEPS} steps (psi = {psi}, u* = {u}, theta = {theta})"
                )));
            }
            let (zn, kn, err) = dp_step(&z, &k, h, u);
            let mut en = 0.0f64;
            for i in 0..4 {
                let sc = atol[i] + rtol * z[i].abs().max(zn[i].abs());
                en = en.max((err[i] / sc).abs());
            }
            if !en.is_finite() || zn[1] <= 0.0 {
                h *= 0.25;
                if h < 1e-14 * l {
                    return Err(shot_failure(format!(
                        "profile reaches the axis (psi = {psi}, u* = {u}, theta = {theta})"
                    )));
                }
                continue;
            }
            if en > 1.0 {
                h *= (0.9 * en.powf(-0.2)).max(0.2);
                continue;
            }
            if zn[2].signum() != sign0 || zn[2] == 0.0 {
                let (ze, ke, se) = locate_midplane(&z, &k, h, u, sign0);
                arc += se;
                if let Some(v) = sink.as_deref_mut() {
                    v.push([ze[0], ze[1]]);
                }
                return Ok(self.finish(psi, u, theta, &ze, &ke, arc));
            }
            if zn[2].abs() >= FRAC_PI_2 {
                return Err(shot_failure(format!(
                    "profile turns over before the mid-plane (psi = {psi}, u* = {u}, theta = {theta})"
                )));
            }
            arc += h;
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

    /// Geometry, force and Jacobian at the mid-plane point `ze` (derivative `ke`).
    fn finish(&self, psi: f64, u: f64, theta: f64, ze: &State, ke: &State, arc: f64) -> Shot {
        let (sp, cp) = psi.sin_cos();
        // a = 1 - cos psi written without cancellation.
        let a = sp * sp / (1.0 + cp);
        let x = ze[0];
        let y0 = ze[1];
        let q = ze[3];
        let half_gap = -x - a;
        let cap = PI * a * a * (3.0 - a) / 3.0;
        let volume = 2.0 * (-q - cap);
        let force = 2.0 * PI * sp * (psi + theta).sin() + PI * u * sp * sp;
        let force_neck = 2.0 * PI * y0 + PI * y0 * y0 * u;
        // Total derivatives: the mid-plane point moves with the parameters.
        let dphi = ke[2];
        let mut d_half_gap = [0.0; 2];
        let mut d_volume = [0.0; 2];
        for kk in 0..2 {
            let o = 4 + 4 * kk;
            let dtau = if dphi != 0.0 { -ze[o + 2] / dphi } else { 0.0 };
            let dx = ze[o] + ke[0] * dtau;
            let dq = ze[o + 3] + ke[3] * dtau;
            let (dcap, da) = if kk == 0 {
                (PI * a * (2.0 - a) * sp, sp)
            } else {
                (0.0, 0.0)
            };
            d_half_gap[kk] = -dx - da;
            d_volume[kk] = 2.0 * (-dq - dcap);
        }
        Shot {
            filling_angle: psi,
            suction: u,
            contact_angle: theta,
            neck_radius: y0,
            half_gap,
            volume,
            force,
            force_neck,
            d_half_gap,
            d_volume,
            arc_length: arc,
        }
    }

    /// Points (x, y) / R of the half meridian from the mid-plane (x = 0, the neck) to the
    /// contact line, at least `points` of them, for plotting. The sphere's centre is at
    /// x = 1 + h.
    pub fn profile_points(&self, shot: &Shot, points: usize) -> Result<Vec<[f64; 2]>, CapillaryError> {
        let n = points.clamp(2, 100_000);
        let max_step = shot.arc_length.max(1e-300) / (n as f64 - 1.0);
        let mut out = Vec::with_capacity(n + 8);
        self.shoot_inner(
            shot.filling_angle,
            shot.suction,
            shot.contact_angle,
            Some(&mut out),
            max_step,
        )?;
        let x_mid = out.last().map(|p| p[0]).unwrap_or(0.0);
        out.reverse();
        Ok(out.into_iter().map(|[x, y]| [x - x_mid, y]).collect())
    }

    /// Raw 2-D Newton solve, in units of R: the bridge of volume `volume` (V / R^3) at gap
    /// `gap` (s / R) and contact angle `contact_angle` [rad], started from `guess` =
    /// (psi [rad], u*). Damped by a backtracking line search on the scaled residual
    /// ((h - s/2) / sqrt(V), (V - V_target) / V_target).
    ///
    /// Near rupture either branch can result (physics.md section 3):
    /// [`ExactSolver::volume_controlled`] and [`ExactSolver::curve_star`] follow the
    /// physical branch by continuation instead.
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
            if r.amax() < NEWTON_TOL {
                return Ok(cur);
            }
            let j = Matrix2::new(
                cur.d_half_gap[0] / lh,
                cur.d_half_gap[1] / lh,
                cur.d_volume[0] / v,
                cur.d_volume[1] / v,
            );
            let Some(ji) = j.try_inverse() else {
                break;
            };
            let dp = -(ji * r);
            let mut alpha = 1.0;
            // Keep the filling angle inside (0, pi/2).
            while p[0] + alpha * dp[0] <= 0.3 * p[0] || p[0] + alpha * dp[0] >= FRAC_PI_2 {
                alpha *= 0.5;
            }
            let norm = r.norm();
            let mut accepted = false;
            for _ in 0..24 {
                let q = p + alpha * dp;
                if let Ok(sh) = self.shoot(q[0], q[1], theta) {
                    let rn = resid(&sh);
                    if rn.norm() < (1.0 - 1e-4 * alpha) * norm || rn.amax() < NEWTON_TOL {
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
        if r.amax() < NEWTON_TOL {
            return Ok(cur);
        }
        Err(solve_failure(
            "young-laplace newton",
            format!(
                "residual {:.3e} at psi = {}, u* = {} (V/R^3 = {v}, s/R = {gap}, theta = {theta})",
                r.amax(),
                p[0],
                p[1]
            ),
        ))
    }

    /// The contact (s = 0) solution for volume `volume` (V / R^3) and contact angle
    /// `contact_angle` [rad], in units of R: a 2-D Newton solve from the toroidal
    /// approximation (unique at contact).
    pub fn contact_solution(&self, volume: f64, contact_angle: f64) -> Result<Shot, CapillaryError> {
        let v = require_positive("volume", volume)?;
        let theta = require_finite("contact_angle", contact_angle)?;
        let (psi_g, u_g) = toroidal_guess(v, theta);
        let mut last_err = None;
        if psi_g.is_finite() && u_g.is_finite() && psi_g > 1e-8 {
            for scale in [1.0, 1.1, 0.9, 1.25, 0.8] {
                let psi = (psi_g * scale).min(FRAC_PI_2 - theta - 1e-6).max(1e-9);
                match self.solve_newton(v, 0.0, theta, (psi, u_g / (scale * scale))) {
                    Ok(sh) => return Ok(sh),
                    Err(e) => last_err = Some(e),
                }
            }
        }
        // Steep contact angles (the toroidal model needs psi + theta < pi/2): start from the
        // filling angle of a liquid ring of the same volume, psi ~ (4 V / pi)^(1/4), with the
        // suction of a flat (zero mean curvature) bridge and of a weakly curved one.
        let psi_ring = (4.0 * v / PI).powf(0.25).min(1.4);
        for (scale, u) in [(1.0, 0.0), (0.7, 0.0), (1.4, 0.0), (1.0, 1.0), (1.0, -1.0)] {
            let psi = (psi_ring * scale).min(1.5);
            match self.solve_newton(v, 0.0, theta, (psi, u / (psi * psi))) {
                Ok(sh) => return Ok(sh),
                Err(e) => last_err = Some(e),
            }
        }
        Err(last_err.unwrap_or_else(|| {
            solve_failure(
                "young-laplace contact",
                format!("no contact solution for V/R^3 = {v}, theta = {theta}"),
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
    /// `gap` (s / R), contact angle [rad]. Returns the stable solution: at fixed suction the
    /// gap first grows and then shrinks as the filling angle falls from its largest value;
    /// the physical root is the one on the large-filling-angle side, where the gap falls with
    /// the filling angle. `None` where the gap exceeds the largest gap this suction allows.
    pub fn suction_star(
        &self,
        suction: f64,
        gap: f64,
        contact_angle: f64,
    ) -> Result<Option<Shot>, CapillaryError> {
        let u = require_finite("suction", suction)?;
        let h_t = 0.5 * require_non_negative("gap", gap)?;
        let theta = require_finite("contact_angle", contact_angle)?;
        // March the filling angle down from where the contact line meets the mid-plane
        // (psi + theta = pi/2, h < 0) until h >= h_t.
        let psi_top = (FRAC_PI_2 - theta) * (1.0 - 1e-9);
        let mut prev: Option<Shot> = None;
        let mut psi = psi_top;
        while psi > 1e-7 {
            match self.shoot(psi, u, theta) {
                Ok(sh) => {
                    if sh.half_gap >= h_t {
                        return match prev {
                            Some(p) => self.suction_root(u, theta, h_t, sh, p).map(Some),
                            None => Ok(Some(sh)),
                        };
                    }
                    if let Some(p) = prev {
                        // Past the gap maximum (h now grows with psi) without reaching h_t:
                        // locate the maximum by bisection on dh/dpsi.
                        if sh.d_half_gap[0] > 0.0 {
                            let (mut lo, mut hi) = (sh.filling_angle, (p.filling_angle / 0.93).min(psi_top));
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
                                return self.suction_root(u, theta, h_t, top, p).map(Some);
                            }
                            return Ok(None);
                        }
                    }
                    prev = Some(sh);
                }
                Err(_) => {
                    if prev.is_some() {
                        return Ok(None);
                    }
                }
            }
            psi *= 0.93;
        }
        Ok(None)
    }

    /// Safeguarded Newton on h(psi; u*) = h_t between `a` (h >= h_t, smaller psi) and `b`.
    fn suction_root(&self, u: f64, theta: f64, h_t: f64, a: Shot, b: Shot) -> Result<Shot, CapillaryError> {
        let (mut lo, mut hi) = (a.filling_angle, b.filling_angle);
        let mut cur = b;
        let scale = (b.filling_angle * b.filling_angle).max(1e-300);
        for _ in 0..100 {
            let r = cur.half_gap - h_t;
            if r.abs() <= 1e-13 * scale || (hi - lo) <= 1e-15 * hi {
                return Ok(cur);
            }
            let mut next = cur.filling_angle - r / cur.d_half_gap[0];
            let inside = next > lo && next < hi;
            if !inside {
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
        let u = bridge.suction * radius / gamma;
        let sh = self.shoot(bridge.filling_angle, u, theta)?;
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

/// Initial guess (psi, u*) at contact from the toroidal approximation (seed eqs. 1-3,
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
    let mut hi = (FRAC_PI_2 - theta - 0.02).clamp(2e-9, 1.3);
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
    (psi, 1.0 / rho1 - 1.0 / rho2.max(1e-12))
}

/// One point of the curve of constant volume with its unit tangent in the scaled
/// coordinates c = (psi, u* S) and the rate of change of the half gap along the tangent.
#[derive(Debug, Clone, Copy)]
struct CurvePoint {
    shot: Shot,
    c: [f64; 2],
    tangent: [f64; 2],
    /// dh along the unit tangent: positive on the physical branch, zero at the fold.
    dh: f64,
}

/// Pseudo-arclength continuation along the curve V(psi, u*) = V, from contact towards
/// larger gaps, with targets answered in increasing order.
struct Walker<'a> {
    solver: &'a ExactSolver,
    v: f64,
    theta: f64,
    /// Scale of u* in the continuation coordinates.
    scale: f64,
    /// Step length in the scaled coordinates.
    step: f64,
    /// Last point with h <= every target still to come (physical branch).
    prev: CurvePoint,
    /// The next point along the curve, if computed (h may be above the current target).
    ahead: Option<CurvePoint>,
    /// The fold, once located.
    fold: Option<CurvePoint>,
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

impl<'a> Walker<'a> {
    fn start(solver: &'a ExactSolver, volume: f64, contact_angle: f64) -> Result<Self, CapillaryError> {
        let v = require_positive("volume", volume)?;
        let theta = check_theta(contact_angle)?;
        let c = solver.contact_solution(v, theta)?;
        let psi = c.filling_angle;
        let scale = 0.25 * psi * psi;
        let mut w = Self {
            solver,
            v,
            theta,
            scale,
            step: 0.08 * psi,
            prev: CurvePoint {
                shot: c,
                c: [0.0; 2],
                tangent: [0.0; 2],
                dh: 0.0,
            },
            ahead: None,
            fold: None,
        };
        let mut p = w.make_point(c, [1.0, 0.0]);
        if p.dh < 0.0 {
            p.tangent = [-p.tangent[0], -p.tangent[1]];
            p.dh = -p.dh;
        }
        w.prev = p;
        Ok(w)
    }

    /// A curve point from a shot, the tangent oriented along `along`.
    fn make_point(&self, shot: Shot, along: [f64; 2]) -> CurvePoint {
        let gv = [shot.d_volume[0], shot.d_volume[1] / self.scale];
        let gh = [shot.d_half_gap[0], shot.d_half_gap[1] / self.scale];
        let n = (gv[0] * gv[0] + gv[1] * gv[1]).sqrt();
        let mut t = [-gv[1] / n, gv[0] / n];
        if dot(t, along) < 0.0 {
            t = [-t[0], -t[1]];
        }
        CurvePoint {
            shot,
            c: [shot.filling_angle, shot.suction * self.scale],
            tangent: t,
            dh: dot(gh, t),
        }
    }

    /// Newton corrector: the point of the curve on the line through `pred` normal to `normal`
    /// (unit), tangent oriented along `along`.
    fn correct(
        &self,
        pred: [f64; 2],
        normal: [f64; 2],
        along: [f64; 2],
    ) -> Result<CurvePoint, CapillaryError> {
        let mut c = pred;
        let mut last = None;
        for _ in 0..12 {
            let sh = self.solver.shoot(c[0], c[1] / self.scale, self.theta)?;
            let r1 = (sh.volume - self.v) / self.v;
            let r2 = dot(normal, [c[0] - pred[0], c[1] - pred[1]]);
            if r1.abs() < 1e-13 && r2.abs() < 1e-13 * (1.0 + c[0].abs()) {
                return Ok(self.make_point(sh, along));
            }
            let j = Matrix2::new(
                sh.d_volume[0] / self.v,
                sh.d_volume[1] / (self.scale * self.v),
                normal[0],
                normal[1],
            );
            let Some(ji) = j.try_inverse() else { break };
            let d = -(ji * Vector2::new(r1, r2));
            c = [c[0] + d[0], c[1] + d[1]];
            last = Some((r1, sh));
            if d[0].abs() < 1e-15 * c[0].abs() && d[1].abs() < 1e-15 * c[1].abs().max(self.scale) {
                let sh = self.solver.shoot(c[0], c[1] / self.scale, self.theta)?;
                return Ok(self.make_point(sh, along));
            }
        }
        Err(solve_failure(
            "young-laplace continuation",
            format!(
                "corrector did not converge near psi = {}, u* = {} (V/R^3 = {}, last residual {:?})",
                pred[0],
                pred[1] / self.scale,
                self.v,
                last.map(|l| l.0)
            ),
        ))
    }

    /// The next point along the curve after `p`, with step control.
    fn step_from(&mut self, p: &CurvePoint) -> Result<CurvePoint, CapillaryError> {
        let mut tries = 0;
        loop {
            let ds = self.step;
            let pred = [p.c[0] + ds * p.tangent[0], p.c[1] + ds * p.tangent[1]];
            let ok = self
                .correct(pred, p.tangent, p.tangent)
                .ok()
                .filter(|q| dot(q.tangent, p.tangent) > 0.8 && q.shot.filling_angle > 0.0);
            match ok {
                Some(q) => {
                    self.step = (self.step * 1.4).min(0.25 * self.prev.shot.filling_angle.max(0.05));
                    return Ok(q);
                }
                None => {
                    tries += 1;
                    self.step *= 0.4;
                    if tries > 25 {
                        return Err(solve_failure(
                            "young-laplace continuation",
                            format!(
                                "no step along the volume curve from psi = {}, u* = {} (V/R^3 = {})",
                                p.shot.filling_angle, p.shot.suction, self.v
                            ),
                        ));
                    }
                }
            }
        }
    }

    /// The curve point at fraction `lambda` of the segment from `a` to `b`.
    fn on_segment(&self, a: &CurvePoint, b: &CurvePoint, lambda: f64) -> Result<CurvePoint, CapillaryError> {
        let d = [b.c[0] - a.c[0], b.c[1] - a.c[1]];
        let n = dot(d, d).sqrt();
        let unit = [d[0] / n, d[1] / n];
        let pred = [a.c[0] + lambda * d[0], a.c[1] + lambda * d[1]];
        let first = self.correct(pred, unit, unit);
        if first.is_ok() {
            return first;
        }
        // The chord may pass where no profile exists when the curve bends: step along the
        // tangent of the nearer end instead (arc length ~ chord fraction).
        let (from, dist, sign) = if lambda <= 0.5 {
            (a, lambda * n, 1.0)
        } else {
            (b, (1.0 - lambda) * n, -1.0)
        };
        let mut t = from.tangent;
        if dot(t, unit) * sign < 0.0 {
            t = [-t[0], -t[1]];
        }
        let pred = [from.c[0] + dist * t[0], from.c[1] + dist * t[1]];
        self.correct(pred, t, unit).or(first)
    }

    /// Answers the next target half gap `h_t` (targets in increasing order).
    fn advance_to(&mut self, h_t: f64) -> Result<Option<Shot>, CapillaryError> {
        loop {
            if h_t <= self.prev.shot.half_gap {
                return Ok(Some(self.prev.shot));
            }
            if let Some(f) = self.fold {
                // The fold is located to ~1e-13 relative; a target within 1e-12 above it (e.g.
                // a rupture gap from a separate search) is the fold itself.
                if h_t > f.shot.half_gap * (1.0 + 1e-12) {
                    return Ok(None);
                }
                if h_t >= f.shot.half_gap {
                    return Ok(Some(f.shot));
                }
                let hi = match self.ahead {
                    Some(a) if a.dh > 0.0 && a.shot.half_gap >= h_t => a,
                    _ => f,
                };
                return self.root(h_t, hi).map(Some);
            }
            if let Some(a) = self.ahead {
                if a.shot.half_gap >= h_t {
                    return self.root(h_t, a).map(Some);
                }
                self.prev = a;
                self.ahead = None;
            }
            let p = self.prev;
            let q = self.step_from(&p)?;
            if q.dh <= 0.0 {
                self.fold = Some(self.refine_fold(&p, &q)?);
                continue;
            }
            self.ahead = Some(q);
        }
    }

    /// Walks to the fold and returns it.
    fn find_fold(&mut self) -> Result<Shot, CapillaryError> {
        self.advance_to(f64::INFINITY)?;
        self.fold.map(|f| f.shot).ok_or_else(|| {
            solve_failure(
                "young-laplace rupture",
                format!("fold not found (V/R^3 = {}, theta = {})", self.v, self.theta),
            )
        })
    }

    /// The fold between `a` (dh > 0) and `b` (dh <= 0): root of dh along the segment by the
    /// Illinois variant of regula falsi.
    fn refine_fold(&self, a: &CurvePoint, b: &CurvePoint) -> Result<CurvePoint, CapillaryError> {
        let (mut la, mut lb) = (0.0, 1.0);
        let d = [b.c[0] - a.c[0], b.c[1] - a.c[1]];
        let slope = |p: &CurvePoint| -> f64 {
            // dh along the segment direction (tangent oriented along a -> b).
            let gh = [p.shot.d_half_gap[0], p.shot.d_half_gap[1] / self.scale];
            let t = if dot(p.tangent, d) >= 0.0 {
                p.tangent
            } else {
                [-p.tangent[0], -p.tangent[1]]
            };
            dot(gh, t)
        };
        let (mut fa, mut fb) = (slope(a), slope(b));
        let mut best = if a.shot.half_gap >= b.shot.half_gap {
            *a
        } else {
            *b
        };
        let mut side = 0;
        // Near the fold h is quadratic along the curve, so h_c - h = dh^2 / (2 |h''|): a
        // slope 1e-6 of the initial one leaves h_c exact to ~1e-13 relative.
        let slope_tol = 1e-6 * fa.abs().max(fb.abs());
        for _ in 0..60 {
            if lb - la <= 1e-9 {
                break;
            }
            let mut l = (la * fb - lb * fa) / (fb - fa);
            if !(l > la && l < lb) {
                l = 0.5 * (la + lb);
            }
            let q = self.on_segment(a, b, l)?;
            if q.shot.half_gap > best.shot.half_gap {
                best = q;
            }
            let fq = slope(&q);
            if fq.abs() <= slope_tol {
                break;
            }
            if fq > 0.0 {
                la = l;
                fa = fq;
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            } else {
                lb = l;
                fb = fq;
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            }
        }
        Ok(best)
    }

    /// The physical solution with half gap `h_t` between `self.prev` (h <= h_t) and `b`
    /// (h >= h_t): 2-D Newton from the nearer end, accepted if it stays on the segment, else
    /// regula falsi along the segment.
    fn root(&mut self, h_t: f64, b: CurvePoint) -> Result<Shot, CapillaryError> {
        let a = self.prev;
        let lh = self.v.sqrt();
        let tol = 1e-14 * lh;
        if (b.shot.half_gap - h_t).abs() <= tol {
            self.prev = b;
            return Ok(b.shot);
        }
        // Fast path: Newton from the end nearer in h.
        let start = if (h_t - a.shot.half_gap) <= (b.shot.half_gap - h_t) {
            a
        } else {
            b
        };
        if let Ok(sh) = self.solver.solve_newton(
            self.v,
            2.0 * h_t,
            self.theta,
            (start.shot.filling_angle, start.shot.suction),
        ) {
            let d = [b.c[0] - a.c[0], b.c[1] - a.c[1]];
            let c = [sh.filling_angle, sh.suction * self.scale];
            let lam = dot([c[0] - a.c[0], c[1] - a.c[1]], d) / dot(d, d);
            if (-1e-9..=1.0 + 1e-9).contains(&lam) {
                let p = self.make_point(sh, a.tangent);
                if p.dh > 0.0 {
                    self.prev = p;
                    return Ok(sh);
                }
            }
        }
        // Safe path: regula falsi (Illinois) on the segment parameter.
        let (mut la, mut lb) = (0.0, 1.0);
        let (mut fa, mut fb) = (a.shot.half_gap - h_t, b.shot.half_gap - h_t);
        let mut best = a;
        let mut side = 0;
        for _ in 0..100 {
            let mut l = (la * fb - lb * fa) / (fb - fa);
            if !(l > la && l < lb) {
                l = 0.5 * (la + lb);
            }
            let q = self.on_segment(&a, &b, l)?;
            let fq = q.shot.half_gap - h_t;
            best = q;
            if fq.abs() <= tol || lb - la <= 1e-15 {
                break;
            }
            if fq < 0.0 {
                la = l;
                fa = fq;
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            } else {
                lb = l;
                fb = fq;
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            }
        }
        if best.dh > 0.0 || self.fold.is_some() {
            self.prev = best;
        }
        Ok(best.shot)
    }
}
