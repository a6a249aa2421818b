//! Runs that survive being killed, through the built binary: a tensile test killed with
//! SIGKILL mid-pull, resumed, stopped by SIGINT, resumed again, writes the same
//! `tensile.csv` and `series.csv` bytes as the uninterrupted run; the manifest tells a
//! killed or interrupted run from a complete one; a run is refused over another run's files
//! unless `--force`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

mod common;

fn caking() -> Command {
    Command::new(env!("CARGO_BIN_EXE_caking"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caking-cli-restart-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The shipped tensile scene on a tiny REV (60 particles) with a pull long enough to be
/// stopped in, and a checkpoint every 200 steps.
fn scene(dir: &Path) -> PathBuf {
    let text = common::tiny_scene_text("0.6");
    let text = text + "\n[output]\ncheckpoint_every = 200\n";
    let path = dir.join("tiny.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn run(scene: &Path, out: &Path, extra: &[&str]) -> Output {
    caking()
        .args(["run", "--quiet", "--out"])
        .arg(out)
        .args(extra)
        .arg(scene)
        .output()
        .unwrap()
}

fn manifest_status(out: &Path) -> String {
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    m["status"].as_str().unwrap().to_string()
}

/// Starts a run (or a restart) and waits until its checkpoint holds a pull in progress at a
/// step past `after`; returns the child and that step.
fn start_until_mid_pull(scene: &Path, out: &Path, extra: &[&str], after: u64) -> (std::process::Child, u64) {
    let mut child = caking()
        .args(["run", "--quiet", "--out"])
        .arg(out)
        .args(extra)
        .arg(scene)
        .spawn()
        .unwrap();
    let t = Instant::now();
    loop {
        let text = std::fs::read_to_string(out.join("checkpoint.txt")).unwrap_or_default();
        let step = text
            .lines()
            .nth(1)
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|s| s.parse::<u64>().ok())
            .unwrap_or(0);
        if text.contains("[pull.pull]") && step > after {
            return (child, step);
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before a checkpoint mid-pull past step {after}"
        );
        assert!(t.elapsed() < Duration::from_secs(120), "no checkpoint mid-pull");
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// Sends SIGINT to a running `caking` and waits for it.
fn interrupt(child: std::process::Child) -> Output {
    let pid = child.id().to_string();
    assert!(Command::new("kill")
        .args(["-INT", &pid])
        .status()
        .unwrap()
        .success());
    child.wait_with_output().unwrap()
}

#[test]
fn killed_and_interrupted_tensile_test_resumes_with_the_same_bits() {
    let dir = temp_dir("tensile");
    let scene = scene(&dir);
    let full = dir.join("full");
    let o = run(&scene, &full, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(manifest_status(&full), "complete");

    let cut = dir.join("cut");
    // SIGKILL mid-pull: no chance to write anything more; the manifest still says running.
    let (mut child, killed_at) = start_until_mid_pull(&scene, &cut, &[], 0);
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(manifest_status(&cut), "running");
    assert!(!cut.join("tensile.csv").exists());
    // Resume, then SIGINT mid-pull again: a final checkpoint, its path said, exit 130.
    let ck = cut.join("checkpoint.txt");
    let ck_arg = ck.to_str().unwrap();
    let (child, _) = start_until_mid_pull(&scene, &cut, &["--restart", ck_arg], killed_at);
    let o = interrupt(child);
    assert_eq!(o.status.code(), Some(130));
    assert_eq!(manifest_status(&cut), "interrupted");
    // Resume to the end.
    let o = run(&scene, &cut, &["--restart", ck_arg]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(manifest_status(&cut), "complete");
    for name in ["tensile.csv", "series.csv"] {
        let a = std::fs::read(full.join(name)).unwrap();
        let b = std::fs::read(cut.join(name)).unwrap();
        assert!(a.len() > 500, "{name}");
        assert!(a == b, "{name} differs after the restarts");
    }
    // Passed: the folder goes (a failing test leaves it to look at).
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigint_reports_the_checkpoint() {
    let dir = temp_dir("sigint");
    let scene = scene(&dir);
    let out = dir.join("out");
    let mut child = caking()
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&scene)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the run to be under way (its first checkpoint), then interrupt it.
    let t = Instant::now();
    while !out.join("checkpoint.txt").exists() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "ended before its first checkpoint"
        );
        assert!(t.elapsed() < Duration::from_secs(120));
        std::thread::sleep(Duration::from_millis(2));
    }
    let o = interrupt(child);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("checkpoint written to"), "{stderr}");
    assert!(stderr.contains("--restart"), "{stderr}");
    let ck = std::fs::read_to_string(out.join("checkpoint.txt")).unwrap();
    assert!(ck.starts_with("caking-checkpoint 1\n") && ck.contains("\ncaking-phases 1\n"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_over_another_runs_files_is_refused_unless_forced() {
    let dir = temp_dir("refuse");
    let scene = scene(&dir);
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("displacement_radii = 0.6", "displacement_radii = 0.02");
    std::fs::write(&scene, text).unwrap();
    let out = dir.join("out");
    assert!(run(&scene, &out, &[]).status.success());
    let before = std::fs::read(out.join("tensile.csv")).unwrap();
    let o = run(&scene, &out, &[]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("--force") && stderr.contains("manifest.json"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(out.join("tensile.csv")).unwrap(), before);
    // The shortcut refuses it too, before writing its scene.toml.
    let o = caking()
        .args([
            "tensile",
            "--saturation",
            "0.01",
            "--particles",
            "60",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.join("scene.toml").exists());
    let o = run(&scene, &out, &["--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(manifest_status(&out), "complete");
    let _ = std::fs::remove_dir_all(&dir);
}
