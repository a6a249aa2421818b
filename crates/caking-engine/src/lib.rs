//! The DEM engine of `caking`: spheres, contact laws, liquid bridges, boundaries, the step.
//!
//! A [`Simulation`] is generic over its contact law ([`contact::Composed`] of a normal and a
//! tangential model) and its capillary stage ([`capillary::CapillaryStage`] with any
//! [`caking_capillary::BridgeLaw`], or the zero-sized [`capillary::NoCapillary`]); the
//! scene crate picks the concrete types once. Stages report their interaction range to
//! the neighbour search, so no search margin is set by hand.
//!
//! Modules: [`vec3`] (the vector type), [`domain`] (box, periodicity), [`particles`]
//! (state), [`neighbours`] (cell list, Verlet list), [`contact`] (seed eq. 5),
//! [`capillary`] (seed eq. 6), [`sim`] (the step), [`observe`] (measurements and files),
//! [`exec`] (deterministic parallelism), [`error`].

pub mod capillary;
pub mod checkpoint;
pub mod contact;
pub mod domain;
pub mod dynamics;
pub mod error;
pub mod exec;
pub mod neighbours;
pub mod observe;
pub mod particles;
pub mod protocol;
pub mod sim;
pub mod vec3;

pub use capillary::{CapillaryParams, CapillaryStage, Formation, NoCapillary, VolumeRule, Wetting};
pub use contact::{Composed, ContactLaw, Coulomb, Hertz, LinearSpringDashpot, Off, VanDerWaals, WithVdw};
pub use domain::Domain;
pub use dynamics::Dynamics;
pub use error::EngineError;
pub use particles::{Motion, Particles, Sphere};
pub use sim::{NumericalDamping, Servo, Settings, Simulation, TimeStepCheck, Wall};
pub use vec3::Vec3;
