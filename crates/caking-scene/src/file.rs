//! The scene file's structure: serde types that mirror the TOML, every one with
//! `deny_unknown_fields` so that a misspelled key is an error with its line. They
//! serialise back to TOML ([`SceneFile::to_toml`]), so programs that make scenes (the
//! `caking tensile` shortcut, validation, the benches) build a value, not TOML text.
//!
//! Absent optional tables mean absent stages: no `[friction]`, no tangential force; no
//! `[capillary]`, no capillary stage; no `[gravity]`, no gravity.

use serde::{Deserialize, Deserializer, Serialize};

/// Fixed-size lists (`[x, y, z]`) read strictly: serde's own array impl reads the first three
/// values and silently ignores a fourth, so `min = [0, 0, 0, 1]` would load as `[0, 0, 0]`.
mod exactly {
    use serde::de::Error as _;

    use super::{Deserialize, Deserializer};

    fn three_of<'de, D: Deserializer<'de>, T>(v: Vec<T>) -> Result<[T; 3], D::Error> {
        let n = v.len();
        v.try_into()
            .map_err(|_| D::Error::invalid_length(n, &"an array of exactly 3 values"))
    }

    /// `[T; 3]`, exactly three values.
    pub fn three<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<[T; 3], D::Error> {
        three_of::<D, T>(Vec::deserialize(d)?)
    }

    /// `Option<[T; 3]>`, exactly three values when given.
    pub fn three_opt<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
        d: D,
    ) -> Result<Option<[T; 3]>, D::Error> {
        Option::<Vec<T>>::deserialize(d)?
            .map(three_of::<D, T>)
            .transpose()
    }
}

/// A whole scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
    #[serde(default, rename = "wall", skip_serializing_if = "Vec::is_empty")]
    pub walls: Vec<WallTable>,
    /// Kinematic particle groups.
    #[serde(default, rename = "group", skip_serializing_if = "Vec::is_empty")]
    pub groups: Vec<GroupTable>,
    /// Output.
    pub output: Option<OutputTable>,
    /// Protocol phases, run in order (absent: `[simulation] steps` plain steps).
    #[serde(default, rename = "phase", skip_serializing_if = "Vec::is_empty")]
    pub phases: Vec<PhaseTable>,
}

/// `[simulation]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationTable {
    /// Time step [s].
    pub dt: f64,
    /// Number of steps (required without `[[phase]]` tables; with them, use a `run` phase).
    pub steps: Option<u64>,
    /// Verlet skin [m] (default 0.1 R_max).
    pub skin: Option<f64>,
    /// Worker threads (default 1; the CLI's --threads overrides).
    pub threads: Option<usize>,
    /// Track the energy balance (capillary and gravity work, dissipation; default false).
    pub energy: Option<bool>,
}

/// `[domain]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainTable {
    /// Lower corner [m] (default: from the particle file's `# box_min`).
    #[serde(default, deserialize_with = "exactly::three_opt")]
    pub min: Option<[f64; 3]>,
    /// Upper corner [m].
    #[serde(default, deserialize_with = "exactly::three_opt")]
    pub max: Option<[f64; 3]>,
    /// Periodic axes (default: from the file, else none).
    #[serde(default, deserialize_with = "exactly::three_opt")]
    pub periodic: Option<[bool; 3]>,
}

/// `[particles]`: exactly one of `spheres`, `file`, `lattice`, `packing`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesTable {
    /// Density [kg/m^3].
    pub density: f64,
    /// Spheres listed inline.
    pub spheres: Option<Vec<SphereTable>>,
    /// A particle file (path relative to the scene), in `format`.
    pub file: Option<String>,
    /// The file's format: `caking-csv` (default; caking-packing's `x,y,z,radius`),
    /// `liggghts-data` (`read_data`, atom style granular), `liggghts-dump` (`dump custom`, one
    /// snapshot) or `yade-text` (`ymport.text`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    /// Units of a LIGGGHTS file, `si` or `cgs` (default: inferred from its densities).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<String>,
    /// A jittered cubic lattice at a target porosity.
    pub lattice: Option<LatticeTable>,
    /// A random packing generated by caking-packing when the scene is loaded.
    pub packing: Option<PackingTable>,
}

/// `[particles.packing]`: a seeded random packing of `count` spheres at `porosity` made by
/// caking-packing (growth and relaxation) when the scene loads; the box is the
/// packing's, periodic along `[domain] periodic` (default all axes) and bounded elsewhere.
/// Sizes: `radius` (monosized), or `radius_min` and `radius_max` (uniform), or `median`
/// and `sigma` (log-normal, ln r normal, truncated at 3 sigma).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PackingTable {
    /// Number of spheres.
    pub count: usize,
    /// Porosity [-].
    pub porosity: f64,
    /// Seed of the random stream (the same seed gives the same packing, bit for bit).
    pub seed: u64,
    /// Radius of monosized spheres [m].
    pub radius: Option<f64>,
    /// Smallest radius of a uniform distribution [m].
    pub radius_min: Option<f64>,
    /// Largest radius of a uniform distribution [m].
    pub radius_max: Option<f64>,
    /// Median radius of a log-normal distribution [m].
    pub median: Option<f64>,
    /// Standard deviation of ln r of a log-normal distribution [-].
    pub sigma: Option<f64>,
}

/// One inline sphere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereTable {
    /// Centre [m].
    #[serde(deserialize_with = "exactly::three")]
    pub position: [f64; 3],
    /// Radius [m].
    pub radius: f64,
    /// Velocity [m/s] (default 0).
    #[serde(default, deserialize_with = "exactly::three_opt")]
    pub velocity: Option<[f64; 3]>,
}

/// `[particles.lattice]`: `count` spheres per axis on a simple cubic lattice filling a
/// periodic cube at `porosity`, each centre displaced by a seeded uniform jitter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeTable {
    /// Spheres per axis.
    #[serde(deserialize_with = "exactly::three")]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CapillaryTable {
    /// Law name (caking-capillary's names: `toroidal`, `willett-numeric`, ...).
    pub law: String,
    /// `condensation` (default) or `on-contact`.
    pub formation: Option<String>,
    /// Condensation cut-off gap over R (default [`DEFAULT_CUTOFF_RATIO`]; read through
    /// [`CapillaryTable::cutoff_ratio`]).
    pub cutoff_ratio: Option<f64>,
    /// Surface tension [N/m] (default 0.072, water at 25 C).
    pub surface_tension: Option<f64>,
    /// Contact angle [deg] (default 0).
    pub contact_angle_deg: Option<f64>,
    /// Volume per bridge [m^3] (one of `volume`, `saturation`).
    pub volume: Option<f64>,
    /// Saturation degree nu [-] spread equally over the initial bridges.
    pub saturation: Option<f64>,
    /// Relative humidity a_w in (0, 1] (instead of `volume` or `saturation`): a stage at
    /// constant suction Dp = -(R_g T / V_m) ln a_w (Kelvin), each bridge's volume following
    /// its gap (condensing and evaporating). Needs a law with a suction form (toroidal,
    /// toroidal-gorge, young-laplace).
    pub humidity: Option<f64>,
    /// Temperature for the Kelvin equation [K] (default 298.15; only with `humidity`).
    pub temperature: Option<f64>,
    /// Molar volume of the liquid for the Kelvin equation [m^3/mol] (default water,
    /// 1.8069e-5; only with `humidity`).
    pub molar_volume: Option<f64>,
    /// Viscous bridge damping [N s/m] (default 0: off, as in the seed).
    pub viscous_damping: Option<f64>,
    /// The force while the spheres overlap: `law` (default, the law's value at gap 0),
    /// `rabinovich-a11` (LIGGGHTS washino's rule) or `none` (YADE's); fixed-volume bridges
    /// only ([`caking_capillary::contact_rule`]).
    pub at_contact: Option<String>,
}

/// The condensation cut-off gap over R* where `[capillary] cutoff_ratio` is not given (the
/// seed's 0.3).
pub const DEFAULT_CUTOFF_RATIO: f64 = 0.3;

impl CapillaryTable {
    /// The condensation cut-off gap over R*, the default where not given.
    pub fn cutoff_ratio(&self) -> f64 {
        self.cutoff_ratio.unwrap_or(DEFAULT_CUTOFF_RATIO)
    }
}

/// `[gravity]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravityTable {
    /// Acceleration [m/s^2].
    #[serde(deserialize_with = "exactly::three")]
    pub acceleration: [f64; 3],
}

/// `[van_der_waals]`: Hamaker attraction F = A R* / (6 D^2), D = max(gap, min_gap).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NumericalDampingTable {
    /// Cundall's local damping coefficient in [0, 1).
    pub coefficient: f64,
}

/// `[[wall]]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallTable {
    /// A point on the plane [m].
    #[serde(deserialize_with = "exactly::three")]
    pub point: [f64; 3],
    /// Normal pointing into the domain.
    #[serde(deserialize_with = "exactly::three")]
    pub normal: [f64; 3],
    /// Prescribed velocity [m/s] (default 0: fixed; not with `target_force`).
    #[serde(default, deserialize_with = "exactly::three_opt")]
    pub velocity: Option<[f64; 3]>,
    /// Servo: target compressive force on the wall [N].
    pub target_force: Option<f64>,
    /// Servo gain [m/(s N)] (required with `target_force`).
    pub gain: Option<f64>,
    /// Servo speed limit [m/s] (required with `target_force`).
    pub max_speed: Option<f64>,
}

/// `[[group]]`: particles whose centre lies in a slab move kinematically.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupTable {
    /// Name (for output).
    pub name: String,
    /// Velocity [m/s].
    #[serde(deserialize_with = "exactly::three")]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputTable {
    /// Steps between CSV rows (default: steps / 100). With `[[phase]]` tables this is the
    /// cadence of the `run` phases (default: their steps / 100); every phase also adds a row
    /// at its end.
    pub csv_every: Option<u64>,
    /// Steps between VTK snapshots (default 0: none); with phases, during `run` phases (the
    /// tensile phase writes its own snapshots).
    pub vtk_every: Option<u64>,
    /// Steps between checkpoints (default 0: none); each overwrites `checkpoint.txt`
    /// atomically, so the last good one survives a failed run.
    pub checkpoint_every: Option<u64>,
}

/// One `[[phase]]` of the protocol; `kind` picks the table's keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PhaseTable {
    /// `kind = "distribute_liquid"`.
    DistributeLiquid(DistributeLiquidTable),
    /// `kind = "equilibrate"`.
    Equilibrate(EquilibrateTable),
    /// `kind = "fix_layers"`.
    FixLayers(FixLayersTable),
    /// `kind = "tensile"`.
    Tensile(TensileTable),
    /// `kind = "run"`.
    Run(RunTable),
}

/// `kind = "distribute_liquid"`: liquid into bridges on every pair within the `[capillary]`
/// cut-off (replacing any bridges), each bridge's volume then fixed. One of `saturation`
/// and `humidity`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DistributeLiquidTable {
    /// Saturation degree nu = liquid / pore volume [-], spread equally (the seed).
    pub saturation: Option<f64>,
    /// Relative humidity a_w [-]: each bridge gets the toroidal volume at the Kelvin suction
    /// at its gap.
    pub humidity: Option<f64>,
    /// Temperature for the Kelvin equation [K] (default 298.15).
    pub temperature: Option<f64>,
    /// Molar volume of the liquid for the Kelvin equation [m^3/mol] (default water,
    /// 1.8069e-5).
    pub molar_volume: Option<f64>,
}

/// `kind = "equilibrate"`: run until the kinetic energy stays below a threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquilibrateTable {
    /// Threshold on the kinetic energy over the capillary energy scale N_b F_mean R_mean
    /// (default 1e-6).
    pub kinetic_energy_ratio: Option<f64>,
    /// Time limit [s] (default 1e-4).
    pub max_time: Option<f64>,
    /// Whether an unconverged phase (time limit hit) stops the run (default false: a
    /// warning).
    pub require_converged: Option<bool>,
    /// Window the energy must stay below the threshold, in critical steps (default 20).
    pub window_critical_steps: Option<f64>,
    /// Relaxation time of the velocity quench, in critical steps (default 50).
    pub quench_critical_steps: Option<f64>,
    /// Whether the quench acts (default true).
    pub quench: Option<bool>,
    /// Steps between kinetic-energy samples (default 10).
    pub check_every: Option<u64>,
}

/// `kind = "fix_layers"`: the particles within a layer thickness of the box bottom and top
/// become kinematic and held at rest (the seed's REV "placed between two walls" while it
/// equilibrates); a later tensile phase pulls the top one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixLayersTable {
    /// Thickness of each layer over the mean radius [-] (default 2).
    pub layer_thickness_radii: Option<f64>,
}

/// `kind = "tensile"`: bottom layer fixed, top layer pulled up along +z.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TensileTable {
    /// Thickness of each boundary layer over the mean radius [-] (default 2; not with a
    /// fix_layers phase before, whose layers are used).
    pub layer_thickness_radii: Option<f64>,
    /// Speed of the top layer [m/s].
    pub velocity: f64,
    /// Displacement of the top layer at which the test ends, over the mean radius [-].
    pub displacement_radii: f64,
    /// Steps between samples of the curve (default 50).
    pub sample_every: Option<u64>,
    /// End earlier once the stress has stayed below this fraction of the peak (after it)
    /// for `stop_window_radii` (default: run to the displacement).
    pub stop_below_fraction: Option<f64>,
    /// Displacement window of the early end, over the radius (default 0.05).
    pub stop_window_radii: Option<f64>,
    /// Failure: the first sample after the peak whose stress is below this fraction of it
    /// (default 0.5); its state is written as `failure.vtu`.
    pub failure_fraction: Option<f64>,
}

/// `kind = "run"`: plain steps, with the `[output]` series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunTable {
    /// Number of steps.
    pub steps: u64,
}

impl SceneFile {
    /// The scene as TOML text (the keys that are set; defaults stay implicit).
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string(self)
    }

    /// The first phase of a kind, to change it.
    fn phase_mut(&mut self, kind: &str) -> Option<&mut PhaseTable> {
        self.phases.iter_mut().find(|p| p.kind() == kind)
    }

    /// The `distribute_liquid` phase, if any.
    pub fn distribute_liquid_mut(&mut self) -> Option<&mut DistributeLiquidTable> {
        match self.phase_mut("distribute_liquid")? {
            PhaseTable::DistributeLiquid(t) => Some(t),
            _ => None,
        }
    }

    /// The `tensile` phase, if any.
    pub fn tensile_mut(&mut self) -> Option<&mut TensileTable> {
        match self.phase_mut("tensile")? {
            PhaseTable::Tensile(t) => Some(t),
            _ => None,
        }
    }

    /// The `equilibrate` phase, if any.
    pub fn equilibrate_mut(&mut self) -> Option<&mut EquilibrateTable> {
        match self.phase_mut("equilibrate")? {
            PhaseTable::Equilibrate(t) => Some(t),
            _ => None,
        }
    }
}

impl PhaseTable {
    /// The kind as written in the scene.
    pub fn kind(&self) -> &'static str {
        match self {
            PhaseTable::DistributeLiquid(_) => "distribute_liquid",
            PhaseTable::Equilibrate(_) => "equilibrate",
            PhaseTable::FixLayers(_) => "fix_layers",
            PhaseTable::Tensile(_) => "tensile",
            PhaseTable::Run(_) => "run",
        }
    }
}
