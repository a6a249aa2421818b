//! The peer-file cases (`liggghts/peer_files`, `yade/peer_files`): a caking-packing packing
//! exported for each peer, read by the peer and written back with the peer's own writers
//! (LIGGGHTS `write_data` and `write_dump`, in cgs and in SI; YADE `export.text`), so that
//! caking's readers are tested on files the peers wrote (validation/tests/peer_files.rs).

use std::path::Path;

use anyhow::{anyhow, Result};
use caking_packing::io::Units;
use caking_packing::{pack, PackRequest, Packing, SizeDistribution};

use super::cases::{fill, Case, Tool};
use super::{liggghts_argv, package_version, run_in, sha256_hex, Entry, FileHash};

/// Spheres of the packing.
pub const COUNT: usize = 300;
/// Porosity of the packing.
pub const POROSITY: f64 = 0.45;
/// Radius [m] (the seed's).
pub const RADIUS: f64 = 2.285e-6;
/// Packing seed.
pub const SEED: u64 = 13;
/// Density [kg/m^3] of the LIGGGHTS files.
pub const DENSITY: f64 = 1500.0;

/// The packing both peers read: periodic on every axis (YADE's cell is periodic on all or none).
pub fn packing() -> Result<Packing> {
    let request = PackRequest {
        count: COUNT,
        porosity: POROSITY,
        sizes: SizeDistribution::Mono { radius: RADIUS },
        periodic: [true; 3],
        seed: SEED,
    };
    Ok(pack(&request, &mut |_| {})
        .map_err(|e| anyhow!("packing: {e}"))?
        .0)
}

/// Runs the case in `work`, writes its inputs and the peer's files into `out_dir` (relative
/// `case_rel` under reference-data/) and returns the manifest entry.
pub fn run(case: &Case, template: &str, template_rel: &str, work: &Path, out_dir: &Path) -> Result<Entry> {
    let case_rel = case.id();
    let packing = packing()?;
    let program = case.tool.program();
    let mut inputs: Vec<(String, String)> = vec![("packing.csv".into(), packing.to_csv_string())];
    let (command, outputs): (String, Vec<&str>) = if case.tool == Tool::Liggghts {
        for units in [Units::Cgs, Units::Si] {
            let data_name = format!("packing_{}.data", units.name());
            let data = packing
                .to_liggghts_string(DENSITY, units)
                .map_err(|e| anyhow!("{e}"))?;
            let input_name = format!("input_{}.in", units.name());
            let input = fill(
                template,
                &[("UNITS", units.name().into()), ("DATA", data_name.clone())],
            )?;
            std::fs::write(work.join(&data_name), &data)?;
            std::fs::write(work.join(&input_name), &input)?;
            run_in(
                work,
                &liggghts_argv(program, &input_name),
                &format!("screen_{}.txt", units.name()),
            )?;
            inputs.push((data_name, data));
            inputs.push((input_name, input));
        }
        let cmd = format!("stdbuf -o0 -e0 {program} -in input_<units>.in -log log.txt -echo none");
        (
            cmd,
            vec!["peer_cgs.data", "peer_cgs.dump", "peer_si.data", "peer_si.dump"],
        )
    } else {
        let data = packing.to_yade_string();
        let input = fill(template, &[("FILE", "packing.txt".into())])?;
        std::fs::write(work.join("packing.txt"), &data)?;
        std::fs::write(work.join("input.py"), &input)?;
        let argv = [program, "-n", "-j1", "-x", "input.py"];
        run_in(work, &argv, "log.txt")?;
        inputs.push(("packing.txt".into(), data));
        inputs.push(("input.py".into(), input));
        (argv.join(" "), vec!["peer.txt", "cell.txt"])
    };
    let mut entry = Entry {
        tool: case.tool.dir().to_string(),
        program: program.to_string(),
        version: package_version(case.tool.package())?,
        command,
        description: case.description.to_string(),
        check_tolerance: case.check_tolerance,
        template: FileHash {
            path: template_rel.to_string(),
            sha256: sha256_hex(template.as_bytes()),
        },
        inputs: Vec::new(),
        outputs: Vec::new(),
    };
    for (name, text) in &inputs {
        std::fs::write(out_dir.join(name), text)?;
        entry.inputs.push(FileHash {
            path: format!("{case_rel}/{name}"),
            sha256: sha256_hex(text.as_bytes()),
        });
    }
    for name in outputs {
        let bytes = std::fs::read(work.join(name))?;
        std::fs::write(out_dir.join(name), &bytes)?;
        entry.outputs.push(FileHash {
            path: format!("{case_rel}/{name}"),
            sha256: sha256_hex(&bytes),
        });
    }
    println!("   {} -> {}", entry.outputs.len(), out_dir.display());
    Ok(entry)
}
