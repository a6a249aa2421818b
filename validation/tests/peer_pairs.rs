//! The project's closed-form bridge laws against the committed peer data in `reference-data/`
//! (YADE 2023.02a double and 150-bit MPFR runs, LIGGGHTS 3.8.0 runs, made by
//! `cargo xtask reference`; see `reference-data/README.md`).
//!
//! The peers are not needed here: CI reads the committed CSV files. Every comparison is made
//! at the inputs the peer actually used (its recorded gap, volume, angle, radius), so the
//! tolerances measure the law, not the peers' placement of the spheres.

use std::collections::BTreeMap;
use std::path::PathBuf;

use caking_capillary::closed_form::{
    Easo, Lambert, Rabinovich, Soulie, Washino, Weigert, WillettAnalytic, WillettNumeric,
};
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, NoBridgeReason};

/// Relative tolerance against YADE's double-precision pair curves (issue 6). Both sides
/// evaluate the same closed form in f64 from the same doubles (YADE's recorded gap, its
/// phys.theta in radians, the volume it was given), so they can differ only by rounding:
/// a different operation order or libm call (e.g. `powi(3)` for `pow(x, 3.0)`) costs a few
/// ulps times the formula's cancellation (up to ~1e4 ulps in Weigert's 1 - cos beta at
/// tiny volumes, i.e. ~1e-12). A wrong coefficient, radius convention or unit shows up at
/// 1e-4 or more. Measured: five laws bitwise equal, Weigert 2.8e-15.
const YADE_REL_TOL: f64 = 1e-9;

/// Relative tolerance against LIGGGHTS (issue 6). The run is in cgs and converted to SI:
/// the conversion and LIGGGHTS's own operation order add ~1e-15; the bond volume is the one
/// LIGGGHTS used (its 1333.333333 for 4000/3 included, see the xtask). 1e-6 is the issue's
/// figure; a wrong radius convention (R vs R/2) or volume rule fails it by far.
const LIGGGHTS_REL_TOL: f64 = 1e-6;

/// Relative tolerance on YADE's rupture distance `sCrit`: YADE writes `pow(V*, 1/3.0)` and
/// `pow(V*, 2.0/3.0)`, the project `cbrt`; the two differ by a few ulps (1/3.0 is not 1/3).
const RUPTURE_REL_TOL: f64 = 1e-14;

/// `x <= bound`, false for NaN (so a NaN error counts as a failure).
fn within(x: f64, bound: f64) -> bool {
    x <= bound
}

fn data(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../reference-data")
        .join(path)
}

/// Rows of a committed CSV as maps from column name to text (comment lines skipped).
fn rows(path: &str) -> Vec<BTreeMap<String, String>> {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(data(path))
        .unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let header: Vec<String> = rdr
        .headers()
        .expect("header")
        .iter()
        .map(str::to_string)
        .collect();
    rdr.records()
        .map(|r| {
            let r = r.expect("record");
            header.iter().cloned().zip(r.iter().map(str::to_string)).collect()
        })
        .collect()
}

fn num(row: &BTreeMap<String, String>, col: &str) -> f64 {
    let s = row.get(col).unwrap_or_else(|| panic!("no column {col}"));
    match s.as_str() {
        "nan" | "NaN" => f64::NAN,
        _ => s.parse().unwrap_or_else(|_| panic!("{col}: not a number: {s}")),
    }
}

fn yade_law(name: &str) -> Box<dyn BridgeLaw> {
    match name {
        "Willett_numeric" => Box::new(WillettNumeric),
        "Willett_analytic" => Box::new(WillettAnalytic),
        "Weigert" => Box::new(Weigert),
        "Rabinovich" => Box::new(Rabinovich),
        "Lambert" => Box::new(Lambert),
        "Soulie" => Box::new(Soulie),
        other => panic!("unknown YADE CapillarType {other}"),
    }
}

/// The input YADE used for a row: equal spheres, its recorded gap, volume and angle.
fn yade_input(row: &BTreeMap<String, String>, gap_col: &str) -> BridgeInput {
    BridgeInput::equal(
        num(row, "radius"),
        num(row, gap_col),
        num(row, "bridge_volume"),
        num(row, "theta_rad"),
        num(row, "surface_tension"),
    )
}

/// Per-law worst relative error and failures of one comparison.
#[derive(Default)]
struct Tally {
    worst: BTreeMap<String, (f64, String)>,
    rows: usize,
    failures: Vec<String>,
}

impl Tally {
    fn record(&mut self, law: &str, rel: f64, what: String) {
        self.rows += 1;
        let e = self.worst.entry(law.to_string()).or_insert((0.0, String::new()));
        if rel > e.0 {
            *e = (rel, what);
        }
    }

    fn finish(self, title: &str, tol: f64, min_rows: usize) {
        println!("{title}: {} rows compared (tolerance {tol:.0e})", self.rows);
        for (law, (rel, what)) in &self.worst {
            println!("  {law:<18} largest relative error {rel:.3e} at {what}");
        }
        assert!(
            self.rows >= min_rows,
            "{title}: only {} rows compared, expected {min_rows}",
            self.rows
        );
        assert!(
            self.failures.is_empty(),
            "{title}: {} failures:\n{}",
            self.failures.len(),
            self.failures.join("\n")
        );
    }
}

#[test]
fn yade_pair_curves_match_the_project_laws_at_the_recorded_gaps() {
    let mut t = Tally::default();
    let data = rows("yade/capillary_pairs/forces.csv");
    for row in &data {
        let law = &row["law"];
        let input = yade_input(row, "gap");
        let where_ = format!(
            "V*={} theta={} deg s={:e} m",
            row["v_star"], row["theta_deg"], input.gap
        );
        let f_yade = num(row, "force");
        let outcome = yade_law(law).evaluate(&input);
        match (row["bridge"].as_str(), outcome) {
            ("1", Ok(BridgeOutcome::Bridge(b))) => {
                let rel = (b.force - f_yade).abs() / f_yade.abs();
                if !within(rel, YADE_REL_TOL) {
                    t.failures.push(format!(
                        "{law} {where_}: project {:e} N, YADE {f_yade:e} N, rel {rel:.3e}",
                        b.force
                    ));
                }
                t.record(law, rel, where_);
            }
            ("1", Ok(BridgeOutcome::NoBridge(r))) if f_yade.is_nan() => {
                // YADE's formula is NaN (Weigert's asin argument above 1): the project
                // must say "outside the law's domain", never return NaN.
                if r != NoBridgeReason::OutsideLawDomain {
                    t.failures
                        .push(format!("{law} {where_}: YADE NaN, project {r:?}"));
                }
            }
            ("0", Ok(BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture))) => t.rows += 1,
            (b, o) => t.failures.push(format!(
                "{law} {where_}: YADE bridge={b} F={f_yade:e}, project {o:?}"
            )),
        }
    }
    // 6 laws x 4 volumes x 2 angles x 44 gaps (the last one past rupture).
    t.finish("YADE pair curves", YADE_REL_TOL, 2112);
}

#[test]
fn yade_rupture_distance_matches_the_project_rule() {
    let mut worst = 0.0f64;
    let mut n = 0;
    for row in rows("yade/capillary_pairs/forces.csv") {
        let input = yade_input(&row, "gap");
        let s_c = yade_law(&row["law"])
            .rupture_gap(&input)
            .expect("valid input")
            .expect("has a rupture gap");
        let rel = (s_c - num(&row, "s_crit")).abs() / num(&row, "s_crit");
        assert!(
            rel <= RUPTURE_REL_TOL,
            "{}: s_c {s_c:e} vs YADE {} (rel {rel:.3e})",
            row["law"],
            row["s_crit"]
        );
        worst = worst.max(rel);
        n += 1;
    }
    println!("YADE sCrit: {n} rows, largest relative difference {worst:.3e}");
    assert_eq!(n, 2112);
}

/// Units in the last place of `x`.
fn ulp(x: f64) -> f64 {
    let x = x.abs();
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let next = f64::from_bits(x.to_bits() + 1);
    next - x
}

/// Error of the project's f64 value against the MPFR reference, in ulps of the reference:
/// the reference is hi + lo ulp(hi) (nearest double hi, remainder lo in ulps).
fn ulps_error(project: f64, hi: f64, lo_ulps: f64) -> f64 {
    if hi == 0.0 {
        // Reference below the smallest subnormal: f64 can only answer 0.
        return if project == 0.0 { 0.0 } else { f64::INFINITY };
    }
    ((project - hi) / ulp(hi) - lo_ulps).abs()
}

/// Ulps allowed per unit of condition number in the hard cases: a formula of a dozen
/// correctly rounded operations, evaluated stably, is within ~0.5 ulp per operation of the
/// exact value at its (exact double) inputs, times how much the result amplifies
/// perturbations of those inputs. 8 ulps x (1 + cond) is "a few ulps where f64 allows".
const HARD_ULPS_PER_COND: f64 = 8.0;

/// Condition number of the law's force at `input`: sum over the inputs p (gap, volume,
/// radius, surface tension, contact angle when non-zero) of |d ln F / d ln p|, by central
/// differences with relative step 1e-6. This is a property of the formula (checked against
/// YADE to 1e-9 above), not of its floating-point evaluation: it says how many ulps f64 can
/// promise at all.
fn field(i: &mut BridgeInput, p: usize) -> &mut f64 {
    match p {
        0 => &mut i.gap,
        1 => &mut i.volume,
        2 => &mut i.radius1,
        3 => &mut i.surface_tension,
        _ => &mut i.contact_angle,
    }
}

fn condition_number(law: &dyn BridgeLaw, input: &BridgeInput, f0: f64) -> f64 {
    let h = 1e-6;
    let force = |i: BridgeInput| law.evaluate(&i).map(|o| o.force()).unwrap_or(f64::NAN);
    let mut cond = 0.0;
    for p in 0..5 {
        let mut lo = *input;
        let mut hi = *input;
        let v = *field(&mut lo, p);
        if v == 0.0 {
            continue;
        }
        *field(&mut lo, p) = v * (1.0 - h);
        *field(&mut hi, p) = v * (1.0 + h);
        if p == 2 {
            lo.radius2 = lo.radius1;
            hi.radius2 = hi.radius1;
        }
        let (fl, fh) = (force(lo), force(hi));
        if f0 == 0.0 {
            // Underflow: the error test needs no bound there (f64 can only answer 0).
            continue;
        }
        cond += if fl > 0.0 && fh > 0.0 {
            ((fh.ln() - fl.ln()) / (2.0 * h)).abs()
        } else if fl > 0.0 {
            // One step crosses rupture (gaps just below s_c): one-sided difference.
            ((f0.ln() - fl.ln()) / h).abs()
        } else if fh > 0.0 {
            ((fh.ln() - f0.ln()) / h).abs()
        } else {
            // Both steps leave the law's domain: no finite sensitivity to promise.
            return f64::INFINITY;
        };
    }
    cond
}

#[test]
fn yade_mpfr150_hard_cases_within_a_few_ulps_where_f64_allows() {
    let mut worst: BTreeMap<String, (f64, String)> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut n = 0;
    for row in rows("yade/capillary_hard/forces.csv") {
        let law = row["law"].clone();
        let input = yade_input(&row, "gap_f64");
        let spec = row["gap_spec"].clone();
        let where_ = format!("V*={} theta={} gap {spec}", row["v_star"], row["theta_deg"]);
        let outcome = yade_law(&law).evaluate(&input);
        match (row["bridge"].as_str(), outcome) {
            ("1", Ok(BridgeOutcome::Bridge(b))) => {
                let e = ulps_error(b.force, num(&row, "force_f64"), num(&row, "force_lo_ulps"));
                let cond = condition_number(yade_law(&law).as_ref(), &input, b.force);
                assert!(cond.is_finite(), "{law} {where_}: no finite condition number");
                let bound = HARD_ULPS_PER_COND * (1.0 + cond);
                if !within(e, bound) {
                    failures.push(format!(
                        "{law} {where_}: project {:e}, MPFR {} ({e:.1} ulps, condition number {cond:.2}, bound {bound:.1})",
                        b.force, row["force"]
                    ));
                }
                let w = worst.entry(law.clone()).or_insert((0.0, String::new()));
                let ratio = e / (1.0 + cond);
                if ratio > w.0 {
                    *w = (
                        ratio,
                        format!("{where_}: {e:.2} ulps, condition number {cond:.3}"),
                    );
                }
                n += 1;
            }
            ("1", Ok(BridgeOutcome::NoBridge(r))) if num(&row, "force").is_nan() => {
                assert_eq!(r, NoBridgeReason::OutsideLawDomain, "{law} {where_}");
                n += 1;
            }
            ("0", Ok(BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture))) => n += 1,
            (b, o) => failures.push(format!(
                "{law} {where_}: YADE bridge={b} F={}, project {o:?}",
                row["force"]
            )),
        }
    }
    println!("yade-mpfr150 hard cases: {n} rows");
    for (law, (e, w)) in &worst {
        println!("  {law:<18} largest ulps / (1 + cond) = {e:.2} at {w}");
    }
    // 6 laws x 4 volumes x 2 angles x 8 gap points, and Weigert's 7-point V* = 0.3 curve
    // (4 points with YADE NaN).
    assert_eq!(n, 391, "rows compared");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn liggghts_curves(path: &str, law: &dyn BridgeLaw, expected_rows: usize) {
    let mut t = Tally::default();
    for row in rows(path) {
        let input = BridgeInput::equal(
            num(&row, "radius"),
            num(&row, "gap"),
            num(&row, "bridge_volume"),
            num(&row, "theta_rad"),
            num(&row, "surface_tension"),
        );
        let where_ = format!("content={} s={:e} m", row["liquid_content"], input.gap);
        let f_peer = num(&row, "force");
        match (row["bridge"].as_str(), law.evaluate(&input)) {
            ("1", Ok(BridgeOutcome::Bridge(b))) => {
                let rel = (b.force - f_peer).abs() / f_peer.abs();
                if !within(rel, LIGGGHTS_REL_TOL) {
                    t.failures.push(format!(
                        "{where_}: project {:e} N, LIGGGHTS {f_peer:e} N, rel {rel:.3e}",
                        b.force
                    ));
                }
                t.record(law.name(), rel, where_);
            }
            ("0", Ok(BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture))) => t.rows += 1,
            (b, o) => t.failures.push(format!(
                "{where_}: LIGGGHTS bridge={b} F={f_peer:e}, project {o:?}"
            )),
        }
    }
    t.finish(path, LIGGGHTS_REL_TOL, expected_rows);
}

#[test]
fn liggghts_easo_pair_curves_match_the_project_law() {
    // 4 liquid contents x 44 gaps (the last one past rupture).
    liggghts_curves("liggghts/easo_pairs/forces.csv", &Easo, 176);
}

#[test]
fn liggghts_washino_pair_curves_match_the_project_law() {
    liggghts_curves("liggghts/washino_pairs/forces.csv", &Washino, 176);
}

/// Parameters line `# mass=.. kn_pair=.. cn_pair=..` of a collision file.
fn collision_params(path: &str) -> BTreeMap<String, f64> {
    let text = std::fs::read_to_string(data(path)).expect("collision file");
    let first = text.lines().next().expect("parameter line");
    first
        .trim_start_matches('#')
        .split_whitespace()
        .map(|kv| {
            let (k, v) = kv.split_once('=').expect("k=v");
            (k.to_string(), v.parse().expect("number"))
        })
        .collect()
}

#[test]
fn peer_collisions_pose_the_same_problem() {
    // The engine's comparison needs both peers to have run the same spring-dashpot: same
    // mass (the SI and cgs paths round differently: 1e-15), stiffness and damping (YADE
    // combines 2K and 2C in series: a rounding of 1e-15).
    let y = collision_params("yade/collision_viscel/collision.csv");
    let l = collision_params("liggghts/collision_hooke/collision.csv");
    for k in ["mass", "kn_pair", "cn_pair"] {
        let rel = (y[k] - l[k]).abs() / l[k];
        assert!(
            rel < 1e-13,
            "{k}: YADE {} vs LIGGGHTS {} (rel {rel:.2e})",
            y[k],
            l[k]
        );
    }
    // And each trajectory is that oscillator's: while the spring-dashpot force is
    // positive, overlap(t) = (v/w_d) exp(-zeta w0 t) sin(w_d t) with v the approach speed.
    let (m, k, c) = (l["mass"], l["kn_pair"], l["cn_pair"]);
    let m_eff = m / 2.0;
    let w0 = (k / m_eff).sqrt();
    let zeta = c / (2.0 * (k * m_eff).sqrt());
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    for (path, tol) in [
        // Velocity Verlet with the damping at the half-kicked velocity: error O(zeta w dt) of
        // the peak overlap, w0 dt = 0.0052 (measured 7.3e-4).
        ("liggghts/collision_hooke/collision.csv", 3e-3),
        // Leapfrog, damping at the half-step velocity, the initial velocity taken as
        // v(-dt/2): a phase shift of up to w dt / 2 = 2.6e-3 of the peak (measured 1.5e-3).
        ("yade/collision_viscel/collision.csv", 3e-3),
    ] {
        let data = rows(path);
        let v = num(&data[0], "v1") - num(&data[0], "v2");
        let peak = v / wd; // bound on the overlap
        let mut worst = 0.0f64;
        let mut n = 0;
        for r in &data {
            let t = num(r, "time");
            // Stop where the analytic spring-dashpot force k x + c x' turns negative (the
            // peers clip it at zero from there on).
            let x = v / wd * (-zeta * w0 * t).exp() * (wd * t).sin();
            let xd = v * (-zeta * w0 * t).exp() * ((wd * t).cos() - zeta * w0 / wd * (wd * t).sin());
            if t > 0.0 && k * x + c * xd <= 0.0 {
                break;
            }
            let e = (num(r, "overlap") - x).abs() / peak;
            worst = worst.max(e);
            n += 1;
        }
        println!("{path}: {n} steps of contact, largest overlap error {worst:.3e} of v/w_d");
        assert!(n > 400, "{path}: contact too short ({n} steps)");
        assert!(
            worst <= tol,
            "{path}: overlap off the analytic oscillator by {worst:.3e} of the peak"
        );
        // Restitution: the spheres leave with the relative speed they have where the force
        // reaches zero (t*: k x + c x' = 0, by bisection on the analytic solution), not the
        // unclipped exp(-zeta w0 tc) = 0.5, because both peers clip the force at zero.
        let last = data.last().expect("rows");
        let e_peer = (num(last, "v2") - num(last, "v1")) / v;
        let force = |t: f64| {
            let x = v / wd * (-zeta * w0 * t).exp() * (wd * t).sin();
            let xd = v * (-zeta * w0 * t).exp() * ((wd * t).cos() - zeta * w0 / wd * (wd * t).sin());
            (k * x + c * xd, xd)
        };
        let (mut a, mut b) = (0.5 * std::f64::consts::PI / wd, std::f64::consts::PI / wd);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if force(m).0 > 0.0 {
                a = m;
            } else {
                b = m;
            }
        }
        let e_clip = -force(a).1 / v;
        let rel = (e_peer - e_clip).abs() / e_clip;
        println!("{path}: restitution {e_peer:.6} (analytic with clipping {e_clip:.6}, rel {rel:.2e})");
        // Same discretisation error as the overlap (O(w dt) ~ 5e-3 at most).
        assert!(rel <= 5e-3, "{path}: restitution {e_peer} vs {e_clip}");
    }
}

#[test]
fn the_validation_report_uses_these_tolerances() {
    // `cargo xtask validate` reports the same comparisons (validation/src/peers.rs): its
    // tolerances must be the ones asserted here, or the report would pass what CI fails.
    use caking_validation::peers;
    assert_eq!(peers::YADE_REL_TOL, YADE_REL_TOL);
    assert_eq!(peers::RUPTURE_REL_TOL, RUPTURE_REL_TOL);
    assert_eq!(peers::LIGGGHTS_REL_TOL, LIGGGHTS_REL_TOL);
    assert_eq!(peers::HARD_ULPS_PER_COND, HARD_ULPS_PER_COND);
    // The collision tolerances are inline in `peer_collisions_pose_the_same_problem`.
    assert_eq!(peers::COLLISION_OVERLAP_TOL, 3e-3);
    assert_eq!(peers::COLLISION_RESTITUTION_TOL, 5e-3);
}
