//! Error values of the capillary laws: every bad input names the parameter and its value.

use thiserror::Error;

/// What can go wrong when a bridge law is asked for a force.
///
/// A bridge that does not exist (gap past rupture, volume outside the toroidal window) is
/// NOT an error: it is [`crate::BridgeOutcome::NoBridge`]. Errors are for inputs that no
/// law can answer (negative or non-finite numbers, a contact angle outside the law's range)
/// and for solvers that failed to converge.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CapillaryError {
    /// A parameter is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite {
        /// Parameter name as the user knows it (e.g. `volume`).
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter that must be positive (or non-negative) is not.
    #[error("{name} must be {requirement}, got {value}")]
    OutOfRange {
        /// Parameter name as the user knows it.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the value must satisfy, in words (e.g. `positive`, `in [0, 90) deg`).
        requirement: &'static str,
    },
    /// An iterative solver did not reach its tolerance.
    #[error("{solver} did not converge: {detail}")]
    NoConvergence {
        /// Which solver.
        solver: &'static str,
        /// What happened, with numbers.
        detail: String,
    },
}

/// Checks that `value` is finite and strictly positive.
pub fn require_positive(name: &'static str, value: f64) -> Result<f64, CapillaryError> {
    if !value.is_finite() {
        return Err(CapillaryError::NonFinite { name, value });
    }
    if value <= 0.0 {
        return Err(CapillaryError::OutOfRange {
            name,
            value,
            requirement: "positive",
        });
    }
    Ok(value)
}

/// Checks that `value` is finite and not negative.
pub fn require_non_negative(name: &'static str, value: f64) -> Result<f64, CapillaryError> {
    if !value.is_finite() {
        return Err(CapillaryError::NonFinite { name, value });
    }
    if value < 0.0 {
        return Err(CapillaryError::OutOfRange {
            name,
            value,
            requirement: "non-negative",
        });
    }
    Ok(value)
}

/// Checks that `value` is finite.
pub fn require_finite(name: &'static str, value: f64) -> Result<f64, CapillaryError> {
    if !value.is_finite() {
        return Err(CapillaryError::NonFinite { name, value });
    }
    Ok(value)
}
