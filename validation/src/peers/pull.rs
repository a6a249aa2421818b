//! A bridged pair pulled apart through rupture in all three engines: LIGGGHTS 3.8.0
//! (`washino/capillary/viscous`), YADE 2023.02a (ViscElCap `Willett_numeric`) and caking's
//! engine with the same law, the same formation rule, the same contact spring and the same
//! kinematic pull (`reference-data/liggghts/pull_washino`, `reference-data/yade/pull_willett`).
//!
//! One sphere is held still, the other driven away at a constant speed from an overlap of
//! 1e-3 of 2R: in every engine both spheres are kinematic (LIGGGHTS `fix move linear`,
//! YADE blocked degrees of freedom with a set velocity, caking kinematic groups), and the
//! viscous bridge force is off, so the pull has no dynamics at all: the speed only sets
//! which gaps are sampled. What the case tests beyond the pair-level curves is the engine
//! around the law: bridge formation on contact, the gap from the moving positions, the
//! stored rupture gap and the step at which the bridge breaks, the force gathered onto
//! the particle, and (LIGGGHTS) the sum of contact spring and capillary force while the
//! spheres overlap.

use std::path::Path;

use anyhow::{anyhow, ensure, Context, Result};
use caking_capillary::closed_form::{Washino, WillettNumeric};
use caking_capillary::BridgeLaw;
use caking_engine::contact::{Composed, Off};
use caking_engine::{
    CapillaryParams, CapillaryStage, Domain, Formation, LinearSpringDashpot, Particles, Settings, Simulation,
    Sphere, Vec3, VolumeRule,
};

use super::{num, rows, text};
use crate::plot::{self, Curve, PlotSpec};
use crate::table::Table;

/// Density of the pull case [kg/m^3] (`xtask/src/reference/cases.rs`, `pull::DENSITY`).
pub const PULL_DENSITY: f64 = 1500.0;
/// Initial overlap over 2R (same source).
pub const PULL_OVERLAP0: f64 = 1e-3;

/// Relative force tolerance of caking's engine against either peer at the same step.
/// There are no dynamics (kinematic pull, no viscous force), so the engines evaluate the
/// same law at the same gap: what differs is the gap's rounding. LIGGGHTS moves the sphere
/// as x0 + v t in cgs, YADE and caking accumulate x += v dt; after at most 4200 steps the
/// positions differ by ~1e-18 m, i.e. ~1e-8 relative at the smallest sampled gap
/// (4.3e-10 m), and the force's sensitivity |d ln F / d ln s| is below 1 there. 1e-6 (the
/// issue's LIGGGHTS figure) is 100 times that; a wrong formation, volume, rupture or
/// gathering rule fails it by orders of magnitude.
pub const PULL_REL_TOL: f64 = 1e-6;

/// Absolute gap tolerance [m] between caking's and the peer's gap at the same step (the
/// rounding budget above, with margin): checks that the steps are the same positions.
pub const PULL_GAP_TOL: f64 = 1e-15;

/// Relative tolerance of LIGGGHTS's overlapping rows against its contact rule written
/// independently here (spring + Rabinovich A11): cgs arithmetic and the conversion, a few
/// ulps times the cancellation of spring against capillary (~10x at these overlaps).
pub const PULL_CONTACT_RULE_TOL: f64 = 1e-12;

/// One sampled step.
#[derive(Debug, Clone, Copy)]
pub struct PullRow {
    /// Step index (positions after this many steps).
    pub step: usize,
    /// Gap s [m] (negative: overlap).
    pub gap: f64,
    /// Attraction on the pulled sphere [N] (contact repulsion included while overlapping).
    pub force: f64,
    /// Whether the engine has a bridge (or, LIGGGHTS, the spheres touch).
    pub bridge: bool,
}

/// A peer's pull: its header parameters and rows.
#[derive(Debug, Clone)]
pub struct PeerPull {
    /// Data file under `reference-data/`.
    pub path: String,
    /// Radius [m].
    pub radius: f64,
    /// Bridge volume the peer used [m^3].
    pub volume: f64,
    /// Surface tension [N/m].
    pub surface_tension: f64,
    /// Contact stiffness [N/m].
    pub stiffness: f64,
    /// Pull speed [m/s].
    pub speed: f64,
    /// Time step [s].
    pub dt: f64,
    /// Rows.
    pub rows: Vec<PullRow>,
}

/// Reads a committed pull CSV.
pub fn peer_pull(root: &Path, rel: &str) -> Result<PeerPull> {
    let p = super::collision_params(root, rel)?;
    let get = |k: &str| {
        p.get(k)
            .copied()
            .ok_or_else(|| anyhow!("{rel}: no {k} in the header"))
    };
    let data = rows(root, rel)?
        .iter()
        .map(|r| {
            Ok(PullRow {
                step: text(r, "step")?.parse().context("step")?,
                gap: num(r, "gap")?,
                force: num(r, "force")?,
                bridge: text(r, "bridge")? == "1",
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(PeerPull {
        path: rel.to_string(),
        radius: get("radius")?,
        volume: get("bridge_volume")?,
        surface_tension: get("surface_tension")?,
        stiffness: get("kn_pair")?,
        speed: get("speed")?,
        dt: get("dt")?,
        rows: data,
    })
}

/// Runs the pull in caking's engine with `law`, the peer's volume, radius, stiffness,
/// speed and dt, bridges formed on contact, for as many steps as the peer's last row;
/// returns every step and the bridge's stored rupture gap [m].
pub fn caking_pull<L: BridgeLaw>(law: L, peer: &PeerPull) -> Result<(Vec<PullRow>, f64)> {
    let r = peer.radius;
    let steps = peer
        .rows
        .last()
        .ok_or_else(|| anyhow!("{}: no rows", peer.path))?
        .step;
    let a = Sphere::at_rest(Vec3::ZERO, r, PULL_DENSITY);
    let b = Sphere::at_rest(
        Vec3::new(2.0 * r * (1.0 - PULL_OVERLAP0), 0.0, 0.0),
        r,
        PULL_DENSITY,
    );
    let mut particles = Particles::new(&[a, b])?;
    let still = particles.add_group(Vec3::ZERO);
    let pulled = particles.add_group(Vec3::new(peer.speed, 0.0, 0.0));
    particles.set_kinematic(0, still)?;
    particles.set_kinematic(1, pulled)?;
    let domain = Domain::new(
        Vec3::new(-4.0 * r, -4.0 * r, -4.0 * r),
        Vec3::new(8.0 * r, 4.0 * r, 4.0 * r),
        [false; 3],
    )?;
    let wetting = CapillaryStage::new(
        law,
        CapillaryParams {
            surface_tension: peer.surface_tension,
            contact_angle: 0.0,
            formation: Formation::OnContact,
            volume: VolumeRule::PerBridge(peer.volume),
            viscous_damping: 0.0,
        },
    )?;
    let contact = Composed {
        normal: LinearSpringDashpot::new(peer.stiffness, 0.0)?,
        tangential: Off,
    };
    let settings = Settings {
        dt: peer.dt,
        // Past the rupture gap (~0.16 R), so the pair stays in the search throughout.
        skin: Some(0.5 * r),
        gravity: None,
        damping: None,
        walls: Vec::new(),
        threads: 1,
        energy: false,
    };
    let mut sim = Simulation::new(particles, domain, contact, wetting, settings).context("pull scene")?;
    use caking_engine::Wetting as _;
    let rupture_gap = sim
        .wetting()
        .bridges()
        .first()
        .map(|b| b.rupture_gap)
        .ok_or_else(|| anyhow!("caking formed no bridge on contact"))?;
    let sample = |sim: &Simulation<_, CapillaryStage<L>>, step: usize| {
        let p = &sim.particles;
        PullRow {
            step,
            gap: (p.position[1] - p.position[0]).norm() - 2.0 * r,
            force: -p.force[1].x,
            bridge: !sim.wetting().bridges().is_empty(),
        }
    };
    let mut out = vec![sample(&sim, 0)];
    for n in 1..=steps {
        sim.advance()?;
        out.push(sample(&sim, n));
    }
    Ok((out, rupture_gap))
}

/// caking's pull against one peer's.
#[derive(Debug, Clone)]
pub struct PullComparison {
    /// Peer data set.
    pub case: String,
    /// Law name.
    pub law: String,
    /// Rows at a positive gap compared (bridged or broken).
    pub rows: usize,
    /// Overlapping rows examined (LIGGGHTS only).
    pub contact_rows: usize,
    /// Largest relative difference of LIGGGHTS's overlapping rows from its own contact
    /// rule: spring K s plus Rabinovich et al. 2005 eq. A11,
    /// 2 pi R_eff gamma cos(theta) (1 - s sqrt(pi R_eff / (2 V))), R_eff = R/2, s < 0
    /// (LIGGGHTS 3.8.0 `cohesion_model_washino_capillary_viscous.h`, `surfacesIntersect`).
    pub contact_rule_error: f64,
    /// Largest relative difference of caking's overlapping rows from LIGGGHTS's: caking
    /// keeps the law's value at s = 0 while overlapping (the non-contact Rabinovich form,
    /// whose s -> 0 limit exceeds A11's 2 pi R_eff gamma: LIGGGHTS's force jumps at
    /// contact, caking's does not). A documented rule difference, not a tolerance.
    pub contact_caking_difference: f64,
    /// Largest relative force difference (bridged rows, and contact rows where compared).
    pub worst: f64,
    /// Where.
    pub worst_at: String,
    /// Largest |gap difference| at the same step [m].
    pub gap_mismatch: f64,
    /// The peer's rupture bracket: last sampled bridged gap, first broken one [m].
    pub peer_rupture: (f64, f64),
    /// caking's rupture: last bridged gap, first broken one, every step [m].
    pub caking_rupture: (f64, f64),
    /// caking's stored rupture gap [m].
    pub caking_rupture_gap: f64,
    /// Disagreements.
    pub failures: Vec<String>,
    /// Series for the plot: (gap, peer force, caking force) at the peer's rows.
    pub series: Vec<(f64, f64, f64)>,
}

impl PullComparison {
    /// Whether everything agreed within the tolerances.
    pub fn passes(&self) -> bool {
        self.failures.is_empty()
            && self.rows >= 100
            && self.worst <= PULL_REL_TOL
            && self.gap_mismatch <= PULL_GAP_TOL
    }
}

fn rupture_of(rows: &[PullRow]) -> (f64, f64) {
    let first_dead = rows.iter().position(|r| r.gap > 0.0 && !r.bridge);
    match first_dead {
        Some(k) if k > 0 => (rows[k - 1].gap, rows[k].gap),
        _ => (f64::NAN, f64::NAN),
    }
}

/// Compares caking's pull with `law` against the peer data `rel` at every positive gap;
/// `compare_contact` also examines the overlapping rows (LIGGGHTS washino: its own contact
/// rule checked, caking's difference from it recorded; YADE applies only the contact
/// spring while overlapping, caking the law's s = 0 value on top, so there the rows are
/// skipped).
pub fn compare<L: BridgeLaw>(
    root: &Path,
    rel: &str,
    law: L,
    compare_contact: bool,
) -> Result<PullComparison> {
    let name = law.name().to_string();
    let peer = peer_pull(root, rel)?;
    let (ours, rupture_gap) = caking_pull(law, &peer)?;
    let mut c = PullComparison {
        case: rel.to_string(),
        law: name,
        rows: 0,
        contact_rows: 0,
        contact_rule_error: 0.0,
        contact_caking_difference: 0.0,
        worst: 0.0,
        worst_at: String::new(),
        gap_mismatch: 0.0,
        peer_rupture: rupture_of(&peer.rows),
        caking_rupture: rupture_of(&ours),
        caking_rupture_gap: rupture_gap,
        failures: Vec::new(),
        series: Vec::new(),
    };
    for p in &peer.rows {
        let o = ours
            .get(p.step)
            .ok_or_else(|| anyhow!("{rel}: step {} past caking's run", p.step))?;
        ensure!(o.step == p.step, "step bookkeeping");
        let dg = (o.gap - p.gap).abs();
        c.gap_mismatch = if dg.is_nan() {
            f64::NAN
        } else {
            c.gap_mismatch.max(dg)
        };
        let at = format!("step {} gap {:.4e} m", p.step, p.gap);
        if p.gap <= 0.0 {
            if compare_contact {
                c.contact_rows += 1;
                let r_eff = 0.5 * peer.radius;
                let a11 = 2.0
                    * std::f64::consts::PI
                    * r_eff
                    * peer.surface_tension
                    * (1.0 - p.gap * (std::f64::consts::PI * r_eff / (2.0 * peer.volume)).sqrt());
                let rule = a11 + peer.stiffness * p.gap;
                let e = (rule - p.force).abs() / a11;
                c.contact_rule_error = if e.is_nan() {
                    f64::NAN
                } else {
                    c.contact_rule_error.max(e)
                };
                let d = (o.force - p.force).abs() / p.force.abs();
                c.contact_caking_difference = c.contact_caking_difference.max(d);
            }
            continue;
        } else {
            c.rows += 1;
            c.series.push((p.gap, p.force, o.force));
        }
        match (p.bridge, o.bridge || o.gap <= 0.0) {
            (true, true) => {
                let rel_err = (o.force - p.force).abs() / p.force.abs();
                if rel_err > c.worst || rel_err.is_nan() {
                    c.worst = rel_err;
                    c.worst_at = at;
                }
            }
            (false, false) => {
                if o.force != 0.0 {
                    c.failures
                        .push(format!("{at}: caking force {:e} N without a bridge", o.force));
                }
            }
            (pb, ob) => c
                .failures
                .push(format!("{at}: peer bridge {pb}, caking bridge {ob}")),
        }
    }
    Ok(c)
}

/// Both pulls: LIGGGHTS washino against caking's `Washino`, YADE Willett numeric against
/// caking's `WillettNumeric`.
pub fn pulls(root: &Path) -> Result<Vec<PullComparison>> {
    Ok(vec![
        compare(root, "liggghts/pull_washino/pull.csv", Washino, true)?,
        compare(root, "yade/pull_willett/pull.csv", WillettNumeric, false)?,
    ])
}

/// Force against gap of both pulls, peers solid, caking dashed, as CSV and SVG in
/// `out/peers/`.
pub fn plot_pulls(out: &Path, pulls: &[PullComparison]) -> Result<()> {
    let mut table = Table::new(&["case_index", "gap", "force_peer", "force_caking"]);
    let mut curves = Vec::new();
    for (i, c) in pulls.iter().enumerate() {
        let r = 2.285e-6;
        for &(g, fp, fc) in &c.series {
            table.push(vec![i as f64, g, fp, fc]);
        }
        let peer = if c.case.starts_with("liggghts") {
            "LIGGGHTS"
        } else {
            "YADE"
        };
        curves.push(Curve {
            label: format!("{} {} (peer)", peer, c.law),
            points: c.series.iter().map(|&(g, fp, _)| (g / r, fp * 1e6)).collect(),
            dashed: false,
            colour: i,
        });
        curves.push(Curve {
            label: format!("caking {}", c.law),
            points: c.series.iter().map(|&(g, _, fc)| (g / r, fc * 1e6)).collect(),
            dashed: true,
            colour: i,
        });
    }
    table.write_csv(&out.join("peers/pull.csv"))?;
    plot::line_plot(
        &out.join("peers/pull.svg"),
        &PlotSpec {
            title: "Bridged pair pulled apart: force against gap through rupture",
            x_label: "gap s / R",
            y_label: "capillary force [uN]",
            x_log: false,
            y_log: false,
        },
        &curves,
    )
}
