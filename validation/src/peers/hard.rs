//! The yade-mpfr150 hard cases (150-bit MPFR references at tiny volumes, near contact and
//! near rupture) against the project's laws, in ulps per unit of the formula's condition
//! number.

use std::collections::{BTreeMap, BTreeSet};

use anyhow::Result;
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, NoBridgeReason};

use super::{input, num, rows, text, within, yade_law, CaseResult, Row, HARD_ULPS_PER_COND};
use std::path::Path;

/// Units in the last place of `x`.
fn ulp(x: f64) -> f64 {
    let x = x.abs();
    if x == 0.0 {
        return f64::from_bits(1);
    }
    f64::from_bits(x.to_bits() + 1) - x
}

/// Error in ulps of the reference hi + lo ulp(hi).
fn ulps_error(project: f64, hi: f64, lo_ulps: f64) -> f64 {
    if hi == 0.0 {
        return if project == 0.0 { 0.0 } else { f64::INFINITY };
    }
    ((project - hi) / ulp(hi) - lo_ulps).abs()
}

fn field(i: &mut BridgeInput, p: usize) -> &mut f64 {
    match p {
        0 => &mut i.gap,
        1 => &mut i.volume,
        2 => &mut i.radius1,
        3 => &mut i.surface_tension,
        _ => &mut i.contact_angle,
    }
}

/// Sum over the inputs of |d ln F / d ln p| by central differences (relative step 1e-6),
/// one-sided where a step crosses rupture; infinite where both steps leave the domain.
fn condition_number(law: &dyn BridgeLaw, input: &BridgeInput, f0: f64) -> f64 {
    let h = 1e-6;
    let force = |i: BridgeInput| law.evaluate(&i).map(|o| o.force()).unwrap_or(f64::NAN);
    let mut cond = 0.0;
    for p in 0..5 {
        let (mut lo, mut hi) = (*input, *input);
        let v = *field(&mut lo, p);
        if v == 0.0 || f0 == 0.0 {
            continue;
        }
        *field(&mut lo, p) = v * (1.0 - h);
        *field(&mut hi, p) = v * (1.0 + h);
        if p == 2 {
            lo.radius2 = lo.radius1;
            hi.radius2 = hi.radius1;
        }
        let (fl, fh) = (force(lo), force(hi));
        cond += if fl > 0.0 && fh > 0.0 {
            ((fh.ln() - fl.ln()) / (2.0 * h)).abs()
        } else if fl > 0.0 {
            ((f0.ln() - fl.ln()) / h).abs()
        } else if fh > 0.0 {
            ((fh.ln() - f0.ln()) / h).abs()
        } else {
            return f64::INFINITY;
        };
    }
    cond
}

/// yade-mpfr150 hard cases, one result per law; `worst` is ulps / (1 + cond) (the bound is
/// `HARD_ULPS_PER_COND`), `worst_at` also gives the raw ulps and cond.
pub fn yade_hard(root: &Path) -> Result<Vec<CaseResult>> {
    let mut by_law: BTreeMap<String, CaseResult> = BTreeMap::new();
    let all = rows(root, "yade/capillary_hard/forces.csv")?;
    let rising = rising_with_the_gap(&all)?;
    for row in all {
        let law_name = text(&row, "law")?.to_string();
        let law = yade_law(&law_name)?;
        let inp = input(&row, "gap_f64")?;
        let place = format!(
            "V*={} theta={} gap {}",
            row["v_star"], row["theta_deg"], row["gap_spec"]
        );
        let r = by_law
            .entry(law_name.clone())
            .or_insert_with(|| CaseResult::new(&law_name));
        match (text(&row, "bridge")?, law.evaluate(&inp)) {
            ("1", Ok(BridgeOutcome::Bridge(b))) => {
                let e = ulps_error(b.force, num(&row, "force_f64")?, num(&row, "force_lo_ulps")?);
                let cond = condition_number(law.as_ref(), &inp, b.force);
                let ratio = e / (1.0 + cond);
                if !cond.is_finite() || !within(ratio, HARD_ULPS_PER_COND) {
                    r.failures
                        .push(format!("{place}: {e:.1} ulps, condition number {cond:.2}"));
                }
                r.record(ratio, || {
                    format!("{place}: {e:.2} ulps, condition number {cond:.2}")
                });
            }
            ("1", Ok(BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain)))
                if num(&row, "force")?.is_nan() =>
            {
                r.rows += 1
            }
            // Where YADE's own force rises as the gap opens, its formula is extrapolated past
            // the data it was fitted to (Willett numeric at V* = 1e-9: zero at contact, 0.66
            // x 2 pi R gamma near rupture): the project refuses the whole (V*, theta) case.
            ("1", Ok(BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain)))
                if rising.contains(&hard_case(&row)?) =>
            {
                r.rows += 1;
                r.outside_fit += 1;
            }
            ("0", Ok(BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture))) => r.rows += 1,
            (b, o) => r.failures.push(format!(
                "{place}: YADE bridge={b} F={}, project {o:?}",
                row["force"]
            )),
        }
    }
    Ok(by_law.into_values().collect())
}

/// The (law, V*, theta) of a hard-case row.
fn hard_case(row: &Row) -> Result<(String, String, String)> {
    Ok((
        text(row, "law")?.to_string(),
        text(row, "v_star")?.to_string(),
        text(row, "theta_deg")?.to_string(),
    ))
}

/// The hard cases (law, V*, theta) whose YADE force (f64) rises anywhere as the gap opens
/// among the rows where YADE has a bridge: a capillary force at fixed volume falls with the
/// gap (physics.md section 3), so a rise is the formula outside its fit.
fn rising_with_the_gap(rows: &[Row]) -> Result<BTreeSet<(String, String, String)>> {
    let mut cases: BTreeMap<(String, String, String), Vec<(f64, f64)>> = BTreeMap::new();
    for row in rows
        .iter()
        .filter(|r| r.get("bridge").map(String::as_str) == Some("1"))
    {
        cases
            .entry(hard_case(row)?)
            .or_default()
            .push((num(row, "gap_f64")?, num(row, "force_f64")?));
    }
    Ok(cases
        .into_iter()
        .filter_map(|(case, mut points)| {
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            points.windows(2).any(|w| w[1].1 > w[0].1).then_some(case)
        })
        .collect())
}
