//! `caking tensile`: the seed's REV tensile test at a saturation (seed section 3.2,
//! physics.md section 7): packs the REV, spreads the liquid, equilibrates, pulls the top
//! layer, writes the curve as CSV and prints the strength.

use std::io::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{anyhow, Context};
use caking_engine::protocol::{
    distribute_liquid, equilibrate, seed_rev, tensile, EquilibrateOptions, Layers, SeedRevParams,
    TensileOptions,
};
use caking_engine::{Domain, Vec3};
use caking_packing::{pack, PackRequest, SizeDistribution};

use crate::CliError;

/// The seed's particle radius [m].
const RADIUS: f64 = 2.285e-6;
/// The seed's porosity.
const POROSITY: f64 = 0.5;

/// Arguments of `caking tensile`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example (the seed's reference saturation, 0.64 %): caking tensile --saturation 0.0064 \
                  --particles 1000 --velocity 0.1 --out tensile-out\n\nThe REV: monosized spheres R = \
                  2.285 um, rho = 1500 kg/m^3, porosity 0.5, periodic in x and y, open in z; toroidal \
                  bridges within 0.3 R; K_n = 100 N/m, friction 0.3, dt = 2.5e-9 s."
)]
pub struct TensileArgs {
    /// Saturation degree nu = liquid volume / pore volume (the seed: 0.0064 to 0.1283).
    #[arg(long, allow_hyphen_values = true)]
    saturation: f64,
    /// Number of particles of the REV (the seed: 10000).
    #[arg(long, default_value_t = 1000)]
    particles: usize,
    /// Speed of the top layer [m/s] (the seed: 1e-4; faster is quasi-static up to ~0.1 m/s
    /// on 1 000 particles, see the validation report).
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    velocity: f64,
    /// Displacement of the top layer at which the test ends, over R.
    #[arg(long, default_value_t = 0.6, allow_hyphen_values = true)]
    displacement: f64,
    /// Seed of the packing.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads of the simulation.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Output folder (tensile.csv is written there).
    #[arg(long, default_value = "tensile-out")]
    out: PathBuf,
    /// Also write VTK snapshots (particles and bridge network) of the equilibrium before the
    /// pull (equilibrium.vtu) and of the end state (end.vtu).
    #[arg(long)]
    vtk: bool,
}

/// Runs `caking tensile`.
pub fn main(args: TensileArgs) -> Result<(), CliError> {
    if !(args.saturation.is_finite() && args.saturation > 0.0 && args.saturation < 1.0) {
        return Err(crate::usage!(
            "--saturation {} is invalid: must be in (0, 1)",
            args.saturation
        ));
    }
    if !(args.velocity.is_finite() && args.velocity > 0.0) {
        return Err(crate::usage!(
            "--velocity {} is invalid: must be positive",
            args.velocity
        ));
    }
    if !(args.displacement.is_finite() && args.displacement > 0.0) {
        return Err(crate::usage!(
            "--displacement {} is invalid: must be positive",
            args.displacement
        ));
    }
    if args.particles < 50 {
        return Err(crate::usage!(
            "--particles {} is too few: at least 50 (the box must hold two layers and be twice the pair reach wide)",
            args.particles
        ));
    }
    if args.threads == 0 {
        return Err(crate::usage!("--threads 0 is invalid: at least 1"));
    }
    let t = Instant::now();
    let request = PackRequest {
        count: args.particles,
        porosity: POROSITY,
        sizes: SizeDistribution::Mono { radius: RADIUS },
        periodic: [true, true, false],
        seed: args.seed,
    };
    eprintln!("packing {} particles at porosity {POROSITY} ...", args.particles);
    let (packing, _) = pack(&request, &mut |_| {}).map_err(|e| CliError::Failure(anyhow!(e)))?;
    let d = packing.domain();
    let domain = Domain::new(
        Vec3::new(d.min[0], d.min[1], d.min[2]),
        Vec3::new(d.max[0], d.max[1], d.max[2]),
        [true, true, false],
    )
    .map_err(|e| CliError::Failure(anyhow!(e)))?;
    let centres: Vec<Vec3> = packing
        .centres()
        .iter()
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect();
    let params = SeedRevParams {
        threads: args.threads,
        ..SeedRevParams::default()
    };
    let fail = |e: caking_engine::EngineError| CliError::Failure(anyhow!(e));
    let mut sim = seed_rev(&centres, packing.radii(), domain, args.saturation, &params).map_err(fail)?;
    let liquid = distribute_liquid(&mut sim, args.saturation, params.cutoff_ratio).map_err(fail)?;
    eprintln!(
        "liquid: {} bridges of {:.3e} m^3 ({} ruptured at once: gap beyond the toroidal rupture gap)",
        liquid.bridges, liquid.volume_per_bridge, liquid.ruptured_at_once
    );
    let r = packing.mean_radius();
    let layers = Layers::fix(&mut sim, 2.0 * r).map_err(fail)?;
    eprintln!("equilibrating ...");
    let eq = equilibrate(&mut sim, &EquilibrateOptions::default()).map_err(fail)?;
    eprintln!(
        "equilibrium {}: KE {:.2e} J (threshold {:.2e} J) after {:.2e} s",
        if eq.converged { "reached" } else { "NOT reached" },
        eq.kinetic_energy,
        eq.threshold,
        eq.time
    );
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))
        .map_err(CliError::Failure)?;
    if args.vtk {
        caking_engine::observe::write_atomic(&args.out.join("equilibrium.vtu"), sim.vtu().as_bytes())
            .map_err(fail)?;
    }
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} tensile [{bar:40}] {percent:>3}% {elapsed} {msg}")
            .map_err(|e| CliError::Failure(anyhow!(e)))?
            .progress_chars("=> "),
    );
    let options = TensileOptions {
        velocity: args.velocity,
        max_displacement_ratio: args.displacement,
        stop_below_fraction: None,
        stop_window_ratio: 0.05,
        sample_every: 50,
    };
    let total = args.displacement;
    let curve = tensile(&mut sim, &layers, &options, &mut |s| {
        bar.set_position(((s.displacement_ratio / total).min(1.0) * 1000.0) as u64);
        bar.set_message(format!("{:.1} kPa", s.cross_section / 1e3));
    })
    .map_err(fail)?;
    bar.finish_and_clear();
    if args.vtk {
        caking_engine::observe::write_atomic(&args.out.join("end.vtu"), sim.vtu().as_bytes())
            .map_err(fail)?;
    }
    let path = args.out.join("tensile.csv");
    let mut text = String::from(
        "displacement_ratio,cross_section_pa,cross_section_capillary_pa,reaction_top_pa,reaction_bottom_pa,\
         love_weber_zz_pa,bridges,coordination,mean_bridge_force_n,kinetic_energy_j\n",
    );
    for s in &curve.samples {
        text.push_str(&format!(
            "{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e}\n",
            s.displacement_ratio,
            s.cross_section,
            s.cross_section_capillary,
            s.reaction_top,
            s.reaction_bottom,
            s.love_weber_zz,
            s.bridges,
            s.coordination,
            s.mean_bridge_force,
            s.kinetic_energy
        ));
    }
    caking_engine::observe::write_atomic(&path, text.as_bytes()).map_err(fail)?;
    let pk = curve.peak_sample();
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "strength {:.6e} Pa at displacement {:.4} R (saturation {}, {} particles, {} m/s); \
         k = {:.3}, mean bridge force {:.4e} N; {} steps, {:.1} s; curve: {}",
        curve.strength,
        pk.displacement_ratio,
        args.saturation,
        args.particles,
        args.velocity,
        pk.coordination,
        pk.mean_bridge_force,
        curve.steps,
        t.elapsed().as_secs_f64(),
        path.display()
    );
    Ok(())
}
