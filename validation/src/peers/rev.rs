//! The REV tensile test in all three engines (`reference-data/liggghts/rev_tensile`,
//! `reference-data/yade/rev_tensile`): one caking-packing packing per seed, exported to the
//! peers with caking-packing's own exporters, matched laws and formation rules, the same
//! tensile protocol; peak stress and curve compared against the seed-to-seed scatter.
//!
//! Scene (`xtask/src/reference/cases.rs`, `rev`): 600 equal spheres (R = 2.285 um), porosity
//! 0.38, periodic in x and y, open in z; radii inflated by 1.0015 in every engine (the
//! relaxed packing has no touching pair and YADE forms bridges only on contact); a
//! frictionless linear spring-dashpot K = 100 N/m, zeta = 0.3; the particles whose centre
//! lies within 2.5 R of the box bottom (top) held still (driven); 1000 steps with both
//! layers still, then the top layer pulled at 0.1 m/s for 3000 steps, dt = 3e-9 s. The
//! stress is the layers' reaction over the box cross-section, tension positive.
//!
//! Pairings: LIGGGHTS `washino` (bridges on every pair within 0.3 R; V^(1/3) = 0.3 R so the
//! window and rupture coincide) against caking's `Washino` formed by condensation within
//! 0.3 R; YADE `Willett_numeric` formed on contact against caking's `WillettNumeric` formed
//! on contact, with the same volume. Rules caking matches through [`PeerContactRule`]: what
//! the bridge force is while the spheres overlap (LIGGGHTS: Rabinovich eq. A11, whose
//! value at zero overlap is 2 pi R_eff gamma cos(theta); YADE: none). Rule caking cannot
//! match: LIGGGHTS's washino is stateless, so pairs that come within 0.3 R during the test
//! get new bridges there, not in caking's condensation rule; YADE, like caking's on-contact
//! rule, forms new bridges on new contacts.

use std::path::Path;

use anyhow::{anyhow, ensure, Context, Result};
use caking_capillary::closed_form::{Washino, WillettNumeric};
use caking_capillary::{
    BridgeForce, BridgeInput, BridgeLaw, BridgeOutcome, BridgeSpec, CapillaryError, NoBridgeReason, Prepared,
};
use caking_engine::contact::{Composed, Off};
use caking_engine::{
    CapillaryParams, CapillaryStage, Domain, Formation, LinearSpringDashpot, Particles, Settings, Simulation,
    Sphere, Vec3, VolumeRule,
};
use caking_packing::{pack, PackRequest, Packing, SizeDistribution};

use caking_engine::Wetting as _;

use super::{num, rows, text};
use crate::plot::{self, Curve, PlotSpec};
use crate::table::Table;

// The scene's numbers, as `xtask/src/reference/cases.rs` (`rev`) gives them to the peers;
// [`check_packing`] proves the packings agree with the committed peer inputs.
/// Packing seeds.
pub const SEEDS: [u64; 3] = [1, 2, 3];
const COUNT: usize = 600;
const POROSITY: f64 = 0.38;
const RADIUS: f64 = 2.285e-6;
const INFLATE: f64 = 1.0015;
const DENSITY: f64 = 1500.0;
const KN: f64 = 100.0;
const DAMPING_RATIO: f64 = 0.3;
const WINDOW: f64 = 0.3;
const DT: f64 = 3e-9;
const RELAX: usize = 1000;
const PULL: usize = 3000;
const SPEED: f64 = 0.1;
const EVERY: usize = 50;
const LAYER: f64 = 2.5;
const SURFACE_TENSION: f64 = 0.07197;
/// Samples in the moving average that smooths a curve before its peak is taken (250 steps,
/// ~40 contact times: the inertial noise of a 0.1 m/s pull on a 600-sphere sample).
pub const SMOOTHING: usize = 5;

/// What a bridge law gives while the spheres overlap (the engine evaluates its laws at
/// gap 0 then), to match a peer's rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AtContact {
    /// Rabinovich et al. 2005 eq. A11 at zero overlap, 2 pi R_eff gamma cos(theta) with
    /// R_eff = R1 R2 / (R1 + R2): LIGGGHTS 3.8.0 washino's `surfacesIntersect` (its growth
    /// with the overlap, a factor 1 + delta sqrt(pi R_eff / 2V), is below 2 % at the
    /// overlaps of this scene and is not reproduced).
    RabinovichA11,
    /// No capillary force while overlapping, the bridge kept (YADE's ViscElCap law).
    Off,
}

/// A bridge law whose force while the spheres overlap follows a peer's rule; at positive
/// gaps it is the law itself.
#[derive(Debug, Clone, Copy)]
pub struct PeerContactRule<L> {
    /// The law.
    pub law: L,
    /// The rule at gap 0.
    pub at_contact: AtContact,
}

impl<L: BridgeLaw> PeerContactRule<L> {
    fn contact(&self, input: &BridgeInput) -> BridgeOutcome {
        match self.at_contact {
            AtContact::RabinovichA11 => {
                let r_eff = input.radius1 * input.radius2 / (input.radius1 + input.radius2);
                BridgeOutcome::Bridge(BridgeForce {
                    force: 2.0
                        * std::f64::consts::PI
                        * r_eff
                        * input.surface_tension
                        * input.contact_angle.cos(),
                    filling_angle: None,
                    suction: None,
                })
            }
            AtContact::Off => BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain),
        }
    }
}

impl<L: BridgeLaw> BridgeLaw for PeerContactRule<L> {
    fn name(&self) -> &'static str {
        self.law.name()
    }
    fn rupture_gap(&self, input: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
        self.law.rupture_gap(input)
    }
    fn evaluate(&self, input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
        if input.gap <= 0.0 {
            input.validate()?;
            return Ok(self.contact(input));
        }
        self.law.evaluate(input)
    }
    /// The law's prepared form with the peer's value at contact (gap 0, where the engine
    /// evaluates overlapping spheres).
    fn prepare(&self, spec: &BridgeSpec) -> Result<Prepared, CapillaryError> {
        let contact = self.contact(&spec.at(0.0)).force();
        Ok(self.law.prepare(spec)?.with_contact_force(contact))
    }
}

/// The packing of `seed`, as the xtask generated it for the peers.
pub fn packing(seed: u64) -> Result<Packing> {
    let request = PackRequest {
        count: COUNT,
        porosity: POROSITY,
        sizes: SizeDistribution::Mono { radius: RADIUS },
        periodic: [true, true, false],
        seed,
    };
    Ok(pack(&request, &mut |_| {})
        .map_err(|e| anyhow!("packing seed {seed}: {e}"))?
        .0)
}

/// Checks that `packing` is the one the peers ran: its YADE export equals the committed
/// `yade/rev_tensile/packing_<seed>.txt` byte for byte.
pub fn check_packing(root: &Path, seed: u64, packing: &Packing) -> Result<()> {
    let rel = format!("yade/rev_tensile/packing_{seed}.txt");
    let path = root.join("reference-data").join(&rel);
    let committed = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    ensure!(
        committed == packing.to_yade_string(),
        "{rel}: the regenerated packing of seed {seed} differs from the one the peers ran"
    );
    Ok(())
}

/// One tensile run: (step, displacement [m], stress on the top layer, on the bottom layer
/// [Pa], live bridges or -1 where the peer does not report them), one row per output step,
/// the relaxation rows at displacement 0.
pub type TensileRows = Vec<(usize, f64, f64, f64, i64)>;

/// A smoothed curve: (displacement [m], stress [Pa]).
pub type SmoothCurve = Vec<(f64, f64)>;

fn wet_radius() -> f64 {
    RADIUS * INFLATE
}

/// Bridge volume [m^3]: V^(1/3) = 0.3 R (inflated).
pub fn bridge_volume() -> f64 {
    (WINDOW * wet_radius()).powi(3)
}

/// Runs the tensile protocol in caking's engine on `packing` with `law`, `formation`.
pub fn caking_tensile<L: BridgeLaw>(packing: &Packing, law: L, formation: Formation) -> Result<TensileRows> {
    let r = wet_radius();
    let spheres: Vec<Sphere> = packing
        .centres()
        .iter()
        .map(|c| Sphere::at_rest(Vec3::new(c[0], c[1], c[2]), r, DENSITY))
        .collect();
    let mut particles = Particles::new(&spheres)?;
    let d = packing.domain();
    let domain = Domain::new(
        Vec3::new(d.min[0], d.min[1], d.min[2]),
        Vec3::new(d.max[0], d.max[1], d.max[2]),
        d.periodic(),
    )?;
    let bottom_group = particles.add_group(Vec3::ZERO);
    let top_group = particles.add_group(Vec3::ZERO);
    let (mut top, mut bottom) = (Vec::new(), Vec::new());
    for i in 0..particles.len() {
        let z = particles.position[i].z;
        if z - d.min[2] <= LAYER * r {
            particles.set_kinematic(i, bottom_group)?;
            bottom.push(i);
        } else if d.max[2] - z <= LAYER * r {
            particles.set_kinematic(i, top_group)?;
            top.push(i);
        }
    }
    let wetting = CapillaryStage::new(
        law,
        CapillaryParams {
            surface_tension: SURFACE_TENSION,
            contact_angle: 0.0,
            formation,
            volume: VolumeRule::PerBridge(bridge_volume()),
            viscous_damping: 0.0,
        },
    )?;
    let contact = Composed {
        normal: LinearSpringDashpot::new(KN, DAMPING_RATIO)?,
        tangential: Off,
    };
    let settings = Settings {
        dt: DT,
        skin: Some(0.2 * r),
        gravity: None,
        damping: None,
        walls: Vec::new(),
        threads: 1,
        energy: false,
    };
    let mut sim = Simulation::new(particles, domain, contact, wetting, settings).context("REV scene")?;
    let area = (d.max[0] - d.min[0]) * (d.max[1] - d.min[1]);
    let mut out = Vec::new();
    for n in 1..=RELAX + PULL {
        if n == RELAX + 1 {
            sim.particles.group_velocity[top_group] = Vec3::new(0.0, 0.0, SPEED);
        }
        sim.advance()?;
        if n % EVERY == 0 {
            let f = &sim.particles.force;
            let ft: f64 = top.iter().map(|&i| f[i].z).sum();
            let fb: f64 = bottom.iter().map(|&i| f[i].z).sum();
            let disp = n.saturating_sub(RELAX) as f64 * DT * SPEED;
            out.push((n, disp, -ft / area, fb / area, sim.wetting.bridges().len() as i64));
        }
    }
    Ok(out)
}

/// A peer's curves by seed, from its committed `tensile.csv`.
pub fn peer_tensile(root: &Path, rel: &str) -> Result<Vec<(u64, TensileRows)>> {
    let mut out: Vec<(u64, TensileRows)> = Vec::new();
    for r in rows(root, rel)? {
        let seed: u64 = text(&r, "seed")?.parse().context("seed")?;
        let row = (
            text(&r, "step")?.parse().context("step")?,
            num(&r, "displacement")?,
            num(&r, "stress_top")?,
            num(&r, "stress_bottom")?,
            text(&r, "bridges")?.parse().context("bridges")?,
        );
        match out.last_mut() {
            Some((s, v)) if *s == seed => v.push(row),
            _ => out.push((seed, vec![row])),
        }
    }
    Ok(out)
}

/// The smoothed curve of the pull: mean of the top and bottom stresses (their difference is
/// the sample's inertia), moving average over [`SMOOTHING`] samples, pull rows only.
pub fn smoothed(rows: &TensileRows) -> SmoothCurve {
    let pull: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.0 > RELAX)
        .map(|r| (r.1, 0.5 * (r.2 + r.3)))
        .collect();
    let h = SMOOTHING / 2;
    (0..pull.len())
        .map(|k| {
            let (a, b) = (k.saturating_sub(h), (k + h + 1).min(pull.len()));
            let mean = pull[a..b].iter().map(|p| p.1).sum::<f64>() / (b - a) as f64;
            (pull[k].0, mean)
        })
        .collect()
}

fn peak(curve: &[(f64, f64)]) -> f64 {
    curve.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max)
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let v = x.iter().map(|a| (a - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, v.sqrt())
}

fn rms_diff(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    let n = a.len().min(b.len());
    (a.iter()
        .zip(b)
        .take(n)
        .map(|(x, y)| (x.1 - y.1).powi(2))
        .sum::<f64>()
        / n as f64)
        .sqrt()
}

/// caking against one peer over the seeds.
#[derive(Debug, Clone)]
pub struct RevComparison {
    /// Peer data set.
    pub case: String,
    /// caking's law (with the peer's contact rule).
    pub law: String,
    /// Per seed: (seed, caking peak, peer peak) [Pa].
    pub peaks: Vec<(u64, f64, f64)>,
    /// Mean and sample standard deviation of caking's peaks [Pa].
    pub caking: (f64, f64),
    /// Mean and sample standard deviation of the peer's peaks [Pa].
    pub peer: (f64, f64),
    /// Tolerance on |mean caking - mean peer|: the larger seed-to-seed standard deviation
    /// [Pa] (the engines agree if they differ by less than changing the packing does).
    pub peak_tolerance: f64,
    /// Mean over seeds of the RMS difference of the smoothed curves, caking vs peer [Pa].
    pub curve_difference: f64,
    /// Mean over pairs of seeds of the RMS difference between the peer's own curves [Pa]
    /// (the curve tolerance).
    pub curve_scatter: f64,
    /// Per seed where the peer reports them: (seed, caking's live bridges, the peer's) at the
    /// first output step (50 steps in: the bridges formed on the touching pairs of the
    /// inflated packing, plus the few contacts made since).
    pub first_bridges: Vec<(u64, i64, i64)>,
    /// Smoothed curves for the plot: (seed, caking, peer).
    pub curves: Vec<(u64, SmoothCurve, SmoothCurve)>,
}

impl RevComparison {
    /// |mean difference| of the peaks within the scatter, and the curves' difference within
    /// the peer's own seed-to-seed curve scatter.
    pub fn passes(&self) -> bool {
        (self.caking.0 - self.peer.0).abs() <= self.peak_tolerance
            && self.curve_difference <= self.curve_scatter
            && self.peaks.len() == SEEDS.len()
    }
}

/// Compares caking's engine, with `law` and `formation`, against the peer data `rel`.
pub fn compare<L: BridgeLaw + Clone>(
    root: &Path,
    rel: &str,
    law: L,
    formation: Formation,
) -> Result<RevComparison> {
    let peer = peer_tensile(root, rel)?;
    ensure!(
        peer.len() == SEEDS.len(),
        "{rel}: {} seeds, expected {}",
        peer.len(),
        SEEDS.len()
    );
    let mut c = RevComparison {
        case: rel.to_string(),
        law: law.name().to_string(),
        peaks: Vec::new(),
        caking: (0.0, 0.0),
        peer: (0.0, 0.0),
        peak_tolerance: 0.0,
        curve_difference: 0.0,
        curve_scatter: 0.0,
        first_bridges: Vec::new(),
        curves: Vec::new(),
    };
    for (seed, peer_rows) in &peer {
        let p = packing(*seed)?;
        check_packing(root, *seed, &p)?;
        let ours = caking_tensile(&p, law.clone(), formation)?;
        ensure!(
            ours.len() == peer_rows.len(),
            "{rel} seed {seed}: {} rows, caking {}",
            peer_rows.len(),
            ours.len()
        );
        if peer_rows[0].4 >= 0 {
            c.first_bridges.push((*seed, ours[0].4, peer_rows[0].4));
        }
        let (sc, sp) = (smoothed(&ours), smoothed(peer_rows));
        c.peaks.push((*seed, peak(&sc), peak(&sp)));
        c.curve_difference += rms_diff(&sc, &sp) / SEEDS.len() as f64;
        c.curves.push((*seed, sc, sp));
    }
    let ours: Vec<f64> = c.peaks.iter().map(|p| p.1).collect();
    let theirs: Vec<f64> = c.peaks.iter().map(|p| p.2).collect();
    c.caking = mean_std(&ours);
    c.peer = mean_std(&theirs);
    c.peak_tolerance = c.caking.1.max(c.peer.1);
    let mut pairs = 0.0;
    for a in 0..c.curves.len() {
        for b in a + 1..c.curves.len() {
            c.curve_scatter += rms_diff(&c.curves[a].2, &c.curves[b].2);
            pairs += 1.0;
        }
    }
    c.curve_scatter /= pairs;
    Ok(c)
}

/// Both comparisons: LIGGGHTS washino and YADE Willett numeric.
pub fn revs(root: &Path) -> Result<Vec<RevComparison>> {
    Ok(vec![
        compare(
            root,
            "liggghts/rev_tensile/tensile.csv",
            PeerContactRule {
                law: Washino,
                at_contact: AtContact::RabinovichA11,
            },
            Formation::Condensation { cutoff_ratio: WINDOW },
        )?,
        compare(
            root,
            "yade/rev_tensile/tensile.csv",
            PeerContactRule {
                law: WillettNumeric,
                at_contact: AtContact::Off,
            },
            Formation::OnContact,
        )?,
    ])
}

/// Smoothed tensile curves, peers solid and caking dashed, one colour per seed, as CSV and
/// SVG in `out/peers/` (`rev_<peer>.svg`).
pub fn plot_revs(out: &Path, revs: &[RevComparison]) -> Result<()> {
    for c in revs {
        let peer = if c.case.starts_with("liggghts") {
            "liggghts"
        } else {
            "yade"
        };
        let mut table = Table::new(&["seed", "displacement", "stress_peer", "stress_caking"]);
        let mut curves = Vec::new();
        for (k, (seed, ours, theirs)) in c.curves.iter().enumerate() {
            for (o, t) in ours.iter().zip(theirs) {
                table.push(vec![*seed as f64, o.0, t.1, o.1]);
            }
            let scale = |v: &[(f64, f64)]| v.iter().map(|p| (p.0 / RADIUS, p.1 * 1e-3)).collect();
            curves.push(Curve {
                label: format!("{peer} seed {seed}"),
                points: scale(theirs),
                dashed: false,
                colour: k,
            });
            curves.push(Curve {
                label: format!("caking seed {seed}"),
                points: scale(ours),
                dashed: true,
                colour: k,
            });
        }
        table.write_csv(&out.join(format!("peers/rev_{peer}.csv")))?;
        let title = format!("REV tensile test: {} vs caking {}", peer, c.law);
        plot::line_plot(
            &out.join(format!("peers/rev_{peer}.svg")),
            &PlotSpec {
                title: &title,
                x_label: "top-layer displacement / R",
                y_label: "tensile stress (smoothed) [kPa]",
                x_log: false,
                y_log: false,
            },
            &curves,
        )?;
    }
    Ok(())
}
