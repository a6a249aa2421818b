//! Accuracy against cost: every bridge law's force error relative to the exact
//! Young-Laplace solution over a grid of volumes, gaps and contact angles, beside its time
//! per evaluation from the criterion bench `law/<name>` of caking-capillary; and the same
//! for the laws' prepared forms (what the engine evaluates), beside their cost in the
//! engine's bridge loop (criterion bench `bridge_loop/<name>` of caking-engine, ns per
//! bridge-step).

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use caking_capillary::exact::ExactSolver;
use caking_capillary::law::AnyLaw;
use caking_capillary::{BridgeInput, BridgeLaw, BridgeSpec, CapillaryError, LawKind, Prepared};

use crate::bridge_figures::{SEED_RADIUS, WATER_GAMMA};
use crate::table::Table;

/// Bridge volumes of the grid, V* = V / V_particle (1e-4 to 0.05, the range the project promises), ten per
/// factor 500, log-spaced: 1e-4 x 500^(i/9).
pub const GRID_VOLUMES: [f64; 10] = [
    1e-4, 1.995e-4, 3.98e-4, 7.94e-4, 1.585e-3, 3.16e-3, 6.3e-3, 1.257e-2, 2.507e-2, 5e-2,
];
/// Contact angles of the grid [deg].
pub const GRID_THETAS: [f64; 3] = [0.0, 20.0, 40.0];
/// Gaps of the grid as fractions of the exact rupture gap, contact to just before rupture.
pub const GRID_GAP_FRACTIONS: [f64; 25] = [
    0.0, 0.01, 0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8,
    0.85, 0.9, 0.95, 0.98, 0.99, 0.995,
];

/// One exact reference point of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactPoint {
    /// V / V_particle.
    pub volume_star: f64,
    /// Contact angle [deg].
    pub theta_deg: f64,
    /// s / R.
    pub gap_star: f64,
    /// Exact force [N].
    pub force: f64,
}

/// Solves the exact bridge on the grid: per (volume, angle) one rupture solve and one
/// continuation sweep along the gaps (the physical branch, physics.md section 3). Returns
/// the points and a description of every grid point the solver could not answer (reported,
/// never silently dropped).
pub fn exact_grid() -> anyhow::Result<(Vec<ExactPoint>, Vec<String>)> {
    let solver = ExactSolver::default();
    let mut points = Vec::new();
    let mut failures = Vec::new();
    for &volume_star in &GRID_VOLUMES {
        let volume = volume_star * 4.0 / 3.0 * std::f64::consts::PI * SEED_RADIUS.powi(3);
        for &theta_deg in &GRID_THETAS {
            let theta = theta_deg.to_radians();
            let rupture = match solver.rupture_gap(SEED_RADIUS, volume, theta) {
                Ok(r) => r,
                Err(e) => {
                    failures.push(format!("V*={volume_star} theta={theta_deg}: rupture gap: {e}"));
                    continue;
                }
            };
            let gaps: Vec<f64> = GRID_GAP_FRACTIONS.iter().map(|f| f * rupture).collect();
            let curve = match solver.force_curve(SEED_RADIUS, volume, theta, WATER_GAMMA, &gaps) {
                Ok(c) => c,
                Err(e) => {
                    failures.push(format!("V*={volume_star} theta={theta_deg}: force curve: {e}"));
                    continue;
                }
            };
            for ((&fraction, &gap), bridge) in GRID_GAP_FRACTIONS.iter().zip(&gaps).zip(curve) {
                match bridge {
                    Some(b) => points.push(ExactPoint {
                        volume_star,
                        theta_deg,
                        gap_star: gap / SEED_RADIUS,
                        force: b.force,
                    }),
                    None => failures.push(format!(
                        "V*={volume_star} theta={theta_deg} s/s_c={fraction}: exact says no bridge before its own rupture gap"
                    )),
                }
            }
        }
    }
    Ok((points, failures))
}

/// Error statistics of one law over the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct LawAccuracy {
    /// The law.
    pub kind: LawKind,
    /// Median of |F_law / F_exact - 1| over the points where both have a bridge.
    pub median_abs_error: f64,
    /// Maximum of the same.
    pub max_abs_error: f64,
    /// Grid point where the maximum occurs (V*, theta deg, s/R).
    pub worst_point: (f64, f64, f64),
    /// Points where the law says "no bridge" although the exact bridge exists.
    pub missing: usize,
    /// Points compared.
    pub compared: usize,
    /// Points at which the law returned an error.
    pub errors: usize,
}

/// Compares every law but the exact one with the exact points; also returns the long
/// table of every comparison (columns `law_index, volume_star, theta_deg, gap_star,
/// exact_force_star, law_force_star, relative_error`, law_index into [`LawKind::ALL`]).
pub fn compare_laws(points: &[ExactPoint]) -> (Vec<LawAccuracy>, Table) {
    let mut table = Table::new(&[
        "law_index",
        "volume_star",
        "theta_deg",
        "gap_star",
        "exact_force_star",
        "law_force_star",
        "relative_error",
    ]);
    let f_star = |f: f64| f / (WATER_GAMMA * 2.0 * SEED_RADIUS);
    let mut out = Vec::new();
    for (index, &kind) in LawKind::ALL.iter().enumerate() {
        if kind == LawKind::YoungLaplace {
            continue;
        }
        let law = AnyLaw::new(kind);
        out.push(accuracy_of(kind, points, |p| {
            let outcome = law.evaluate(&input_at(p))?;
            if outcome.exists() {
                let rel = outcome.force() / p.force - 1.0;
                table.push(vec![
                    index as f64,
                    p.volume_star,
                    p.theta_deg,
                    p.gap_star,
                    f_star(p.force),
                    f_star(outcome.force()),
                    rel,
                ]);
            }
            Ok(outcome.exists().then_some(outcome.force()))
        }));
    }
    (out, table)
}

/// As [`compare_laws`] for the laws' prepared forms (the engine's per-bridge entry point,
/// [`BridgeLaw::prepare`]), every law including the exact one: one form per grid (V*, theta),
/// evaluated at the grid's gaps. A prepared "no bridge" (zero force or ruptured) where the
/// exact bridge exists is counted as missing; a failed preparation counts every point of its
/// (V*, theta) as an error.
pub fn compare_prepared(points: &[ExactPoint]) -> Vec<LawAccuracy> {
    LawKind::ALL
        .iter()
        .map(|&kind| {
            let law = AnyLaw::new(kind);
            let mut forms: HashMap<(u64, u64), Result<Prepared, CapillaryError>> = HashMap::new();
            accuracy_of(kind, points, |p| {
                let input = input_at(p);
                let form = forms
                    .entry((p.volume_star.to_bits(), p.theta_deg.to_bits()))
                    .or_insert_with(|| law.prepare(&BridgeSpec::of(&input)));
                match form {
                    Ok(form) => Ok(form.force(input.gap).filter(|&f| f > 0.0)),
                    Err(e) => Err(e.clone()),
                }
            })
        })
        .collect()
}

/// The input of grid point `p` (equal spheres of the seed's radius, water).
fn input_at(p: &ExactPoint) -> BridgeInput {
    let volume = p.volume_star * 4.0 / 3.0 * std::f64::consts::PI * SEED_RADIUS.powi(3);
    BridgeInput::equal(
        SEED_RADIUS,
        p.gap_star * SEED_RADIUS,
        volume,
        p.theta_deg.to_radians(),
        WATER_GAMMA,
    )
}

/// Error statistics of `kind` over `points`, its force at each from `force` (`None`: no
/// bridge).
fn accuracy_of(
    kind: LawKind,
    points: &[ExactPoint],
    mut force: impl FnMut(&ExactPoint) -> Result<Option<f64>, CapillaryError>,
) -> LawAccuracy {
    let mut errors_abs = Vec::new();
    let (mut missing, mut errors) = (0, 0);
    let mut worst = (0.0, (f64::NAN, f64::NAN, f64::NAN));
    for p in points {
        match force(p) {
            Ok(Some(f)) => {
                let rel = (f / p.force - 1.0).abs();
                if rel > worst.0 {
                    worst = (rel, (p.volume_star, p.theta_deg, p.gap_star));
                }
                errors_abs.push(rel);
            }
            Ok(None) => missing += 1,
            Err(_) => errors += 1,
        }
    }
    errors_abs.sort_by(f64::total_cmp);
    let median = if errors_abs.is_empty() {
        f64::NAN
    } else {
        errors_abs[errors_abs.len() / 2]
    };
    LawAccuracy {
        kind,
        median_abs_error: median,
        max_abs_error: worst.0,
        worst_point: worst.1,
        missing,
        compared: errors_abs.len(),
        errors,
    }
}

/// Time per element [ns] of the criterion benchmark `id` found under `criterion_dir`: its
/// mean time per iteration over the `Elements` of its throughput (for `bridge_loop/<law>`,
/// one iteration of the bridge loop over that many bridges: ns per bridge-step).
pub fn criterion_per_element(criterion_dir: &Path, id: &str) -> Option<f64> {
    let dir = criterion_dir.join(id).join("new");
    let read = |name: &str| -> Option<serde_json::Value> {
        serde_json::from_str(&std::fs::read_to_string(dir.join(name)).ok()?).ok()
    };
    let ns = read("estimates.json")?["mean"]["point_estimate"].as_f64()?;
    let elements = read("benchmark.json")?["throughput"]["Elements"].as_f64()?;
    (elements > 0.0).then(|| ns / elements)
}

/// Mean time per iteration [ns] of every criterion benchmark found under
/// `criterion_dir`, keyed by its full id (e.g. `law/toroidal`).
pub fn criterion_estimates(criterion_dir: &Path) -> BTreeMap<String, f64> {
    let mut found = BTreeMap::new();
    let Ok(groups) = std::fs::read_dir(criterion_dir) else {
        return found;
    };
    let mut dirs: Vec<_> = groups.flatten().map(|e| e.path()).collect();
    // Benchmarks sit one or two folders deep (group/function or function alone).
    let mut i = 0;
    while i < dirs.len() {
        let dir = dirs[i].clone();
        i += 1;
        let bench = dir.join("new").join("benchmark.json");
        let est = dir.join("new").join("estimates.json");
        if bench.exists() && est.exists() {
            let read = |p: &Path| -> Option<serde_json::Value> {
                serde_json::from_str(&std::fs::read_to_string(p).ok()?).ok()
            };
            if let (Some(b), Some(e)) = (read(&bench), read(&est)) {
                if let (Some(id), Some(ns)) = (b["full_id"].as_str(), e["mean"]["point_estimate"].as_f64()) {
                    found.insert(id.to_string(), ns);
                }
            }
        } else if let Ok(sub) = std::fs::read_dir(&dir) {
            dirs.extend(
                sub.flatten()
                    .map(|e| e.path())
                    .filter(|p| p.is_dir() && !p.ends_with("report")),
            );
        }
    }
    found
}
