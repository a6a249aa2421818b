//! Figure 7's REV examined at its peak: DEM against Rumpf as a product of measured factors
//! (the failure-plane census of `caking_engine::census`), and the rest before the pull
//! (between fixed layers, the seed's, against free and stress-free).

use std::path::Path;

use anyhow::{Context, Result};
use caking_engine::census::RumpfFactors;

use crate::fig7::{Fig7Config, MULTIPLES, NU_REF};
use crate::report::{Check, Report};
use crate::studies::{mean_std, Job, Outcome, Rest, RevOutcome};
use crate::table::{significant, Table};

/// The runs of the rest comparison: every saturation on the first
/// [`Fig7Config::free_rest_seeds`] packings, seed-major, resting free ([`Rest::FreeLayers`]);
/// on figure 7's REV these are figure 7's runs again resting free, on a REV of its own
/// ([`Fig7Config::rest_rev`]) the runs between fixed layers come first, then the same free.
pub fn free_rest_jobs(cfg: &Fig7Config) -> Vec<Job> {
    let specs = |rest: Rest| {
        let mut jobs = Vec::new();
        for &seed in cfg.seeds.iter().take(cfg.free_rest_seeds) {
            for m in MULTIPLES {
                let mut spec = cfg.spec(m * NU_REF, seed, cfg.velocity);
                if let Some(r) = &cfg.rest_rev {
                    (spec.particles, spec.velocity) = (r.particles, r.velocity);
                    spec.max_displacement_ratio = r.max_displacement_ratio;
                }
                spec.rest = rest;
                jobs.push(Job::Rev(spec));
            }
        }
        jobs
    };
    let mut jobs = match cfg.rest_rev {
        Some(_) => specs(Rest::FixedLayers),
        None => Vec::new(),
    };
    jobs.extend(specs(Rest::FreeLayers));
    jobs
}

/// The factors of one run at its peak, with the share of the bridges at the start of the
/// pull that were gone by the peak.
fn factors(run: &RevOutcome) -> Result<(RumpfFactors, f64)> {
    let census = run
        .curve
        .peak_census
        .context("a tensile curve has a census at its peak")?;
    let f = census
        .decompose(run.porosity, 2.0 * run.curve.radius)
        .with_context(|| {
            format!(
                "no Rumpf decomposition at nu = {}: {census:?}",
                run.spec.saturation
            )
        })?;
    let start = run.curve.samples[0].bridges as f64;
    Ok((f, 1.0 - census.bridges as f64 / start))
}

/// Mean over `runs` (seed-major, six saturations per seed) of `value` at saturation `m`.
fn mean_at(runs: &[&RevOutcome], seeds: usize, m: usize, value: &dyn Fn(&RevOutcome) -> f64) -> f64 {
    (0..seeds)
        .map(|s| value(runs[s * MULTIPLES.len() + m]))
        .sum::<f64>()
        / seeds as f64
}

/// Both sections of this module from the outcomes of [`Fig7Config::jobs`] (same order: the
/// six saturations on each packing, the speed check, the same resting free), into `dir`.
pub fn sections(dir: &Path, report: &mut Report, cfg: &Fig7Config, outcomes: &[Outcome]) -> Result<()> {
    let runs: Vec<&RevOutcome> = outcomes
        .iter()
        .map(|o| o.rev().context("figure 7 jobs are tensile runs"))
        .collect::<Result<_>>()?;
    let (seeds, main_runs) = (cfg.seeds.len(), cfg.seeds.len() * MULTIPLES.len());
    let (main, rest) = runs.split_at(main_runs);
    let free_seeds = cfg.free_rest_seeds.min(seeds);
    let free_runs = free_seeds * MULTIPLES.len();
    // Seed-major: each fixed run paired with its free run; figure 7's own first packings'
    // runs, or the runs between fixed layers on the comparison's own REV.
    let (fixed, free) = match &cfg.rest_rev {
        None => (main.get(..free_runs), rest.get(1..1 + free_runs)),
        Some(_) => (
            rest.get(1..1 + free_runs),
            rest.get(1 + free_runs..1 + 2 * free_runs),
        ),
    };
    let (fixed, free) = fixed
        .zip(free)
        .context("figure 7 runs every saturation resting free")?;
    decomposition_section(dir, report, main, seeds)?;
    if free_seeds == 0 {
        // `--fig7-free-rest 0`: no free runs, no protocol comparison.
        return Ok(());
    }
    let rev = match &cfg.rest_rev {
        None => format!("figure 7's REV ({} particles)", cfg.particles),
        Some(r) => format!(
            "a REV of its own: {} particles at {} m/s, not figure 7's {} (a free rest of figure 7's REV \
             costs as much as its run again)",
            r.particles, r.velocity, cfg.particles
        ),
    };
    rest_section(dir, report, fixed, free, (free_seeds, &rev))
}

/// The Rumpf decomposition of figure 7's runs (`main`: seed-major, as
/// [`Fig7Config::jobs`]): `dir/rumpf_decomposition.csv`, a report section and its checks.
pub fn decomposition_section(
    dir: &Path,
    report: &mut Report,
    main: &[&RevOutcome],
    seeds: usize,
) -> Result<()> {
    let all: Vec<(RumpfFactors, f64)> = main.iter().map(|r| factors(r)).collect::<Result<_>>()?;
    let at = |m: usize, v: &dyn Fn(&RumpfFactors, f64) -> f64| {
        (0..seeds)
            .map(|s| {
                let (f, lost) = &all[s * MULTIPLES.len() + m];
                v(f, *lost)
            })
            .sum::<f64>()
            / seeds as f64
    };
    let columns = [
        "saturation",
        "dem_over_rumpf",
        "count",
        "force",
        "orientation",
        "contacts",
        "product",
        "open_share",
        "lost_share",
        "sigma_bridges_pa",
        "sigma_pa",
        "sigma_rumpf_pa",
    ];
    let mut table = Table::new(&columns);
    let mut md = String::from(
        "| saturation [%] | DEM / Rumpf | crossing count | crossing force | orientation | contacts | product | stretched bridges | bridges lost since the pull started | bridges-only stress [Pa] |\n|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut worst_identity = 0.0f64;
    for m in 0..MULTIPLES.len() {
        let row = [
            main[m].spec.saturation,
            at(m, &|f, _| f.sigma / f.sigma_rumpf),
            at(m, &|f, _| f.count),
            at(m, &|f, _| f.force),
            at(m, &|f, _| f.orientation),
            at(m, &|f, _| f.contacts),
            at(m, &|f, _| f.product()),
            at(m, &|f, _| f.open_share),
            at(m, &|_, lost| lost),
            at(m, &|f, _| f.sigma_bridges),
            at(m, &|f, _| f.sigma),
            at(m, &|f, _| f.sigma_rumpf),
        ];
        md.push_str(&format!(
            "| {:.2} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1} % | {:.1} % | {} |\n",
            100.0 * row[0],
            row[1],
            row[2],
            row[3],
            row[4],
            row[5],
            row[6],
            100.0 * row[7],
            100.0 * row[8],
            significant(row[9], 4)
        ));
        table.push(row.to_vec());
        for s in 0..seeds {
            let (f, _) = &all[s * MULTIPLES.len() + m];
            worst_identity = worst_identity.max((f.product() / (f.sigma / f.sigma_rumpf) - 1.0).abs());
        }
    }
    table.write_csv(&dir.join("rumpf_decomposition.csv"))?;
    // The census's stress against the curve's peak: the same forces summed in another order.
    let worst_peak = main
        .iter()
        .zip(&all)
        .map(|(r, (f, _))| (f.sigma / r.strength() - 1.0).abs())
        .fold(0.0, f64::max);
    report.checks([
        Check::new(
            "fig7: the failure-plane census at the peak gives the peak's cross-section stress (rounding: 1e-9)",
            worst_peak < 1e-9,
            format!("largest relative difference {worst_peak:.1e}"),
        ),
        Check::new(
            "fig7: the Rumpf factors multiply to DEM / Rumpf (rounding: 1e-12)",
            worst_identity < 1e-12,
            format!("largest relative difference {worst_identity:.1e}"),
        ),
    ]);
    report.section(
        "Figure 7: why DEM sits below Rumpf",
        &format!(
            "Rumpf's strength (1 - eps) k F / (pi d^2) counts, per unit area of a plane, the bonds of an isotropic packing crossing it, \
3 (1 - eps) k / (2 pi d^2), each pulling with (2/3) F on average (the mean of F cos^2 theta over |cos theta|), and nothing pushing back. \
At the peak of each figure-7 run the census counts what crosses the run's own failure plane, the plane of the cross-section stress (midway between the layers), \
with k and F of the same state. DEM / Rumpf is then the product of four measured factors, each 1 where Rumpf's assumption holds:\n\n\
- **crossing count**: bridges crossing the plane per unit area over 3 (1 - eps) k / (2 pi d^2);\n\
- **crossing force**: the mean force of the crossing bridges over the mean bridge force F;\n\
- **orientation**: the sum of the crossing bridges' normal components over the sum of their forces, over Rumpf's 2/3;\n\
- **contacts**: the cross-section stress over the bridges-only one: what the contacts pushing across the plane leave of the bridges' pull.\n\n\
Means over {seeds} packings; `stretched bridges` have a positive gap, `lost` ruptured between the start of the pull and the peak. \
The seed reports DEM about 30 % away from Rumpf.\n\n{md}\nSeries: `fig7/rumpf_decomposition.csv`.\n"
        ),
    );
    Ok(())
}

/// The two rests compared on every saturation (`fixed`, `free`: seed-major runs of the same
/// specs but [`RevSpec::rest`](crate::studies::RevSpec)): `dir/rest.csv` and a section.
pub fn rest_section(
    dir: &Path,
    report: &mut Report,
    fixed: &[&RevOutcome],
    free: &[&RevOutcome],
    (seeds, rev): (usize, &str),
) -> Result<()> {
    let mut table = Table::new(&[
        "saturation",
        "fixed_start_pa",
        "fixed_strength_pa",
        "fixed_coordination",
        "free_start_pa",
        "free_strength_pa",
        "free_coordination",
        "free_over_fixed",
    ]);
    let mut md = String::from(
        "| saturation [%] | fixed: start [Pa] | fixed: strength [Pa] | fixed: k at peak | free: start [Pa] | free: strength [Pa] | free: k at peak | free / fixed (mean, range over packings) |\n|---|---|---|---|---|---|---|---|\n",
    );
    let start = |r: &RevOutcome| r.curve.samples[0].cross_section;
    let k = |r: &RevOutcome| r.curve.peak_sample().coordination;
    let strength = |r: &RevOutcome| r.strength();
    let mut ratios = Vec::new();
    for m in 0..MULTIPLES.len() {
        let paired: Vec<f64> = (0..seeds)
            .map(|s| free[s * MULTIPLES.len() + m].strength() / fixed[s * MULTIPLES.len() + m].strength())
            .collect();
        let (lo, hi) = paired
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| {
                (a.min(r), b.max(r))
            });
        let row = [
            fixed[m].spec.saturation,
            mean_at(fixed, seeds, m, &start),
            mean_at(fixed, seeds, m, &strength),
            mean_at(fixed, seeds, m, &k),
            mean_at(free, seeds, m, &start),
            mean_at(free, seeds, m, &strength),
            mean_at(free, seeds, m, &k),
            mean_std(&paired).0,
        ];
        md.push_str(&format!(
            "| {:.2} | {} | {} | {:.2} | {} | {} | {:.2} | {:.3} ({:.3}-{:.3}) |\n",
            100.0 * row[0],
            significant(row[1], 4),
            significant(row[2], 4),
            row[3],
            significant(row[4], 4),
            significant(row[5], 4),
            row[6],
            row[7],
            lo,
            hi,
        ));
        ratios.push(row[7]);
        table.push(row.to_vec());
    }
    table.write_csv(&dir.join("rest.csv"))?;
    let (lo, hi) = ratios
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| {
            (a.min(r), b.max(r))
        });
    let worst_start = free
        .iter()
        .map(|r| (start(r) / r.strength()).abs())
        .fold(0.0, f64::max);
    // A free body at rest carries no net force across any plane but its inertia, which the
    // rest's criterion (KE < 1e-6 N_b F R) keeps far below 5 % of the strength.
    report.checks([Check::new(
        "fig7: resting free, the REV starts the pull free of stress (below 5 % of its strength)",
        worst_start < 0.05,
        format!("largest |start| / strength {:.3}", worst_start),
    )]);
    report.section(
        "Figure 7: the rest before the pull",
        &format!(
            "`fixed`: the REV rests between its two boundary layers, held while it rests (the seed's REV \"placed between two walls\"; \
the shipped scene and figure 7). Its capillary contraction pulls on the layers, so the pull starts in tension. \
`free`: the same REV rests with nothing held (no fix_layers phase) and the layers are fixed only when the pull starts. \
Same packings ({seeds} per saturation, each free run paired with its fixed one), liquid, law and pull, on {rev}. Free over fixed strength: {lo:.3} to {hi:.3} (means over the packings).\n\n{md}\nSeries: `fig7/rest.csv`.\n"
        ),
    );
    Ok(())
}
