//! Tests of `caking tensile` through the built binary: exit code 2 naming the value on bad
//! input; a small REV pulled to a strength with its curve written.

use std::path::PathBuf;
use std::process::{Command, Output};

fn caking(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(args)
        .output()
        .expect("the caking binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caking-cli-tensile-{name}-{}", std::process::id()));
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
        "--vtk",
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
    for name in ["equilibrium.vtu", "end.vtu"] {
        let vtu = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(vtu.contains("<VTKFile type=\"UnstructuredGrid\"") && vtu.contains("bridge_force"));
    }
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
