//! The exact Young-Laplace bridge against independent numbers (physics.md section 3 and 5),
//! its own convergence and self-consistency, branch selection and hard cases.

use std::f64::consts::PI;

use caking_capillary::exact::{ExactSolver, YoungLaplace};
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, CapillaryError, NoBridgeReason, SuctionLaw};
use rstest::rstest;

/// V / R^3 from V* = V / (4/3 pi R^3).
fn v_of(v_star: f64) -> f64 {
    4.0 / 3.0 * PI * v_star
}

/// physics.md's reference numbers come from an independent solver and are quoted to 4
/// significant figures; 6e-4 relative allows a few units in the 4th digit.
const REF_TOL: f64 = 6e-4;

#[rstest]
#[case(0.0005, 0.9228)]
#[case(0.001, 0.9077)]
#[case(0.005, 0.8598)]
#[case(0.01, 0.8317)]
#[case(0.04, 0.7559)]
fn contact_force_matches_physics_md(#[case] v_star: f64, #[case] expected: f64) {
    let sh = ExactSolver::default()
        .contact_solution(v_of(v_star), 0.0)
        .unwrap();
    let f = sh.force_normalised();
    assert!(
        (f / expected - 1.0).abs() < REF_TOL,
        "V* = {v_star}: F/(2 pi R gamma) = {f}, expected {expected}"
    );
    assert!(
        sh.half_gap.abs() < 1e-12,
        "contact solution has h = {}",
        sh.half_gap
    );
}

#[rstest]
#[case::v_r3_1e_3(1e-3, 0.1008)]
#[case::v_r3_1e_2(1e-2, 0.2190)]
#[case::v_r3_5e_2(5e-2, 0.3815)]
#[case::v_star_1e_2(4.0 / 3.0 * PI * 0.01, 0.3585)]
fn rupture_gap_matches_physics_md(#[case] v_r3: f64, #[case] expected: f64) {
    let sc = 2.0 * ExactSolver::default().rupture_star(v_r3, 0.0).unwrap().half_gap;
    assert!(
        (sc / expected - 1.0).abs() < REF_TOL,
        "V/R^3 = {v_r3}: s_c/R = {sc}, expected {expected}"
    );
}

/// physics.md: at V/R^3 = 0.01, s = 0.2 R two solutions exist; the unstable one has
/// F/(2 pi R gamma) = 0.039, the physical one 0.0925.
#[test]
fn continuation_avoids_the_wrong_branch() {
    let solver = ExactSolver::default();
    let phys = solver.curve_star(0.01, 0.0, &[0.2]).unwrap()[0].unwrap();
    assert!(
        (phys.force_normalised() / 0.0925 - 1.0).abs() < REF_TOL,
        "physical F = {}",
        phys.force_normalised()
    );
    // A cold Newton solve from a thin-filling-angle, zero-suction guess lands on the other one:
    // the wrong branch really exists, and the continuation did not take it.
    let cold = solver.solve_newton(0.01, 0.2, 0.0, (0.1, 0.0)).unwrap();
    // 0.039 is quoted to 2 significant figures: half a unit of the last digit.
    assert!(
        (cold.force_normalised() - 0.039).abs() < 5e-4,
        "cold F = {}",
        cold.force_normalised()
    );
    assert!((cold.volume / 0.01 - 1.0).abs() < 1e-10 && (cold.half_gap - 0.1).abs() < 1e-10);
    assert!((cold.force_normalised() - phys.force_normalised()).abs() > 0.05);
    // Same through the SI law interface.
    let radius: f64 = 1e-6;
    let input = BridgeInput::equal(radius, 0.2 * radius, 0.01 * radius.powi(3), 0.0, 0.072);
    let f = YoungLaplace.evaluate(&input).unwrap().force() / (2.0 * PI * radius * 0.072);
    assert!((f / 0.0925 - 1.0).abs() < REF_TOL, "law F = {f}");
}

/// Step refinement: the force at the default tolerance agrees with a 100x tighter one to
/// 1e-8 relative (the issue's convergence requirement), at contact, mid-range and near rupture,
/// for a wetting and a partially wetting liquid.
#[rstest]
#[case(0.01, 0.0, &[0.0, 0.1, 0.2])]
#[case(0.01, 40.0, &[0.0, 0.15, 0.25])]
#[case(1e-4, 20.0, &[0.0, 0.01, 0.03])]
fn force_converges_under_step_refinement(#[case] v: f64, #[case] theta_deg: f64, #[case] gaps: &[f64]) {
    let theta = theta_deg.to_radians();
    let coarse = ExactSolver::default().curve_star(v, theta, gaps).unwrap();
    let fine = ExactSolver::new(1e-13)
        .unwrap()
        .curve_star(v, theta, gaps)
        .unwrap();
    for ((c, f), g) in coarse.iter().zip(&fine).zip(gaps) {
        let (c, f) = (c.unwrap().force, f.unwrap().force);
        assert!((c / f - 1.0).abs() < 1e-8, "s/R = {g}: {c} vs {f}");
    }
}

/// The force is the same at the neck (2 pi y0 + pi y0^2 u*) and at the contact line
/// (2 pi sin psi sin(psi + theta) + pi u* sin^2 psi): two independent evaluations agree to the
/// integration error (1e-8 is the convergence requirement).
#[rstest]
fn neck_and_contact_line_forces_agree(
    #[values(1e-6, 1e-4, 0.01, 0.05)] v_star: f64,
    #[values(0.0, 20.0, 40.0)] theta_deg: f64,
) {
    let solver = ExactSolver::default();
    let theta = theta_deg.to_radians();
    let v = v_of(v_star);
    let sc = 2.0 * solver.rupture_star(v, theta).unwrap().half_gap;
    for sh in solver.curve_star(v, theta, &[0.0, 0.5 * sc, 0.95 * sc]).unwrap() {
        let sh = sh.unwrap();
        assert!(
            (sh.force_neck / sh.force - 1.0).abs() < 1e-8,
            "neck {} contact line {}",
            sh.force_neck,
            sh.force
        );
    }
}

/// F -> 2 pi R gamma cos(theta) as V -> 0 at contact (physics.md section 2, limits): the
/// deviation shrinks steadily (it scales like the filling angle, ~V^(1/4)).
#[rstest]
fn small_volume_limit_is_cos_theta(#[values(0.0, 30.0, 60.0)] theta_deg: f64) {
    let theta = theta_deg.to_radians();
    let mut last = f64::INFINITY;
    for v_star in [1e-6, 1e-8, 1e-10, 1e-12] {
        let f = ExactSolver::default()
            .contact_solution(v_of(v_star), theta)
            .unwrap()
            .force_normalised();
        let dev = 1.0 - f / theta.cos();
        assert!(
            dev > 0.0 && dev < last,
            "V* = {v_star}: deviation {dev} (previous {last})"
        );
        last = dev;
    }
    // At V* = 1e-12 the filling angle is ~0.1 deg: within 0.2 %.
    assert!(last < 2e-3, "deviation at V* = 1e-12: {last}");
}

/// physics.md section 5: for R = 2.285 um, a_w = 0.99 gives u* = 43.8 and a contact volume
/// V* = 4.6e-4; a_w = 0.999 gives u* = 4.36 and V* = 1.4e-2 (2 significant figures: half a
/// unit of the last digit).
#[rstest]
#[case(43.8, 4.6e-4, 0.05e-4)]
#[case(4.36, 1.4e-2, 0.05e-2)]
fn suction_controlled_contact_volume_matches_kelvin_numbers(
    #[case] u: f64,
    #[case] v_star: f64,
    #[case] tol: f64,
) {
    let sh = ExactSolver::default().suction_star(u, 0.0, 0.0).unwrap().unwrap();
    let got = sh.volume / v_of(1.0);
    assert!(
        (got - v_star).abs() < tol,
        "u* = {u}: V* = {got}, expected {v_star}"
    );
}

/// Suction- and volume-controlled solutions are the same bridges: solving at the suction of a
/// volume-controlled solution returns its volume and force.
#[rstest]
#[case(0.01, 0.0, 0.05)]
#[case(1e-3, 30.0, 0.02)]
fn suction_and_volume_controlled_agree(#[case] v: f64, #[case] theta_deg: f64, #[case] gap: f64) {
    let theta = theta_deg.to_radians();
    let solver = ExactSolver::default();
    let a = solver.curve_star(v, theta, &[gap]).unwrap()[0].unwrap();
    let b = solver.suction_star(a.suction, gap, theta).unwrap().unwrap();
    // Both are converged to ~1e-12 in their residuals; 1e-8 leaves room for conditioning.
    assert!(
        (b.volume / a.volume - 1.0).abs() < 1e-8,
        "{} vs {}",
        b.volume,
        a.volume
    );
    assert!(
        (b.force / a.force - 1.0).abs() < 1e-8,
        "{} vs {}",
        b.force,
        a.force
    );
    // Through the SuctionLaw interface in SI.
    let (radius, gamma) = (2.285e-6, 0.07197);
    let sb = YoungLaplace
        .at_suction(radius, gap * radius, a.suction * gamma / radius, theta, gamma)
        .unwrap()
        .unwrap();
    assert!((sb.force / (a.force * gamma * radius) - 1.0).abs() < 1e-8);
    assert!((sb.volume / (a.volume * radius.powi(3)) - 1.0).abs() < 1e-8);
}

/// The issue's acceptance number: young-laplace, R = 2.285 um, contact, V* = 0.01 gives
/// F* = F/(gamma d) near 2.613 (= 0.8317 pi).
#[test]
fn law_interface_gives_the_issue_number_and_no_bridge_past_rupture() {
    let (radius, gamma): (f64, f64) = (2.285e-6, 0.07197);
    let volume = 0.01 * 4.0 / 3.0 * PI * radius.powi(3);
    let input = BridgeInput::equal(radius, 0.0, volume, 0.0, gamma);
    let out = YoungLaplace.evaluate(&input).unwrap();
    let f_star = out.force() / (gamma * 2.0 * radius);
    assert!((f_star / (0.8317 * PI) - 1.0).abs() < REF_TOL, "F* = {f_star}");
    let BridgeOutcome::Bridge(b) = out else {
        panic!("no bridge at contact")
    };
    assert!(b.filling_angle.unwrap() > 0.0 && b.suction.unwrap() > 0.0);
    let sc = YoungLaplace.rupture_gap(&input).unwrap().unwrap();
    assert!((sc / radius / 0.3585 - 1.0).abs() < REF_TOL);
    let past = YoungLaplace
        .evaluate(&BridgeInput {
            gap: sc * (1.0 + 1e-6),
            ..input
        })
        .unwrap();
    assert_eq!(past, BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture));
    // Just inside rupture (within 1e-10 relative) the bridge still exists.
    let inside = YoungLaplace
        .evaluate(&BridgeInput {
            gap: sc * (1.0 - 1e-10),
            ..input
        })
        .unwrap();
    assert!(inside.exists() && inside.force() > 0.0);
    let dry = YoungLaplace
        .evaluate(&BridgeInput { volume: 0.0, ..input })
        .unwrap();
    assert_eq!(dry, BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid));
}

/// Along the physical branch the force falls with the gap (theta = 0) and the curve is
/// continuous at contact (the first gap after contact changes the force only a little).
#[rstest]
fn force_falls_with_gap_on_the_physical_branch(#[values(1e-4, 1e-3, 0.02, 0.08)] v_star: f64) {
    let solver = ExactSolver::default();
    let v = v_of(v_star);
    let sc = 2.0 * solver.rupture_star(v, 0.0).unwrap().half_gap;
    let gaps: Vec<f64> = (0..=40).map(|i| sc * i as f64 / 40.0).collect();
    let f: Vec<f64> = solver
        .curve_star(v, 0.0, &gaps)
        .unwrap()
        .iter()
        .map(|s| s.unwrap().force)
        .collect();
    for w in f.windows(2) {
        assert!(w[1] < w[0], "force rises with gap: {} -> {}", w[0], w[1]);
    }
    let near = solver.curve_star(v, 0.0, &[1e-9 * sc]).unwrap()[0].unwrap().force;
    assert!(
        (near / f[0] - 1.0).abs() < 1e-6,
        "jump at contact: {} vs {}",
        near,
        f[0]
    );
}

/// The meridian starts at the neck on the mid-plane and ends on the sphere surface.
#[test]
fn profile_runs_from_the_neck_to_the_sphere() {
    let solver = ExactSolver::default();
    let sh = solver.curve_star(0.01, 20f64.to_radians(), &[0.1]).unwrap()[0].unwrap();
    let pts = solver.profile_points(&sh, 50).unwrap();
    assert!(pts.len() >= 50);
    let first = pts[0];
    let last = *pts.last().unwrap();
    assert!(first[0].abs() < 1e-14 && (first[1] - sh.neck_radius).abs() < 1e-12);
    let centre = 1.0 + sh.half_gap;
    assert!(
        ((last[0] - centre).powi(2) + last[1].powi(2) - 1.0).abs() < 1e-9,
        "end off the sphere"
    );
    assert!((last[1] - sh.filling_angle.sin()).abs() < 1e-12);
    // SI version scales lengths by R.
    let radius = 3e-6;
    let b = sh.to_si(radius, 0.07);
    let si = solver.profile(radius, &b, 20f64.to_radians(), 0.07, 10).unwrap();
    assert!((si[0][1] / radius - sh.neck_radius).abs() < 1e-9);
}

/// Hard cases (design.md): tiny gaps, tiny volumes, steep contact angles. Each gives a
/// finite answer or an explicit error; none panics or returns NaN.
#[rstest]
fn hard_cases_are_finite_or_explicit_errors(
    #[values(0.0, 1e-12, 1e-6, 0.05)] gap_star: f64,
    #[values(1e-12, 1e-8, 1e-4, 0.05)] v_star: f64,
    #[values(0.0, 60.0, 75.0, 80.0, 89.0)] theta_deg: f64,
) {
    let radius: f64 = 2.285e-6;
    let input = BridgeInput::equal(
        radius,
        gap_star * radius,
        v_star * 4.0 / 3.0 * PI * radius.powi(3),
        theta_deg.to_radians(),
        0.07197,
    );
    match YoungLaplace.evaluate(&input) {
        Ok(BridgeOutcome::Bridge(b)) => {
            assert!(b.force.is_finite(), "force {}", b.force);
            assert!(b.filling_angle.unwrap().is_finite() && b.suction.unwrap().is_finite());
        }
        Ok(BridgeOutcome::NoBridge(r)) => assert_eq!(r, NoBridgeReason::BeyondRupture),
        Err(CapillaryError::NoConvergence { .. }) | Err(CapillaryError::OutOfRange { .. }) => {}
        Err(e) => panic!("unexpected error {e}"),
    }
}

/// A gap of 1e-12 R is the contact solution to within 1e-7 (no spurious jump; the force
/// really falls at a rate of a few per unit of Willett's S = (s/2)/sqrt(V/R), which is
/// ~6e-9 relative here for V* = 1e-8), for wetting and partially wetting liquids.
#[rstest]
fn tiny_gaps_match_contact(#[values(1e-8, 1e-4, 0.05)] v_star: f64, #[values(0.0, 60.0)] theta_deg: f64) {
    let theta = theta_deg.to_radians();
    let r = ExactSolver::default()
        .curve_star(v_of(v_star), theta, &[0.0, 1e-12])
        .unwrap();
    let (a, b) = (r[0].unwrap().force, r[1].unwrap().force);
    assert!(a.is_finite() && (a / b - 1.0).abs() < 1e-7, "{a} vs {b}");
}

#[rstest]
#[case::negative_volume(BridgeInput::equal(1e-6, 0.0, -1e-20, 0.0, 0.07), "volume")]
#[case::nan_gap(BridgeInput::equal(1e-6, f64::NAN, 1e-20, 0.0, 0.07), "gap")]
#[case::angle_past_90(BridgeInput::equal(1e-6, 0.0, 1e-20, 1.7, 0.07), "contact_angle")]
#[case::zero_radius(BridgeInput::equal(0.0, 0.0, 1e-20, 0.0, 0.07), "radius1")]
fn bad_input_is_an_error_naming_the_parameter(#[case] input: BridgeInput, #[case] name: &str) {
    let e = YoungLaplace.evaluate(&input).unwrap_err();
    match e {
        CapillaryError::NonFinite { name: n, .. } | CapillaryError::OutOfRange { name: n, .. } => {
            assert_eq!(n, name)
        }
        other => panic!("expected an error naming {name}, got {other}"),
    }
}

/// theta > 0 against an independent fit: Willett et al. 2000's rupture distance
/// s_c/R = (1 + theta/2) [(V/R^3)^(1/3) + 0.1 (V/R^3)^(2/3)] (physics.md section 4; within
/// -1.3..+0.5 % of exact at theta = 0). Its linear theta factor approximates a convex
/// dependence, so for theta > 0 this is a gross-error check (wrong contact-angle convention,
/// wrong branch) with a 5 % band, not a precision check; at theta = 0 the physics.md band.
#[rstest]
fn rupture_gap_follows_willetts_fit(
    #[values(1e-4, 1e-3, 1e-2, 5e-2)] v: f64,
    #[values(0.0, 20.0, 40.0)] theta_deg: f64,
) {
    let theta = theta_deg.to_radians();
    let sc = 2.0 * ExactSolver::default().rupture_star(v, theta).unwrap().half_gap;
    let fit = (1.0 + theta / 2.0) * (v.cbrt() + 0.1 * v.powf(2.0 / 3.0));
    let rel = fit / sc - 1.0;
    let (lo, hi) = if theta_deg == 0.0 {
        (-0.013, 0.005)
    } else {
        (-0.05, 0.05)
    };
    assert!(
        rel > lo && rel < hi,
        "V/R^3 = {v}, theta = {theta_deg}: fit/exact - 1 = {rel:+.4}"
    );
}

/// The rupture gap grows with the contact angle (physics.md section 4: the (1 + theta/2)
/// factor of Lian and Willett).
#[rstest]
fn rupture_gap_grows_with_contact_angle(#[values(1e-4, 1e-2)] v: f64) {
    let solver = ExactSolver::default();
    let mut last = 0.0;
    for theta_deg in [0.0, 5.0, 10.0, 20.0, 30.0, 40.0, 50.0] {
        let sc = solver
            .rupture_star(v, f64::to_radians(theta_deg))
            .unwrap()
            .half_gap;
        assert!(sc > last, "theta {theta_deg}: h_c {sc} not above {last}");
        last = sc;
    }
}
