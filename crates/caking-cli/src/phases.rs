//! Runs a scene's protocol phases in order (`caking run` on a scene with `[[phase]]` tables,
//! and `caking tensile`): liquid, rest, tensile test, plain steps; progress bars on the long
//! ones, the tensile curve as CSV and SVG, VTK snapshots at the peak and after failure.

use std::path::Path;
use std::time::Instant;

use anyhow::anyhow;
use caking_atomic::write as write_atomic;
use caking_engine::observe::{csv_header, csv_row};
use caking_engine::protocol::{Protocol, TensileCurve};
use caking_engine::Dynamics;
use caking_scene::phases::{LiquidSource, Phase};
use caking_scene::Scene;

use crate::CliError;

/// The running `series.csv` (one row per output step of the run phases and one at the end
/// of every phase), rewritten atomically after each row so that a failed run leaves it whole.
pub struct Series {
    path: std::path::PathBuf,
    text: String,
}

impl Series {
    /// Starts the series with the header and a row of the current state.
    pub fn start(out: &Path, sim: &dyn Dynamics) -> Result<Self, CliError> {
        let mut text = csv_header(sim.walls().len());
        text.push('\n');
        let mut s = Series {
            path: out.join("series.csv"),
            text,
        };
        s.push(sim)?;
        Ok(s)
    }

    /// Appends a row of the current state and rewrites the file. Quantities the run does
    /// not track (the energy columns without `[simulation] energy = true`) are left empty
    /// rather than written as NaN.
    pub fn push(&mut self, sim: &dyn Dynamics) -> Result<(), CliError> {
        let row = csv_row(&sim.observe());
        let fields: Vec<&str> = row.split(',').map(|f| if f == "NaN" { "" } else { f }).collect();
        self.text.push_str(&fields.join(","));
        self.text.push('\n');
        write_atomic(&self.path, self.text.as_bytes()).map_err(|e| CliError::Failure(anyhow!(e)))
    }
}

/// Output cadence of plain steps.
pub struct Cadence {
    /// Steps between CSV rows.
    pub csv_every: u64,
    /// Steps between VTK snapshots (0: none).
    pub vtk_every: u64,
    /// Steps between checkpoints (0: none).
    pub checkpoint_every: u64,
}

fn fail(e: impl std::fmt::Display) -> CliError {
    CliError::Failure(anyhow!("{e}"))
}

fn bar(quiet: bool, len: u64, template: &str) -> indicatif::ProgressBar {
    if quiet {
        return indicatif::ProgressBar::hidden();
    }
    let b = indicatif::ProgressBar::new(len);
    b.set_style(
        indicatif::ProgressStyle::with_template(template)
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    b
}

/// Plain steps up to the absolute step `target`, with the series, VTK snapshots and
/// checkpoints at their cadence (absolute step numbers).
// `u64::is_multiple_of` needs Rust 1.87; the workspace's rust-version is 1.85.
#[allow(clippy::manual_is_multiple_of, clippy::manual_checked_ops)]
pub fn run_steps(
    sim: &mut dyn Protocol,
    target: u64,
    cadence: &Cadence,
    series: &mut Series,
    out: &Path,
    quiet: bool,
) -> Result<(), CliError> {
    let start = sim.step();
    let b = bar(
        quiet,
        target.saturating_sub(start),
        "{bar:40} {pos}/{len} steps {per_sec} eta {eta} {msg}",
    );
    let write_vtk = |sim: &dyn Dynamics| -> Result<(), CliError> {
        let path = out.join(format!("snapshot_{:09}.vtu", sim.step()));
        write_atomic(&path, sim.vtu().as_bytes()).map_err(fail)
    };
    if cadence.vtk_every > 0 && start % cadence.vtk_every == 0 {
        write_vtk(sim.as_dynamics())?;
    }
    let ckpt_path = out.join("checkpoint.txt");
    let mut done = start;
    while done < target {
        let mut next = (done / cadence.csv_every + 1) * cadence.csv_every;
        for every in [cadence.vtk_every, cadence.checkpoint_every] {
            if every > 0 {
                next = next.min((done / every + 1) * every);
            }
        }
        let n = next.min(target) - done;
        if let Err(e) = sim.run(n) {
            b.abandon();
            // The series written so far stays complete (each write is atomic).
            return Err(fail(format!("run stopped at step {}: {e}", sim.step())));
        }
        done += n;
        b.set_position(done - start);
        if done % cadence.csv_every == 0 || done == target {
            let o = sim.observe();
            b.set_message(format!("KE {:.2e} J, bridges {}", o.kinetic_energy, o.bridges));
            series.push(sim.as_dynamics())?;
        }
        if cadence.vtk_every > 0 && done % cadence.vtk_every == 0 {
            write_vtk(sim.as_dynamics())?;
        }
        if cadence.checkpoint_every > 0 && done % cadence.checkpoint_every == 0 {
            write_atomic(&ckpt_path, sim.checkpoint().as_bytes()).map_err(fail)?;
        }
    }
    b.finish_and_clear();
    Ok(())
}

/// What the phases produced.
#[derive(Default)]
pub struct Outcome {
    /// The tensile curve, if the scene has a tensile phase.
    pub curve: Option<TensileCurve>,
    /// Wall time of the tensile phase [s].
    pub tensile_seconds: f64,
}

/// Runs every phase of `scene` in order; outputs go to `out`.
pub fn run_phases(
    scene: &Scene,
    sim: &mut dyn Protocol,
    out: &Path,
    quiet: bool,
) -> Result<Outcome, CliError> {
    let say = |m: String| {
        if !quiet {
            eprintln!("{m}");
        }
    };
    let mut series = Series::start(out, sim.as_dynamics())?;
    let mut outcome = Outcome::default();
    let mut held: Option<caking_engine::protocol::Layers> = None;
    let count = scene.phases.len();
    for (k, phase) in scene.phases.iter().enumerate() {
        say(format!("phase {}/{count}: {phase}", k + 1));
        let t = Instant::now();
        match phase {
            Phase::DistributeLiquid { source, cutoff_ratio } => {
                let (report, extra) = match source {
                    LiquidSource::Saturation(nu) => {
                        (sim.distribute_saturation(*nu, *cutoff_ratio).map_err(fail)?, None)
                    }
                    LiquidSource::Humidity { humidity, liquid } => {
                        let h = sim
                            .distribute_humidity(*humidity, liquid, *cutoff_ratio)
                            .map_err(fail)?;
                        (h.liquid, Some(h))
                    }
                };
                if let Some(h) = extra {
                    say(format!(
                        "  Kelvin suction {:.4e} Pa (Kelvin radius {:.3e} m): {} of {} pairs within the cut-off hold a \
                         bridge; saturation {:.4e}",
                        h.suction, h.kelvin_radius, report.bridges, h.pairs_within_cutoff, report.saturation
                    ));
                }
                say(format!(
                    "  {} bridges, {:.4e} m^3 each on average ({:.4e} m^3 of liquid, pore volume {:.4e} m^3); {} ruptured \
                     at once (gap beyond the law's rupture gap)",
                    report.bridges,
                    report.volume_per_bridge,
                    report.liquid,
                    report.pore_volume,
                    report.ruptured_at_once
                ));
            }
            Phase::Equilibrate {
                options,
                require_converged,
            } => {
                let b = bar(
                    quiet,
                    1000,
                    "{spinner} equilibrate [{bar:40}] {percent:>3}% of the time limit {elapsed} {msg}",
                );
                let max_time = options.max_time;
                let eq = sim
                    .equilibrate(options, &mut |s| {
                        b.set_position(((s.time / max_time).min(1.0) * 1000.0) as u64);
                        if s.threshold > 0.0 {
                            b.set_message(format!(
                                "KE {:.2e} of the threshold",
                                s.kinetic_energy / s.threshold
                            ));
                        }
                    })
                    .map_err(|e| {
                        b.abandon();
                        fail(format!("equilibrate stopped at step {}: {e}", sim.step()))
                    })?;
                b.finish_and_clear();
                let line = format!(
                    "  equilibrium {}: KE {:.3e} J (threshold {:.3e} J) after {:.3e} s, {} steps; {} bridges, mean \
                     force {:.4e} N",
                    if eq.converged { "reached" } else { "NOT reached" },
                    eq.kinetic_energy,
                    eq.threshold,
                    eq.time,
                    eq.steps,
                    eq.bridges,
                    eq.mean_bridge_force
                );
                if !eq.converged && *require_converged {
                    return Err(fail(format!(
                        "phase {} (equilibrate, require_converged = true): time limit {:e} s reached;{line}",
                        k + 1,
                        max_time
                    )));
                }
                if !eq.converged {
                    eprintln!(
                        "warning: phase {} (equilibrate): time limit reached before rest",
                        k + 1
                    );
                }
                say(line);
            }
            Phase::FixLayers {
                layer_thickness_radii,
            } => {
                let layers = sim
                    .fix_layers(layer_thickness_radii * sim.mean_radius())
                    .map_err(fail)?;
                say(format!(
                    "  layers: {} particles held at the bottom, {} at the top",
                    layers.bottom_count, layers.top_count
                ));
                held = Some(layers);
            }
            Phase::Tensile {
                layer_thickness_radii,
                failure_fraction,
                options,
            } => {
                let layers = match (held.take(), layer_thickness_radii) {
                    (Some(l), _) => l,
                    (None, Some(t)) => sim.fix_layers(t * sim.mean_radius()).map_err(fail)?,
                    (None, None) => return Err(fail("tensile: no layers (the scene checks this)")),
                };
                say(format!(
                    "  layers: {} particles fixed at the bottom, {} pulled at the top",
                    layers.bottom_count, layers.top_count
                ));
                write_atomic(&out.join("start.vtu"), sim.vtu().as_bytes()).map_err(fail)?;
                let total = options.max_displacement_ratio;
                let b = bar(
                    quiet,
                    1000,
                    "{spinner} tensile [{bar:40}] {percent:>3}% {elapsed} eta {eta} {msg}",
                );
                // Snapshots at the best peak so far, and at the first sample after it whose
                // stress is below `failure_fraction` of the peak (failure); a higher peak
                // later resets both.
                let (mut best, mut peak_vtu, mut failure_vtu) =
                    (f64::NEG_INFINITY, None::<String>, None::<String>);
                let mut failure_at = None;
                let curve = sim
                    .tensile(&layers, options, &mut |s, d| {
                        b.set_position(((s.displacement_ratio / total).min(1.0) * 1000.0) as u64);
                        b.set_message(format!(
                            "{:.2} kPa at {:.3} R",
                            s.cross_section / 1e3,
                            s.displacement_ratio
                        ));
                        if s.cross_section > best {
                            best = s.cross_section;
                            peak_vtu = Some(d.vtu());
                            failure_vtu = None;
                            failure_at = None;
                        } else if failure_vtu.is_none()
                            && best > 0.0
                            && s.cross_section < failure_fraction * best
                        {
                            failure_vtu = Some(d.vtu());
                            failure_at = Some(s.displacement_ratio);
                        }
                    })
                    .map_err(|e| {
                        b.abandon();
                        fail(format!("tensile stopped at step {}: {e}", sim.step()))
                    })?;
                b.finish_and_clear();
                outcome.tensile_seconds = t.elapsed().as_secs_f64();
                if let Some(v) = peak_vtu {
                    write_atomic(&out.join("peak.vtu"), v.as_bytes()).map_err(fail)?;
                }
                // A failure snapshot of an earlier run must not survive this one.
                let failure_path = out.join("failure.vtu");
                match failure_vtu {
                    Some(v) => write_atomic(&failure_path, v.as_bytes()).map_err(fail)?,
                    None if failure_path.exists() => std::fs::remove_file(&failure_path).map_err(fail)?,
                    None => {}
                }
                match failure_at {
                    Some(d) => say(format!(
                        "  failure (stress below {failure_fraction} of the peak) at {d:.4} R: failure.vtu"
                    )),
                    None => say(format!(
                        "  no failure (stress below {failure_fraction} of the peak) within {} R: end.vtu is the last \
                         state",
                        options.max_displacement_ratio
                    )),
                }
                write_atomic(&out.join("end.vtu"), sim.vtu().as_bytes()).map_err(fail)?;
                let title = format!(
                    "Tensile test: {} particles, {} m/s",
                    sim.particles().len(),
                    options.velocity
                );
                crate::curve::write(out, &curve, &title).map_err(CliError::Failure)?;
                let first = &curve.samples[0];
                let last = &curve.samples[curve.samples.len() - 1];
                let pk = curve.peak_sample();
                let summary = serde_json::json!({
                    "strength_pa": curve.strength,
                    "peak_displacement_ratio": pk.displacement_ratio,
                    "coordination_at_peak": pk.coordination,
                    "mean_bridge_force_at_peak_n": pk.mean_bridge_force,
                    "bridges_at_peak": pk.bridges,
                    "start_stress_pa": first.cross_section,
                    "end_stress_pa": last.cross_section,
                    "end_displacement_ratio": last.displacement_ratio,
                    "failure_fraction": failure_fraction,
                    "failure_displacement_ratio": failure_at,
                    "velocity_m_per_s": curve.velocity,
                    "area_m2": curve.area,
                    "mean_radius_m": curve.radius,
                    "particles": sim.particles().len(),
                    "steps": curve.steps,
                    "wall_time_s": t.elapsed().as_secs_f64(),
                });
                let json = serde_json::to_string_pretty(&summary).map_err(fail)?;
                write_atomic(&out.join("tensile.json"), json.as_bytes()).map_err(fail)?;
                let pk = curve.peak_sample();
                say(format!(
                    "  strength {:.4e} Pa at {:.4} R; k = {:.3}, mean bridge force {:.4e} N; {} steps",
                    curve.strength, pk.displacement_ratio, pk.coordination, pk.mean_bridge_force, curve.steps
                ));
                outcome.curve = Some(curve);
            }
            Phase::Run { steps, csv_every } => {
                let cadence = Cadence {
                    csv_every: *csv_every,
                    vtk_every: scene.vtk_every,
                    checkpoint_every: scene.checkpoint_every,
                };
                let target = sim.step() + steps;
                run_steps(sim, target, &cadence, &mut series, out, quiet)?;
            }
        }
        if !matches!(phase, Phase::Run { .. }) {
            // A run phase has written its last row already.
            series.push(sim.as_dynamics())?;
        }
        say(format!("  ({:.2} s)", t.elapsed().as_secs_f64()));
    }
    Ok(outcome)
}
