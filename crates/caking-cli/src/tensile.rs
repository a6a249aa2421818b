//! `caking tensile`: the shortcut to the shipped scene `scenes/rev-tensile.toml` (the seed's
//! REV tensile test, seed section 3.2, physics.md section 7). The scene is built into the
//! binary; the options replace its values, the resolved scene is written to
//! `<out>/scene.toml` (so `caking run <out>/scene.toml` repeats the run) and run through the
//! same phases as `caking run`: the same settings give the same bits.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::anyhow;
use caking_atomic::write as write_atomic;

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
}

/// The built-in scene ([`caking_scene::seed::rev_tensile`]) with the options applied, as
/// the TOML text of `<out>/scene.toml`.
fn scene_text(args: &TensileArgs) -> Result<String, CliError> {
    let built_in = |what: &str| CliError::Failure(anyhow!("built-in scene: {what}"));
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
    let body = f.to_toml().map_err(|e| built_in(&e.to_string()))?;
    Ok(format!(
        "# Written by `caking tensile` from scenes/rev-tensile.toml with its options applied;\n# `caking run` on \
         this file repeats the run.\n{body}"
    ))
}

/// Runs `caking tensile`.
pub fn main(args: TensileArgs) -> Result<(), CliError> {
    match (args.saturation, args.humidity) {
        (Some(nu), None) if !(nu.is_finite() && nu > 0.0 && nu < 1.0) => {
            return Err(crate::usage!("--saturation {nu} is invalid: must be in (0, 1)"))
        }
        (None, Some(a)) if !(a.is_finite() && a > 0.0 && a <= 1.0) => {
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
    let text = scene_text(&args)?;
    // Refused before scene.toml is written, so that another run's folder stays as it is.
    crate::folder::refuse_taken(&args.out, args.force)?;
    // The scene is validated before the folder is made: bad input leaves nothing behind.
    let path = args.out.join("scene.toml");
    let parsed = caking_scene::parse(&path, &text).map_err(|e| crate::usage!("{e}"))?;
    let scene =
        caking_scene::Scene::lower(&path, &text, &args.out, parsed).map_err(|e| crate::usage!("{e}"))?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Failure(anyhow!("creating {}: {e}", args.out.display())))?;
    write_atomic(&path, text.as_bytes()).map_err(|e| CliError::Failure(anyhow!(e)))?;
    let options = crate::run::Execute {
        threads: None,
        out: &args.out,
        quiet: args.quiet,
        restart: None,
        force: args.force,
    };
    let outcome = crate::run::execute(&scene, &options)?;
    let curve = outcome
        .tensile
        .map(|t| t.curve)
        .ok_or_else(|| CliError::Failure(anyhow!("built-in scene: no tensile phase ran")))?;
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
    ))
}
