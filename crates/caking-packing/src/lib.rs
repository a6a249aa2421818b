//! Seeded, deterministic random sphere packings at a target porosity, their statistics,
//! and their files (CSV for the caking engine, LIGGGHTS `read_data`, YADE text).
//!
//! # Algorithm
//!
//! [`pack`] builds `N` spheres, monosized or from a [`SizeDistribution`], in a cube that is
//! periodic along any axes and bounded by flat walls along the others, at a target porosity
//! between [`MIN_POROSITY`] and [`MAX_POROSITY`]. It uses **growth with collective
//! rearrangement**:
//!
//! - Clarke, A. S. & Wiley, J. D., "Numerical simulation of the dense random packing of a
//!   binary mixture of hard spheres: amorphous metals", Phys. Rev. B 35, 7350 (1987);
//! - He, D., Ekere, N. N. & Cai, L., "Computer simulation of random packing of unequal
//!   particles", Phys. Rev. E 60, 7098 (1999);
//!
//! in which each rearrangement is the minimisation of the harmonic overlap energy
//! `E = 1/2 sum delta_ij^2`, as in the jamming studies of O'Hern, Silbert, Liu & Nagel,
//! "Jamming at zero temperature and zero applied stress", Phys. Rev. E 68, 011306 (2003),
//! done with FIRE: Bitzek, Koskinen, Gähler, Moseler & Gumbsch, "Structural relaxation made
//! simple", Phys. Rev. Lett. 97, 170201 (2006), in the semi-implicit form of Guénolé et al.,
//! "Assessment and optimization of the fast inertial relaxation engine (FIRE) for energy
//! minimization in atomistic simulations", Comput. Mater. Sci. 175, 109584 (2020).
//!
//! Why this one rather than Lubachevsky-Stillinger (event-driven compression) or the
//! force-biased algorithm of Jodrey-Tory / Mościński-Bargieł:
//!
//! - **The porosity is exact by construction.** The radii are drawn first and the box side
//!   follows from the target, `L^3 = sum(4/3 pi r^3) / (1 - porosity)`; the spheres then grow
//!   to exactly those radii. Lubachevsky-Stillinger and the force-biased algorithm stop at a
//!   density reached by a compression rate or a shrinking outer diameter, so the target is
//!   only approached, and they need a final rescaling.
//! - **Overlaps are controlled directly**: the final minimisation stops when the largest
//!   overlap is below [`RELAX_TOLERANCE`] (1e-5) of the smaller radius, a hundred times
//!   inside the guaranteed [`MAX_OVERLAP`] (1e-3), and the result is re-measured afresh.
//! - **The seed's targets are far below jamming** (porosity 0.5 against random close
//!   packing near 0.36), where the overlap energy has zero-energy minima reached in a few
//!   hundred iterations; the work per iteration is O(N) with a Verlet list built from a cell
//!   list, so 10^5 spheres take seconds. Event-driven dynamics needs an event queue and
//!   careful floating-point event ordering to stay deterministic.
//! - **Polydispersity and walls need nothing special**: a wall is a harmonic overlap with a
//!   plane; unequal radii change only the overlap.
//! - The random placement and the fast, athermal quench leave no crystalline order: the
//!   statistics report Steinhardt's Q6 and the crystal-like fraction to show it.
//!
//! The growth rate adapts: a step whose relaxation stalls is retried at half the increment
//! with twice the patience, so the compression is fast far from jamming and slow near it
//! (the slower the compression, the denser a random packing can get before it jams).
//!
//! # Limits (measured on 2 shared cores, release build, 10 000 spheres)
//!
//! - Monosized spheres: porosity 0.50 in about 1 s; 0.40 in 2-5 s; 0.38 in 5-11 s; 0.37 in
//!   7-27 s. Porosity 0.36 is the random close packing of equal spheres (solid fraction
//!   0.64): it succeeds or jams depending on the seed (23 s in one run, [`PackingError::Jammed`]
//!   after [`PackOptions::max_iterations`] in another). A size distribution packs denser:
//!   `lognormal:2.285e-6,0.25` reached 0.36 in 31 s.
//! - The packing is overlap-free, not mechanically stable: at porosity 0.5 few pairs touch
//!   (0.3 contacts per sphere within 1e-3 R) while most neighbours sit at small gaps (6.6 per
//!   sphere within 0.3 R). The engine's equilibration under capillary forces sets the contacts.
//! - Walls order the first layers: near random close packing a few per cent of the spheres
//!   count as crystal-like with walls (none in periodic boxes).
//!
//! Random numbers come from ChaCha20 ([`rand_chacha`]) seeded with [`PackRequest::seed`];
//! everything runs serially in a fixed order, so the same seed gives the same bytes.
//!
//! # Statistics
//!
//! [`statistics`] measures porosity, coordination at contact and within any gap `c R`, the
//! gap histogram, the fabric tensor and its anisotropy, and Q6 ([`stats`], [`order`]).
//!
//! # Files
//!
//! [`Packing::write_csv`] and [`Packing::read_csv`] (see [`io`] for the format),
//! [`Packing::write_liggghts`] (SI or cgs, `atom_style granular`) and [`Packing::write_yade`]
//! (`ymport.text`, with the periodic cell as a Python line). The peers' own files (LIGGGHTS
//! `read_data` and `dump custom`, YADE text) are read by [`peer_io`]. All writers are atomic
//! (`caking_atomic::write`).

// Loops over the three axes index several arrays at once; `for k in 0..3` says that best.
#![allow(clippy::needless_range_loop)]

mod cells;
mod error;
mod generate;
pub mod io;
pub mod order;
mod packing;
pub mod peer_io;
mod psd;
pub mod stats;

pub use caking_geometry::{Boundary, Domain, GeometryError, Vec3};
pub use error::PackingError;
pub use generate::{
    pack, pack_with, validate, PackOptions, PackReport, PackRequest, Progress, StageTiming, MAX_COUNT,
    MAX_OVERLAP, MAX_POROSITY, MIN_POROSITY, RELAX_TOLERANCE,
};
pub use packing::Packing;
pub use psd::{SizeDistribution, MAX_SIZE_RATIO, RADIUS_RANGE};
pub use stats::{statistics, BondOrder, Fabric, GapHistogram, Shell, Statistics, StatsOptions};
