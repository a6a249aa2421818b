//! Rumpf's tensile strength of a bonded random packing of monosized spheres (Rumpf 1958,
//! the seed's ref. [13]; physics.md section 8), with the coordination number k and the mean
//! bond force F taken from a simulation.
//!
//! ```text
//! sigma_t = ((1 - eps) / pi) k F / d^2          (k form)
//! sigma_t = ((1 - eps) / eps) F / d^2           (eps form, with k eps ~ pi)
//! ```
//!
//! eps the porosity, d the particle diameter. Pa with F in N and d in m.

use std::f64::consts::PI;

use anyhow::{bail, Result};

fn check(name: &str, v: f64, ok: bool) -> Result<f64> {
    if !(v.is_finite() && ok) {
        bail!("rumpf: {name} = {v} is invalid");
    }
    Ok(v)
}

/// The k form ((1 - eps)/pi) k F / d^2 [Pa]; porosity in (0, 1), k >= 0, F >= 0, d > 0.
pub fn strength_k(porosity: f64, coordination: f64, force: f64, diameter: f64) -> Result<f64> {
    let eps = check("porosity", porosity, porosity > 0.0 && porosity < 1.0)?;
    let k = check("coordination", coordination, coordination >= 0.0)?;
    let f = check("force", force, force >= 0.0)?;
    let d = check("diameter", diameter, diameter > 0.0)?;
    Ok((1.0 - eps) / PI * k * f / (d * d))
}

/// The eps form ((1 - eps)/eps) F / d^2 [Pa] (k eps ~ pi substituted).
pub fn strength_eps(porosity: f64, force: f64, diameter: f64) -> Result<f64> {
    let eps = check("porosity", porosity, porosity > 0.0 && porosity < 1.0)?;
    let f = check("force", force, force >= 0.0)?;
    let d = check("diameter", diameter, diameter > 0.0)?;
    Ok((1.0 - eps) / eps * f / (d * d))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hand values: eps = 0.5, k = 6, F = 1 uN, d = 4.57 um:
    /// k form 0.5/pi * 6e-6 / 2.08849e-11 = 45 723.4 Pa; eps form 1e-6 / 2.08849e-11 =
    /// 47 881.5 Pa (physics.md: 26-57 kPa for the REV, 45 kPa for the eps form).
    #[test]
    fn hand_values() {
        let d = 4.57e-6;
        let k = strength_k(0.5, 6.0, 1e-6, d).unwrap();
        let e = strength_eps(0.5, 1e-6, d).unwrap();
        // Hand arithmetic to 6 significant digits.
        assert!((k / 45_723.4 - 1.0).abs() < 1e-5, "{k}");
        assert!((e / 47_881.5 - 1.0).abs() < 1e-5, "{e}");
        // k eps = pi makes the two forms equal.
        let k_pi = strength_k(0.4, PI / 0.4, 2e-7, d).unwrap();
        let e_pi = strength_eps(0.4, 2e-7, d).unwrap();
        assert!((k_pi / e_pi - 1.0).abs() < 1e-14);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(strength_k(1.0, 6.0, 1e-6, 1e-6).is_err());
        assert!(strength_k(0.5, -1.0, 1e-6, 1e-6).is_err());
        assert!(strength_k(0.5, 6.0, f64::NAN, 1e-6).is_err());
        assert!(strength_eps(0.5, 1e-6, 0.0).is_err());
        assert!(strength_eps(0.0, 1e-6, 1e-6).is_err());
    }
}
