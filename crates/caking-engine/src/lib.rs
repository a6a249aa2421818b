//! The DEM engine of `caking`: spheres, contact laws, liquid bridges, boundaries, the step.
//!
//! A [`Simulation`] is generic over its contact law ([`contact::Composed`] of a normal and a
//! tangential model) and its capillary stage ([`capillary::CapillaryStage`] with any
//! [`caking_capillary::BridgeLaw`], or the zero-sized [`capillary::NoCapillary`]); the
//! scene crate picks the concrete types once. Stages report their interaction range to
//! the neighbour search, so no search margin is set by hand.
//!
//! Modules: [`vec3`] and [`domain`] (the vector and the box, from `caking-geometry`,
//! shared with the packing crate), [`particles`]
//! (state), [`neighbours`] (cell list, Verlet list), [`contact`] (seed eq. 5, Hertz, van der
//! Waals), [`capillary`] (seed eq. 6), [`sim`] (the step, walls, servo walls, damping,
//! energy account), [`observe`] (measurements, CSV rows), [`vtk`] (binary VTK
//! snapshots and the `.pvd` collection for ParaView),
//! [`suction`] (bridges at constant suction: humidity via Kelvin), [`checkpoint`]
//! (versioned checkpoint and restart), [`dynamics`] (an object-safe view
//! for run-time callers), [`exec`] (deterministic parallelism), [`protocol`] (the seed's REV
//! protocol), [`tensile`] (the tensile test, resumable), [`error`].
//!
//! Zero cost: a disabled part is a type, not a flag. [`Off`] (no tangential force) has
//! history `()` and stores no torque; [`NoCapillary`] is zero-sized and its stage methods
//! are empty; laws that act only in contact compile the distant-force branch away. The
//! tests assert the sizes, and `benches/rev.rs` compares the composed dry law with a
//! hand-written loop.

pub use caking_geometry::{domain, vec3};

mod bridges;
pub mod capillary;
pub mod census;
pub mod checkpoint;
pub mod contact;
pub mod dynamics;
pub mod error;
pub mod exec;
pub mod lanes;
pub mod neighbours;
pub mod observe;
pub mod pair_pass;
pub mod particles;
pub mod protocol;
pub mod sim;
pub mod suction;
pub mod tensile;
pub mod vtk;
pub mod walls;

pub use capillary::{CapillaryParams, CapillaryStage, Formation, NoCapillary, VolumeRule, Wetting};
pub use contact::{Composed, ContactLaw, Coulomb, Hertz, LinearSpringDashpot, Off, VanDerWaals, WithVdw};
pub use domain::{Boundary, Domain, GeometryError};
pub use dynamics::Dynamics;
pub use error::EngineError;
pub use particles::{Motion, Particles, Sphere};
pub use sim::{NumericalDamping, Servo, Settings, Simulation, TimeStepCheck, Wall};
pub use suction::{ConstantSuctionStage, SuctionParams};
pub use vec3::Vec3;
pub use vtk::VtkSnapshot;
