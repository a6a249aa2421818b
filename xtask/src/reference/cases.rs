//! The reference cases: their parameters, gap schedules and tolerances, and how each one's
//! peer input is filled from its committed template.
//!
//! Every number a peer receives is printed with Rust's shortest round-trip formatting, so the
//! peer parses exactly the double the xtask holds.

use serde_json::{json, Value};

/// Particle radius of the pair cases [m]: the seed's REV radius (physics.md section 1).
pub const RADIUS: f64 = 2.285e-6;
/// Surface tension of water at 25 C [N/m] (physics.md section 5).
pub const SURFACE_TENSION: f64 = 0.07197;

/// Relative tolerance of `--check` (regenerated against committed data, every numeric
/// field, scaled by the column's largest magnitude where a value crosses zero): the pair
/// and collision scenes run on one thread and are deterministic for a given package and
/// input, so a rerun reproduces the data bitwise on the same machine; 1e-10 leaves room for
/// a different libm on another machine while catching any change of model or input.
pub const CHECK_TOLERANCE: f64 = 1e-10;

/// Which peer program runs a case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tool {
    /// YADE 2023.02a, double precision (`yade`).
    Yade,
    /// YADE 2023.02a, 150-bit MPFR build (`yade-mpfr150`, shipped in the same package).
    YadeMpfr150,
    /// LIGGGHTS-PUBLIC 3.8.0 (`liggghts`).
    Liggghts,
}

impl Tool {
    /// Directory name under `reference-data/`.
    pub fn dir(self) -> &'static str {
        match self {
            Tool::Yade | Tool::YadeMpfr150 => "yade",
            Tool::Liggghts => "liggghts",
        }
    }

    /// The executable.
    pub fn program(self) -> &'static str {
        match self {
            Tool::Yade => "yade",
            Tool::YadeMpfr150 => "yade-mpfr150",
            Tool::Liggghts => "liggghts",
        }
    }

    /// The Debian package that ships the executable.
    pub fn package(self) -> &'static str {
        match self {
            Tool::Yade | Tool::YadeMpfr150 => "yade",
            Tool::Liggghts => "liggghts",
        }
    }
}

/// How the raw peer output becomes the committed CSV.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// YADE capillary pull-off (raw.csv already in SI).
    YadePairs,
    /// YADE collision (raw.csv already in SI).
    YadeCollision,
    /// LIGGGHTS capillary pull-off, one run per liquid content (cgs dump files).
    LiggghtsPairs {
        /// The `cohesion` model name.
        cohesion: &'static str,
    },
    /// LIGGGHTS collision (cgs dump file).
    LiggghtsCollision,
    /// YADE bridged pair pulled apart (raw.csv already in SI).
    YadePull,
    /// LIGGGHTS bridged pair pulled apart (cgs dump file).
    LiggghtsPull,
    /// YADE REV tensile test, one run per packing seed.
    YadeRev,
    /// LIGGGHTS REV tensile test, one run per packing seed.
    LiggghtsRev,
    /// A caking packing read by the peer and written back by its own writers
    /// ([`super::peer_files`]).
    PeerFiles,
}

/// One reference case.
#[derive(Debug, Clone)]
pub struct Case {
    /// Peer program.
    pub tool: Tool,
    /// Case name: the directory `reference-data/<tool>/<name>/`.
    pub name: &'static str,
    /// Directory (under `reference-data/<tool>/`) holding the template the case uses.
    pub template_dir: &'static str,
    /// Template file name.
    pub template: &'static str,
    /// What the case is, for the manifest.
    pub description: &'static str,
    /// Relative tolerance of `--check` on every numeric field (regenerated against
    /// committed data).
    pub check_tolerance: f64,
    /// The converter.
    pub kind: Kind,
}

impl Case {
    /// `tool/name`.
    pub fn id(&self) -> String {
        format!("{}/{}", self.tool.dir(), self.name)
    }
}

/// YADE's six ViscElCap `CapillarType` strings (an unknown string silently gives zero force).
pub const YADE_LAWS: [&str; 6] = [
    "Willett_numeric",
    "Willett_analytic",
    "Weigert",
    "Rabinovich",
    "Lambert",
    "Soulie",
];
/// Bridge volume over particle volume of the pair curves.
pub const V_STARS: [f64; 4] = [1e-5, 1e-3, 1e-2, 5e-2];
/// Contact angles of the YADE pair curves [deg] (YADE takes degrees).
pub const THETAS_DEG: [f64; 2] = [0.0, 20.0];
/// LIGGGHTS easo liquid contents (volume fractions of the particle): the bridge gets
/// (1 - sqrt(3)/2) = 0.134 of it for equal spheres, so V/V_p = 1.0e-5 .. 5.0e-2.
pub const EASO_CONTENTS: [f64; 4] = [7.5e-5, 7.5e-3, 7.5e-2, 0.375];
/// LIGGGHTS washino liquid contents: the bridge gets 0.05 (Vi + Vj) = 0.1 of one particle's
/// content, so V/V_p = 1e-5 .. 5e-2.
pub const WASHINO_CONTENTS: [f64; 4] = [1e-4, 1e-2, 0.1, 0.5];

/// Collision parameters (SI): REV radius and mass (physics.md section 6), K = 100 N/m.
pub mod collision {
    /// Radius [m].
    pub const RADIUS: f64 = super::RADIUS;
    /// Density [kg/m^3] (m = 7.496e-14 kg at the REV radius).
    pub const DENSITY: f64 = 1500.0;
    /// Pair normal stiffness K [N/m].
    pub const KN: f64 = 100.0;
    /// Target restitution coefficient, sets the damping C.
    pub const RESTITUTION: f64 = 0.5;
    /// Approach speed of each sphere [m/s] (relative speed 2 v0).
    pub const V0: f64 = 0.05;
    /// Time step [s]: about 1/600 of the contact time.
    pub const DT: f64 = 1e-10;
    /// Steps written (contact lasts about 620).
    pub const STEPS: usize = 1000;

    /// Particle mass [kg], 4/3 pi R^3 rho.
    pub fn mass() -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3) * DENSITY
    }

    /// Pair damping C [N s/m] giving restitution e for a linear spring-dashpot:
    /// zeta = -ln e / sqrt(pi^2 + ln^2 e), C = 2 zeta sqrt(K m_eff), m_eff = m/2.
    pub fn damping() -> f64 {
        let ln_e = RESTITUTION.ln();
        let zeta = -ln_e / (std::f64::consts::PI.powi(2) + ln_e * ln_e).sqrt();
        2.0 * zeta * (KN * mass() / 2.0).sqrt()
    }
}

/// Parameters of the bridged-pair pull (SI): two equal spheres at the REV radius, one held
/// still, the other driven away at a constant speed from an initial overlap (YADE forms
/// bridges only on contact) through rupture; bridge volume V/V_p = 1e-3.
pub mod pull {
    /// Radius [m].
    pub const RADIUS: f64 = super::RADIUS;
    /// Density [kg/m^3].
    pub const DENSITY: f64 = 1500.0;
    /// Pair contact stiffness K [N/m] (undamped; acts only while overlapping).
    pub const KN: f64 = 100.0;
    /// Bridge volume over particle volume.
    pub const V_STAR: f64 = 1e-3;
    /// washino liquid content giving V/V_p = V_STAR (the bridge gets 0.05 (Vi + Vj)).
    pub const WASHINO_CONTENT: f64 = V_STAR / 0.1;
    /// Initial overlap as a fraction of 2R.
    pub const OVERLAP0: f64 = 1e-3;
    /// Pull speed [m/s] (kinematic: no dynamics, so the speed only sets the sampling).
    pub const SPEED: f64 = 0.1;
    /// Time step [s] (1e-10 m of travel per step, ~1/3700 of the rupture gap).
    pub const DT: f64 = 1e-9;
    /// Steps (to 4.2e-7 m, past both rupture gaps, ~3.7e-7 m).
    pub const STEPS: usize = 4200;
    /// Output every this many steps.
    pub const EVERY: usize = 10;

    /// Particle volume [m^3].
    pub fn particle_volume() -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3)
    }
}

/// Parameters of the REV tensile test across the three engines (SI): a caking-packing
/// packing of equal spheres per seed, periodic in x and y, open in z, radii inflated by
/// `INFLATE` in every engine (the relaxed packing has no touching pair, and YADE forms
/// bridges only on contact: the inflation makes every pair with s <= 2 (INFLATE - 1) R
/// touch), frictionless linear spring-dashpot, bottom layer still, top layer pulled.
pub mod rev {
    /// Packing seeds (the seed-to-seed scatter sets the comparison's tolerance).
    pub const SEEDS: [u64; 3] = [1, 2, 3];
    /// Spheres per packing.
    pub const COUNT: usize = 600;
    /// Packing porosity (close to caking-packing's jamming limit, so that many pairs nearly touch).
    pub const POROSITY: f64 = 0.38;
    /// Packing radius [m] (before inflation).
    pub const RADIUS: f64 = super::RADIUS;
    /// Radius factor applied in every engine.
    pub const INFLATE: f64 = 1.0015;
    /// Density [kg/m^3].
    pub const DENSITY: f64 = 1500.0;
    /// Pair contact stiffness K [N/m].
    pub const KN: f64 = 100.0;
    /// Damping ratio zeta of the contact dashpot (C = 2 zeta sqrt(K m/2)).
    pub const DAMPING_RATIO: f64 = 0.3;
    /// washino's bridging window and caking's condensation cut-off, over R.
    pub const WINDOW: f64 = 0.3;
    /// Time step [s] (critical pi sqrt(m*/K) = 1.9e-8 s).
    pub const DT: f64 = 3e-9;
    /// Steps with both layers still before the pull.
    pub const RELAX: usize = 1000;
    /// Steps of the pull.
    pub const PULL: usize = 3000;
    /// Top-layer speed [m/s] (0.39 R over the pull).
    pub const SPEED: f64 = 0.1;
    /// Output every this many steps.
    pub const EVERY: usize = 50;
    /// Layer thickness over R: particles whose centre is within it of the box bottom or top.
    pub const LAYER: f64 = 2.5;

    /// Inflated radius [m].
    pub fn radius() -> f64 {
        RADIUS * INFLATE
    }
    /// Particle mass at the inflated radius [kg].
    pub fn mass() -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * radius().powi(3) * DENSITY
    }
    /// Pair damping C [N s/m].
    pub fn damping() -> f64 {
        2.0 * DAMPING_RATIO * (KN * mass() / 2.0).sqrt()
    }
    /// Bridge volume [m^3]: V^(1/3) = WINDOW R (inflated), so washino's window and rupture
    /// coincide with the 0.3 R cut-off; the same volume for YADE's Willett_numeric.
    pub fn bridge_volume() -> f64 {
        (WINDOW * radius()).powi(3)
    }
    /// washino liquid content giving that volume (bond volume 0.05 (Vi + Vj)).
    pub fn washino_content() -> f64 {
        bridge_volume() / (0.1 * 4.0 / 3.0 * std::f64::consts::PI * radius().powi(3))
    }
    /// The packing of `seed`.
    pub fn packing(seed: u64) -> anyhow::Result<caking_packing::Packing> {
        let request = caking_packing::PackRequest {
            count: COUNT,
            porosity: POROSITY,
            sizes: caking_packing::SizeDistribution::Mono { radius: RADIUS },
            periodic: [true, true, false],
            seed,
        };
        let (p, _) = caking_packing::pack(&request, &mut |_| {})
            .map_err(|e| anyhow::anyhow!("packing seed {seed}: {e}"))?;
        Ok(p)
    }
}

/// All cases, in the order they run.
pub fn all() -> Vec<Case> {
    vec![
        Case {
            tool: Tool::Liggghts,
            name: "peer_files",
            template_dir: "peer_files",
            template: "template.in",
            description: "LIGGGHTS read_data of a caking-packing packing (300 spheres, periodic) exported in cgs and in SI, written back by LIGGGHTS's write_data and write_dump custom (atoms at 17 digits)",
            check_tolerance: 0.0,
            kind: Kind::PeerFiles,
        },
        Case {
            tool: Tool::Yade,
            name: "peer_files",
            template_dir: "peer_files",
            template: "template.py",
            description: "YADE ymport.text of a caking-packing packing (300 spheres, periodic; the cell from the export's Python line), written back by YADE's export.text (6 digits) with the cell YADE made",
            check_tolerance: 0.0,
            kind: Kind::PeerFiles,
        },
        Case {
            tool: Tool::Yade,
            name: "capillary_pairs",
            template_dir: "capillary_pairs",
            template: "template.py",
            description: "YADE ViscElCap pair force against gap, six laws x V/Vp {1e-5,1e-3,1e-2,5e-2} x theta {0,20} deg, equal spheres R = 2.285 um, gamma = 0.07197 N/m, bridge formed on contact, pulled apart at prescribed positions through rupture",
            check_tolerance: CHECK_TOLERANCE,
            kind: Kind::YadePairs,
        },
        Case {
            tool: Tool::YadeMpfr150,
            name: "capillary_hard",
            template_dir: "capillary_pairs",
            template: "template.py",
            description: "yade-mpfr150 (150-bit) pair forces at hard points: gaps 1e-12..1e-3 R, just below rupture, tiny volumes; inputs passed exactly as doubles; 45 digits plus nearest double and remainder in ulps",
            check_tolerance: CHECK_TOLERANCE,
            kind: Kind::YadePairs,
        },
        Case {
            tool: Tool::Liggghts,
            name: "easo_pairs",
            template_dir: "easo_pairs",
            template: "template.in",
            description: "LIGGGHTS easo/capillary/viscous pair force against gap (cgs run, converted to SI), theta 0, liquid content {7.5e-5,7.5e-3,7.5e-2,0.375}, zero viscosity, bridge formed on contact, pulled apart at prescribed positions through rupture",
            check_tolerance: CHECK_TOLERANCE,
            kind: Kind::LiggghtsPairs { cohesion: "easo/capillary/viscous" },
        },
        Case {
            tool: Tool::Liggghts,
            name: "washino_pairs",
            template_dir: "easo_pairs",
            template: "template.in",
            description: "LIGGGHTS washino/capillary/viscous pair force against gap (cgs run, converted to SI), theta 0, liquid content {1e-4,1e-2,0.1,0.5}, zero viscosity, pulled apart at prescribed positions through rupture",
            check_tolerance: CHECK_TOLERANCE,
            kind: Kind::LiggghtsPairs { cohesion: "washino/capillary/viscous" },
        },
        Case {
            tool: Tool::Yade,
            name: "collision_viscel",
            template_dir: "collision_viscel",
            template: "template.py",
            description: "YADE ViscElMat head-on collision of two equal spheres, K = 100 N/m, C for e = 0.5, v0 = +-0.05 m/s, dt = 1e-10 s: overlap and velocities against time",
            check_tolerance: CHECK_TOLERANCE,
            kind: Kind::YadeCollision,
        },
        Case {
            tool: Tool::Liggghts,
            name: "collision_hooke",
            template_dir: "collision_hooke",
            template: "template.in",
            description: "LIGGGHTS hooke/stiffness (absolute_damping, limitForce) head-on collision, same K, C, m, v0, dt as yade/collision_viscel (cgs run, converted to SI): overlap and velocities against time",
            check_tolerance: CHECK_TOLERANCE,
            kind: Kind::LiggghtsCollision,
        },
        Case {
            tool: Tool::Yade,
            name: "pull_willett",
            template_dir: "pull_willett",
            template: "template.py",
            description: "YADE ViscElCap Willett_numeric bridged pair pulled apart through rupture: R = 2.285 um, V/Vp = 1e-3, theta 0, gamma = 0.07197 N/m, undamped contact K = 100 N/m, bridge formed on contact at overlap 1e-3 of 2R, one sphere still, the other driven at 0.1 m/s, dt = 1e-9 s, every 10th step",
            check_tolerance: CHECK_TOLERANCE,
            kind: Kind::YadePull,
        },
        Case {
            tool: Tool::Liggghts,
            name: "pull_washino",
            template_dir: "pull_washino",
            template: "template.in",
            description: "LIGGGHTS washino/capillary/viscous bridged pair pulled apart through rupture (cgs run, converted to SI): same spheres, speed, dt and contact as yade/pull_willett, liquid content 1e-2 (V/Vp = 1e-3), theta 0, zero viscosity, fix move linear",
            check_tolerance: CHECK_TOLERANCE,
            kind: Kind::LiggghtsPull,
        },
        Case {
            tool: Tool::Liggghts,
            name: "rev_tensile",
            template_dir: "rev_tensile",
            template: "template.in",
            description: "LIGGGHTS REV tensile test, seeds 1-3: 600 equal spheres from caking-packing (porosity 0.38, periodic x y), radii x 1.0015, frictionless hooke/stiffness K = 100 N/m zeta 0.3, washino bridges on every pair within 0.3 R (V^(1/3) = 0.3 R), bottom layer still, top layer pulled at 0.1 m/s after 1000 relaxation steps, dt = 3e-9 s (cgs run, converted to SI)",
            check_tolerance: REV_CHECK_TOLERANCE,
            kind: Kind::LiggghtsRev,
        },
        Case {
            tool: Tool::Yade,
            name: "rev_tensile",
            template_dir: "rev_tensile",
            template: "template.py",
            description: "YADE REV tensile test, seeds 1-3: the same packings, radii, contact, layers and pull as liggghts/rev_tensile, ViscElCap Willett_numeric bridges of the same volume formed on contact",
            check_tolerance: REV_CHECK_TOLERANCE,
            kind: Kind::YadeRev,
        },
    ]
}

/// Relative tolerance of `--check` on the REV cases (scaled by each column's largest
/// magnitude where a value is small): many-body runs; a one-thread run of the same package
/// on the same input is deterministic, so a rerun should reproduce the data bitwise, and
/// the bound only leaves room for another libm or CPU that changes the chaotic trajectory.
pub const REV_CHECK_TOLERANCE: f64 = 1e-10;

/// Gap schedule of the double-precision curves, as fractions of YADE's own rupture distance
/// s_c: 39 log-spaced points from 1e-5 s_c, then 0.5 .. 0.999 s_c, then one point at
/// 1.001 s_c that must find the bridge broken.
pub fn pair_fractions() -> Vec<f64> {
    let mut f: Vec<f64> = (0..39)
        .map(|k| 1e-5 * 10f64.powf(5.0 * k as f64 / 39.0))
        .collect();
    f.extend([0.5, 0.9, 0.99, 0.999, 1.001]);
    f.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    f.dedup();
    f
}

/// The JSON parameters of a YADE case.
pub fn yade_params(case: &Case) -> Value {
    match case.kind {
        Kind::YadePairs if case.tool == Tool::Yade => {
            let gaps: Vec<Value> = pair_fractions().into_iter().map(|f| json!(["C", f])).collect();
            let mut curves = Vec::new();
            for law in YADE_LAWS {
                for v in V_STARS {
                    for th in THETAS_DEG {
                        curves.push(json!({"law": law, "v_star": v, "theta_deg": th, "gaps": gaps}));
                    }
                }
            }
            json!({"precision": "double", "radius": RADIUS, "surface_tension": SURFACE_TENSION, "curves": curves})
        }
        Kind::YadePairs => {
            // Hard points: tiny gaps (absolute, in units of R), mid gaps, just below rupture
            // (fractions of s_c), and one point past it; tiny and ordinary volumes.
            let mut gaps: Vec<Value> = [1e-12, 1e-9, 1e-6, 1e-3]
                .iter()
                .map(|g| json!(["R", g]))
                .collect();
            gaps.extend(
                [0.5, 1.0 - 1e-6, 1.0 - 1e-9, 1.001]
                    .iter()
                    .map(|f| json!(["C", f])),
            );
            let mut curves = Vec::new();
            for law in YADE_LAWS {
                for v in [1e-9, 1e-7, 1e-5, 1e-2] {
                    for th in THETAS_DEG {
                        curves.push(json!({"law": law, "v_star": v, "theta_deg": th, "gaps": gaps}));
                    }
                }
            }
            // Weigert outside its domain: at V* = 0.3 (V/R^3 = 1.26) the asin argument
            // (V / (0.96 R^3 Ca Ct))^(1/4) exceeds 1 for gaps below ~0.08 R, where YADE's
            // force is NaN; the project must answer "no bridge" there, never NaN.
            let weigert_gaps: Vec<Value> = [1e-6, 1e-2, 0.05, 0.1, 0.2]
                .iter()
                .map(|g| json!(["R", g]))
                .collect();
            let mut weigert_gaps = weigert_gaps;
            weigert_gaps.extend([0.5, 1.001].iter().map(|f| json!(["C", f])));
            curves.push(json!({"law": "Weigert", "v_star": 0.3, "theta_deg": 0.0, "gaps": weigert_gaps}));
            json!({"precision": "mpfr150", "radius": RADIUS, "surface_tension": SURFACE_TENSION, "curves": curves})
        }
        Kind::YadeCollision => {
            use collision::*;
            json!({"radius": RADIUS, "density": DENSITY, "kn": KN, "cn": damping(), "v0": V0, "dt": DT, "steps": STEPS})
        }
        Kind::YadePull => {
            use pull::*;
            json!({"radius": RADIUS, "density": DENSITY, "kn": KN,
                   "bridge_volume": V_STAR * particle_volume(), "surface_tension": SURFACE_TENSION,
                   "x0": 2.0 * RADIUS * (1.0 - OVERLAP0), "speed": SPEED, "dt": DT,
                   "steps": STEPS, "every": EVERY})
        }
        Kind::YadeRev => {
            use rev::*;
            json!({"density": DENSITY, "kn": KN, "cn": damping(), "bridge_volume": bridge_volume(),
                   "surface_tension": SURFACE_TENSION, "inflate": INFLATE, "layer": LAYER * radius(),
                   "skin": 0.2 * radius(), "dt": DT, "relax": RELAX, "pull": PULL, "speed": SPEED,
                   "every": EVERY})
        }
        _ => unreachable!("not a YADE case"),
    }
}

/// Fills `@NAME@` placeholders; fails if any remains.
pub fn fill(template: &str, pairs: &[(&str, String)]) -> anyhow::Result<String> {
    let mut out = template.to_string();
    for (k, v) in pairs {
        let key = format!("@{k}@");
        anyhow::ensure!(out.contains(&key), "template lacks placeholder {key}");
        out = out.replace(&key, v);
    }
    if let Some(pos) = out.find('@') {
        let rest = &out[pos..];
        if let Some(end) = rest[1..].find('@') {
            let name = &rest[1..end + 1];
            if !name.is_empty()
                && name
                    .chars()
                    .all(|c| c.is_ascii_uppercase() || c == '_' || c.is_ascii_digit())
            {
                anyhow::bail!("placeholder @{name}@ left unfilled");
            }
        }
    }
    Ok(out)
}

/// LIGGGHTS's bridge volume for two equal spheres of radius `r` [cm] and liquid content
/// `x`, times 1000, evaluated in the same order of operations as LIGGGHTS 3.8.0
/// (`cohesion_model_easo_capillary_viscous.h`, `..._washino_...`), so that the SI data
/// carries the exact volume the peer used.
pub fn liggghts_bond_volume_1000(cohesion: &str, r: f64, x: f64) -> f64 {
    let vol_l1000 = 1333.333333 * std::f64::consts::PI * r * r * r * x;
    if cohesion.starts_with("easo") {
        let radsum = r + r;
        let vol_bond = 0.5 * vol_l1000 * (1. - (1. - r * r / (radsum * radsum)).sqrt());
        vol_bond + vol_bond
    } else {
        (vol_l1000 + vol_l1000) * 0.05
    }
}

/// LIGGGHTS's rupture distance (theta = 0) [cm]: (1 + theta/2) cbrt(1000 V) 0.1.
pub fn liggghts_dist_max(vol_bond_1000: f64) -> f64 {
    vol_bond_1000.cbrt() * 0.1
}

/// Filled LIGGGHTS pair inputs: one per liquid content, `(file name, text)`.
pub fn liggghts_pair_inputs(cohesion: &str, template: &str) -> anyhow::Result<Vec<(String, String)>> {
    let contents: &[f64] = if cohesion.starts_with("easo") {
        &EASO_CONTENTS
    } else {
        &WASHINO_CONTENTS
    };
    let r = RADIUS * 100.0; // cm
    let d = 2.0 * r;
    let mut out = Vec::new();
    for (k, &x) in contents.iter().enumerate() {
        let dist_max = liggghts_dist_max(liggghts_bond_volume_1000(cohesion, r, x));
        let mut steps = String::new();
        for f in pair_fractions() {
            let pos = d + f * dist_max;
            steps.push_str(&format!("set             atom 2 x {pos:e}\nrun             1\n"));
        }
        let text = fill(
            template,
            &[
                ("SKIN", format!("{:e}", d)),
                ("SURFACE_TENSION", format!("{:e}", SURFACE_TENSION * 1000.0)),
                ("LIQUID_CONTENT", format!("{x:e}")),
                // Past every rupture distance of these volumes, so that LIGGGHTS's own
                // volume-based distance governs.
                ("MAX_SEPARATION_RATIO", "2.0".to_string()),
                ("COHESION", cohesion.to_string()),
                ("X0", format!("{:e}", d * (1.0 - 1e-3))),
                ("DIAMETER", format!("{d:e}")),
                ("STEPS", steps),
            ],
        )?;
        out.push((format!("input_{k}.in"), text));
    }
    Ok(out)
}

/// Filled LIGGGHTS collision input.
pub fn liggghts_collision_input(template: &str) -> anyhow::Result<String> {
    use collision::*;
    let r = RADIUS * 100.0;
    fill(
        template,
        &[
            ("SKIN", format!("{r:e}")),
            ("KN", format!("{:e}", KN * 1e3)),            // N/m -> dyn/cm
            ("GAMMAN", format!("{:e}", damping() * 1e3)), // N s/m -> dyn s/cm
            ("DT", format!("{DT:e}")),
            ("X2", format!("{:e}", 2.0 * r)),
            ("DIAMETER", format!("{:e}", 2.0 * r)),
            ("DENSITY", format!("{:e}", DENSITY * 1e-3)), // kg/m^3 -> g/cm^3
            ("V0", format!("{:e}", V0 * 100.0)),          // m/s -> cm/s
            ("STEPS", format!("{STEPS}")),
        ],
    )
}

/// Filled LIGGGHTS pull input.
pub fn liggghts_pull_input(template: &str) -> anyhow::Result<String> {
    use pull::*;
    let d = 2.0 * RADIUS * 100.0; // cm
    fill(
        template,
        &[
            ("SKIN", format!("{d:e}")),
            ("KN", format!("{:e}", KN * 1e3)), // N/m -> dyn/cm
            ("SURFACE_TENSION", format!("{:e}", SURFACE_TENSION * 1000.0)),
            ("LIQUID_CONTENT", format!("{WASHINO_CONTENT:e}")),
            ("DT", format!("{DT:e}")),
            ("X0", format!("{:e}", d * (1.0 - OVERLAP0))),
            ("DIAMETER", format!("{d:e}")),
            ("DENSITY", format!("{:e}", DENSITY * 1e-3)), // kg/m^3 -> g/cm^3
            ("SPEED", format!("{:e}", SPEED * 100.0)),    // m/s -> cm/s
            ("EVERY", format!("{EVERY}")),
            ("STEPS", format!("{STEPS}")),
        ],
    )
}

/// Filled LIGGGHTS REV input for one seed's packing (`data`: the read_data file name).
pub fn liggghts_rev_input(
    template: &str,
    pk: &caking_packing::Packing,
    data: &str,
) -> anyhow::Result<String> {
    use rev::*;
    let d = pk.domain();
    let cm = 100.0;
    fill(
        template,
        &[
            ("INFLATE", format!("{INFLATE}")),
            ("LIQUID", format!("{:e}", washino_content())),
            ("LAYER", format!("{LAYER} R")),
            ("SPEED", format!("{:e}", SPEED * cm)),
            ("RELAX", format!("{RELAX}")),
            ("PULL", format!("{PULL}")),
            ("EVERY", format!("{EVERY}")),
            ("DATA", data.to_string()),
            ("DIAMETER", format!("{:e}", 2.0 * radius() * cm)),
            ("DENSITY", format!("{:e}", DENSITY * 1e-3)),
            ("SKIN", format!("{:e}", 0.2 * radius() * cm)),
            ("KN", format!("{:e}", KN * 1e3)),
            ("GAMMAN", format!("{:e}", damping() * 1e3)),
            ("GAMMA", format!("{:e}", SURFACE_TENSION * 1e3)),
            ("MAXSEP", format!("{}", 1.0 + WINDOW / 2.0)),
            ("DT", format!("{DT:e}")),
            ("ZBOT", format!("{:e}", (d.min[2] + LAYER * radius()) * cm)),
            ("ZTOP", format!("{:e}", (d.max[2] - LAYER * radius()) * cm)),
        ],
    )
}
