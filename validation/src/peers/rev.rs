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
//! stress is the layers' reaction over the box cross-section, tension positive. caking runs
//! it as a scene ([`rev_scene`]) through caking-scene's experiment runner, the path of
//! `caking run`: phases fix_layers, run, tensile.
//!
//! Pairings: LIGGGHTS `washino` (bridges on every pair within 0.3 R; V^(1/3) = 0.3 R so the
//! window and rupture coincide) against caking's `Washino` formed by condensation within
//! 0.3 R; YADE `Willett_numeric` formed on contact against caking's `WillettNumeric` formed
//! on contact, with the same volume. Rules caking matches through the scene's
//! `[capillary] at_contact` ([`caking_capillary::contact_rule`]): what the bridge force is
//! while the spheres overlap (LIGGGHTS: Rabinovich eq. A11, whose
//! value at zero overlap is 2 pi R_eff gamma cos(theta); YADE: none). Rule caking cannot
//! match: LIGGGHTS's washino is stateless, so pairs that come within 0.3 R during the test
//! get new bridges there, not in caking's condensation rule; YADE, like caking's on-contact
//! rule, forms new bridges on new contacts.

use std::path::Path;

use anyhow::{anyhow, ensure, Context, Result};
use caking_capillary::contact_rule::AtContact;
use caking_capillary::LawKind;
use caking_engine::tensile::StressSample;
use caking_engine::{Dynamics, Formation};
use caking_packing::{pack, PackRequest, Packing, SizeDistribution};
use caking_scene::experiment::{Experiment, Observer};
use caking_scene::file::{
    CapillaryTable, ContactTable, DomainTable, FixLayersTable, OutputTable, ParticlesTable, PhaseTable,
    RunTable, SceneFile, SimulationTable, SphereTable, TensileTable,
};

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

/// One pairing: the peer's data and caking's matched law, formation rule and rule at
/// contact (scene keys `[capillary] law`, `formation`, `at_contact`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeerCase {
    /// The peer's `tensile.csv`, relative to `reference-data/`.
    pub rel: &'static str,
    /// caking's law.
    pub law: LawKind,
    /// caking's formation rule.
    pub formation: Formation,
    /// caking's force while the spheres overlap, the peer's rule.
    pub at_contact: AtContact,
}

/// LIGGGHTS washino (condensation within 0.3 R, Rabinovich A11 at contact) and YADE
/// Willett numeric (bridges on contact, no force while overlapping).
pub const CASES: [PeerCase; 2] = [
    PeerCase {
        rel: "liggghts/rev_tensile/tensile.csv",
        law: LawKind::Washino,
        formation: Formation::Condensation { cutoff_ratio: WINDOW },
        at_contact: AtContact::RabinovichA11,
    },
    PeerCase {
        rel: "yade/rev_tensile/tensile.csv",
        law: LawKind::WillettNumeric,
        formation: Formation::OnContact,
        at_contact: AtContact::None,
    },
];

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

/// A peer's tensile run: (step, displacement [m], stress on the top layer, on the bottom
/// layer [Pa], live bridges or -1 where the peer does not report them), one row per output
/// step, the relaxation rows at displacement 0.
pub type TensileRows = Vec<(usize, f64, f64, f64, i64)>;

/// One run as the comparison reads it, from either engine.
#[derive(Debug, Clone, PartialEq)]
pub struct RevRun {
    /// Live bridges at the first output step, or -1 where the peer does not report them.
    pub first_bridges: i64,
    /// The pull: (displacement [m], mean of the top- and bottom-layer stresses [Pa]) at
    /// every output step after the relaxation (their difference is the sample's inertia).
    pub pull: Vec<(f64, f64)>,
}

impl RevRun {
    /// A peer's run from its rows.
    pub fn from_rows(rows: &TensileRows) -> Self {
        RevRun {
            first_bridges: rows.first().map_or(-1, |r| r.4),
            pull: rows
                .iter()
                .filter(|r| r.0 > RELAX)
                .map(|r| (r.1, 0.5 * (r.2 + r.3)))
                .collect(),
        }
    }
}

/// A smoothed curve: (displacement [m], stress [Pa]).
pub type SmoothCurve = Vec<(f64, f64)>;

fn wet_radius() -> f64 {
    RADIUS * INFLATE
}

/// Bridge volume [m^3]: V^(1/3) = 0.3 R (inflated).
pub fn bridge_volume() -> f64 {
    (WINDOW * wet_radius()).powi(3)
}

/// The peers' REV tensile test as a caking scene on `packing`, for `case`: the inflated
/// spheres and the packing's box (periodic in x and y, open in z), the contact and bridge
/// laws, then the phases: fix the layers (2.5 R), `RELAX` steps at rest, the pull at `SPEED`
/// sampled every `EVERY` steps to `PULL` steps (the end is set half a sample before, so
/// that the step count does not hang on the rounding of the displacement).
pub fn rev_scene(packing: &Packing, case: &PeerCase) -> SceneFile {
    let r = wet_radius();
    let d = packing.domain();
    let (formation, cutoff_ratio) = match case.formation {
        Formation::Condensation { cutoff_ratio } => ("condensation", Some(cutoff_ratio)),
        Formation::OnContact => ("on-contact", None),
    };
    let pull_end = (PULL as f64 - 0.5 * EVERY as f64) * DT * SPEED;
    SceneFile {
        simulation: SimulationTable {
            dt: DT,
            steps: None,
            skin: Some(0.2 * r),
            threads: Some(1),
            energy: None,
        },
        domain: DomainTable {
            min: Some(d.min.to_array()),
            max: Some(d.max.to_array()),
            periodic: Some(d.periodic()),
        },
        particles: ParticlesTable {
            density: DENSITY,
            spheres: Some(
                packing
                    .centres()
                    .iter()
                    .map(|&position| SphereTable {
                        position,
                        radius: r,
                        velocity: None,
                    })
                    .collect(),
            ),
            file: None,
            format: None,
            units: None,
            lattice: None,
            packing: None,
        },
        contact: ContactTable {
            model: "linear".into(),
            stiffness: Some(KN),
            effective_modulus: None,
            damping_ratio: Some(DAMPING_RATIO),
        },
        friction: None,
        capillary: Some(CapillaryTable {
            law: case.law.name().into(),
            formation: Some(formation.into()),
            cutoff_ratio,
            surface_tension: Some(SURFACE_TENSION),
            contact_angle_deg: Some(0.0),
            volume: Some(bridge_volume()),
            saturation: None,
            humidity: None,
            temperature: None,
            molar_volume: None,
            viscous_damping: None,
            at_contact: Some(case.at_contact.name().into()),
        }),
        gravity: None,
        numerical_damping: None,
        van_der_waals: None,
        walls: Vec::new(),
        groups: Vec::new(),
        output: Some(OutputTable {
            csv_every: Some(EVERY as u64),
            vtk_every: None,
            checkpoint_every: None,
        }),
        phases: vec![
            PhaseTable::FixLayers(FixLayersTable {
                layer_thickness_radii: Some(LAYER),
            }),
            PhaseTable::Run(RunTable { steps: RELAX as u64 }),
            PhaseTable::Tensile(TensileTable {
                layer_thickness_radii: None,
                velocity: SPEED,
                displacement_radii: pull_end / r,
                sample_every: Some(EVERY as u64),
                stop_below_fraction: None,
                stop_window_radii: None,
                failure_fraction: None,
            }),
        ],
    }
}

/// What the comparison keeps of a caking run: the live bridges at the first series row of
/// the relaxation, and the pull's samples.
#[derive(Default)]
struct Collect {
    first_bridges: Option<(u64, i64)>,
    pull: Vec<(f64, f64)>,
}

impl Observer for Collect {
    fn series(&mut self, sim: &dyn Dynamics, phase: &str) -> Result<(), String> {
        if phase == "run" && sim.step() > 0 && self.first_bridges.is_none() {
            self.first_bridges = Some((sim.step(), sim.bridges().len() as i64));
        }
        Ok(())
    }
    fn tensile_sample(&mut self, s: &StressSample) {
        if s.displacement > 0.0 {
            self.pull
                .push((s.displacement, 0.5 * (s.reaction_top + s.reaction_bottom)));
        }
    }
}

/// Runs the peers' tensile test in caking on `packing` for `case`, through the experiment
/// runner ([`rev_scene`], as `caking run` runs a scene).
pub fn caking_tensile(packing: &Packing, case: &PeerCase) -> Result<RevRun> {
    let name = Path::new("peer-rev.toml");
    let scene = caking_scene::seed::lower_value(name, Path::new("."), &rev_scene(packing, case))?;
    let mut collect = Collect::default();
    Experiment::new(&scene, Some(1))?.run(&mut collect)?;
    let (step, first_bridges) = collect
        .first_bridges
        .ok_or_else(|| anyhow!("{}: the relaxation wrote no series row", case.rel))?;
    ensure!(
        step == EVERY as u64,
        "{}: the first relaxation row is at step {step}, the peers' at {EVERY}",
        case.rel
    );
    Ok(RevRun {
        first_bridges,
        pull: collect.pull,
    })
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

/// The smoothed curve of a pull: moving average over [`SMOOTHING`] samples.
pub fn smoothed(pull: &[(f64, f64)]) -> SmoothCurve {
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

/// Compares caking, running `case`'s scene, against the peer's data.
pub fn compare(root: &Path, case: &PeerCase) -> Result<RevComparison> {
    let rel = case.rel;
    let peer = peer_tensile(root, rel)?;
    ensure!(
        peer.len() == SEEDS.len(),
        "{rel}: {} seeds, expected {}",
        peer.len(),
        SEEDS.len()
    );
    let mut c = RevComparison {
        case: rel.to_string(),
        law: case.law.name().to_string(),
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
        let ours = caking_tensile(&p, case)?;
        let theirs = RevRun::from_rows(peer_rows);
        ensure!(
            ours.pull.len() == theirs.pull.len(),
            "{rel} seed {seed}: {} pull rows, caking {}",
            theirs.pull.len(),
            ours.pull.len()
        );
        if theirs.first_bridges >= 0 {
            c.first_bridges
                .push((*seed, ours.first_bridges, theirs.first_bridges));
        }
        let (sc, sp) = (smoothed(&ours.pull), smoothed(&theirs.pull));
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

/// Both comparisons ([`CASES`]): LIGGGHTS washino and YADE Willett numeric.
pub fn revs(root: &Path) -> Result<Vec<RevComparison>> {
    CASES.iter().map(|case| compare(root, case)).collect()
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
