//! The tabulated exact law against the exact solver it was generated from.
//!
//! Reference: `caking_capillary::exact::ExactSolver` (tests/exact.rs checks it against
//! physics.md's independent numbers). Comparing the table with the solver checks the
//! generator and the interpolation, which is what this file is about.

use std::f64::consts::PI;

use caking_capillary::exact::ExactSolver;
use caking_capillary::tabulated::TabulatedExact;
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, CapillaryError, NoBridgeReason};
use rstest::rstest;

/// Exact F / (2 pi R gamma) on the physical branch at V* and the gaps s/R.
fn exact_curve(v_star: f64, theta: f64, gaps: &[f64]) -> Vec<Option<f64>> {
    let v = 4.0 / 3.0 * PI * v_star;
    ExactSolver::default()
        .curve_star(v, theta, gaps)
        .expect("exact solver")
        .iter()
        .map(|s| s.map(|s| s.force_normalised()))
        .collect()
}

/// Off-grid points (none of these V*, theta or s/s_c is a node): the table must stay within
/// 0.5 % of the exact force, the accuracy the project promises for the tabulated law.
#[rstest]
fn table_within_half_percent_of_exact_off_grid(
    #[values(1.7e-5, 3.3e-4, 0.0061, 0.047, 0.093)] v_star: f64,
    #[values(3.1, 22.7, 47.3)] theta_deg: f64,
) {
    let table = TabulatedExact::shared();
    let theta = theta_deg.to_radians();
    let sc = table.rupture_gap_star(v_star, theta).unwrap();
    let v = 4.0 / 3.0 * PI * v_star;
    let sc_exact = 2.0 * ExactSolver::default().rupture_star(v, theta).unwrap().half_gap;
    // Rupture gap: same 0.5 % budget as the force.
    assert!(
        (sc / sc_exact - 1.0).abs() < 5e-3,
        "s_c table {sc} exact {sc_exact}"
    );
    // Fractions of the EXACT rupture gap, staying a little inside it so that the table's own
    // s_c error (checked above) cannot put a point past its rupture.
    let fractions = [0.0, 0.013, 0.071, 0.23, 0.47, 0.71, 0.89, 0.97];
    let gaps: Vec<f64> = fractions.iter().map(|f| f * sc_exact).collect();
    let exact = exact_curve(v_star, theta, &gaps);
    for (g, e) in gaps.iter().zip(exact) {
        let e = e.expect("exact bridge exists below rupture");
        let t = table
            .force_normalised(v_star, *g, theta)
            .unwrap()
            .expect("table bridge exists");
        let rel = t / e - 1.0;
        assert!(
            rel.abs() < 5e-3,
            "V* {v_star} theta {theta_deg} s/R {g}: table {t} exact {e} ({rel:+.2e})"
        );
    }
}

/// The generator's output at grid nodes equals the exact solver (the table stores 13
/// significant digits; 1e-9 leaves room for the solver's own 1e-10-level tolerance).
#[rstest]
#[case(0, 0, 24)]
#[case(10, 4, 9)]
#[case(33, 12, 3)]
#[case(20, 8, 24)]
fn generator_output_equals_exact_solver_at_nodes(#[case] il: usize, #[case] it: usize, #[case] iw: usize) {
    let table = TabulatedExact::shared();
    let (v_star, theta, gap, f) = table.node(il, it, iw).expect("node inside the grid");
    let v = 4.0 / 3.0 * PI * v_star;
    let exact = if iw == table.grid().2 - 1 {
        // The last eta node is the fold itself.
        ExactSolver::default()
            .rupture_star(v, theta)
            .unwrap()
            .force_normalised()
    } else {
        exact_curve(v_star, theta, &[gap])[0].unwrap()
    };
    assert!(
        (f / exact - 1.0).abs() < 1e-9,
        "node ({il},{it},{iw}): table {f} exact {exact}"
    );
    // And the interpolant reproduces the node. At the rupture node the gap coordinate
    // eta = (2/pi) asin(sqrt(s/s_c)) has an infinite slope, so the 1e-16 rounding of s/s_c
    // becomes ~1e-8 in eta: 1e-7 covers that.
    let t = table.force_normalised(v_star, gap, theta).unwrap().unwrap();
    assert!((t / f - 1.0).abs() < 1e-7, "interpolant {t} node {f}");
}

#[test]
fn table_covers_the_stated_range() {
    let table = TabulatedExact::shared();
    let (lo, hi) = table.volume_star_range();
    assert!(lo <= 1e-5 * (1.0 + 1e-12) && hi >= 0.1 * (1.0 - 1e-12));
    assert!(table.max_contact_angle() >= 50f64.to_radians());
}

#[rstest]
#[case::tiny_volume(1e-7, 0.0, 0.0, "volume (as V/V_particle)")]
#[case::large_volume(0.5, 0.0, 0.0, "volume (as V/V_particle)")]
#[case::steep_angle(0.01, 0.0, 75.0, "contact_angle")]
fn out_of_range_is_an_explicit_error(
    #[case] v_star: f64,
    #[case] gap_star: f64,
    #[case] theta_deg: f64,
    #[case] name: &str,
) {
    let r = TabulatedExact::shared().force_normalised(v_star, gap_star, theta_deg.to_radians());
    match r {
        Err(CapillaryError::OutOfRange { name: n, .. }) => assert_eq!(n, name),
        other => panic!("expected OutOfRange({name}), got {other:?}"),
    }
}

#[test]
fn beyond_rupture_is_no_bridge_and_si_interface_scales() {
    let law = TabulatedExact::shared();
    let (radius, gamma): (f64, f64) = (2.285e-6, 0.07197);
    let v_star = 0.01;
    let volume = v_star * 4.0 / 3.0 * PI * radius.powi(3);
    let sc = law
        .rupture_gap(&BridgeInput::equal(radius, 0.0, volume, 0.0, gamma))
        .unwrap()
        .unwrap();
    // physics.md: exact s_c/R = 0.3585 at V* = 0.01 (4 digits: 5e-4 relative).
    assert!(
        (sc / radius / 0.3585 - 1.0).abs() < 5e-4,
        "s_c/R = {}",
        sc / radius
    );
    let past = law
        .evaluate(&BridgeInput::equal(radius, sc * 1.001, volume, 0.0, gamma))
        .unwrap();
    assert_eq!(past, BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture));
    let at = law
        .evaluate(&BridgeInput::equal(radius, 0.0, volume, 0.0, gamma))
        .unwrap();
    // physics.md: contact F/(2 pi R gamma) = 0.8317 at V* = 0.01 (4 digits).
    let f = at.force() / (2.0 * PI * radius * gamma);
    assert!((f / 0.8317 - 1.0).abs() < 6e-4, "F/(2 pi R gamma) = {f}");
    let none = law
        .evaluate(&BridgeInput::equal(radius, 0.0, 0.0, 0.0, gamma))
        .unwrap();
    assert_eq!(none, BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid));
}
