//! Verification of the constant-suction (humidity via Kelvin) capillary stage against an
//! independent toroidal reference written here from the seed's equations: the suction from
//! the Kelvin equation with the constants of physics.md section 5, the filling angle solved
//! from seed eqs. 1-3 by a grid scan and bisection on the physical (larger-angle) branch,
//! the force from seed eq. 4, and the liquid volume by Simpson quadrature of the toroidal
//! meridian (not the closed form the library uses).

use std::f64::consts::PI;

use caking_capillary::kelvin::Liquid;
use caking_capillary::toroidal::Toroidal;
use caking_engine::{
    Composed, ConstantSuctionStage, Domain, Formation, LinearSpringDashpot, Off, Particles, Settings,
    Simulation, Sphere, SuctionParams, Vec3, Wetting,
};
use rstest::rstest;

/// The seed's particle radius [m].
const R: f64 = 2.285e-6;
/// Water at 25 C (physics.md section 5): surface tension [N/m], molar volume [m^3/mol], T [K].
const GAMMA: f64 = 0.07197;
const V_M: f64 = 1.8069e-5;
const T: f64 = 298.15;
const R_GAS: f64 = 8.314_462_618;

/// Kelvin suction -(R_g T / V_m) ln a_w [Pa] (seed eq. 2).
fn kelvin_suction(activity: f64) -> f64 {
    -(R_GAS * T / V_M) * activity.ln()
}

/// (rho1, rho2) [m] of the toroidal bridge, seed eq. 3 (h the half gap).
fn radii(h: f64, psi: f64) -> (f64, f64) {
    let rho1 = (R * (1.0 - psi.cos()) + h) / psi.cos();
    let rho2 = R * psi.sin() - rho1 * (1.0 - psi.sin());
    (rho1, rho2)
}

/// Suction gamma (1/rho1 - 1/rho2) [Pa] (seed eq. 1), NaN outside the window rho2 >= rho1 > 0.
fn suction_of(h: f64, psi: f64) -> f64 {
    let (r1, r2) = radii(h, psi);
    if r1 > 0.0 && r2 >= r1 {
        GAMMA * (1.0 / r1 - 1.0 / r2)
    } else {
        f64::NAN
    }
}

/// Filling angle at suction `dp` and gap `s` (theta = 0): the largest psi where the suction
/// crosses `dp` (the branch continuous with the contact solution), or None.
fn reference_psi(s: f64, dp: f64) -> Option<f64> {
    let h = 0.5 * s;
    let n = 20_000;
    let top = 0.5 * PI - 1e-9;
    let mut prev: Option<(f64, f64)> = None;
    // Scan downwards from pi/2: the first crossing met is the physical root.
    for k in (1..=n).rev() {
        let psi = top * k as f64 / n as f64;
        let f = suction_of(h, psi) - dp;
        if let Some((p0, f0)) = prev {
            if f.is_finite() && f0.is_finite() && (f >= 0.0) != (f0 >= 0.0) {
                let (mut a, mut b) = (psi, p0);
                for _ in 0..200 {
                    let m = 0.5 * (a + b);
                    if (suction_of(h, m) - dp >= 0.0) == (f >= 0.0) {
                        a = m;
                    } else {
                        b = m;
                    }
                }
                return Some(0.5 * (a + b));
            }
        }
        prev = Some((psi, f));
    }
    None
}

/// Boundary force, seed eq. 4 (theta = 0) [N].
fn reference_force(s: f64, psi: f64) -> f64 {
    let (r1, r2) = radii(0.5 * s, psi);
    2.0 * PI * R * GAMMA * psi.sin() * (psi.sin() + 0.5 * R * psi.sin() * (1.0 / r1 - 1.0 / r2))
}

/// Liquid volume [m^3]: the solid of revolution under the meridian circle (centre at axial
/// distance 0, radial distance rho1 + rho2, radius rho1) between the two contact lines, minus
/// the two spherical caps inside it; Simpson's rule with 2000 intervals.
fn reference_volume(s: f64, psi: f64) -> f64 {
    let h = 0.5 * s;
    let (r1, r2) = radii(h, psi);
    let xc = h + R * (1.0 - psi.cos());
    let y = |x: f64| r1 + r2 - (r1 * r1 - x * x).sqrt();
    let n = 2000;
    let dx = xc / n as f64;
    let mut sum = 0.0;
    for k in 0..=n {
        let x = k as f64 * dx;
        let w = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        sum += w * PI * y(x) * y(x);
    }
    let half = sum * dx / 3.0;
    let a = R * (1.0 - psi.cos());
    let cap = PI * a * a * (3.0 * R - a) / 3.0;
    2.0 * (half - cap)
}

/// Two equal spheres at gap `s` on the x axis, at rest, with a condensation stage.
fn pair(
    s: f64,
    activity: f64,
) -> Simulation<Composed<LinearSpringDashpot, Off>, ConstantSuctionStage<Toroidal>> {
    let spheres = [
        Sphere::at_rest(Vec3::new(-R - 0.5 * s, 0.0, 0.0), R, 1500.0),
        Sphere::at_rest(Vec3::new(R + 0.5 * s, 0.0, 0.0), R, 1500.0),
    ];
    let domain = Domain::new(
        Vec3::new(-10.0 * R, -10.0 * R, -10.0 * R),
        Vec3::new(10.0 * R, 10.0 * R, 10.0 * R),
        [false; 3],
    )
    .expect("box");
    let params = SuctionParams::from_humidity(
        &Liquid::water_25c(),
        activity,
        0.0,
        Formation::Condensation { cutoff_ratio: 0.3 },
        0.0,
    )
    .expect("valid humidity");
    let stage = ConstantSuctionStage::new(Toroidal::boundary(), params).expect("toroidal has a suction form");
    let contact = Composed {
        normal: LinearSpringDashpot::new(100.0, 1.0).expect("valid"),
        tangential: Off,
    };
    let settings = Settings::new(1e-9);
    Simulation::new(
        Particles::new(&spheres).expect("valid"),
        domain,
        contact,
        stage,
        settings,
    )
    .expect("scene")
}

/// The suction of the stage is Kelvin's at the humidity given.
#[rstest]
fn suction_follows_kelvin(#[values(0.9, 0.99, 0.999, 1.0)] activity: f64) {
    let sim = pair(0.01 * R, activity);
    let want = kelvin_suction(activity).max(0.0);
    // Same formula, different evaluation order: a few ulps.
    assert!(
        (sim.wetting().params.suction - want).abs() <= 1e-12 * want.max(1.0),
        "a_w {activity}: suction {} vs Kelvin {want}",
        sim.wetting().params.suction
    );
}

/// A pair pulled apart at constant suction: at every gap the force equals seed eq. 4 at the
/// filling angle solved from the Kelvin suction, the volume equals the quadrature of the
/// toroidal profile (condensing or evaporating as the gap changes, and tracked in the
/// liquid total), and the bridge ruptures between the last gap where the reference has a
/// bridge and the first where it has none, its last volume counted as evaporated.
#[rstest]
fn pair_pulled_apart_at_constant_suction(#[values(0.99, 0.999)] activity: f64) {
    let dp = kelvin_suction(activity);
    let mut sim = pair(0.0, activity);
    assert_eq!(sim.wetting().bridges().len(), 1, "a bridge condenses at contact");
    let ds = 0.002 * R;
    let mut last_volume = f64::NAN;
    let mut volumes = Vec::new();
    for k in 0..400 {
        let s = k as f64 * ds;
        sim.particles.position[0] = Vec3::new(-R - 0.5 * s, 0.0, 0.0);
        sim.particles.position[1] = Vec3::new(R + 0.5 * s, 0.0, 0.0);
        sim.compute_forces().expect("forces");
        let reference = reference_psi(s, dp);
        let live = sim.wetting().bridges().len();
        match reference {
            Some(psi) => {
                assert_eq!(
                    live, 1,
                    "a_w {activity}: gap {s:e}: the reference has a bridge (psi {psi})"
                );
                let f = sim.wetting().evaluations()[0].magnitude;
                let f_ref = reference_force(s, psi);
                // Both roots are converged to ~1e-12 in psi; the force is smooth in psi.
                assert!(
                    (f - f_ref).abs() <= 1e-8 * f_ref,
                    "a_w {activity}: gap {s:e}: force {f:e} vs {f_ref:e}"
                );
                // x component of the force on particle 0: the bridge pulls it towards +x.
                assert!((sim.particles.force[0].x - f).abs() <= 1e-12 * f);
                let v = sim.wetting().bridges()[0].volume;
                let v_ref = reference_volume(s, psi);
                // Simpson with 2000 intervals on a smooth integrand: ~1e-10 relative; the
                // cap subtraction loses a few digits at small psi.
                assert!(
                    (v - v_ref).abs() <= 1e-7 * v_ref,
                    "a_w {activity}: gap {s:e}: volume {v:e} vs {v_ref:e}"
                );
                assert_eq!(sim.wetting().liquid_in_bridges(), v);
                last_volume = v;
                volumes.push(v);
            }
            None => {
                assert!(k > 0, "a bridge exists at contact");
                assert_eq!(live, 0, "a_w {activity}: gap {s:e}: the reference has no bridge");
                assert_eq!(sim.wetting().ruptures(), 1);
                assert_eq!(
                    sim.wetting().released_liquid(),
                    last_volume,
                    "the last volume evaporates"
                );
                // At constant suction the liquid is not conserved: the volume changed
                // while the pair separated.
                let (min, max) = volumes
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
                assert!(max > 1.01 * min, "volume range {min:e}..{max:e}");
                // The sweep compared enough gaps to mean something.
                assert!(volumes.len() >= 10, "only {} gaps compared", volumes.len());
                return;
            }
        }
    }
    panic!("a_w {activity}: no rupture within 0.8 R");
}

/// A law without a suction form is refused with its name.
#[test]
fn closed_form_law_is_refused() {
    let law = caking_capillary::AnyLaw::new(caking_capillary::LawKind::Washino);
    let params = SuctionParams::from_humidity(
        &Liquid::water_25c(),
        0.99,
        0.0,
        Formation::Condensation { cutoff_ratio: 0.3 },
        0.0,
    )
    .expect("valid");
    let err = ConstantSuctionStage::new(law, params).expect_err("washino has no suction form");
    assert!(err.to_string().contains("washino"), "{err}");
}

/// Bad humidities are errors naming the key and value.
#[rstest]
fn bad_humidity_is_an_error(#[values(0.0, -0.1, 1.5, f64::NAN)] activity: f64) {
    let err = SuctionParams::from_humidity(&Liquid::water_25c(), activity, 0.0, Formation::OnContact, 0.0)
        .expect_err("bad humidity");
    assert!(err.to_string().contains("capillary.humidity"), "{err}");
}
