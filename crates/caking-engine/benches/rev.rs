//! Throughput on the seed's REV-like scene (10 000 spheres, porosity 0.5, periodic, linear
//! contact + Coulomb friction + a bridge on every pair with gap <= 0.3 R), in
//! particle-steps per second on 1 and 2 threads, closed-form and toroidal laws separately;
//! a 1 000-sphere wet REV step with each law (`rev1000_step`: the exact and toroidal laws
//! against washino); and the zero-cost check: the composed dry law with `Off` parts against
//! a hand-written loop over the same pairs.
//!
//! The packing is a jittered simple cubic lattice (20 x 20 x 25): ~3 bridges per particle,
//! the seed's REV has ~3.3 (peers.md). Run: `cargo bench -p caking-engine --bench rev` (one group: `-- rev1000_step`).

// criterion's macros generate undocumented functions.
#![allow(missing_docs)]

use caking_capillary::closed_form::WillettNumeric;
use caking_capillary::law::{AnyLaw, LawKind};
use caking_capillary::toroidal::Toroidal;
use caking_capillary::BridgeLaw;
use caking_engine::{
    CapillaryParams, CapillaryStage, Composed, Coulomb, Domain, Formation, LinearSpringDashpot, NoCapillary,
    Off, Particles, Settings, Simulation, Sphere, Vec3, VolumeRule,
};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput};

mod common;

const R: f64 = 2.285e-6;
const RHO: f64 = 1500.0;
const K: f64 = 100.0;
const DT: f64 = 5e-9;
const STEPS: u64 = 5;

fn rev_spheres(count: [usize; 3]) -> (Vec<Sphere>, Domain) {
    common::jittered_lattice(count, R, RHO)
}

fn settings(threads: usize) -> Settings {
    Settings {
        dt: DT,
        skin: None,
        gravity: None,
        damping: None,
        walls: vec![],
        threads,
        energy: false,
    }
}

fn wet<L: BridgeLaw + 'static>(
    law: L,
    threads: usize,
) -> Simulation<Composed<LinearSpringDashpot, Coulomb>, CapillaryStage<L>> {
    wet_rev(law, threads, [20, 20, 25], 0.0064, 0.0)
}

/// The wet REV of `count` spheres per axis at saturation `saturation` [-] and contact
/// angle `theta` [rad], after 200 steps of settling.
fn wet_rev<L: BridgeLaw + 'static>(
    law: L,
    threads: usize,
    count: [usize; 3],
    saturation: f64,
    theta: f64,
) -> Simulation<Composed<LinearSpringDashpot, Coulomb>, CapillaryStage<L>> {
    let (spheres, domain) = rev_spheres(count);
    let contact = Composed {
        normal: LinearSpringDashpot::new(K, 1.0).expect("valid"),
        tangential: Coulomb::new(0.3, 2.0 / 7.0, 1.0).expect("valid"),
    };
    let stage = CapillaryStage::new(
        law,
        CapillaryParams {
            surface_tension: 0.072,
            contact_angle: theta,
            formation: Formation::Condensation { cutoff_ratio: 0.3 },
            volume: VolumeRule::Saturation(saturation),
            viscous_damping: 0.0,
        },
    )
    .expect("valid");
    let mut sim = Simulation::new(
        Particles::new(&spheres).expect("valid"),
        domain,
        contact,
        stage,
        settings(threads),
    )
    .expect("valid scene");
    // Let the bridges pull the packing into contact first (the state the seed's runs
    // spend their time in).
    sim.run(200).expect("runs");
    sim
}

fn bench_rev(c: &mut Criterion) {
    let mut g = c.benchmark_group("rev_step");
    g.sampling_mode(SamplingMode::Flat).sample_size(10);
    g.throughput(Throughput::Elements(10_000 * STEPS));
    for threads in [1usize, 2] {
        let mut sim = wet(WillettNumeric, threads);
        eprintln!(
            "willett-numeric, {threads} thread(s): {} bridges, {} candidate pairs",
            sim.wetting_bridges(),
            sim.neighbours().pairs.len()
        );
        g.bench_function(BenchmarkId::new("willett-numeric", threads), |b| {
            b.iter(|| sim.run(STEPS).expect("runs"))
        });
        let mut sim = wet(Toroidal::boundary(), threads);
        g.bench_function(BenchmarkId::new("toroidal", threads), |b| {
            b.iter(|| sim.run(STEPS).expect("runs"))
        });
    }
    g.finish();
}

/// One step of a 1 000-sphere wet REV (10 x 10 x 10, periodic, saturation 2.56 %, contact
/// angle 15 deg) with each law prepared once per bridge: the exact Young-Laplace law and the
/// seed's toroidal law against LIGGGHTS's closed form washino (the target: at most 1.5 times
/// washino's step), and the tabulated exact law. One thread. `rev1000_step/<law>` gives the
/// time of one step.
fn bench_rev1000(c: &mut Criterion) {
    let mut g = c.benchmark_group("rev1000_step");
    g.sampling_mode(SamplingMode::Flat).sample_size(20);
    g.throughput(Throughput::Elements(1_000));
    let theta = 15f64.to_radians();
    for kind in [
        LawKind::Washino,
        LawKind::Toroidal,
        LawKind::YoungLaplace,
        LawKind::Tabulated,
    ] {
        let mut sim = wet_rev(AnyLaw::new(kind), 1, [10, 10, 10], 0.0256, theta);
        eprintln!(
            "rev1000 {kind}: {} bridges, {} prepared form(s)",
            sim.wetting_bridges(),
            sim.wetting().prepared_forms()
        );
        g.bench_function(kind.name(), |b| b.iter(|| sim.run(1).expect("runs")));
    }
    g.finish();
}

/// The pair loop of `Composed<LinearSpringDashpot, Off>` written by hand: same pairs, same
/// per-pair output buffer (a force per pair, as `PairForce<()>`), same per-particle gather
/// over the same adjacency, the same two O(N) passes the engine makes each step
/// (Verlet-skin displacement check, non-finite check), and the engine's arithmetic
/// (reciprocal of the distance, damping 2 zeta sqrt(K) sqrt(m*)), with no traits, no
/// generic stages and no schedule.
fn hand_written_forces(
    p: &Particles,
    domain: &Domain,
    pairs: &[(u32, u32)],
    adjacency: &caking_engine::neighbours::Adjacency,
    out: &mut [Vec3],
    force: &mut [Vec3],
    reference: &[Vec3],
) {
    let zeta = 1.0;
    let sqrt_k = K.sqrt();
    let skin2 = 0.25 * (0.1 * R) * (0.1 * R);
    let moved = p
        .position
        .iter()
        .zip(reference)
        .any(|(&x, &r)| domain.min_image(x - r).norm2() > skin2);
    assert!(!moved);
    for (k, &(i, j)) in pairs.iter().enumerate() {
        let (i, j) = (i as usize, j as usize);
        let d = domain.min_image(p.position[j] - p.position[i]);
        let sum = p.radius[i] + p.radius[j];
        let d2 = d.norm2();
        if d2 >= sum * sum {
            out[k] = Vec3::ZERO;
            continue;
        }
        let dist = d2.sqrt();
        let n = d * (1.0 / dist);
        let m = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
        let vn = (p.velocity[i] - p.velocity[j]).dot(n);
        let f = K * (sum - dist) + 2.0 * zeta * sqrt_k * m.sqrt() * vn;
        out[k] = -(n * f);
    }
    for (i, f) in force.iter_mut().enumerate() {
        let mut fi = Vec3::ZERO;
        for &e in adjacency.of(i) {
            let pf = out[(e >> 1) as usize];
            if e & 1 == 0 {
                fi += pf;
            } else {
                fi -= pf;
            }
        }
        *f = fi;
    }
    assert!(force.iter().all(|f| f.is_finite()) && p.position.iter().all(|x| x.is_finite()));
}

fn bench_zero_cost(c: &mut Criterion) {
    let mut g = c.benchmark_group("dry_forces");
    // 100 samples over 10 s each: the machine is shared, so many short samples give a
    // median that load spikes move little.
    g.sample_size(100)
        .measurement_time(std::time::Duration::from_secs(10));
    let (spheres, domain) = rev_spheres([20, 20, 25]);
    // Compress the lattice slightly so that every lattice bond is a contact.
    let spheres: Vec<Sphere> = spheres
        .iter()
        .map(|s| Sphere {
            radius: 1.02 * s.radius,
            ..*s
        })
        .collect();
    let contact = Composed {
        normal: LinearSpringDashpot::new(K, 1.0).expect("valid"),
        tangential: Off,
    };
    let mut sim = Simulation::new(
        Particles::new(&spheres).expect("valid"),
        domain,
        contact,
        NoCapillary,
        settings(1),
    )
    .expect("valid");
    let touching = sim.pair_force().iter().filter(|p| p.touching()).count();
    eprintln!(
        "dry forces: {} pairs, {touching} touching",
        sim.neighbours().pairs.len()
    );
    g.bench_function("composed<linear, off>", |b| {
        b.iter(|| sim.compute_forces().expect("ok"))
    });
    let pairs = sim.neighbours().pairs.clone();
    let adjacency = sim.neighbours().adjacency.clone();
    let mut out = vec![Vec3::ZERO; pairs.len()];
    let mut force = vec![Vec3::ZERO; sim.particles.len()];
    let reference = sim.particles.position.clone();
    // The same arithmetic: the hand-written loop gives the engine's forces exactly.
    sim.compute_forces().expect("ok");
    hand_written_forces(
        &sim.particles,
        &sim.domain(),
        &pairs,
        &adjacency,
        &mut out,
        &mut force,
        &reference,
    );
    assert!(
        force == sim.particles.force,
        "the hand-written loop must compute the engine's forces"
    );
    g.bench_function("hand-written", |b| {
        b.iter(|| {
            hand_written_forces(
                &sim.particles,
                &sim.domain(),
                &pairs,
                &adjacency,
                &mut out,
                &mut force,
                &reference,
            )
        })
    });
    g.finish();
    // Interleaved: engine and hand-written calls alternate, so that a change of load on a
    // shared machine hits both alike; the median of the per-round ratios and its quartiles.
    let rounds = 400;
    let mut ratios = Vec::with_capacity(rounds);
    let (mut best_engine, mut best_hand) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..rounds {
        let t = std::time::Instant::now();
        for _ in 0..5 {
            sim.compute_forces().expect("ok");
        }
        let engine = t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        for _ in 0..5 {
            hand_written_forces(
                &sim.particles,
                &sim.domain(),
                &pairs,
                &adjacency,
                &mut out,
                &mut force,
                &reference,
            );
        }
        let hand = t.elapsed().as_secs_f64();
        best_engine = best_engine.min(engine / 5.0);
        best_hand = best_hand.min(hand / 5.0);
        ratios.push(engine / hand);
    }
    ratios.sort_by(f64::total_cmp);
    eprintln!(
        "dry forces, interleaved over {rounds} rounds: engine / hand-written time ratio median {:.3} \
         (quartiles {:.3} .. {:.3}); fastest call {:.1} us vs {:.1} us (ratio {:.3})",
        ratios[rounds / 2],
        ratios[rounds / 4],
        ratios[3 * rounds / 4],
        1e6 * best_engine,
        1e6 * best_hand,
        best_engine / best_hand
    );
}

trait BridgeCount {
    fn wetting_bridges(&self) -> usize;
}

impl<C: caking_engine::ContactLaw, W: caking_engine::Wetting> BridgeCount for Simulation<C, W> {
    fn wetting_bridges(&self) -> usize {
        self.wetting().bridges().len()
    }
}

criterion_group!(benches, bench_rev, bench_rev1000, bench_zero_cost);
criterion_main!(benches);
