//! Exact axisymmetric Young-Laplace bridge between equal spheres (placeholder while written).

use crate::error::CapillaryError;
use crate::law::{BridgeInput, BridgeLaw, BridgeOutcome, SuctionBridge, SuctionLaw};

/// Exact (Young-Laplace) pendular bridge law: the reference of every other law.
#[derive(Debug, Clone, Copy, Default)]
pub struct YoungLaplace;

fn not_yet() -> CapillaryError {
    CapillaryError::NoConvergence {
        solver: "young-laplace",
        detail: "not implemented yet".into(),
    }
}

impl BridgeLaw for YoungLaplace {
    fn name(&self) -> &'static str {
        "young-laplace"
    }
    fn rupture_gap(&self, _input: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
        Err(not_yet())
    }
    fn evaluate(&self, _input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
        Err(not_yet())
    }
}

impl SuctionLaw for YoungLaplace {
    fn at_suction(
        &self,
        _r: f64,
        _s: f64,
        _u: f64,
        _t: f64,
        _g: f64,
    ) -> Result<Option<SuctionBridge>, CapillaryError> {
        Err(not_yet())
    }
}
