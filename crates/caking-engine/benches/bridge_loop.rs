//! Criterion bench: the engine's bridge loop alone, per law, in nanoseconds per bridge-step.
//!
//! A 1 000-sphere jittered lattice at porosity 0.5 (periodic), a bridge on every pair with
//! gap <= 0.3 R (V* = 0.01, theta = 15 deg), each law prepared once per bridge; one
//! iteration is one call of the capillary stage's `compute`, the step's pass over the
//! candidate pairs with a contact stage that computes nothing ([`NoContact`]): every
//! candidate pair's separation, and for each bridge its gap, prepared force and evaluation
//! record, on one thread. Its throughput is the number of
//! bridges, so `target/criterion/bridge_loop/<law>/new/estimates.json` divided by the
//! `Elements` of `benchmark.json` is the time per bridge-step, the cost `cargo xtask
//! validate` puts beside each law's accuracy. Run: `cargo bench -p caking-engine --bench
//! bridge_loop`. Each law is measured for 1 s after 0.5 s of warm-up, 20 samples (as the
//! per-call bench of the laws): one iteration is about a millisecond, so that is still
//! hundreds of iterations per law, and validate, which runs this bench, spends about
//! 30 s on it instead of the two minutes of criterion's defaults.

// criterion's macros generate undocumented functions.
#![allow(missing_docs)]

use std::f64::consts::PI;
use std::time::Duration;

use caking_capillary::law::{AnyLaw, LawKind};
use caking_engine::exec::Exec;
use caking_engine::neighbours::NeighbourList;
use caking_engine::pair_pass::PairPass;
use caking_engine::Vec3;
use caking_engine::{CapillaryParams, CapillaryStage, Domain, Formation, Particles, VolumeRule, Wetting};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

mod common;

const R: f64 = 2.285e-6;

fn lattice(n: usize) -> (Particles, Domain) {
    let (spheres, domain) = common::jittered_lattice([n; 3], R, 1500.0);
    (Particles::new(&spheres).expect("valid"), domain)
}

/// A contact stage that computes nothing, so that the pass costs its bridges' part.
struct NoContact;

impl PairPass for NoContact {
    type Force = ();
    type History = ();
    fn pair(&self, _: usize, _: usize, _: Vec3, _: f64, _: &mut (), _: &mut ()) {}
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
        neighbours.build(&exec, &domain, &particles.position, &particles.radius, &[]);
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
        let (mut force, mut history) = (vec![(); neighbours.pairs.len()], vec![(); neighbours.pairs.len()]);
        g.bench_function(kind.name(), |b| {
            b.iter(|| {
                stage
                    .compute(
                        &exec,
                        &domain,
                        &particles,
                        &neighbours,
                        &NoContact,
                        &mut force,
                        &mut history,
                    )
                    .expect("bridge loop")
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .measurement_time(Duration::from_secs(1))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    targets = bench_bridge_loop
}
criterion_main!(benches);
