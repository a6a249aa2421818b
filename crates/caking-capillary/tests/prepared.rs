//! Prepared bridges against their law's own `evaluate`, across the domain the project
//! promises (V* 1e-5..0.1, contact angle 0-60 deg, gaps from contact to rupture, including
//! within 1e-6 of rupture and the exact law's near-fold branch).
//!
//! Reference: the law's `evaluate` for the same input (an independent computation: the
//! prepared form is built once and evaluated by its own code). Tolerances:
//! - closed forms: the same bits (a prepared closed form evaluates the same formula);
//! - tabulated: 1e-12 relative (the same interpolation, its sums taken in another order,
//!   its coordinate multiplied by 1 / d_eta instead of divided by d_eta, and asin and exp
//!   from `lane_math` instead of libm: within 4 ulps each; measured about 1e-15);
//! - toroidal, toroidal-gorge, young-laplace: 1e-6 relative, the bound the prepared forms
//!   promise (built to 1e-7 at check points between nodes, see `prepared::BUILD_TOLERANCE`).
//!
//! The rupture gap is the law's own, bit for bit.

use std::f64::consts::PI;

use caking_capillary::law::{AnyLaw, LawKind};
use caking_capillary::prepared::{BridgeSpec, PreparedCache};
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, NoBridgeReason};
use rstest::rstest;

const RADIUS: f64 = 2.285e-6;
const GAMMA: f64 = 0.07197;

fn spec(v_star: f64, theta_deg: f64) -> BridgeSpec {
    BridgeSpec::of(&BridgeInput::from_star(
        RADIUS,
        0.0,
        v_star,
        theta_deg.to_radians(),
        GAMMA,
    ))
}

/// Gaps from contact to rupture `sc` [m]: `n` uniform in s, `n` uniform in
/// t = sqrt(1 - s/s_c) (dense near rupture), and the hard ends: contact, 1e-12 R, and
/// s_c (1 - d) for d = 1e-3, 1e-6, 1e-8.
fn gaps(sc: f64, n: usize) -> Vec<f64> {
    let mut g: Vec<f64> = (0..=n).map(|k| sc * k as f64 / n as f64).collect();
    g.extend((1..n).map(|k| {
        let t = k as f64 / n as f64;
        sc * (1.0 - t * t)
    }));
    g.extend([
        0.0,
        1e-12 * RADIUS,
        sc * (1.0 - 1e-3),
        sc * (1.0 - 1e-6),
        sc * (1.0 - 1e-8),
    ]);
    g.sort_by(f64::total_cmp);
    g
}

/// The worst relative error of the prepared form against `evaluate` at `gaps`, and checks
/// that both agree on where a bridge exists below the rupture gap s_c (a prepared zero is
/// the law's "no bridge" other than rupture). Past s_c the prepared form answers `None`
/// (ruptured: the engine's rule, whatever the law would say there); at s_c itself either
/// answer is right to rounding.
fn worst_error(law: &AnyLaw, spec: &BridgeSpec, gaps: &[f64]) -> f64 {
    let prepared = law.prepare(spec).unwrap();
    let sc = prepared.rupture_gap();
    let mut worst: f64 = 0.0;
    for &g in gaps {
        let got = prepared.force(g);
        if g > sc {
            assert_eq!(got, None, "{}: gap {g:e} m past rupture {sc:e} m", law.name());
            continue;
        }
        let want = law.evaluate(&spec.at(g)).unwrap();
        match (want, got) {
            (BridgeOutcome::Bridge(f), Some(p)) => {
                let rel = (p - f.force).abs() / f.force.abs().max(f64::MIN_POSITIVE);
                worst = worst.max(rel);
            }
            (BridgeOutcome::NoBridge(_), Some(p)) if p == 0.0 => {}
            _ if g == sc => {}
            (w, p) => panic!("{}: gap {g:e} m: evaluate {w:?}, prepared {p:?}", law.name()),
        }
    }
    worst
}

fn rupture_of(law: &AnyLaw, spec: &BridgeSpec) -> f64 {
    law.rupture_gap(&spec.at(0.0)).unwrap().unwrap_or(f64::INFINITY)
}

/// Closed forms: the prepared form is the formula itself, so the same bits everywhere,
/// past rupture included.
#[rstest]
fn closed_forms_give_the_same_bits(
    #[values(
        LawKind::WillettNumeric,
        LawKind::WillettAnalytic,
        LawKind::Rabinovich,
        LawKind::Lambert,
        LawKind::Soulie,
        LawKind::Weigert,
        LawKind::Easo,
        LawKind::Washino
    )]
    kind: LawKind,
    #[values(1e-5, 1e-3, 0.1)] v_star: f64,
    #[values(0.0, 30.0, 60.0)] theta_deg: f64,
) {
    let law = AnyLaw::new(kind);
    let spec = spec(v_star, theta_deg);
    let prepared = law.prepare(&spec).unwrap();
    let sc = rupture_of(&law, &spec);
    assert_eq!(
        prepared.rupture_gap().to_bits(),
        sc.to_bits(),
        "{kind}: rupture gap"
    );
    let mut all = gaps(sc, 200);
    all.extend([sc, sc * (1.0 + 1e-9), 1.2 * sc]);
    for g in all {
        let want = law.evaluate(&spec.at(g)).unwrap();
        let got = prepared.force(g);
        match want {
            BridgeOutcome::Bridge(f) => {
                assert_eq!(got.map(f64::to_bits), Some(f.force.to_bits()), "{kind} gap {g:e}")
            }
            BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture) => {
                assert_eq!(got, None, "{kind} gap {g:e}")
            }
            BridgeOutcome::NoBridge(_) => assert_eq!(got, Some(0.0), "{kind} gap {g:e}"),
        }
    }
}

/// The tabulated law: its own interpolation contracted once, within rounding of
/// `evaluate` (1e-12: the same terms summed in another order).
#[rstest]
fn tabulated_matches_evaluate_to_rounding(
    #[values(1e-5, 3.3e-4, 0.01, 0.1)] v_star: f64,
    #[values(0.0, 17.0, 60.0)] theta_deg: f64,
) {
    let law = AnyLaw::new(LawKind::Tabulated);
    let spec = spec(v_star, theta_deg);
    let sc = rupture_of(&law, &spec);
    assert_eq!(law.prepare(&spec).unwrap().rupture_gap().to_bits(), sc.to_bits());
    let mut all = gaps(sc, 300);
    all.push(1.1 * sc);
    let worst = worst_error(&law, &spec, &all);
    eprintln!("tabulated V* {v_star} theta {theta_deg}: worst relative error {worst:.2e}");
    assert!(worst <= 1e-12, "V* {v_star} theta {theta_deg}: {worst:.2e}");
}

/// The toroidal laws (boundary and gorge force): the interpolant within 1e-6 of the
/// warm-started root solve the law itself does, on 600 gaps per bridge.
#[rstest]
fn toroidal_interpolant_within_1e_6(
    #[values(LawKind::Toroidal, LawKind::ToroidalGorge)] kind: LawKind,
    #[values(1e-5, 2e-4, 0.01, 0.05, 0.1)] v_star: f64,
    #[values(0.0, 25.0, 60.0)] theta_deg: f64,
) {
    let law = AnyLaw::new(kind);
    let spec = spec(v_star, theta_deg);
    let sc = rupture_of(&law, &spec);
    assert_eq!(law.prepare(&spec).unwrap().rupture_gap().to_bits(), sc.to_bits());
    if sc == 0.0 {
        // No bridge at any gap: the prepared form says zero force at contact, as the law.
        assert!(!law.evaluate(&spec.at(0.0)).unwrap().exists());
        return;
    }
    let mut all = gaps(sc, 300);
    all.push(1.1 * sc);
    let worst = worst_error(&law, &spec, &all);
    eprintln!("{kind} V* {v_star} theta {theta_deg}: worst relative error {worst:.2e}");
    assert!(worst <= 1e-6, "{kind} V* {v_star} theta {theta_deg}: {worst:.2e}");
}

/// The exact Young-Laplace law: the interpolant within 1e-6 of the law's own continuation
/// from contact for each gap (about 0.4 ms a call, so 60 + 5 gaps per bridge), including
/// the near-fold gaps s_c (1 - 1e-6) and s_c (1 - 1e-8) where the unstable branch is close.
#[rstest]
#[case(1e-5, 0.0)]
#[case(1e-5, 60.0)]
#[case(1e-3, 30.0)]
#[case(0.01, 0.0)]
#[case(0.1, 0.0)]
#[case(0.1, 60.0)]
fn young_laplace_interpolant_within_1e_6(#[case] v_star: f64, #[case] theta_deg: f64) {
    let law = AnyLaw::new(LawKind::YoungLaplace);
    let spec = spec(v_star, theta_deg);
    let sc = rupture_of(&law, &spec);
    let prepared = law.prepare(&spec).unwrap();
    assert_eq!(prepared.rupture_gap().to_bits(), sc.to_bits());
    let mut all = gaps(sc, 30);
    all.push(1.01 * sc);
    let worst = worst_error(&law, &spec, &all);
    eprintln!("young-laplace V* {v_star} theta {theta_deg}: worst relative error {worst:.2e}");
    assert!(worst <= 1e-6, "V* {v_star} theta {theta_deg}: {worst:.2e}");
}

/// Unequal spheres take the effective radius in every law; the prepared form follows.
#[test]
fn unequal_spheres_prepare_like_evaluate() {
    let spec = BridgeSpec {
        radius1: 2.0e-6,
        radius2: 3.1e-6,
        volume: 1e-3 * 4.0 / 3.0 * PI * (2.4e-6f64).powi(3),
        contact_angle: 0.2,
        surface_tension: GAMMA,
    };
    for kind in [LawKind::Toroidal, LawKind::Washino, LawKind::Tabulated] {
        let law = AnyLaw::new(kind);
        let sc = rupture_of(&law, &spec);
        let worst = worst_error(&law, &spec, &gaps(sc, 50));
        assert!(worst <= 1e-6, "{kind}: {worst:.2e}");
    }
}

/// Equal fixed inputs share one form; any differing bit makes another.
#[test]
fn cache_shares_forms_by_the_bits_of_the_fixed_inputs() {
    let law = AnyLaw::new(LawKind::Toroidal);
    let mut cache = PreparedCache::new();
    let a = spec(1e-3, 0.0);
    let mut b = a;
    b.volume = f64::from_bits(a.volume.to_bits() + 1);
    let ka = cache.get_or_prepare(&a, |s| law.prepare(s)).unwrap();
    let ka2 = cache
        .get_or_prepare(&a, |_| panic!("must not prepare twice"))
        .unwrap();
    let kb = cache.get_or_prepare(&b, |s| law.prepare(s)).unwrap();
    assert_eq!(ka, ka2);
    assert_ne!(ka, kb);
    assert_eq!(cache.len(), 2);
}

/// Bad fixed inputs are errors naming the value, never a form that answers NaN.
#[rstest]
fn bad_fixed_inputs_are_errors(
    #[values(LawKind::Toroidal, LawKind::Tabulated, LawKind::Washino)] kind: LawKind,
    #[values(-1e-20, f64::NAN)] volume: f64,
) {
    let law = AnyLaw::new(kind);
    let spec = BridgeSpec {
        volume,
        ..spec(1e-3, 0.0)
    };
    let err = law.prepare(&spec).unwrap_err();
    assert!(err.to_string().contains("volume"), "{kind}: {err}");
}
