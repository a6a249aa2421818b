//! Properties of every bridge law over its domain (proptest): wherever a law answers with a
//! bridge, its force is finite, positive and below the bound of a liquid bridge; a law never
//! answers a bridge with a zero force; the closed forms give a bridge everywhere below their
//! rupture gap within their fits' data (except where a formula is undefined: Weigert, Willett
//! numeric outside its fit's range); and the force falls as the gap opens for the laws that
//! promise it; and the same for every law's prepared form (the engine's per-bridge entry
//! point), which must also agree with its law.

use std::f64::consts::PI;

use caking_capillary::closed_form::{willett_numeric_in_range, MAX_FORCE_OVER_2PI_R_GAMMA};
use caking_capillary::law::AnyLaw;
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, LawKind, NoBridgeReason};
use proptest::prelude::*;

/// Water at 25 C [N/m].
const GAMMA: f64 = 0.07197;

/// The bound of every law's force: twice 2 pi R gamma, the exact bridge's largest force
/// (physics.md section 3; the closed forms' constant says why twice).
fn bound(input: &BridgeInput) -> f64 {
    MAX_FORCE_OVER_2PI_R_GAMMA * 2.0 * PI * input.effective_radius() * input.surface_tension
}

/// Laws whose force falls as the gap opens at a fixed volume (seed figure 3 for the toroidal
/// model and the exact bridge; the closed forms are decreasing functions of s/sqrt(V/R) or
/// of exp(a s) with a < 0). Weigert is left out: its filling angle comes from the volume
/// through Ca = 1 + 6 s/(2R), so its force need not fall with the gap.
fn falls_with_gap(kind: LawKind) -> bool {
    !matches!(kind, LawKind::Weigert)
}

/// A relative slack on monotonicity: the round-off of the laws with an inner solve.
const MONOTONE_SLACK: f64 = 1e-9;

fn input(radius: f64, gap: f64, volume_star: f64, theta_deg: f64) -> BridgeInput {
    BridgeInput::from_star(radius, gap / radius, volume_star, theta_deg.to_radians(), GAMMA)
}

/// Checks one answer; `Err` says what is wrong.
fn check_answer(kind: LawKind, i: &BridgeInput, outcome: &BridgeOutcome) -> Result<(), String> {
    match outcome {
        BridgeOutcome::Bridge(b) => {
            if !(b.force.is_finite() && b.force > 0.0 && b.force <= bound(i)) {
                return Err(format!(
                    "{}: force {:e} N at {i:?} (bound {:e} N)",
                    kind.name(),
                    b.force,
                    bound(i)
                ));
            }
        }
        BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid) if i.volume > 0.0 => {
            if !matches!(kind, LawKind::Easo | LawKind::Washino) {
                return Err(format!("{}: no liquid with V = {:e}", kind.name(), i.volume));
            }
        }
        BridgeOutcome::NoBridge(_) => {}
    }
    Ok(())
}

/// Evaluates `kind` at the fractions `fractions` of its rupture gap (or of 0.3 R where it
/// has none) and checks every answer and the order of the forces.
fn check_law(
    kind: LawKind,
    radius: f64,
    volume_star: f64,
    theta_deg: f64,
    fractions: &[f64],
) -> Result<(), String> {
    let law = AnyLaw::new(kind);
    let probe = input(radius, 0.0, volume_star, theta_deg);
    let rupture = match law.rupture_gap(&probe) {
        Ok(Some(s)) if s.is_finite() => s,
        Ok(_) => 0.3 * radius,
        Err(e) => return Err(format!("{}: rupture gap: {e}", kind.name())),
    };
    let mut sorted = fractions.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mut last: Option<f64> = None;
    for f in sorted {
        let i = BridgeInput {
            gap: f * rupture,
            ..probe
        };
        let outcome = law
            .evaluate(&i)
            .map_err(|e| format!("{}: {e} at {i:?}", kind.name()))?;
        check_answer(kind, &i, &outcome)?;
        let closed_form = matches!(
            kind,
            LawKind::WillettAnalytic
                | LawKind::Rabinovich
                | LawKind::Lambert
                | LawKind::Soulie
                | LawKind::Easo
                | LawKind::Washino
        ) || (kind == LawKind::WillettNumeric
            && willett_numeric_in_range(
                i.volume / radius.powi(3),
                (i.gap / 2.0) / (i.volume / radius).sqrt(),
                i.contact_angle,
            ));
        let small_liggghts_bond = matches!(kind, LawKind::Easo | LawKind::Washino)
            && i.volume < caking_capillary::closed_form::LIGGGHTS_MIN_BOND_VOLUME;
        // The fits' own data: V* from 1e-5, theta to 40 deg; outside, a formula extrapolated past
        // the bound (Soulie at V* = 1e-10, theta = 56 deg: 8 x 2 pi R gamma) is refused, rightly.
        let fitted = volume_star >= 1e-5 && theta_deg <= 40.0;
        if closed_form && fitted && !small_liggghts_bond && f < 1.0 && !outcome.exists() {
            return Err(format!("{}: {outcome:?} below rupture at {i:?}", kind.name()));
        }
        if let BridgeOutcome::Bridge(b) = outcome {
            // Washino's force jumps at contact (LIGGGHTS's touching value): compare s > 0 only.
            let compare = falls_with_gap(kind) && !(kind == LawKind::Washino && i.gap == 0.0);
            if let (Some(before), true) = (last, compare) {
                if b.force > before * (1.0 + MONOTONE_SLACK) {
                    return Err(format!(
                        "{}: force rises with the gap, {before:e} -> {:e} N at {i:?}",
                        kind.name(),
                        b.force
                    ));
                }
            }
            if compare {
                last = Some(b.force);
            }
        }
    }
    Ok(())
}

/// The relative agreement the prepared forms promise with their law (`prepared.rs`: an
/// interpolant is built to a tenth of it at its check points).
const PREPARED_TOLERANCE: f64 = 1e-6;

/// Checks the prepared form of `kind` for one bridge against the same properties as the law
/// itself and against the law: the rupture gap is the law's own; below it the prepared force
/// is finite, within the bound, positive and within [`PREPARED_TOLERANCE`] of the law where
/// the law has a bridge, and zero (the bridge kept) where it has none for another reason than
/// rupture; past it the bridge is gone; and it falls with the gap where the law does, to twice
/// the tolerance (two interpolation errors of opposite sign).
fn check_prepared(
    kind: LawKind,
    radius: f64,
    volume_star: f64,
    theta_deg: f64,
    fractions: &[f64],
) -> Result<(), String> {
    use caking_capillary::prepared::BridgeSpec;
    let law = AnyLaw::new(kind);
    let probe = input(radius, 0.0, volume_star, theta_deg);
    let name = kind.name();
    let prepared = match law.prepare(&BridgeSpec::of(&probe)) {
        Ok(p) => p,
        // Fixed inputs the law refuses: its own evaluation must refuse them too.
        Err(e) => {
            return match law.evaluate(&probe) {
                Err(_) => Ok(()),
                Ok(o) => Err(format!(
                    "{name}: prepare refuses ({e}) what evaluate answers ({o:?})"
                )),
            }
        }
    };
    let rupture = prepared.rupture_gap();
    let law_rupture = law
        .rupture_gap(&probe)
        .map_err(|e| format!("{name}: rupture gap: {e}"))?
        .unwrap_or(f64::INFINITY);
    if rupture.to_bits() != law_rupture.to_bits() {
        return Err(format!(
            "{name}: prepared rupture {rupture:e} m, the law's {law_rupture:e} m"
        ));
    }
    let span = if rupture.is_finite() {
        rupture
    } else {
        0.3 * radius
    };
    let mut sorted = fractions.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mut last: Option<f64> = None;
    for f in sorted {
        let i = BridgeInput {
            gap: f * span,
            ..probe
        };
        let want = law.evaluate(&i).map_err(|e| format!("{name}: {e} at {i:?}"))?;
        let got = prepared.force(i.gap);
        let force = match (&want, got) {
            (BridgeOutcome::Bridge(b), Some(p)) => {
                if !(p.is_finite() && p > 0.0 && p <= bound(&i)) {
                    return Err(format!(
                        "{name}: prepared force {p:e} N at {i:?} (bound {:e} N)",
                        bound(&i)
                    ));
                }
                if (p - b.force).abs() > PREPARED_TOLERANCE * b.force {
                    return Err(format!(
                        "{name}: prepared {p:e} N, the law {:e} N at {i:?}",
                        b.force
                    ));
                }
                p
            }
            (BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture), None) => continue,
            (BridgeOutcome::NoBridge(_), Some(p)) if p == 0.0 => continue,
            (w, p) => {
                return Err(format!(
                    "{name}: at {i:?} the law says {w:?}, the prepared form {p:?}"
                ))
            }
        };
        let compare = falls_with_gap(kind) && !(kind == LawKind::Washino && i.gap == 0.0);
        if let (Some(before), true) = (last, compare) {
            if force > before * (1.0 + 2.0 * PREPARED_TOLERANCE) {
                return Err(format!(
                    "{name}: prepared force rises with the gap, {before:e} -> {force:e} N at {i:?}"
                ));
            }
        }
        if compare {
            last = Some(force);
        }
    }
    if rupture.is_finite()
        && prepared
            .force(rupture * (1.0 + 1e-12) + f64::MIN_POSITIVE)
            .is_some()
    {
        return Err(format!(
            "{name}: a prepared bridge past its rupture gap {rupture:e} m"
        ));
    }
    Ok(())
}

/// The closed forms: every law but the toroidal model, the exact bridge and its table.
fn closed_form_kinds() -> impl Strategy<Value = LawKind> {
    let solved = [
        LawKind::Toroidal,
        LawKind::ToroidalGorge,
        LawKind::YoungLaplace,
        LawKind::Tabulated,
    ];
    prop::sample::select(
        LawKind::ALL
            .into_iter()
            .filter(|k| !solved.contains(k))
            .collect::<Vec<_>>(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// The closed forms over radii from 0.1 um to 1 mm, V* from 1e-12 to 0.1, theta 0-60 deg.
    #[test]
    fn closed_forms_are_positive_bounded_and_fall_with_the_gap(
        kind in closed_form_kinds(),
        log_radius in -7.0f64..-3.0,
        log_volume in -12.0f64..-1.0,
        theta_deg in 0.0f64..60.0,
        fractions in prop::collection::vec(0.0f64..1.0, 1..6),
    ) {
        let mut fractions = fractions;
        fractions.push(0.0);
        let (radius, volume_star) = (10f64.powf(log_radius), 10f64.powf(log_volume));
        check_law(kind, radius, volume_star, theta_deg, &fractions).map_err(TestCaseError::fail)?;
        check_prepared(kind, radius, volume_star, theta_deg, &fractions).map_err(TestCaseError::fail)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// The toroidal model (both forces) and the table of the exact bridge over the seed's
    /// range: V* from 1e-4 to 0.05, theta 0-40 deg.
    #[test]
    fn toroidal_and_tabulated_are_positive_bounded_and_fall_with_the_gap(
        kind in prop::sample::select(vec![LawKind::Toroidal, LawKind::ToroidalGorge, LawKind::Tabulated]),
        log_radius in -7.0f64..-3.0,
        log_volume in -4.0f64..-1.3,
        theta_deg in 0.0f64..40.0,
        fractions in prop::collection::vec(0.0f64..1.0, 1..5),
    ) {
        let (radius, volume_star) = (10f64.powf(log_radius), 10f64.powf(log_volume));
        check_law(kind, radius, volume_star, theta_deg, &fractions).map_err(TestCaseError::fail)?;
        // The prepared form near rupture too, where an interpolant is hardest.
        let mut fractions = fractions;
        fractions.push(1.0 - 1e-7);
        check_prepared(kind, radius, volume_star, theta_deg, &fractions).map_err(TestCaseError::fail)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    /// The exact Young-Laplace bridge (a solve per point: few cases).
    #[test]
    fn the_exact_bridge_is_positive_bounded_and_falls_with_the_gap(
        log_volume in -4.0f64..-1.3,
        theta_deg in 0.0f64..40.0,
        fractions in prop::collection::vec(0.0f64..1.0, 1..4),
    ) {
        let volume_star = 10f64.powf(log_volume);
        check_law(LawKind::YoungLaplace, 2.285e-6, volume_star, theta_deg, &fractions)
            .map_err(TestCaseError::fail)?;
        check_prepared(LawKind::YoungLaplace, 2.285e-6, volume_star, theta_deg, &fractions)
            .map_err(TestCaseError::fail)?;
    }
}
