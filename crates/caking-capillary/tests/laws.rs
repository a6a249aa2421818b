//! Tests of the toroidal model, the peers' closed forms, the rupture rules, the Kelvin equation and `AnyLaw`.
//!
//! Reference values come from physics.md (its stated numbers), closed forms evaluated by
//! hand (Python's `math` module on the published formulas), quadrature of the toroid
//! profile, or limits derived on paper; each tolerance says why it is what it is.

use std::f64::consts::PI;

use caking_capillary::closed_form::{
    self, Easo, Lambert, Rabinovich, Soulie, Washino, Weigert, WillettAnalytic, WillettNumeric,
};
use caking_capillary::kelvin::Liquid;
use caking_capillary::law::{force_star, force_willett, particle_volume, AnyLaw};
use caking_capillary::rupture;
use caking_capillary::toroidal::{self, Toroidal};
use caking_capillary::{
    BridgeInput, BridgeLaw, BridgeOutcome, BridgeSpec, CapillaryError, LawKind, NoBridgeReason, SuctionLaw,
};
use rstest::rstest;

/// The seed's particle radius [m].
const R: f64 = 2.285e-6;
/// Water at 25 C [N/m].
const GAMMA: f64 = 0.07197;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// Every law this file owns (the exact and tabulated laws have their own tests).
fn my_laws() -> Vec<(&'static str, Box<dyn BridgeLaw>)> {
    vec![
        ("toroidal", Box::new(Toroidal::boundary())),
        ("toroidal-gorge", Box::new(Toroidal::gorge())),
        ("willett-numeric", Box::new(WillettNumeric)),
        ("willett-analytic", Box::new(WillettAnalytic)),
        ("rabinovich", Box::new(Rabinovich)),
        ("lambert", Box::new(Lambert)),
        ("soulie", Box::new(Soulie)),
        ("weigert", Box::new(Weigert)),
        ("easo", Box::new(Easo)),
        ("washino", Box::new(Washino)),
    ]
}

fn closed_forms() -> Vec<(&'static str, Box<dyn BridgeLaw>)> {
    my_laws()
        .into_iter()
        .filter(|(n, _)| !n.starts_with("toroidal"))
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

// ---------------------------------------------------------------------------------------
// Toroidal model: physics.md section 2.
// ---------------------------------------------------------------------------------------

#[test]
fn window_at_contact_is_zero_to_atan_four_thirds() {
    let (lo, hi) = toroidal::condensation_window(R, 0.0, 0.0).unwrap();
    // psi_min = 0 exactly at s = 0 (H(0) = 0); psi_max = atan(4/3) (physics.md), to the
    // root finder's 4 eps relative tolerance (a few ulps).
    assert_eq!(lo, 0.0);
    assert!(rel(hi, (4.0f64 / 3.0).atan()) < 1e-14, "psi_max = {hi}");
    assert!((hi.to_degrees() - 53.1301).abs() < 5e-5);
    // Both radii are 2R/3 there; rounding of the trigonometry only.
    let (r1, r2) = toroidal::principal_radii(R, 0.0, hi, 0.0);
    assert!(
        rel(r1, 2.0 * R / 3.0) < 1e-13 && rel(r2, 2.0 * R / 3.0) < 1e-13,
        "{r1} {r2}"
    );
}

#[rstest]
// Theta = 0: the exact value 2 (2/sqrt 3 - 1); rounding of the root only.
#[case(0.0, 2.0 * (2.0 / 3f64.sqrt() - 1.0), 1e-12)]
// Physics.md quotes four digits: half a unit of the last digit.
#[case(10.0, 0.3007, 5e-5)]
#[case(20.0, 0.2754, 5e-5)]
#[case(30.0, 0.2361, 5e-5)]
fn window_closing_gap_matches_physics_md(#[case] theta_deg: f64, #[case] expected: f64, #[case] tol: f64) {
    let s = toroidal::window_closing_gap(R, deg(theta_deg)) / R;
    assert!((s - expected).abs() < tol, "theta {theta_deg}: {s} vs {expected}");
    // Just inside the closing gap the window is open, just outside it is closed.
    assert!(toroidal::condensation_window(R, s * R * (1.0 - 1e-9), deg(theta_deg)).is_some());
    assert!(toroidal::condensation_window(R, s * R * (1.0 + 1e-9), deg(theta_deg)).is_none());
}

#[test]
fn window_closes_at_thirty_degrees_filling_angle() {
    // Physics.md: the window merges at psi = 30 deg for theta = 0. Rounding only.
    assert!((toroidal::window_peak_angle(0.0).to_degrees() - 30.0).abs() < 1e-9);
}

#[rstest]
fn force_star_tends_to_pi_cos_theta(#[values(0.0, 20.0, 40.0)] theta_deg: f64) {
    let theta = deg(theta_deg);
    let psi = 1e-7;
    // At s = 0 the forces are pi cos theta (1 + O(psi)) in F* (physics.md; expansion of
    // seed eq. 4 on paper): psi = 1e-7 allows 1e-6 relative.
    let fb = force_star(toroidal::boundary_force(R, 0.0, psi, theta, GAMMA), GAMMA, R);
    let fg = force_star(toroidal::gorge_force(R, 0.0, psi, theta, GAMMA), GAMMA, R);
    let target = PI * theta.cos();
    assert!(rel(fb, target) < 1e-6, "boundary {fb} vs {target}");
    assert!(rel(fg, target) < 1e-6, "gorge {fg} vs {target}");
}

#[rstest]
#[case(0.0005, 0.8987)]
#[case(0.001, 0.8787)]
#[case(0.005, 0.8164)]
#[case(0.01, 0.7817)]
#[case(0.04, 0.6982)]
fn toroidal_contact_force_matches_physics_md(#[case] volume_star: f64, #[case] expected: f64) {
    let input = BridgeInput::from_star(R, 0.0, volume_star, 0.0, GAMMA);
    let out = Toroidal::boundary().evaluate(&input).unwrap();
    let f = force_willett(out.force(), GAMMA, R);
    // Four digits quoted: half a unit of the last digit.
    assert!((f - expected).abs() < 5e-5, "V* {volume_star}: {f} vs {expected}");
}

#[test]
fn toroidal_force_star_at_volume_star_001_is_2456() {
    // The README's CLI check: `caking bridge --model toroidal --gap 0 --volume-star 0.01`
    // gives F* near 2.456 (= 0.7817 pi, physics.md); half a unit of the last digit.
    let input = BridgeInput::from_star(R, 0.0, 0.01, 0.0, GAMMA);
    let f = force_star(
        AnyLaw::new(LawKind::Toroidal).evaluate(&input).unwrap().force(),
        GAMMA,
        R,
    );
    assert!((f - 2.456).abs() < 5e-4, "F* = {f}");
}

/// Volume of the toroidal bridge by composite Simpson quadrature of pi y(x)^2 over the
/// meridian arc, minus the two wetted caps by quadrature of the sphere: an independent
/// route to the closed form.
fn quadrature_volume(radius: f64, gap: f64, psi: f64, theta: f64) -> f64 {
    let (rho1, rho2) = toroidal::principal_radii(radius, gap, psi, theta);
    let a = rho1 + rho2;
    let z_c = 0.5 * gap + radius * (1.0 - psi.cos());
    let simpson = |f: &dyn Fn(f64) -> f64, lo: f64, hi: f64| {
        let n = 4000;
        let h = (hi - lo) / n as f64;
        let mut sum = f(lo) + f(hi);
        for i in 1..n {
            let x = lo + i as f64 * h;
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(x);
        }
        sum * h / 3.0
    };
    let lens = 2.0
        * simpson(
            &|x: f64| {
                let y = a - (rho1 * rho1 - x * x).max(0.0).sqrt();
                PI * y * y
            },
            0.0,
            z_c,
        );
    // One cap: the sphere's slice from the contact plane to its pole, radius^2 - u^2.
    let cap = simpson(
        &|u: f64| PI * (radius * radius - u * u),
        radius * psi.cos(),
        radius,
    );
    lens - 2.0 * cap
}

#[rstest]
fn toroidal_volume_matches_quadrature(
    #[values(0.0, 0.01, 0.1, 0.25)] gap_star: f64,
    #[values(0.0, 20.0, 40.0)] theta_deg: f64,
) {
    let theta = deg(theta_deg);
    let Some((lo, hi)) = toroidal::condensation_window(R, gap_star * R, theta) else {
        return; // Window closed (0.25 R at 40 deg): nothing to integrate.
    };
    for k in 1..=5 {
        let psi = lo + (hi - lo) * k as f64 / 6.0;
        let closed = toroidal::volume(R, gap_star * R, psi, theta);
        let quad = quadrature_volume(R, gap_star * R, psi, theta);
        // Simpson with 4000 panels on smooth integrands: error ~1e-14 of the terms; the
        // lens and caps cancel by up to ~1e2 at small psi, so 1e-9 relative is safe.
        assert!(
            rel(closed, quad) < 1e-9,
            "s* {gap_star} theta {theta_deg} psi {psi}: {closed} vs {quad}"
        );
    }
}

#[rstest]
fn filling_angle_matches_a_scan_of_the_volume(
    // All below the rupture gaps of both volumes (V(psi_min(0.05 R)) = 3.9e-5 V_p).
    #[values(0.0, 0.02, 0.05)] gap_star: f64,
    #[values(1e-4, 1e-2)] volume_star: f64,
) {
    let gap = gap_star * R;
    let volume = volume_star * particle_volume(R);
    let Some(psi) = toroidal::filling_angle(R, gap, volume, 0.0).unwrap() else {
        panic!("expected a bridge at s* {gap_star}, V* {volume_star}");
    };
    // Brute force: the first grid angle of the window whose volume exceeds V.
    let (lo, hi) = toroidal::condensation_window(R, gap, 0.0).unwrap();
    let n = 100_000;
    let step = (hi - lo) / n as f64;
    let crossing = (0..=n)
        .map(|i| lo + i as f64 * step)
        .find(|&p| toroidal::volume(R, gap, p, 0.0) >= volume)
        .unwrap();
    // The root lies within one grid step below the first crossing point.
    assert!(
        psi <= crossing + 1e-15 && psi >= crossing - step * 1.000001,
        "{psi} vs {crossing}"
    );
    // And it reproduces the volume to the solver's tolerance (4 eps in psi, V ~ psi^4).
    assert!(rel(toroidal::volume(R, gap, psi, 0.0), volume) < 1e-12);
}

#[test]
fn the_rho2_pole_lies_below_psi_min() {
    // Physics.md: rho2 changes sign inside (0, psi_min); the window must not include it.
    let gap = 0.1 * R;
    let (lo, hi) = toroidal::condensation_window(R, gap, 0.0).unwrap();
    assert!(lo > 0.0 && lo < hi);
    let (_, rho2_small) = toroidal::principal_radii(R, gap, 0.2 * lo, 0.0);
    assert!(rho2_small < 0.0, "rho2 should be negative well below psi_min");
    for psi in [lo, hi] {
        let (r1, r2) = toroidal::principal_radii(R, gap, psi, 0.0);
        // rho1 = rho2 on both edges, to the root's rounding (H(psi) = h solved to 4 eps).
        assert!(r1 > 0.0 && rel(r1, r2) < 1e-9, "{psi}: {r1} {r2}");
        // Suction vanishes there: |u*| small against O(1) values inside.
        assert!(toroidal::suction(R, gap, psi, 0.0, GAMMA).abs() * R / GAMMA < 1e-7);
    }
}

#[rstest]
fn window_edges_are_sharp(#[values(0.01, 0.1, 0.25)] gap_star: f64, #[values(0.0, 20.0)] theta_deg: f64) {
    let theta = deg(theta_deg);
    let gap = gap_star * R;
    let (lo, hi) = toroidal::condensation_window(R, gap, theta).unwrap();
    let law = Toroidal::boundary();
    let at = |v: f64| {
        law.evaluate(&BridgeInput::equal(R, gap, v, theta, GAMMA))
            .unwrap()
    };
    let (v_lo, v_hi) = (
        toroidal::volume(R, gap, lo, theta),
        toroidal::volume(R, gap, hi, theta),
    );
    // 1e-9 relative is far above the rounding of V at the edge (~1e-15).
    for v in [v_lo * (1.0 + 1e-9), v_hi * (1.0 - 1e-9)] {
        match at(v) {
            BridgeOutcome::Bridge(f) => {
                assert!(f.force.is_finite() && f.force > 0.0, "{f:?}");
                // Suction near zero at the edge (it vanishes there, rho1 = rho2).
                assert!(f.suction.unwrap().abs() * R / GAMMA < 1e-3, "{f:?}");
            }
            other => panic!("expected a bridge at the edge, got {other:?}"),
        }
    }
    for v in [v_lo * (1.0 - 1e-9), v_hi * (1.0 + 1e-9)] {
        assert_eq!(
            at(v),
            BridgeOutcome::NoBridge(NoBridgeReason::OutsideCondensationWindow)
        );
    }
}

#[rstest]
fn toroidal_rupture_is_sharp(
    #[values(1e-12, 1e-6, 1e-3, 0.01, 0.05, 0.09)] volume_star: f64,
    #[values(0.0, 20.0)] theta_deg: f64,
    #[values(true, false)] boundary: bool,
) {
    let law = if boundary {
        Toroidal::boundary()
    } else {
        Toroidal::gorge()
    };
    let theta = deg(theta_deg);
    let probe = BridgeInput::from_star(R, 0.0, volume_star, theta, GAMMA);
    let s_r = law.rupture_gap(&probe).unwrap().unwrap();
    if s_r == 0.0 {
        // V above every window volume (0.09 at 20 deg): no bridge even at contact.
        assert!(!law.evaluate(&probe).unwrap().exists());
        return;
    }
    assert!(s_r <= toroidal::window_closing_gap(R, theta) * (1.0 + 1e-12));
    let at = |s: f64| law.evaluate(&BridgeInput { gap: s, ..probe }).unwrap();
    // Design.md: rupture located to within 1e-10 (relative).
    match at(s_r * (1.0 - 1e-10)) {
        BridgeOutcome::Bridge(f) => assert!(f.force.is_finite() && f.force >= 0.0, "{f:?}"),
        other => panic!("V* {volume_star}: no bridge just before rupture: {other:?}"),
    }
    assert!(
        !at(s_r * (1.0 + 1e-10)).exists(),
        "V* {volume_star}: bridge just after rupture"
    );
    // At the rupture gap the volume sits on a window edge (independent recomputation).
    let (lo, hi) = toroidal::condensation_window(R, s_r, theta).unwrap();
    let v_lo = toroidal::volume(R, s_r, lo, theta);
    let v_hi = toroidal::volume(R, s_r, hi, theta);
    // 1e-8: the edge volume's sensitivity to the last bits of s_r and psi.
    let miss = rel(v_lo, probe.volume).min(rel(v_hi, probe.volume));
    assert!(miss < 1e-8, "V {} vs edges {v_lo} {v_hi}", probe.volume);
}

#[test]
fn toroidal_warm_start_agrees_with_cold() {
    let law = Toroidal::boundary();
    for &(volume_star, theta_deg) in &[(1e-3, 0.0), (1e-2, 20.0), (1e-6, 40.0)] {
        let theta = deg(theta_deg);
        let base = BridgeInput::from_star(R, 0.0, volume_star, theta, GAMMA);
        let s_r = law.rupture_gap(&base).unwrap().unwrap();
        let mut hint = f64::NAN;
        // Gap 200 is the rupture gap itself, where either answer is right to rounding.
        for i in (0..=240).filter(|&i| i != 200) {
            let input = BridgeInput {
                gap: s_r * i as f64 / 200.0,
                ..base
            };
            let cold = law.evaluate(&input).unwrap();
            let warm = law.evaluate_warm(&input, &mut hint).unwrap();
            match (cold, warm) {
                (BridgeOutcome::Bridge(c), BridgeOutcome::Bridge(w)) => {
                    // Same root of the same function, to the solvers' tolerances.
                    let (pc, pw) = (c.filling_angle.unwrap(), w.filling_angle.unwrap());
                    assert!(rel(pw, pc) < 1e-12, "gap {i}: {pw} vs {pc}");
                    assert!(rel(w.force, c.force) < 1e-11);
                    assert_eq!(hint, pw);
                }
                (BridgeOutcome::NoBridge(a), BridgeOutcome::NoBridge(b)) => {
                    assert_eq!(a, b);
                    assert!(hint.is_nan());
                }
                (c, w) => panic!("gap {i}: cold {c:?} warm {w:?}"),
            }
        }
    }
}

#[rstest]
fn toroidal_warm_start_survives_bad_hints(
    #[values(f64::NAN, -1.0, 0.0, 1e-300, 1.0, 1.5, 3.0, f64::INFINITY)] hint: f64,
) {
    let input = BridgeInput::from_star(R, 0.05, 1e-3, 0.0, GAMMA);
    let cold = toroidal::filling_angle(R, input.gap, input.volume, 0.0)
        .unwrap()
        .unwrap();
    let warm = toroidal::filling_angle_warm(R, input.gap, input.volume, 0.0, hint)
        .unwrap()
        .unwrap();
    // A bad hint falls back to the cold solve or converges to the same root.
    assert!(rel(warm, cold) < 1e-12, "hint {hint}: {warm} vs {cold}");
}

#[rstest]
// The window's largest u* is about 64 at s = 0.02 R and 6.9 at 0.1 R (a scan of the
// suction over the window), so u* = 43.8 (a_w = 0.99) has no bridge at 0.1 R.
#[case(0.0, 0.99, true)]
#[case(0.02, 0.99, true)]
#[case(0.1, 0.99, false)]
#[case(0.0, 0.999, true)]
#[case(0.1, 0.999, true)]
fn toroidal_suction_law_is_consistent(#[case] gap_star: f64, #[case] activity: f64, #[case] exists: bool) {
    let water = Liquid::water_25c();
    let dp = water.suction_from_activity(activity).unwrap();
    let gap = gap_star * R;
    let law = Toroidal::boundary();
    let found = law.at_suction(R, gap, dp, 0.0, water.surface_tension).unwrap();
    assert_eq!(
        found.is_some(),
        exists,
        "s* {gap_star}, a_w {activity}: {found:?}"
    );
    let Some(b) = found else { return };
    // The returned bridge has the prescribed suction (root tolerance; u* is O(1..100)).
    let u = toroidal::suction(R, gap, b.filling_angle, 0.0, water.surface_tension);
    assert!(rel(u, dp) < 1e-9, "{u} vs {dp}");
    // Physical branch: the larger of the two filling angles with that suction, i.e. the
    // suction decreases with psi there.
    let u_up = toroidal::suction(R, gap, b.filling_angle * (1.0 + 1e-6), 0.0, water.surface_tension);
    assert!(u_up < u);
    // Volume-controlled evaluation of the same liquid gives back the same bridge.
    let input = BridgeInput::equal(R, gap, b.volume, 0.0, water.surface_tension);
    let out = law.evaluate(&input).unwrap();
    if let BridgeOutcome::Bridge(f) = out {
        assert!(rel(f.filling_angle.unwrap(), b.filling_angle) < 1e-10);
        assert!(rel(f.force, b.force) < 1e-10);
    } else {
        panic!("{out:?}");
    }
}

#[test]
fn toroidal_suction_above_the_window_maximum_is_no_bridge() {
    // At s = 0.25 R the window is narrow and its suction is bounded; u* = 1e4 is beyond it.
    let out = Toroidal::boundary()
        .at_suction(R, 0.25 * R, 1e4 * GAMMA / R, 0.0, GAMMA)
        .unwrap();
    assert!(out.is_none(), "{out:?}");
    // Past the closing gap, no bridge at any suction.
    assert!(Toroidal::boundary()
        .at_suction(R, 0.31 * R, 1.0, 0.0, GAMMA)
        .unwrap()
        .is_none());
    // A negative suction (convex bridge) is outside the toroidal window: an error.
    let err = Toroidal::boundary()
        .at_suction(R, 0.0, -1.0, 0.0, GAMMA)
        .unwrap_err();
    assert!(
        matches!(err, CapillaryError::OutOfRange { name: "suction", .. }),
        "{err:?}"
    );
}

#[test]
fn toroidal_unequal_spheres_use_the_effective_radius() {
    let (r1, r2) = (2e-6, 3e-6);
    let r_eff = 2.0 * r1 * r2 / (r1 + r2);
    let unequal = BridgeInput {
        radius1: r1,
        radius2: r2,
        ..BridgeInput::from_star(r_eff, 0.02, 1e-3, 0.0, GAMMA)
    };
    let equal = BridgeInput::from_star(r_eff, 0.02, 1e-3, 0.0, GAMMA);
    let law = Toroidal::boundary();
    // Same formula, same numbers: only rounding of the harmonic mean differs.
    assert!(
        rel(
            law.evaluate(&unequal).unwrap().force(),
            law.evaluate(&equal).unwrap().force()
        ) < 1e-12
    );
}

// ---------------------------------------------------------------------------------------
// Closed forms: hand-evaluated values and limits.
// ---------------------------------------------------------------------------------------

/// The shared hand-evaluation point: V* = 1e-3, s = 0.05 R, theta = 20 deg, water.
fn hand_point() -> (f64, f64, f64, f64) {
    (0.05 * R, 1e-3 * particle_volume(R), deg(20.0), GAMMA)
}

#[rstest]
// Values evaluated in Python 3 (math module) from the published formulas with YADE's
// coefficients (/tmp script, see the module docs): 1e-12 allows different libm rounding.
#[case("willett-numeric", 3.19590689674224e-07)]
#[case("willett-analytic", 2.939419014082564e-07)]
#[case("rabinovich", 3.6815842105664054e-07)]
#[case("lambert", 2.9555351977248254e-07)]
#[case("soulie", 3.501824989705569e-07)]
#[case("weigert", 4.3463092265182116e-07)]
#[case("easo", 3.501824989705569e-07)]
#[case("washino", 2.9421293282850996e-07)]
fn closed_forms_match_hand_values(#[case] name: &str, #[case] expected: f64) {
    let (gap, volume, theta, gamma) = hand_point();
    let law = AnyLaw::new(name.parse().unwrap());
    let f = law
        .evaluate(&BridgeInput::equal(R, gap, volume, theta, gamma))
        .unwrap()
        .force();
    assert!(rel(f, expected) < 1e-12, "{name}: {f} vs {expected}");
}

#[test]
fn liggghts_laws_with_unequal_spheres_match_hand_values() {
    // Python 3 on LIGGGHTS's formulas (sqrt(R1 R2), R2 = max; R_eff = R1 R2/(R1+R2)).
    let input = BridgeInput {
        radius1: 2e-6,
        radius2: 3e-6,
        gap: 1e-7,
        volume: 1e-19,
        contact_angle: 0.3,
        surface_tension: GAMMA,
    };
    let easo = Easo.evaluate(&input).unwrap().force();
    let washino = Washino.evaluate(&input).unwrap().force();
    // Rounding of different libm implementations only.
    assert!(rel(easo, 4.916905777557606e-07) < 1e-12, "{easo}");
    assert!(rel(washino, 4.267799766223713e-07) < 1e-12, "{washino}");
}

#[rstest]
fn willett_analytic_and_lambert_at_contact_are_two_pi_r_gamma_cos_theta(
    #[values(0.0, 20.0, 40.0, 89.0)] theta_deg: f64,
    #[values(1e-12, 1e-3, 0.05)] volume_star: f64,
) {
    let theta = deg(theta_deg);
    let input = BridgeInput::from_star(R, 0.0, volume_star, theta, GAMMA);
    let expected = 2.0 * PI * R * GAMMA * theta.cos();
    for law in [&WillettAnalytic as &dyn BridgeLaw, &Lambert] {
        // Exact at S = 0 (published formulas); rounding only.
        assert!(
            rel(law.evaluate(&input).unwrap().force(), expected) < 1e-14,
            "{}",
            law.name()
        );
    }
}

#[rstest]
fn rabinovich_contact_limit(
    #[values(0.0, 30.0)] theta_deg: f64,
    #[values(1e-12, 1e-3, 0.05)] volume_star: f64,
) {
    let theta = deg(theta_deg);
    let volume = volume_star * particle_volume(R);
    // s -> 0+: d_sp -> sqrt(2V/(pi R))/2, so s/(2 d_sp) -> 0, and alpha -> (2V/(pi R^3))^(1/4)
    // (Rabinovich 2005 eqs. 19, 20, A3 on paper).
    let alpha0 = (2.0 * volume / (PI * R * R * R)).powf(0.25);
    let expected = 2.0 * PI * R * GAMMA * (theta.cos() + alpha0.sin() * (theta + alpha0).sin());
    let at = |s: f64| {
        Rabinovich
            .evaluate(&BridgeInput::equal(R, s, volume, theta, GAMMA))
            .unwrap()
            .force()
    };
    // At s = 0 exactly: the limit, to rounding.
    assert!(rel(at(0.0), expected) < 1e-14);
    // At s = 1e-12 R the first term differs from the limit by ~ s/sqrt(V/R) <= 1e-6.
    assert!(
        rel(at(1e-12 * R), expected) < 1e-5,
        "{} vs {expected}",
        at(1e-12 * R)
    );
    // For a vanishing bridge the limit is 2 pi R gamma cos theta (alpha0 ~ 1e-3 at V* = 1e-12).
    if volume_star == 1e-12 {
        assert!(rel(at(0.0), 2.0 * PI * R * GAMMA * theta.cos()) < 2e-3);
    }
}

#[test]
fn washino_jumps_at_contact_as_liggghts_does() {
    let volume = 1e-3 * particle_volume(R);
    let at = |s: f64| {
        Washino
            .evaluate(&BridgeInput::equal(R, s, volume, 0.0, GAMMA))
            .unwrap()
            .force()
    };
    let r_eff = R / 2.0;
    // Touching: LIGGGHTS's overlap branch at zero overlap, 2 pi R_eff gamma (exact).
    assert!(rel(at(0.0), 2.0 * PI * r_eff * GAMMA) < 1e-14);
    // Just apart: the Rabinovich limit with R_eff, alpha0 = (2V/(pi R_eff^3))^(1/4).
    let alpha0 = (2.0 * volume / (PI * r_eff.powi(3))).powf(0.25);
    let limit = 2.0 * PI * r_eff * GAMMA * (1.0 + alpha0.sin() * alpha0.sin());
    assert!(rel(at(1e-12 * R), limit) < 1e-5);
    // Overlap branch grows with overlap (LIGGGHTS's surfacesIntersect), hand formula.
    let overlap = 1e-3 * R;
    let expected = 2.0 * PI * r_eff * GAMMA * (1.0 + overlap * (PI * r_eff / (2.0 * volume)).sqrt());
    assert!(
        rel(
            closed_form::washino_force_overlap(R, R, overlap, volume, 0.0, GAMMA),
            expected
        ) < 1e-14
    );
}

#[rstest]
#[case(0.0005, 0.9228)]
#[case(0.001, 0.9077)]
#[case(0.005, 0.8598)]
#[case(0.01, 0.8317)]
#[case(0.04, 0.7559)]
fn willett_numeric_is_within_three_percent_of_exact_at_contact(#[case] volume_star: f64, #[case] exact: f64) {
    // Physics.md: Willett numeric is the best closed form, +-3 % of the exact solution;
    // the exact contact values are physics.md's (section 3).
    let input = BridgeInput::from_star(R, 0.0, volume_star, 0.0, GAMMA);
    let f = force_willett(WillettNumeric.evaluate(&input).unwrap().force(), GAMMA, R);
    assert!(rel(f, exact) < 0.03, "V* {volume_star}: {f} vs exact {exact}");
}

#[test]
fn easo_equals_soulie_for_equal_spheres() {
    // Same fit: sqrt(R R) = R, R2 = R, V* = V/R^3. Rounding only.
    for volume_star in [1e-6, 1e-3, 0.05] {
        for gap_star in [0.0, 0.01, 0.1] {
            let input = BridgeInput::from_star(R, gap_star, volume_star, deg(25.0), GAMMA);
            let (e, s) = (Easo.evaluate(&input).unwrap(), Soulie.evaluate(&input).unwrap());
            if e.exists() && s.exists() {
                assert!(rel(e.force(), s.force()) < 1e-14);
            }
        }
    }
}

#[test]
fn washino_is_rabinovich_with_half_the_radius() {
    let volume = 1e-3 * particle_volume(R);
    for gap_star in [1e-6, 0.01, 0.05, 0.1] {
        let w = closed_form::washino_force(R, R, gap_star * R, volume, deg(15.0), GAMMA);
        let r = closed_form::rabinovich_force(R / 2.0, gap_star * R, volume, deg(15.0), GAMMA);
        // Same formula written in two orders: rounding only.
        assert!(rel(w, r) < 1e-13, "{w} vs {r}");
    }
}

#[test]
fn weigert_nan_case_is_outside_the_law_domain() {
    // V* = 0.3 at contact: YADE's asin argument (V/(0.12 Ca Ct (2R)^3))^(1/4) = 1.07 > 1.
    let input = BridgeInput::from_star(R, 0.0, 0.3, 0.0, GAMMA);
    assert!(closed_form::weigert_force(R, 0.0, input.volume, 0.0, GAMMA).is_nan());
    assert_eq!(
        Weigert.evaluate(&input).unwrap(),
        BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain)
    );
    // Large contact angle and volume: YADE's value is negative (repulsive), -0.1084 in
    // F/(2 pi R gamma) by hand at 85 deg, V* = 0.01; also outside the domain here.
    let input = BridgeInput::from_star(R, 0.0, 0.01, deg(85.0), GAMMA);
    let raw = force_willett(
        closed_form::weigert_force(R, 0.0, input.volume, deg(85.0), GAMMA),
        GAMMA,
        R,
    );
    assert!((raw + 0.1084).abs() < 5e-5, "{raw}");
    assert_eq!(
        Weigert.evaluate(&input).unwrap(),
        BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain)
    );
}

#[test]
fn liggghts_contact_angle_trap_and_bond_volumes() {
    // LIGGGHTS 3.8.0 uses 0.5 theta_i theta_j (radians).
    let t = deg(30.0);
    assert_eq!(closed_form::liggghts_effective_contact_angle(t, t), 0.5 * t * t);
    // Easo bond volume for equal spheres: (1 - sqrt(3)/2) V_p c = 0.134 V_p c (peers.md).
    let c = 0.01;
    let v = closed_form::easo_bond_volume(R, R, c, c);
    assert!(rel(v, (1.0 - 3f64.sqrt() / 2.0) * particle_volume(R) * c) < 1e-14);
    assert!((v / (particle_volume(R) * c) - 0.134).abs() < 5e-4);
    // Washino: 0.05 (V_i + V_j) by default.
    let w = closed_form::washino_bond_volume(R, R, c, c, 0.05);
    assert!(rel(w, 0.1 * particle_volume(R) * c) < 1e-14);
    // Below LIGGGHTS's cgs threshold, no force.
    let tiny = BridgeInput::equal(R, 0.0, 0.5 * closed_form::LIGGGHTS_MIN_BOND_VOLUME, 0.0, GAMMA);
    assert_eq!(
        Easo.evaluate(&tiny).unwrap(),
        BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid)
    );
    assert_eq!(
        Washino.evaluate(&tiny).unwrap(),
        BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid)
    );
}

// ---------------------------------------------------------------------------------------
// Rupture rules.
// ---------------------------------------------------------------------------------------

#[test]
fn rupture_rules_match_hand_values() {
    // Lian: (1 + theta/2) V^(1/3); V = 1e-18 m^3 -> 1e-6 m. Rounding only.
    assert!(rel(rupture::lian(1e-18, 0.0), 1e-6) < 1e-15);
    assert!(rel(rupture::lian(1e-18, 0.5), 1.25e-6) < 1e-15);
    // Willett: V/R^3 = 1e-3 -> (0.1 + 0.1 * 0.01) R = 0.101 R, times (1 + theta/2).
    let v = 1e-3 * R * R * R;
    assert!(rel(rupture::willett(v, R, 0.0), 0.101 * R) < 1e-14);
    assert!(rel(rupture::willett(v, R, 0.4), 1.2 * 0.101 * R) < 1e-14);
}

#[rstest]
fn closed_form_rupture_is_sharp(
    #[values(1e-12, 1e-4, 1e-2, 0.05)] volume_star: f64,
    #[values(0.0, 30.0)] theta_deg: f64,
) {
    for (name, law) in closed_forms() {
        let probe = BridgeInput::from_star(R, 0.0, volume_star, deg(theta_deg), GAMMA);
        if volume_star == 1e-12 && (name == "easo" || name == "washino") {
            // 5e-29 m^3 is below LIGGGHTS's bond-volume threshold: no liquid.
            let no_liquid = BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid);
            assert_eq!(law.evaluate(&probe).unwrap(), no_liquid);
            continue;
        }
        let s_c = law.rupture_gap(&probe).unwrap().unwrap();
        let at = |s: f64| law.evaluate(&BridgeInput { gap: s, ..probe }).unwrap();
        let before = at(s_c * (1.0 - 1e-10));
        // Just before rupture: a positive force, or a domain answer (Weigert; Willett numeric below its range).
        match before {
            BridgeOutcome::Bridge(f) => assert!(f.force.is_finite() && f.force > 0.0, "{name}"),
            BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain) => {
                assert!(name == "weigert" || volume_star == 1e-12)
            }
            other => panic!("{name}: {other:?} before rupture"),
        }
        // At and after: beyond rupture (YADE and LIGGGHTS both test s < s_c).
        for s in [s_c, s_c * (1.0 + 1e-10), 1.5 * s_c, 10.0 * s_c] {
            assert_eq!(
                at(s),
                BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture),
                "{name} at {s}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// Hard cases and properties over grids, for every law of this file.
// ---------------------------------------------------------------------------------------

fn assert_sane(name: &str, out: &BridgeOutcome, context: &str) {
    if let BridgeOutcome::Bridge(f) = out {
        assert!(
            f.force.is_finite() && f.force >= 0.0,
            "{name} {context}: force {}",
            f.force
        );
        if let Some(p) = f.filling_angle {
            assert!(p.is_finite(), "{name} {context}: filling angle {p}");
        }
        if let Some(u) = f.suction {
            assert!(u.is_finite(), "{name} {context}: suction {u}");
        }
    }
}

#[rstest]
fn hard_cases_give_finite_answers_or_errors(
    #[values(0.0, 1e-12, 1e-6, 0.1, 0.3)] gap_star: f64,
    #[values(1e-12, 1e-9, 1e-3, 0.05, 0.2)] volume_star: f64,
    #[values(0.0, 45.0, 89.0, 89.999)] theta_deg: f64,
) {
    let input = BridgeInput::from_star(R, gap_star, volume_star, deg(theta_deg), GAMMA);
    for (name, law) in my_laws() {
        let out = law.evaluate(&input).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_sane(
            name,
            &out,
            &format!("s* {gap_star} V* {volume_star} theta {theta_deg}"),
        );
        // A prepared form is an error or answers a finite, non-negative force.
        if let Ok(prepared) = law.prepare(&BridgeSpec::of(&input)) {
            if let Some(f) = prepared.force(input.gap) {
                assert!(f.is_finite() && f >= 0.0, "{name}: prepared force {f}");
            }
        }
        let s_c = law.rupture_gap(&input).unwrap();
        assert!(s_c.is_some_and(|s| s.is_finite() && s >= 0.0), "{name}: {s_c:?}");
    }
}

#[test]
fn vanishing_toroidal_bridge_at_contact_pulls_two_pi_r_gamma() {
    // V* = 1e-12: psi ~ 1.3e-3, F/(2 pi R gamma) = 1 - O(psi) (physics.md's limit).
    let input = BridgeInput::from_star(R, 0.0, 1e-12, 0.0, GAMMA);
    let f = force_willett(Toroidal::boundary().evaluate(&input).unwrap().force(), GAMMA, R);
    assert!((f - 1.0).abs() < 1e-3, "{f}");
    // A 1e-12 R gap barely changes it (continuity at contact).
    let f2 = force_willett(
        Toroidal::boundary()
            .evaluate(&BridgeInput {
                gap: 1e-12 * R,
                ..input
            })
            .unwrap()
            .force(),
        GAMMA,
        R,
    );
    assert!(rel(f2, f) < 1e-3, "{f2} vs {f}");
}

#[test]
fn zero_volume_is_no_liquid() {
    for (name, law) in my_laws() {
        let input = BridgeInput::equal(R, 0.01 * R, 0.0, 0.0, GAMMA);
        assert_eq!(
            law.evaluate(&input).unwrap(),
            BridgeOutcome::NoBridge(NoBridgeReason::NoLiquid),
            "{name}"
        );
    }
}

#[rstest]
#[case("volume", BridgeInput::equal(R, 0.0, -1e-20, 0.0, GAMMA), -1e-20)]
#[case("volume", BridgeInput::equal(R, 0.0, f64::NAN, 0.0, GAMMA), f64::NAN)]
#[case(
    "volume",
    BridgeInput::equal(R, 0.0, f64::INFINITY, 0.0, GAMMA),
    f64::INFINITY
)]
#[case("gap", BridgeInput::equal(R, -1e-9, 1e-20, 0.0, GAMMA), -1e-9)]
#[case("gap", BridgeInput::equal(R, f64::NAN, 1e-20, 0.0, GAMMA), f64::NAN)]
#[case("radius1", BridgeInput::equal(-R, 0.0, 1e-20, 0.0, GAMMA), -R)]
#[case("radius1", BridgeInput::equal(0.0, 0.0, 1e-20, 0.0, GAMMA), 0.0)]
#[case("radius2", BridgeInput { radius2: f64::INFINITY, ..BridgeInput::equal(R, 0.0, 1e-20, 0.0, GAMMA) }, f64::INFINITY)]
#[case("surface_tension", BridgeInput::equal(R, 0.0, 1e-20, 0.0, 0.0), 0.0)]
#[case("surface_tension", BridgeInput::equal(R, 0.0, 1e-20, 0.0, -0.07), -0.07)]
#[case("contact_angle", BridgeInput::equal(R, 0.0, 1e-20, PI / 2.0, GAMMA), PI / 2.0)]
#[case("contact_angle", BridgeInput::equal(R, 0.0, 1e-20, -0.1, GAMMA), -0.1)]
#[case("contact_angle", BridgeInput::equal(R, 0.0, 1e-20, f64::NAN, GAMMA), f64::NAN)]
fn bad_input_is_an_error_naming_the_parameter(
    #[case] param: &str,
    #[case] input: BridgeInput,
    #[case] value: f64,
) {
    for (name, law) in my_laws() {
        for err in [
            law.evaluate(&input).unwrap_err(),
            law.rupture_gap(&input).unwrap_err(),
        ] {
            let (n, v) = match &err {
                CapillaryError::NonFinite { name, value } => (*name, *value),
                CapillaryError::OutOfRange { name, value, .. } => (*name, *value),
                other => panic!("{name}: unexpected {other:?}"),
            };
            assert_eq!(n, param, "{name}: {err}");
            assert!(v == value || (v.is_nan() && value.is_nan()), "{name}: {err}");
            assert!(err.to_string().contains(param), "{name}: message '{err}'");
        }
    }
}

#[test]
fn toroidal_free_functions_reject_bad_input() {
    assert!(matches!(
        toroidal::filling_angle(R, 0.0, -1.0, 0.0),
        Err(CapillaryError::OutOfRange { name: "volume", .. })
    ));
    assert!(matches!(
        toroidal::filling_angle(R, f64::NAN, 1e-20, 0.0),
        Err(CapillaryError::NonFinite { name: "gap", .. })
    ));
    assert!(matches!(
        toroidal::rupture_gap(-R, 1e-20, 0.0),
        Err(CapillaryError::OutOfRange { name: "radius", .. })
    ));
    assert!(matches!(
        toroidal::rupture_gap(R, 1e-20, 2.0),
        Err(CapillaryError::OutOfRange {
            name: "contact_angle",
            ..
        })
    ));
    assert!(toroidal::condensation_window(R, -1.0, 0.0).is_none());
    assert!(toroidal::condensation_window(R, 0.0, f64::NAN).is_none());
}

/// Gaps from contact to just below the law's rupture gap.
fn gaps_to_rupture(law: &dyn BridgeLaw, probe: &BridgeInput, n: usize) -> Vec<f64> {
    let s_c = law.rupture_gap(probe).unwrap().unwrap();
    (0..n).map(|i| s_c * i as f64 / n as f64).collect()
}

#[rstest]
fn properties_over_a_grid(
    #[values(1e-5, 1e-4, 1e-3, 1e-2, 0.05)] volume_star: f64,
    #[values(0.0, 20.0, 40.0)] theta_deg: f64,
) {
    let theta = deg(theta_deg);
    for (name, law) in my_laws() {
        let probe = BridgeInput::from_star(R, 0.0, volume_star, theta, GAMMA);
        if law.rupture_gap(&probe).unwrap() == Some(0.0) {
            // Toroidal at V* = 0.05, 40 deg: more liquid than any window holds.
            assert!(
                name.starts_with("toroidal") && !law.evaluate(&probe).unwrap().exists(),
                "{name}"
            );
            continue;
        }
        let gaps = gaps_to_rupture(law.as_ref(), &probe, 40);
        let forces: Vec<f64> = gaps
            .iter()
            .map(|&s| {
                let out = law.evaluate(&BridgeInput { gap: s, ..probe }).unwrap();
                assert_sane(name, &out, &format!("V* {volume_star} theta {theta_deg} gap {s}"));
                // Below rupture every law of this file has a bridge on this grid.
                assert!(out.exists(), "{name}: no bridge at {s} below rupture: {out:?}");
                out.force()
            })
            .collect();
        // Continuous at contact: dF/ds ~ F / sqrt(V/R) <= F / (5e-3 R) here, so a 1e-9 R
        // step changes F by < 1e-6 F. Washino jumps by design (LIGGGHTS; tested above).
        if name != "washino" {
            let f_near = law
                .evaluate(&BridgeInput {
                    gap: 1e-9 * R,
                    ..probe
                })
                .unwrap()
                .force();
            assert!(
                rel(f_near, forces[0]) < 1e-4,
                "{name} V* {volume_star}: {f_near} vs {}",
                forces[0]
            );
        }
        // Decreasing with the gap for the closed forms (Washino from its first positive gap).
        if !name.starts_with("toroidal") {
            let start = usize::from(name == "washino");
            for w in forces[start..].windows(2) {
                // 1e-12: rounding of the formulas between neighbouring gaps.
                assert!(
                    w[1] <= w[0] * (1.0 + 1e-12),
                    "{name} V* {volume_star} theta {theta_deg}: {forces:?}"
                );
            }
        }
        // Zero beyond rupture.
        let s_c = law.rupture_gap(&probe).unwrap().unwrap();
        for s in [s_c * (1.0 + 1e-10), 2.0 * s_c, 1e3 * R] {
            let out = law.evaluate(&BridgeInput { gap: s, ..probe }).unwrap();
            assert!(
                !out.exists() && out.force() == 0.0,
                "{name}: {out:?} at {s} beyond rupture {s_c}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// Kelvin equation: physics.md section 5.
// ---------------------------------------------------------------------------------------

#[test]
fn kelvin_numbers_match_physics_md() {
    let water = Liquid::water_25c();
    // 0.5246 nm: half a unit of the last digit quoted.
    assert!(
        (water.kelvin_length() * 1e9 - 0.5246).abs() < 5e-5,
        "{}",
        water.kelvin_length()
    );
    // u* = 43.8 at a_w = 0.99 and 4.36 at 0.999 (R = 2.285 um): half a unit of the last digit.
    let u99 = water.suction_star_from_activity(0.99, R).unwrap();
    let u999 = water.suction_star_from_activity(0.999, R).unwrap();
    assert!((u99 - 43.8).abs() < 0.05, "{u99}");
    assert!((u999 - 4.36).abs() < 0.005, "{u999}");
}

#[rstest]
fn kelvin_round_trips(#[values(0.5, 0.9, 0.99, 0.9997)] activity: f64) {
    let water = Liquid::water_25c();
    let dp = water.suction_from_activity(activity).unwrap();
    // exp(ln a) round trip: rounding only.
    assert!(rel(water.activity_from_suction(dp).unwrap(), activity) < 1e-14);
    let r_c = water.kelvin_radius_from_activity(activity).unwrap();
    // r_c = -2 l_K / ln a_w (seed eq. 2 with eq. 1): rounding only.
    assert!(rel(r_c, -2.0 * water.kelvin_length() / activity.ln()) < 1e-14);
    assert!(rel(water.suction_from_kelvin_radius(r_c).unwrap(), dp) < 1e-14);
    assert!(rel(water.activity_from_kelvin_radius(r_c).unwrap(), activity) < 1e-14);
}

#[test]
fn kelvin_rejects_bad_input() {
    let water = Liquid::water_25c();
    assert!(matches!(
        water.suction_from_activity(0.0),
        Err(CapillaryError::OutOfRange { name: "activity", .. })
    ));
    assert!(matches!(
        water.suction_from_activity(f64::NAN),
        Err(CapillaryError::NonFinite { name: "activity", .. })
    ));
    assert!(matches!(
        water.kelvin_radius_from_activity(1.0),
        Err(CapillaryError::OutOfRange { name: "activity", .. })
    ));
    assert!(matches!(
        water.kelvin_radius_from_suction(0.0),
        Err(CapillaryError::OutOfRange { name: "suction", .. })
    ));
    assert!(matches!(
        Liquid::new(-0.07, 1.8e-5, 298.0),
        Err(CapillaryError::OutOfRange {
            name: "surface_tension",
            ..
        })
    ));
    assert!(matches!(
        Liquid::new(0.07, 1.8e-5, f64::INFINITY),
        Err(CapillaryError::NonFinite {
            name: "temperature",
            ..
        })
    ));
}

// ---------------------------------------------------------------------------------------
// AnyLaw and helpers.
// ---------------------------------------------------------------------------------------

#[test]
fn any_law_round_trips_its_kind_and_dispatches() {
    for kind in LawKind::ALL {
        let law = AnyLaw::new(kind);
        assert_eq!(law.kind(), kind);
        assert_eq!(law.name(), kind.name());
        assert_eq!(kind.name().parse::<LawKind>().unwrap(), kind);
    }
    let input = BridgeInput::from_star(R, 0.05, 1e-3, deg(10.0), GAMMA);
    for (name, law) in my_laws() {
        let any = AnyLaw::new(name.parse().unwrap());
        assert_eq!(
            any.evaluate(&input).unwrap(),
            law.evaluate(&input).unwrap(),
            "{name}"
        );
        assert_eq!(
            any.rupture_gap(&input).unwrap(),
            law.rupture_gap(&input).unwrap(),
            "{name}"
        );
    }
    assert!(AnyLaw::new(LawKind::Toroidal).suction_law().is_some());
    assert!(AnyLaw::new(LawKind::Soulie).suction_law().is_none());
}

#[test]
fn star_helpers() {
    let input = BridgeInput::from_star(R, 0.2, 0.01, 0.0, GAMMA);
    assert!(rel(input.gap, 0.2 * R) < 1e-15);
    assert!(rel(input.volume, 0.01 * 4.0 / 3.0 * PI * R.powi(3)) < 1e-15);
    // F* = F / (gamma 2R): 2 pi R gamma is pi in F*.
    assert!(rel(force_star(2.0 * PI * R * GAMMA, GAMMA, R), PI) < 1e-15);
    assert!(rel(force_willett(2.0 * PI * R * GAMMA, GAMMA, R), 1.0) < 1e-15);
}

// ---------------------------------------------------------------------------------------
// Against YADE 2023.02a itself (tests/data/yade_pairs.py wrote tests/data/yade_pairs.csv).
// ---------------------------------------------------------------------------------------

#[test]
fn yade_laws_reproduce_yade_2023_02a() {
    let csv = include_str!("data/yade_pairs.csv");
    let mut checked = [0usize; 3];
    let mut max_rel = 0.0f64;
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| {
            f[i].parse::<f64>()
                .unwrap_or_else(|_| panic!("field {i} of '{line}'"))
        };
        let law: Box<dyn BridgeLaw> = match f[0] {
            "Willett_numeric" => Box::new(WillettNumeric),
            "Willett_analytic" => Box::new(WillettAnalytic),
            "Weigert" => Box::new(Weigert),
            "Rabinovich" => Box::new(Rabinovich),
            "Lambert" => Box::new(Lambert),
            "Soulie" => Box::new(Soulie),
            other => panic!("unknown CapillarType {other}"),
        };
        let input = BridgeInput {
            radius1: num(1),
            radius2: num(2),
            gap: num(5),
            volume: num(3),
            // As YADE converts it: theta * M_PI / 180.
            contact_angle: num(4) * PI / 180.0,
            surface_tension: GAMMA,
        };
        let (yade_force, active) = (num(7), f[8] == "1");
        let out = law.evaluate(&input).unwrap();
        if !active {
            // YADE erased the interaction: past its rupture distance.
            assert_eq!(
                out,
                BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture),
                "{line}"
            );
            checked[0] += 1;
        } else if yade_force.is_nan() || yade_force < 0.0 {
            // YADE's NaN (Weigert's asin) or a repulsive value: outside the law's domain here.
            assert_eq!(
                out,
                BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain),
                "{line}"
            );
            checked[1] += 1;
        } else {
            // Peers.md: YADE in double agrees to ~1e-9 relative (its gap carries ~1e-16 x 2R
            // absolute error, and we evaluate at the gap it recorded).
            let ours = out.force();
            assert!(rel(ours, yade_force) < 1e-9, "{line}: ours {ours}");
            max_rel = max_rel.max(rel(ours, yade_force));
            checked[2] += 1;
        }
    }
    // The file covers every branch: ruptured, outside the domain, and forces.
    assert!(checked.iter().all(|&n| n > 0), "{checked:?}");
    println!("YADE rows (ruptured, outside domain, forces) = {checked:?}; max relative force difference {max_rel:e}");
}

// ---------------------------------------------------------------------------------------
// Against LIGGGHTS-PUBLIC 3.8.0 itself (tests/data/liggghts_pairs.py wrote the CSV).
// ---------------------------------------------------------------------------------------

#[test]
fn liggghts_laws_reproduce_liggghts_3_8_0() {
    let csv = include_str!("data/liggghts_pairs.csv");
    let (mut forces, mut ruptured, mut max_rel) = (0usize, 0usize, 0.0f64);
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let num = |i: usize| {
            f[i].parse::<f64>()
                .unwrap_or_else(|_| panic!("field {i} of '{line}'"))
        };
        let (r1, r2, content, theta_deg, gap, liggghts_force) =
            (num(1), num(2), num(3), num(4), num(5), num(6));
        // LIGGGHTS converts degrees to radians, then uses 0.5 theta_i theta_j (the trap).
        let theta =
            closed_form::liggghts_effective_contact_angle(theta_deg * PI / 180.0, theta_deg * PI / 180.0);
        let (law, volume): (Box<dyn BridgeLaw>, f64) = match f[0] {
            "easo" => (
                Box::new(Easo),
                closed_form::easo_bond_volume(r1, r2, content, content),
            ),
            "washino" => (
                Box::new(Washino),
                closed_form::washino_bond_volume(r1, r2, content, content, 0.05),
            ),
            other => panic!("unknown model {other}"),
        };
        let input = BridgeInput {
            radius1: r1,
            radius2: r2,
            gap,
            volume,
            contact_angle: theta,
            surface_tension: GAMMA,
        };
        let out = law.evaluate(&input).unwrap();
        if liggghts_force == 0.0 {
            assert_eq!(
                out,
                BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture),
                "{line}"
            );
            ruptured += 1;
        } else {
            // LIGGGHTS prints 15 digits and writes 4/3 as 1.333333333: 1e-6 is the issue's
            // tolerance for LIGGGHTS, with room to spare.
            let ours = out.force();
            assert!(rel(ours, liggghts_force) < 1e-6, "{line}: ours {ours}");
            max_rel = max_rel.max(rel(ours, liggghts_force));
            forces += 1;
        }
    }
    assert!(forces > 0 && ruptured > 0);
    println!(
        "LIGGGHTS rows: {forces} forces, {ruptured} ruptured; max relative force difference {max_rel:e}"
    );
}

#[rstest]
fn toroidal_suction_hard_cases(
    #[values(0.0, 1e-12, 1e-6, 0.1, 0.3, 0.31)] gap_star: f64,
    #[values(0.0, 1e-3, 1.0, 43.8, 1e6)] suction_star: f64,
    #[values(0.0, 45.0, 89.9)] theta_deg: f64,
) {
    let dp = suction_star * GAMMA / R;
    let theta = deg(theta_deg);
    let found = Toroidal::gorge()
        .at_suction(R, gap_star * R, dp, theta, GAMMA)
        .unwrap();
    if let Some(b) = found {
        // A bridge at a suction is finite, attractive, inside the window, with liquid.
        assert!(b.force.is_finite() && b.force >= 0.0, "{b:?}");
        assert!(b.volume.is_finite() && b.volume >= 0.0, "{b:?}");
        let (lo, hi) = toroidal::condensation_window(R, gap_star * R, theta).unwrap();
        assert!(
            b.filling_angle >= lo && b.filling_angle <= hi,
            "{b:?} outside [{lo}, {hi}]"
        );
    }
    // Past the closing gap nothing condenses.
    if gap_star * R > toroidal::window_closing_gap(R, theta) {
        assert!(found.is_none());
    }
    assert!(matches!(
        Toroidal::gorge().at_suction(R, gap_star * R, f64::NAN, theta, GAMMA),
        Err(CapillaryError::NonFinite { name: "suction", .. })
    ));
}
