//! Validation of `caking` against the seed paper, exact solutions and the peer codes:
//! one module per figure or study, and `cargo xtask validate`, which writes
//! `target/validation/REPORT.md`, the figures (SVG) and each figure's series (CSV).

pub mod accuracy;
pub mod bridge_figures;
pub mod failure_plane;
pub mod fig7;
pub mod fig7_budget;
mod law_study;
pub mod peers;
pub mod plot;
pub mod report;
pub mod rumpf;
pub mod stated_values;
pub mod studies;
pub mod studies_report;
pub mod study_campaigns;
pub mod table;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use caking_capillary::LawKind;

use crate::plot::{Curve, LabelledPoint, PlotSpec};
use crate::report::Report;
use crate::table::Table;

/// Where criterion writes its estimates: `criterion/` in cargo's target folder
/// (`CARGO_TARGET_DIR` where set, else `target/` of the workspace `root`).
pub fn criterion_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|t| if t.is_absolute() { t } else { root.join(t) })
        .unwrap_or_else(|| root.join("target"))
        .join("criterion")
}

/// The workspace root (the folder above `validation/`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("validation/ sits in the workspace")
        .to_path_buf()
}

/// Options of `cargo xtask validate`.
#[derive(Debug, Clone, Default)]
pub struct ValidateOptions {
    /// Run the slow, paper-speed campaign.
    pub full: bool,
    /// Figure 7 on the seed's 10 000-sphere REV ([`fig7::Fig7Config::seed_rev`]): the
    /// default, named for scripts that asked for it before it was.
    pub seed_rev: bool,
    /// The quick figure 7 on 2 500 spheres ([`fig7::Fig7Config::quick`]).
    pub quick: bool,
    /// Do not run the criterion bench; use the estimates already under target/criterion.
    pub no_bench: bool,
    /// Run only these sections (`--only bridges,accuracy,peers,fig7,studies`); empty: all.
    pub only: Vec<String>,
    /// Figure 7 overrides: particles, top-layer speed [m/s], packings
    /// (`--fig7-particles N --fig7-velocity V --fig7-seeds K`).
    pub fig7_particles: Option<usize>,
    /// See `fig7_particles`.
    pub fig7_velocity: Option<f64>,
    /// See `fig7_particles`.
    pub fig7_seeds: Option<usize>,
    /// End of figure 7's pulls over R (`--fig7-displacement R`).
    pub fig7_displacement: Option<f64>,
    /// Packings figure 7 reruns resting free, 0 for none (`--fig7-free-rest K`).
    pub fig7_free_rest: Option<usize>,
}

impl ValidateOptions {
    /// Parses the arguments after `validate`.
    pub fn parse(args: &[String]) -> Result<Self> {
        let mut o = ValidateOptions::default();
        let mut args = args.iter();
        while let Some(a) = args.next() {
            match a.as_str() {
                "--full" => o.full = true,
                "--seed-rev" => o.seed_rev = true,
                "--quick" => o.quick = true,
                "--no-bench" => o.no_bench = true,
                "--only" => {
                    let list = args
                        .next()
                        .context("--only needs a list, e.g. --only fig7,studies")?;
                    for s in list.split(',') {
                        if !SECTIONS.contains(&s) {
                            bail!(
                                "unknown section '{s}' for --only (known: {})",
                                SECTIONS.join(", ")
                            );
                        }
                        o.only.push(s.to_string());
                    }
                }
                "--fig7-displacement" => {
                    o.fig7_displacement = Some(value(a, &mut args, "in (0, 5] (radii)", |x: &f64| {
                        x.is_finite() && *x > 0.0 && *x <= 5.0
                    })?)
                }
                "--fig7-free-rest" => {
                    let seeds = fig7::SEEDS.len();
                    o.fig7_free_rest = Some(value(a, &mut args, &format!("in 0..={seeds}"), |n| *n <= seeds)?)
                }
                "--fig7-particles" => {
                    o.fig7_particles = Some(value(a, &mut args, "a positive number", |n| *n > 0)?)
                }
                "--fig7-seeds" => {
                    let seeds = fig7::SEEDS.len();
                    o.fig7_seeds = Some(value(a, &mut args, &format!("in 1..={seeds}"), |n| {
                        (1..=seeds).contains(n)
                    })?)
                }
                "--fig7-velocity" => {
                    o.fig7_velocity = Some(value(a, &mut args, "a positive number", |x: &f64| {
                        x.is_finite() && *x > 0.0
                    })?)
                }
                other => bail!(
                    "unknown option '{other}' for validate (known: --full, --quick, --no-bench, --only LIST, \
                     --seed-rev, --fig7-particles N, --fig7-velocity V, --fig7-seeds K, --fig7-displacement R, \
                     --fig7-free-rest K)"
                ),
            }
        }
        let presets: Vec<&str> = [
            (o.full, "--full"),
            (o.seed_rev, "--seed-rev"),
            (o.quick, "--quick"),
        ]
        .into_iter()
        .filter_map(|(given, name)| given.then_some(name))
        .collect();
        if presets.len() > 1 {
            bail!(
                "{} each choose figure 7's settings: give one",
                presets.join(" and ")
            );
        }
        Ok(o)
    }

    /// Whether section `name` (one of [`SECTIONS`]) runs.
    pub fn runs(&self, name: &str) -> bool {
        self.only.is_empty() || self.only.iter().any(|s| s == name)
    }
}

/// The value after option `option` in `args`, parsed and accepted by `accept`; otherwise an
/// error naming the option, the value as typed and what it should be (`requirement`).
fn value<'a, T: std::str::FromStr>(
    option: &str,
    args: &mut impl Iterator<Item = &'a String>,
    requirement: &str,
    accept: impl Fn(&T) -> bool,
) -> Result<T> {
    let v = args.next().with_context(|| format!("{option} needs a value"))?;
    v.parse()
        .ok()
        .filter(|x| accept(x))
        .with_context(|| format!("{option}: '{v}' is not {requirement}"))
}

/// Section names of `--only`.
pub const SECTIONS: [&str; 5] = ["bridges", "accuracy", "peers", "fig7", "studies"];

/// Curves of a long table grouped by the value of one column.
fn curves_by(table: &Table, group: usize, x: usize, y: usize, label: impl Fn(f64) -> String) -> Vec<Curve> {
    let mut curves: Vec<(f64, Curve)> = Vec::new();
    for row in &table.rows {
        let key = row[group];
        match curves.iter_mut().find(|(k, _)| *k == key) {
            Some((_, c)) => c.points.push((row[x], row[y])),
            None => {
                let colour = curves.len();
                let points = vec![(row[x], row[y])];
                curves.push((
                    key,
                    Curve {
                        label: label(key),
                        points,
                        dashed: false,
                        colour,
                    },
                ));
            }
        }
    }
    curves.into_iter().map(|(_, c)| c).collect()
}

/// Seed figures 2-4: series, plots, checks.
fn bridge_figures_section(out: &Path, report: &mut Report) -> Result<()> {
    use bridge_figures as bf;
    eprintln!("[validate] seed figures 2-4 (toroidal bridge)");
    let fig2 = bf::figure2();
    fig2.write_csv(&out.join("fig2/radii.csv"))?;
    let window = bf::condensation_window();
    window.write_csv(&out.join("fig2/window.csv"))?;
    let mut curves = Vec::new();
    for (i, c) in curves_by(&fig2, 0, 1, 2, |g| format!("rho1/R, s/R = {g}"))
        .into_iter()
        .enumerate()
    {
        curves.push(c);
        let mut rho2 = curves_by(&fig2, 0, 1, 3, |g| format!("rho2/R, s/R = {g}")).remove(i);
        rho2.dashed = true;
        curves.push(rho2);
    }
    for c in &mut curves {
        c.points.retain(|p| p.1.abs() < 2.0);
    }
    plot::line_plot(
        &out.join("fig2/radii.svg"),
        &PlotSpec {
            title: "Fig. 2: principal radii of the toroidal bridge (theta = 0)",
            x_label: "filling angle psi [deg]",
            y_label: "rho / R",
            x_log: false,
            y_log: false,
        },
        &curves,
    )?;

    let fig3 = bf::figure3(LawKind::Toroidal)?;
    fig3.write_csv(&out.join("fig3/force_gap_toroidal.csv"))?;
    let exact3 = bf::figure3_exact();
    let mut curves = curves_by(&fig3, 0, 1, 2, |v| format!("toroidal V* = {v}"));
    match &exact3 {
        Ok(t) => {
            t.write_csv(&out.join("fig3/force_gap_exact.csv"))?;
            for mut c in curves_by(t, 0, 1, 2, |v| format!("exact V* = {v}")) {
                c.dashed = true;
                curves.push(c);
            }
        }
        Err(e) => eprintln!("  exact curves for figure 3 unavailable: {e}"),
    }
    plot::line_plot(
        &out.join("fig3/force_gap.svg"),
        &PlotSpec {
            title: "Fig. 3: capillary force against gap (theta = 0)",
            x_label: "2h* = s / R",
            y_label: "F* = F / (gamma d)",
            x_log: false,
            y_log: false,
        },
        &curves,
    )?;

    let fig4 = bf::figure4();
    fig4.write_csv(&out.join("fig4/force_filling_angle.csv"))?;
    plot::line_plot(
        &out.join("fig4/force_filling_angle.svg"),
        &PlotSpec {
            title: "Fig. 4: capillary force against filling angle (theta = 0)",
            x_label: "filling angle psi [deg]",
            y_label: "F* = F / (gamma d)",
            x_log: false,
            y_log: false,
        },
        &curves_by(&fig4, 0, 1, 2, |g| format!("2h* = {g}")),
    )?;

    report.checks(bf::seed_checks(&fig3, &fig4));
    report.checks(stated_values::checks());
    let mut window_md = String::from("| s/R | psi_min [deg] | psi_max [deg] |\n|---|---|---|\n");
    for r in &window.rows {
        window_md.push_str(&format!("| {:.2} | {:.3} | {:.3} |\n", r[0], r[1], r[2]));
    }
    report.section(
        "Seed figures 2-4: the toroidal bridge",
        &format!(
            "Figure 2, principal radii (solid rho1, dashed rho2): the condensation window is where \
             rho2 >= rho1 > 0.\n\n![fig2](fig2/radii.svg)\n\n{window_md}\n\
             Figure 3, F* against gap, toroidal boundary force (solid) and the exact Young-Laplace \
             bridge (dashed) for the same volumes.\n\n![fig3](fig3/force_gap.svg)\n\n\
             Figure 4, F* against filling angle over the condensation window.\n\n\
             ![fig4](fig4/force_filling_angle.svg)\n\nSeries: `fig2/*.csv`, `fig3/*.csv`, `fig4/*.csv`.\n"
        ),
    );
    Ok(())
}

/// Runs the criterion benches of the bridge laws (per call) and of the engine's bridge loop
/// (per bridge-step) unless told not to.
fn run_law_bench(root: &Path, options: &ValidateOptions) -> Result<()> {
    if options.no_bench {
        eprintln!("[validate] --no-bench: using the criterion estimates already in target/criterion");
        return Ok(());
    }
    for (package, bench, filter) in [
        ("caking-capillary", "laws", "law/"),
        ("caking-engine", "bridge_loop", "bridge_loop/"),
    ] {
        eprintln!("[validate] criterion bench (cargo bench -p {package} --bench {bench})");
        let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
            .current_dir(root)
            .args(["bench", "-p", package, "--bench", bench, "--", "--noplot", filter])
            .status()
            .context("running cargo bench")?;
        if !status.success() {
            bail!("cargo bench -p {package} --bench {bench} failed: {status}");
        }
    }
    Ok(())
}

/// Accuracy of every law against the exact bridge, beside its cost.
fn accuracy_section(root: &Path, out: &Path, options: &ValidateOptions, report: &mut Report) -> Result<()> {
    eprintln!(
        "[validate] exact Young-Laplace grid: {} volumes x {} angles x {} gaps",
        accuracy::GRID_VOLUMES.len(),
        accuracy::GRID_THETAS.len(),
        accuracy::GRID_GAP_FRACTIONS.len()
    );
    let start = Instant::now();
    let (points, failures) = accuracy::exact_grid()?;
    eprintln!(
        "  {} exact points in {:.1} s, {} failures",
        points.len(),
        start.elapsed().as_secs_f64(),
        failures.len()
    );
    let expected =
        accuracy::GRID_VOLUMES.len() * accuracy::GRID_THETAS.len() * accuracy::GRID_GAP_FRACTIONS.len();
    report.checks([report::Check::new(
        "accuracy grid: exact solver answers at every grid point",
        failures.is_empty() && points.len() == expected,
        if failures.is_empty() {
            format!("{} of {expected} points", points.len())
        } else {
            format!(
                "{} of {expected} points; failures: {}",
                points.len(),
                failures.join("; ")
            )
        },
    )]);
    let (stats, long) = accuracy::compare_laws(&points);
    long.write_csv(&out.join("accuracy/errors.csv"))?;
    run_law_bench(root, options)?;
    let times = accuracy::criterion_estimates(&criterion_dir(root));
    let mut md = String::from(
        "| law | median abs. error | max abs. error | worst point (V*, theta, s/R) | no bridge where exact has one | ns / evaluation |\n|---|---|---|---|---|---|\n",
    );
    let mut summary = Table::new(&[
        "law_index",
        "median_abs_error",
        "max_abs_error",
        "missing",
        "compared",
        "ns_per_eval",
    ]);
    let mut scatter = Vec::new();
    let ns_of = |kind: LawKind| times.get(&format!("law/{}", kind.name())).copied();
    for s in &stats {
        let ns = ns_of(s.kind);
        md.push_str(&format!(
            "| {} | {:.2} % | {:.2} % | ({}, {}, {:.4}) | {} of {} | {} |\n",
            s.kind,
            100.0 * s.median_abs_error,
            100.0 * s.max_abs_error,
            s.worst_point.0,
            s.worst_point.1,
            s.worst_point.2,
            s.missing,
            s.missing + s.compared + s.errors,
            ns.map_or("not measured".into(), |t| format!("{t:.0}")),
        ));
        let index = LawKind::ALL.iter().position(|k| *k == s.kind).unwrap_or(0);
        summary.push(vec![
            index as f64,
            s.median_abs_error,
            s.max_abs_error,
            s.missing as f64,
            s.compared as f64,
            ns.unwrap_or(f64::NAN),
        ]);
        if let Some(t) = ns {
            scatter.push(LabelledPoint {
                label: s.kind.name().into(),
                x: t,
                y: 100.0 * s.median_abs_error.max(1e-6),
            });
        }
    }
    if let Some(t) = ns_of(LawKind::YoungLaplace) {
        md.push_str(&format!(
            "| young-laplace (reference) | 0 | 0 | - | - | {t:.0} |\n"
        ));
    }
    let prepared_md = prepared_table(root, &points, &times, report);
    summary.write_csv(&out.join("accuracy/summary.csv"))?;
    if !scatter.is_empty() {
        plot::labelled_scatter_loglog(
            &out.join("accuracy/error_vs_cost.svg"),
            &PlotSpec {
                title: "Bridge laws: median force error against the exact bridge vs cost",
                x_label: "time per evaluation [ns] (criterion, 1 thread)",
                y_label: "median |F / F_exact - 1| [%]",
                x_log: true,
                y_log: true,
            },
            &scatter,
        )?;
    }
    report.checks([report::Check::new(
        "accuracy table: every law has a measured time per evaluation",
        stats.iter().all(|s| ns_of(s.kind).is_some()),
        format!(
            "{} of {} laws timed",
            stats.iter().filter(|s| ns_of(s.kind).is_some()).count(),
            stats.len()
        ),
    )]);
    report.section(
        "Accuracy against cost of the bridge laws",
        &format!(
            "Force error of every law relative to the exact Young-Laplace bridge over V* in {:?}, \
             theta in {:?} deg and gaps s/s_c in {:?} of the exact rupture gap s_c (equal spheres, \
             R = 2.285 um). Points where a law has already ruptured are counted, not compared. \
             Times: criterion bench `law/<name>` of caking-capillary on this machine, one thread.\n\n{md}\n\
             ![error vs cost](accuracy/error_vs_cost.svg)\n\nSeries: `accuracy/errors.csv` \
             (law_index into {:?}), `accuracy/summary.csv`.\n\n\
             The prepared forms (`BridgeLaw::prepare`, the engine's one per-bridge entry point: \
             closed forms their own formula, the tabulated law its table contracted at the bridge's \
             volume and angle, toroidal and exact laws an interpolant within 1e-6 of the law) on the \
             same grid, against the exact bridge; costs: criterion `law/prepared-<name>` (one \
             prepared evaluation) and `bridge_loop/<name>` of caking-engine (the engine's whole \
             bridge loop on a 1 000-sphere REV, one thread, per bridge and step).\n\n{prepared_md}\n",
            accuracy::GRID_VOLUMES,
            accuracy::GRID_THETAS,
            accuracy::GRID_GAP_FRACTIONS,
            LawKind::ALL.iter().map(|k| k.name()).collect::<Vec<_>>(),
        ),
    );
    Ok(())
}

/// The accuracy table of the laws' prepared forms (what the engine evaluates per bridge and
/// step) against the exact `points`, with their costs: `times` (criterion `law/...` means
/// [ns]) and the engine's bridge loop per bridge-step (criterion `bridge_loop/<law>`); adds
/// the check that every law prepares on the whole grid and is timed.
fn prepared_table(
    root: &Path,
    points: &[accuracy::ExactPoint],
    times: &std::collections::BTreeMap<String, f64>,
    report: &mut Report,
) -> String {
    let prepared = accuracy::compare_prepared(points);
    let criterion = criterion_dir(root);
    let per_step =
        |kind: LawKind| accuracy::criterion_per_element(&criterion, &format!("bridge_loop/{}", kind.name()));
    let mut prepared_md = String::from(
        "| law (prepared) | median abs. error | max abs. error | no bridge where exact has one | failed | ns / prepared evaluation | ns / bridge-step in the engine |\n|---|---|---|---|---|---|---|\n",
    );
    for s in &prepared {
        prepared_md.push_str(&format!(
            "| {} | {:.2e} | {:.2e} | {} of {} | {} | {} | {} |\n",
            s.kind,
            s.median_abs_error,
            s.max_abs_error,
            s.missing,
            s.missing + s.compared + s.errors,
            s.errors,
            times
                .get(&format!("law/prepared-{}", s.kind.name()))
                .map_or("not measured".into(), |t| format!("{t:.0}")),
            per_step(s.kind).map_or("not measured".into(), |t| format!("{t:.1}")),
        ));
    }
    report.checks([report::Check::new(
        "prepared forms: every law prepared on the whole grid, and timed in the engine's bridge loop",
        prepared
            .iter()
            .all(|s| s.errors == 0 && per_step(s.kind).is_some()),
        prepared
            .iter()
            .map(|s| {
                format!(
                    "{}: {} failed, {}",
                    s.kind,
                    s.errors,
                    per_step(s.kind).map_or("not timed".into(), |t| format!("{t:.1} ns/bridge-step"))
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
    )]);
    prepared_md
}

/// `cargo xtask validate [--full] [--no-bench]`.
pub fn run_validate(args: &[String]) -> Result<()> {
    let options = ValidateOptions::parse(args)?;
    let root = workspace_root();
    let out = root.join("target/validation");
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let start = Instant::now();
    let mut report = Report::default();
    if options.runs("bridges") {
        bridge_figures_section(&out, &mut report)?;
    }
    if options.runs("accuracy") {
        accuracy_section(&root, &out, &options, &mut report)?;
    }
    if options.runs("peers") {
        peers::peer_section(&root, &out, &mut report)?;
    }
    if options.runs("fig7") || options.runs("studies") {
        studies_report::rev_sections(&out, &mut report, &options)?;
    }
    let preamble = format!(
        "Written by `cargo xtask validate{}` in {:.0} s. Figures are SVG beside this file; every \
         figure's series is CSV in its folder.",
        if options.full { " --full" } else { "" },
        start.elapsed().as_secs_f64()
    );
    report.write(&out.join("REPORT.md"), &preamble)?;
    eprintln!(
        "[validate] wrote {} ({} failed checks) in {:.0} s",
        out.join("REPORT.md").display(),
        report.failures(),
        start.elapsed().as_secs_f64()
    );
    if report.failures() > 0 {
        bail!(
            "{} validation checks failed: see {}",
            report.failures(),
            out.join("REPORT.md").display()
        );
    }
    Ok(())
}
