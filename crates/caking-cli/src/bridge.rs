//! `caking bridge`: evaluate one liquid bridge, or sweep it over gaps, with any bridge law.
//!
//! One evaluation prints a table (default), one JSON object or one CSV row; a sweep
//! (`--gap-from`, `--gap-to`, `--points`) prints one row per gap. Forces are attractive
//! positive, F* = F / (gamma d) with d = 2R (physics.md section 1).

use std::io::Write;

use caking_capillary::law::AnyLaw;
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, LawKind};
use caking_packing::RADIUS_RANGE;
use serde::Serialize;

use crate::args::shown;
use crate::{usage, CliError};

/// Surface tension of water at 25 C [N/m] (physics.md section 5).
const WATER_SURFACE_TENSION: f64 = 0.07197;

/// Output formats of `caking bridge`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned, human-readable table.
    Table,
    /// One JSON object (one evaluation) or an array (sweep).
    Json,
    /// CSV with a header line.
    Csv,
}

/// Arguments of `caking bridge`.
#[derive(Debug, clap::Args)]
pub struct BridgeArgs {
    /// Bridge law: toroidal, toroidal-gorge, young-laplace, tabulated, willett-numeric,
    /// willett-analytic, rabinovich, lambert, soulie, weigert, easo, washino.
    #[arg(long, default_value = "toroidal")]
    model: String,
    /// Particle radius R [m] (equal spheres).
    #[arg(long, allow_hyphen_values = true)]
    radius: f64,
    /// Surface-to-surface gap s [m].
    #[arg(long, allow_hyphen_values = true, conflicts_with = "gap_star")]
    gap: Option<f64>,
    /// Gap relative to the radius, s/R (the seed's 2h*).
    #[arg(long, allow_hyphen_values = true)]
    gap_star: Option<f64>,
    /// Bridge liquid volume V [m^3].
    #[arg(long, allow_hyphen_values = true, conflicts_with = "volume_star")]
    volume: Option<f64>,
    /// Bridge volume relative to one particle, V / (4/3 pi R^3).
    #[arg(long, allow_hyphen_values = true)]
    volume_star: Option<f64>,
    /// Contact angle theta [deg].
    #[arg(long, allow_hyphen_values = true, default_value_t = 0.0)]
    theta: f64,
    /// Surface tension gamma [N/m] (default: water at 25 C).
    #[arg(long, allow_hyphen_values = true, default_value_t = WATER_SURFACE_TENSION)]
    gamma: f64,
    /// Sweep: first gap [m].
    #[arg(long, allow_hyphen_values = true, requires = "gap_to", conflicts_with_all = ["gap", "gap_star", "gap_star_from"])]
    gap_from: Option<f64>,
    /// Sweep: last gap [m].
    #[arg(long, allow_hyphen_values = true, requires = "gap_from", conflicts_with_all = ["gap", "gap_star", "gap_star_from"])]
    gap_to: Option<f64>,
    /// Sweep: first gap relative to the radius, s/R.
    #[arg(long, allow_hyphen_values = true, requires = "gap_star_to", conflicts_with_all = ["gap", "gap_star"])]
    gap_star_from: Option<f64>,
    /// Sweep: last gap relative to the radius, s/R.
    #[arg(long, allow_hyphen_values = true, requires = "gap_star_from", conflicts_with_all = ["gap", "gap_star"])]
    gap_star_to: Option<f64>,
    /// Sweep: number of gaps, evenly spaced, ends included.
    #[arg(long, default_value_t = 50, allow_hyphen_values = true, value_parser = crate::args::points)]
    points: usize,
    /// Output format (default: table for one bridge, CSV for a sweep).
    #[arg(long, value_enum)]
    format: Option<Format>,
}

/// One evaluated bridge, as printed.
#[derive(Debug, Clone, Serialize)]
pub struct BridgeReport {
    /// Law name.
    pub model: &'static str,
    /// Whether the bridge exists.
    pub exists: bool,
    /// Why there is no bridge (null when it exists).
    pub no_bridge_reason: Option<&'static str>,
    /// Particle radius [m].
    pub radius: f64,
    /// Gap s [m].
    pub gap: f64,
    /// Gap relative to the radius, s/R.
    pub gap_star: f64,
    /// Bridge volume [m^3].
    pub volume: f64,
    /// Volume relative to one particle.
    pub volume_star: f64,
    /// Contact angle [deg].
    pub theta_deg: f64,
    /// Surface tension [N/m].
    pub gamma: f64,
    /// Attractive force [N] (0 without a bridge).
    pub force: f64,
    /// F / (gamma d), d = 2R.
    pub force_star: f64,
    /// F / (2 pi R gamma), the normalisation of Willett and YADE.
    pub force_willett: f64,
    /// Filling angle [deg], where the law defines it.
    pub filling_angle_deg: Option<f64>,
    /// Suction p_gas - p_liquid [Pa], where the law defines it.
    pub suction: Option<f64>,
    /// Rupture gap [m], where the law defines it.
    pub rupture_gap: Option<f64>,
}

fn particle_volume(radius: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
}

fn within(name: &str, value: f64, (lo, hi): (f64, f64), unit: &str) -> Result<f64, CliError> {
    if !(value.is_finite() && (lo..=hi).contains(&value)) {
        return Err(usage!(
            "--{name} must be from {lo:e} to {hi:e} {unit}, got {}",
            shown(value)
        ));
    }
    Ok(value)
}

/// A value derived from the one the user typed (`--volume-star` times the particle volume,
/// `--gap-star` times the radius): an overflow or underflow is reported against the flag
/// and the value typed, not against the derived one.
fn derived(name: &str, typed: f64, value: f64, what: &str) -> Result<f64, CliError> {
    if !value.is_finite() || (value == 0.0 && typed != 0.0) {
        return Err(usage!(
            "--{name} {} gives a {what} of {value:e} with this --radius: out of the range of floating-point numbers",
            shown(typed)
        ));
    }
    Ok(value)
}

fn finite_non_negative(name: &str, value: f64) -> Result<f64, CliError> {
    if !value.is_finite() || value < 0.0 {
        return Err(usage!(
            "--{name} must be a finite non-negative number, got {}",
            shown(value)
        ));
    }
    Ok(value)
}

/// Evaluates one bridge and packages it for printing.
fn evaluate(law: &AnyLaw, input: &BridgeInput) -> Result<BridgeReport, CliError> {
    let radius = input.radius1;
    let outcome = law.evaluate(input).map_err(|e| usage!("{}: {e}", law.name()))?;
    let rupture_gap = law
        .rupture_gap(input)
        .map_err(|e| usage!("{}: {e}", law.name()))?;
    let (exists, reason, force, filling_angle, suction) = match outcome {
        BridgeOutcome::Bridge(b) => (true, None, b.force, b.filling_angle, b.suction),
        BridgeOutcome::NoBridge(r) => (false, Some(r.name()), 0.0, None, None),
    };
    if !force.is_finite() {
        return Err(CliError::Failure(anyhow::anyhow!(
            "{} returned a non-finite force {force} at gap {} m: please report this as a bug",
            law.name(),
            input.gap
        )));
    }
    Ok(BridgeReport {
        model: law.name(),
        exists,
        no_bridge_reason: reason,
        radius,
        gap: input.gap,
        gap_star: input.gap / radius,
        volume: input.volume,
        volume_star: input.volume / particle_volume(radius),
        theta_deg: input.contact_angle.to_degrees(),
        gamma: input.surface_tension,
        force,
        force_star: force / (input.surface_tension * 2.0 * radius),
        force_willett: force / (2.0 * std::f64::consts::PI * radius * input.surface_tension),
        filling_angle_deg: filling_angle.map(f64::to_degrees),
        suction,
        rupture_gap,
    })
}

/// The gaps to evaluate [m]: one, or an even sweep.
fn gaps(args: &BridgeArgs, radius: f64) -> Result<Vec<f64>, CliError> {
    let sweep = match (args.gap_from, args.gap_to, args.gap_star_from, args.gap_star_to) {
        (Some(a), Some(b), _, _) => Some((a, b, 1.0, "gap-from", "gap-to")),
        (_, _, Some(a), Some(b)) => Some((a, b, radius, "gap-star-from", "gap-star-to")),
        _ => None,
    };
    if let Some((a, b, scale, from_name, to_name)) = sweep {
        finite_non_negative(from_name, a)?;
        finite_non_negative(to_name, b)?;
        if b < a {
            return Err(usage!(
                "--{to_name} ({}) must not be smaller than --{from_name} ({})",
                shown(b),
                shown(a)
            ));
        }
        let from = derived(from_name, a, a * scale, "gap")?;
        let to = derived(to_name, b, b * scale, "gap")?;
        let n = args.points;
        return Ok((0..n)
            .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
            .collect());
    }
    let gap = match (args.gap, args.gap_star) {
        (Some(g), _) => finite_non_negative("gap", g)?,
        (None, Some(g)) => derived("gap-star", g, finite_non_negative("gap-star", g)? * radius, "gap")?,
        (None, None) => {
            return Err(usage!(
                "give the gap: --gap <m>, --gap-star <s/R>, or a sweep --gap-from/--gap-to"
            ))
        }
    };
    Ok(vec![gap])
}

/// Runs `caking bridge`.
pub fn main(args: BridgeArgs) -> Result<(), CliError> {
    let kind: LawKind = args.model.parse().map_err(|e| usage!("--model: {e}"))?;
    let radius = within("radius", args.radius, RADIUS_RANGE, "m")?;
    let gamma = within(
        "gamma",
        args.gamma,
        caking_capillary::SURFACE_TENSION_RANGE,
        "N/m",
    )?;
    if !args.theta.is_finite() || !(0.0..90.0).contains(&args.theta) {
        return Err(usage!(
            "--theta must be in [0, 90) degrees, got {}",
            shown(args.theta)
        ));
    }
    let volume = match (args.volume, args.volume_star) {
        (Some(v), _) => finite_non_negative("volume", v)?,
        (None, Some(v)) => derived(
            "volume-star",
            v,
            finite_non_negative("volume-star", v)? * particle_volume(radius),
            "volume",
        )?,
        (None, None) => {
            return Err(usage!(
                "give the bridge volume: --volume <m^3> or --volume-star <V/V_particle>"
            ))
        }
    };
    let gaps = gaps(&args, radius)?;
    let law = AnyLaw::new(kind);
    let theta = args.theta.to_radians();
    let reports = gaps
        .iter()
        .map(|&gap| evaluate(&law, &BridgeInput::equal(radius, gap, volume, theta, gamma)))
        .collect::<Result<Vec<_>, _>>()?;
    let sweep = gaps.len() > 1;
    let mut out = Vec::new();
    let format = args
        .format
        .unwrap_or(if sweep { Format::Csv } else { Format::Table });
    let written = match format {
        Format::Json if sweep => {
            serde_json::to_writer_pretty(&mut out, &reports).map_err(anyhow::Error::from)
        }
        Format::Json => serde_json::to_writer_pretty(&mut out, &reports[0]).map_err(anyhow::Error::from),
        Format::Csv => write_csv(&mut out, &reports),
        Format::Table => write_table(&mut out, &reports),
    };
    written.and_then(|()| writeln!(out).map_err(anyhow::Error::from))?;
    crate::args::print(&String::from_utf8_lossy(&out))
}

fn write_csv(out: &mut impl Write, reports: &[BridgeReport]) -> anyhow::Result<()> {
    let mut writer = csv::Writer::from_writer(out);
    for r in reports {
        writer.serialize(r)?;
    }
    writer.flush()?;
    Ok(())
}

fn opt(value: Option<f64>, scale: f64) -> String {
    value.map_or_else(|| "-".to_string(), |v| format!("{:.6e}", v * scale))
}

fn write_table(out: &mut impl Write, reports: &[BridgeReport]) -> anyhow::Result<()> {
    let first = &reports[0];
    writeln!(
        out,
        "model {}  R = {:e} m  V = {:e} m^3 (V* = {:.6e})  theta = {} deg  gamma = {} N/m  rupture gap = {}",
        first.model,
        first.radius,
        first.volume,
        first.volume_star,
        first.theta_deg,
        first.gamma,
        first.rupture_gap.map_or_else(
            || "-".to_string(),
            |g| format!("{g:.6e} m ({:.6} R)", g / first.radius)
        ),
    )?;
    writeln!(
        out,
        "{:>14} {:>10} {:>28} {:>14} {:>10} {:>12} {:>10} {:>14}",
        "gap [m]", "s/R", "bridge", "force [N]", "F*", "F/(2piRg)", "psi [deg]", "suction [Pa]"
    )?;
    for r in reports {
        writeln!(
            out,
            "{:>14.6e} {:>10.6} {:>28} {:>14.6e} {:>10.6} {:>12.6} {:>10} {:>14}",
            r.gap,
            r.gap_star,
            if r.exists {
                "yes"
            } else {
                r.no_bridge_reason.unwrap_or("no")
            },
            r.force,
            r.force_star,
            r.force_willett,
            r.filling_angle_deg
                .map_or_else(|| "-".to_string(), |p| format!("{p:.4}")),
            opt(r.suction, 1.0),
        )?;
    }
    Ok(())
}
