//! The error type of the packing crate: every failure names the parameter, value, file or line.

use std::path::PathBuf;

/// Everything that can go wrong while generating, reading, writing or measuring a packing.
#[derive(Debug, thiserror::Error)]
pub enum PackingError {
    /// A parameter is outside its allowed range or not finite.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter, as the user spells it.
        name: &'static str,
        /// The offending value, formatted.
        value: String,
        /// What the allowed values are.
        reason: String,
    },
    /// A particle-size distribution string could not be parsed.
    #[error("invalid size distribution {text:?}: {reason}")]
    InvalidDistribution {
        /// The text given.
        text: String,
        /// What was wrong with it.
        reason: String,
    },
    /// The box is too small along a periodic axis for the minimum-image convention.
    #[error(
        "box side {side:e} m along {axis} is less than twice the interaction range {range:e} m: \
         too few particles for a periodic box (use more particles or walls on that axis)"
    )]
    BoxTooSmall {
        /// Axis name, `x`, `y` or `z`.
        axis: char,
        /// Box side along the axis [m].
        side: f64,
        /// Interaction range that must fit twice into the side [m].
        range: f64,
    },
    /// The relaxation did not remove the overlaps: the request is at or beyond jamming.
    #[error(
        "could not reach porosity {porosity} without overlaps: the largest overlap is still \
         {max_overlap:.3e} of the smaller radius after {iterations} iterations (the packing jammed; \
         ask for a larger porosity, or a size distribution)"
    )]
    Jammed {
        /// Target porosity.
        porosity: f64,
        /// Largest remaining overlap divided by the smaller radius of its pair.
        max_overlap: f64,
        /// Relaxation iterations spent.
        iterations: usize,
    },
    /// A packing does not satisfy an invariant (a particle outside a wall, a bad radius, ...).
    #[error("invalid packing: {0}")]
    InvalidPacking(String),
    /// An I/O error on a named file.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// An output could not be written, or would replace something that is not a regular file.
    #[error(transparent)]
    Write(#[from] caking_atomic::WriteError),
    /// A malformed line in a packing file.
    #[error("{}:{line}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// One-based line number.
        line: usize,
        /// What is wrong with the line.
        message: String,
    },
}

impl From<caking_geometry::GeometryError> for PackingError {
    fn from(e: caking_geometry::GeometryError) -> Self {
        use caking_geometry::GeometryError::{Empty, NotFinite};
        let (axis, min, max) = match e {
            NotFinite { axis, min, max, .. } | Empty { axis, min, max } => (axis, min, max),
        };
        PackingError::invalid(
            "box",
            format!("{min} .. {max} along {}", crate::packing::AXES[axis]),
            "the box corners must be finite with max > min",
        )
    }
}

impl PackingError {
    /// Shorthand for [`PackingError::InvalidParameter`].
    pub(crate) fn invalid(name: &'static str, value: impl ToString, reason: impl Into<String>) -> Self {
        PackingError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}
