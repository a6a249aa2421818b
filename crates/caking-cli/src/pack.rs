//! `caking pack`: generate a random sphere packing at a target porosity, write it, print its statistics.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::anyhow;
use caking_packing::{
    pack, statistics, PackRequest, Packing, PackingError, Shell, SizeDistribution, Statistics, StatsOptions,
    MAX_POROSITY, MIN_POROSITY,
};
use serde_json::json;

use crate::CliError;

/// Output format of the statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A human-readable table.
    Table,
    /// One JSON object.
    Json,
}

/// Unit system of the LIGGGHTS export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum LiggghtsUnits {
    /// Centimetres, grams, seconds.
    Cgs,
    /// Metres, kilograms, seconds.
    Si,
}

/// Arguments of `caking pack`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example (the seed's REV): caking pack --n 10000 --porosity 0.5 --radius 2.285e-6 \
                        --seed 1 --out rev.csv\n\nSize distributions (--psd, radii in metres): mono:R, \
                        uniform:MIN,MAX, lognormal:MEDIAN,SIGMA (sigma of ln r, truncated at 3 sigma)."
)]
pub struct PackArgs {
    /// Number of spheres (at least 1).
    #[arg(long, allow_hyphen_values = true, value_parser = crate::args::spheres)]
    n: usize,
    /// Target porosity, 0.36 to 0.70 (the box is sized so that it holds exactly).
    #[arg(long, allow_hyphen_values = true)]
    porosity: f64,
    /// Radius of monosized spheres [m] (or use --psd).
    #[arg(
        long,
        required_unless_present = "psd",
        conflicts_with = "psd",
        allow_hyphen_values = true
    )]
    radius: Option<f64>,
    /// Size distribution: mono:R, uniform:MIN,MAX or lognormal:MEDIAN,SIGMA (radii in m).
    #[arg(long, allow_hyphen_values = true)]
    psd: Option<String>,
    /// Seed of the random stream: the same seed gives the same file, byte for byte.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = crate::args::seed)]
    seed: u64,
    /// Packing file to write (CSV: x,y,z,radius in m, with # metadata lines).
    #[arg(long)]
    out: PathBuf,
    /// Periodic axes, e.g. `x,y,z` (default) or `x,y`; `none` for walls everywhere.
    #[arg(long, conflicts_with = "walls", allow_hyphen_values = true)]
    periodic: Option<String>,
    /// Axes bounded by walls, e.g. `z`; the others are periodic.
    #[arg(long, allow_hyphen_values = true)]
    walls: Option<String>,
    /// Also write a LIGGGHTS read_data file (atom_style granular, in --liggghts-units).
    #[arg(long)]
    liggghts: Option<PathBuf>,
    /// Units of the LIGGGHTS file, as its input script's `units` command: cgs (cm, g/cm^3)
    /// or si (m, kg/m^3).
    #[arg(long, value_enum, default_value_t = LiggghtsUnits::Cgs)]
    liggghts_units: LiggghtsUnits,
    /// Particle density for the LIGGGHTS file [kg/m^3].
    #[arg(long, default_value_t = 1500.0, allow_hyphen_values = true)]
    density: f64,
    /// Also write a YADE text file (x y z r per line, SI) for ymport.text; a periodic box
    /// adds its cell as a Python line (`# yade: O.periodic = True; O.cell.setBox(...)`).
    #[arg(long)]
    yade: Option<PathBuf>,
    /// Output format of the statistics.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Gap cut-offs c (fraction of R): coordination, fabric and Q6 of the pairs with gap <= c R.
    #[arg(long = "gap-cutoff", value_delimiter = ',', default_values_t = [0.3], allow_hyphen_values = true)]
    gap_cutoffs: Vec<f64>,
    /// A pair is a contact when its gap is at most this fraction of R.
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    contact_tolerance: f64,
    /// Upper end of the gap histogram (fraction of R).
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    histogram_max: f64,
    /// Number of gap histogram bins.
    #[arg(long, default_value_t = 50, allow_hyphen_values = true, value_parser = crate::args::bins)]
    histogram_bins: usize,
}

/// Runs `caking pack`.
pub fn main(args: PackArgs) -> Result<(), CliError> {
    let started = Instant::now();
    let sizes = match (&args.psd, args.radius) {
        (Some(text), _) => text
            .parse::<SizeDistribution>()
            .map_err(|e| crate::usage!("--psd: {e}"))?,
        (None, Some(radius)) => SizeDistribution::Mono { radius },
        (None, None) => return Err(crate::usage!("give --radius R or --psd DISTRIBUTION")),
    };
    let periodic = periodic_axes(args.periodic.as_deref(), args.walls.as_deref())?;
    if !(args.density.is_finite() && args.density > 0.0) {
        return Err(crate::usage!(
            "invalid --density {}: must be finite and positive (kg/m^3)",
            args.density
        ));
    }
    let request = PackRequest {
        count: args.n,
        porosity: args.porosity,
        sizes,
        periodic,
        seed: args.seed,
    };
    let p = args.porosity;
    if !(p.is_finite() && (MIN_POROSITY..=MAX_POROSITY).contains(&p)) {
        return Err(crate::usage!(
            "invalid --porosity {}: must be in [{MIN_POROSITY}, {MAX_POROSITY}] (random packings of spheres)",
            crate::args::shown(p)
        ));
    }
    caking_packing::validate(&request).map_err(|e| match e {
        PackingError::InvalidParameter { name, value, reason } => {
            let flag = match name {
                "n" => "--n",
                "porosity" => "--porosity",
                psd if psd.starts_with("psd") => "--psd",
                _ => "--radius",
            };
            crate::usage!("invalid {flag} ({name} = {value}): {reason}")
        }
        e => classify(e),
    })?;
    let options = StatsOptions {
        contact_tolerance: args.contact_tolerance,
        gap_cutoffs: args.gap_cutoffs.clone(),
        histogram_max: args.histogram_max,
        histogram_bins: args.histogram_bins,
    };
    // Check the statistics options and the outputs before spending time on the packing.
    check_stats_options(&options)?;
    let mut outputs = caking_atomic::Outputs::new();
    for (flag, path) in [
        ("--out", Some(&args.out)),
        ("--liggghts", args.liggghts.as_ref()),
        ("--yade", args.yade.as_ref()),
    ] {
        if let Some(path) = path {
            outputs
                .add(flag, path)
                .map_err(|e| crate::usage!("{flag}: {e}"))?;
        }
    }

    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{spinner} pack {msg:8} [{bar:40}] {percent:>3}% {elapsed}")
            .map_err(|e| CliError::Failure(anyhow!(e)))?
            .progress_chars("=> "),
    );
    let (packing, report) = pack(&request, &mut |p| {
        bar.set_message(p.stage);
        bar.set_position((p.fraction * 1000.0) as u64);
    })
    .map_err(|e| match e {
        PackingError::BoxTooSmall { .. } => crate::usage!("--n {}: {e}", args.n),
        e => classify(e),
    })?;
    bar.set_message("stats");
    let t = Instant::now();
    let stats = statistics(&packing, &options).map_err(classify)?;
    let stats_seconds = t.elapsed().as_secs_f64();
    bar.set_message("write");
    let t = Instant::now();
    packing.write_csv(&args.out).map_err(classify)?;
    let mut written = vec![(args.out.clone(), "packing (CSV)")];
    if let Some(path) = &args.liggghts {
        let units = match args.liggghts_units {
            LiggghtsUnits::Cgs => caking_packing::io::Units::Cgs,
            LiggghtsUnits::Si => caking_packing::io::Units::Si,
        };
        packing
            .write_liggghts(path, args.density, units)
            .map_err(classify)?;
        written.push((path.clone(), "LIGGGHTS read_data (cgs)"));
    }
    if let Some(path) = &args.yade {
        packing.write_yade(path).map_err(classify)?;
        written.push((path.clone(), "YADE text (SI)"));
    }
    let write_seconds = t.elapsed().as_secs_f64();
    bar.finish_and_clear();

    let mut timings: Vec<(&str, f64)> = report.stages.iter().map(|s| (s.name, s.seconds)).collect();
    timings.push(("statistics", stats_seconds));
    timings.push(("write", write_seconds));
    timings.push(("total", started.elapsed().as_secs_f64()));
    match args.format {
        Format::Table => {
            crate::args::print(&table_text(&args, &packing, &stats, &report, &written, &timings))
        }
        Format::Json => {
            let value = to_json(&args, &packing, &stats, &report, &written, &timings);
            let text = serde_json::to_string_pretty(&value).map_err(|e| CliError::Failure(anyhow!(e)))?;
            crate::args::print(&format!("{text}\n"))
        }
    }
}

/// Bad input is a usage error (exit 2); a jammed packing or an I/O error is a failure (exit 1).
fn classify(e: PackingError) -> CliError {
    match e {
        PackingError::InvalidParameter { .. }
        | PackingError::InvalidDistribution { .. }
        | PackingError::BoxTooSmall { .. } => CliError::Usage(anyhow!(e)),
        _ => CliError::Failure(anyhow!(e)),
    }
}

fn check_stats_options(o: &StatsOptions) -> Result<(), CliError> {
    let max = caking_packing::stats::MAX_GAP_CUTOFF;
    let check = |name: &str, v: f64| {
        if v.is_finite() && (0.0..=max).contains(&v) {
            Ok(())
        } else {
            Err(crate::usage!(
                "invalid {name} {v}: must be in [0, {max}] (a fraction of R)"
            ))
        }
    };
    check("--contact-tolerance", o.contact_tolerance)?;
    for &c in &o.gap_cutoffs {
        check("--gap-cutoff", c)?;
    }
    check("--histogram-max", o.histogram_max)?;
    if o.histogram_max <= 0.0 {
        return Err(crate::usage!(
            "invalid --histogram-max {}: must be > 0",
            o.histogram_max
        ));
    }
    if o.histogram_bins == 0 || o.histogram_bins > 100_000 {
        return Err(crate::usage!(
            "invalid --histogram-bins {}: must be in 1..=100000",
            o.histogram_bins
        ));
    }
    Ok(())
}

/// Parses `--periodic x,y,z | none` or `--walls z` into the periodic flags.
fn periodic_axes(periodic: Option<&str>, walls: Option<&str>) -> Result<[bool; 3], CliError> {
    let parse = |flag: &str, text: &str| -> Result<[bool; 3], CliError> {
        let mut set = [false; 3];
        if text.trim() == "none" {
            return Ok(set);
        }
        for part in text.split(',') {
            match part.trim() {
                "x" => set[0] = true,
                "y" => set[1] = true,
                "z" => set[2] = true,
                other => {
                    return Err(crate::usage!(
                        "invalid {flag} {text:?}: {other:?} is not an axis (use x, y, z separated by commas, or none)"
                    ))
                }
            }
        }
        Ok(set)
    };
    match (periodic, walls) {
        (Some(p), _) => parse("--periodic", p),
        (None, Some(w)) => {
            let walled = parse("--walls", w)?;
            Ok([!walled[0], !walled[1], !walled[2]])
        }
        (None, None) => Ok([true; 3]),
    }
}

fn axes_text(periodic: [bool; 3]) -> String {
    let names: Vec<&str> = ["x", "y", "z"]
        .iter()
        .zip(periodic)
        .filter(|(_, p)| *p)
        .map(|(n, _)| *n)
        .collect();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(",")
    }
}

fn shell_label(shell: &Shell, contact: bool) -> String {
    if contact {
        format!("contact (s <= {:e} R)", shell.cutoff)
    } else {
        format!("s <= {} R", shell.cutoff)
    }
}

fn table_text(
    args: &PackArgs,
    packing: &Packing,
    stats: &Statistics,
    report: &caking_packing::PackReport,
    written: &[(PathBuf, &str)],
    timings: &[(&str, f64)],
) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let d = packing.domain();
    let _ = writeln!(
        out,
        "caking pack: {} spheres, radius {} m, seed {}",
        stats.count,
        args.psd
            .clone()
            .unwrap_or_else(|| format!("{:e}", args.radius.unwrap_or(0.0))),
        args.seed
    );
    let _ = writeln!(
        out,
        "box {:.6e} x {:.6e} x {:.6e} m, periodic {}, walls {}",
        d.lengths()[0],
        d.lengths()[1],
        d.lengths()[2],
        axes_text(d.periodic()),
        axes_text(d.periodic().map(|p| !p))
    );
    let _ = writeln!(
        out,
        "porosity {:.6} (target {}), from the box and the radii",
        stats.porosity, args.porosity
    );
    let _ = writeln!(
        out,
        "radius: mean {:.4e} m, min {:.4e} m, max {:.4e} m",
        stats.mean_radius, stats.radius_range[0], stats.radius_range[1]
    );
    let _ = writeln!(
        out,
        "largest overlap {:.3e} of the smaller radius (bound 1e-3)",
        stats.max_overlap
    );
    let _ = writeln!(
        out,
        "generation: {} growth steps, {} FIRE iterations, {} neighbour-list builds",
        report.growth_steps, report.iterations, report.neighbour_rebuilds
    );
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "{:<24} {:>8} {:>12} {:>9} {:>10} {:>8} {:>8} {:>11}",
        "pairs", "count", "coordination", "isolated", "anisotropy", "Q6", "mean q6", "crystalline"
    );
    let shells = std::iter::once((&stats.contacts, true)).chain(stats.shells.iter().map(|s| (s, false)));
    for (shell, contact) in shells {
        let f = |v: Option<f64>, w: usize| {
            v.map(|v| format!("{v:>w$.4}"))
                .unwrap_or_else(|| format!("{:>w$}", "-"))
        };
        let _ = writeln!(
            out,
            "{:<24} {:>8} {:>12.4} {:>9.4} {} {} {} {}",
            shell_label(shell, contact),
            shell.pairs,
            shell.coordination,
            shell.isolated_fraction,
            f(shell.fabric.as_ref().map(|x| x.anisotropy), 10),
            f(shell.order.as_ref().map(|o| o.q6_global), 8),
            f(shell.order.as_ref().map(|o| o.q6_local_mean), 8),
            f(shell.order.as_ref().map(|o| o.crystalline_fraction), 11),
        );
    }
    let _ = writeln!(out);
    let h = &stats.gap_histogram;
    let _ = writeln!(
        out,
        "gap histogram (s/R, pairs; {} overlapping pairs not shown):",
        h.overlapping
    );
    for (k, chunk) in h.counts.chunks(5).enumerate() {
        let cells: Vec<String> = chunk
            .iter()
            .enumerate()
            .map(|(m, c)| {
                format!(
                    "[{:.3},{:.3}) {:>7}",
                    (5 * k + m) as f64 * h.bin_width,
                    (5 * k + m + 1) as f64 * h.bin_width,
                    c
                )
            })
            .collect();
        let _ = writeln!(out, "  {}", cells.join("  "));
    }
    let _ = writeln!(out);
    for (path, what) in written {
        let _ = writeln!(out, "wrote {} ({what})", path.display());
    }
    let t: Vec<String> = timings.iter().map(|(n, s)| format!("{n} {s:.3} s")).collect();
    let _ = writeln!(out, "time: {}", t.join(", "));
    out
}

fn shell_json(shell: &Shell) -> serde_json::Value {
    json!({
        "cutoff": shell.cutoff,
        "pairs": shell.pairs,
        "coordination": shell.coordination,
        "isolated_fraction": shell.isolated_fraction,
        "fabric": shell.fabric.as_ref().map(|f| json!({
            "tensor": f.tensor,
            "eigenvalues": f.eigenvalues,
            "anisotropy": f.anisotropy,
        })),
        "order": shell.order.as_ref().map(|o| json!({
            "q6_global": o.q6_global,
            "q6_local_mean": o.q6_local_mean,
            "crystalline_fraction": o.crystalline_fraction,
        })),
    })
}

fn to_json(
    args: &PackArgs,
    packing: &Packing,
    stats: &Statistics,
    report: &caking_packing::PackReport,
    written: &[(PathBuf, &str)],
    timings: &[(&str, f64)],
) -> serde_json::Value {
    let d = packing.domain();
    let timing: serde_json::Map<String, serde_json::Value> =
        timings.iter().map(|(n, s)| (n.to_string(), json!(s))).collect();
    json!({
        "count": stats.count,
        "seed": args.seed,
        "target_porosity": args.porosity,
        "porosity": stats.porosity,
        "box_min": d.min.to_array(),
        "box_max": d.max.to_array(),
        "periodic": d.periodic(),
        "mean_radius": stats.mean_radius,
        "radius_range": stats.radius_range,
        "max_overlap": stats.max_overlap,
        "contacts": shell_json(&stats.contacts),
        "shells": stats.shells.iter().map(shell_json).collect::<Vec<_>>(),
        "gap_histogram": {
            "bin_width": stats.gap_histogram.bin_width,
            "counts": stats.gap_histogram.counts,
            "overlapping": stats.gap_histogram.overlapping,
        },
        "generation": {
            "growth_steps": report.growth_steps,
            "iterations": report.iterations,
            "neighbour_rebuilds": report.neighbour_rebuilds,
        },
        "files": written.iter().map(|(p, w)| json!({"path": p.display().to_string(), "kind": w})).collect::<Vec<_>>(),
        "seconds": timing,
    })
}
