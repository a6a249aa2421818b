//! The scene file's structure: serde types that mirror the TOML, every one with
//! `deny_unknown_fields` so that a misspelled key is an error with its line.
//!
//! Absent optional tables mean absent stages: no `[friction]`, no tangential force; no
//! `[capillary]`, no capillary stage; no `[gravity]`, no gravity.

use serde::Deserialize;

/// A whole scene file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Time stepping.
    pub simulation: SimulationTable,
    /// The box.
    pub domain: DomainTable,
    /// The particles.
    pub particles: ParticlesTable,
    /// Normal contact law (required: every scene has contacts).
    pub contact: ContactTable,
    /// Tangential friction (absent: frictionless).
    pub friction: Option<FrictionTable>,
    /// Capillary bridges (absent: dry).
    pub capillary: Option<CapillaryTable>,
    /// Gravity (absent: none).
    pub gravity: Option<GravityTable>,
    /// Numerical damping for relaxation (absent: none).
    pub numerical_damping: Option<NumericalDampingTable>,
    /// Van der Waals attraction (absent: none).
    pub van_der_waals: Option<VanDerWaalsTable>,
    /// Planar walls.
    #[serde(default, rename = "wall")]
    pub walls: Vec<WallTable>,
    /// Kinematic particle groups.
    #[serde(default, rename = "group")]
    pub groups: Vec<GroupTable>,
    /// Output.
    pub output: Option<OutputTable>,
}

/// `[simulation]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationTable {
    /// Time step [s].
    pub dt: f64,
    /// Number of steps.
    pub steps: u64,
    /// Verlet skin [m] (default 0.1 R_max).
    pub skin: Option<f64>,
    /// Worker threads (default 1; the CLI's --threads overrides).
    pub threads: Option<usize>,
    /// Track the energy balance (capillary and gravity work, dissipation; default false).
    pub energy: Option<bool>,
}

/// `[domain]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainTable {
    /// Lower corner [m] (default: from the particle file's `# box_min`).
    pub min: Option<[f64; 3]>,
    /// Upper corner [m].
    pub max: Option<[f64; 3]>,
    /// Periodic axes (default: from the file, else none).
    pub periodic: Option<[bool; 3]>,
}

/// `[particles]`: exactly one of `spheres`, `file`, `lattice`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesTable {
    /// Density [kg/m^3].
    pub density: f64,
    /// Spheres listed inline.
    pub spheres: Option<Vec<SphereTable>>,
    /// A CSV file `x,y,z,radius` (caking-packing's format; path relative to the scene).
    pub file: Option<String>,
    /// A jittered cubic lattice at a target porosity.
    pub lattice: Option<LatticeTable>,
}

/// One inline sphere.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereTable {
    /// Centre [m].
    pub position: [f64; 3],
    /// Radius [m].
    pub radius: f64,
    /// Velocity [m/s] (default 0).
    pub velocity: Option<[f64; 3]>,
}

/// `[particles.lattice]`: `count` spheres per axis on a simple cubic lattice filling a
/// periodic cube at `porosity`, each centre displaced by a seeded uniform jitter.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeTable {
    /// Spheres per axis.
    pub count: [usize; 3],
    /// Radius [m].
    pub radius: f64,
    /// Porosity [-] (at most 1 - pi/6 = 0.476 would make neighbours overlap).
    pub porosity: f64,
    /// Jitter amplitude as a fraction of the free gap between lattice neighbours [-].
    pub jitter: Option<f64>,
    /// RNG seed.
    pub seed: Option<u64>,
}

/// `[contact]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactTable {
    /// `linear` (seed eq. 5) or `hertz`.
    pub model: String,
    /// Linear stiffness K_n [N/m].
    pub stiffness: Option<f64>,
    /// Hertz effective modulus E* [Pa].
    pub effective_modulus: Option<f64>,
    /// Damping ratio (default 1: the seed's critical damping).
    pub damping_ratio: Option<f64>,
}

/// `[friction]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionTable {
    /// Coulomb coefficient mu.
    pub coefficient: f64,
    /// K_t / K_n (default 2/7: the sliding mode of two solid spheres, whose effective mass
    /// is 2/7 m*, then oscillates at the normal frequency; the seed gives no value).
    pub stiffness_ratio: Option<f64>,
    /// Tangential damping ratio (default 1: the seed's C_t = 2 sqrt(K_t m*)).
    pub damping_ratio: Option<f64>,
}

/// `[capillary]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapillaryTable {
    /// Law name (caking-capillary's names: `toroidal`, `willett-numeric`, ...).
    pub law: String,
    /// `condensation` (default) or `on-contact`.
    pub formation: Option<String>,
    /// Condensation cut-off gap over R (default 0.3).
    pub cutoff_ratio: Option<f64>,
    /// Surface tension [N/m] (default 0.072, water at 25 C).
    pub surface_tension: Option<f64>,
    /// Contact angle [deg] (default 0).
    pub contact_angle_deg: Option<f64>,
    /// Volume per bridge [m^3] (one of `volume`, `saturation`).
    pub volume: Option<f64>,
    /// Saturation degree nu [-] spread equally over the initial bridges.
    pub saturation: Option<f64>,
    /// Viscous bridge damping [N s/m] (default 0: off, as in the seed).
    pub viscous_damping: Option<f64>,
}

/// `[gravity]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravityTable {
    /// Acceleration [m/s^2].
    pub acceleration: [f64; 3],
}

/// `[van_der_waals]`: Hamaker attraction F = A R* / (6 D^2), D = max(gap, min_gap).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VanDerWaalsTable {
    /// Hamaker constant [J].
    pub hamaker: f64,
    /// Saturation distance [m] (default 0.4 nm).
    pub min_gap: Option<f64>,
    /// Range [m] (default 10 nm).
    pub cutoff: Option<f64>,
}

/// `[numerical_damping]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NumericalDampingTable {
    /// Cundall's local damping coefficient in [0, 1).
    pub coefficient: f64,
}

/// `[[wall]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallTable {
    /// A point on the plane [m].
    pub point: [f64; 3],
    /// Normal pointing into the domain.
    pub normal: [f64; 3],
    /// Prescribed velocity [m/s] (default 0: fixed; not with `target_force`).
    pub velocity: Option<[f64; 3]>,
    /// Servo: target compressive force on the wall [N].
    pub target_force: Option<f64>,
    /// Servo gain [m/(s N)] (required with `target_force`).
    pub gain: Option<f64>,
    /// Servo speed limit [m/s] (required with `target_force`).
    pub max_speed: Option<f64>,
}

/// `[[group]]`: particles whose centre lies in a slab move kinematically.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupTable {
    /// Name (for output).
    pub name: String,
    /// Velocity [m/s].
    pub velocity: [f64; 3],
    /// Axis of the slab: `x`, `y` or `z`.
    pub axis: Option<String>,
    /// Slab lower bound [m] (default: -infinity).
    pub min: Option<f64>,
    /// Slab upper bound [m] (default: +infinity).
    pub max: Option<f64>,
    /// Explicit particle ids (instead of a slab).
    pub ids: Option<Vec<usize>>,
}

/// `[output]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputTable {
    /// Steps between CSV rows (default: steps / 100).
    pub csv_every: Option<u64>,
    /// Steps between VTK snapshots (default 0: none).
    pub vtk_every: Option<u64>,
    /// Steps between checkpoints (default 0: none); each overwrites `checkpoint.txt`
    /// atomically, so the last good one survives a failed run.
    pub checkpoint_every: Option<u64>,
}
