//! `caking bridge` end to end: the issue's JSON check against physics.md's stated values,
//! sweeps as CSV, and exit code 2 naming the bad value.

use std::process::Command;

fn caking(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(args)
        .output()
        .expect("run caking")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = caking(args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

/// physics.md section 3: exact contact force at V* = 0.01 is F/(2 pi R gamma) = 0.8317, so
/// F* = 0.8317 pi = 2.6129; four stated figures: tolerance half a unit in the last, times pi.
/// The toroidal boundary force at the same point is 0.7817 (F* = 2.4558).
#[test]
fn json_of_the_issue_command_matches_the_stated_contact_forces() {
    let common = [
        "--radius",
        "2.285e-6",
        "--gap",
        "0",
        "--volume-star",
        "0.01",
        "--format",
        "json",
    ];
    for (model, stated) in [("young-laplace", 0.8317), ("toroidal", 0.7817)] {
        let mut args = vec!["bridge", "--model", model];
        args.extend(common);
        let v = json(&args);
        assert_eq!(v["model"], model);
        assert_eq!(v["exists"], true);
        let f_star = v["force_star"].as_f64().unwrap();
        assert!(
            (f_star - stated * std::f64::consts::PI).abs() <= 0.5e-4 * std::f64::consts::PI,
            "{model}: {f_star}"
        );
        for key in ["force", "filling_angle_deg", "suction", "rupture_gap"] {
            assert!(
                v[key].as_f64().is_some_and(f64::is_finite),
                "{model}: {key} = {}",
                v[key]
            );
        }
    }
}

/// A law without a filling angle reports null there, not a number.
#[test]
fn json_reports_null_where_the_law_defines_nothing() {
    let v = json(&[
        "bridge",
        "--model",
        "willett-analytic",
        "--radius",
        "1e-6",
        "--gap-star",
        "0.01",
        "--volume-star",
        "1e-3",
        "--format",
        "json",
    ]);
    assert!(v["filling_angle_deg"].is_null());
    assert!(v["suction"].is_null());
}

/// A sweep prints CSV by default: a header with the gap, one row per point, and rows past
/// rupture with force 0 and exists = false.
#[test]
fn sweep_prints_csv_through_rupture() {
    let out = caking(&[
        "bridge",
        "--radius",
        "2.285e-6",
        "--volume-star",
        "0.01",
        "--gap-star-from",
        "0",
        "--gap-star-to",
        "0.4",
        "--points",
        "9",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<&str> = text.lines().filter(|l| !l.is_empty()).collect();
    assert_eq!(lines.len(), 10, "{text}");
    assert!(lines[0].split(',').any(|c| c == "gap"));
    assert!(lines[1].starts_with("toroidal,true"));
    assert!(lines[9].starts_with("toroidal,false"));
}

/// Bad values exit with code 2 and a message naming the value.
#[test]
fn bad_input_exits_2_naming_the_value() {
    for (args, needle) in [
        (
            vec!["bridge", "--radius", "-1", "--gap", "0", "--volume", "1e-20"],
            "-1",
        ),
        (
            vec!["bridge", "--radius", "1e-6", "--gap", "nan", "--volume", "1e-20"],
            "NaN",
        ),
        (
            vec![
                "bridge",
                "--radius",
                "1e-6",
                "--gap",
                "0",
                "--volume-star",
                "-0.1",
            ],
            "-0.1",
        ),
        (
            vec![
                "bridge", "--radius", "1e-6", "--gap", "0", "--volume", "1e-20", "--theta", "95",
            ],
            "95",
        ),
        (
            vec![
                "bridge", "--model", "nope", "--radius", "1e-6", "--gap", "0", "--volume", "1e-20",
            ],
            "nope",
        ),
    ] {
        let out = caking(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}
