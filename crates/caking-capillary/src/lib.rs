//! Liquid-bridge (pendular capillary) forces between two spheres, in SI units and f64.
//!
//! Conventions (physics.md section 1): `gap` is the surface-to-surface distance s (the
//! seed's `2h`; the seed's `h` is the HALF gap), forces are attractive-positive, and the
//! dimensionless force is F* = F / (gamma d) with d = 2R.
//!
//! Modules:
//! - [`law`]: the common interface ([`BridgeLaw`], [`LawKind`], [`BridgeInput`]).
//! - [`toroidal`]: the seed's toroidal model (seed eqs. 1-4).
//! - [`exact`]: the exact Young-Laplace bridge, the reference of every other law.
//! - [`tabulated`]: the exact solution tabulated and interpolated at closed-form cost.
//! - [`closed_form`]: the peer codes' fits (YADE's ViscElCap laws, LIGGGHTS easo/washino).
//! - [`rupture`]: rupture-distance rules (Lian 1993, Willett 2000).
//! - [`kelvin`]: the Kelvin equation (water activity, suction, Kelvin radius).

pub mod closed_form;
pub mod error;
pub mod exact;
pub mod kelvin;
pub mod law;
pub mod rupture;
pub mod tabulated;
pub mod toroidal;

pub use error::CapillaryError;
pub use law::{
    force_star, particle_volume, AnyLaw, BridgeForce, BridgeInput, BridgeLaw, BridgeOutcome, LawKind,
    NoBridgeReason, SuctionBridge, SuctionLaw,
};
