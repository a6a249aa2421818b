//! Tests of `caking tensile` through the built binary: exit code 2 naming the value on bad
//! input; a small REV pulled to a strength with its curve, plot and snapshots written; the
//! shortcut and `caking run` on the shipped scene give the same curve.

use std::path::PathBuf;
use std::process::{Command, Output};

mod common;
use common::header;

fn caking(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(args)
        .output()
        .expect("the caking binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caking-cli-tensile-{name}-{}", std::process::id()));
    // A folder left by an earlier test process with the same id would hold another run.
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn bad_input_exits_with_code_2_and_names_the_value() {
    let cases: &[(&[&str], &str)] = &[
        (&["--saturation", "0"], "--saturation 0"),
        (&["--saturation", "-0.1"], "--saturation -0.1"),
        (&["--saturation", "nan"], "--saturation NaN"),
        (&["--saturation", "0.01", "--velocity", "0"], "--velocity 0"),
        (
            &["--saturation", "0.01", "--displacement", "-1"],
            "--displacement -1",
        ),
        (&["--saturation", "0.01", "--particles", "3"], "--particles 3"),
        (&["--humidity", "80"], "--humidity 80"),
        (&["--humidity", "0"], "--humidity 0"),
        (&["--particles", "100"], "--saturation or --humidity"),
    ];
    for (args, needle) in cases {
        let mut all = vec!["tensile"];
        all.extend_from_slice(args);
        let out = caking(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn small_rev_gives_a_strength_and_a_curve() {
    let dir = temp_dir("run");
    let out = caking(&[
        "tensile",
        "--saturation",
        "0.0256",
        "--particles",
        "200",
        "--velocity",
        "0.2",
        "--displacement",
        "0.2",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let strength: f64 = stdout
        .split_whitespace()
        .nth(1)
        .and_then(|w| w.parse().ok())
        .unwrap_or_else(|| panic!("no strength in {stdout}"));
    // Physics.md section 8: Rumpf gives 26-57 kPa for the seed's REV; a 200-particle REV
    // with its own k and F lands within a factor 10 of that, and is positive.
    assert!(strength > 2e3 && strength < 6e5, "{strength}");
    // The state before the pull, at the peak and at the end, particles and bridge network.
    // (binary VTK; `.ci/vtk` reads every value back with VTK itself).
    let pvd = std::fs::read_to_string(dir.join("particles.pvd")).unwrap();
    for name in ["start", "peak", "end"] {
        let vtu = header(&dir.join(format!("{name}.vtu")));
        assert!(vtu.contains("<VTKFile type=\"UnstructuredGrid\"") && vtu.contains("Name=\"coordination\""));
        let bridges = header(&dir.join(format!("{name}_bridges.vtu")));
        assert!(bridges.contains("Name=\"force\"") && bridges.contains("Name=\"gap\""));
        assert!(pvd.contains(&format!("file=\"{name}.vtu\"")), "{pvd}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("tensile.json")).unwrap()).unwrap();
    // The summary's strength is the printed one (6 digits printed).
    let s = summary["strength_pa"].as_f64().unwrap();
    assert!((s / strength - 1.0).abs() < 1e-5, "{summary}");
    assert_eq!(summary["particles"], 200);
    let svg = std::fs::read_to_string(dir.join("tensile.svg")).unwrap();
    assert!(
        svg.starts_with("<svg") && svg.contains("polyline") && svg.contains("peak "),
        "{svg}"
    );
    let scene = std::fs::read_to_string(dir.join("scene.toml")).unwrap();
    assert!(scene.contains("saturation = 0.0256"));
    // Without --law, the exact bridge.
    assert!(scene.contains("law = \"young-laplace\""), "{scene}");
    let csv = std::fs::read_to_string(dir.join("tensile.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("displacement_ratio,cross_section_pa,"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert!(rows.len() > 5);
    // The first row is at zero displacement; the displacement grows to the requested 0.2 R.
    assert_eq!(rows[0][0], 0.0);
    assert!(rows.last().unwrap()[0] >= 0.2);
    // The printed strength is the largest cross-section stress of the curve (6 digits printed).
    let peak = rows.iter().map(|r| r[1]).fold(f64::MIN, f64::max);
    assert!((peak / strength - 1.0).abs() < 1e-5, "{peak} vs {strength}");
}

/// The shipped scene with a tiny REV: 60 particles, a short rest and a short pull.
fn tiny_scene_text() -> String {
    common::tiny_scene_text("0.1")
}

#[test]
fn shortcut_and_shipped_scene_give_the_same_curve() {
    let dir = temp_dir("same");
    let scene = dir.join("tiny.toml");
    std::fs::write(&scene, tiny_scene_text()).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(["run", "--quiet", "--out"])
        .arg(dir.join("run"))
        .arg(&scene)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let shortcut = caking(&[
        "tensile",
        "--law",
        "toroidal",
        "--saturation",
        "0.0128",
        "--particles",
        "60",
        "--seed",
        "3",
        "--velocity",
        "0.3",
        "--displacement",
        "0.1",
        "--quiet",
        "--out",
        dir.join("shortcut").to_str().unwrap(),
    ]);
    assert!(
        shortcut.status.success(),
        "{}",
        String::from_utf8_lossy(&shortcut.stderr)
    );
    let a = std::fs::read_to_string(dir.join("run/tensile.csv")).unwrap();
    let b = std::fs::read_to_string(dir.join("shortcut/tensile.csv")).unwrap();
    // Same settings, same code path from the scene on: the same bits.
    assert!(a.lines().count() > 3, "{a}");
    assert_eq!(a, b);
}

#[test]
fn humidity_gives_kelvin_bridges_and_a_curve() {
    let dir = temp_dir("humidity");
    let out = caking(&[
        "tensile",
        "--humidity",
        "0.999",
        "--particles",
        "60",
        "--velocity",
        "0.3",
        "--displacement",
        "0.05",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // physics.md section 5: a_w = 0.999 is a Kelvin suction of 1.37e5 Pa (u* = 4.36 for
    // R = 2.285 um); the phase report gives it and how many pairs hold a bridge.
    let line = stderr
        .lines()
        .find(|l| l.trim_start().starts_with("Kelvin suction"))
        .expect("humidity report");
    let suction: f64 = line.split_whitespace().nth(2).unwrap().parse().unwrap();
    let hand = -8.314462618 * 298.15 / 1.8069e-5 * 0.999f64.ln();
    // Printed with 5 significant figures.
    assert!((suction / hand - 1.0).abs() < 1e-4, "{line}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("(humidity 0.999,"));
    assert!(dir.join("tensile.csv").exists());
}

#[test]
fn unconverged_rest_with_require_converged_fails_and_names_the_phase() {
    let dir = temp_dir("unconverged");
    let text = tiny_scene_text().replace("max_time = 1e-4 ", "max_time = 1e-7\nrequire_converged = true ");
    assert!(text.contains("require_converged"));
    let scene = dir.join("strict.toml");
    std::fs::write(&scene, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(["run", "--quiet", "--out"])
        .arg(dir.join("out"))
        .arg(&scene)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    // A failure of the work, not of the input: exit 1.
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("phase 3 (equilibrate, require_converged = true)"),
        "{stderr}"
    );
    // The series written so far is complete.
    let csv = std::fs::read_to_string(dir.join("out/series.csv")).unwrap();
    assert!(csv.lines().count() >= 3, "{csv}");
}

#[test]
fn failure_snapshot_is_written_once_the_stress_falls_below_the_fraction() {
    let dir = temp_dir("failure");
    // A fraction just under 1: the first sample after the peak that is lower counts as
    // failure, so the tiny REV's short pull reaches it.
    let text = tiny_scene_text().replace("failure_fraction = 0.5", "failure_fraction = 0.999");
    assert!(text.contains("failure_fraction = 0.999"));
    let scene = dir.join("fail.toml");
    std::fs::write(&scene, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(["run", "--out"])
        .arg(dir.join("out"))
        .arg(&scene)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("failure (stress below 0.999 of the peak) at"),
        "{stderr}"
    );
    assert!(header(&dir.join("out/failure_bridges.vtu")).contains("Name=\"force\""));
    let pvd = std::fs::read_to_string(dir.join("out/bridges.pvd")).unwrap();
    assert!(pvd.contains("file=\"failure_bridges.vtu\""), "{pvd}");
}

#[test]
fn three_phase_scene_runs_and_writes_the_tensile_curve() {
    let dir = temp_dir("three");
    // distribute_liquid, equilibrate, tensile: the tensile phase fixes its own layers.
    let text = tiny_scene_text();
    let start = text
        .find("[[phase]]\nkind = \"fix_layers\"")
        .expect("fix_layers block");
    let end = start + text[start..].find("\n\n").expect("block end") + 2;
    let text = format!("{}{}", &text[..start], &text[end..]).replace(
        "kind = \"tensile\" ",
        "layer_thickness_radii = 2.0\nkind = \"tensile\" ",
    );
    let scene = dir.join("three.toml");
    std::fs::write(&scene, &text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(["run", "--out"])
        .arg(dir.join("out"))
        .arg(&scene)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}\n{text}");
    for (k, kind) in ["distribute_liquid", "equilibrate", "tensile"].iter().enumerate() {
        assert!(
            stderr.contains(&format!("phase {}/3: {kind}:", k + 1)),
            "{stderr}"
        );
    }
    let csv = std::fs::read_to_string(dir.join("out/tensile.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    // Samples from zero displacement to the requested 0.1 R, every value finite.
    assert_eq!(rows[0][0], 0.0);
    assert!(rows.last().unwrap()[0] >= 0.1);
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
}

/// `--budget` on a tiny REV: every part of the error budget is present and finite, and each
/// comes from the run folder it names: that run's own `tensile.json` holds the part's
/// strength (bits), its `scene.toml` differs from the base's in the part's setting, and the
/// relative parts and the standard error are recomputed here from those strengths.
#[test]
fn budget_parts_come_from_the_runs_they_name() {
    let dir = temp_dir("budget");
    let out = caking(&[
        "tensile",
        "--saturation",
        "0.0256",
        "--particles",
        "60",
        "--velocity",
        "0.4",
        "--displacement",
        "0.15",
        "--budget",
        "--packings",
        "2",
        // Two budget runs at once (each run is independent: the parts cannot depend on it).
        "--jobs",
        "2",
        // The seed's law, so that the budget has its law part (the exact law has none).
        "--law",
        "toroidal",
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("error budget: "), "{stdout}");
    let read_json = |p: std::path::PathBuf| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
            .unwrap()
    };
    let read_toml = |p: std::path::PathBuf| -> toml::Value {
        toml::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let budget = read_json(dir.join("budget.json"));
    let summary = read_json(dir.join("tensile.json"));
    assert_eq!(summary["budget"], budget, "tensile.json carries the budget");
    let base = summary["strength_pa"].as_f64().unwrap();
    assert_eq!(budget["strength_pa"].as_f64().unwrap(), base);
    let base_scene = read_toml(dir.join("scene.toml"));
    let strength_of = |run: &str| {
        read_json(dir.join("budget").join(run).join("tensile.json"))["strength_pa"]
            .as_f64()
            .unwrap()
    };
    // (part, its run, the setting it changes as a TOML path, the factor on the base's value)
    let tensile_of = |v: &toml::Value| {
        v["phase"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["kind"].as_str() == Some("tensile"))
            .unwrap()
            .clone()
    };
    let parts: [(&str, &str, &dyn Fn(&toml::Value) -> f64, f64); 3] = [
        (
            "time_step",
            "half-time-step",
            &|v| v["simulation"]["dt"].as_float().unwrap(),
            0.5,
        ),
        (
            "speed",
            "half-speed",
            &|v| tensile_of(v)["velocity"].as_float().unwrap(),
            0.5,
        ),
        (
            "size",
            "double-size",
            &|v| v["particles"]["packing"]["count"].as_integer().unwrap() as f64,
            2.0,
        ),
    ];
    for (part, run, setting, factor) in parts {
        let p = &budget[part];
        assert_eq!(p["run"], run, "{budget}");
        let s = p["strength_pa"].as_f64().unwrap();
        assert!(s.is_finite() && s > 0.0, "{part}: {p}");
        assert_eq!(s, strength_of(run), "{part}: the run's own strength");
        assert_eq!(p["relative"].as_f64().unwrap(), s / base - 1.0);
        let scene = read_toml(dir.join("budget").join(run).join("scene.toml"));
        assert_eq!(setting(&scene), factor * setting(&base_scene), "{part}");
    }
    let law = &budget["law"];
    assert_eq!(law["strength_pa"].as_f64().unwrap(), strength_of("exact-law"));
    let law_scene = read_toml(dir.join("budget/exact-law/scene.toml"));
    assert_eq!(law_scene["capillary"]["law"].as_str(), Some("young-laplace"));
    let packings = &budget["packings"];
    let other = strength_of("packing-seed-2");
    assert_eq!(packings["strengths_pa"], serde_json::json!([base, other]));
    // Two packings: the standard error of the mean is |a - b| / 2.
    let se = packings["standard_error_pa"].as_f64().unwrap();
    assert!(
        (se - 0.5 * (base - other).abs()).abs() <= 1e-12 * base,
        "{packings}"
    );
    let seed = |v: &toml::Value| v["particles"]["packing"]["seed"].as_integer().unwrap();
    assert_eq!(
        seed(&read_toml(dir.join("budget/packing-seed-2/scene.toml"))),
        seed(&base_scene) + 1
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn packings_need_the_budget_and_a_sane_count() {
    for (args, needle) in [
        (&["--packings", "3"][..], "--budget"),
        (&["--budget", "--packings", "1"][..], "--packings"),
        (&["--budget", "--packings", "1e3"][..], "1e3"),
    ] {
        let mut all = vec!["tensile", "--saturation", "0.01"];
        all.extend_from_slice(args);
        let out = caking(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
