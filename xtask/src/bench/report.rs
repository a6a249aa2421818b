//! The benchmark's table on stdout and `target/bench/peers.json`.

use std::path::Path;
use std::process::Command;

use anyhow::{Context, Result};
use serde_json::json;

use super::caking::{PackingFiles, TWO_COPIES};
use super::{loadavg, BenchScene, Measurement};

/// The targets: every law at least this many times LIGGGHTS washino on one thread ...
pub const TARGET_RATIO: f64 = 4.0;
/// ... and at least this speed-up from one to two threads.
pub const TARGET_SPEEDUP: f64 = 1.8;

/// The CPU model from /proc/cpuinfo.
pub fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|v| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

/// Logical cores available.
pub fn nproc() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

fn find<'a>(runs: &'a [Measurement], code: &str, law: &str, threads: usize) -> Option<&'a Measurement> {
    runs.iter()
        .find(|m| m.code == code && m.law == law && m.threads == threads)
}

/// Rate over that of the same code and law on one thread, for the speed-up column (two
/// copies: over caking's one-thread run of the law).
fn speedup(runs: &[Measurement], m: &Measurement) -> Option<f64> {
    if m.threads == 1 {
        return None;
    }
    let code = if m.code == TWO_COPIES {
        "caking"
    } else {
        m.code.as_str()
    };
    find(runs, code, &m.law, 1).map(|one| m.particle_steps_per_s / one.particle_steps_per_s)
}

/// caking's rate over LIGGGHTS's at the same thread / rank count.
fn ratio(runs: &[Measurement], m: &Measurement) -> Option<f64> {
    if m.code != "caking" && m.code != "floor" {
        return None;
    }
    find(runs, "LIGGGHTS", "washino", m.threads).map(|l| m.particle_steps_per_s / l.particle_steps_per_s)
}

/// caking's rate per CPU-second over LIGGGHTS's, one thread against one rank only (where
/// CPU time stands for undisturbed wall time).
fn cpu_ratio(runs: &[Measurement], m: &Measurement) -> Option<f64> {
    if (m.code != "caking" && m.code != "floor") || m.threads != 1 {
        return None;
    }
    find(runs, "LIGGGHTS", "washino", 1).map(|l| m.particle_steps_per_cpu_s / l.particle_steps_per_cpu_s)
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("-".into(), |x| format!("{x:.digits$}"))
}

/// Prints the table.
pub fn print_table(runs: &[Measurement]) {
    println!();
    println!(
        "{:<9} {:<17} {:>7} {:>6} {:>9} {:>14} {:>12} {:>9} {:>8} {:>9} {:>14} {:>9}",
        "code",
        "law",
        "threads",
        "steps",
        "seconds",
        "particle-st/s",
        "vs LIGGGHTS",
        "speed-up",
        "bridges",
        "CPU share",
        "p-st/CPU-s",
        "CPU ratio"
    );
    for m in runs {
        println!(
            "{:<9} {:<17} {:>7} {:>6} {:>9.3} {:>14.3e} {:>12} {:>9} {:>8} {:>9.2} {:>14.3e} {:>9}",
            m.code,
            m.law,
            m.threads,
            m.steps,
            m.seconds,
            m.particle_steps_per_s,
            opt(ratio(runs, m), 2),
            opt(speedup(runs, m), 2),
            m.bridges_start.map_or("-".into(), |b| b.to_string()),
            m.cpu_share,
            m.particle_steps_per_cpu_s,
            opt(cpu_ratio(runs, m), 2)
        );
    }
    println!(
        "(threads: MPI ranks for LIGGGHTS; vs LIGGGHTS: caking's wall-clock rate over LIGGGHTS washino at the same \
         count; CPU share: cores the run got (CPU time / wall time; peers: whole process); CPU ratio: the same \
         ratio per CPU-second, 1 thread only, less sensitive to other load)"
    );
    if let Some(f) = runs.iter().find(|m| m.code == "floor") {
        let engine = find(runs, "caking", "washino", 1);
        println!(
            "floor: the lean hand-written step runs {:.3e} particle-steps/s on one thread; caking washino {} of it",
            f.particle_steps_per_s,
            engine.map_or("not measured".into(), |m| format!("{:.2}", m.particle_steps_per_s / f.particle_steps_per_s))
        );
    }
    if let Some(two) = runs.iter().find(|m| m.code == TWO_COPIES) {
        let threads = find(runs, "caking", &two.law, 2).and_then(|m| speedup(runs, m));
        println!(
            "host: two one-thread copies of {} at once gave {} times one run's rate ({}); caking's two threads {} (the \
             host's two cores bound a two-thread speed-up; both measured minutes apart, the host's state may move)",
            two.law,
            opt(speedup(runs, two), 2),
            two.detail,
            opt(threads, 2)
        );
    }
    for law in ["washino", "toroidal", "young-laplace", "tabulated"] {
        let r1 = find(runs, "caking", law, 1).and_then(|m| ratio(runs, m));
        let s2 = find(runs, "caking", law, 2).and_then(|m| speedup(runs, m));
        println!(
            "targets ({law}): caking/LIGGGHTS on 1 thread {} (target >= {TARGET_RATIO}: {}), 1 -> 2 thread speed-up {} \
             (target >= {TARGET_SPEEDUP}: {})",
            opt(r1, 2),
            r1.map_or("not measured", |r| if r >= TARGET_RATIO { "met" } else { "NOT met" }),
            opt(s2, 2),
            s2.map_or("not measured", |s| if s >= TARGET_SPEEDUP { "met" } else { "NOT met" }),
        );
    }
}

fn command_output(cmd: &str, args: &[&str]) -> String {
    Command::new(cmd)
        .args(args)
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default()
}

/// Writes `peers.json`.
pub fn write_json(
    path: &Path,
    scene: &BenchScene,
    files: &PackingFiles,
    runs: &[Measurement],
    notes: &[String],
    args: &[String],
) -> Result<()> {
    let rows: Vec<_> = runs
        .iter()
        .map(|m| {
            let mut v = serde_json::to_value(m).expect("a Measurement serialises");
            v["ratio_to_liggghts_same_threads"] = json!(ratio(runs, m));
            v["speedup_vs_1_thread"] = json!(speedup(runs, m));
            v["cpu_ratio_to_liggghts_1_thread"] = json!(cpu_ratio(runs, m));
            v
        })
        .collect();
    let target = |law: &str| {
        let r1 = find(runs, "caking", law, 1).and_then(|m| ratio(runs, m));
        let s2 = find(runs, "caking", law, 2).and_then(|m| speedup(runs, m));
        let c1 = find(runs, "caking", law, 1).and_then(|m| cpu_ratio(runs, m));
        json!({
            "cpu_ratio_1_thread": c1,
            "ratio_1_thread": r1, "ratio_target": TARGET_RATIO, "ratio_met": r1.map(|r| r >= TARGET_RATIO),
            "speedup_2_threads": s2, "speedup_target": TARGET_SPEEDUP, "speedup_met": s2.map(|s| s >= TARGET_SPEEDUP),
        })
    };
    let doc = json!({
        "command": format!("cargo xtask bench {}", args.join(" ")).trim().to_string(),
        "date": command_output("date", &["-u", "+%Y-%m-%dT%H:%M:%SZ"]),
        "machine": {
            "nproc": nproc(),
            "cpu_model": cpu_model(),
            "uname": command_output("uname", &["-srm"]),
            "loadavg_at_end": loadavg(),
        },
        "scene": scene,
        "derived": {
            "mass_kg": scene.mass(),
            "normal_damping_N_s_per_m": scene.normal_damping(),
            "tangential_stiffness_N_per_m": scene.tangential_stiffness(),
            "tangential_damping_N_s_per_m": scene.tangential_damping(),
            "bridge_volume_m3": scene.bridge_volume(),
        },
        "packing": files,
        "runs": rows,
        "targets": {
            "washino": target("washino"),
            "toroidal": target("toroidal"),
            "young-laplace": target("young-laplace"),
            "tabulated": target("tabulated"),
        },
        "floor_particle_steps_per_s": runs.iter().find(|m| m.code == "floor").map(|m| m.particle_steps_per_s),
        "notes": notes,
    });
    let text = serde_json::to_string_pretty(&doc)?;
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}
