//! [`BridgeLaw`] and [`SuctionLaw`] for the seed's toroidal model: the filling-angle solve
//! per call (cold, or warm-started from the last angle), the suction form, and the prepared
//! form (an interpolant of the force built from warm-started solves along the gaps).

use super::{
    filling_angle, filling_angle_at_suction, filling_angle_warm, rupture_gap, volume, ForceMethod, Toroidal,
};
use crate::error::CapillaryError;
use crate::law::{
    prepare_by_interpolation, BridgeInput, BridgeLaw, BridgeOutcome, NoBridgeReason, SuctionBridge,
    SuctionLaw,
};
use crate::prepared::{BridgeSpec, Prepared};

impl BridgeLaw for Toroidal {
    fn name(&self) -> &'static str {
        match self.method {
            ForceMethod::Boundary => "toroidal",
            ForceMethod::Gorge => "toroidal-gorge",
        }
    }

    fn rupture_gap(&self, input: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
        input.validate()?;
        rupture_gap(input.effective_radius(), input.volume, input.contact_angle).map(Some)
    }

    fn evaluate(&self, input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
        input.validate()?;
        if input.volume == 0.0 {
            return Ok(BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid));
        }
        let radius = input.effective_radius();
        let psi = filling_angle(radius, input.gap, input.volume, input.contact_angle)?;
        Ok(self.outcome(input, radius, psi))
    }

    /// The interpolated force curve, built from warm-started solves along the gaps
    /// ([`Toroidal::evaluate_warm`], the same answers as `evaluate` to rounding).
    fn prepare(&self, spec: &BridgeSpec) -> Result<Prepared, CapillaryError> {
        let mut hint = f64::NAN;
        prepare_by_interpolation(self, spec, |input| self.evaluate_warm(input, &mut hint))
    }
}

impl Toroidal {
    /// As [`BridgeLaw::evaluate`], warm-started from `hint`, the filling angle [rad] of the
    /// last solve of the same bridge (NaN: none), which it updates ([`filling_angle_warm`]).
    pub fn evaluate_warm(
        &self,
        input: &BridgeInput,
        hint: &mut f64,
    ) -> Result<BridgeOutcome, CapillaryError> {
        input.validate()?;
        if input.volume == 0.0 {
            *hint = f64::NAN;
            return Ok(BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid));
        }
        let radius = input.effective_radius();
        let psi = filling_angle_warm(radius, input.gap, input.volume, input.contact_angle, *hint)?;
        *hint = psi.unwrap_or(f64::NAN);
        Ok(self.outcome(input, radius, psi))
    }
}

impl SuctionLaw for Toroidal {
    fn at_suction(
        &self,
        radius: f64,
        gap: f64,
        suction: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> Result<Option<SuctionBridge>, CapillaryError> {
        let psi = filling_angle_at_suction(radius, gap, suction, contact_angle, surface_tension)?;
        Ok(psi.map(|psi| SuctionBridge {
            force: self.force(radius, gap, psi, contact_angle, surface_tension),
            filling_angle: psi,
            volume: volume(radius, gap, psi, contact_angle),
        }))
    }
}
