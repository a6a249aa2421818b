//! `cargo xtask reference`: runs LIGGGHTS and YADE on the pair-level reference cases and keeps
//! their outputs, in SI units and with provenance, under `reference-data/`.
//!
//! For each case the xtask fills the committed template under
//! `reference-data/<tool>/<template_dir>/` with the case's parameters, writes the filled
//! input(s) beside the case's data, runs the peer in a work directory
//! (`target/reference/<tool>/<case>/`), converts the output to CSV in SI units and records
//! tool, version, command line and the sha256 of every input and output in
//! `reference-data/MANIFEST.toml`. `--check` does the same into a temporary directory and
//! compares with the committed files: inputs byte for byte, data within the case's
//! tolerance. The peers are Debian packages (`liggghts`, `yade`; `yade` also ships
//! `yade-mpfr150`); missing ones are installed with apt-get when running as root.

mod cases;
mod convert;
mod peer_files;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{bail, ensure, Context, Result};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use cases::{Case, Kind};

/// Runs `cargo xtask reference [--case NAME] [--check]`.
pub fn main(args: &[String]) -> Result<()> {
    let mut only: Option<String> = None;
    let mut check = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--check" => check = true,
            "--case" => only = Some(it.next().context("--case needs a name")?.clone()),
            "-h" | "--help" => {
                println!("usage: cargo xtask reference [--case NAME] [--check]\ncases:");
                for c in cases::all() {
                    println!("  {:<28} {}", c.id(), c.description);
                }
                return Ok(());
            }
            other => bail!("unknown argument {other}; usage: cargo xtask reference [--case NAME] [--check]"),
        }
    }
    let root = workspace_root()?;
    let selected: Vec<Case> = cases::all()
        .into_iter()
        .filter(|c| only.as_deref().is_none_or(|n| n == c.name || n == c.id()))
        .collect();
    if selected.is_empty() {
        let names: Vec<String> = cases::all().iter().map(Case::id).collect();
        bail!(
            "no case named {:?}; cases: {}",
            only.unwrap_or_default(),
            names.join(", ")
        );
    }
    ensure_tools(&selected)?;

    let data_root = root.join("reference-data");
    let out_root = if check {
        let t = std::env::temp_dir().join(format!("caking-reference-check-{}", std::process::id()));
        if t.exists() {
            std::fs::remove_dir_all(&t)?;
        }
        t
    } else {
        data_root.clone()
    };
    let manifest_path = data_root.join("MANIFEST.toml");
    let mut manifest = read_manifest(&manifest_path)?;
    let mut failures = Vec::new();
    for case in &selected {
        println!("== {} ({})", case.id(), case.tool.program());
        let entry =
            run_case(&root, &data_root, &out_root, case).with_context(|| format!("case {}", case.id()))?;
        if check {
            match check_case(&data_root, &out_root, case, &entry, manifest.case.get(&case.id())) {
                Ok(msg) => println!("   check ok: {msg}"),
                Err(e) => {
                    println!("   CHECK FAILED: {e:#}");
                    failures.push(case.id());
                }
            }
        } else {
            manifest.case.insert(case.id(), entry);
        }
    }
    if check {
        std::fs::remove_dir_all(&out_root).ok();
        ensure!(
            failures.is_empty(),
            "reference check failed for: {}",
            failures.join(", ")
        );
        println!("reference check passed ({} cases)", selected.len());
    } else {
        let text = "# Provenance of reference-data/, written by `cargo xtask reference`.\n\
                    # Per case: peer tool and Debian package version, the command line, and the\n\
                    # sha256 of every filled input and converted output (paths relative to\n\
                    # reference-data/).\n\n"
            .to_string()
            + &toml::to_string(&manifest)?;
        std::fs::write(&manifest_path, text)?;
        println!("wrote {}", manifest_path.display());
    }
    Ok(())
}

/// The manifest file.
#[derive(Debug, Default, Serialize, Deserialize)]
struct Manifest {
    /// Entries by `tool/case`.
    #[serde(default)]
    case: BTreeMap<String, Entry>,
}

/// One case's provenance.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Entry {
    tool: String,
    program: String,
    version: String,
    command: String,
    description: String,
    check_tolerance: f64,
    template: FileHash,
    inputs: Vec<FileHash>,
    outputs: Vec<FileHash>,
}

/// A file and its sha256.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct FileHash {
    path: String,
    sha256: String,
}

fn read_manifest(path: &Path) -> Result<Manifest> {
    if !path.exists() {
        return Ok(Manifest::default());
    }
    let text = std::fs::read_to_string(path)?;
    toml::from_str(&text).with_context(|| format!("parse {}", path.display()))
}

fn workspace_root() -> Result<PathBuf> {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    Ok(here
        .parent()
        .context("xtask has no parent directory")?
        .to_path_buf())
}

fn sha256_hex(bytes: &[u8]) -> String {
    let d = Sha256::digest(bytes);
    d.iter().map(|b| format!("{b:02x}")).collect()
}

fn on_path(program: &str) -> bool {
    Command::new("sh")
        .arg("-c")
        .arg(format!("command -v {program}"))
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Installs the Debian packages of the selected cases' tools when missing.
fn ensure_tools(cases: &[Case]) -> Result<()> {
    let mut missing: Vec<&str> = Vec::new();
    for c in cases {
        if !on_path(c.tool.program()) && !missing.contains(&c.tool.package()) {
            missing.push(c.tool.package());
        }
    }
    if missing.is_empty() {
        return Ok(());
    }
    let hint = format!("apt-get update && apt-get install -y {}", missing.join(" "));
    let is_root = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| o.stdout.starts_with(b"0"))
        .unwrap_or(false);
    if !is_root || !on_path("apt-get") {
        bail!("missing peer programs; install them with:\n  {hint}\n(Debian bookworm: liggghts 3.8.0, yade 2023.02a, which also ships yade-mpfr150)");
    }
    println!("installing: {hint}");
    let status = Command::new("sh")
        .arg("-c")
        .arg(&hint)
        .env("DEBIAN_FRONTEND", "noninteractive")
        .status()?;
    ensure!(status.success(), "`{hint}` failed");
    for c in cases {
        ensure!(
            on_path(c.tool.program()),
            "{} still missing after installing",
            c.tool.program()
        );
    }
    Ok(())
}

fn package_version(pkg: &str) -> Result<String> {
    let o = Command::new("dpkg-query")
        .args(["-W", "-f", "${Version}", pkg])
        .output()?;
    ensure!(o.status.success(), "dpkg-query cannot find {pkg}");
    Ok(String::from_utf8(o.stdout)?.trim().to_string())
}

/// Runs one command in `dir`, its output kept in `dir/<log>`; fails with the log's tail.
fn run_in(dir: &Path, argv: &[&str], log: &str) -> Result<()> {
    let o = Command::new(argv[0])
        .args(&argv[1..])
        .current_dir(dir)
        .output()
        .with_context(|| format!("cannot start {}", argv[0]))?;
    let mut text = o.stdout.clone();
    text.extend_from_slice(&o.stderr);
    std::fs::write(dir.join(log), &text)?;
    let s = String::from_utf8_lossy(&text);
    // LIGGGHTS exits 0 after some ERROR lines; YADE prints Python tracebacks.
    let failed = !o.status.success() || s.contains("ERROR") || s.contains("Traceback");
    if failed {
        let tail: String = s
            .lines()
            .rev()
            .take(15)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect::<Vec<_>>()
            .join("\n");
        bail!("`{}` failed in {}:\n{tail}", argv.join(" "), dir.display());
    }
    Ok(())
}

/// The LIGGGHTS command line for `input`: unbuffered output, the log in `log.txt`.
fn liggghts_argv<'a>(program: &'a str, input: &'a str) -> [&'a str; 10] {
    [
        "stdbuf", "-o0", "-e0", program, "-in", input, "-log", "log.txt", "-echo", "none",
    ]
}

/// Fills, runs and converts one case; writes inputs and CSV under `out_root`.
fn run_case(root: &Path, data_root: &Path, out_root: &Path, case: &Case) -> Result<Entry> {
    let tool_dir = case.tool.dir();
    let template_rel = format!("{tool_dir}/{}/{}", case.template_dir, case.template);
    let template = std::fs::read_to_string(data_root.join(&template_rel))
        .with_context(|| format!("read template {template_rel}"))?;
    let case_rel = format!("{tool_dir}/{}", case.name);
    let out_dir = out_root.join(&case_rel);
    std::fs::create_dir_all(&out_dir)?;
    let work = if out_root == data_root {
        root.join("target/reference").join(&case_rel)
    } else {
        out_root.join("work").join(&case_rel)
    };
    if work.exists() {
        std::fs::remove_dir_all(&work)?;
    }
    std::fs::create_dir_all(&work)?;
    let program = case.tool.program();
    let (inputs, command, csv_name, csv): (Vec<(String, String)>, String, &str, String) = match case.kind {
        Kind::PeerFiles => return peer_files::run(case, &template, &template_rel, &work, &out_dir),
        Kind::YadePairs | Kind::YadeCollision | Kind::YadePull => {
            let params = cases::yade_params(case);
            let text = cases::fill(&template, &[("PARAMS", serde_json::to_string(&params)?)])?;
            std::fs::write(work.join("input.py"), &text)?;
            let argv = [program, "-n", "-j1", "-x", "input.py"];
            run_in(&work, &argv, "log.txt")?;
            let raw = std::fs::read_to_string(work.join("raw.csv"))?;
            let (name, csv) = match case.kind {
                Kind::YadePairs => ("forces.csv", convert::yade_pairs(&raw)?),
                Kind::YadePull => ("pull.csv", convert::yade_pull(&raw)?),
                _ => ("collision.csv", convert::yade_collision(&raw)?),
            };
            (vec![("input.py".to_string(), text)], argv.join(" "), name, csv)
        }
        Kind::LiggghtsPairs { cohesion } => {
            let inputs = cases::liggghts_pair_inputs(cohesion, &template)?;
            let contents: &[f64] = if cohesion.starts_with("easo") {
                &cases::EASO_CONTENTS
            } else {
                &cases::WASHINO_CONTENTS
            };
            let mut dumps = Vec::new();
            for (k, (name, text)) in inputs.iter().enumerate() {
                let sub = work.join(format!("run_{k}"));
                std::fs::create_dir_all(&sub)?;
                std::fs::write(sub.join(name), text)?;
                run_in(
                    &sub,
                    &[
                        "stdbuf", "-o0", "-e0", program, "-in", name, "-log", "log.txt", "-echo", "none",
                    ],
                    "screen.txt",
                )?;
                dumps.push((contents[k], std::fs::read_to_string(sub.join("dump.txt"))?));
            }
            let csv = convert::liggghts_pairs(cohesion, &dumps)?;
            let cmd = format!("stdbuf -o0 -e0 {program} -in input_<k>.in -log log.txt -echo none");
            (inputs, cmd, "forces.csv", csv)
        }
        Kind::LiggghtsRev | Kind::YadeRev => {
            let yade = case.kind == Kind::YadeRev;
            let mut inputs = Vec::new();
            let mut runs = Vec::new();
            for seed in cases::rev::SEEDS {
                let packing = cases::rev::packing(seed)?;
                let sub = work.join(format!("seed_{seed}"));
                std::fs::create_dir_all(&sub)?;
                let (data_name, data, input_name, input) = if yade {
                    let data_name = format!("packing_{seed}.txt");
                    let d = packing.domain();
                    let mut params = cases::yade_params(case);
                    params["file"] = serde_json::json!(data_name);
                    params["box_min"] = serde_json::json!(d.min.to_array());
                    params["box_max"] = serde_json::json!(d.max.to_array());
                    let text = cases::fill(&template, &[("PARAMS", serde_json::to_string(&params)?)])?;
                    (
                        data_name,
                        packing.to_yade_string(),
                        format!("input_{seed}.py"),
                        text,
                    )
                } else {
                    let data_name = format!("packing_{seed}.data");
                    let data = packing
                        .to_liggghts_string(cases::rev::DENSITY, caking_packing::io::Units::Cgs)
                        .map_err(|e| anyhow::anyhow!("{e}"))?;
                    let text = cases::liggghts_rev_input(&template, &packing, &data_name)?;
                    (data_name, data, format!("input_{seed}.in"), text)
                };
                std::fs::write(sub.join(&data_name), &data)?;
                std::fs::write(sub.join(&input_name), &input)?;
                println!("   seed {seed}: {} spheres, running {program} ...", packing.len());
                let t = std::time::Instant::now();
                let out = if yade {
                    run_in(&sub, &[program, "-n", "-j1", "-x", &input_name], "log.txt")?;
                    std::fs::read_to_string(sub.join("raw.csv"))?
                } else {
                    run_in(&sub, &liggghts_argv(program, &input_name), "screen.txt")?;
                    std::fs::read_to_string(sub.join("stress.txt"))?
                };
                println!("   seed {seed}: {:.1} s", t.elapsed().as_secs_f64());
                let d = packing.domain();
                let area = (d.max[0] - d.min[0]) * (d.max[1] - d.min[1]);
                runs.push((seed, area, out));
                inputs.push((data_name, data));
                inputs.push((input_name, input));
            }
            let csv = convert::rev(yade, &runs)?;
            let cmd = if yade {
                format!("{program} -n -j1 -x input_<seed>.py")
            } else {
                format!("stdbuf -o0 -e0 {program} -in input_<seed>.in -log log.txt -echo none")
            };
            (inputs, cmd, "tensile.csv", csv)
        }
        Kind::LiggghtsCollision | Kind::LiggghtsPull => {
            let pull = case.kind == Kind::LiggghtsPull;
            let text = if pull {
                cases::liggghts_pull_input(&template)?
            } else {
                cases::liggghts_collision_input(&template)?
            };
            std::fs::write(work.join("input.in"), &text)?;
            let argv = [
                "stdbuf", "-o0", "-e0", program, "-in", "input.in", "-log", "log.txt", "-echo", "none",
            ];
            run_in(&work, &argv, "screen.txt")?;
            let dump = std::fs::read_to_string(work.join("dump.txt"))?;
            let (name, csv) = if pull {
                ("pull.csv", convert::liggghts_pull(&dump)?)
            } else {
                ("collision.csv", convert::liggghts_collision(&dump)?)
            };
            (vec![("input.in".to_string(), text)], argv.join(" "), name, csv)
        }
    };

    let mut input_hashes = Vec::new();
    for (name, text) in &inputs {
        std::fs::write(out_dir.join(name), text)?;
        input_hashes.push(FileHash {
            path: format!("{case_rel}/{name}"),
            sha256: sha256_hex(text.as_bytes()),
        });
    }
    std::fs::write(out_dir.join(csv_name), &csv)?;
    let rows = csv
        .lines()
        .filter(|l| !l.starts_with('#'))
        .count()
        .saturating_sub(1);
    println!("   {} rows -> {}", rows, out_dir.join(csv_name).display());
    Ok(Entry {
        tool: tool_dir.to_string(),
        program: program.to_string(),
        version: package_version(case.tool.package())?,
        command,
        description: case.description.to_string(),
        check_tolerance: case.check_tolerance,
        template: FileHash {
            path: template_rel,
            sha256: sha256_hex(template.as_bytes()),
        },
        inputs: input_hashes,
        outputs: vec![FileHash {
            path: format!("{case_rel}/{csv_name}"),
            sha256: sha256_hex(csv.as_bytes()),
        }],
    })
}

/// Compares a regenerated case with the committed one.
fn check_case(
    data_root: &Path,
    out_root: &Path,
    case: &Case,
    fresh: &Entry,
    committed: Option<&Entry>,
) -> Result<String> {
    let committed = committed.context("no MANIFEST.toml entry: run `cargo xtask reference` first")?;
    ensure!(
        committed.version == fresh.version,
        "peer version {} differs from the committed data's {}",
        fresh.version,
        committed.version
    );
    ensure!(
        committed.template.sha256 == fresh.template.sha256,
        "template changed since the data was made"
    );
    for h in &fresh.inputs {
        let old = std::fs::read(data_root.join(&h.path)).with_context(|| format!("committed {}", h.path))?;
        ensure!(
            sha256_hex(&old) == h.sha256,
            "filled input {} differs from the committed one",
            h.path
        );
    }
    let mut worst = 0.0f64;
    let mut rows = 0;
    for h in &fresh.outputs {
        let old = std::fs::read_to_string(data_root.join(&h.path))
            .with_context(|| format!("committed {}", h.path))?;
        let new = std::fs::read_to_string(out_root.join(&h.path))?;
        let (w, n) = compare_csv(&old, &new, case.check_tolerance).with_context(|| h.path.clone())?;
        worst = worst.max(w);
        rows += n;
    }
    Ok(format!(
        "{rows} rows, largest relative difference {worst:.3e} (tolerance {:.0e})",
        case.check_tolerance
    ))
}

/// Compares two CSV texts field by field: text fields equal, numbers within `tol` relative
/// to max(|a|, |b|, 1e-3 x the column's largest magnitude) (the floor handles columns that
/// cross zero, such as the collision overlap). Returns the worst scaled difference and the
/// row count.
fn compare_csv(old: &str, new: &str, tol: f64) -> Result<(f64, usize)> {
    let rows = |t: &str| -> Vec<Vec<String>> {
        t.lines()
            .filter(|l| !l.starts_with('#'))
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let (a, b) = (rows(old), rows(new));
    ensure!(
        a.len() == b.len(),
        "{} rows committed, {} regenerated",
        a.len(),
        b.len()
    );
    ensure!(a.first() == b.first(), "headers differ");
    let ncol = a[0].len();
    let mut scale = vec![0.0f64; ncol];
    for r in a.iter().skip(1) {
        for (j, f) in r.iter().enumerate() {
            if let Ok(v) = f.parse::<f64>() {
                if v.is_finite() {
                    scale[j] = scale[j].max(v.abs());
                }
            }
        }
    }
    let mut worst = 0.0f64;
    for (i, (ra, rb)) in a.iter().zip(&b).enumerate().skip(1) {
        ensure!(ra.len() == rb.len(), "row {i}: field counts differ");
        for (j, (fa, fb)) in ra.iter().zip(rb).enumerate() {
            match (fa.parse::<f64>(), fb.parse::<f64>()) {
                (Ok(x), Ok(y)) => {
                    if x.is_nan() && y.is_nan() {
                        continue;
                    }
                    let s = x.abs().max(y.abs()).max(1e-3 * scale[j]);
                    let d = if s == 0.0 { 0.0 } else { (x - y).abs() / s };
                    ensure!(
                        d <= tol,
                        "row {i}, column {}: {fa} vs {fb} (relative {d:.3e} > {tol:.0e})",
                        a[0][j]
                    );
                    worst = worst.max(d);
                }
                _ => ensure!(fa == fb, "row {i}, column {}: {fa} vs {fb}", a[0][j]),
            }
        }
    }
    Ok((worst, a.len() - 1))
}
