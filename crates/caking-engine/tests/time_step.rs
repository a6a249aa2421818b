//! The time-step estimate against closed-form cases run through the engine's integrator:
//! a sphere pressed between two walls (one degree of freedom held by z = 2 damped springs,
//! omega^2 = 2 K / m and damping ratio sqrt(2) zeta exactly), and the bound's value on a
//! 1-D chain, whose highest mode is known in closed form.

use std::f64::consts::PI;

use caking_engine::contact::{ContactLaw, ContactMode};
use caking_engine::sim::{damped_critical_step, stable_time_step};
use caking_engine::{
    Composed, Coulomb, Domain, LinearSpringDashpot, NoCapillary, Off, Particles, Settings, Simulation,
    Sphere, Vec3, Wall,
};
use rstest::rstest;

const R: f64 = 1e-3;
const RHO: f64 = 1000.0;
const K: f64 = 1000.0;

fn mass() -> f64 {
    4.0 / 3.0 * PI * R * R * R * RHO
}

/// Largest |x| over the first and the second half of `steps` steps of a sphere between
/// walls at x = -+(R - overlap), started at the centre with a small speed, at time step dt;
/// the second is infinite if the amplitude reached the overlap (a contact opened: growth).
fn between_walls(zeta: f64, dt: f64, steps: usize) -> (f64, f64) {
    let overlap = 1e-3 * R;
    let mut sphere = Sphere::at_rest(Vec3::ZERO, R, RHO);
    // An amplitude of ~1e-3 of the overlap: both contacts stay closed while it grows.
    let omega = (2.0 * K / mass()).sqrt();
    sphere.velocity = Vec3::new(1e-6 * overlap * omega, 0.0, 0.0);
    let walls = vec![
        Wall::new(
            Vec3::new(-(R - overlap), 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::ZERO,
        )
        .unwrap(),
        Wall::new(
            Vec3::new(R - overlap, 0.0, 0.0),
            Vec3::new(-1.0, 0.0, 0.0),
            Vec3::ZERO,
        )
        .unwrap(),
    ];
    let settings = Settings {
        dt,
        skin: None,
        gravity: None,
        damping: None,
        walls,
        threads: 1,
        energy: false,
    };
    let domain = Domain::new(Vec3::new(-0.1, -0.1, -0.1), Vec3::new(0.1, 0.1, 0.1), [false; 3]).unwrap();
    let law = Composed {
        normal: LinearSpringDashpot::new(K, zeta).unwrap(),
        tangential: Off,
    };
    let mut sim = Simulation::new(
        Particles::new(&[sphere]).unwrap(),
        domain,
        law,
        NoCapillary,
        settings,
    )
    .unwrap();
    let (mut first, mut second) = (0.0f64, 0.0f64);
    for k in 0..steps {
        sim.advance().unwrap();
        let x = sim.particles.position[0].x.abs();
        if x >= overlap {
            return (first, f64::INFINITY);
        }
        if k < steps / 2 {
            first = first.max(x);
        } else {
            second = second.max(x);
        }
    }
    (first, second)
}

/// The estimate for z = 2 wall springs (omega = sqrt(K/m), zeta per wall) is the exact limit
/// of the one-degree-of-freedom system: just below it the motion does not grow, just above
/// it grows without bound.
#[rstest]
fn estimate_is_the_limit_between_two_walls(#[values(0.1, 0.5, 1.0, 2.0)] zeta: f64) {
    let wall_mode = ContactMode {
        omega: (K / mass()).sqrt(),
        damping_ratio: zeta,
    };
    let limit = stable_time_step(&[wall_mode], 2.0);
    // Closed form of the 1-DOF system: omega^2 = 2K/m, c = 2 x 2 zeta sqrt(K m).
    let omega = (2.0 * K / mass()).sqrt();
    let zeta_1dof = 2.0 * 2.0 * zeta * (K * mass()).sqrt() / (2.0 * (2.0 * K * mass()).sqrt());
    let exact = 2.0 / omega * ((1.0 + zeta_1dof * zeta_1dof).sqrt() - zeta_1dof);
    // Two ways of writing the same number.
    assert!((limit - exact).abs() <= 1e-12 * exact, "{limit} vs {exact}");
    // 2 % either side: the eigenvalue leaves the unit disc by ~1 % per step at 2 % past the
    // limit, so 600 steps amplify by e^6 or more; below it, nothing grows.
    let (a, b) = between_walls(zeta, 0.98 * limit, 600);
    assert!(
        b <= a,
        "zeta {zeta}: below the limit the amplitude grew from {a:e} to {b:e}"
    );
    let (a, b) = between_walls(zeta, 1.02 * limit, 600);
    assert!(
        b > 20.0 * a,
        "zeta {zeta}: above the limit the amplitude only went from {a:e} to {b:e}"
    );
}

/// zeta = 0 gives the undamped omega dt = 2; a large zeta the pure-dashpot c dt / m = 2.
#[test]
fn damped_step_limits() {
    assert_eq!(damped_critical_step(3.0, 0.0), 2.0 / 3.0);
    let (omega, zeta) = (1.0, 1e6);
    // 2 / (omega (sqrt(1 + zeta^2) + zeta)) -> 1 / (zeta omega) = 2 m / c: relative 1e-12.
    assert!((damped_critical_step(omega, zeta) * zeta * omega - 1.0).abs() < 1e-12);
}

/// A periodic 1-D chain of equal masses m and springs k has the highest mode
/// omega_max^2 = 4 k / m (dispersion 4 k/m sin^2(q a / 2) at q a = pi); each particle is held by
/// z = 2 springs of pair frequency omega^2 = k / m* = 2 k / m, so the bound sqrt(z) omega is
/// reached exactly, and the estimate is the undamped 2 / omega_max.
#[test]
fn chain_reaches_the_bound() {
    let m = mass();
    let omega_pair = (K / (0.5 * m)).sqrt();
    let omega_max = (4.0 * K / m).sqrt();
    let dt = stable_time_step(
        &[ContactMode {
            omega: omega_pair,
            damping_ratio: 0.0,
        }],
        2.0,
    );
    assert!(
        (dt - 2.0 / omega_max).abs() <= 1e-12 * dt,
        "{dt} vs {}",
        2.0 / omega_max
    );
}

/// The contact law's modes: normal sqrt(K/m*) with its ratio; sliding with K_t on (2/7) m*
/// and the ratio zeta_t sqrt(7/2) (the dashpot is defined on m*).
#[test]
fn contact_modes_of_the_seed_law() {
    let law = Composed {
        normal: LinearSpringDashpot::new(K, 1.0).unwrap(),
        tangential: Coulomb::new(0.3, 2.0 / 7.0, 1.0).unwrap(),
    };
    let m_star = 0.5 * mass();
    let modes = law.modes(m_star, 0.5 * R);
    assert_eq!(modes.len(), 2);
    let wn = (K / m_star).sqrt();
    assert!((modes[0].omega - wn).abs() <= 1e-12 * wn);
    assert_eq!(modes[0].damping_ratio, 1.0);
    let wt = (2.0 / 7.0 * K / (2.0 / 7.0 * m_star)).sqrt();
    assert!((modes[1].omega - wt).abs() <= 1e-12 * wt);
    let zt = 2.0 * (2.0 / 7.0 * K * m_star).sqrt() / (2.0 * (2.0 / 7.0 * K * 2.0 / 7.0 * m_star).sqrt());
    assert!((modes[1].damping_ratio - zt).abs() <= 1e-12 * zt);
}

/// The simulation reports the estimate with the coordination of its candidate pairs.
#[test]
fn simulation_reports_the_estimate() {
    // A 4 x 4 x 4 simple cubic lattice in contact, periodic: 3 pairs per particle, z = 6.
    let a = 2.0 * R * 0.999;
    let mut spheres = Vec::new();
    for k in 0..4 {
        for j in 0..4 {
            for i in 0..4 {
                spheres.push(Sphere::at_rest(
                    Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * a,
                    R,
                    RHO,
                ));
            }
        }
    }
    let domain = Domain::new(Vec3::ZERO, Vec3::new(4.0 * a, 4.0 * a, 4.0 * a), [true; 3]).unwrap();
    let law = Composed {
        normal: LinearSpringDashpot::new(K, 1.0).unwrap(),
        tangential: Off,
    };
    let settings = Settings {
        dt: 1e-6,
        skin: Some(0.01 * R),
        gravity: None,
        damping: None,
        walls: vec![],
        threads: 1,
        energy: false,
    };
    let sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        law,
        NoCapillary,
        settings,
    )
    .unwrap();
    let check = sim.time_step_check();
    assert_eq!(check.coordination, 6.0);
    // z = 6, zeta = 1, omega = sqrt(2K/m): (2 / (sqrt 6 omega)) (sqrt 7 - sqrt 6).
    let omega = (2.0 * K / mass()).sqrt();
    let want = 2.0 / (6f64.sqrt() * omega) * (7f64.sqrt() - 6f64.sqrt());
    assert!(
        (check.stable - want).abs() <= 1e-12 * want,
        "{} vs {want}",
        check.stable
    );
    assert_eq!(check.beyond_stable, 1e-6 > want);
}
