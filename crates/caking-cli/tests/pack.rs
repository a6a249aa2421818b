//! Tests of `caking pack` through the built binary: exit code 2 on bad input, a small
//! successful pack with its files, and byte-identical output for the same seed.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn caking(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(args)
        .output()
        .expect("the caking binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caking-cli-pack-{name}-{}", std::process::id()));
    // A folder left by an earlier test process with the same id would hold another run.
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

#[test]
fn impossible_requests_exit_with_code_2_and_name_the_value() {
    let dir = temp_dir("bad");
    let out = s(&dir.join("never.csv"));
    let base = ["pack", "--out", out.as_str()];
    let cases: &[(&[&str], &str)] = &[
        (
            &["--n", "100", "--porosity", "0.8", "--radius", "2e-6"],
            "--porosity 0.8",
        ),
        (
            &["--n", "100", "--porosity", "0.2", "--radius", "2e-6"],
            "--porosity 0.2",
        ),
        (
            &["--n", "100", "--porosity", "nan", "--radius", "2e-6"],
            "--porosity NaN",
        ),
        (&["--n", "0", "--porosity", "0.5", "--radius", "2e-6"], "--n"),
        (&["--n", "-5", "--porosity", "0.5", "--radius", "2e-6"], "-5"),
        (
            &["--n", "100", "--porosity", "0.5", "--radius", "-2e-6"],
            "radius = -2e-6",
        ),
        (
            &["--n", "100", "--porosity", "0.5", "--radius", "inf"],
            "radius = inf",
        ),
        (
            &["--n", "100", "--porosity", "0.5", "--radius", "0"],
            "radius = 0e0",
        ),
        (
            &["--n", "100", "--porosity", "0.5", "--psd", "gamma:1,2"],
            "gamma:1,2",
        ),
        (
            &["--n", "100", "--porosity", "0.5", "--psd", "uniform:3e-6,1e-6"],
            "3e-6",
        ),
        (
            &[
                "--n",
                "100",
                "--porosity",
                "0.5",
                "--radius",
                "2e-6",
                "--walls",
                "w",
            ],
            "\"w\"",
        ),
        (
            &[
                "--n",
                "100",
                "--porosity",
                "0.5",
                "--radius",
                "2e-6",
                "--gap-cutoff",
                "-1",
            ],
            "-1",
        ),
        (
            &[
                "--n",
                "100",
                "--porosity",
                "0.5",
                "--radius",
                "2e-6",
                "--density",
                "-3",
            ],
            "-3",
        ),
        (&["--n", "100", "--porosity", "0.5"], "--radius"),
        (
            &["--n", "2", "--porosity", "0.5", "--radius", "2e-6"],
            "too few particles",
        ),
    ];
    for (extra, needle) in cases {
        let mut args: Vec<&str> = base.to_vec();
        args.extend_from_slice(extra);
        let o = caking(&args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{extra:?}: message should name {needle:?}: {stderr}"
        );
    }
    assert!(!dir.join("never.csv").exists(), "nothing is written on bad input");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Porosity recomputed from the file's own `# box_min`, `# box_max` and radius column.
fn porosity_of_file(text: &str) -> f64 {
    let triple = |key: &str| -> [f64; 3] {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("# {key} = ")))
            .unwrap();
        let v: Vec<f64> = line
            .split('=')
            .nth(1)
            .unwrap()
            .split_whitespace()
            .map(|x| x.parse().unwrap())
            .collect();
        [v[0], v[1], v[2]]
    };
    let (lo, hi) = (triple("box_min"), triple("box_max"));
    let volume = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    let solid: f64 = text
        .lines()
        .skip_while(|l| *l != "x,y,z,radius")
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap().parse::<f64>().unwrap())
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r * r * r)
        .sum();
    1.0 - solid / volume
}

#[test]
fn small_pack_writes_its_files_and_prints_json_statistics() {
    let dir = temp_dir("ok");
    let (csv, data, txt) = (dir.join("rev.csv"), dir.join("rev.data"), dir.join("rev.txt"));
    let args = [
        "pack",
        "--n",
        "400",
        "--porosity",
        "0.5",
        "--radius",
        "2.285e-6",
        "--seed",
        "3",
        "--walls",
        "z",
        "--out",
        &s(&csv),
        "--liggghts",
        &s(&data),
        "--yade",
        &s(&txt),
        "--format",
        "json",
        "--gap-cutoff",
        "0.1,0.3",
    ];
    let o = caking(&args);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(v["count"], 400);
    assert_eq!(v["periodic"], serde_json::json!([true, true, false]));
    assert!(v["max_overlap"].as_f64().unwrap() < 1e-3);
    assert_eq!(v["shells"].as_array().unwrap().len(), 2);
    let z03 = v["shells"][1]["coordination"].as_f64().unwrap();
    let z01 = v["shells"][0]["coordination"].as_f64().unwrap();
    assert!(
        z01 <= z03 && z03 > 0.0,
        "coordination grows with the cut-off: {z01} {z03}"
    );
    assert!(v["seconds"]["total"].as_f64().unwrap() > 0.0);

    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("# box_min = "));
    assert!(text.contains("# periodic = true true false\n# seed = 3\n"));
    // The promised accuracy: the porosity recomputed from the file's own box and radii is within 0.002.
    assert!((porosity_of_file(&text) - 0.5).abs() <= 0.002);
    assert_eq!(text.lines().filter(|l| !l.starts_with('#')).count(), 401);

    let data_text = std::fs::read_to_string(&data).unwrap();
    assert!(data_text.contains("\n400 atoms\n1 atom types\n"));
    let yade_text = std::fs::read_to_string(&txt).unwrap();
    assert!(yade_text.starts_with("#format x_y_z_r\n"));
    assert_eq!(yade_text.lines().filter(|l| !l.starts_with('#')).count(), 400);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn same_seed_writes_the_same_bytes_and_the_table_names_the_statistics() {
    let dir = temp_dir("seed");
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    for path in [&a, &b] {
        let o = caking(&[
            "pack",
            "--n",
            "300",
            "--porosity",
            "0.55",
            "--radius",
            "1e-6",
            "--seed",
            "9",
            "--out",
            &s(path),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let table = String::from_utf8_lossy(&o.stdout);
        for word in [
            "porosity",
            "coordination",
            "anisotropy",
            "Q6",
            "gap histogram",
            "time:",
        ] {
            assert!(table.contains(word), "table lacks {word}: {table}");
        }
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn colliding_outputs_and_special_files_are_refused_before_any_work() {
    let dir = temp_dir("collide");
    let same = dir.join("same.csv");
    std::fs::write(&same, "keep").unwrap();
    let base = [
        "pack",
        "--n",
        "20",
        "--porosity",
        "0.5",
        "--radius",
        "2e-6",
        "--periodic",
        "none",
    ];
    let spelled = format!("{}/./same.csv", dir.display());
    let cases: [(Vec<&str>, &str); 3] = [
        (
            vec![
                "--out",
                same.to_str().unwrap(),
                "--liggghts",
                same.to_str().unwrap(),
            ],
            "--liggghts",
        ),
        (
            vec!["--out", same.to_str().unwrap(), "--yade", spelled.as_str()],
            "--yade",
        ),
        (vec!["--out", "/dev/null"], "special file"),
    ];
    for (extra, needle) in cases {
        let mut args = base.to_vec();
        args.extend(&extra);
        let o = caking(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert_eq!(std::fs::read_to_string(&same).unwrap(), "keep", "{args:?}");
    }
    assert!(!std::fs::symlink_metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_file());
    let _ = std::fs::remove_dir_all(&dir);
}
