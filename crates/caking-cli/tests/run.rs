//! `caking check` and `caking run` on the shipped scenes and on broken scene files.

use std::path::{Path, PathBuf};
use std::process::Command;

fn caking() -> Command {
    Command::new(env!("CARGO_BIN_EXE_caking"))
}

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn shipped_scenes() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .expect("scenes/ exists")
        .map(|e| e.expect("readable").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn check_works_on_every_shipped_scene() {
    let scenes = shipped_scenes();
    // pair collision, bridged pair pull, dry REV, the seed's wet REV.
    assert!(scenes.len() >= 4, "{scenes:?}");
    for s in scenes {
        let out = caking().arg("check").arg(&s).output().expect("runs");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{}: {}",
            s.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(stdout.contains("schedule: neighbours(cell"), "{stdout}");
        assert!(stdout.contains("critical dt:"), "{stdout}");
        assert!(stdout.contains("bridges:"), "{stdout}");
    }
}

#[test]
fn wet_rev_check_shows_capillary_stage_and_bridges() {
    let out = caking()
        .arg("check")
        .arg(scenes_dir().join("seed-rev-wet.toml"))
        .output()
        .expect("runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("-> capillary<toroidal, condensation> ->"),
        "{stdout}"
    );
    assert!(stdout.contains("particles: 10000"), "{stdout}");
    let dry = caking()
        .arg("check")
        .arg(scenes_dir().join("dry-rev.toml"))
        .output()
        .expect("runs");
    assert!(!String::from_utf8_lossy(&dry.stdout).contains("capillary"));
}

fn temp_scene(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caking-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p
}

const PAIR: &str = "[simulation]\ndt = 2e-9\nsteps = 10\n\n[domain]\nmin = [-1e-5, -1e-5, -1e-5]\nmax = [1e-5, 1e-5, 1e-5]\n\n[particles]\ndensity = 1500.0\nspheres = [ { position = [-2.3e-6, 0.0, 0.0], radius = 2.285e-6 }, { position = [2.3e-6, 0.0, 0.0], radius = 2.285e-6 } ]\n\n[contact]\nmodel = \"linear\"\nstiffness = 100.0\n";

#[test]
fn misspelled_key_fails_with_its_line() {
    // `stifness` on line 15.
    let text = PAIR.replace("stiffness = 100.0", "stifness = 100.0");
    assert_eq!(text.lines().position(|l| l.starts_with("stifness")), Some(14));
    let p = temp_scene("typo.toml", &text);
    let out = caking().arg("check").arg(&p).output().expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("typo.toml:15:"), "{stderr}");
    assert!(stderr.contains("stifness"), "{stderr}");
}

#[test]
fn bad_value_fails_naming_key_and_line() {
    let text = PAIR.replace("stiffness = 100.0", "stiffness = -5.0");
    let p = temp_scene("negative.toml", &text);
    let out = caking().arg("check").arg(&p).output().expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("negative.toml:15: contact.stiffness"), "{stderr}");
}

#[test]
fn too_large_time_step_is_an_error_at_dt() {
    let text = PAIR.replace("dt = 2e-9", "dt = 5e-8");
    let p = temp_scene("bigdt.toml", &text);
    let out = caking().arg("check").arg(&p).output().expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("bigdt.toml:2: simulation.dt"), "{stderr}");
}

#[test]
fn run_writes_a_complete_series() {
    let dir = std::env::temp_dir().join(format!("caking-cli-run-{}", std::process::id()));
    let out = caking()
        .args(["run", "--quiet", "--out"])
        .arg(&dir)
        .arg(scenes_dir().join("pair-collision.toml"))
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("series.csv")).expect("series written");
    let rows: Vec<&str> = csv.lines().collect();
    // Header, step 0, then every 50 steps to 4000.
    assert_eq!(rows.len(), 2 + 4000 / 50);
    assert!(rows.last().is_some_and(|r| r.starts_with("4000,")));
    // Restitution 0.372 (damping ratio 0.3): kinetic energy ratio e^2 = 0.138.
    let ke = |r: &str| {
        r.split(',')
            .nth(3)
            .and_then(|x| x.parse::<f64>().ok())
            .expect("ke")
    };
    let ratio = ke(rows[rows.len() - 1]) / ke(rows[1]);
    let e = (-0.3 * std::f64::consts::PI / (1.0f64 - 0.09).sqrt()).exp();
    // 32 steps per contact: the engine's tests bound the error of e by 1e-2 absolute at
    // this resolution (5e-3 relative measured), so 3 % on e^2.
    assert!(
        (ratio - e * e).abs() < 0.03 * e * e,
        "KE ratio {ratio} vs {}",
        e * e
    );
}

#[test]
fn checkpoint_and_restart_reproduce_the_uninterrupted_run() {
    let base = std::env::temp_dir().join(format!("caking-cli-ckpt-{}", std::process::id()));
    let scene = PAIR.replace("steps = 10", "steps = 3000")
        + "\n[output]\ncsv_every = 1000\ncheckpoint_every = 1000\n";
    let scene = scene.replace(
        "radius = 2.285e-6 }, {",
        "radius = 2.285e-6, velocity = [0.01, 0.0, 0.0] }, {",
    );
    let p = temp_scene("ckpt.toml", &scene);
    let run = |out: &Path, restart: Option<&Path>| {
        let mut c = caking();
        c.args(["run", "--quiet", "--out"]).arg(out).arg(&p);
        if let Some(r) = restart {
            c.arg("--restart").arg(r);
        }
        let o = c.output().expect("runs");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read_to_string(out.join("series.csv")).expect("series")
    };
    let full = run(&base.join("full"), None);
    // Restart the same scene from the final checkpoint of a first run cut at 3000 steps:
    // use the checkpoint written at step 2000 by copying it aside first.
    let ck = base.join("full").join("checkpoint.txt");
    assert!(std::fs::read_to_string(&ck)
        .expect("checkpoint")
        .starts_with("caking-checkpoint 1\nstep 3000"));
    let short = scene.replace("steps = 3000", "steps = 2000");
    let p2 = temp_scene("ckpt-short.toml", &short);
    let o = caking()
        .args(["run", "--quiet", "--out"])
        .arg(base.join("short"))
        .arg(&p2)
        .output()
        .expect("runs");
    assert!(o.status.success());
    let resumed = run(
        &base.join("resumed"),
        Some(&base.join("short").join("checkpoint.txt")),
    );
    // The last row (step 3000) is the same text, i.e. the same bits.
    assert_eq!(full.lines().last(), resumed.lines().last());
    assert!(resumed.lines().last().is_some_and(|l| l.starts_with("3000,")));
    // Passed: the folder goes (a failing test leaves it to look at).
    let _ = std::fs::remove_dir_all(&base);
}

/// A short version of a shipped scene: few steps, or for a phased scene a tiny REV with a
/// short rest and pull.
fn shortened(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        let line = match key {
            "steps" => "steps = 20".to_string(),
            "count" if line.contains("count = [") => line.to_string(),
            "count" => "count = 60".to_string(),
            "max_time" => "max_time = 2e-6".to_string(),
            "displacement_radii" => "displacement_radii = 0.02".to_string(),
            "velocity" if line.contains("velocity = 0") => "velocity = 0.3".to_string(),
            "csv_every" | "vtk_every" => format!("{key} = 10"),
            _ => line.to_string(),
        };
        out.push_str(&line);
        out.push('\n');
    }
    out
}

#[test]
fn every_shipped_scene_runs_in_a_short_version() {
    for s in shipped_scenes() {
        let text = std::fs::read_to_string(&s).unwrap();
        let name = s.file_name().unwrap().to_string_lossy().into_owned();
        let p = temp_scene(&format!("short-{name}"), &shortened(&text));
        let dir = std::env::temp_dir().join(format!("caking-cli-short-{}-{name}", std::process::id()));
        let out = caking()
            .args(["run", "--quiet", "--out"])
            .arg(&dir)
            .arg(&p)
            .output()
            .expect("runs");
        assert!(
            out.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let csv = std::fs::read_to_string(dir.join("series.csv")).expect("series written");
        assert!(csv.lines().count() >= 3, "{name}: {csv}");
        assert!(!csv.contains("NaN") && !csv.contains("inf"), "{name}: {csv}");
        if text.contains("kind = \"tensile\"") {
            for f in ["tensile.csv", "tensile.svg", "peak.vtu", "end.vtu"] {
                assert!(dir.join(f).exists(), "{name}: {f}");
            }
        }
    }
}

#[test]
fn check_prints_the_resolved_phases_and_a_phase_typo_fails_with_its_line() {
    let scene = scenes_dir().join("rev-tensile.toml");
    let out = caking().arg("check").arg(&scene).output().expect("runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let phases: Vec<&str> = stdout.lines().skip_while(|l| *l != "phases:").skip(1).collect();
    assert_eq!(phases.len(), 4, "{stdout}");
    for (line, kind) in phases
        .iter()
        .zip(["distribute_liquid", "fix_layers", "equilibrate", "tensile"])
    {
        assert!(line.trim_start().contains(&format!(". {kind}:")), "{line}");
    }
    assert!(phases[0].contains("saturation 0.0064"), "{}", phases[0]);
    assert!(stdout.contains("particles: 1000"), "{stdout}");
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("displacement_radii", "displacment_radii");
    let line = text
        .lines()
        .position(|l| l.starts_with("displacment_radii"))
        .unwrap()
        + 1;
    let p = temp_scene("phase-typo.toml", &text);
    let out = caking().arg("check").arg(&p).output().expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(&format!("phase-typo.toml:{line}:")), "{stderr}");
    assert!(stderr.contains("displacment_radii"), "{stderr}");
}
