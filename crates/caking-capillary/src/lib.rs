//! Liquid-bridge (pendular capillary) forces between two spheres, in SI units and f64.
//!
//! Conventions (physics.md section 1): `gap` is the surface-to-surface distance s (the
//! seed's `2h`; the seed's `h` is the HALF gap), forces are attractive-positive, and the
//! dimensionless force is F* = F / (gamma d) with d = 2R.
//!
//! Modules:
//! - [`law`]: the common interface ([`BridgeLaw`], [`LawKind`], [`BridgeInput`]).
//! - [`prepared`]: a bridge prepared once from its fixed inputs, then its force at any gap
//!   ([`BridgeLaw::prepare`], [`Prepared::force`]): the engine's per-bridge entry point.
//! - [`toroidal`]: the seed's toroidal model (seed eqs. 1-4).
//! - [`exact`]: the exact Young-Laplace bridge, the reference of every other law.
//! - [`tabulated`]: the exact solution tabulated and interpolated at closed-form cost.
//! - [`closed_form`]: the peer codes' fits (YADE's ViscElCap laws, LIGGGHTS easo/washino).
//! - [`contact_rule`]: the force while the spheres overlap, the law's or a peer's rule.
//! - [`rupture`]: rupture-distance rules (Lian 1993, Willett 2000).
//! - [`kelvin`]: the Kelvin equation (water activity, suction, Kelvin radius).
//!
//! One bridge, any law, chosen at run time (the seed's toroidal bridge at contact with
//! V* = 0.01: F* = 2.456, physics.md):
//!
//! ```
//! use caking_capillary::{force_star, AnyLaw, BridgeInput, BridgeLaw, LawKind};
//!
//! let (radius, gamma) = (2.285e-6, 0.07197); // m, N/m (water at 25 C)
//! let input = BridgeInput::from_star(radius, 0.0, 0.01, 0.0, gamma); // s = 0, V* = 0.01, theta = 0
//! let law = AnyLaw::new(LawKind::Toroidal);
//! let force = law.evaluate(&input).unwrap().force(); // N, attraction positive
//! assert!((force_star(force, gamma, radius) - 2.456).abs() < 5e-4);
//! let rupture = law.rupture_gap(&input).unwrap().unwrap(); // m
//! assert!(rupture > 0.25 * radius && rupture < 0.26 * radius);
//! ```

pub mod closed_form;
pub mod contact_rule;
pub mod error;
pub mod exact;
pub mod kelvin;
pub mod lane_math;
pub mod law;
pub mod prepared;
pub mod rupture;
pub mod tabulated;
pub mod toroidal;

pub use error::CapillaryError;

/// Surface tensions the project accepts [N/m], in `caking bridge` and in scenes: liquids lie
/// between about 0.01 (liquid gases) and 0.6 (mercury); the bound keeps the forces of tiny
/// particles representable and refuses a mistyped exponent.
pub const SURFACE_TENSION_RANGE: (f64, f64) = (1e-6, 10.0);
pub use law::{
    force_star, particle_volume, AnyLaw, BridgeForce, BridgeInput, BridgeLaw, BridgeOutcome, LawKind,
    NoBridgeReason, SuctionBridge, SuctionLaw,
};
pub use prepared::{BridgeSpec, Prepared, PreparedCache, PreparedSuction, SuctionState};
