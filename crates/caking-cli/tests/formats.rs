//! Regression locks (insta) on the formats users see: `caking check` on every shipped scene,
//! `caking bridge --format json`, the CSV headers (series, tensile curve, packing), the
//! LIGGGHTS and YADE exports' headers, the VTU and PVD headers and the keys of
//! `tensile.json`. A change of any of them is a reviewed snapshot diff. Machine-dependent
//! parts (folders) are not in them; numbers are rounded to 6 significant figures, and where
//! a snapshot locks a format rather than a result (box sides, sizes and offsets of a VTU's
//! data, simulated times) they are replaced by `<n>`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `caking` in the workspace root; it must succeed.
fn caking(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// `text` with every real number (one with a point or an exponent: box sides, porosities)
/// replaced by `<n>`; whole numbers (counts, seeds, the atom types) stay.
fn without_reals(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit() || c == '-') {
        let before = rest[..start].chars().next_back().unwrap_or(' ');
        let len = rest[start..]
            .char_indices()
            .skip(1)
            .find(|&(_, d)| !(d.is_ascii_digit() || matches!(d, '.' | 'e' | 'E' | '-' | '+')))
            .map_or(rest.len() - start, |(k, _)| k);
        let token = &rest[start..start + len];
        let real = token.parse::<f64>().is_ok() && token.contains(['.', 'e', 'E']);
        out.push_str(&rest[..start]);
        if real && !before.is_ascii_alphanumeric() && before != '_' {
            out.push_str("<n>");
        } else {
            out.push_str(token);
        }
        rest = &rest[start + len..];
    }
    out.push_str(rest);
    out
}

/// `text` with the values of the attributes `names` (`offset="1608"`) replaced by `<n>`: the
/// sizes and times that follow from the run, not from the format.
fn without_attributes(text: &str, names: &[&str]) -> String {
    let mut out = text.to_string();
    for name in names {
        let key = format!(" {name}=\"");
        let mut done = String::new();
        let mut rest = out.as_str();
        while let Some(k) = rest.find(&key) {
            let value = k + key.len();
            let end = value + rest[value..].find('"').unwrap();
            done.push_str(&rest[..value]);
            done.push_str("<n>");
            rest = &rest[end..];
        }
        done.push_str(rest);
        out = done;
    }
    out
}

/// A JSON value with its numbers at 6 significant figures.
fn significant(v: &serde_json::Value) -> serde_json::Value {
    use serde_json::Value;
    match v {
        Value::Number(n) if n.is_f64() => Value::String(format!("{:.5e}", n.as_f64().unwrap())),
        Value::Array(a) => Value::Array(a.iter().map(significant).collect()),
        Value::Object(o) => Value::Object(o.iter().map(|(k, v)| (k.clone(), significant(v))).collect()),
        other => other.clone(),
    }
}

/// The keys of a JSON value, one per line with the type of the value (`a.b: number`).
fn keys(v: &serde_json::Value, prefix: &str, out: &mut Vec<String>) {
    use serde_json::Value;
    let kind = match v {
        Value::Null => "null",
        Value::Bool(_) => "bool",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(o) => {
            for (k, v) in o {
                let name = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                keys(v, &name, out);
            }
            return;
        }
    };
    out.push(format!("{prefix}: {kind}"));
}

/// The XML header of a binary VTK file (the text before its appended data).
fn vtk_header(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap();
    let end = bytes.windows(13).position(|w| w == b"<AppendedData").unwrap();
    String::from_utf8(bytes[..end].to_vec()).unwrap()
}

#[test]
fn check_output_of_every_shipped_scene() {
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(root().join("scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    scenes.sort();
    assert!(scenes.len() >= 5);
    for path in scenes {
        let name = path.file_stem().unwrap().to_str().unwrap().to_string();
        let out = caking(&["check", &format!("scenes/{name}.toml")]);
        insta::assert_snapshot!(format!("check_{name}"), String::from_utf8(out.stdout).unwrap());
    }
}

#[test]
fn bridge_json() {
    let out = caking(&[
        "bridge",
        "--model",
        "toroidal",
        "--radius",
        "2.285e-6",
        "--gap",
        "1e-8",
        "--volume-star",
        "0.01",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    insta::assert_snapshot!(
        "bridge_json",
        serde_json::to_string_pretty(&significant(&v)).unwrap()
    );
}

#[test]
fn packing_and_export_headers() {
    let dir = tempfile::tempdir().unwrap();
    let file = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    let (csv, data, yade) = (file("p.csv"), file("p.data"), file("p.txt"));
    let (csv_si, si) = (file("si.csv"), file("si.data"));
    let base = [
        "pack",
        "--n",
        "30",
        "--porosity",
        "0.6",
        "--radius",
        "1e-6",
        "--seed",
        "1",
    ];
    let with = |more: &[&str]| -> Vec<String> { base.iter().chain(more).map(|s| s.to_string()).collect() };
    let run = |args: Vec<String>| caking(&args.iter().map(String::as_str).collect::<Vec<_>>());
    run(with(&[
        "--out",
        csv.as_str(),
        "--liggghts",
        data.as_str(),
        "--yade",
        yade.as_str(),
    ]));
    run(with(&[
        "--out",
        csv_si.as_str(),
        "--liggghts",
        si.as_str(),
        "--liggghts-units",
        "si",
    ]));
    let head = |path: &str, stop: &dyn Fn(&str) -> bool| -> String {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines: Vec<&str> = Vec::new();
        for l in text.lines() {
            lines.push(l);
            if stop(l) {
                break;
            }
        }
        without_reals(&lines.join("\n"))
    };
    insta::assert_snapshot!("packing_csv_header", head(&csv, &|l| l == "x,y,z,radius"));
    insta::assert_snapshot!("liggghts_cgs_header", head(&data, &|l| l == "Atoms"));
    insta::assert_snapshot!("liggghts_si_header", head(&si, &|l| l == "Atoms"));
    insta::assert_snapshot!("yade_header", head(&yade, &|l| !l.starts_with('#')));
}

/// One run of the small wet REV: the series, tensile and VTK formats.
#[test]
fn run_folder_formats() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    caking(&[
        "run",
        "scenes/wet-rev-small.toml",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    let first_line = |n: &str| {
        std::fs::read_to_string(out.join(n))
            .unwrap()
            .lines()
            .next()
            .unwrap()
            .to_string()
    };
    insta::assert_snapshot!("series_csv_header", first_line("series.csv"));
    insta::assert_snapshot!("tensile_csv_header", first_line("tensile.csv"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("tensile.json")).unwrap()).unwrap();
    let mut k = Vec::new();
    keys(&json, "", &mut k);
    insta::assert_snapshot!("tensile_json_keys", k.join("\n"));
    let sizes = ["NumberOfPoints", "NumberOfCells", "offset"];
    for (name, file) in [
        ("vtu_particles_header", "start.vtu"),
        ("vtu_bridges_header", "start_bridges.vtu"),
    ] {
        insta::assert_snapshot!(name, without_attributes(&vtk_header(&out.join(file)), &sizes));
    }
    let pvd = std::fs::read_to_string(out.join("particles.pvd")).unwrap();
    insta::assert_snapshot!("particles_pvd", without_attributes(&pvd, &["timestep"]));
}

/// `caking check` on a scene reading a file LIGGGHTS wrote (reference-data): the line that
/// states the format and the inferred units.
#[test]
fn check_output_of_a_liggghts_data_scene() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        root().join("reference-data/liggghts/peer_files/peer_cgs.data"),
        dir.path().join("p.data"),
    )
    .unwrap();
    let scene = "[simulation]\ndt = 2.5e-9\nsteps = 1\n\n[domain]\nperiodic = [true, true, true]\n\n\
                 [particles]\ndensity = 1500.0\nfile = \"p.data\"\nformat = \"liggghts-data\"\n\n\
                 [contact]\nmodel = \"linear\"\nstiffness = 100.0\n";
    std::fs::write(dir.path().join("s.toml"), scene).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(["check", "s.toml"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    insta::assert_snapshot!("check_liggghts_data", String::from_utf8(out.stdout).unwrap());
}
