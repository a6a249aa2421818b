//! [`BridgeLaw`] and [`SuctionLaw`] for the exact Young-Laplace bridge: volume-controlled and
//! suction-controlled answers of [`ExactSolver`], and the prepared form (an interpolant of
//! the force along one continuation of the physical branch).

use super::{ExactSolver, YoungLaplace};
use crate::error::CapillaryError;
use crate::law::{
    BridgeForce, BridgeInput, BridgeLaw, BridgeOutcome, NoBridgeReason, SuctionBridge, SuctionLaw,
};
use crate::prepared::{willett_decay, BridgeSpec, Form, Interpolant, Prepared, BUILD_TOLERANCE};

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

    /// The interpolated force curve, built from one continuation along the gaps
    /// ([`ExactSolver::force_curve`]: the physical branch, as `evaluate` follows it from
    /// contact for each gap).
    fn prepare(&self, spec: &BridgeSpec) -> Result<Prepared, CapillaryError> {
        let contact = spec.at(0.0);
        contact.validate()?;
        let rupture = self.rupture_gap(&contact)?.unwrap_or(0.0);
        if spec.volume == 0.0 || rupture == 0.0 {
            return Ok(Prepared::new(rupture, Form::Zero));
        }
        let r = contact.effective_radius();
        let solver = ExactSolver::default();
        let (c1, c2) = willett_decay(spec);
        let interpolant = Interpolant::build(0.0, rupture, c1, c2, BUILD_TOLERANCE, |gaps| {
            Ok(solver
                .force_curve(r, spec.volume, spec.contact_angle, spec.surface_tension, gaps)?
                .iter()
                .map(|b| b.map(|b| b.force))
                .collect())
        })?;
        Ok(Prepared::new(rupture, Form::Interpolated(interpolant)))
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
