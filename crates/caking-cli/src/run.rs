//! `caking run` and `caking check`: load a scene file, print its resolved schedule, run it
//! with CSV series and VTK snapshots.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::anyhow;
use caking_engine::{Dynamics, Motion};
use caking_scene::{Scene, SceneError};

use crate::CliError;

/// Arguments of `caking run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// Worker threads (overrides the scene's `simulation.threads`).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder (default: `out/<scene name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar and no summary.
    #[arg(long)]
    pub quiet: bool,
    /// Continue from a checkpoint written by this scene (`checkpoint.txt`).
    #[arg(long)]
    pub restart: Option<PathBuf>,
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
    if threads == Some(0) {
        return Err(crate::usage!("--threads must be at least 1"));
    }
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
    let c = sim.time_step_check();
    if c.warning {
        eprintln!(
            "warning: dt = {:.3e} s is {:.2} of the critical time step {:.3e} s (more than {}): contacts are \
             resolved with few steps",
            c.dt,
            c.dt / c.critical,
            c.critical,
            caking_engine::sim::DT_WARNING_FRACTION
        );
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
    println!("scene: {}", args.scene.display());
    println!("schedule: {}", schedule_line(&scene, sim.as_ref()));
    println!("dt: {:.4e} s", c.dt);
    println!(
        "critical dt: {:.4e} s (dt = {:.3} of it)",
        c.critical,
        c.dt / c.critical
    );
    println!(
        "neighbour range: {:.4e} m ({:.3} R_max) + skin {:.4e} m ({:.3} R_max)",
        range,
        range / r_max,
        skin,
        skin / r_max
    );
    println!(
        "particles: {} ({} free, {} kinematic)",
        p.len(),
        p.len() - kinematic,
        kinematic
    );
    println!("candidate pairs: {}", sim.candidate_pairs());
    let o = sim.observe();
    println!("contacts: {}", o.contacts);
    println!("bridges: {} (liquid {:.4e} m^3)", o.bridges, o.liquid_in_bridges);
    let rupture = sim.bridges().iter().map(|b| b.rupture_gap).fold(0.0, f64::max);
    if o.bridges > 0 && !rupture.is_finite() {
        println!("bridge rupture gap: none fixed (a bridge breaks where its law has none: at constant suction, where no bridge of that suction exists)");
    } else if o.bridges > 0 {
        println!(
            "bridge rupture gap: up to {:.4e} m ({:.3} R_max; bridges live in their own list: no search range)",
            rupture,
            rupture / r_max
        );
    }
    println!("walls: {}", sim.walls().len());
    if scene.phases.is_empty() {
        println!(
            "steps: {} ({:.4e} s simulated)",
            scene.steps,
            scene.steps as f64 * c.dt
        );
    } else {
        if scene.liquid_from_phase() {
            println!("liquid: given by the distribute_liquid phase (no bridges before it)");
        }
        println!("phases:");
        for (k, phase) in scene.phases.iter().enumerate() {
            println!("  {}. {phase}", k + 1);
        }
    }
    warn_dt(sim.as_ref());
    Ok(())
}

/// Runs `caking run`.
pub fn run_main(args: RunArgs) -> Result<(), CliError> {
    let scene = caking_scene::load(&args.scene).map_err(scene_error)?;
    if args.threads == Some(0) {
        return Err(crate::usage!("--threads must be at least 1"));
    }
    let mut sim = scene.build_protocol(args.threads).map_err(scene_error)?;
    if let Some(r) = &args.restart {
        if !scene.phases.is_empty() {
            return Err(crate::usage!(
                "--restart {}: only for scenes without [[phase]] tables (a checkpoint does not record the phase)",
                r.display()
            ));
        }
        let text =
            std::fs::read_to_string(r).map_err(|e| crate::usage!("cannot read {}: {e}", r.display()))?;
        sim.restore(&text)
            .map_err(|e| crate::usage!("{}: {e}", r.display()))?;
    }
    let stem = args
        .scene
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scene".into());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&stem));
    std::fs::create_dir_all(&out).map_err(|e| anyhow!("cannot create {}: {e}", out.display()))?;
    if !args.quiet {
        println!("schedule: {}", schedule_line(&scene, sim.as_dynamics()));
    }
    warn_dt(sim.as_dynamics());
    let start = Instant::now();
    let first = sim.step();
    if scene.phases.is_empty() {
        let mut series = crate::phases::Series::start(&out, sim.as_dynamics())?;
        let cadence = crate::phases::Cadence {
            csv_every: scene.csv_every,
            vtk_every: scene.vtk_every,
            checkpoint_every: scene.checkpoint_every,
        };
        crate::phases::run_steps(sim.as_mut(), scene.steps, &cadence, &mut series, &out, args.quiet)?;
    } else {
        let outcome = crate::phases::run_phases(&scene, sim.as_mut(), &out, args.quiet)?;
        if let (Some(c), false) = (&outcome.curve, args.quiet) {
            let pk = c.peak_sample();
            println!(
                "strength {:.6e} Pa at displacement {:.4} R; k = {:.3}, mean bridge force {:.4e} N; curve: {}",
                c.strength,
                pk.displacement_ratio,
                pk.coordination,
                pk.mean_bridge_force,
                out.join("tensile.csv").display()
            );
        }
    }
    let secs = start.elapsed().as_secs_f64();
    if !args.quiet {
        let n = sim.particles().len() as f64;
        let steps = sim.step() - first;
        println!(
            "done: {} steps of {} particles in {:.2} s ({:.3e} particle-steps/s, {} thread(s)); output in {}",
            steps,
            n,
            secs,
            n * steps as f64 / secs.max(1e-9),
            args.threads.unwrap_or(scene.settings.threads),
            out.display()
        );
    }
    Ok(())
}
