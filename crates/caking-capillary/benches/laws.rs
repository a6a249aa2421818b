//! Criterion bench: the time of one bridge-force evaluation for every law (`law/<name>`).
//!
//! Each iteration evaluates ONE bridge, cycling through a fixed set: equal spheres of the
//! seed's radius (2.285 um), water, theta = 0, V* = 1e-3, gaps 0, 0.02 R, ..., 0.2 R (11
//! gaps; the largest are past rupture for most laws, as in a packing where some pairs sit
//! beyond their bridges' reach). So `target/criterion/law/<name>/new/estimates.json` gives
//! nanoseconds per evaluation directly. `law/toroidal-cold-bridged` is the cold toroidal
//! solve on the bridges that exist (gaps 0..0.12 R, all below the toroidal rupture);
//! `law/prepared-<name>` is the prepared form of the same bridge (`BridgeLaw::prepare`,
//! the engine's per-bridge entry point) on those gaps.
//!
//! Run: `cargo bench -p caking-capillary --bench laws` (about a minute).

// criterion_group! generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use caking_capillary::law::AnyLaw;
use caking_capillary::{BridgeInput, BridgeLaw, BridgeSpec, LawKind};
use criterion::{criterion_group, criterion_main, Criterion};

const RADIUS: f64 = 2.285e-6;
const GAMMA: f64 = 0.07197;
const VOLUME_STAR: f64 = 1e-3;

fn inputs() -> Vec<BridgeInput> {
    (0..=10)
        .map(|i| BridgeInput::from_star(RADIUS, 0.02 * i as f64, VOLUME_STAR, 0.0, GAMMA))
        .collect()
}

fn bench_laws(c: &mut Criterion) {
    let inputs = inputs();
    let mut group = c.benchmark_group("law");
    for kind in LawKind::ALL {
        let law = AnyLaw::new(kind);
        let mut i = 0usize;
        group.bench_function(kind.name(), |b| {
            b.iter(|| {
                i = if i + 1 == inputs.len() { 0 } else { i + 1 };
                // Errors (a solver's non-convergence) are timed like answers.
                black_box(
                    law.evaluate(black_box(&inputs[i]))
                        .map(|o| o.force())
                        .unwrap_or(f64::NAN),
                )
            })
        });
    }
    // Cold against warm-started toroidal on the bridges that exist (gaps 0..0.12 R; the
    // toroidal rupture gap at V* = 1e-3 is 0.138 R): the engine removes ruptured bridges
    // (their rupture gap is known), so warm starts only ever see existing ones. Per-bridge
    // hints; each bridge's gap alternates by 1e-6 R between calls.
    let law = AnyLaw::new(LawKind::Toroidal);
    let bridged: Vec<BridgeInput> = inputs
        .iter()
        .copied()
        .filter(|inp| inp.gap <= 0.12 * RADIUS + 1e-18)
        .collect();
    let mut i = 0usize;
    group.bench_function("toroidal-cold-bridged", |b| {
        b.iter(|| {
            i = if i + 1 == bridged.len() { 0 } else { i + 1 };
            black_box(
                law.evaluate(black_box(&bridged[i]))
                    .map(|o| o.force())
                    .unwrap_or(f64::NAN),
            )
        })
    });
    // Prepared forms (the engine's per-bridge entry point): one bridge of V* = 1e-3 at
    // theta = 0, its force over the gaps 0..0.12 R of the inputs above.
    let spec = BridgeSpec::of(&bridged[0]);
    for kind in LawKind::ALL {
        let law = AnyLaw::new(kind);
        let Ok(prepared) = law.prepare(&spec) else {
            continue;
        };
        let gaps: Vec<f64> = bridged.iter().map(|inp| inp.gap).collect();
        let mut i = 0usize;
        group.bench_function(format!("prepared-{}", kind.name()), |b| {
            b.iter(|| {
                i = if i + 1 == gaps.len() { 0 } else { i + 1 };
                black_box(prepared.force(black_box(gaps[i])).unwrap_or(f64::NAN))
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .measurement_time(Duration::from_secs(1))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    targets = bench_laws
}
criterion_main!(benches);
