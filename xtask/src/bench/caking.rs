//! The caking side of the benchmark: the REV packing (caking-packing) and its exports, the
//! scene files written to `target/bench/`, and the timed runs through caking-scene.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, Context, Result};
use caking_packing::{pack, PackRequest, SizeDistribution};
use serde::Serialize;

use super::{loadavg, BenchScene, Measurement};

/// What the caking runs are, for the report's notes.
pub const NOTE: &str = "caking: scene files target/bench/caking_<law>.toml loaded by caking-scene, timed \
    around Dynamics::run(steps) after construction (neighbour list, bridge formation and first forces \
    excluded); washino = LIGGGHTS's closed form, toroidal = the seed's law, young-laplace = the exact bridge, \
    tabulated = its table: every bridge prepared once when it forms (all bridges of the REV share one \
    volume, so one prepared form; toroidal and young-laplace: an interpolant within 1e-6 of the law), then \
    one short evaluation per bridge per step; dry and dry-frictionless drop the capillary stage \
    (and friction) to show the cost of each stage; their neighbour range is the skin only, so they hold \
    fewer candidate pairs";

/// The packing's files under `target/bench/`.
#[derive(Debug, Clone, Serialize)]
pub struct PackingFiles {
    /// CSV for caking's scene.
    pub csv: PathBuf,
    /// LIGGGHTS `read_data` (cgs).
    pub liggghts: PathBuf,
    /// YADE `ymport.text`.
    pub yade: PathBuf,
    /// Box lower corner [m].
    pub box_min: [f64; 3],
    /// Box upper corner [m].
    pub box_max: [f64; 3],
    /// Number of spheres.
    pub count: usize,
    /// Porosity reached [-].
    pub porosity: f64,
    /// Seconds to generate.
    pub seconds: f64,
}

/// Makes the REV packing and writes its three files.
pub fn make_packing(scene: &BenchScene, out: &Path) -> Result<PackingFiles> {
    println!(
        "[packing] {} spheres, R = {:e} m, porosity {}, periodic x y z, seed {} ...",
        scene.count, scene.radius, scene.porosity, scene.seed
    );
    let request = PackRequest {
        count: scene.count,
        porosity: scene.porosity,
        sizes: SizeDistribution::Mono { radius: scene.radius },
        periodic: [true; 3],
        seed: scene.seed,
    };
    let t = Instant::now();
    let (packing, report) = pack(&request, &mut |_| {}).map_err(|e| anyhow!("packing: {e}"))?;
    let seconds = t.elapsed().as_secs_f64();
    let files = PackingFiles {
        csv: out.join("rev.csv"),
        liggghts: out.join("rev.liggghts.data"),
        yade: out.join("rev.yade.txt"),
        box_min: packing.domain().min.to_array(),
        box_max: packing.domain().max.to_array(),
        count: packing.len(),
        porosity: packing.porosity(),
        seconds,
    };
    packing.write_csv(&files.csv).map_err(|e| anyhow!("{e}"))?;
    packing
        .write_liggghts(&files.liggghts, scene.density)
        .map_err(|e| anyhow!("{e}"))?;
    packing.write_yade(&files.yade).map_err(|e| anyhow!("{e}"))?;
    println!(
        "    {:.2} s, porosity {:.6}, largest overlap {:.1e} R, box side {:.4e} m; wrote {}, {}, {}",
        seconds,
        files.porosity,
        report.max_overlap,
        files.box_max[0] - files.box_min[0],
        files.csv.display(),
        files.liggghts.display(),
        files.yade.display()
    );
    Ok(files)
}

/// The scene file of one caking run: `law` is a caking-capillary law name, `dry` (no
/// capillary stage) or `dry-frictionless`.
pub fn scene_toml(scene: &BenchScene, csv_name: &str, law: &str) -> String {
    let mut s = format!(
        "# cargo xtask bench: the seed's REV (caking-packing, {count} spheres), timed.\n\
         [simulation]\ndt = {dt:e}\nsteps = {steps}\nskin = {skin:e}\n\n\
         [domain]\nperiodic = [true, true, true]\n\n\
         [particles]\ndensity = {rho:?}\nfile = \"{csv_name}\"\n\n\
         [contact]\nmodel = \"linear\"\nstiffness = {k:?}\ndamping_ratio = {zeta:?}\n",
        count = scene.count,
        dt = scene.dt,
        steps = scene.steps,
        skin = scene.skin(),
        rho = scene.density,
        k = scene.stiffness,
        zeta = scene.damping_ratio,
    );
    if law != "dry-frictionless" {
        s.push_str(&format!(
            "\n[friction]\ncoefficient = {:?}\nstiffness_ratio = {:?}\ndamping_ratio = {:?}\n",
            scene.friction, scene.tangential_stiffness_ratio, scene.tangential_damping_ratio
        ));
    }
    if law != "dry" && law != "dry-frictionless" {
        s.push_str(&format!(
            "\n[capillary]\nlaw = \"{law}\"\nformation = \"condensation\"\ncutoff_ratio = {:?}\n\
             surface_tension = {:?}\ncontact_angle_deg = 0.0\nvolume = {:e}\n",
            scene.cutoff_ratio,
            scene.surface_tension,
            scene.bridge_volume()
        ));
    }
    s
}

/// Writes the scene file for `law`, builds it with `threads` threads and times the steps.
pub fn run(
    scene: &BenchScene,
    out: &Path,
    files: &PackingFiles,
    law: &str,
    threads: usize,
) -> Result<Measurement> {
    let path = out.join(format!("caking_{law}.toml"));
    let csv_name = files
        .csv
        .file_name()
        .context("packing CSV has no file name")?
        .to_string_lossy()
        .into_owned();
    std::fs::write(&path, scene_toml(scene, &csv_name, law))
        .with_context(|| format!("cannot write {}", path.display()))?;
    let total = Instant::now();
    let loaded = caking_scene::load(&path).map_err(|e| anyhow!("{e}"))?;
    let mut sim = loaded.build(Some(threads)).map_err(|e| anyhow!("{e}"))?;
    let check = sim.time_step_check();
    let before = sim.observe();
    let pairs = sim.candidate_pairs();
    let load_before = loadavg();
    let cpu = super::process_cpu_seconds();
    let t = Instant::now();
    sim.run(scene.steps)
        .map_err(|e| anyhow!("caking {law}, {threads} thread(s): {e}"))?;
    let seconds = t.elapsed().as_secs_f64();
    let cpu_seconds = super::process_cpu_seconds() - cpu;
    let load_after = loadavg();
    let after = sim.observe();
    let wet = law != "dry" && law != "dry-frictionless";
    Ok(Measurement {
        code: "caking".into(),
        law: law.into(),
        threads,
        steps: scene.steps,
        particles: sim.particles().len(),
        seconds,
        particle_steps_per_s: 0.0,
        total_seconds: total.elapsed().as_secs_f64(),
        cpu_seconds,
        cpu_share: 0.0,
        particle_steps_per_cpu_s: 0.0,
        bridges_start: wet.then_some(before.bridges),
        bridges_end: wet.then_some(after.bridges),
        detail: format!(
            "dt {:.2e} s = {:.3} of critical {:.3e} s; candidate pairs {} -> {}; contacts {} -> {}; bridges {} -> {}",
            check.dt,
            check.dt / check.critical,
            check.critical,
            pairs,
            sim.candidate_pairs(),
            before.contacts,
            after.contacts,
            before.bridges,
            after.bridges
        ),
        command: format!(
            "caking-scene load {} + build(threads {threads}) + Dynamics::run({})",
            path.display(),
            scene.steps
        ),
        load_before,
        load_after,
        repeats: Vec::new(),
    }
    .finish())
}
