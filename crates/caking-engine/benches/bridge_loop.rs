//! Criterion bench: the engine's bridge loop alone, per law, in nanoseconds per bridge-step.
//!
//! A 1 000-sphere jittered lattice at porosity 0.5 (periodic), a bridge on every pair with
//! gap <= 0.3 R (V* = 0.01, theta = 15 deg), each law prepared once per bridge; one
//! iteration is one call of the capillary stage's `compute` (the loop over the bridges: pair
//! gap, prepared force, evaluation record), on one thread. Its throughput is the number of
//! bridges, so `target/criterion/bridge_loop/<law>/new/estimates.json` divided by the
//! `Elements` of `benchmark.json` is the time per bridge-step, the cost `cargo xtask
//! validate` puts beside each law's accuracy. Run: `cargo bench -p caking-engine --bench
//! bridge_loop`.

// criterion's macros generate undocumented functions.
#![allow(missing_docs)]

use std::f64::consts::PI;

use caking_capillary::law::{AnyLaw, LawKind};
use caking_engine::exec::Exec;
use caking_engine::neighbours::NeighbourList;
use caking_engine::{
    CapillaryParams, CapillaryStage, Domain, Formation, Particles, Sphere, Vec3, VolumeRule, Wetting,
};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

const R: f64 = 2.285e-6;

fn lattice(n: usize) -> (Particles, Domain) {
    let a = R * (4.0 * PI / (3.0 * 0.5)).cbrt();
    let mut state: u64 = 0x9E3779B97F4A7C15;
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
                spheres.push(Sphere::at_rest(c, R, 1500.0));
            }
        }
    }
    let side = n as f64 * a;
    (
        Particles::new(&spheres).expect("valid"),
        Domain::new(Vec3::ZERO, Vec3::new(side, side, side), [true; 3]).expect("valid box"),
    )
}

fn bench_bridge_loop(c: &mut Criterion) {
    let (particles, domain) = lattice(10);
    let exec = Exec::new(1).expect("one thread");
    let mut g = c.benchmark_group("bridge_loop");
    for kind in LawKind::ALL {
        let mut stage = CapillaryStage::new(
            AnyLaw::new(kind),
            CapillaryParams {
                surface_tension: 0.072,
                contact_angle: 15f64.to_radians(),
                formation: Formation::Condensation { cutoff_ratio: 0.3 },
                volume: VolumeRule::PerBridge(0.01 * 4.0 / 3.0 * PI * R.powi(3)),
                viscous_damping: 0.0,
            },
        )
        .expect("valid");
        let mut neighbours = NeighbourList::new(stage.range(R), 0.1 * R);
        neighbours.build(&exec, &domain, &particles.position, &particles.radius);
        if let Err(e) = stage.initialise(&domain, &particles, &neighbours) {
            eprintln!("bridge_loop {kind}: no bridges ({e})");
            continue;
        }
        let bridges = stage.bridges().len() as u64;
        eprintln!(
            "bridge_loop {kind}: {bridges} bridges, {} prepared form(s)",
            stage.prepared_forms()
        );
        g.throughput(Throughput::Elements(bridges));
        g.bench_function(kind.name(), |b| {
            b.iter(|| {
                stage
                    .compute(&exec, &domain, &particles, &neighbours)
                    .expect("bridge loop")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_bridge_loop);
criterion_main!(benches);
