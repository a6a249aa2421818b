//! The Kelvin equation (seed eq. 2, physics.md section 5): water activity, suction and Kelvin radius.
//!
//! At equilibrium with its vapour, a concave meniscus with principal radii rho1, rho2 sits
//! at the water activity (relative humidity) a_w given by
//!
//! ```text
//! ln a_w = -(gamma V_m / (R_g T)) (1/rho1 - 1/rho2)   <=>   Dp = -(R_g T / V_m) ln a_w,
//! ```
//!
//! with Dp = gamma (1/rho1 - 1/rho2) = 2 gamma / r_c the suction (p_gas - p_liquid) and
//! r_c the Kelvin (capillary) radius of seed eq. 1. The Kelvin length
//! `l_K = gamma V_m / (R_g T)` is 0.5246 nm for water at 25 C.

use crate::error::{require_finite, require_positive, CapillaryError};

/// Molar gas constant R_g [J/(mol K)] (CODATA 2018, exact).
pub const GAS_CONSTANT: f64 = 8.314_462_618;

/// A liquid with the properties the Kelvin equation needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Liquid {
    /// Liquid-vapour surface tension gamma [N/m].
    pub surface_tension: f64,
    /// Molar volume V_m [m^3/mol].
    pub molar_volume: f64,
    /// Temperature T [K].
    pub temperature: f64,
}

impl Liquid {
    /// A liquid with the given surface tension [N/m], molar volume [m^3/mol] and
    /// temperature [K], each checked finite and positive.
    pub fn new(surface_tension: f64, molar_volume: f64, temperature: f64) -> Result<Self, CapillaryError> {
        require_positive("surface_tension", surface_tension)?;
        require_positive("molar_volume", molar_volume)?;
        require_positive("temperature", temperature)?;
        Ok(Self {
            surface_tension,
            molar_volume,
            temperature,
        })
    }

    /// Water at 25 C: gamma = 0.07197 N/m, V_m = 1.8069e-5 m^3/mol, T = 298.15 K
    /// (physics.md section 5).
    pub const fn water_25c() -> Self {
        Self {
            surface_tension: 0.07197,
            molar_volume: 1.8069e-5,
            temperature: 298.15,
        }
    }

    /// R_g T / V_m [Pa]: the suction per unit of -ln a_w.
    pub fn pressure_scale(&self) -> f64 {
        GAS_CONSTANT * self.temperature / self.molar_volume
    }

    /// Kelvin length l_K = gamma V_m / (R_g T) [m] (0.5246 nm for water at 25 C).
    pub fn kelvin_length(&self) -> f64 {
        self.surface_tension / self.pressure_scale()
    }

    /// Suction Dp = -(R_g T / V_m) ln a_w [Pa] at water activity `activity` a_w (> 0;
    /// a_w < 1 gives a concave bridge, Dp > 0).
    pub fn suction_from_activity(&self, activity: f64) -> Result<f64, CapillaryError> {
        require_positive("activity", activity)?;
        Ok(-self.pressure_scale() * activity.ln())
    }

    /// Water activity a_w = exp(-Dp V_m / (R_g T)) in equilibrium with the suction
    /// `suction` Dp [Pa].
    pub fn activity_from_suction(&self, suction: f64) -> Result<f64, CapillaryError> {
        require_finite("suction", suction)?;
        Ok((-suction / self.pressure_scale()).exp())
    }

    /// Kelvin radius r_c = 2 gamma / Dp [m] (seed eq. 1: 1/r_c = (1/2)(1/rho1 - 1/rho2))
    /// for the suction `suction` Dp [Pa] (non-zero).
    pub fn kelvin_radius_from_suction(&self, suction: f64) -> Result<f64, CapillaryError> {
        require_finite("suction", suction)?;
        if suction == 0.0 {
            return Err(CapillaryError::OutOfRange {
                name: "suction",
                value: suction,
                requirement: "non-zero (a flat meniscus has no Kelvin radius)",
            });
        }
        Ok(2.0 * self.surface_tension / suction)
    }

    /// Suction Dp = 2 gamma / r_c [Pa] of the Kelvin radius `kelvin_radius` r_c [m] (non-zero).
    pub fn suction_from_kelvin_radius(&self, kelvin_radius: f64) -> Result<f64, CapillaryError> {
        require_finite("kelvin_radius", kelvin_radius)?;
        if kelvin_radius == 0.0 {
            return Err(CapillaryError::OutOfRange {
                name: "kelvin_radius",
                value: kelvin_radius,
                requirement: "non-zero",
            });
        }
        Ok(2.0 * self.surface_tension / kelvin_radius)
    }

    /// Kelvin radius r_c = -2 l_K / ln a_w [m] at water activity `activity` a_w (> 0, != 1).
    pub fn kelvin_radius_from_activity(&self, activity: f64) -> Result<f64, CapillaryError> {
        let suction = self.suction_from_activity(activity)?;
        if suction == 0.0 {
            return Err(CapillaryError::OutOfRange {
                name: "activity",
                value: activity,
                requirement: "different from 1 (saturation has no Kelvin radius)",
            });
        }
        self.kelvin_radius_from_suction(suction)
    }

    /// Water activity a_w = exp(-2 l_K / r_c) of the Kelvin radius `kelvin_radius` r_c [m].
    pub fn activity_from_kelvin_radius(&self, kelvin_radius: f64) -> Result<f64, CapillaryError> {
        let suction = self.suction_from_kelvin_radius(kelvin_radius)?;
        self.activity_from_suction(suction)
    }

    /// Dimensionless suction u* = Dp R / gamma for particles of `radius` R [m] at water
    /// activity a_w: 43.8 for R = 2.285 um at a_w = 0.99 (physics.md section 5).
    pub fn suction_star_from_activity(&self, activity: f64, radius: f64) -> Result<f64, CapillaryError> {
        require_positive("radius", radius)?;
        Ok(self.suction_from_activity(activity)? * radius / self.surface_tension)
    }
}

impl Default for Liquid {
    fn default() -> Self {
        Self::water_25c()
    }
}
