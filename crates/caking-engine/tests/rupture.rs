//! Bridges that rupture inside a run: the engine marks them dead and removes them once per
//! `run`/`advance` and before each neighbour rebuild. That must leave the same state, bit
//! for bit, as removing them at the step they broke (one `advance` per step), and the views
//! after a run must list live bridges only, with the liquid accounted for.

use caking_capillary::closed_form::WillettNumeric;
use caking_engine::{
    CapillaryParams, CapillaryStage, Composed, Coulomb, Formation, LinearSpringDashpot, Particles, Settings,
    Simulation, Vec3, VolumeRule, Wetting,
};

#[path = "../benches/common/mod.rs"]
mod common;

/// The seed's sphere radius [m], solid density [kg/m^3] and contact stiffness [N/m].
const R: f64 = 2.285e-6;
const RHO: f64 = 1500.0;
const K: f64 = 100.0;

type Wet = Simulation<Composed<LinearSpringDashpot, Coulomb>, CapillaryStage<WillettNumeric>>;

/// The benches' jittered 8 x 8 x 8 cubic lattice at porosity 0.5 (periodic) with bridges
/// within 0.3 R, shaken: velocities of up to 1 m/s per component (a fixed pattern), fast
/// enough that bridges stretch past rupture within a hundred steps.
fn shaken_wet_lattice() -> Wet {
    let (mut spheres, domain) = common::jittered_lattice([8, 8, 8], R, RHO);
    for (k, s) in spheres.iter_mut().enumerate() {
        let x = k as f64;
        s.velocity = Vec3::new((7.3 * x).sin(), (3.1 * x).sin(), (5.7 * x).sin());
    }
    let stage = CapillaryStage::new(
        WillettNumeric,
        CapillaryParams {
            surface_tension: 0.072,
            contact_angle: 0.0,
            formation: Formation::Condensation { cutoff_ratio: 0.3 },
            volume: VolumeRule::Saturation(0.0064),
            viscous_damping: 0.0,
        },
    )
    .unwrap();
    Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        Composed {
            normal: LinearSpringDashpot::new(K, 1.0).unwrap(),
            tangential: Coulomb::new(0.3, 2.0 / 7.0, 1.0).unwrap(),
        },
        stage,
        Settings::new(5e-9),
    )
    .unwrap()
}

/// Everything a later step or an observer reads: positions, velocities, spins, and the
/// bridges by pair and volume bits.
fn state(sim: &Wet) -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec3>, Vec<(u32, u32, u64)>) {
    let p = &sim.particles;
    let bridges = sim
        .wetting()
        .bridges()
        .iter()
        .map(|b| (b.i, b.j, b.volume.to_bits()))
        .collect();
    (
        p.position.clone(),
        p.velocity.clone(),
        p.angular_velocity.clone(),
        bridges,
    )
}

#[test]
fn ruptures_inside_a_run_leave_the_state_of_one_step_at_a_time() {
    const STEPS: u64 = 120;
    let mut whole = shaken_wet_lattice();
    let mut single = shaken_wet_lattice();
    let mut chunks = shaken_wet_lattice();
    let formed = whole.wetting().bridges().len();
    let liquid: f64 = whole.wetting().bridges().iter().map(|b| b.volume).sum();
    let builds = whole.neighbours().builds;

    whole.run(STEPS).unwrap();
    for _ in 0..STEPS {
        single.advance().unwrap();
    }
    for _ in 0..STEPS / 10 {
        chunks.run(10).unwrap();
    }

    // The case must exercise what it tests: ruptures, and a rebuild while some are pending.
    let ruptures = whole.wetting().ruptures();
    assert!(ruptures >= 20, "{ruptures} ruptures of {formed} bridges");
    assert!(
        whole.neighbours().builds >= builds + 2,
        "{} neighbour builds during the run",
        whole.neighbours().builds - builds
    );
    assert!(state(&whole) == state(&single), "run(n) and n advances differ");
    assert!(state(&whole) == state(&chunks), "run(n) and runs of 10 differ");
    for other in [&single, &chunks] {
        assert_eq!(other.wetting().ruptures(), ruptures);
        assert_eq!(
            other.wetting().released_liquid().to_bits(),
            whole.wetting().released_liquid().to_bits()
        );
    }

    // Settled views: only live bridges, one evaluation each, none marked ruptured.
    let w = whole.wetting();
    assert_eq!(w.bridges().len() as u64 + ruptures, formed as u64);
    assert_eq!(w.evaluations().len(), w.bridges().len());
    assert!(w.evaluations().iter().all(|e| !e.ruptured));
    // Fixed volume: the liquid still in bridges plus the released liquid is the liquid
    // placed (a sum of the same volumes in another order: a few ulps).
    let kept: f64 = w.bridges().iter().map(|b| b.volume).sum();
    let total = kept + w.released_liquid();
    assert!(
        (total - liquid).abs() <= 1e-12 * liquid,
        "{total} m^3 in bridges and released against {liquid} m^3 placed"
    );
}

/// Each particle's force after a step, summed again from the views: over its candidate
/// pairs in the order the engine sums them, each pair's contact force, then the force of
/// the pair's live bridge, if it has one (no gravity, walls or damping in this scene).
fn forces_from_the_views(sim: &Wet) -> Vec<Vec3> {
    let (list, w) = (sim.neighbours(), sim.wetting());
    (0..sim.particles.len())
        .map(|i| {
            let mut f = Vec3::ZERO;
            for &e in list.adjacency.of(i) {
                let k = (e >> 1) as usize;
                let contact = sim.pair_force()[k].force;
                let bridge = w
                    .last_pairs()
                    .binary_search(&list.pairs[k])
                    .ok()
                    .map(|b| w.evaluations()[b].force);
                if e & 1 == 0 {
                    f += contact;
                    if let Some(b) = bridge {
                        f += b;
                    }
                } else {
                    f -= contact;
                    if let Some(b) = bridge {
                        f -= b;
                    }
                }
            }
            f
        })
        .collect()
}

#[test]
fn a_ruptured_bridge_adds_no_force_from_the_step_it_breaks() {
    let mut sim = shaken_wet_lattice();
    let mut steps_with_ruptures = 0;
    for _ in 0..60 {
        let before = sim.wetting().ruptures();
        sim.advance().unwrap();
        steps_with_ruptures += usize::from(sim.wetting().ruptures() > before);
        let expected = forces_from_the_views(&sim);
        assert!(
            sim.particles.force == expected,
            "step {}: the particles' forces are not the sum of the contacts and the live bridges",
            sim.step()
        );
    }
    assert!(
        steps_with_ruptures >= 5,
        "only {steps_with_ruptures} steps with ruptures"
    );
}
