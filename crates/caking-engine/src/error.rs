//! The engine's error type: bad input names the parameter and its value.

use caking_capillary::CapillaryError;

/// A bad box, named as the engine always named it (`domain.min`, `domain.max[axis]`).
impl From<caking_geometry::GeometryError> for EngineError {
    fn from(e: caking_geometry::GeometryError) -> Self {
        use caking_geometry::GeometryError::{Empty, NotFinite};
        match e {
            NotFinite { corner, value, .. } => EngineError::InvalidParameter {
                name: format!("domain.{corner}"),
                value,
                requirement: "finite",
            },
            Empty { axis, max, .. } => EngineError::InvalidParameter {
                name: format!("domain.max[{axis}]"),
                value: max,
                requirement: "greater than domain.min on the same axis",
            },
        }
    }
}

/// Everything that can go wrong when building or running a simulation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EngineError {
    /// A parameter is outside its allowed range.
    #[error("parameter '{name}' = {value} is invalid: must be {requirement}")]
    InvalidParameter {
        /// Parameter name.
        name: String,
        /// Offending value.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// A structural problem with the input (empty system, mismatched lengths...).
    #[error("invalid setup: {0}")]
    InvalidSetup(String),
    /// The time step is past the hard stability limit.
    #[error(
        "time step dt = {dt:e} s exceeds the hard limit {limit:.2} x the critical time step {critical:e} s"
    )]
    TimeStepTooLarge {
        /// Scene time step [s].
        dt: f64,
        /// Critical time step [s].
        critical: f64,
        /// Hard limit as a fraction of the critical step.
        limit: f64,
    },
    /// A bridge law failed.
    #[error("bridge law failed for bridge between particles {i} and {j}: {source}")]
    BridgeLaw {
        /// First particle id.
        i: usize,
        /// Second particle id.
        j: usize,
        /// The law's error.
        source: CapillaryError,
    },
    /// Position, velocity or force became non-finite.
    #[error("non-finite state at step {step} for particles {ids:?} (first few)")]
    NonFinite {
        /// Step at which it was detected.
        step: u64,
        /// Ids of (up to 16) offending particles.
        ids: Vec<usize>,
    },
    /// Input/output failure (observers, checkpoints).
    #[error("i/o error on '{path}': {message}")]
    Io {
        /// File concerned.
        path: String,
        /// What happened.
        message: String,
    },
}

/// Checks that `value` is finite and > 0.
pub fn require_positive(name: &str, value: f64) -> Result<f64, EngineError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(EngineError::InvalidParameter {
            name: name.into(),
            value,
            requirement: "finite and > 0",
        })
    }
}

/// Checks that `value` is a relative humidity as a fraction, in (0, 1] (the one definition of
/// the range: the suction stage, the humidity phase and `caking tensile --humidity`).
pub fn require_humidity(name: &str, value: f64) -> Result<f64, EngineError> {
    if value > 0.0 && value <= 1.0 {
        Ok(value)
    } else {
        Err(EngineError::InvalidParameter {
            name: name.into(),
            value,
            requirement: "in (0, 1] (relative humidity as a fraction)",
        })
    }
}

/// Checks that `value` is finite and >= 0.
pub fn require_non_negative(name: &str, value: f64) -> Result<f64, EngineError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(EngineError::InvalidParameter {
            name: name.into(),
            value,
            requirement: "finite and >= 0",
        })
    }
}

/// Checks that `value` is finite.
pub fn require_finite(name: &str, value: f64) -> Result<f64, EngineError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(EngineError::InvalidParameter {
            name: name.into(),
            value,
            requirement: "finite",
        })
    }
}
