//! The exact bridge force tabulated and interpolated (placeholder while written).

use crate::error::CapillaryError;
use crate::law::{BridgeInput, BridgeLaw, BridgeOutcome};

/// Tabulated exact law.
#[derive(Debug)]
pub struct TabulatedExact {
    _private: (),
}

static SHARED: TabulatedExact = TabulatedExact { _private: () };

impl TabulatedExact {
    /// The table shipped with the crate, loaded once.
    pub fn shared() -> &'static TabulatedExact {
        &SHARED
    }
}

fn not_yet() -> CapillaryError {
    CapillaryError::NoConvergence {
        solver: "tabulated",
        detail: "not implemented yet".into(),
    }
}

impl BridgeLaw for TabulatedExact {
    fn name(&self) -> &'static str {
        "tabulated"
    }
    fn rupture_gap(&self, _input: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
        Err(not_yet())
    }
    fn evaluate(&self, _input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
        Err(not_yet())
    }
}
