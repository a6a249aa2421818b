//! The bridge-law study: one REV (packing, liquid, numerics) pulled with each law of
//! [`Law::ALL`], the exact Young-Laplace bridge itself among them. Its table and plot, the
//! check that the tabulated law stands for the exact one in the REV, and which law the
//! seed's question deserves, from the strengths and wall times the runs measured.

use std::path::Path;

use anyhow::Result;

use crate::fig7::{DEFAULT_DT, DEFAULT_VELOCITY};
use crate::plot::{line_plot, Curve, PlotSpec};
use crate::report::Check;
use crate::studies::{Law, RevOutcome};
use crate::studies_report::{pct, StudyConfig, CRITERION};
use crate::table::{significant, Table};

/// The law study's runs by law and saturation: `runs` law-major over [`Law::ALL`], each law
/// over `cfg.law_saturations` (the order of [`StudyConfig::law_jobs`]).
struct LawRuns<'a> {
    runs: &'a [&'a RevOutcome],
    saturations: usize,
}

impl<'a> LawRuns<'a> {
    fn run(&self, law: Law, saturation_index: usize) -> &'a RevOutcome {
        let li = Law::ALL
            .iter()
            .position(|l| *l == law)
            .expect("a law of Law::ALL");
        self.runs[li * self.saturations + saturation_index]
    }

    /// `law`'s strength over `reference`'s, minus 1, at every saturation.
    fn relative(&self, law: Law, reference: Law) -> Vec<f64> {
        (0..self.saturations)
            .map(|s| self.run(law, s).strength() / self.run(reference, s).strength() - 1.0)
            .collect()
    }

    /// `law`'s summed wall time over the toroidal law's.
    fn cost(&self, law: Law) -> f64 {
        let wall = |l: Law| {
            (0..self.saturations)
                .map(|s| self.run(l, s).wall_time_s)
                .sum::<f64>()
        };
        wall(law) / wall(Law::Toroidal)
    }
}

/// The element of `xs` largest in magnitude, as a signed percentage.
fn largest(xs: &[f64]) -> String {
    xs.iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .map_or("-".into(), pct)
}

/// The law study's table (`laws.csv`, `laws.svg`) and section, and its check: the
/// tabulated law, which exists to stand for the exact bridge at a closed form's cost, gives
/// the exact law's REV strength within [`CRITERION`] (the accuracy asked of every numerical
/// choice) at every saturation.
pub(crate) fn law_section(
    cfg: &StudyConfig,
    laws: &[&RevOutcome],
    dir: &Path,
    md: &mut String,
    checks: &mut Vec<Check>,
) -> Result<()> {
    let by = LawRuns {
        runs: laws,
        saturations: cfg.law_saturations.len(),
    };
    let mut t = Table::new(&[
        "law_index",
        "saturation",
        "peak_stress_pa",
        "relative_to_toroidal",
        "coordination",
        "mean_bridge_force_n",
        "ruptured_at_once",
        "wall_time_s",
    ]);
    md.push_str(&format!(
        "### Bridge law\n\n{} particles (packing {}), {} m/s, dt = {:e} s, the same packing and \
         liquid for each law (law index into {:?}). `young-laplace` is the exact bridge itself, \
         each bridge's force from its prepared interpolant of the exact solution; `tabulated` is \
         the exact bridge's table. `ruptured at once`: pairs within 0.3 R beyond the law's \
         rupture gap for the bridge volume.\n\n\
         | law | saturation [%] | strength [Pa] | vs toroidal | k at peak | F at peak [N] | ruptured at once | wall time [s] |\n\
         |---|---|---|---|---|---|---|---|\n",
        cfg.particles,
        cfg.seed,
        DEFAULT_VELOCITY,
        DEFAULT_DT,
        Law::ALL.iter().map(|l| l.name()).collect::<Vec<_>>()
    ));
    let mut curves = Vec::new();
    for (li, &law) in Law::ALL.iter().enumerate() {
        let mut pts = Vec::new();
        for (si, &nu) in cfg.law_saturations.iter().enumerate() {
            let r = by.run(law, si);
            let vs_toroidal = r.strength() / by.run(Law::Toroidal, si).strength() - 1.0;
            let pk = r.curve.peak_sample();
            t.push(vec![
                li as f64,
                nu,
                r.strength(),
                vs_toroidal,
                pk.coordination,
                pk.mean_bridge_force,
                r.liquid.ruptured_at_once as f64,
                r.wall_time_s,
            ]);
            md.push_str(&format!(
                "| {} | {:.2} | {} | {} | {:.2} | {} | {} | {:.1} |\n",
                law.name(),
                100.0 * nu,
                significant(r.strength(), 4),
                pct(vs_toroidal),
                pk.coordination,
                significant(pk.mean_bridge_force, 4),
                r.liquid.ruptured_at_once,
                r.wall_time_s
            ));
            pts.push((100.0 * nu, r.strength() / 1e3));
        }
        curves.push(Curve {
            label: law.name().into(),
            points: pts,
            dashed: false,
            colour: li,
        });
    }
    t.write_csv(&dir.join("laws.csv"))?;
    line_plot(
        &dir.join("laws.svg"),
        &PlotSpec {
            title: "Bridge law: strength against saturation, same REV",
            x_label: "saturation degree [%]",
            y_label: "strength [kPa]",
            x_log: false,
            y_log: false,
        },
        &curves,
    )?;
    md.push_str("\n![laws](studies/laws.svg)\n\n");
    let table_vs_exact = by.relative(Law::Tabulated, Law::YoungLaplace);
    checks.push(Check::new(
        format!(
            "studies: the tabulated law within 2 % of the exact young-laplace law in the REV at every \
             saturation ({} particles)",
            cfg.particles
        ),
        table_vs_exact.iter().all(|d| d.abs() <= CRITERION),
        cfg.law_saturations
            .iter()
            .zip(&table_vs_exact)
            .map(|(nu, d)| format!("{} at nu {:.2} %", pct(*d), 100.0 * nu))
            .collect::<Vec<_>>()
            .join(", "),
    ));
    Ok(())
}

/// What the exact law may cost, in wall time over the toroidal law's, to count as
/// affordable: the 1.5x that the engine's per-step target allows the exact law over a
/// closed form.
const AFFORDABLE_COST: f64 = 1.5;

/// The defaults' bullet on the bridge law: figure 7 keeps the seed's toroidal law; which law
/// the seed's question deserves follows from what the exact bridge moves and what it costs,
/// as the study measured them (the exact law where it is affordable, [`AFFORDABLE_COST`]).
pub(crate) fn law_choice(cfg: &StudyConfig, laws: &[&RevOutcome]) -> String {
    let by = LawRuns {
        runs: laws,
        saturations: cfg.law_saturations.len(),
    };
    let exact = by.relative(Law::YoungLaplace, Law::Toroidal);
    let span = match (exact.first(), exact.last()) {
        (Some(a), Some(b)) => format!(
            "{} at the lowest saturation to {} at the highest",
            pct(*a),
            pct(*b)
        ),
        _ => "-".into(),
    };
    let understates = if exact.iter().all(|d| *d > 0.0) {
        ", so the toroidal model understates the strength"
    } else {
        ""
    };
    let cost = by.cost(Law::YoungLaplace);
    let verdict = if cost <= AFFORDABLE_COST {
        format!(
            "The exact law is affordable (at most {AFFORDABLE_COST} times the toroidal cost), so the \
             seed's question, how strong the cake is at a saturation, deserves the exact law; \
             `caking tensile` uses it by default."
        )
    } else {
        format!(
            "The exact law costs more than {AFFORDABLE_COST} times the toroidal law; where that is too \
             dear, the tabulated law is the closest cheaper choice."
        )
    };
    format!(
        "- **Bridge law: toroidal for figure 7.** Figure 7 keeps the seed's toroidal model, so that \
         it compares with the seed. On the same REV the exact Young-Laplace bridge gives a strength \
         {span} against the toroidal model's{understates}. That is a model difference, not a \
         numerical error, so it does not enter the 2 %; it enters figure 7's error budget as the \
         law part. The tabulated law departs from the exact one by at most {}, Willett numeric by \
         at most {}. The exact law's runs cost {cost:.2} times the toroidal ones in wall time \
         (tabulated {:.2}, Willett numeric {:.2}). {verdict}\n",
        largest(&by.relative(Law::Tabulated, Law::YoungLaplace)),
        largest(&by.relative(Law::WillettNumeric, Law::YoungLaplace)),
        by.cost(Law::Tabulated),
        by.cost(Law::WillettNumeric),
    )
}
