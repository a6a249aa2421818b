//! `caking campaign` through the built binary on tiny REVs (60 particles, a short pull):
//! check lists the runs and refuses a bad one by its campaign key; a run writes one folder
//! per scene hash and the tables; a campaign killed halfway and run again does only the
//! missing runs and gives the same table bytes; failed runs are reported, not rerun, unless
//! asked; collect marks incomplete runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

#[allow(dead_code)]
mod common;
use common::TINY_CAMPAIGN as TINY;

fn caking() -> Command {
    Command::new(env!("CARGO_BIN_EXE_caking"))
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caking-cli-campaign-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_campaign(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("tiny.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn campaign(args: &[&str], file: &Path, out: &Path) -> Output {
    caking()
        .arg("campaign")
        .args(args)
        .arg(file)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

fn statuses(out: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(out.join("runs"))
        .map(|r| {
            r.filter_map(|e| e.ok())
                .filter_map(|e| std::fs::read_to_string(e.path().join("manifest.json")).ok())
                .map(|m| {
                    serde_json::from_str::<serde_json::Value>(&m).unwrap()["status"]
                        .as_str()
                        .unwrap()
                        .to_string()
                })
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

#[test]
fn check_lists_the_runs_and_refuses_a_bad_one_by_its_key() {
    let dir = temp_dir("check");
    let file = write_campaign(&dir, TINY);
    let o = caking().args(["campaign", "check"]).arg(&file).output().unwrap();
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains("4 run(s)")
            && t.contains("phase[distribute_liquid].saturation = 0.0128, particles.packing.seed = 4"),
        "{t}"
    );
    assert!(
        t.contains("rate: per law") && t.contains("cargo xtask bench"),
        "{t}"
    );
    // A run that `caking check` would refuse: the error names the run, its campaign key as
    // typed, and the scene key; exit 2; nothing written.
    let bad = write_campaign(
        &dir,
        &TINY.replace(
            "values = [3, 4]",
            "values = [3, 4]\n[[sweep]]\nkey = \"phase[tensile].velocity\"\nvalues = [0.3, -0.3]",
        ),
    );
    let out = dir.join("out");
    let o = campaign(&["run"], &bad, &out);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("run 2 (phase[distribute_liquid].saturation = 0.0064, particles.packing.seed = 3, phase[tensile].velocity = -0.3)"), "{}", text(&o));
    assert!(text(&o).contains("phase[4].velocity"), "{}", text(&o));
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Folders whose manifest says running and that hold a checkpoint.
fn resumable(out: &Path) -> usize {
    std::fs::read_dir(out.join("runs"))
        .map(|r| {
            r.map(|e| e.unwrap().path())
                .filter(|d| {
                    d.join("checkpoint.txt").is_file()
                        && std::fs::read_to_string(d.join("manifest.json"))
                            .is_ok_and(|t| t.contains("\"running\""))
                })
                .count()
        })
        .unwrap_or(0)
}

/// Waits until `want` runs are complete and the next has written a checkpoint, then kills the campaign and its runs (SIGKILL to
/// its process group: nothing gets to write a last manifest or checkpoint).
fn kill_after(out: &Path, file: &Path, want: usize) {
    use std::os::unix::process::CommandExt as _;
    let mut child = caking()
        .args(["campaign", "run", "--quiet", "--jobs", "1"])
        .arg(file)
        .arg("--out")
        .arg(out)
        .process_group(0)
        .spawn()
        .unwrap();
    let t = Instant::now();
    while statuses(out).iter().filter(|s| *s == "complete").count() < want || resumable(out) == 0 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the campaign ended before {want} runs were complete"
        );
        assert!(t.elapsed() < Duration::from_secs(300), "no run completed");
        std::thread::sleep(Duration::from_millis(5));
    }
    let pid = child.id().to_string();
    let k = Command::new("kill")
        .args(["-KILL", "--", &format!("-{pid}")])
        .status()
        .unwrap();
    assert!(k.success());
    let _ = child.wait();
}

#[test]
fn a_campaign_killed_halfway_reruns_only_the_missing_runs() {
    let dir = temp_dir("kill");
    let file = write_campaign(&dir, TINY);
    let whole = dir.join("whole");
    let o = campaign(&["run", "--quiet", "--jobs", "2"], &file, &whole);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(statuses(&whole), ["complete"; 4]);
    assert_eq!(std::fs::read_dir(whole.join("runs")).unwrap().count(), 4);

    let cut = dir.join("cut");
    kill_after(&cut, &file, 2);
    let before = statuses(&cut);
    let done = before.iter().filter(|s| *s == "complete").count();
    assert!(done >= 2 && done < 4, "{before:?}");
    let manifests = |out: &Path| -> Vec<(PathBuf, Vec<u8>, std::time::SystemTime)> {
        std::fs::read_dir(out.join("runs"))
            .unwrap()
            .map(|e| e.unwrap().path().join("manifest.json"))
            .filter(|m| std::fs::read_to_string(m).is_ok_and(|t| t.contains("\"complete\"")))
            .map(|m| {
                (
                    m.clone(),
                    std::fs::read(&m).unwrap(),
                    std::fs::metadata(&m).unwrap().modified().unwrap(),
                )
            })
            .collect()
    };
    let kept = manifests(&cut);
    // The run killed in progress resumes from its checkpoint where it had written one.
    let resumable = resumable(&cut);
    assert_eq!(resumable, 1);
    let o = campaign(&["run", "--jobs", "2"], &file, &cut);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains(&format!(
            "{done} complete (skipped), {} to run ({resumable} to resume)",
            4 - done
        )),
        "{t}"
    );
    eprintln!("killed after {done} complete runs, {resumable} resumed from a checkpoint");
    assert!(
        t.contains(&format!("ran {} of {} run(s)", 4 - done, 4 - done)),
        "{t}"
    );
    // The runs complete before the kill were not touched.
    for (m, bytes, time) in kept {
        assert_eq!(std::fs::read(&m).unwrap(), bytes, "{}", m.display());
        assert_eq!(
            std::fs::metadata(&m).unwrap().modified().unwrap(),
            time,
            "{}",
            m.display()
        );
    }
    assert_eq!(statuses(&cut), ["complete"; 4]);
    for f in ["results.csv", "points.csv"] {
        assert_eq!(
            std::fs::read(cut.join(f)).unwrap(),
            std::fs::read(whole.join(f)).unwrap(),
            "{f}"
        );
    }
    // Once more: nothing to run.
    let o = campaign(&["run", "--quiet"], &file, &cut);
    assert!(
        o.status.success() && text(&o).contains("ran 0 of 0"),
        "{}",
        text(&o)
    );
    // status reads the manifests.
    let o = campaign(&["status"], &file, &cut);
    assert!(
        text(&o).contains("4 run(s)") && text(&o).contains(": 4 complete"),
        "{}",
        text(&o)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_table_has_a_row_per_run_and_the_points_pool_the_packings() {
    let dir = temp_dir("table");
    let file = write_campaign(&dir, TINY);
    let out = dir.join("out");
    let o = campaign(&["run", "--quiet"], &file, &out);
    assert!(o.status.success(), "{}", text(&o));
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows: Vec<Vec<&str>> = results.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        rows[0][..6],
        [
            "run",
            "id",
            "status",
            "phase[distribute_liquid].saturation",
            "particles.packing.seed",
            "strength_pa"
        ]
    );
    assert_eq!(rows.len(), 5);
    // Each row's strength is its run folder's tensile.json's, to the bit.
    let mut strengths = Vec::new();
    for r in &rows[1..] {
        assert_eq!(r[2], "complete");
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("runs").join(r[1]).join("tensile.json")).unwrap(),
        )
        .unwrap();
        let v: f64 = r[5].parse().unwrap();
        assert_eq!(v, s["strength_pa"].as_f64().unwrap());
        assert!(v > 0.0);
        strengths.push(v);
    }
    // The points: per saturation, the two packings' mean and standard error, as computed
    // here from the rows.
    let points = std::fs::read_to_string(out.join("points.csv")).unwrap();
    let p: Vec<Vec<&str>> = points.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(
        p[0][..6],
        [
            "phase[distribute_liquid].saturation",
            "runs",
            "complete",
            "strength_pa_mean",
            "strength_pa_std",
            "strength_pa_stderr"
        ]
    );
    for (k, pair) in strengths.chunks(2).enumerate() {
        let mean = (pair[0] + pair[1]) / 2.0;
        let std = ((pair[0] - mean).powi(2) + (pair[1] - mean).powi(2)).sqrt();
        assert_eq!(p[k + 1][3].parse::<f64>().unwrap(), mean);
        assert!((p[k + 1][4].parse::<f64>().unwrap() / std - 1.0).abs() < 1e-12);
        assert!((p[k + 1][5].parse::<f64>().unwrap() / (std / 2f64.sqrt()) - 1.0).abs() < 1e-12);
    }
    let svg = std::fs::read_to_string(out.join("strength.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("strength [kPa]"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn failed_runs_are_reported_and_rerun_only_when_asked() {
    let dir = temp_dir("failed");
    // The second saturation's rest is cut short and must converge: that run fails.
    let text_ = TINY.replace(
        "values = [3, 4]",
        "values = [3]\n[[sweep]]\nkey = \"phase[equilibrate].require_converged\"\nvalues = [false, true]",
    ) + "";
    let text_ = text_.replace(
        "\"output.checkpoint_every\" = 100",
        "\"output.checkpoint_every\" = 100\n\"phase[equilibrate].max_time\" = 1e-8",
    );
    let file = write_campaign(&dir, &text_);
    let out = dir.join("out");
    let o = campaign(&["run", "--quiet"], &file, &out);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("failed now: [2, 4]"), "{}", text(&o));
    let o = campaign(&["run", "--quiet"], &file, &out);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(
        text(&o).contains("give --retry-failed") && text(&o).contains("ran 0 of 0"),
        "{}",
        text(&o)
    );
    let o = campaign(&["run", "--quiet", "--retry-failed"], &file, &out);
    assert!(
        text(&o).contains("ran 0 of 2") && text(&o).contains("failed now: [2, 4]"),
        "{}",
        text(&o)
    );
    // collect writes the tables, marks the failed runs, and exits 1.
    let o = campaign(&["collect"], &file, &out);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let status: Vec<&str> = results
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap())
        .collect();
    assert_eq!(status, ["complete", "failed", "complete", "failed"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// While one process holds a campaign folder's lock, `caking campaign run` on that folder
/// exits 1 naming the folder and the holder, and runs nothing; a lock file left by a
/// killed holder on this host is taken over with a warning, and the campaign runs.
#[test]
fn a_second_campaign_run_on_one_folder_is_refused_and_a_stale_lock_taken_over() {
    use caking_scene::campaign::lock::{host_name, CampaignLock, LOCK};
    let dir = temp_dir("lock");
    let file = write_campaign(&dir, TINY);
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let shown = std::fs::canonicalize(&out).unwrap().display().to_string();
    let (held, warning) = CampaignLock::take(&out).unwrap();
    assert_eq!(warning, None);
    let o = campaign(&["run", "--quiet"], &file, &out);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let holder = format!("pid {} on host {}", std::process::id(), host_name());
    assert!(
        text(&o).contains(&shown) && text(&o).contains(&holder),
        "{}",
        text(&o)
    );
    assert!(!out.join("runs").exists(), "nothing ran while the lock was held");
    drop(held);
    // As a killed holder leaves it: its name in the file, no lock held.
    std::fs::write(out.join(LOCK), format!("pid 4000000\nhost {}\n", host_name())).unwrap();
    let o = campaign(&["run", "--quiet"], &file, &out);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    assert!(
        t.contains("warning:") && t.contains("stale lock of pid 4000000"),
        "{t}"
    );
    assert_eq!(statuses(&out), vec!["complete"; 4]);
    assert_eq!(
        std::fs::read_to_string(out.join(LOCK)).unwrap(),
        "",
        "released clean"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
