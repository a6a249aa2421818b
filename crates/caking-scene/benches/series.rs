//! What the series costs: a shipped scene run for 10 000 steps through the experiment
//! runner, with a `series.csv` row every step (10 000 rows, appended through [`SeriesFile`])
//! and with one row at the end; the ratio of the two is the cost of the rows. Two scenes:
//! `scenes/pair-collision.toml` (2 spheres, where a step costs less than a row) and
//! `scenes/dry-rev.toml` (a 1 000-sphere REV).

// criterion's macros generate undocumented functions.
#![allow(missing_docs)]

use std::path::Path;

use caking_engine::Dynamics;
use caking_scene::experiment::{Experiment, Observer};
use caking_scene::series::SeriesFile;
use criterion::{criterion_group, criterion_main, Criterion};

/// An observer that writes only the series.
struct SeriesOnly(SeriesFile);

impl Observer for SeriesOnly {
    fn series(&mut self, sim: &dyn Dynamics, phase: &str) -> Result<(), String> {
        self.0.push(&sim.observe(), phase).map_err(|e| e.to_string())
    }
}

fn scene(name: &str, csv_every: u64) -> caking_scene::Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name);
    let path = path.as_path();
    let text = std::fs::read_to_string(path).expect("the shipped scene");
    let mut f = caking_scene::parse(path, &text).expect("parses");
    f.simulation.steps = Some(10_000);
    f.output.as_mut().expect("an [output] table").csv_every = Some(csv_every);
    caking_scene::seed::lower_value(path, path.parent().expect("a folder"), &f).expect("valid")
}

fn series(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("caking-bench-series-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let file = dir.join("series.csv");
    for (group, scene_file, samples) in [
        ("pair_collision_10000_steps", "pair-collision.toml", 20),
        ("dry_rev_10000_steps", "dry-rev.toml", 10),
    ] {
        let mut g = c.benchmark_group(group);
        g.sample_size(samples);
        for (name, every) in [("rows_every_step", 1), ("one_row", 10_000)] {
            let scene = scene(scene_file, every);
            g.bench_function(name, |b| {
                b.iter(|| {
                    let mut obs = SeriesOnly(SeriesFile::create(&file, 0).expect("writable"));
                    let mut x = Experiment::new(&scene, None).expect("builds");
                    x.run(&mut obs).expect("runs");
                    obs.0.flush().expect("flushed");
                    obs.0.rows()
                })
            });
        }
        g.finish();
    }
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, series);
criterion_main!(benches);
