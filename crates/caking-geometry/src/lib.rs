//! The geometry the packing and the engine share: [`Vec3`], and the [`Domain`], an
//! axis-aligned box with a [`Boundary`] per axis (periodic, open or walled), its minimum
//! image and its wrapping.
//!
//! Both `caking-packing` and `caking-engine` build on this crate, so a packing's box and a
//! simulation's box are one type with one minimum-image rule; this crate depends on
//! neither.

pub mod domain;
pub mod vec3;

pub use domain::{Boundary, Domain, GeometryError};
pub use vec3::Vec3;
