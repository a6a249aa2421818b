//! The caking side of the benchmark: the REV packing (caking-packing) and its exports, the
//! scene files written to `target/bench/` (the seed's REV scene value with the bench's
//! numbers, which `caking run` reruns), and the timed runs through caking-scene's
//! experiment runner, the path `caking run` takes.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, ensure, Context, Result};
use caking_packing::{pack, PackRequest, SizeDistribution};
use caking_scene::experiment::{Experiment, Quiet};
use caking_scene::file::{DomainTable, FrictionTable, OutputTable, ParticlesTable, SceneFile};
use serde::Serialize;

use super::{loadavg, BenchScene, Measurement};

/// What the caking runs are, for the report's notes.
pub const NOTE: &str = "caking: scene files target/bench/caking_<law>.toml (rerun them with `caking run`) \
    loaded by caking-scene and run by its experiment runner, timed around Experiment::run (the scene's plain \
    steps, nothing observed) after construction (neighbour list, bridge formation and first forces excluded); \
    washino = LIGGGHTS's closed form, toroidal = the seed's law, young-laplace = the exact bridge, tabulated = \
    its table: every bridge prepared once when it forms (all bridges of the REV share one volume, so one \
    prepared form; toroidal and young-laplace: an interpolant within 1e-6 of the law), then one short \
    evaluation per bridge per step; dry and dry-frictionless drop the capillary stage (and friction) to show \
    the cost of each stage; their neighbour range is the skin only, so they hold fewer candidate pairs";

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
        .write_liggghts(&files.liggghts, scene.density, caking_packing::io::Units::Cgs)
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

/// Whether `law` names a run with a capillary stage (not `dry` or `dry-frictionless`).
fn wet(law: &str) -> bool {
    law != "dry" && law != "dry-frictionless"
}

/// The scene of one caking run: the seed's REV ([`caking_scene::seed::rev_tensile`]) with
/// what the bench varies: the particles from the packing CSV `csv_name` (periodic in x, y
/// and z), the bench's time step, steps and skin, its contact, friction and capillary
/// numbers (every one from `scene`, the numbers the peers get), a fixed volume per bridge
/// and plain steps instead of the seed's phases, one series chunk (`[output] csv_every` =
/// the steps: the runner steps them in one call). `law` is a caking-capillary law name,
/// `dry` (no capillary stage) or `dry-frictionless` (no friction either).
pub fn scene_file(scene: &BenchScene, csv_name: &str, law: &str) -> SceneFile {
    let mut f = caking_scene::seed::rev_tensile();
    f.simulation.dt = scene.dt;
    f.simulation.steps = Some(scene.steps);
    f.simulation.skin = Some(scene.skin());
    f.domain = DomainTable {
        min: None,
        max: None,
        periodic: Some([true; 3]),
    };
    f.particles = ParticlesTable {
        density: scene.density,
        spheres: None,
        file: Some(csv_name.to_string()),
        format: None,
        units: None,
        lattice: None,
        packing: None,
    };
    f.contact.model = "linear".into();
    f.contact.stiffness = Some(scene.stiffness);
    f.contact.damping_ratio = Some(scene.damping_ratio);
    f.friction = (law != "dry-frictionless").then_some(FrictionTable {
        coefficient: scene.friction,
        stiffness_ratio: Some(scene.tangential_stiffness_ratio),
        damping_ratio: Some(scene.tangential_damping_ratio),
    });
    f.capillary = match f.capillary.take() {
        Some(mut c) if wet(law) => {
            c.law = law.to_string();
            c.formation = Some("condensation".into());
            c.cutoff_ratio = Some(scene.cutoff_ratio);
            c.surface_tension = Some(scene.surface_tension);
            c.volume = Some(scene.bridge_volume());
            c.saturation = None;
            c.humidity = None;
            Some(c)
        }
        _ => None,
    };
    f.output = Some(OutputTable {
        csv_every: Some(scene.steps),
        vtk_every: None,
        checkpoint_every: None,
    });
    f.phases.clear();
    f
}

/// Writes the scene file of `law` as `out/caking_<law>.toml` (the file `caking run`
/// reruns), its particles the packing CSV of `files`.
pub fn write_scene(scene: &BenchScene, out: &Path, files: &PackingFiles, law: &str) -> Result<PathBuf> {
    let path = out.join(format!("caking_{law}.toml"));
    let csv_name = files
        .csv
        .file_name()
        .context("packing CSV has no file name")?
        .to_string_lossy()
        .into_owned();
    let body = scene_file(scene, &csv_name, law)
        .to_toml()
        .with_context(|| format!("the scene of {law} cannot be written as TOML"))?;
    let text = format!(
        "# cargo xtask bench: the seed's REV (caking-packing, {} spheres), {law}, timed.\n{body}",
        scene.count
    );
    std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}

/// Writes the scene file for `law`, loads it as `caking run` does, builds its experiment
/// with `threads` threads and times the experiment's run (its plain steps; nothing observed).
pub fn run(
    scene: &BenchScene,
    out: &Path,
    files: &PackingFiles,
    law: &str,
    threads: usize,
) -> Result<Measurement> {
    let path = write_scene(scene, out, files, law)?;
    let total = Instant::now();
    let loaded = caking_scene::load(&path).map_err(|e| anyhow!("{e}"))?;
    let mut experiment = Experiment::new(&loaded, Some(threads)).map_err(|e| anyhow!("{e}"))?;
    let check = experiment.sim().time_step_check();
    let before = experiment.sim().observe();
    let pairs = experiment.sim().candidate_pairs();
    let load_before = loadavg();
    let cpu = super::process_cpu_seconds();
    let t = Instant::now();
    let outcome = experiment
        .run(&mut Quiet)
        .map_err(|e| anyhow!("caking {law}, {threads} thread(s): {e}"))?;
    let seconds = t.elapsed().as_secs_f64();
    let cpu_seconds = super::process_cpu_seconds() - cpu;
    let load_after = loadavg();
    ensure!(
        outcome.steps == scene.steps,
        "caking {law}: the scene ran {} steps, the bench asked for {}",
        outcome.steps,
        scene.steps
    );
    let sim = experiment.sim();
    let after = sim.observe();
    let wet = wet(law);
    Ok(Measurement {
        code: "caking".into(),
        law: law.into(),
        threads,
        steps: scene.steps,
        particles: sim.particles().len(),
        seconds,
        total_seconds: total.elapsed().as_secs_f64(),
        cpu_seconds,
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
            "caking-scene load {} + Experiment::new(threads {threads}) + Experiment::run ({} steps)",
            path.display(),
            scene.steps
        ),
        load_before,
        load_after,
        ..Measurement::default()
    }
    .finish())
}

/// The host's two-core capacity: two one-thread copies of the `law` run at once, each
/// loaded and built in its own thread, both started at one barrier; each copy's stepping
/// time is its own, the combined rate 2 N steps over the slower copy's time. Against the
/// one-thread run of the same law this is what two cores of the host give an
/// embarrassingly parallel caking job at that moment (the ceiling of a two-thread run's
/// speed-up, the memory and cache shared as in the two-thread run), so the speed-up column
/// can be read against the host, not only against 2.
pub fn run_two_copies(
    scene: &BenchScene,
    out: &Path,
    files: &PackingFiles,
    law: &str,
) -> Result<Measurement> {
    let path = write_scene(scene, out, files, law)?;
    let loaded = caking_scene::load(&path).map_err(|e| anyhow!("{e}"))?;
    let start = std::sync::Barrier::new(2);
    let load_before = loadavg();
    let total = Instant::now();
    let cpu = super::process_cpu_seconds();
    let copies: Vec<Result<(f64, u64, usize)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..2)
            .map(|_| {
                scope.spawn(|| -> Result<(f64, u64, usize)> {
                    let built = Experiment::new(&loaded, Some(1)).map_err(|e| anyhow!("{e}"));
                    // Both copies reach the barrier, built or not, so neither waits forever.
                    start.wait();
                    let mut experiment = built?;
                    let t = Instant::now();
                    let outcome = experiment
                        .run(&mut Quiet)
                        .map_err(|e| anyhow!("caking {law}, one of two copies: {e}"))?;
                    Ok((
                        t.elapsed().as_secs_f64(),
                        outcome.steps,
                        experiment.sim().particles().len(),
                    ))
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(anyhow!("a copy of {law} panicked")))
            })
            .collect()
    });
    let cpu_seconds = super::process_cpu_seconds() - cpu;
    let copies = copies.into_iter().collect::<Result<Vec<_>>>()?;
    for &(_, steps, _) in &copies {
        ensure!(
            steps == scene.steps,
            "caking {law} (two copies): a copy ran {steps} steps, the bench asked for {}",
            scene.steps
        );
    }
    let seconds = copies.iter().map(|c| c.0).fold(0.0, f64::max);
    Ok(Measurement {
        code: TWO_COPIES.into(),
        law: law.into(),
        threads: 2,
        steps: scene.steps,
        // Two copies' particles, so that the rate is the pair's combined one.
        particles: 2 * copies[0].2,
        seconds,
        total_seconds: total.elapsed().as_secs_f64(),
        cpu_seconds,
        bridges_start: None,
        bridges_end: None,
        detail: format!(
            "two one-thread copies at once: {:.3} s and {:.3} s of stepping",
            copies[0].0, copies[1].0
        ),
        command: format!(
            "two threads, each: caking-scene load {} + Experiment::new(threads 1) + Experiment::run ({} steps), started together",
            path.display(),
            scene.steps
        ),
        load_before,
        load_after: loadavg(),
        ..Measurement::default()
    }
    .finish())
}

/// The code name of [`run_two_copies`]'s row.
pub const TWO_COPIES: &str = "2 copies";

#[cfg(test)]
mod tests {
    use caking_capillary::LawKind;
    use caking_engine::{Formation, VolumeRule};
    use caking_scene::{ContactChoice, WetRule};

    use super::*;

    /// A 40-sphere bench of 30 steps, its packing files in a temporary folder.
    fn small_bench() -> (tempfile::TempDir, BenchScene, PackingFiles) {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let b = BenchScene {
            count: 40,
            steps: 30,
            ..BenchScene::default()
        };
        let files = make_packing(&b, dir.path()).expect("packing");
        (dir, b, files)
    }

    /// The host check runs the scene twice, each copy all its steps, and reports the pair's
    /// combined work over the slower copy's time.
    #[test]
    fn two_copies_run_the_whole_scene_each() {
        let (dir, b, files) = small_bench();
        let m = run_two_copies(&b, dir.path(), &files, "toroidal").expect("two copies");
        assert_eq!(
            (m.code.as_str(), m.law.as_str(), m.threads, m.steps, m.particles),
            (TWO_COPIES, "toroidal", 2, 30, 80)
        );
        assert!(m.seconds > 0.0 && m.seconds <= m.total_seconds);
        assert_eq!(m.particle_steps_per_s, 80.0 * 30.0 / m.seconds);
    }

    /// Every run's scene file, written as the bench writes it, loads through caking-scene as
    /// `caking run` loads it, to the bench scene's numbers (the ones the peers receive): the
    /// particles of the packing file, periodic in x, y, z; the step, steps and skin; the
    /// contact, friction and capillary numbers; plain steps in one series chunk.
    #[test]
    fn the_written_scene_files_lower_to_the_bench_scenes_numbers() {
        let (dir, b, files) = small_bench();
        for law in [
            "washino",
            "toroidal",
            "young-laplace",
            "tabulated",
            "dry",
            "dry-frictionless",
        ] {
            let path = write_scene(&b, dir.path(), &files, law).expect("written");
            assert_eq!(path, dir.path().join(format!("caking_{law}.toml")));
            let s = caking_scene::load(&path).unwrap_or_else(|e| panic!("{law}: {e}"));
            assert_eq!(s.settings.dt, b.dt, "{law}");
            assert_eq!(s.steps, b.steps, "{law}");
            assert!(s.phases.is_empty(), "{law}");
            assert_eq!(s.csv_every, b.steps, "{law}");
            assert_eq!(s.settings.skin, Some(b.skin()), "{law}");
            assert_eq!(s.domain.periodic(), [true; 3], "{law}");
            assert_eq!(s.domain.min.to_array(), files.box_min, "{law}");
            assert_eq!(s.domain.max.to_array(), files.box_max, "{law}");
            assert_eq!(s.spheres.len(), b.count, "{law}");
            assert!(s
                .spheres
                .iter()
                .all(|p| p.radius == b.radius && p.density == b.density));
            let ContactChoice::Linear(contact) = s.contact else {
                panic!("{law}: not the linear contact");
            };
            assert_eq!(
                (contact.stiffness, contact.damping_ratio),
                (b.stiffness, b.damping_ratio)
            );
            match s.friction {
                None => assert_eq!(law, "dry-frictionless"),
                Some(c) => {
                    assert_ne!(law, "dry-frictionless");
                    assert_eq!(
                        (c.friction, c.stiffness_ratio, c.damping_ratio),
                        (
                            b.friction,
                            b.tangential_stiffness_ratio,
                            b.tangential_damping_ratio
                        )
                    );
                }
            }
            match s.wet {
                None => assert!(!wet(law), "{law} has no capillary stage"),
                Some(w) => {
                    assert!(wet(law));
                    assert_eq!(w.law, law.parse::<LawKind>().expect("a law name"));
                    let WetRule::Volume(p, _) = w.rule else {
                        panic!("{law}: not a fixed volume per bridge");
                    };
                    assert_eq!(p.volume, VolumeRule::PerBridge(b.bridge_volume()));
                    assert_eq!(p.surface_tension, b.surface_tension);
                    assert_eq!(p.contact_angle, 0.0);
                    assert_eq!(
                        p.formation,
                        Formation::Condensation {
                            cutoff_ratio: b.cutoff_ratio
                        }
                    );
                }
            }
        }
    }
}
