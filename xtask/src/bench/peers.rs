//! The peers' side of the benchmark: LIGGGHTS 3.8.0 and YADE 2023.02a on the same packing,
//! from the input templates in `reference-data/{liggghts,yade}/bench_rev/`.
//!
//! - LIGGGHTS (`units cgs`, peers.md): hooke/stiffness with absolute damping (the same K_n,
//!   C_n, K_t, C_t as caking), tangential history with Coulomb friction, and
//!   washino/capillary/viscous, whose bridges exist while s < V^(1/3) and the pair is within
//!   (maxSeparationDistanceRatio - 1)(Ri + Rj) = 0.3 R of contact; with the bond volume set
//!   to caking's (V^(1/3) = 0.347 R) every pair within 0.3 R is bridged, as caking's
//!   condensation rule does. 1 rank, and 2 ranks with
//!   `mpirun --allow-run-as-root -np 2`. Timer: the "Loop time of" line.
//! - YADE: ViscElCapMat with Willett_numeric (`Law2_ScGeom_ViscElCapPhys_Basic`). A bridge
//!   forms there only on touching contact, so the script first inflates every radius by
//!   1 + cutoff/2 = 1.15 for one step of 1e-15 s (every pair with s <= 0.3 R touches and
//!   gets its bridge), restores the radii and zeroes the velocities. Side effect: YADE
//!   records the bridge's effective radius at formation (`ViscElCapPhys::R`, not settable
//!   from Python), so its bridges use 1.15 R: the force values differ from caking's, the
//!   work per bridge does not. Threads: `yade -j1`, `-j2` (OpenMP). Timer: wall time around
//!   `O.run(steps, True)` after one warm-up step.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use anyhow::{bail, ensure, Context, Result};
use serde_json::json;

use super::caking::PackingFiles;
use super::{best_of, loadavg, BenchScene, Measurement};

/// Metres to centimetres.
const CM: f64 = 100.0;
/// N/m (and N s/m) to dyn/cm (dyn s/cm): 1 N = 1e5 dyn over 1 m = 100 cm.
const PER_M_TO_CGS: f64 = 1e3;
/// LIGGGHTS washino's bond volume is this fraction of the two particles' liquid (its
/// default `lbVolumeFraction`, src/cohesion_model_washino_capillary_viscous.h).
const WASHINO_BOND_FRACTION: f64 = 0.05;
/// The hint printed when a peer is missing.
pub const INSTALL_HINT: &str = "apt-get update && apt-get install -y liggghts yade";

fn on_path(program: &str) -> bool {
    Command::new("sh")
        .arg("-c")
        .arg(format!("command -v {program}"))
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Fails with the exact install command when LIGGGHTS or YADE is missing.
pub fn require_installed() -> Result<()> {
    let missing: Vec<&str> = ["liggghts", "yade"].into_iter().filter(|p| !on_path(p)).collect();
    if !missing.is_empty() {
        bail!(
            "--peers needs {} on PATH; install with:\n  {INSTALL_HINT}\n(Debian bookworm: liggghts 3.8.0, yade \
             2023.02a; mpirun comes with openmpi-bin, a dependency of liggghts)",
            missing.join(" and ")
        );
    }
    Ok(())
}

fn package_version(pkg: &str) -> String {
    Command::new("dpkg-query")
        .args(["-W", "-f", "${Version}", pkg])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into())
}

fn fill(template: &str, values: &[(&str, String)]) -> Result<String> {
    let mut s = template.to_string();
    for (k, v) in values {
        let key = format!("@{k}@");
        ensure!(s.contains(&key), "template has no placeholder {key}");
        s = s.replace(&key, v);
    }
    if let Some(p) = s.find('@') {
        let end = s.len().min(p + 20);
        bail!("template placeholder left unfilled near '{}'", &s[p..end]);
    }
    Ok(s)
}

/// Runs `argv` in `dir`, keeps stdout+stderr in `dir/<log>`, fails with the tail on error.
/// Returns the output, the wall time and the CPU time of the process tree [s] (bash's
/// `times`: user and system time of the waited-for children, all ranks and threads).
fn run_in(dir: &Path, argv: &[String], env: &[(&str, &str)], log: &str) -> Result<(String, f64, f64)> {
    let t = Instant::now();
    let mut cmd = Command::new("bash");
    cmd.arg("-c")
        .arg("\"$@\"; rc=$?; echo CHILD_TIMES >&2; times >&2; exit $rc")
        .arg("bench")
        .args(argv)
        .current_dir(dir);
    for (k, v) in env {
        cmd.env(k, v);
    }
    let o = cmd
        .output()
        .with_context(|| format!("cannot start {}", argv[0]))?;
    let secs = t.elapsed().as_secs_f64();
    let mut text = o.stdout.clone();
    text.extend_from_slice(&o.stderr);
    std::fs::write(dir.join(log), &text)?;
    let s = String::from_utf8_lossy(&text).into_owned();
    // LIGGGHTS can exit 0 after an ERROR line; YADE prints Python tracebacks.
    if !o.status.success() || s.contains("ERROR") || s.contains("Traceback") {
        let lines: Vec<&str> = s.lines().collect();
        let tail = lines[lines.len().saturating_sub(20)..].join("\n");
        bail!("`{}` failed in {}:\n{tail}", argv.join(" "), dir.display());
    }
    Ok((s.clone(), secs, child_cpu(&s)))
}

/// Seconds of a `times` field such as `1m2.345s`.
fn minutes_seconds(field: &str) -> Option<f64> {
    let (m, s) = field.strip_suffix('s')?.split_once('m')?;
    Some(m.parse::<f64>().ok()? * 60.0 + s.parse::<f64>().ok()?)
}

/// The children's user + system time from the two `times` lines after `CHILD_TIMES`
/// (the first line is the shell's own, the second its children's); 0 if absent.
fn child_cpu(text: &str) -> f64 {
    let Some(pos) = text.rfind("CHILD_TIMES") else {
        return 0.0;
    };
    let children = text[pos..].lines().nth(2).unwrap_or("");
    children.split_whitespace().filter_map(minutes_seconds).sum()
}

fn shell_line(argv: &[String]) -> String {
    argv.join(" ")
}

/// LIGGGHTS's "Loop time of T on P procs for N steps with M atoms": (T, P, N, M).
fn parse_loop_time(log: &str) -> Result<(f64, usize, u64, usize)> {
    let line = log
        .lines()
        .rev()
        .find(|l| l.starts_with("Loop time of"))
        .context("no 'Loop time of' line in the LIGGGHTS output")?;
    let w: Vec<&str> = line.split_whitespace().collect();
    // Loop time of T on P procs for N steps with M atoms
    ensure!(w.len() >= 12, "unexpected line: {line}");
    Ok((w[3].parse()?, w[5].parse()?, w[8].parse()?, w[11].parse()?))
}

/// The value after `key` on the last line of `log` that starts with `key` (e.g.
/// "Total # of neighbors = 123").
fn after_eq(log: &str, key: &str) -> Option<String> {
    log.lines()
        .rev()
        .find(|l| l.trim_start().starts_with(key))
        .and_then(|l| l.split('=').nth(1))
        .map(|v| v.trim().to_string())
}

/// The LIGGGHTS input for the scene.
fn liggghts_input(root: &Path, scene: &BenchScene, data: &str) -> Result<String> {
    let tpl_path = root.join("reference-data/liggghts/bench_rev/template.in");
    let tpl =
        std::fs::read_to_string(&tpl_path).with_context(|| format!("cannot read {}", tpl_path.display()))?;
    // washino bond volume = 0.05 (V_liq,i + V_liq,j) = 0.1 x fraction x V_p.
    let liquid = scene.bridge_volume_fraction / (2.0 * WASHINO_BOND_FRACTION);
    let maxsep = 1.0 + 0.5 * scene.cutoff_ratio;
    fill(
        &tpl,
        &[
            ("DATA", data.to_string()),
            ("SKIN", format!("{:e}", scene.skin() * CM)),
            ("KN", format!("{:e}", scene.stiffness * PER_M_TO_CGS)),
            ("KT", format!("{:e}", scene.tangential_stiffness() * PER_M_TO_CGS)),
            ("GAMMAN", format!("{:e}", scene.normal_damping() * PER_M_TO_CGS)),
            (
                "GAMMAT",
                format!("{:e}", scene.tangential_damping() * PER_M_TO_CGS),
            ),
            ("MU", format!("{:?}", scene.friction)),
            ("GAMMA", format!("{:e}", scene.surface_tension * PER_M_TO_CGS)),
            ("LIQUID", format!("{liquid:e}")),
            ("MAXSEP", format!("{maxsep:?}")),
            ("DT", format!("{:e}", scene.dt)),
            ("STEPS", scene.steps.to_string()),
        ],
    )
}

/// One LIGGGHTS run on `ranks` MPI ranks.
fn liggghts(
    root: &Path,
    scene: &BenchScene,
    out: &Path,
    files: &PackingFiles,
    ranks: usize,
) -> Result<Measurement> {
    let dir = out.join("liggghts");
    std::fs::create_dir_all(&dir)?;
    let data = std::fs::canonicalize(&files.liggghts)?.display().to_string();
    std::fs::write(dir.join("input.in"), liggghts_input(root, scene, &data)?)?;
    let log = format!("log_{ranks}.txt");
    let mut argv: Vec<String> = Vec::new();
    if ranks > 1 {
        argv.extend(["mpirun", "--allow-run-as-root", "-np"].map(String::from));
        argv.push(ranks.to_string());
    }
    argv.extend(
        [
            "stdbuf", "-o0", "-e0", "liggghts", "-in", "input.in", "-log", &log, "-echo", "none",
        ]
        .map(String::from),
    );
    let load_before = loadavg();
    // Shared-memory single copy fails in some containers; the plain copy path is the same speed
    // for this size of message.
    let (text, total, cpu_seconds) = run_in(
        &dir,
        &argv,
        &[("OMPI_MCA_btl_vader_single_copy_mechanism", "none")],
        &format!("stdout_{ranks}.txt"),
    )?;
    let load_after = loadavg();
    let (secs, procs, steps, atoms) = parse_loop_time(&text)?;
    ensure!(procs == ranks, "LIGGGHTS ran on {procs} procs, expected {ranks}");
    ensure!(
        steps == scene.steps,
        "LIGGGHTS ran {steps} steps, expected {}",
        scene.steps
    );
    let neighbours = after_eq(&text, "Total # of neighbors").unwrap_or_else(|| "?".into());
    let builds = after_eq(&text, "Neighbor list builds").unwrap_or_else(|| "?".into());
    let whitelist = if text.contains("not located in any whitelist") {
        "; LIGGGHTS warns that this model combination is not in its compiled whitelist and runs the generic \
         version ('increasing runtime by up to 20%')"
    } else {
        ""
    };
    Ok(Measurement {
        code: "LIGGGHTS".into(),
        law: "washino".into(),
        threads: ranks,
        steps,
        particles: atoms,
        seconds: secs,
        total_seconds: total,
        cpu_seconds,
        bridges_start: None,
        bridges_end: None,
        detail: format!(
            "LIGGGHTS {}; neighbour pairs {neighbours}, neighbour list builds {builds}; input {}{whitelist}",
            package_version("liggghts"),
            dir.join("input.in").display()
        ),
        command: format!("(cd {} && {})", dir.display(), shell_line(&argv)),
        load_before,
        load_after,
        ..Measurement::default()
    }
    .finish())
}

/// One YADE run on `threads` OpenMP threads.
fn yade(
    root: &Path,
    scene: &BenchScene,
    out: &Path,
    files: &PackingFiles,
    threads: usize,
) -> Result<Measurement> {
    let dir = out.join("yade");
    std::fs::create_dir_all(&dir)?;
    let tpl_path = root.join("reference-data/yade/bench_rev/template.py");
    let tpl =
        std::fs::read_to_string(&tpl_path).with_context(|| format!("cannot read {}", tpl_path.display()))?;
    let params = json!({
        "file": std::fs::canonicalize(&files.yade)?.display().to_string(),
        "box_min": files.box_min,
        "box_max": files.box_max,
        "density": scene.density,
        "kn": scene.stiffness,
        "cn": scene.normal_damping(),
        "ks": scene.tangential_stiffness(),
        "cs": scene.tangential_damping(),
        "friction": scene.friction,
        "surface_tension": scene.surface_tension,
        "bridge_volume": scene.bridge_volume(),
        "inflate": 1.0 + 0.5 * scene.cutoff_ratio,
        "skin": scene.skin(),
        "dt": scene.dt,
        "steps": scene.steps,
    });
    std::fs::write(
        dir.join("input.py"),
        fill(&tpl, &[("PARAMS", params.to_string())])?,
    )?;
    let argv: Vec<String> = ["yade", "-n", &format!("-j{threads}"), "-x", "input.py"]
        .map(String::from)
        .to_vec();
    let load_before = loadavg();
    let (text, total, cpu_seconds) = run_in(&dir, &argv, &[], &format!("stdout_{threads}.txt"))?;
    let load_after = loadavg();
    let line = text
        .lines()
        .rev()
        .find_map(|l| l.strip_prefix("BENCH_RESULT "))
        .context("no BENCH_RESULT line in the YADE output")?;
    let r: serde_json::Value = serde_json::from_str(line).context("bad BENCH_RESULT line")?;
    let num = |k: &str| r[k].as_f64().with_context(|| format!("BENCH_RESULT has no {k}"));
    let count = |k: &str| r[k].as_u64().map(|v| v as usize);
    Ok(Measurement {
        code: "YADE".into(),
        law: "Willett_numeric".into(),
        threads,
        steps: num("steps")? as u64,
        particles: num("bodies")? as usize,
        seconds: num("seconds")?,
        total_seconds: total,
        cpu_seconds,
        bridges_start: count("bridges_start"),
        bridges_end: count("bridges_end"),
        detail: format!(
            "YADE {}; real interactions {} -> {}; bridges formed by a 1-step radius inflation x{}",
            package_version("yade"),
            r["interactions_start"],
            r["interactions_end"],
            params["inflate"]
        ),
        command: format!("(cd {} && {})", dir.display(), shell_line(&argv)),
        load_before,
        load_after,
        ..Measurement::default()
    }
    .finish())
}

/// Runs LIGGGHTS (each rank count of `threads`) and YADE (each thread count); returns the
/// runs and notes on what was skipped and why.
pub fn run_all(
    root: &Path,
    scene: &BenchScene,
    out: &Path,
    files: &PackingFiles,
    threads: &[usize],
    repeat: usize,
) -> Result<(Vec<Measurement>, Vec<String>)> {
    let mut runs = Vec::new();
    let mut notes = vec![
        "LIGGGHTS: hooke/stiffness (absolute damping, same K_n, C_n, K_t, C_t), tangential history, \
         washino/capillary/viscous with maxSeparationDistanceRatio 1.15 and caking's bond volume: every pair \
         within 0.3 R bridged (stateless law); timer: 'Loop time of'"
            .to_string(),
        "YADE: ViscElCapMat Willett_numeric; bridges form only on contact there, so every pair within 0.3 R is \
         made to touch by a one-step radius inflation x1.15 (dt 1e-15 s, then radii restored, velocities \
         zeroed); YADE keeps the inflated effective radius in each bridge (not settable from Python): same \
         work per bridge, forces about 15 % off; timer: wall time around O.run(steps, True)"
            .to_string(),
    ];
    let mpirun = on_path("mpirun");
    for &t in threads {
        if t > 1 && !mpirun {
            notes.push(format!(
                "LIGGGHTS {t} ranks skipped: no mpirun (apt-get install -y openmpi-bin)"
            ));
            continue;
        }
        println!("[LIGGGHTS] {t} rank(s), {} steps ...", scene.steps);
        let m = best_of(repeat, || liggghts(root, scene, out, files, t))?;
        println!(
            "    {:.3} s (process {:.1} s), {:.3e} particle-steps/s ({}), load {}",
            m.seconds, m.total_seconds, m.particle_steps_per_s, m.detail, m.load_after
        );
        runs.push(m);
    }
    for &t in threads {
        println!("[YADE] -j{t}, {} steps ...", scene.steps);
        let m = best_of(repeat, || yade(root, scene, out, files, t))?;
        println!(
            "    {:.3} s (process {:.1} s), {:.3e} particle-steps/s, bridges {:?} -> {:?} ({}), load {}",
            m.seconds,
            m.total_seconds,
            m.particle_steps_per_s,
            m.bridges_start,
            m.bridges_end,
            m.detail,
            m.load_after
        );
        runs.push(m);
    }
    Ok((runs, notes))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loop_time_line_is_parsed() {
        let log = "x\nLoop time of 4.5 on 2 procs for 1000 steps with 10000 atoms\n\nPair  | 3.9\n";
        assert_eq!(parse_loop_time(log).unwrap(), (4.5, 2, 1000, 10000));
    }

    #[test]
    fn child_times_are_summed() {
        let out = "x\nCHILD_TIMES\n0m0.001s 0m0.002s\n1m2.500s 0m0.500s\n";
        assert!((child_cpu(out) - 63.0).abs() < 1e-12);
    }

    #[test]
    fn fill_rejects_leftover_placeholders() {
        assert!(fill("a @X@ @Y@", &[("X", "1".into())]).is_err());
        assert_eq!(fill("a @X@", &[("X", "1".into())]).unwrap(), "a 1");
    }
}
