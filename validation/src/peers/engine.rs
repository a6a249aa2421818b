//! caking's own engine on the peers' engine-level cases: the two-sphere collision of
//! `yade/collision_viscel` and `liggghts/collision_hooke`, run through the public
//! [`Simulation`] API with the parameters the peers recorded, and compared with both peers
//! and with the analytic damped oscillator.
//!
//! The engine integrates with velocity Verlet and its dashpot sees the half-step velocity
//! v(t + dt/2) (`caking-engine/src/sim.rs`), exactly as LIGGGHTS 3.8.0's `nve/sphere` with
//! `hooke/stiffness` does; so at the same dt the two trajectories differ only by rounding
//! (LIGGGHTS runs in cgs and its output is converted). YADE integrates with leapfrog; see
//! [`collision_against_peers`] for what that changes.

use std::path::Path;

use anyhow::{anyhow, Context, Result};
use caking_engine::contact::{Composed, NormalModel, Off};
use caking_engine::{Domain, LinearSpringDashpot, Particles, Settings, Simulation, Sphere, Vec3};

use super::{collision_params, num, rows};

/// Radius of the collision case [m] (the seed's REV radius; `xtask/src/reference/cases.rs`).
pub const COLLISION_RADIUS: f64 = 2.285e-6;
/// Density of the collision case [kg/m^3] (same source).
pub const COLLISION_DENSITY: f64 = 1500.0;

/// Largest |overlap_caking - overlap_LIGGGHTS| / (v / w_d) allowed over the whole
/// collision (the promise: "within 1e-6 of the peers"). Same integrator, same dt, same
/// velocity seen by the dashpot: only rounding differs. LIGGGHTS's positions are cgs
/// doubles ~4.6e-4 cm whose difference gives an overlap of ~1e-9 cm, so the dumped overlap
/// carries ~1e-16 x 4.6e-4 / 1e-9 ~ 5e-11 relative error, far below 1e-6.
pub const ENGINE_LIGGGHTS_TOL: f64 = 1e-6;

/// Largest |overlap_caking - overlap_YADE| / (v / w_d) allowed. YADE's leapfrog (force at
/// x(t) from v(t - dt/2), then v(t + dt/2), then x(t + dt)) is algebraically the same scheme
/// as caking's velocity Verlet with a half-step dashpot: a leapfrog written in Python
/// reproduces YADE's committed trajectory bitwise. What differs is the contact rule at
/// exactly zero overlap: YADE counts `penetrationDepth >= 0` as contact, caking and
/// LIGGGHTS `overlap > 0`, so at t = 0 (the spheres just touch) YADE alone applies the
/// dashpot force C 2 v0 for one step. That extra impulse changes the relative velocity
/// by 2 C dt / m = 2.2e-3 of itself, and the trajectory by the same order in v / w_d;
/// 5e-3 covers it with the O((w dt)^2) remainder. [`collision_against_peers`] also checks
/// that the restitution differs by this predicted amount.
pub const ENGINE_YADE_TOL: f64 = 5e-3;

/// A linear spring-dashpot whose total normal force is clipped at zero (no viscous
/// attraction at the end of a contact): LIGGGHTS's `limitForce on` and YADE's ViscElMat,
/// built on the engine's own [`LinearSpringDashpot`] (the engine's model lets the dashpot
/// pull, as the seed's eq. 5 does).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClippedLinear(pub LinearSpringDashpot);

impl NormalModel for ClippedLinear {
    fn name(&self) -> &'static str {
        "linear-clipped"
    }
    fn force(&self, overlap: f64, normal_speed: f64, reduced_mass: f64, reduced_radius: f64) -> (f64, f64) {
        let (f, k) = self.0.force(overlap, normal_speed, reduced_mass, reduced_radius);
        (f.max(0.0), k)
    }
    fn energy(&self, overlap: f64, reduced_radius: f64) -> f64 {
        self.0.energy(overlap, reduced_radius)
    }
    fn contact_time(&self, reduced_mass: f64, reduced_radius: f64) -> f64 {
        self.0.contact_time(reduced_mass, reduced_radius)
    }
}

/// One trajectory: rows of (time [s], overlap [m], v1 [m/s], v2 [m/s]).
pub type Trajectory = Vec<[f64; 4]>;

/// The pair's mass, K and C as the peers recorded them (LIGGGHTS's header line).
#[derive(Debug, Clone, Copy)]
pub struct CollisionSetup {
    /// Mass of one sphere [kg].
    pub mass: f64,
    /// Pair stiffness K [N/m].
    pub stiffness: f64,
    /// Pair damping C [N s/m].
    pub damping: f64,
    /// Approach speed of each sphere [m/s].
    pub v0: f64,
    /// Time step [s].
    pub dt: f64,
    /// Steps.
    pub steps: usize,
}

/// The setup read from `liggghts/collision_hooke/collision.csv`.
pub fn collision_setup(root: &Path) -> Result<CollisionSetup> {
    const L: &str = "liggghts/collision_hooke/collision.csv";
    let p = collision_params(root, L)?;
    let data = rows(root, L)?;
    let first = data.first().ok_or_else(|| anyhow!("{L}: no rows"))?;
    let t1 = num(data.get(1).ok_or_else(|| anyhow!("{L}: one row"))?, "time")?;
    Ok(CollisionSetup {
        mass: p["mass"],
        stiffness: p["kn_pair"],
        damping: p["cn_pair"],
        v0: num(first, "v1")?,
        dt: t1,
        steps: data.len() - 1,
    })
}

/// Runs the head-on collision in caking's engine: two free equal spheres touching at t = 0
/// (gap exactly 0) and approaching at +-v0 along x, frictionless, no gravity, one thread.
/// `clip` selects [`ClippedLinear`] (the peers' law) or the engine's [`LinearSpringDashpot`].
pub fn caking_collision(setup: &CollisionSetup, clip: bool) -> Result<Trajectory> {
    let r = COLLISION_RADIUS;
    let mass = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * COLLISION_DENSITY;
    let rel = (mass - setup.mass).abs() / setup.mass;
    anyhow::ensure!(
        rel < 1e-14,
        "caking's sphere mass {mass:e} kg differs from the peers' {:e} kg",
        setup.mass
    );
    let m_eff = 0.5 * mass;
    let zeta = setup.damping / (2.0 * (setup.stiffness * m_eff).sqrt());
    let linear = LinearSpringDashpot::new(setup.stiffness, zeta)?;
    let mut a = Sphere::at_rest(Vec3::new(0.0, 0.0, 0.0), r, COLLISION_DENSITY);
    a.velocity = Vec3::new(setup.v0, 0.0, 0.0);
    let mut b = Sphere::at_rest(Vec3::new(2.0 * r, 0.0, 0.0), r, COLLISION_DENSITY);
    b.velocity = Vec3::new(-setup.v0, 0.0, 0.0);
    let particles = Particles::new(&[a, b])?;
    let domain = Domain::new(
        Vec3::new(-10.0 * r, -10.0 * r, -10.0 * r),
        Vec3::new(12.0 * r, 10.0 * r, 10.0 * r),
        [false; 3],
    )?;
    let settings = Settings {
        dt: setup.dt,
        skin: None,
        gravity: None,
        damping: None,
        walls: Vec::new(),
        threads: 1,
        energy: false,
    };
    let record = |p: &Particles, t: f64| {
        [
            t,
            2.0 * r - (p.position[1].x - p.position[0].x),
            p.velocity[0].x,
            p.velocity[1].x,
        ]
    };
    macro_rules! go {
        ($normal:expr) => {{
            let law = Composed {
                normal: $normal,
                tangential: Off,
            };
            let mut sim = Simulation::new(particles, domain, law, caking_engine::NoCapillary, settings)
                .context("collision scene")?;
            let mut out = vec![record(&sim.particles, 0.0)];
            for n in 1..=setup.steps {
                sim.advance()?;
                out.push(record(&sim.particles, n as f64 * setup.dt));
            }
            out
        }};
    }
    Ok(if clip {
        go!(ClippedLinear(linear))
    } else {
        go!(linear)
    })
}

/// caking's collision against one peer's trajectory.
#[derive(Debug, Clone)]
pub struct EngineComparison {
    /// What was compared.
    pub case: String,
    /// Rows compared.
    pub rows: usize,
    /// Largest |overlap difference| / (v / w_d).
    pub overlap_error: f64,
    /// caking's restitution.
    pub restitution: f64,
    /// The reference restitution (peer or analytic).
    pub restitution_reference: f64,
    /// Tolerance on the overlap error (fraction of v / w_d).
    pub tolerance: f64,
    /// Tolerance on the relative restitution error.
    pub restitution_tolerance: f64,
    /// First-order prediction of the relative restitution difference, where one exists
    /// (YADE: 2 C dt / m; 0 for LIGGGHTS).
    pub expected_restitution_difference: Option<f64>,
}

impl EngineComparison {
    /// |e - e_ref| / e_ref.
    pub fn restitution_error(&self) -> f64 {
        (self.restitution - self.restitution_reference).abs() / self.restitution_reference
    }

    /// Both errors within the tolerance (NaN fails).
    pub fn passes(&self) -> bool {
        self.overlap_error <= self.tolerance
            && self.restitution_error() <= self.restitution_tolerance
            && self.rows > 0
    }
}

fn restitution(t: &Trajectory) -> f64 {
    let (first, last) = (t[0], t[t.len() - 1]);
    (last[3] - last[2]) / (first[2] - first[3])
}

/// caking (clipped law) against LIGGGHTS and YADE over the whole collision, and caking's
/// own unclipped law against the analytic unclipped oscillator (whose restitution is the
/// e = 0.5 that set C). Expected: LIGGGHTS to rounding (same integrator, same contact
/// rule); YADE by YADE's one extra dashpot step at zero overlap (see [`ENGINE_YADE_TOL`]):
/// `expected_restitution_difference` is its first-order prediction 2 C dt / m.
pub fn collision_against_peers(root: &Path) -> Result<(CollisionSetup, Vec<EngineComparison>)> {
    let setup = collision_setup(root)?;
    let ours = caking_collision(&setup, true)?;
    let m_eff = 0.5 * setup.mass;
    let w0 = (setup.stiffness / m_eff).sqrt();
    let zeta = setup.damping / (2.0 * (setup.stiffness * m_eff).sqrt());
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let scale = 2.0 * setup.v0 / wd;
    let mut out = Vec::new();
    let yade_extra = 2.0 * setup.damping * setup.dt / setup.mass;
    for (path, tol, expected) in [
        ("liggghts/collision_hooke/collision.csv", ENGINE_LIGGGHTS_TOL, 0.0),
        ("yade/collision_viscel/collision.csv", ENGINE_YADE_TOL, yade_extra),
    ] {
        let peer: Trajectory = rows(root, path)?
            .iter()
            .map(|r| Ok([num(r, "time")?, num(r, "overlap")?, num(r, "v1")?, num(r, "v2")?]))
            .collect::<Result<_>>()?;
        anyhow::ensure!(
            peer.len() == ours.len(),
            "{path}: {} rows, caking {}",
            peer.len(),
            ours.len()
        );
        let mut worst = 0.0f64;
        for (a, b) in ours.iter().zip(&peer) {
            let e = (a[1] - b[1]).abs() / scale;
            worst = if e.is_nan() { f64::NAN } else { worst.max(e) };
        }
        out.push(EngineComparison {
            case: format!("caking (clipped) vs {path}"),
            rows: peer.len(),
            overlap_error: worst,
            restitution: restitution(&ours),
            restitution_reference: restitution(&peer),
            tolerance: tol,
            restitution_tolerance: tol,
            expected_restitution_difference: Some(expected),
        });
    }
    // Unclipped: the analytic solution holds until the overlap returns to zero, at
    // t = pi / w_d, with exit speed e v, e = exp(-zeta w0 pi / w_d).
    let free = caking_collision(&setup, false)?;
    let t_end = std::f64::consts::PI / wd;
    let mut worst = 0.0f64;
    let mut n = 0;
    for r in &free {
        if r[0] > t_end {
            break;
        }
        let x = scale * (-zeta * w0 * r[0]).exp() * (wd * r[0]).sin();
        let e = (r[1] - x).abs() / scale;
        worst = if e.is_nan() { f64::NAN } else { worst.max(e) };
        n += 1;
    }
    out.push(EngineComparison {
        case: "caking (engine's unclipped law) vs the analytic oscillator".into(),
        rows: n,
        overlap_error: worst,
        restitution: restitution(&free),
        restitution_reference: (-zeta * w0 * std::f64::consts::PI / wd).exp(),
        tolerance: super::COLLISION_OVERLAP_TOL,
        restitution_tolerance: super::COLLISION_RESTITUTION_TOL,
        expected_restitution_difference: None,
    });
    Ok((setup, out))
}
