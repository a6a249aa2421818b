//! `caking run` and `caking check`: load a scene file, print its resolved schedule, run it
//! with CSV series and VTK snapshots.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;
use caking_engine::{Dynamics, Motion};
use caking_scene::experiment::{RunError, RunOutcome};
use caking_scene::folder::FolderError;
use caking_scene::{Scene, SceneError};

use crate::phases::Shown;
use crate::CliError;

/// Arguments of `caking run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// Worker threads (overrides the scene's `simulation.threads`), 1 to 1024.
    #[arg(long, allow_hyphen_values = true, value_parser = crate::args::threads)]
    pub threads: Option<usize>,
    /// Output folder (default: `out/<scene name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar and no summary.
    #[arg(long)]
    pub quiet: bool,
    /// Continue from a checkpoint written by this scene (`checkpoint.txt`): a run killed
    /// or interrupted resumes with the same bits, appending to its series.
    #[arg(long)]
    pub restart: Option<PathBuf>,
    /// Replace the files of another run in the output folder (refused otherwise).
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `caking check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
}

fn scene_error(e: SceneError) -> CliError {
    CliError::Usage(anyhow!("{e}"))
}

fn load(path: &std::path::Path, threads: Option<usize>) -> Result<(Scene, Box<dyn Dynamics>), CliError> {
    let scene = caking_scene::load(path).map_err(scene_error)?;
    let sim = scene.build(threads).map_err(scene_error)?;
    Ok((scene, sim))
}

/// The schedule line `a -> b -> ... -> observe(csv, vtk)`.
fn schedule_line(scene: &Scene, sim: &dyn Dynamics) -> String {
    let mut s = sim.schedule();
    s.push(format!("observe({})", scene.observers().join(", ")));
    s.join(" -> ")
}

fn warn_dt(sim: &dyn Dynamics) {
    if let Some(w) = caking_scene::folder::dt_warning(sim) {
        eprintln!("warning: {w}");
    }
}

/// Runs `caking check`.
pub fn check_main(args: CheckArgs) -> Result<(), CliError> {
    let (scene, sim) = load(&args.scene, None)?;
    let c = sim.time_step_check();
    let (range, skin) = sim.neighbour_range();
    let p = sim.particles();
    let kinematic = p
        .motion
        .iter()
        .filter(|m| matches!(m, Motion::Kinematic { .. }))
        .count();
    let r_max = p.max_radius();
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(out, "scene: {}", args.scene.display());
    let _ = writeln!(out, "schedule: {}", schedule_line(&scene, sim.as_ref()));
    let _ = writeln!(out, "dt: {:.4e} s", c.dt);
    let _ = writeln!(
        out,
        "critical dt: {:.4e} s (dt = {:.3} of it)",
        c.critical,
        c.dt / c.critical
    );
    let _ = writeln!(
        out,
        "neighbour range: {:.4e} m ({:.3} R_max) + skin {:.4e} m ({:.3} R_max)",
        range,
        range / r_max,
        skin,
        skin / r_max
    );
    let _ = writeln!(
        out,
        "particles: {} ({} free, {} kinematic)",
        p.len(),
        p.len() - kinematic,
        kinematic
    );
    if let Some(file) = &scene.particle_file {
        let _ = writeln!(out, "particle file: {file}");
    }
    let _ = writeln!(out, "candidate pairs: {}", sim.candidate_pairs());
    let o = sim.observe();
    let _ = writeln!(out, "contacts: {}", o.contacts);
    let _ = writeln!(
        out,
        "bridges: {} (liquid {:.4e} m^3)",
        o.bridges, o.liquid_in_bridges
    );
    let rupture = sim.bridges().iter().map(|b| b.rupture_gap).fold(0.0, f64::max);
    if o.bridges > 0 && !rupture.is_finite() {
        let _ = writeln!(
        out,"bridge rupture gap: none fixed (a bridge breaks where its law has none: at constant suction, where no bridge of that suction exists)");
    } else if o.bridges > 0 {
        let _ = writeln!(
        out,
            "bridge rupture gap: up to {:.4e} m ({:.3} R_max; bridges live in their own list: no search range)",
            rupture,
            rupture / r_max
        );
    }
    let _ = writeln!(out, "walls: {}", sim.walls().len());
    if scene.phases.is_empty() {
        let _ = writeln!(
            out,
            "steps: {} ({:.4e} s simulated)",
            scene.steps,
            scene.steps as f64 * c.dt
        );
    } else {
        if scene.liquid_from_phase() {
            let _ = writeln!(
                out,
                "liquid: given by the distribute_liquid phase (no bridges before it)"
            );
        }
        let _ = writeln!(out, "phases:");
        for (k, phase) in scene.phases.iter().enumerate() {
            let _ = writeln!(out, "  {}. {phase}", k + 1);
        }
    }
    warn_dt(sim.as_ref());
    crate::args::print(&out)
}

/// Runs `caking run`.
pub fn run_main(args: RunArgs) -> Result<(), CliError> {
    let scene = caking_scene::load(&args.scene).map_err(scene_error)?;
    let stem = args
        .scene
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&stem));
    crate::args::check_output_folder("--out", &out)?;
    let options = Execute {
        threads: args.threads,
        out: &out,
        quiet: args.quiet,
        restart: args.restart.as_deref(),
        force: args.force,
    };
    let outcome = execute(&scene, &options)?;
    if let (Some(t), false) = (&outcome.tensile, args.quiet) {
        let c = &t.curve;
        let pk = c.peak_sample();
        crate::args::print(&format!(
            "strength {:.6e} Pa at displacement {:.4} R; k = {:.3}, mean bridge force {:.4e} N; curve: {}\n",
            c.strength,
            pk.displacement_ratio,
            pk.coordination,
            pk.mean_bridge_force,
            out.join("tensile.csv").display()
        ))?;
    }
    Ok(())
}

/// How [`execute`] runs a scene.
pub struct Execute<'a> {
    /// Worker threads (overriding the scene's).
    pub threads: Option<usize>,
    /// The run folder.
    pub out: &'a Path,
    /// No progress bars, reports or summary.
    pub quiet: bool,
    /// Resume from this checkpoint.
    pub restart: Option<&'a Path>,
    /// Replace another run's files in the folder.
    pub force: bool,
}

/// The command line's error for a run folder's.
pub fn folder_error(e: FolderError) -> CliError {
    match e {
        FolderError::Usage(m) => CliError::Usage(anyhow!(m)),
        FolderError::Failure(m) => CliError::Failure(anyhow!(m)),
    }
}

/// Runs `scene` into its run folder through the library's experiment runner and run-folder
/// writer, with the CLI's progress bars; SIGINT and SIGTERM stop it after a checkpoint.
pub fn execute(scene: &Scene, o: &Execute) -> Result<RunOutcome, CliError> {
    let lib = caking_scene::folder::Execute {
        threads: o.threads,
        out: o.out,
        restart: o.restart,
        force: o.force,
    };
    let (mut experiment, mut files) =
        caking_scene::folder::open(scene, &lib, crate::phases::stop_flag()?).map_err(folder_error)?;
    if !o.quiet {
        println!(
            "schedule: {}",
            schedule_line(scene, experiment.sim().as_dynamics())
        );
    }
    warn_dt(experiment.sim().as_dynamics());
    let start = Instant::now();
    let first = experiment.sim().step();
    let first_builds = experiment.sim().as_dynamics().neighbour_builds();
    let result = experiment.run(&mut Shown::new(&mut files, o.quiet));
    let step = experiment.sim().step();
    match files.finish(result, step).map_err(folder_error)? {
        Ok(outcome) => {
            if !o.quiet {
                let secs = start.elapsed().as_secs_f64();
                let n = experiment.sim().particles().len() as f64;
                let builds = experiment.sim().as_dynamics().neighbour_builds() - first_builds;
                println!(
                    "done: {} steps of {} particles in {:.2} s ({:.3e} particle-steps/s, {} thread(s)); {} \
                     neighbour-list builds; output in {}",
                    step - first,
                    n,
                    secs,
                    n * (step - first) as f64 / secs.max(1e-9),
                    o.threads.unwrap_or(scene.settings.threads),
                    builds,
                    o.out.display()
                );
            }
            Ok(outcome)
        }
        Err(RunError::Stopped { step, phase, kind }) => {
            let ck = o.out.join("checkpoint.txt");
            Err(CliError::Interrupted(anyhow!(
                "interrupted by a signal at step {step} (phase {phase}, {kind}): checkpoint written to {}; resume \
                 with: caking run {} --out {} --restart {}",
                ck.display(),
                scene.path.display(),
                o.out.display(),
                ck.display()
            )))
        }
        Err(e) => Err(folder_error(caking_scene::folder::run_error(e))),
    }
}
