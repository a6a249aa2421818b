//! The bad-input corpus (`tests/corpus/cases.toml`): every case runs the `caking` binary in
//! a folder of its own and must exit with code 2, name the offending flag, key or file:line,
//! not panic, and leave the folder exactly as it was (no output created or changed).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use toml::{Table, Value};

/// Longest a case may take: every case is refused before any work, in milliseconds; a case
/// that runs this long is doing the work it should have refused.
const CASE_LIMIT: Duration = Duration::from_secs(60);

fn corpus(name: &str) -> Table {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/corpus")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.parse().unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A valid packing CSV (27 spheres, periodic cube) for cases whose scene reads `p.csv`.
fn valid_packing() -> String {
    let side = 1.4e-5;
    let mut s = format!("# box_min = 0e0 0e0 0e0\n# box_max = {side:e} {side:e} {side:e}\n# periodic = true true true\nx,y,z,radius\n");
    for k in 0..27 {
        let (i, j, l) = (k % 3, (k / 3) % 3, k / 9);
        let c = |n: usize| (n as f64 + 0.5) * side / 3.0;
        s.push_str(&format!("{:e},{:e},{:e},2.285e-6\n", c(i), c(j), c(l)));
    }
    s
}

/// Follows a dotted path (`phase.2.max_time`) to the table holding its last part.
fn parent<'a>(t: &'a mut Table, path: &str) -> (&'a mut Table, String) {
    let parts: Vec<&str> = path.split('.').collect();
    let mut here = t;
    let mut k = 0;
    while k + 1 < parts.len() {
        let next = here
            .entry(parts[k].to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        here = match next {
            Value::Array(a) => {
                k += 1;
                let i: usize = parts[k]
                    .parse()
                    .unwrap_or_else(|_| panic!("{path}: index expected"));
                if k + 1 == parts.len() {
                    panic!("{path}: an array entry is not a key");
                }
                a[i].as_table_mut()
                    .unwrap_or_else(|| panic!("{path}: not a table"))
            }
            Value::Table(t) => t,
            _ => panic!("{path}: not a table"),
        };
        k += 1;
    }
    (here, parts[parts.len() - 1].to_string())
}

fn scene_text(bases: &Table, case: &Table) -> Option<String> {
    let base = case.get("base")?.as_str().expect("base is a name");
    let text = bases[base]["text"].as_str().expect("base text");
    let mut t: Table = text.parse().expect("base parses");
    if let Some(set) = case.get("set").and_then(Value::as_table) {
        for (path, v) in set {
            let (table, key) = parent(&mut t, path);
            table.insert(key, v.clone());
        }
    }
    for path in case.get("remove").and_then(Value::as_array).into_iter().flatten() {
        let path = path.as_str().expect("remove: paths");
        let parts: Vec<&str> = path.split('.').collect();
        if let Ok(i) = parts[parts.len() - 1].parse::<usize>() {
            let (table, key) = parent(&mut t, &parts[..parts.len() - 1].join("."));
            table[&key].as_array_mut().expect("an array").remove(i);
        } else {
            let (table, key) = parent(&mut t, path);
            assert!(table.remove(&key).is_some(), "remove {path}: no such key");
        }
    }
    if let Some(append) = case.get("append").and_then(Value::as_table) {
        for (name, v) in append {
            let list = t.entry(name.clone()).or_insert_with(|| Value::Array(Vec::new()));
            list.as_array_mut().expect("an array of tables").push(v.clone());
        }
    }
    Some(toml::to_string(&t).expect("scene serialises"))
}

/// Every file below `dir` with its bytes (links as their target).
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let m = std::fs::symlink_metadata(&p).unwrap();
            let rel = p.strip_prefix(dir).unwrap().to_path_buf();
            if m.is_dir() {
                out.insert(rel, b"<dir>".to_vec());
                stack.push(p);
            } else if m.file_type().is_symlink() {
                out.insert(
                    rel,
                    std::fs::read_link(&p).unwrap().display().to_string().into_bytes(),
                );
            } else {
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// Runs one case; `Err` says what went wrong.
fn run_case(bases: &Table, case: &Table) -> Result<(), String> {
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let mut files: Vec<(String, String)> = Vec::new();
    if let Some(base) = case.get("base").and_then(Value::as_str) {
        if let Some(f) = bases[base].get("files").and_then(Value::as_table) {
            files.extend(
                f.iter()
                    .map(|(k, v)| (k.clone(), v.as_str().unwrap().to_string())),
            );
        }
    }
    if let Some(f) = case.get("files").and_then(Value::as_table) {
        files.extend(
            f.iter()
                .map(|(k, v)| (k.clone(), v.as_str().unwrap().to_string())),
        );
    }
    if let Some(text) = scene_text(bases, case) {
        files.push(("scene.toml".into(), text));
    }
    for (name, text) in &files {
        let path = dir.path().join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        if let Some(target) = text.strip_prefix("@symlink:") {
            #[cfg(unix)]
            std::os::unix::fs::symlink(target, &path).unwrap();
            continue;
        }
        let text = if text == "@packing" {
            valid_packing()
        } else {
            text.clone()
        };
        std::fs::write(&path, text).unwrap();
    }
    let args: Vec<String> = match case.get("args").and_then(Value::as_array) {
        Some(a) => a.iter().map(|v| v.as_str().unwrap().to_string()).collect(),
        None => vec!["check".into(), "scene.toml".into()],
    };
    let before = snapshot(dir.path());
    let mut child = Command::new(env!("CARGO_BIN_EXE_caking"))
        .args(&args)
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    let start = Instant::now();
    while child.try_wait().map_err(|e| e.to_string())?.is_none() {
        if start.elapsed() > CASE_LIMIT {
            let _ = child.kill();
            return Err(format!("still running after {CASE_LIMIT:?}"));
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
    let err = String::from_utf8_lossy(&out.stderr);
    let mut problems = Vec::new();
    if out.status.code() != Some(2) {
        problems.push(format!("exit {:?}, not 2", out.status.code()));
    }
    if err.contains("panicked") {
        problems.push("panicked".into());
    }
    for e in case.get("expect").and_then(Value::as_array).into_iter().flatten() {
        let e = e.as_str().unwrap();
        if !err.contains(e) {
            problems.push(format!("message lacks {e:?}"));
        }
    }
    if snapshot(dir.path()) != before {
        problems.push("the folder changed".into());
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!("{}\n    stderr: {}", problems.join("; "), err.trim()))
    }
}

fn describe(case: &Table) -> String {
    let mut parts = Vec::new();
    for k in ["base", "set", "remove", "append", "args"] {
        if let Some(v) = case.get(k) {
            parts.push(format!("{k} = {v}"));
        }
    }
    parts.join(", ")
}

#[test]
fn every_base_scene_checks() {
    let bases = corpus("bases.toml");
    for name in bases.keys() {
        let mut case = Table::new();
        case.insert("base".into(), Value::String(name.clone()));
        let dir = tempfile::tempdir().unwrap();
        if let Some(f) = bases[name].get("files").and_then(Value::as_table) {
            for (k, v) in f {
                let v = v.as_str().unwrap();
                std::fs::write(
                    dir.path().join(k),
                    if v == "@packing" {
                        valid_packing()
                    } else {
                        v.into()
                    },
                )
                .unwrap();
            }
        }
        std::fs::write(dir.path().join("p.csv"), valid_packing()).unwrap();
        std::fs::write(dir.path().join("scene.toml"), scene_text(&bases, &case).unwrap()).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_caking"))
            .args(["check", "scene.toml"])
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "base {name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn every_bad_input_is_refused_by_name_and_leaves_nothing() {
    let bases = corpus("bases.toml");
    let cases: Vec<Table> = corpus("cases.toml")["case"]
        .as_array()
        .expect("[[case]] tables")
        .iter()
        .map(|c| c.as_table().expect("a table").clone())
        .collect();
    assert!(cases.len() >= 300, "{} cases", cases.len());
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get()).min(8);
    let failures: Vec<String> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                let (bases, cases) = (&bases, &cases);
                s.spawn(move || {
                    let mut bad = Vec::new();
                    for (k, case) in cases.iter().enumerate().skip(t).step_by(threads) {
                        if let Err(e) = run_case(bases, case) {
                            bad.push(format!("case {} ({}): {e}", k + 1, describe(case)));
                        }
                    }
                    bad
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}
