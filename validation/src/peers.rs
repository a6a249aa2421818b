//! Report section "Peer codes": the project's closed-form bridge laws against the committed
//! YADE 2023.02a and LIGGGHTS 3.8.0 outputs in `reference-data/` (see its README), case by
//! case, with the tolerance, the largest error found and a force-gap plot of YADE's curves.
//!
//! `validation/tests/peer_pairs.rs` asserts these same functions' results (the comparison
//! is written once, here); this module only reads the committed CSVs and runs caking's
//! engine on two-sphere scenes, so it runs in well under a second and needs no peer
//! installed. Submodules: [`engine`] (caking's engine in the collision), [`pull`] (a
//! bridged pair pulled apart in all three engines).

pub mod engine;
mod hard;
pub mod pull;
pub mod rev;

pub use hard::yade_hard;

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use caking_capillary::closed_form::{
    Easo, Lambert, Rabinovich, Soulie, Washino, Weigert, WillettAnalytic, WillettNumeric,
};
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, NoBridgeReason};

use crate::plot::{self, Curve, PlotSpec};
use crate::report::{Check, Report};
use crate::table::Table;

/// Relative tolerance against YADE's double pair curves. Both sides evaluate the
/// same closed form in f64 from the same doubles (YADE's recorded gap, its phys.theta in
/// radians, the volume it was given), so they can differ only by rounding: a different
/// operation order or libm call (e.g. `powi(3)` for `pow(x, 3.0)`) costs a few ulps times
/// the formula's cancellation (up to ~1e4 ulps in YADE's own Weigert 1 - cos beta at tiny
/// volumes, i.e. ~1e-12). A wrong coefficient, radius convention or unit shows up at 1e-4
/// or more. Asserted by `tests/peer_pairs.rs` through [`yade_pairs`].
pub const YADE_REL_TOL: f64 = 1e-9;

/// Relative tolerance on YADE's rupture distance `sCrit`: YADE writes `pow(V*, 1/3.0)` and
/// `pow(V*, 2.0/3.0)`, the project `cbrt`; the two differ by a few ulps (1/3.0 is not 1/3).
pub const RUPTURE_REL_TOL: f64 = 1e-14;

/// Relative tolerance against LIGGGHTS. The run is in cgs and converted to SI:
/// the conversion and LIGGGHTS's own operation order add ~1e-15; the bond volume is the one
/// LIGGGHTS used (its 1333.333333 for 4000/3 included, see the xtask). 1e-6 is the issue's
/// figure; a wrong radius convention (R vs R/2) or volume rule fails it by far.
pub const LIGGGHTS_REL_TOL: f64 = 1e-6;

/// Ulps allowed per unit of condition number against yade-mpfr150: a formula of a dozen
/// correctly rounded operations, evaluated stably, is within ~0.5 ulp per operation of the
/// exact value at its (exact double) inputs, times how much the result amplifies
/// perturbations of those inputs. 8 ulps x (1 + cond) is "a few ulps where f64 allows".
pub const HARD_ULPS_PER_COND: f64 = 8.0;

/// Tolerance on the collision overlap, as a fraction of v/w_d: the peers' time
/// discretisation error O(w dt), w0 dt = 0.0052.
pub const COLLISION_OVERLAP_TOL: f64 = 3e-3;

/// Relative tolerance on the collision restitution against the clipped analytic value
/// (the same discretisation error).
pub const COLLISION_RESTITUTION_TOL: f64 = 5e-3;

/// Outcome of one compared case (one law of one peer data set).
#[derive(Debug, Clone, Default)]
pub struct CaseResult {
    /// Case name (law or data set).
    pub case: String,
    /// Rows compared (rupture and out-of-domain rows included).
    pub rows: usize,
    /// Largest error found (relative, or ulps / (1 + cond) for the MPFR case).
    pub worst: f64,
    /// Where the largest error was found.
    pub worst_at: String,
    /// Rows that broke the tolerance or disagreed on the bridge's existence.
    pub failures: Vec<String>,
    /// Rows the project refuses as outside the law's domain where the peer's formula is
    /// extrapolated past its fit (counted in `rows`).
    pub outside_fit: usize,
}

impl CaseResult {
    /// Where the largest error was found, or "bitwise equal everywhere" when it is zero.
    fn place(&self) -> &str {
        if self.worst == 0.0 {
            "bitwise equal everywhere"
        } else {
            &self.worst_at
        }
    }

    fn new(case: &str) -> Self {
        Self {
            case: case.to_string(),
            ..Self::default()
        }
    }

    fn record(&mut self, err: f64, at: impl FnOnce() -> String) {
        self.rows += 1;
        // A NaN error must count as the worst.
        if err > self.worst || err.is_nan() {
            self.worst = err;
            self.worst_at = at();
        }
    }
}

/// `x <= bound`, false for NaN (so a NaN error counts as a failure).
fn within(x: f64, bound: f64) -> bool {
    x <= bound
}

type Row = BTreeMap<String, String>;

/// Rows of a committed CSV under `reference-data/` (comment lines skipped).
fn rows(root: &Path, rel: &str) -> Result<Vec<Row>> {
    let path = root.join("reference-data").join(rel);
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_path(&path)
        .with_context(|| format!("reading {}", path.display()))?;
    let header: Vec<String> = rdr.headers()?.iter().map(str::to_string).collect();
    let mut out = Vec::new();
    for r in rdr.records() {
        let r = r.with_context(|| format!("record of {}", path.display()))?;
        out.push(header.iter().cloned().zip(r.iter().map(str::to_string)).collect());
    }
    Ok(out)
}

fn text<'a>(row: &'a Row, col: &str) -> Result<&'a str> {
    row.get(col)
        .map(String::as_str)
        .ok_or_else(|| anyhow!("no column {col}"))
}

fn num(row: &Row, col: &str) -> Result<f64> {
    let s = text(row, col)?;
    match s {
        "nan" | "NaN" => Ok(f64::NAN),
        _ => s.parse().map_err(|_| anyhow!("{col}: not a number: {s}")),
    }
}

/// The project's law for a YADE `CapillarType`.
fn yade_law(name: &str) -> Result<Box<dyn BridgeLaw>> {
    Ok(match name {
        "Willett_numeric" => Box::new(WillettNumeric),
        "Willett_analytic" => Box::new(WillettAnalytic),
        "Weigert" => Box::new(Weigert),
        "Rabinovich" => Box::new(Rabinovich),
        "Lambert" => Box::new(Lambert),
        "Soulie" => Box::new(Soulie),
        other => bail!("unknown YADE CapillarType {other}"),
    })
}

/// The input a peer used for a row: equal spheres, its recorded gap, volume and angle.
fn input(row: &Row, gap_col: &str) -> Result<BridgeInput> {
    Ok(BridgeInput::equal(
        num(row, "radius")?,
        num(row, gap_col)?,
        num(row, "bridge_volume")?,
        num(row, "theta_rad")?,
        num(row, "surface_tension")?,
    ))
}

/// YADE double pair curves, one result per law (relative force error), and the sCrit
/// comparison over all rows.
pub fn yade_pairs(root: &Path) -> Result<(Vec<CaseResult>, CaseResult)> {
    let mut by_law: BTreeMap<String, CaseResult> = BTreeMap::new();
    let mut scrit = CaseResult::new("sCrit");
    for row in rows(root, "yade/capillary_pairs/forces.csv")? {
        let law_name = text(&row, "law")?.to_string();
        let law = yade_law(&law_name)?;
        let inp = input(&row, "gap")?;
        let at = || {
            format!(
                "V*={} theta={} deg s={:.3e} m",
                row["v_star"], row["theta_deg"], inp.gap
            )
        };
        let r = by_law
            .entry(law_name.clone())
            .or_insert_with(|| CaseResult::new(&law_name));
        let f_yade = num(&row, "force")?;
        match (text(&row, "bridge")?, law.evaluate(&inp)) {
            ("1", Ok(BridgeOutcome::Bridge(b))) => {
                let rel = (b.force - f_yade).abs() / f_yade.abs();
                if !within(rel, YADE_REL_TOL) {
                    r.failures.push(format!("{law_name} {}: rel {rel:.3e}", at()));
                }
                r.record(rel, at);
            }
            ("1", Ok(BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain))) if f_yade.is_nan() => {
                r.rows += 1
            }
            ("0", Ok(BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture))) => r.rows += 1,
            (b, o) => r.failures.push(format!(
                "{law_name} {}: YADE bridge={b} F={f_yade:e}, project {o:?}",
                at()
            )),
        }
        match law.rupture_gap(&inp) {
            Ok(Some(s_c)) => {
                let yade = num(&row, "s_crit")?;
                let rel = (s_c - yade).abs() / yade;
                if !within(rel, RUPTURE_REL_TOL) {
                    scrit.failures.push(format!("{law_name} {}: rel {rel:.3e}", at()));
                }
                scrit.record(rel, || format!("{law_name} {}", at()));
            }
            other => scrit
                .failures
                .push(format!("{law_name} {}: project rupture gap {other:?}", at())),
        }
    }
    Ok((by_law.into_values().collect(), scrit))
}

/// A LIGGGHTS pair data set against the project's law (relative force error).
pub fn liggghts_pairs(root: &Path, rel: &str, law: &dyn BridgeLaw) -> Result<CaseResult> {
    let mut r = CaseResult::new(law.name());
    for row in rows(root, rel)? {
        let inp = input(&row, "gap")?;
        let at = || format!("content={} s={:.3e} m", row["liquid_content"], inp.gap);
        let f_peer = num(&row, "force")?;
        match (text(&row, "bridge")?, law.evaluate(&inp)) {
            ("1", Ok(BridgeOutcome::Bridge(b))) => {
                let rel = (b.force - f_peer).abs() / f_peer.abs();
                if !within(rel, LIGGGHTS_REL_TOL) {
                    r.failures.push(format!("{}: rel {rel:.3e}", at()));
                }
                r.record(rel, at);
            }
            ("0", Ok(BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture))) => r.rows += 1,
            (b, o) => r.failures.push(format!(
                "{}: LIGGGHTS bridge={b} F={f_peer:e}, project {o:?}",
                at()
            )),
        }
    }
    Ok(r)
}

/// Parameters line `# mass=.. kn_pair=.. cn_pair=..` of a collision file.
fn collision_params(root: &Path, rel: &str) -> Result<BTreeMap<String, f64>> {
    let path = root.join("reference-data").join(rel);
    let text = std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let first = text.lines().next().ok_or_else(|| anyhow!("{rel}: empty"))?;
    first
        .trim_start_matches('#')
        .split_whitespace()
        .map(|kv| {
            let (k, v) = kv
                .split_once('=')
                .ok_or_else(|| anyhow!("{rel}: not k=v: {kv}"))?;
            Ok((
                k.to_string(),
                v.parse().map_err(|_| anyhow!("{rel}: {k}: not a number: {v}"))?,
            ))
        })
        .collect()
}

/// One peer's head-on collision against the analytic damped oscillator.
#[derive(Debug, Clone)]
pub struct CollisionResult {
    /// Data set.
    pub case: String,
    /// Steps in contact compared (until the analytic force reaches zero).
    pub steps: usize,
    /// Largest |overlap - analytic| / (v / w_d).
    pub overlap_error: f64,
    /// The peer's restitution coefficient.
    pub restitution: f64,
    /// The analytic restitution with the force clipped at zero.
    pub restitution_exact: f64,
}

/// Both collision cases: the largest relative difference of mass, K and C between the
/// peers, and each trajectory against the analytic oscillator (overlap
/// x(t) = (v/w_d) exp(-zeta w0 t) sin(w_d t) while k x + c x' > 0; restitution from the
/// clipped solution, t* by bisection).
pub fn collisions(root: &Path) -> Result<(f64, Vec<CollisionResult>)> {
    const Y: &str = "yade/collision_viscel/collision.csv";
    const L: &str = "liggghts/collision_hooke/collision.csv";
    let y = collision_params(root, Y)?;
    let l = collision_params(root, L)?;
    let mut param_diff = 0.0f64;
    for k in ["mass", "kn_pair", "cn_pair"] {
        let (a, b) = (
            *y.get(k).ok_or_else(|| anyhow!("{Y}: no {k}"))?,
            *l.get(k).ok_or_else(|| anyhow!("{L}: no {k}"))?,
        );
        param_diff = param_diff.max((a - b).abs() / b);
    }
    let (m, k, c) = (l["mass"], l["kn_pair"], l["cn_pair"]);
    let m_eff = m / 2.0;
    let w0 = (k / m_eff).sqrt();
    let zeta = c / (2.0 * (k * m_eff).sqrt());
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let mut results = Vec::new();
    for path in [L, Y] {
        let data = rows(root, path)?;
        let first = data.first().ok_or_else(|| anyhow!("{path}: no rows"))?;
        let v = num(first, "v1")? - num(first, "v2")?;
        let state = |t: f64| {
            let x = v / wd * (-zeta * w0 * t).exp() * (wd * t).sin();
            let xd = v * (-zeta * w0 * t).exp() * ((wd * t).cos() - zeta * w0 / wd * (wd * t).sin());
            (x, xd)
        };
        let (mut worst, mut steps) = (0.0f64, 0);
        for r in &data {
            let t = num(r, "time")?;
            let (x, xd) = state(t);
            if t > 0.0 && k * x + c * xd <= 0.0 {
                break;
            }
            let e = (num(r, "overlap")? - x).abs() / (v / wd);
            worst = if e.is_nan() { f64::NAN } else { worst.max(e) };
            steps += 1;
        }
        let last = data.last().ok_or_else(|| anyhow!("{path}: no rows"))?;
        let restitution = (num(last, "v2")? - num(last, "v1")?) / v;
        let (mut a, mut b) = (0.5 * std::f64::consts::PI / wd, std::f64::consts::PI / wd);
        for _ in 0..200 {
            let mid = 0.5 * (a + b);
            let (x, xd) = state(mid);
            if k * x + c * xd > 0.0 {
                a = mid;
            } else {
                b = mid;
            }
        }
        results.push(CollisionResult {
            case: path.to_string(),
            steps,
            overlap_error: worst,
            restitution,
            restitution_exact: -state(a).1 / v,
        });
    }
    Ok((param_diff, results))
}

/// Rows per law of `yade/capillary_pairs` (4 volumes x 2 angles x 44 gaps; the case
/// definition in `reference-data/README.md`).
pub const YADE_PAIR_ROWS_PER_LAW: usize = 4 * 2 * 44;
/// Rows of each LIGGGHTS pair case (4 liquid contents x 44 gaps).
pub const LIGGGHTS_ROWS: usize = 4 * 44;
/// Rows of `yade/capillary_hard` (6 laws x 4 volumes x 2 angles x 8 gaps, less the rows
/// after each rupture, plus the 7-gap Weigert curve outside its domain).
pub const HARD_ROWS: usize = 391;

fn fmt_case_rows(results: &[CaseResult], unit: &str) -> String {
    let mut md = String::new();
    for r in results {
        md.push_str(&format!(
            "| {} | {} | {}{unit} | {} | {} |\n",
            r.case,
            r.rows,
            if r.worst == 0.0 {
                "0".to_string()
            } else {
                format!("{:.2e}", r.worst)
            },
            r.place(),
            if r.failures.is_empty() { "pass" } else { "**FAIL**" }
        ));
    }
    md
}

fn detail(r: &CaseResult, unit: &str) -> String {
    let mut d = if r.worst == 0.0 {
        format!("{} rows, bitwise equal everywhere", r.rows)
    } else {
        format!("{} rows, largest {:.2e}{unit} at {}", r.rows, r.worst, r.worst_at)
    };
    if r.outside_fit > 0 {
        d.push_str(&format!(
            "; {} rows where the peer's force rises with the gap (its fit extrapolated) refused as \
             outside the law's domain",
            r.outside_fit
        ));
    }
    if !r.failures.is_empty() {
        d.push_str(&format!(
            "; {} failures: {}",
            r.failures.len(),
            r.failures.iter().take(3).cloned().collect::<Vec<_>>().join("; ")
        ));
    }
    d
}

/// YADE force-gap curves at V* = 1e-3, theta 0 for a few laws, YADE against the project,
/// as a CSV and an SVG in `out/peers/`.
fn yade_plot(root: &Path, out: &Path) -> Result<()> {
    const LAWS: [&str; 4] = ["Willett_analytic", "Weigert", "Rabinovich", "Soulie"];
    let mut table = Table::new(&["law_index", "gap", "force_yade", "force_caking"]);
    let mut curves = Vec::new();
    for (i, name) in LAWS.iter().enumerate() {
        let law = yade_law(name)?;
        let (mut yade, mut ours) = (Vec::new(), Vec::new());
        for row in rows(root, "yade/capillary_pairs/forces.csv")? {
            if row["law"] != *name
                || row["v_star"] != "0.001"
                || row["theta_deg"] != "0.0"
                || row["bridge"] != "1"
            {
                continue;
            }
            let inp = input(&row, "gap")?;
            let f = law.evaluate(&inp).map(|o| o.force()).unwrap_or(f64::NAN);
            let fy = num(&row, "force")?;
            table.push(vec![i as f64, inp.gap, fy, f]);
            yade.push((inp.gap / inp.radius1, fy));
            ours.push((inp.gap / inp.radius1, f));
        }
        if yade.is_empty() {
            bail!("no YADE rows for {name} at V* = 0.001, theta 0");
        }
        curves.push(Curve {
            label: format!("{name} (YADE)"),
            points: yade,
            dashed: false,
            colour: i,
        });
        curves.push(Curve {
            label: format!("{name} (caking)"),
            points: ours,
            dashed: true,
            colour: i,
        });
    }
    table.write_csv(&out.join("peers/yade_pairs.csv"))?;
    plot::line_plot(
        &out.join("peers/yade_pairs.svg"),
        &PlotSpec {
            title: "YADE 2023.02a pair curves vs caking, V* = 1e-3, theta = 0",
            x_label: "gap s / R",
            y_label: "capillary force [N]",
            x_log: true,
            y_log: true,
        },
        &curves,
    )
}

/// Adds the "Peer codes" checks and section to `report`, writing `out/peers/`; the REV
/// tensile comparison runs caking's engine six times (~15 s on one thread).
pub fn peer_section(root: &Path, out: &Path, report: &mut Report) -> Result<()> {
    peer_section_with(root, out, report, true)
}

/// As [`peer_section`], the REV tensile comparison only when `rev` (the unit test leaves
/// it to `tests/peer_engine.rs`, which asserts it).
pub fn peer_section_with(root: &Path, out: &Path, report: &mut Report, rev: bool) -> Result<()> {
    eprintln!("[validate] peer codes (committed reference-data)");
    let (pairs, scrit) = yade_pairs(root)?;
    let hard = yade_hard(root)?;
    let easo = liggghts_pairs(root, "liggghts/easo_pairs/forces.csv", &Easo)?;
    let washino = liggghts_pairs(root, "liggghts/washino_pairs/forces.csv", &Washino)?;

    let mut checks = Vec::new();
    for r in &pairs {
        checks.push(Check::new(
            format!(
                "YADE pairs, {}: force at YADE's inputs, rel. tol. {YADE_REL_TOL:.0e}",
                r.case
            ),
            r.failures.is_empty() && r.rows == YADE_PAIR_ROWS_PER_LAW,
            detail(r, ""),
        ));
    }
    checks.push(Check::new(
        format!("YADE sCrit vs the project's Willett rupture rule, rel. tol. {RUPTURE_REL_TOL:.0e}"),
        scrit.failures.is_empty() && scrit.rows == 6 * YADE_PAIR_ROWS_PER_LAW,
        detail(&scrit, ""),
    ));
    for r in &hard {
        checks.push(Check::new(
            format!(
                "yade-mpfr150, {}: f64 force within {HARD_ULPS_PER_COND} x (1 + cond) ulps",
                r.case
            ),
            r.failures.is_empty(),
            detail(r, " ulps/(1+cond)"),
        ));
    }
    let hard_rows: usize = hard.iter().map(|r| r.rows).sum();
    checks.push(Check::new(
        "yade-mpfr150: every hard case compared",
        hard_rows == HARD_ROWS,
        format!("{hard_rows} of {HARD_ROWS} rows"),
    ));
    for (r, name) in [(&easo, "easo"), (&washino, "washino")] {
        checks.push(Check::new(
            format!("LIGGGHTS {name} pairs: force at LIGGGHTS's inputs, rel. tol. {LIGGGHTS_REL_TOL:.0e}"),
            r.failures.is_empty() && r.rows == LIGGGHTS_ROWS,
            detail(r, ""),
        ));
    }
    let (param_diff, colls) = collisions(root)?;
    checks.push(Check::new(
        "YADE and LIGGGHTS collisions pose the same problem (mass, K, C within 1e-13)",
        param_diff < 1e-13,
        format!("largest relative difference {param_diff:.2e}"),
    ));
    for cr in &colls {
        let e_rel = (cr.restitution - cr.restitution_exact).abs() / cr.restitution_exact;
        checks.push(Check::new(
            format!(
                "{}: overlap within {COLLISION_OVERLAP_TOL:.0e} of v/w_d of the analytic oscillator, \
                 restitution within {COLLISION_RESTITUTION_TOL:.0e}",
                cr.case
            ),
            cr.steps > 400 && cr.overlap_error <= COLLISION_OVERLAP_TOL && e_rel <= COLLISION_RESTITUTION_TOL,
            format!(
                "{} steps in contact, overlap error {:.2e}, restitution {:.6} vs {:.6} (rel {e_rel:.2e})",
                cr.steps, cr.overlap_error, cr.restitution, cr.restitution_exact
            ),
        ));
    }
    report.checks(checks);
    let mut checks_after = Vec::new();

    yade_plot(root, out)?;

    let mut md: String = String::from(
        "The project's closed-form laws evaluated at the inputs each peer recorded (its gap, \
         its radians, the bridge volume it used) and compared with the peer's force; data \
         committed in `reference-data/` (see its README for how each case was produced). The \
         same comparisons are asserted by `cargo test -p caking-validation --test peer_pairs`.\n\n\
         ### YADE 2023.02a, double (`yade/capillary_pairs`)\n\n\
         Six `CapillarType`s x V* in {1e-5, 1e-3, 1e-2, 5e-2} x theta in {0, 20} deg x 44 gaps \
         (the last past rupture, where the project must say \"beyond rupture\").\n\n",
    );
    md.push_str(&format!(
        "Tolerance: relative {YADE_REL_TOL:.0e} on the force (same formula in f64 on both sides); \
         {RUPTURE_REL_TOL:.0e} on sCrit.\n\n| law | rows | largest rel. error | at | result |\n|---|---|---|---|---|\n"
    ));
    md.push_str(&fmt_case_rows(&pairs, ""));
    md.push_str(&fmt_case_rows(std::slice::from_ref(&scrit), ""));
    md.push_str(
        "\n![YADE pair curves](peers/yade_pairs.svg)\n\nSolid: YADE; dashed: caking (they lie on \
         top of each other). Series: `peers/yade_pairs.csv` (law_index into Willett_analytic, \
         Weigert, Rabinovich, Soulie).\n\n\
         ### YADE 2023.02a, 150-bit MPFR (`yade/capillary_hard`)\n\n\
         Hard points (gaps 1e-12 .. 1e-3 R and 0.5 .. 1.001 s_c, V* 1e-9 .. 1e-2, Weigert at \
         V* = 0.3 outside its domain): the project's f64 force against the ~45-digit value, in \
         ulps, divided by (1 + cond) where cond = sum |d ln F / d ln p| over the inputs.\n\n",
    );
    md.push_str(&format!(
        "Tolerance: {HARD_ULPS_PER_COND} ulps per (1 + cond).\n\n| law | rows | largest ulps / (1 + cond) | at | result |\n|---|---|---|---|---|\n"
    ));
    md.push_str(&fmt_case_rows(&hard, ""));
    md.push_str(&format!(
        "\n### LIGGGHTS 3.8.0 (`liggghts/easo_pairs`, `liggghts/washino_pairs`)\n\n\
         `easo/capillary/viscous` and `washino/capillary/viscous` in cgs, converted to SI, 4 \
         liquid contents x 44 gaps. Tolerance: relative {LIGGGHTS_REL_TOL:.0e}.\n\n\
         | law | rows | largest rel. error | at | result |\n|---|---|---|---|---|\n"
    ));
    md.push_str(&fmt_case_rows(&[easo, washino], ""));
    md.push_str(&format!(
        "\n### Head-on collision (`yade/collision_viscel`, `liggghts/collision_hooke`)\n\n\
         Two free spheres, linear spring-dashpot K = 100 N/m, restitution 0.5 unclipped, \
         dt = 1e-10 s. Both peers' mass, K and C agree to {param_diff:.1e}. Each trajectory \
         against the analytic damped oscillator until its force reaches zero; tolerances \
         {COLLISION_OVERLAP_TOL:.0e} of v/w_d on the overlap and {COLLISION_RESTITUTION_TOL:.0e} \
         relative on the restitution (time discretisation, w0 dt = 0.0052).\n\n\
         | peer | steps in contact | largest overlap error / (v/w_d) | restitution | analytic (clipped) | result |\n\
         |---|---|---|---|---|---|\n"
    ));
    for cr in &colls {
        let e_rel = (cr.restitution - cr.restitution_exact).abs() / cr.restitution_exact;
        let ok =
            cr.steps > 400 && cr.overlap_error <= COLLISION_OVERLAP_TOL && e_rel <= COLLISION_RESTITUTION_TOL;
        md.push_str(&format!(
            "| {} | {} | {:.2e} | {:.6} | {:.6} | {} |\n",
            cr.case,
            cr.steps,
            cr.overlap_error,
            cr.restitution,
            cr.restitution_exact,
            if ok { "pass" } else { "**FAIL**" }
        ));
    }
    engine_sections(root, out, &mut md, &mut checks_after)?;
    if rev {
        rev_section(root, out, &mut md, &mut checks_after)?;
    }
    report.checks(checks_after);
    report.section("Peer codes: YADE and LIGGGHTS", &md);
    Ok(())
}

/// caking's engine in the REV tensile test against both peers, appended to the peer
/// section's markdown (checks into `checks`).
fn rev_section(root: &Path, out: &Path, md: &mut String, checks: &mut Vec<Check>) -> Result<()> {
    let t = std::time::Instant::now();
    let revs = rev::revs(root)?;
    rev::plot_revs(out, &revs)?;
    md.push_str(
        "\n### REV tensile test in all three engines (`liggghts/rev_tensile`, `yade/rev_tensile`)\n\n\
         One caking-packing packing per seed (1, 2, 3: 600 equal spheres, R = 2.285 um, porosity \
         0.38, periodic x y, open z), exported with caking-packing's LIGGGHTS and YADE exporters; \
         radii x 1.0015 in every engine (the relaxed packing has no touching pair; YADE forms \
         bridges only on contact); frictionless linear spring-dashpot K = 100 N/m, zeta 0.3; \
         bottom layer (centres within 2.5 R) still, top layer still for 1000 steps then pulled \
         at 0.1 m/s for 3000 steps, dt = 3e-9 s; stress = layer reaction / (L_x L_y), mean of \
         top and bottom, moving average over 5 samples (250 steps). Matched rules: LIGGGHTS \
         washino with bridges on every pair within 0.3 R (V^(1/3) = 0.3 R) against caking's \
         Washino formed by condensation within 0.3 R, its force while overlapping set to \
         washino's A11 value 2 pi R_eff gamma; YADE Willett numeric formed on contact against \
         caking's WillettNumeric on contact, no capillary force while overlapping (YADE's rule). \
         Not matched: LIGGGHTS's washino is stateless and bridges pairs that come within 0.3 R \
         later; caking's condensation does not. Tolerance from the seed-to-seed scatter: the \
         mean peak stresses within the larger sample standard deviation over seeds, and the \
         mean RMS difference of the curves within the peer's own mean RMS difference between \
         seeds. Many-body trajectories are chaotic, so only statistics are compared; the \
         paired (same-packing) peak differences are listed for what they show.\n\n\
         | peer | caking law | peak per seed, caking / peer [kPa] | mean caking [kPa] | mean peer [kPa] | tol. [kPa] | curve RMS diff. / scatter [kPa] | result |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for c in &revs {
        let per_seed: Vec<String> = c
            .peaks
            .iter()
            .map(|(s, a, b)| {
                format!(
                    "{s}: {:.2} / {:.2} ({:+.1} %)",
                    a * 1e-3,
                    b * 1e-3,
                    100.0 * (a - b) / b
                )
            })
            .collect();
        md.push_str(&format!(
            "| {} | {} | {} | {:.2} +- {:.2} | {:.2} +- {:.2} | {:.2} | {:.2} / {:.2} | {} |\n",
            c.case,
            c.law,
            per_seed.join("; "),
            c.caking.0 * 1e-3,
            c.caking.1 * 1e-3,
            c.peer.0 * 1e-3,
            c.peer.1 * 1e-3,
            c.peak_tolerance * 1e-3,
            c.curve_difference * 1e-3,
            c.curve_scatter * 1e-3,
            if c.passes() { "pass" } else { "**FAIL**" }
        ));
        checks.push(Check::new(
            format!(
                "REV tensile, caking {} vs {}: mean peak within the seed-to-seed scatter, curves within the peer's seed-to-seed curve scatter",
                c.law, c.case
            ),
            c.passes(),
            format!(
                "mean peak {:.4e} vs {:.4e} Pa (tol {:.2e}); curve RMS difference {:.3e} vs scatter {:.3e} Pa",
                c.caking.0, c.peer.0, c.peak_tolerance, c.curve_difference, c.curve_scatter
            ),
        ));
    }
    if let Some(y) = revs.iter().find(|c| !c.first_bridges.is_empty()) {
        let counts: Vec<String> = y
            .first_bridges
            .iter()
            .map(|(s, a, b)| format!("seed {s}: {a} / {b}"))
            .collect();
        let ok = y.first_bridges.len() == rev::SEEDS.len()
            && y.first_bridges
                .iter()
                .all(|&(_, a, b)| ((a - b).abs() as f64) <= 0.01 * b as f64);
        md.push_str(&format!(
            "\nBridges formed on contact, caking / YADE, 50 steps in: {} (within 1 %: {}).\n",
            counts.join(", "),
            if ok { "pass" } else { "**FAIL**" }
        ));
        checks.push(Check::new(
            "REV tensile: caking and YADE form the same bridges on contact (counts within 1 % at step 50)",
            ok,
            counts.join(", "),
        ));
    }
    md.push_str(&format!(
        "\n![REV vs LIGGGHTS](peers/rev_liggghts.svg)\n\n![REV vs YADE](peers/rev_yade.svg)\n\n\
         Solid: peer; dashed: caking; one colour per seed. Series: `peers/rev_liggghts.csv`, \
         `peers/rev_yade.csv`. caking's six runs took {:.1} s here.\n",
        t.elapsed().as_secs_f64()
    ));
    Ok(())
}

/// caking's own engine on the collision and on the bridged-pair pull, appended to the peer
/// section's markdown (checks into `checks`).
fn engine_sections(root: &Path, out: &Path, md: &mut String, checks: &mut Vec<Check>) -> Result<()> {
    let (_, engine) = engine::collision_against_peers(root)?;
    md.push_str(
        "\n### caking's engine in the head-on collision\n\n\
         The same collision run through caking's `Simulation` (velocity Verlet, dashpot at the \
         half-step velocity), with the peers' recorded mass, K and C; the normal force clipped at \
         zero as both peers do (a wrapper of the engine's `LinearSpringDashpot`), and separately \
         the engine's own unclipped law against the analytic oscillator. Against LIGGGHTS (same \
         integrator, same contact rule) the issue's 1e-6 applies. YADE's leapfrog is the same \
         scheme here, but YADE counts zero overlap as contact, so it alone applies the dashpot \
         at t = 0: its restitution differs by 2 C dt / m to first order, which is checked.\n\n\
         | compared | rows | largest overlap error / (v/w_d) | tol. | restitution caking | reference | rel. diff. | tol. | result |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for c in &engine {
        md.push_str(&format!(
            "| {} | {} | {:.2e} | {:.0e} | {:.9} | {:.9} | {:.2e} | {:.0e} | {} |\n",
            c.case,
            c.rows,
            c.overlap_error,
            c.tolerance,
            c.restitution,
            c.restitution_reference,
            c.restitution_error(),
            c.restitution_tolerance,
            if c.passes() { "pass" } else { "**FAIL**" }
        ));
        checks.push(Check::new(
            format!(
                "{}: overlap within {:.0e} of v/w_d, restitution within {:.0e}",
                c.case, c.tolerance, c.restitution_tolerance
            ),
            c.passes(),
            format!(
                "{} rows, overlap error {:.2e}, restitution {:.9} vs {:.9}",
                c.rows, c.overlap_error, c.restitution, c.restitution_reference
            ),
        ));
    }
    if let Some(y) = engine.get(1) {
        let predicted = y.expected_restitution_difference.unwrap_or(f64::NAN);
        let measured = y.restitution_error();
        let ok = ((measured - predicted) / predicted).abs() < 2e-2;
        md.push_str(&format!(
            "\nYADE's restitution differs from caking's by {measured:.4e}; predicted by its extra dashpot \
             step, 2 C dt / m = {predicted:.4e} (within 2 %: {}).\n",
            if ok { "pass" } else { "**FAIL**" }
        ));
        checks.push(Check::new(
            "caking vs YADE collision: restitution difference is YADE's extra dashpot step, 2 C dt / m, within 2 %",
            ok,
            format!("measured {measured:.4e}, predicted {predicted:.4e}"),
        ));
    }

    let pulls = pull::pulls(root)?;
    pull::plot_pulls(out, &pulls)?;
    md.push_str(&format!(
        "\n### A bridged pair pulled apart in all three engines (`liggghts/pull_washino`, `yade/pull_willett`)\n\n\
         Two equal spheres (R = 2.285 um, V/V_p = 1e-3, theta 0, gamma = 0.07197 N/m, undamped \
         contact K = 100 N/m) start overlapping by 1e-3 of 2R; one is held still, the other is \
         driven away at 0.1 m/s (dt = 1e-9 s) through rupture, kinematically in all three \
         engines and without viscous bridge force: a quasi-static pull with no dynamics, so the \
         engines must agree at the same step up to the rounding of the moving position. caking \
         runs the same law (`washino` against LIGGGHTS, `willett-numeric` against YADE), bridges \
         formed on contact. Tolerance: relative {:.0e} on the force at every positive gap (the \
         gaps agree within {:.0e} m), and the bridge breaks at the same sampled step.\n\n\
         | peer | law | rows s > 0 | largest rel. force error | at | gap mismatch [m] | peer rupture bracket [m] | caking rupture (every step) [m] | result |\n\
         |---|---|---|---|---|---|---|---|---|\n",
        pull::PULL_REL_TOL,
        pull::PULL_GAP_TOL
    ));
    for c in &pulls {
        let bracket_ok = c.peer_rupture.0 < c.caking_rupture.1
            && c.caking_rupture.1 <= c.peer_rupture.1 + pull::PULL_GAP_TOL;
        let ok = c.passes() && bracket_ok;
        md.push_str(&format!(
            "| {} | {} | {} | {:.2e} | {} | {:.1e} | ({:.5e}, {:.5e}] | ({:.5e}, {:.5e}] | {} |\n",
            c.case,
            c.law,
            c.rows,
            c.worst,
            c.worst_at,
            c.gap_mismatch,
            c.peer_rupture.0,
            c.peer_rupture.1,
            c.caking_rupture.0,
            c.caking_rupture.1,
            if ok { "pass" } else { "**FAIL**" }
        ));
        checks.push(Check::new(
            format!(
                "pull, caking {} vs {}: force within {:.0e} at every positive gap, rupture at the same step",
                c.law,
                c.case,
                pull::PULL_REL_TOL
            ),
            ok,
            format!(
                "{} rows, largest {:.2e} at {}, gap mismatch {:.1e} m, {} failures",
                c.rows,
                c.worst,
                c.worst_at,
                c.gap_mismatch,
                c.failures.len()
            ),
        ));
    }
    if let Some(l) = pulls.first() {
        md.push_str(&format!(
            "\nWhile the spheres overlap, LIGGGHTS's washino switches to Rabinovich et al. 2005 eq. A11, \
             2 pi R_eff gamma cos(theta) (1 - s sqrt(pi R_eff / 2V)) (its rows match that rule plus the \
             spring to {:.1e}); caking keeps the law's value at s = 0, whose limit is larger (LIGGGHTS's \
             force jumps at contact), so over the {} overlapping rows the two differ by up to {:.0} %. \
             YADE applies no capillary force while overlapping. Those rows are therefore not compared.\n\n\
             ![pull](peers/pull.svg)\n\nSolid: peers; dashed: caking. Series: `peers/pull.csv` \
             (case_index 0 LIGGGHTS washino, 1 YADE Willett numeric).\n",
            l.contact_rule_error,
            l.contact_rows,
            100.0 * l.contact_caking_difference
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn peer_section_passes_on_the_committed_data_and_writes_its_plot() {
        let root = crate::workspace_root();
        let out = std::env::temp_dir().join(format!("caking-peers-{}", std::process::id()));
        let mut report = Report::default();
        peer_section_with(&root, &out, &mut report, false).expect("peer section");
        assert_eq!(report.failures(), 0, "peer checks failed");
        assert!(out.join("peers/yade_pairs.svg").is_file());
        assert!(out.join("peers/yade_pairs.csv").is_file());
        // CAKING_KEEP_PEERS=1 keeps the written files for a look at the plot.
        if std::env::var_os("CAKING_KEEP_PEERS").is_none() {
            let _ = std::fs::remove_dir_all(&out);
        }
    }
}
