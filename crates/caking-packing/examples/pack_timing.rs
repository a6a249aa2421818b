//! Times one packing generation stage by stage: `cargo run --release -p caking-packing --example
//! pack_timing -- N POROSITY [SEED] [PHI0] [DPHI] [TOL] [MID_TOL] [MID_ITER]`.

use std::time::Instant;

use caking_packing::{pack_with, statistics, PackOptions, PackRequest, SizeDistribution, StatsOptions};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let porosity: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.5);
    let seed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut options = PackOptions::default();
    if let Some(v) = args.get(4).and_then(|s| s.parse().ok()) {
        options.initial_solid_fraction = v;
    }
    if let Some(v) = args.get(5).and_then(|s| s.parse().ok()) {
        options.growth_step = v;
    }
    if let Some(v) = args.get(6).and_then(|s| s.parse().ok()) {
        options.final_tolerance = v;
    }
    if let Some(v) = args.get(7).and_then(|s| s.parse().ok()) {
        options.intermediate_tolerance = v;
    }
    if let Some(v) = args.get(8).and_then(|s| s.parse().ok()) {
        options.step_iterations = v;
    }
    let request = PackRequest {
        count: n,
        porosity,
        sizes: SizeDistribution::Mono { radius: 2.285e-6 },
        periodic: [true; 3],
        seed,
    };
    let t = Instant::now();
    let (packing, report) = match pack_with(&request, &options, &mut |_| {}) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    };
    let total = t.elapsed().as_secs_f64();
    for s in &report.stages {
        println!(
            "stage {:<8} {:>8.3} s {:>8} iterations",
            s.name, s.seconds, s.iterations
        );
    }
    println!(
        "total {total:.3} s, growth steps {}, rebuilds {}, max overlap {:.2e}",
        report.growth_steps, report.neighbour_rebuilds, report.max_overlap
    );
    let t = Instant::now();
    let stats = statistics(&packing, &StatsOptions::default()).expect("statistics");
    println!("statistics {:.3} s", t.elapsed().as_secs_f64());
    println!("porosity {}", stats.porosity);
    for sh in std::iter::once(&stats.contacts).chain(&stats.shells) {
        let f = sh.fabric.as_ref().map(|f| f.anisotropy).unwrap_or(0.0);
        let o = sh.order.as_ref();
        println!(
            "shell c={:<6} pairs {:>7} z {:.3} isolated {:.3} anisotropy {:.4} Q6 {:.4} q6 {:.4} crystal {:.4}",
            sh.cutoff,
            sh.pairs,
            sh.coordination,
            sh.isolated_fraction,
            f,
            o.map(|o| o.q6_global).unwrap_or(0.0),
            o.map(|o| o.q6_local_mean).unwrap_or(0.0),
            o.map(|o| o.crystalline_fraction).unwrap_or(0.0)
        );
    }
}
