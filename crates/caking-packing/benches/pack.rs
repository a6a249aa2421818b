//! Criterion benches of packing generation and statistics (1000 spheres, short settings).
//!
//! `cargo bench -p caking-packing`. Timings of 10 000 and 100 000 spheres, stage by stage,
//! come from `caking pack` (its `time:` line) and the `pack_timing` example.

// criterion_group! generates undocumented functions.
#![allow(missing_docs)]

use std::time::Duration;

use caking_packing::{pack, statistics, PackRequest, SizeDistribution, StatsOptions};
use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};

fn request(porosity: f64) -> PackRequest {
    PackRequest {
        count: 1000,
        porosity,
        sizes: SizeDistribution::Mono { radius: 2.285e-6 },
        periodic: [true; 3],
        seed: 1,
    }
}

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("pack");
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4));
    for porosity in [0.5, 0.42] {
        let req = request(porosity);
        group.bench_function(format!("generate_1000_porosity_{porosity}"), |b| {
            b.iter(|| pack(&req, &mut |_| {}).unwrap())
        });
    }
    let packing = pack(&request(0.5), &mut |_| {}).unwrap().0;
    let options = StatsOptions::default();
    group.bench_function("statistics_1000", |b| {
        b.iter(|| statistics(&packing, &options).unwrap())
    });
    group.bench_function("csv_1000", |b| b.iter(|| packing.to_csv_string()));
    group.finish();
}

criterion_group!(pack_benches, benches);
criterion_main!(pack_benches);
