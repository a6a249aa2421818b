//! `caking tensile`: the shortcut to the shipped scene `scenes/rev-tensile.toml` (the seed's
//! REV tensile test, seed section 3.2, physics.md section 7). The scene is built into the
//! binary; the options replace its values, the resolved scene is written to
//! `<out>/scene.toml` (so `caking run <out>/scene.toml` repeats the run) and run through the
//! same phases as `caking run`: the same settings give the same bits.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::anyhow;
use caking_atomic::write as write_atomic;
use caking_scene::budget::{budget_runs, BudgetRun, ErrorBudget, Part};
use caking_scene::experiment::RunOutcome;
use caking_scene::file::SceneFile;
use caking_scene::Scene;

use crate::CliError;

/// Arguments of `caking tensile`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example (the seed's reference saturation, 0.64 %): caking tensile --saturation 0.0064 \
                  --particles 1000 --velocity 0.1 --out tensile-out\n\nThe REV is scenes/rev-tensile.toml: \
                  monosized spheres R = 2.285 um, rho = 1500 kg/m^3, a random packing at porosity 0.5, \
                  periodic in x and y, open in z; toroidal bridges within 0.3 R; K_n = 100 N/m, friction \
                  0.3, dt = 2.5e-9 s; layers 2 R thick held while it equilibrates. Writes scene.toml, \
                  tensile.csv, tensile.svg, tensile.json, series.csv, manifest.json and start/peak/failure/end.vtu into --out."
)]
pub struct TensileArgs {
    /// Saturation degree nu = liquid volume / pore volume (the seed: 0.0064 to 0.1283).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "humidity")]
    saturation: Option<f64>,
    /// Relative humidity a_w in (0, 1] instead of a saturation: each bridge gets the toroidal
    /// volume at the Kelvin suction at its gap (the seed's saturations are a_w ~ 0.994-0.9997).
    #[arg(long, allow_hyphen_values = true)]
    humidity: Option<f64>,
    /// Number of particles of the REV (default: the scene's, 1000; the seed: 10000).
    #[arg(long, allow_hyphen_values = true, value_parser = crate::args::spheres)]
    particles: Option<usize>,
    /// Speed of the top layer [m/s] (default: the scene's, 0.1; the seed: 1e-4).
    #[arg(long, allow_hyphen_values = true)]
    velocity: Option<f64>,
    /// Displacement of the top layer at which the test ends, over R (default: the scene's, 1.0).
    #[arg(long, allow_hyphen_values = true)]
    displacement: Option<f64>,
    /// Bridge law (the names of `caking bridge --model`). Default: the exact Young-Laplace
    /// bridge, the most accurate law, which costs what a closed form does per step since
    /// bridges are prepared (the seed's figure 7 uses `toroidal`, the scene's law).
    #[arg(long, default_value = DEFAULT_LAW)]
    law: String,
    /// Seed of the packing (default: the scene's, 1).
    #[arg(long, allow_hyphen_values = true, value_parser = crate::args::seed)]
    seed: Option<u64>,
    /// Worker threads of the simulation, 1 to 1024.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = crate::args::threads)]
    threads: usize,
    /// Output folder.
    #[arg(long, default_value = "tensile-out")]
    out: PathBuf,
    /// No progress bars and no phase reports (the strength line is still printed).
    #[arg(long)]
    quiet: bool,
    /// Replace the files of another run in --out (refused otherwise).
    #[arg(long)]
    force: bool,
    /// Measure the error budget of the strength: after the run, rerun it on other packings,
    /// at half the time step, at half the speed, with twice the particles and with the exact
    /// Young-Laplace bridge (each a run folder under --out/budget/), and write the parts to
    /// budget.json and tensile.json (about 9 times the run's cost with 3 packings).
    #[arg(long)]
    budget: bool,
    /// Packings of the budget's scatter part, the run's own included (2 to 100).
    #[arg(long, default_value_t = 3, requires = "budget", allow_hyphen_values = true, value_parser = crate::args::packings)]
    packings: usize,
    /// Budget runs at once, 1 to 1024 (default: the cores over --threads); the parts do not
    /// depend on it.
    #[arg(long, requires = "budget", allow_hyphen_values = true, value_parser = crate::args::threads)]
    jobs: Option<usize>,
}

/// The law of `caking tensile` when `--law` is not given: the exact bridge (see `--law`).
pub const DEFAULT_LAW: &str = caking_scene::budget::EXACT_LAW;

fn built_in(what: &str) -> CliError {
    CliError::Failure(anyhow!("built-in scene: {what}"))
}

/// The built-in scene ([`caking_scene::seed::rev_tensile`]) with the options applied.
fn scene_value(args: &TensileArgs) -> Result<SceneFile, CliError> {
    let mut f = caking_scene::seed::rev_tensile();
    f.simulation.threads = Some(args.threads);
    let packing = f
        .particles
        .packing
        .as_mut()
        .ok_or_else(|| built_in("no [particles.packing]"))?;
    if let Some(n) = args.particles {
        packing.count = n;
    }
    if let Some(s) = args.seed {
        if i64::try_from(s).is_err() {
            return Err(crate::usage!("--seed {s} is too large: at most {}", i64::MAX));
        }
        packing.seed = s;
    }
    let law: caking_capillary::LawKind = args
        .law
        .parse()
        .map_err(|e| crate::usage!("--law {}: {e}", args.law))?;
    f.capillary
        .as_mut()
        .ok_or_else(|| built_in("no [capillary] table"))?
        .law = law.name().to_string();
    let liquid = f
        .distribute_liquid_mut()
        .ok_or_else(|| built_in("no distribute_liquid phase"))?;
    if let Some(nu) = args.saturation {
        liquid.humidity = None;
        liquid.saturation = Some(nu);
    }
    if let Some(a) = args.humidity {
        liquid.saturation = None;
        liquid.humidity = Some(a);
    }
    let tensile = f.tensile_mut().ok_or_else(|| built_in("no tensile phase"))?;
    if let Some(v) = args.velocity {
        tensile.velocity = v;
    }
    if let Some(d) = args.displacement {
        tensile.displacement_radii = d;
    }
    Ok(f)
}

/// The TOML text of a run folder's `scene.toml`.
fn scene_text(f: &SceneFile) -> Result<String, CliError> {
    let body = f.to_toml().map_err(|e| built_in(&e.to_string()))?;
    Ok(format!(
        "# Written by `caking tensile` from scenes/rev-tensile.toml with its options applied;\n# `caking run` on \
         this file repeats the run.\n{body}"
    ))
}

/// A scene text of `caking tensile`, validated as `out/scene.toml` (nothing is written).
fn lowered(text: &str, out: &Path) -> Result<Scene, CliError> {
    let path = out.join("scene.toml");
    let parsed = caking_scene::parse(&path, text).map_err(|e| crate::usage!("{e}"))?;
    Scene::lower(&path, text, out, parsed).map_err(|e| crate::usage!("{e}"))
}

/// Writes `scene` (whose text is `text`) as `out/scene.toml` and runs it into `out`.
fn run_into(
    scene: &Scene,
    text: &str,
    out: &Path,
    args: &TensileArgs,
    quiet: bool,
) -> Result<RunOutcome, CliError> {
    std::fs::create_dir_all(out)
        .map_err(|e| CliError::Failure(anyhow!("creating {}: {e}", out.display())))?;
    write_atomic(&out.join("scene.toml"), text.as_bytes()).map_err(|e| CliError::Failure(anyhow!(e)))?;
    let options = crate::run::Execute {
        threads: None,
        out,
        quiet,
        restart: None,
        force: args.force,
    };
    crate::run::execute(scene, &options)
}

/// Runs `caking tensile`.
pub fn main(args: TensileArgs) -> Result<(), CliError> {
    match (args.saturation, args.humidity) {
        (Some(nu), None) if !(nu.is_finite() && nu > 0.0 && nu < 1.0) => {
            return Err(crate::usage!("--saturation {nu} is invalid: must be in (0, 1)"))
        }
        (None, Some(a)) if caking_engine::error::require_humidity("--humidity", a).is_err() => {
            return Err(crate::usage!(
                "--humidity {a} is invalid: must be in (0, 1] (a fraction)"
            ))
        }
        (None, None) => return Err(crate::usage!("give --saturation or --humidity")),
        _ => {}
    }
    if let Some(v) = args.velocity.filter(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(crate::usage!("--velocity {v} is invalid: must be positive"));
    }
    if let Some(d) = args.displacement.filter(|d| !(d.is_finite() && *d > 0.0)) {
        return Err(crate::usage!("--displacement {d} is invalid: must be positive"));
    }
    if let Some(n) = args.particles.filter(|&n| n < 50) {
        return Err(crate::usage!(
            "--particles {n} is too few: at least 50 (the box must hold two layers and be twice the pair reach wide)"
        ));
    }
    let t = Instant::now();
    crate::args::check_output_folder("--out", &args.out)?;
    let base = scene_value(&args)?;
    let text = scene_text(&base)?;
    let budget_runs = if args.budget {
        budget_runs(&base, args.packings).map_err(|e| crate::usage!("--budget: {e}"))?
    } else {
        Vec::new()
    };
    // Refused before scene.toml is written, so that another run's folder stays as it is.
    caking_scene::folder::refuse_taken(&args.out, args.force).map_err(crate::run::folder_error)?;
    let scene = lowered(&text, &args.out)?;
    // Every budget run is validated too before anything runs.
    let mut budget = Vec::new();
    for run in budget_runs {
        let out = args.out.join("budget").join(&run.name);
        caking_scene::folder::refuse_taken(&out, args.force).map_err(crate::run::folder_error)?;
        let text = scene_text(&run.scene)?;
        budget.push((lowered(&text, &out)?, text, out, run));
    }
    let outcome = run_into(&scene, &text, &args.out, &args, args.quiet)?;
    let curve = outcome
        .tensile
        .as_ref()
        .map(|t| &t.curve)
        .ok_or_else(|| built_in("no tensile phase ran"))?;
    let pk = curve.peak_sample();
    let liquid = match (args.saturation, args.humidity) {
        (Some(nu), _) => format!("saturation {nu}"),
        (_, Some(a)) => format!("humidity {a}"),
        _ => unreachable!("checked above"),
    };
    crate::args::print(&format!(
        "strength {:.6e} Pa at displacement {:.4} R ({liquid}, {} particles, {} m/s); k = {:.3}, mean bridge force \
         {:.4e} N; {} steps, {:.1} s; curve: {}\n",
        curve.strength,
        pk.displacement_ratio,
        outcome.state.layers.as_ref().map_or(0, |l| l.role.len()),
        curve.velocity,
        pk.coordination,
        pk.mean_bridge_force,
        curve.steps,
        t.elapsed().as_secs_f64(),
        args.out.join("tensile.csv").display()
    ))?;
    if args.budget {
        let budget = measure_budget(&args, &budget, curve.strength)?;
        crate::args::print(&format!(
            "error budget: {} ({})\n",
            budget.line(),
            args.out.join("budget.json").display()
        ))?;
    }
    Ok(())
}

/// Runs `runs` on `--jobs` workers, the costliest first; each run's strength, or its error,
/// or `None` where it did not start (after a failure), in the runs' order.
fn run_budget(args: &TensileArgs, runs: &[Prepared]) -> Vec<Option<Result<f64, CliError>>> {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let jobs = args
        .jobs
        .unwrap_or(cores / args.threads)
        .clamp(1, runs.len().max(1));
    // The costliest start first (twice the particles, half the step or speed: about twice a
    // run), so that the last run to start is a short one.
    let mut order: Vec<usize> = (0..runs.len()).collect();
    let doubled = |k: &usize| matches!(runs[*k].3.part, Part::Size | Part::TimeStep | Part::Speed);
    order.sort_by_key(|k| !doubled(k));
    let (next, failed) = (AtomicUsize::new(0), AtomicBool::new(false));
    let results: std::sync::Mutex<Vec<Option<Result<f64, CliError>>>> =
        std::sync::Mutex::new((0..runs.len()).map(|_| None).collect());
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                if failed.load(Ordering::SeqCst) {
                    return;
                }
                let Some(&k) = order.get(next.fetch_add(1, Ordering::SeqCst)) else {
                    return;
                };
                let (scene, text, out, run) = &runs[k];
                if !args.quiet {
                    eprintln!(
                        "error budget: run {} of {} started: {}",
                        k + 1,
                        runs.len(),
                        run.name
                    );
                }
                let t = Instant::now();
                let result = run_into(scene, text, out, args, true).and_then(|o| {
                    o.tensile
                        .map(|t| t.curve.strength)
                        .ok_or_else(|| built_in("no tensile phase ran"))
                });
                match &result {
                    Ok(s) if !args.quiet => eprintln!(
                        "error budget: run {} of {} done: {} gives {s:.4e} Pa in {:.1} s",
                        k + 1,
                        runs.len(),
                        run.name,
                        t.elapsed().as_secs_f64()
                    ),
                    Ok(_) => {}
                    Err(_) => failed.store(true, Ordering::SeqCst),
                }
                results.lock().expect("no budget worker panics")[k] = Some(result);
            });
        }
    });
    results.into_inner().expect("no budget worker panics")
}

/// A budget run ready to go: its scene, text, folder and what it measures.
type Prepared = (Scene, String, PathBuf, BudgetRun);

/// Runs the budget's runs into their folders (`--out/budget/<name>`), `--jobs` at once,
/// and writes the budget to `budget.json` and into `tensile.json` (as `budget`). A failed run
/// stops the start of others; the first failure in the budget's order is the error.
fn measure_budget(args: &TensileArgs, runs: &[Prepared], strength: f64) -> Result<ErrorBudget, CliError> {
    // A run left `None` did not start because an earlier one failed; the first failure in
    // the budget's order is the error.
    let mut strengths = Vec::new();
    for (result, (_, _, _, run)) in run_budget(args, runs).into_iter().zip(runs) {
        match result {
            Some(Ok(s)) => strengths.push((run, s)),
            Some(Err(e)) => return Err(e),
            None => {}
        }
    }
    if strengths.len() < runs.len() {
        return Err(built_in("a budget run did not start although none failed"));
    }
    let budget = ErrorBudget::from_runs(strength, &strengths).map_err(|e| CliError::Failure(anyhow!(e)))?;
    let text = serde_json::to_string_pretty(&budget).map_err(|e| CliError::Failure(anyhow!(e)))?;
    write_atomic(&args.out.join("budget.json"), text.as_bytes())
        .map_err(|e| CliError::Failure(anyhow!(e)))?;
    let summary_path = args.out.join("tensile.json");
    let summary = std::fs::read_to_string(&summary_path)
        .map_err(|e| CliError::Failure(anyhow!("reading {}: {e}", summary_path.display())))?;
    let mut value: serde_json::Value = serde_json::from_str(&summary)
        .map_err(|e| CliError::Failure(anyhow!("{}: {e}", summary_path.display())))?;
    value["budget"] = serde_json::to_value(&budget).map_err(|e| CliError::Failure(anyhow!(e)))?;
    let text = serde_json::to_string_pretty(&value).map_err(|e| CliError::Failure(anyhow!(e)))?;
    write_atomic(&summary_path, text.as_bytes()).map_err(|e| CliError::Failure(anyhow!(e)))?;
    Ok(budget)
}
