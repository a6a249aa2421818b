//! Verification of the engine against analytic answers (one test binary for the crate).
//!
//! Reference values are closed forms (damped oscillator, Coulomb threshold, force balance,
//! kinematics), never outputs of the code under test.

use std::f64::consts::PI;

use caking_capillary::{BridgeForce, BridgeInput, BridgeLaw, BridgeOutcome, CapillaryError, NoBridgeReason};
use caking_engine::contact::{PairGeometry, TangentialModel};
use caking_engine::{
    CapillaryParams, CapillaryStage, Composed, ContactLaw, Coulomb, Domain, EngineError, Formation,
    LinearSpringDashpot, NoCapillary, Off, Particles, Settings, Simulation, Sphere, Vec3, VolumeRule,
    Wetting,
};
use rstest::rstest;

const R: f64 = 1e-3;
const RHO: f64 = 1000.0;
const K: f64 = 1000.0;

fn mass(r: f64) -> f64 {
    4.0 / 3.0 * PI * r * r * r * RHO
}

fn open_box(half: f64) -> Domain {
    Domain::new(
        Vec3::new(-half, -half, -half),
        Vec3::new(half, half, half),
        [false; 3],
    )
    .unwrap()
}

fn settings(dt: f64) -> Settings {
    Settings::new(dt)
}

fn linear(zeta: f64) -> Composed<LinearSpringDashpot, Off> {
    Composed {
        normal: LinearSpringDashpot::new(K, zeta).unwrap(),
        tangential: Off,
    }
}

/// A law of our own for the tests: F = f0 (1 - gap / rupture) for gap <= rupture, rupture
/// gap fixed; the force at every gap is known in closed form.
#[derive(Debug, Clone, Copy)]
struct LinearLaw {
    f0: f64,
    rupture: f64,
}

impl LinearLaw {
    fn force(&self, gap: f64) -> f64 {
        self.f0 * (1.0 - gap / self.rupture)
    }
}

impl BridgeLaw for LinearLaw {
    fn name(&self) -> &'static str {
        "test-linear"
    }
    fn rupture_gap(&self, _: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
        Ok(Some(self.rupture))
    }
    fn evaluate(&self, input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
        if input.gap > self.rupture {
            return Ok(BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture));
        }
        Ok(BridgeOutcome::Bridge(BridgeForce {
            force: self.force(input.gap),
            filling_angle: None,
            suction: None,
        }))
    }
}

fn wet(law: LinearLaw, formation: Formation) -> CapillaryStage<LinearLaw> {
    CapillaryStage::new(
        law,
        CapillaryParams {
            surface_tension: 0.072,
            contact_angle: 0.0,
            formation,
            volume: VolumeRule::PerBridge(1e-12),
            viscous_damping: 0.0,
        },
    )
    .unwrap()
}

/// Head-on collision of two equal spheres: restitution and contact time of the linear
/// spring-dashpot, e = exp(-zeta pi / sqrt(1 - zeta^2)), t_c = pi / (w0 sqrt(1 - zeta^2)),
/// w0 = sqrt(K / m*) (damped oscillator, e.g. Schaefer, Dippel & Wolf 1996, eq. 10).
#[rstest]
// Absolute tolerances on e. The dashpot sees the half-step velocity: an O(zeta w0 dt)
// error, zeta pi / 4000 <= 5.5e-4 at 4000 steps per contact (measured: <= 1e-4).
#[case(0.0, 4000.0, 1e-5)]
#[case(0.1, 4000.0, 4e-4)]
#[case(0.3, 4000.0, 4e-4)]
#[case(0.7, 4000.0, 4e-4)]
// 32 steps per contact (the shipped pair scene): the dashpot sees the half-step velocity,
// an O(zeta w0 dt) ~ 3e-2 error (sim.rs explains the choice).
#[case(0.3, 32.0, 3e-2)]
#[case(0.7, 32.0, 3e-2)]
fn normal_collision_restitution_and_contact_time(#[case] zeta: f64, #[case] steps: f64, #[case] tol: f64) {
    let v0 = 0.01;
    let m_star = 0.5 * mass(R);
    let w0 = (K / m_star).sqrt();
    let t_contact = PI / (w0 * (1.0 - zeta * zeta).sqrt());
    let dt = t_contact / steps;
    let spheres = [
        Sphere {
            velocity: Vec3::new(v0, 0.0, 0.0),
            ..Sphere::at_rest(Vec3::new(-R - 1e-6, 0.0, 0.0), R, RHO)
        },
        Sphere {
            velocity: Vec3::new(-v0, 0.0, 0.0),
            ..Sphere::at_rest(Vec3::new(R + 1e-6, 0.0, 0.0), R, RHO)
        },
    ];
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        linear(zeta),
        NoCapillary,
        settings(dt),
    )
    .unwrap();
    let mut first = None;
    let mut last = None;
    for _ in 0..(5.0 * steps) as usize {
        sim.advance().unwrap();
        if sim.pair_force().iter().any(|p| p.touching()) {
            first.get_or_insert(sim.time());
            last = Some(sim.time());
        }
    }
    let measured_tc = last.unwrap() - first.unwrap() + dt;
    // Contact start and end are seen at whole steps: +-1 step of 4000 per contact.
    assert!(
        (measured_tc - t_contact).abs() < 2.0 * dt,
        "t_c {measured_tc} vs {t_contact}"
    );
    let e = (sim.particles.velocity[1].x - sim.particles.velocity[0].x) / (2.0 * v0);
    let expected = (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp();
    assert!((e - expected).abs() < tol, "e {e} vs {expected}");
}

/// Stick-slip: with a constant normal overlap and a constant tangential velocity the
/// tangential force grows as K_t v t until it reaches mu F_n, then stays there (seed eq. 5,
/// tangential damping off so the threshold is exact).
#[test]
fn stick_slip_threshold() {
    let mu = 0.4;
    let ratio = 0.5;
    let law = Composed {
        normal: LinearSpringDashpot::new(K, 0.0).unwrap(),
        tangential: Coulomb::new(mu, ratio, 0.0).unwrap(),
    };
    let overlap = 1e-6;
    let vt = 1e-4;
    let dt = 1e-6;
    let g = PairGeometry {
        normal: Vec3::new(1.0, 0.0, 0.0),
        overlap,
        relative_velocity: Vec3::new(0.0, vt, 0.0),
        reduced_mass: 0.5 * mass(R),
        reduced_radius: 0.5 * R,
    };
    let mut history = Vec3::ZERO;
    let fn_mag = K * overlap;
    let slip_step = (mu * fn_mag / (ratio * K * vt * dt)).ceil() as usize;
    for step in 1..=2 * slip_step {
        let (_, ft) = law.pair(&g, &mut history, dt);
        let expected = (ratio * K * vt * dt * step as f64).min(mu * fn_mag);
        // Sums of step increments: rounding only.
        assert!(
            (-ft.y - expected).abs() <= 1e-9 * expected,
            "step {step}: {} vs {expected}",
            -ft.y
        );
        assert!(ft.x == 0.0 && ft.z == 0.0);
    }
}

/// The tangential history turns with the contact frame and keeps its length.
#[test]
fn tangential_history_is_rotated_with_the_contact_frame() {
    let law = Coulomb::new(10.0, 1.0, 0.0).unwrap();
    let mut history = Vec3::new(0.0, 3e-7, 4e-7);
    // New normal tilted in the x-y plane: the history must lose its normal component.
    let n = Vec3::new(0.6, 0.8, 0.0);
    let f = law.force(&mut history, n, Vec3::ZERO, 1.0, K, 1e-6, 1e-6);
    assert!(
        history.dot(n).abs() < 1e-22,
        "normal part left: {}",
        history.dot(n)
    );
    // Length kept (rounding only).
    assert!((history.norm() - 5e-7).abs() < 1e-20);
    assert!((f.norm() - K * 5e-7).abs() < 1e-12);
}

/// A bridged pair at rest: the contact spring balances the bridge force, overlap F/K.
#[test]
fn bridged_pair_rests_where_spring_balances_bridge() {
    let law = LinearLaw {
        f0: 1e-4,
        rupture: 0.3 * R,
    };
    let spheres = [
        Sphere::at_rest(Vec3::new(-R - 1e-5, 0.0, 0.0), R, RHO),
        Sphere::at_rest(Vec3::new(R + 1e-5, 0.0, 0.0), R, RHO),
    ];
    let m_star = 0.5 * mass(R);
    let dt = PI * (m_star / K).sqrt() / 50.0;
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        linear(1.0),
        wet(law, Formation::Condensation { cutoff_ratio: 0.3 }),
        settings(dt),
    )
    .unwrap();
    assert_eq!(sim.wetting().bridges().len(), 1);
    sim.run(50_000).unwrap();
    let d = sim.particles.position[1].x - sim.particles.position[0].x;
    let overlap = 2.0 * R - d;
    // At gap 0 (overlapping) the law is evaluated at gap 0: F = f0. Balance: K delta = f0.
    let expected = law.f0 / K;
    // Critically damped: after 1000 contact times the residual is far below 1e-9.
    assert!(
        (overlap - expected).abs() < 1e-9 * expected,
        "overlap {overlap} vs {expected}"
    );
    assert!(sim.particles.velocity[0].norm() < 1e-12);
}

/// Pull-off at a prescribed speed: at every step the bridge force is the law's force at
/// the (known) gap, the particles feel it, and the bridge ruptures at the rupture gap.
#[test]
fn pull_off_force_follows_the_law_at_every_gap() {
    let law = LinearLaw {
        f0: 1e-4,
        rupture: 0.1 * R,
    };
    let v = 1e-3;
    let gap0 = 0.01 * R;
    let spheres = [
        Sphere::at_rest(Vec3::new(-R - 0.5 * gap0, 0.0, 0.0), R, RHO),
        Sphere::at_rest(Vec3::new(R + 0.5 * gap0, 0.0, 0.0), R, RHO),
    ];
    let mut particles = Particles::new(&spheres).unwrap();
    let left = particles.add_group(Vec3::new(-v, 0.0, 0.0));
    let right = particles.add_group(Vec3::new(v, 0.0, 0.0));
    particles.set_kinematic(0, left).unwrap();
    particles.set_kinematic(1, right).unwrap();
    let dt = 1e-5;
    let mut sim = Simulation::new(
        particles,
        open_box(0.1),
        linear(1.0),
        wet(law, Formation::Condensation { cutoff_ratio: 0.3 }),
        settings(dt),
    )
    .unwrap();
    let mut ruptured_at = None;
    for step in 1..=6000u64 {
        sim.advance().unwrap();
        let gap = gap0 + 2.0 * v * dt * step as f64;
        let evals = sim.wetting().evaluations();
        if evals.is_empty() {
            ruptured_at.get_or_insert(gap);
            continue;
        }
        // Positions are sums of v dt increments: rounding ~1e-16 m on a 1e-5 m gap.
        assert!(
            (evals[0].gap - gap).abs() < 1e-15,
            "gap {} vs {gap}",
            evals[0].gap
        );
        let f = law.force(evals[0].gap);
        assert!((evals[0].magnitude - f).abs() <= 1e-12 * law.f0);
        // The particle on the left is pulled to the right (+x) by the bridge.
        assert!((sim.particles.force[0].x - f).abs() <= 1e-12 * law.f0);
        assert!((sim.particles.force[1].x + f).abs() <= 1e-12 * law.f0);
    }
    let at = ruptured_at.expect("bridge never ruptured");
    // The first gap past the rupture gap, to within one step of separation (2 v dt).
    assert!(
        at > law.rupture && at <= law.rupture + 2.0 * v * dt + 1e-15,
        "ruptured at {at}"
    );
    assert_eq!(sim.wetting().released_liquid(), 1e-12);
}

/// Energy conservation with damping off: 8 spheres in a periodic box colliding for 1e6
/// steps; kinetic + elastic energy stays within the velocity-Verlet error.
#[test]
fn energy_is_conserved_without_damping_over_a_million_steps() {
    let l = 6.0 * R;
    let domain = Domain::new(Vec3::ZERO, Vec3::new(l, l, l), [true; 3]).unwrap();
    let mut spheres = Vec::new();
    // A 2x2x2 lattice with pseudo-random velocities (fixed numbers, no RNG needed).
    let vel = [
        [0.011, -0.004, 0.007],
        [-0.009, 0.012, -0.003],
        [0.005, 0.006, -0.010],
        [-0.007, -0.008, 0.004],
        [0.010, 0.002, 0.009],
        [-0.003, -0.011, -0.006],
        [0.008, -0.005, 0.012],
        [-0.012, 0.009, -0.002],
    ];
    for (k, v) in vel.iter().enumerate() {
        let c = Vec3::new((k & 1) as f64, ((k >> 1) & 1) as f64, ((k >> 2) & 1) as f64) * (0.5 * l)
            + Vec3::new(0.25 * l, 0.25 * l, 0.25 * l);
        spheres.push(Sphere {
            velocity: Vec3::from_array(*v),
            ..Sphere::at_rest(c, R, RHO)
        });
    }
    let m_star = 0.5 * mass(R);
    let dt = PI * (m_star / K).sqrt() / 50.0;
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        linear(0.0),
        NoCapillary,
        settings(dt),
    )
    .unwrap();
    let e0 = sim.observe().kinetic_energy;
    let mut max_dev: f64 = 0.0;
    let mut collisions = 0u64;
    let mut touching_before = false;
    for step in 0..1_000_000u32 {
        sim.advance().unwrap();
        let touching = sim.pair_force().iter().any(|p| p.touching());
        if touching && !touching_before {
            collisions += 1;
        }
        touching_before = touching;
        if touching || step % 1000 == 0 {
            let o = sim.observe();
            max_dev = max_dev.max(((o.kinetic_energy + o.elastic_energy) - e0).abs() / e0);
        }
    }
    assert_eq!(sim.step(), 1_000_000);
    // 50 steps per contact: the shadow-energy oscillation of velocity Verlet is of order
    // (w dt)^2 / 8 ~ 5e-4 of the energy in a contact; no drift is allowed beyond that.
    assert!(max_dev < 2e-3, "relative energy deviation {max_dev}");
    // The test must have exercised contacts and periodic crossings.
    assert!(collisions > 20, "only {collisions} collisions");
}

/// Periodic wrapping: a particle crossing a periodic face comes back at the other side,
/// and two particles touching across the face repel each other along the short way.
#[test]
fn periodic_wrapping_and_minimum_image() {
    let l = 10.0 * R;
    let domain = Domain::new(Vec3::ZERO, Vec3::new(l, l, l), [true, false, false]).unwrap();
    let v = 0.02;
    let spheres = [
        Sphere {
            velocity: Vec3::new(v, 0.0, 0.0),
            ..Sphere::at_rest(Vec3::new(0.5 * l, 0.5 * l, 0.5 * l), R, RHO)
        },
        Sphere::at_rest(Vec3::new(0.2 * R, 0.2 * l, 0.5 * l), R, RHO),
        Sphere::at_rest(Vec3::new(l - 1.7 * R, 0.2 * l, 0.5 * l), R, RHO),
    ];
    let dt = 1e-6;
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        linear(0.0),
        NoCapillary,
        settings(dt),
    )
    .unwrap();
    // Particles 1 and 2 overlap by 0.1 R across x = 0: 1 is pushed to +x, 2 to -x.
    assert!(sim.particles.force[1].x > 0.0 && sim.particles.force[2].x < 0.0);
    // Overlap 0.1 R -> force K * 0.1 R on each.
    assert!((sim.particles.force[1].x - K * 0.1 * R).abs() < 1e-9 * K * R);
    let steps = (l / (v * dt)).round() as u64;
    sim.run(steps).unwrap();
    let x = sim.particles.position[0].x;
    assert!(x >= 0.0 && x < l);
    // One period later particle 0 is back where it started (rounding of 5e5 increments).
    assert!((x - 0.5 * l).abs() < 1e-9 * l, "x = {x}");
}

/// Zero cost: the disabled parts are zero-sized.
#[test]
fn off_parts_are_zero_sized() {
    assert_eq!(std::mem::size_of::<Off>(), 0);
    assert_eq!(std::mem::size_of::<<Off as TangentialModel>::History>(), 0);
    assert_eq!(
        std::mem::size_of::<<Composed<LinearSpringDashpot, Off> as ContactLaw>::History>(),
        0
    );
    assert_eq!(std::mem::size_of::<NoCapillary>(), 0);
    // A frictionless law stores no torque per pair: the pair output is just the force.
    type Dry = Composed<LinearSpringDashpot, Off>;
    assert_eq!(
        std::mem::size_of::<caking_engine::sim::PairForce<<Dry as ContactLaw>::Arm>>(),
        std::mem::size_of::<Vec3>()
    );
}

/// A dry scene's schedule has no capillary stage; a wet one has it.
#[test]
fn dry_schedule_has_no_capillary_stage() {
    let spheres = [
        Sphere::at_rest(Vec3::ZERO, R, RHO),
        Sphere::at_rest(Vec3::new(2.1 * R, 0.0, 0.0), R, RHO),
    ];
    let dry = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        linear(1.0),
        NoCapillary,
        settings(1e-6),
    )
    .unwrap();
    assert!(
        dry.schedule().iter().all(|s| !s.contains("capillary")),
        "{:?}",
        dry.schedule()
    );
    assert_eq!(dry.neighbours().range, 0.0);
    let law = LinearLaw {
        f0: 1e-5,
        rupture: 0.2 * R,
    };
    let wet_sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        linear(1.0),
        wet(law, Formation::Condensation { cutoff_ratio: 0.3 }),
        settings(1e-6),
    )
    .unwrap();
    assert!(wet_sim
        .schedule()
        .iter()
        .any(|s| s == "capillary<test-linear, condensation>"));
    // The search covers the condensation cut-off 0.3 R.
    assert_eq!(wet_sim.neighbours().range, 0.3 * R);
    // Gap 0.1 R <= 0.3 R: one bridge.
    assert_eq!(wet_sim.wetting().bridges().len(), 1);
}

/// On-contact formation: no bridge until the spheres touch, then one that survives
/// separation.
#[test]
fn on_contact_bridge_forms_at_touch_and_survives_separation() {
    let law = LinearLaw {
        f0: 1e-7,
        rupture: 0.5 * R,
    };
    let v = 0.01;
    let spheres = [
        Sphere {
            velocity: Vec3::new(v, 0.0, 0.0),
            ..Sphere::at_rest(Vec3::new(-R - 1e-5, 0.0, 0.0), R, RHO)
        },
        Sphere {
            velocity: Vec3::new(-v, 0.0, 0.0),
            ..Sphere::at_rest(Vec3::new(R + 1e-5, 0.0, 0.0), R, RHO)
        },
    ];
    let dt = 1e-6;
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        linear(0.0),
        wet(law, Formation::OnContact),
        settings(dt),
    )
    .unwrap();
    assert_eq!(sim.wetting().bridges().len(), 0);
    sim.run(600).unwrap(); // the gap 2e-5 m closes after 1000 steps
    assert_eq!(sim.wetting().bridges().len(), 0);
    sim.run(1000).unwrap();
    assert_eq!(sim.wetting().bridges().len(), 1);
}

/// dt past the hard limit is an error naming the numbers; past the warning fraction a
/// warning flag.
#[test]
fn time_step_is_checked_against_the_critical_step() {
    let spheres = [
        Sphere::at_rest(Vec3::ZERO, R, RHO),
        Sphere::at_rest(Vec3::new(3.0 * R, 0.0, 0.0), R, RHO),
    ];
    let tc = PI * (0.5 * mass(R) / K).sqrt();
    let make = |dt| {
        Simulation::new(
            Particles::new(&spheres).unwrap(),
            open_box(0.1),
            linear(1.0),
            NoCapillary,
            settings(dt),
        )
    };
    match make(0.7 * tc) {
        Err(EngineError::TimeStepTooLarge { critical, .. }) => assert!((critical - tc).abs() < 1e-12 * tc),
        other => panic!("expected TimeStepTooLarge, got {other:?}"),
    }
    assert!(make(0.3 * tc).unwrap().time_step_check().warning);
    assert!(!make(0.1 * tc).unwrap().time_step_check().warning);
}

/// A jittered 10 x 10 x 10 cubic lattice at porosity 0.5 (periodic), with deterministic
/// pseudo-random jitter and velocities (an LCG; no RNG crate needed).
fn lattice_scene(
    threads: usize,
) -> Simulation<Composed<LinearSpringDashpot, Coulomb>, CapillaryStage<LinearLaw>> {
    let n = 10;
    let a = R * (4.0 * PI / (3.0 * 0.5)).cbrt();
    let mut state: u64 = 0x2545F4914F6CDD1D;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut spheres = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let c = Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * a
                    + Vec3::new(next(), next(), next()) * (0.9 * (a - 2.0 * R));
                let v = Vec3::new(next(), next(), next()) * 0.2;
                spheres.push(Sphere {
                    velocity: v,
                    ..Sphere::at_rest(c, R, RHO)
                });
            }
        }
    }
    let l = n as f64 * a;
    let domain = Domain::new(Vec3::ZERO, Vec3::new(l, l, l), [true; 3]).unwrap();
    let law = Composed {
        normal: LinearSpringDashpot::new(K, 0.5).unwrap(),
        tangential: Coulomb::new(0.3, 1.0, 1.0).unwrap(),
    };
    let dt = PI * (0.5 * mass(R) / K).sqrt() / 30.0;
    Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        law,
        wet(
            LinearLaw {
                f0: 1e-5,
                rupture: 0.2 * R,
            },
            Formation::Condensation { cutoff_ratio: 0.3 },
        ),
        Settings {
            threads,
            ..settings(dt)
        },
    )
    .unwrap()
}

/// Determinism: 1 and 2 threads give the same bits (every parallel loop writes its own
/// element; sums over pairs are taken per particle in a fixed order).
#[test]
fn one_and_two_threads_give_the_same_bits() {
    let mut a = lattice_scene(1);
    let mut b = lattice_scene(2);
    assert_eq!(b.threads(), 2);
    assert!(
        a.wetting().bridges().len() > 2000,
        "{} bridges",
        a.wetting().bridges().len()
    );
    a.run(300).unwrap();
    b.run(300).unwrap();
    assert!(
        a.neighbours().builds > 1,
        "the list must have been rebuilt during the run"
    );
    assert_eq!(a.particles.position, b.particles.position);
    assert_eq!(a.particles.velocity, b.particles.velocity);
    assert_eq!(a.particles.angular_velocity, b.particles.angular_velocity);
    // Bridges compared by pair and volume (the warm-start hint is NaN for closed forms,
    // and NaN != NaN).
    let key = |s: &Simulation<_, CapillaryStage<LinearLaw>>| -> Vec<(u32, u32, u64)> {
        s.wetting()
            .bridges()
            .iter()
            .map(|b| (b.i, b.j, b.volume.to_bits()))
            .collect()
    };
    assert!(key(&a) == key(&b), "bridge lists differ");
}

/// Hertz: the undamped contact of two spheres lasts 2.87 (m*^2 / (R* E*^2 v))^(1/5)
/// (Johnson 1985, eq. 11.24, with v the relative approach speed), and restitution is 1.
#[test]
fn hertz_contact_time_matches_johnson() {
    let e_star = 1e7;
    let v = 0.02; // relative approach speed
    let m_star = 0.5 * mass(R);
    let r_star = 0.5 * R;
    let expected = 2.868 * (m_star * m_star / (r_star * e_star * e_star * v)).powf(0.2);
    let dt = expected / 5000.0;
    let spheres = [
        Sphere {
            velocity: Vec3::new(0.5 * v, 0.0, 0.0),
            ..Sphere::at_rest(Vec3::new(-R - 1e-7, 0.0, 0.0), R, RHO)
        },
        Sphere {
            velocity: Vec3::new(-0.5 * v, 0.0, 0.0),
            ..Sphere::at_rest(Vec3::new(R + 1e-7, 0.0, 0.0), R, RHO)
        },
    ];
    let law = Composed {
        normal: caking_engine::Hertz::new(e_star, 0.0).unwrap(),
        tangential: Off,
    };
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        law,
        NoCapillary,
        settings(dt),
    )
    .unwrap();
    let (mut first, mut last) = (None, None);
    for _ in 0..20_000 {
        sim.advance().unwrap();
        if sim.pair_force().iter().any(|p| p.touching()) {
            first.get_or_insert(sim.time());
            last = Some(sim.time());
        }
    }
    let tc = last.unwrap() - first.unwrap() + dt;
    // Johnson's constant 2.868 is given to 4 figures: 1e-3 relative.
    assert!((tc - expected).abs() < 1e-3 * expected, "t_c {tc} vs {expected}");
    let e = (sim.particles.velocity[1].x - sim.particles.velocity[0].x) / v;
    assert!((e - 1.0).abs() < 1e-6, "e = {e}");
}

/// Energy balance: a bridged pair with every damping off, pulled into contact by the
/// bridge and bouncing: KE + E_elastic - W_capillary stays at its initial value, and the
/// "dissipated" column stays at zero (the bridge force of the linear law derives from a
/// potential, so the balance is exact up to the integrator's error).
#[test]
fn energy_balance_closes_for_an_undamped_bridged_pair() {
    let law = LinearLaw {
        f0: 1e-4,
        rupture: 0.3 * R,
    };
    let spheres = [
        Sphere::at_rest(Vec3::new(-R - 0.05 * R, 0.0, 0.0), R, RHO),
        Sphere::at_rest(Vec3::new(R + 0.05 * R, 0.0, 0.0), R, RHO),
    ];
    let dt = PI * (0.5 * mass(R) / K).sqrt() / 200.0;
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        linear(0.0),
        wet(law, Formation::Condensation { cutoff_ratio: 0.3 }),
        Settings {
            energy: true,
            ..settings(dt)
        },
    )
    .unwrap();
    // Work of the bridge from gap 0.1 R to contact: the integral of f0 (1 - s / s_r) ds.
    let s0 = 0.1 * R;
    let w_to_contact = law.f0 * (s0 - s0 * s0 / (2.0 * law.rupture));
    assert!(
        sim.energy_account().is_some(),
        "energy: true must start an account"
    );
    let mut max_ke: f64 = 0.0;
    let mut worst: f64 = 0.0;
    let mut max_work: f64 = 0.0;
    for _ in 0..20_000 {
        sim.advance().unwrap();
        let o = sim.observe();
        // f64::max would skip a NaN: the balance must be a number at every step.
        assert!(
            o.dissipated.is_finite(),
            "dissipated is {} at step {}",
            o.dissipated,
            o.step
        );
        max_ke = max_ke.max(o.kinetic_energy);
        worst = worst.max(o.dissipated.abs());
        max_work = max_work.max(o.work_capillary);
    }
    // The account saw the bridge's work (it is not a balance of zeros). The bridge keeps
    // pulling with f0 while the spheres overlap (the law at gap 0), so its work peaks at the
    // deepest overlap d, where the spring holds it all: K d^2 / 2 = W_contact + f0 d.
    let d_max = (law.f0 + (law.f0 * law.f0 + 2.0 * K * w_to_contact).sqrt()) / K;
    let w_max = w_to_contact + law.f0 * d_max;
    // 1e-2: the same sampling allowance as the kinetic-energy check above.
    assert!(
        (max_work - w_max).abs() < 1e-2 * w_max,
        "capillary work {max_work} vs {w_max}"
    );
    // The pair reached contact with (about) the bridge's work as kinetic energy.
    assert!(
        (max_ke - w_to_contact).abs() < 1e-2 * w_to_contact,
        "max KE {max_ke} vs {w_to_contact}"
    );
    // Velocity Verlet with 200 steps per contact: energy error ~ (w dt)^2 / 8 ~ 3e-5 of
    // the energy in play.
    assert!(
        worst < 1e-4 * w_to_contact,
        "balance off by {worst} J of {w_to_contact} J"
    );
}

/// Restart: run 2n steps, or n steps, checkpoint, restore into a freshly built simulation,
/// n more steps: the same bits (friction histories and bridges included).
#[test]
fn restart_from_checkpoint_continues_with_the_same_bits() {
    let mut straight = lattice_scene(1);
    straight.run(200).unwrap();
    let mut first = lattice_scene(1);
    first.run(100).unwrap();
    let text = first.checkpoint();
    assert!(text.starts_with("caking-checkpoint 1\n"));
    let mut resumed = lattice_scene(1);
    resumed.restore(&text).unwrap();
    assert_eq!(resumed.step(), 100);
    resumed.run(100).unwrap();
    assert_eq!(straight.particles.position, resumed.particles.position);
    assert_eq!(straight.particles.velocity, resumed.particles.velocity);
    assert_eq!(
        straight.particles.angular_velocity,
        resumed.particles.angular_velocity
    );
    // A checkpoint of another version is refused with its line.
    let other = text.replacen("caking-checkpoint 1", "caking-checkpoint 2", 1);
    match resumed.restore(&other) {
        Err(EngineError::InvalidSetup(m)) => assert!(m.contains("line 1") && m.contains("version 2"), "{m}"),
        r => panic!("expected an error, got {r:?}"),
    }
}

/// A sphere dropped on a fixed wall under gravity comes to rest with overlap m g / K
/// (critically damped contact), and the wall carries the weight m g.
#[test]
fn sphere_rests_on_a_wall_under_gravity() {
    let g = 9.81;
    let m = mass(R);
    let wall = caking_engine::Wall::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO).unwrap();
    let spheres = [Sphere::at_rest(Vec3::new(0.0, 0.0, 1.01 * R), R, RHO)];
    // Sphere-wall contact: m* = m, period pi sqrt(m / K).
    let dt = PI * (m / K).sqrt() / 100.0;
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        linear(1.0),
        NoCapillary,
        Settings {
            gravity: Some(Vec3::new(0.0, 0.0, -g)),
            walls: vec![wall],
            ..settings(dt)
        },
    )
    .unwrap();
    sim.run(20_000).unwrap();
    let overlap = R - sim.particles.position[0].z;
    let expected = m * g / K;
    // Critically damped: settled to rounding after 200 contact periods.
    assert!(
        (overlap - expected).abs() < 1e-6 * expected,
        "overlap {overlap} vs {expected}"
    );
    // Force of the particle on the wall: its weight, downwards.
    assert!(
        (sim.wall_force()[0].z + m * g).abs() < 1e-6 * m * g,
        "{:?}",
        sim.wall_force()[0]
    );
}

/// Love-Weber stress of two spheres pressed together across a periodic face: the only
/// non-zero component is sigma_xx = -f l / V (compression negative).
#[test]
fn love_weber_stress_of_a_compressed_pair() {
    let l = 10.0 * R;
    let domain = Domain::new(Vec3::ZERO, Vec3::new(l, l, l), [true; 3]).unwrap();
    let overlap = 1e-3 * R;
    let spheres = [
        Sphere::at_rest(Vec3::new(0.5 * l - R + 0.5 * overlap, 0.5 * l, 0.5 * l), R, RHO),
        Sphere::at_rest(Vec3::new(0.5 * l + R - 0.5 * overlap, 0.5 * l, 0.5 * l), R, RHO),
    ];
    let sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        linear(0.0),
        NoCapillary,
        settings(1e-6),
    )
    .unwrap();
    let o = sim.observe();
    let branch = 2.0 * R - overlap;
    let expected = -K * overlap * branch / (l * l * l);
    // Rounding only (positions of order l, overlap 1e-3 R).
    assert!(
        (o.stress[0][0] - expected).abs() < 1e-9 * expected.abs(),
        "{} vs {expected}",
        o.stress[0][0]
    );
    for (a, b) in [(1, 1), (2, 2), (0, 1), (0, 2), (1, 2)] {
        assert_eq!(o.stress[a][b], 0.0);
    }
    assert_eq!(o.contacts, 1);
}

/// The VTK snapshot declares as many points and cells as it writes: particles as vertices,
/// bridges as lines between two points each; the appended block ends the file.
#[test]
fn vtk_snapshot_counts_match() {
    let law = LinearLaw {
        f0: 1e-5,
        rupture: 0.2 * R,
    };
    let spheres = [
        Sphere::at_rest(Vec3::ZERO, R, RHO),
        Sphere::at_rest(Vec3::new(2.1 * R, 0.0, 0.0), R, RHO),
        Sphere::at_rest(Vec3::new(4.2 * R, 0.0, 0.0), R, RHO),
    ];
    let sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        linear(1.0),
        wet(law, Formation::Condensation { cutoff_ratio: 0.3 }),
        settings(1e-6),
    )
    .unwrap();
    let v = sim.vtk();
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    let (particles, bridges) = (text(&v.particles), text(&v.bridges));
    assert!(particles.contains("<Piece NumberOfPoints=\"3\" NumberOfCells=\"3\">"));
    assert!(bridges.contains("<Piece NumberOfPoints=\"4\" NumberOfCells=\"2\">"));
    assert!(v.bridges.ends_with(b"</AppendedData>\n</VTKFile>\n"));
}

/// Pull-off with a real law (Willett's numeric fit, as YADE computes it): the engine's
/// bridge force equals the law's closed form at every gap, and the bridge ruptures at
/// YADE's s_c = (1 + theta/2)(V*^(1/3) + 0.1 V*^(2/3)) R (peers.md), within one step.
#[rstest]
#[case(1e-3)]
#[case(1e-2)]
fn pull_off_with_willett_numeric_follows_the_closed_form(#[case] v_star: f64) {
    use caking_capillary::closed_form::{willett_numeric_force, WillettNumeric};
    let (gamma, volume) = (0.072, v_star * R * R * R);
    let v = 1e-3;
    let gap0 = 1e-3 * R;
    let spheres = [
        Sphere::at_rest(Vec3::new(-R - 0.5 * gap0, 0.0, 0.0), R, RHO),
        Sphere::at_rest(Vec3::new(R + 0.5 * gap0, 0.0, 0.0), R, RHO),
    ];
    let mut particles = Particles::new(&spheres).unwrap();
    let left = particles.add_group(Vec3::new(-v, 0.0, 0.0));
    let right = particles.add_group(Vec3::new(v, 0.0, 0.0));
    particles.set_kinematic(0, left).unwrap();
    particles.set_kinematic(1, right).unwrap();
    let stage = CapillaryStage::new(
        WillettNumeric,
        CapillaryParams {
            surface_tension: gamma,
            contact_angle: 0.0,
            formation: Formation::Condensation { cutoff_ratio: 0.3 },
            volume: VolumeRule::PerBridge(volume),
            viscous_damping: 0.0,
        },
    )
    .unwrap();
    let dt = 1e-6;
    let mut sim = Simulation::new(particles, open_box(0.1), linear(1.0), stage, settings(dt)).unwrap();
    let s_c = (v_star.cbrt() + 0.1 * v_star.powf(2.0 / 3.0)) * R;
    let mut ruptured_at = None;
    let mut checked = 0;
    for _ in 0..200_000 {
        sim.advance().unwrap();
        match sim.wetting().evaluations().first() {
            Some(e) => {
                let f = willett_numeric_force(R, e.gap, volume, 0.0, gamma);
                // Same formula, same inputs: rounding only.
                assert!(
                    (e.magnitude - f).abs() <= 1e-12 * f.abs(),
                    "gap {}: {} vs {f}",
                    e.gap,
                    e.magnitude
                );
                checked += 1;
            }
            None => {
                let d = sim.particles.position[1].x - sim.particles.position[0].x;
                ruptured_at = Some(d - 2.0 * R);
                break;
            }
        }
    }
    assert!(checked > 100);
    let at = ruptured_at.expect("ruptured");
    // The first step past s_c: the gap grows 2 v dt per step.
    assert!(
        at > s_c && at <= s_c + 2.0 * v * dt * (1.0 + 1e-9),
        "ruptured at {at}, s_c {s_c}"
    );
}

/// Viscous bridge damping resists the separation: on a pair separating at 2 v the bridge
/// pulls with the law's force plus c 2 v.
#[test]
fn viscous_bridge_damping_adds_c_times_the_separation_speed() {
    let law = LinearLaw {
        f0: 1e-4,
        rupture: 0.1 * R,
    };
    let c = 2e-3;
    let v = 1e-3;
    let spheres = [
        Sphere::at_rest(Vec3::new(-R - 0.005 * R, 0.0, 0.0), R, RHO),
        Sphere::at_rest(Vec3::new(R + 0.005 * R, 0.0, 0.0), R, RHO),
    ];
    let mut particles = Particles::new(&spheres).unwrap();
    let left = particles.add_group(Vec3::new(-v, 0.0, 0.0));
    let right = particles.add_group(Vec3::new(v, 0.0, 0.0));
    particles.set_kinematic(0, left).unwrap();
    particles.set_kinematic(1, right).unwrap();
    let stage = CapillaryStage::new(
        law,
        CapillaryParams {
            surface_tension: 0.072,
            contact_angle: 0.0,
            formation: Formation::Condensation { cutoff_ratio: 0.3 },
            volume: VolumeRule::PerBridge(1e-12),
            viscous_damping: c,
        },
    )
    .unwrap();
    let mut sim = Simulation::new(particles, open_box(0.1), linear(1.0), stage, settings(1e-5)).unwrap();
    for _ in 0..100 {
        sim.advance().unwrap();
        let e = sim.wetting().evaluations()[0];
        let expected = law.force(e.gap) + c * 2.0 * v;
        // Rounding only.
        assert!(
            (sim.particles.force[0].x - expected).abs() < 1e-12 * expected,
            "{} vs {expected}",
            sim.particles.force[0].x
        );
    }
}

/// A servo wall squeezes a sphere against a fixed wall until it carries its target force;
/// the sphere then overlaps each wall by F / K.
#[test]
fn servo_wall_reaches_its_target_force() {
    let target = 1e-3;
    let floor = caking_engine::Wall::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0), Vec3::ZERO).unwrap();
    let top = caking_engine::Wall::servo(
        Vec3::new(0.0, 0.0, 2.2 * R),
        Vec3::new(0.0, 0.0, -1.0),
        caking_engine::Servo {
            target_force: target,
            gain: 1.0,
            max_speed: 0.01,
        },
    )
    .unwrap();
    let spheres = [Sphere::at_rest(Vec3::new(0.0, 0.0, 1.0 * R), R, RHO)];
    let dt = PI * (mass(R) / K).sqrt() / 100.0;
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        open_box(0.1),
        linear(1.0),
        NoCapillary,
        Settings {
            walls: vec![floor, top],
            ..settings(dt)
        },
    )
    .unwrap();
    sim.run(200_000).unwrap();
    // Compression on each wall: the target (rounding and the servo's residual speed).
    assert!(
        (sim.wall_force()[1].z - target).abs() < 1e-6 * target,
        "{:?}",
        sim.wall_force()[1]
    );
    assert!(
        (sim.wall_force()[0].z + target).abs() < 1e-6 * target,
        "{:?}",
        sim.wall_force()[0]
    );
    let gap = sim.walls[1].point.z - sim.walls[0].point.z;
    assert!(
        (2.0 * R - gap - 2.0 * target / K).abs() < 1e-6 * target / K,
        "wall gap {gap}"
    );
}

/// Van der Waals: between two spheres held at a gap the force is A R* / (6 s^2) (Hamaker,
/// Derjaguin), zero past the cut-off, and the search range covers the cut-off.
#[rstest]
#[case(0.5e-9, true)]
#[case(2e-9, true)]
#[case(20e-9, false)]
fn van_der_waals_force_at_a_gap(#[case] gap: f64, #[case] inside: bool) {
    let r = 2.285e-6;
    let (a, s0, cutoff) = (1e-19, 0.4e-9, 10e-9);
    let law = caking_engine::WithVdw {
        contact: linear(1.0),
        vdw: caking_engine::VanDerWaals::new(a, s0, cutoff).unwrap(),
    };
    let spheres = [
        Sphere::at_rest(Vec3::new(-r - 0.5 * gap, 0.0, 0.0), r, 1500.0),
        Sphere::at_rest(Vec3::new(r + 0.5 * gap, 0.0, 0.0), r, 1500.0),
    ];
    let mut particles = Particles::new(&spheres).unwrap();
    let g = particles.add_group(Vec3::ZERO);
    particles.set_kinematic(0, g).unwrap();
    particles.set_kinematic(1, g).unwrap();
    let sim = Simulation::new(particles, open_box(1e-4), law, NoCapillary, settings(1e-12)).unwrap();
    assert!(sim.neighbours().range >= cutoff);
    assert!(sim.schedule().iter().any(|s| s.ends_with("+ van-der-waals")));
    let expected = if inside {
        a * (0.5 * r) / (6.0 * gap * gap)
    } else {
        0.0
    };
    // Rounding only (the gap is a difference of two 2e-6 m positions: 1e-16 / 5e-10).
    assert!(
        (sim.particles.force[0].x - expected).abs() <= 1e-6 * expected.max(1e-30),
        "{} vs {expected}",
        sim.particles.force[0].x
    );
    assert_eq!(sim.observe().contacts, 0);
}

/// Hard cases through the whole stage, every law of caking-capillary: zero gap, 1e-12 R,
/// overlap, and volumes from 1e-12 to 1e-2 of the particle volume. Each run gives finite
/// forces or an explicit error; none panics or returns NaN.
#[rstest]
fn hard_bridge_cases_give_finite_forces_or_errors(
    #[values(0.0, 1e-12, -1e-4, 0.05)] gap_over_r: f64,
    #[values(1e-12, 1e-6, 1e-2)] v_over_vp: f64,
) {
    use caking_capillary::law::AnyLaw;
    use caking_capillary::LawKind;
    let r = 2.285e-6;
    let vp = 4.0 / 3.0 * PI * r * r * r;
    for kind in LawKind::ALL {
        if kind == LawKind::YoungLaplace && v_over_vp < 1e-6 {
            continue; // the exact solver's own tests cover its small-volume limit
        }
        let gap = gap_over_r * r;
        let spheres = [
            Sphere::at_rest(Vec3::new(-r - 0.5 * gap, 0.0, 0.0), r, 1500.0),
            Sphere::at_rest(Vec3::new(r + 0.5 * gap, 0.0, 0.0), r, 1500.0),
        ];
        let stage = CapillaryStage::new(
            AnyLaw::new(kind),
            CapillaryParams {
                surface_tension: 0.072,
                contact_angle: 0.0,
                formation: Formation::Condensation { cutoff_ratio: 0.3 },
                volume: VolumeRule::PerBridge(v_over_vp * vp),
                viscous_damping: 0.0,
            },
        )
        .unwrap();
        let dt = PI * (0.5 * 7.496e-14_f64 / 100.0).sqrt() / 50.0;
        let contact = Composed {
            normal: LinearSpringDashpot::new(100.0, 1.0).unwrap(),
            tangential: Off,
        };
        let result = Simulation::new(
            Particles::new(&spheres).unwrap(),
            open_box(1e-4),
            contact,
            stage,
            settings(dt),
        )
        .and_then(|mut sim| {
            sim.run(5)?;
            Ok(sim)
        });
        match result {
            Ok(sim) => {
                for f in &sim.particles.force {
                    assert!(
                        f.is_finite(),
                        "{kind}: gap {gap_over_r} R, V {v_over_vp} Vp: force {f:?}"
                    );
                }
            }
            Err(e) => {
                // An explicit error must name something: not a NaN slipping through.
                assert!(!matches!(e, EngineError::NonFinite { .. }), "{kind}: {e}");
            }
        }
    }
}
