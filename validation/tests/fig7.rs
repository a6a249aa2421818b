//! The figure-7 pipeline on a small REV: one packing, two saturations (1x and 20x the
//! seed's 0.64 %), the strength rises with the liquid (seed fig. 7), Rumpf uses the run's
//! own k and F, and the curve table holds every sample; and the whole figure-7 section on
//! tiny REVs writes `strength.csv` with exactly the issue's columns (the error budget's
//! study parts absent when no study ran).

use std::f64::consts::PI;

use caking_validation::fig7::{
    curve_table, figure7_section, radius, run_rev_on, seed_packing, Fig7Config, RestRev, MULTIPLES, NU_REF,
};
use caking_validation::report::Report;
use caking_validation::studies::{run_jobs, Law, Rest, RevSpec};

fn spec(particles: usize, seed: u64, saturation: f64) -> RevSpec {
    RevSpec {
        particles,
        seed,
        saturation,
        velocity: 0.2,
        dt: 2.5e-9,
        law: Law::Toroidal,
        max_displacement_ratio: 0.3,
        stop_below_fraction: None,
        rest: Rest::FixedLayers,
    }
}

#[test]
fn strength_rises_with_saturation_and_rumpf_uses_the_runs_statistics() {
    let packing = seed_packing(300, 3).unwrap();
    let pores = packing.domain().volume() - packing.solid_volume();
    let mut strengths = Vec::new();
    for nu in [NU_REF, 20.0 * NU_REF] {
        let run = run_rev_on(&packing, &spec(300, 3, nu), &mut |_| {}).unwrap();
        // Liquid given = nu V_pores (the definition of the saturation degree); a sum of
        // equal terms, rounding only.
        assert!((run.liquid.liquid / (nu * pores) - 1.0).abs() < 1e-12);
        assert!(run.equilibrium.converged, "{:?}", run.equilibrium);
        let pk = run.curve.peak_sample();
        // physics.md section 8 by hand: ((1 - eps)/pi) k F / d^2 and ((1 - eps)/eps) F / d^2.
        let d = 2.0 * radius();
        let by_hand_k = (1.0 - 0.5) / PI * pk.coordination * pk.mean_bridge_force / (d * d);
        let by_hand_eps = pk.mean_bridge_force / (d * d);
        // The packing's porosity is 0.5 to rounding (caking-packing sizes the box exactly).
        assert!(
            (run.rumpf_k / by_hand_k - 1.0).abs() < 1e-9,
            "{} vs {by_hand_k}",
            run.rumpf_k
        );
        assert!((run.rumpf_eps / by_hand_eps - 1.0).abs() < 1e-9);
        let table = curve_table(&run);
        assert_eq!(table.rows.len(), run.curve.samples.len());
        assert_eq!(
            table.column("cross_section_pa").unwrap()[run.curve.peak],
            run.curve.strength
        );
        strengths.push(run.curve.strength);
    }
    // Seed fig. 7: 20 times the liquid gives a stronger REV.
    assert!(strengths[1] > strengths[0], "{strengths:?}");
}

/// A figure-7 CSV with this `header`, one row per saturation, as text cells.
fn read_cells(path: &std::path::Path, header: &str) -> Vec<Vec<String>> {
    let mut reader = csv::Reader::from_path(path).unwrap();
    let columns: Vec<&str> = reader.headers().unwrap().iter().collect();
    assert_eq!(columns.join(","), header);
    let rows: Vec<Vec<String>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), MULTIPLES.len());
    rows
}

/// A figure-7 CSV with this `header`, one row per saturation, as numbers.
fn read_table(path: &std::path::Path, header: &str) -> Vec<Vec<f64>> {
    read_cells(path, header)
        .iter()
        .map(|r| r.iter().map(|x| x.parse().unwrap()).collect())
        .collect()
}

/// Figure 7 on 40-particle REVs, two packings, both resting free on figure 7's REV.
fn tiny_figure() -> Fig7Config {
    Fig7Config {
        particles: 40,
        velocity: 0.2,
        dt: 2.5e-9,
        seeds: vec![5, 6],
        check_velocity: 0.1,
        check_saturation: 4.0 * NU_REF,
        max_displacement_ratio: 0.4,
        free_rest_seeds: 2,
        rest_rev: None,
    }
}

/// The section on 40-particle REVs (two packings): `strength.csv` has exactly the columns
/// the report promises and one row per saturation holding the mean over the packings; every curve
/// and the per-packing table are written; the section and its checks are in the report.
#[test]
fn figure7_section_writes_the_issue_columns_and_seed_means() {
    let cfg = tiny_figure();
    let jobs = cfg.jobs();
    // Six saturations on two packings, the speed check, the six again resting free.
    assert_eq!(jobs.len(), 2 * MULTIPLES.len() + 1 + 2 * MULTIPLES.len());
    let outcomes = run_jobs(&jobs, 2, false).unwrap();
    let dir = std::env::temp_dir().join(format!("caking-fig7-test-{}", std::process::id()));
    let mut report = Report::default();
    // No studies ran: the error budget's study parts are absent, but the speed part, which
    // figure 7's own speed check gives.
    figure7_section(&dir, &mut report, &cfg, &outcomes, None).unwrap();
    caking_validation::failure_plane::sections(&dir.join("fig7"), &mut report, &cfg, &outcomes).unwrap();
    let cells = read_cells(
        &dir.join("fig7/strength.csv"),
        "saturation,peak_stress_pa,rumpf_k_pa,rumpf_eps_pa,coordination,mean_bridge_force_n,wall_time_s,\
         packings,std_pa,standard_error_pa,dt_part_percent,dt_source,speed_part_percent,speed_source,\
         size_part_percent,size_source,law_part_percent,law_source,discretisation_percent",
    );
    // The check (job 12, half the speed) against the same packing's run at its saturation
    // (job 2, 4 x 0.64 %), in percent.
    let check = outcomes[2 * MULTIPLES.len()].rev().unwrap();
    let reference = outcomes[2].rev().unwrap();
    assert_eq!(
        (reference.spec.saturation, reference.spec.seed),
        (check.spec.saturation, check.spec.seed)
    );
    let speed_percent = 100.0 * (check.strength() / reference.strength() - 1.0);
    for row in &cells {
        // dt and size absent: no discretisation sum.
        assert_eq!(row[18], "", "{row:?}");
        for (k, part) in row[10..18].chunks(2).enumerate() {
            if k == 1 {
                let got: f64 = part[0].parse().unwrap();
                assert!(
                    (got - speed_percent).abs() <= 1e-12 * speed_percent.abs(),
                    "{row:?}"
                );
                assert!(
                    part[1].starts_with("figure 7's own speed check: 0.1 m/s against figure 7's 0.2 m/s"),
                    "{row:?}"
                );
                continue;
            }
            assert_eq!(part[0], "", "{row:?}");
            assert!(part[1].starts_with("not measured in this run: the "), "{row:?}");
            assert!(part[1].ends_with(".toml) did not run"), "{row:?}");
        }
    }
    let rows: Vec<Vec<f64>> = cells
        .iter()
        .map(|r| r[..10].iter().map(|x| x.parse().unwrap()).collect())
        .collect();
    for (m, row) in rows.iter().enumerate() {
        // Saturation m of packing s is job s * 6 + m; the row holds the plain mean.
        let a = outcomes[m].rev().unwrap().strength();
        let b = outcomes[MULTIPLES.len() + m].rev().unwrap().strength();
        assert_eq!(row[0], MULTIPLES[m] * NU_REF);
        // Mean of two numbers, printed by the CSV writer with full precision: rounding only.
        assert!((row[1] / (0.5 * (a + b)) - 1.0).abs() < 1e-12, "{row:?} {a} {b}");
        // Two packings: std = |a - b| / sqrt(2), standard error = |a - b| / 2.
        assert_eq!(row[7], 2.0);
        assert!(
            (row[8] - (a - b).abs() / 2f64.sqrt()).abs() <= 1e-9 * row[1],
            "{row:?}"
        );
        assert!((row[9] - 0.5 * (a - b).abs()).abs() <= 1e-9 * row[1], "{row:?}");
        assert!(std::fs::metadata(dir.join(format!("fig7/curve_nu_{:.4}.csv", row[0]))).is_ok());
        assert!(std::fs::metadata(dir.join(format!("fig7/curve_nu_{:.4}_seed_6.csv", row[0]))).is_ok());
    }
    assert!(std::fs::metadata(dir.join("fig7/strength_by_seed.csv")).is_ok());
    assert!(std::fs::metadata(dir.join("fig7/strength.svg")).is_ok());
    // The Rumpf decomposition: one row per saturation whose factors multiply to DEM/Rumpf
    // and whose DEM/Rumpf is the mean of the runs' own ratios of the census stress to Rumpf.
    let rows = read_table(
        &dir.join("fig7/rumpf_decomposition.csv"),
        "saturation,dem_over_rumpf,count,force,orientation,contacts,product,open_share,lost_share,sigma_bridges_pa,sigma_pa,sigma_rumpf_pa",
    );
    for (m, row) in rows.iter().enumerate() {
        let ratio = |k: usize| {
            let r = outcomes[k].rev().unwrap();
            r.strength() / r.rumpf_k
        };
        let mean = 0.5 * (ratio(m) + ratio(MULTIPLES.len() + m));
        // The census and the run's Rumpf use the same k and F: rounding only.
        assert!((row[1] / mean - 1.0).abs() < 1e-9, "{row:?} vs {mean}");
        assert!(row[2..6].iter().all(|f| f.is_finite() && *f > 0.0), "{row:?}");
    }
    // The rest comparison: the free runs' strengths are the free jobs' (after the check).
    let rest = read_table(
        &dir.join("fig7/rest.csv"),
        "saturation,fixed_start_pa,fixed_strength_pa,fixed_coordination,\
         free_start_pa,free_strength_pa,free_coordination,free_over_fixed",
    );
    let free0 = outcomes[2 * MULTIPLES.len() + 1].rev().unwrap();
    assert_eq!(free0.spec.rest, Rest::FreeLayers);
    let free1 = outcomes[3 * MULTIPLES.len() + 1].rev().unwrap();
    let first = &rest[0];
    let (start, strength) = (first[4], first[5]);
    let expected = 0.5 * (free0.curve.samples[0].cross_section + free1.curve.samples[0].cross_section);
    assert!((start - expected).abs() <= 1e-12 * strength.abs(), "{first:?}");
    assert!((strength / (0.5 * (free0.strength() + free1.strength())) - 1.0).abs() < 1e-12);
    // The report's budget line of every saturation says the study parts are absent, and gives
    // the speed check's part.
    report.write(&dir.join("REPORT.md"), "test").unwrap();
    let md = std::fs::read_to_string(dir.join("REPORT.md")).unwrap();
    let speed = format!("{:+.2} % (speed)", speed_percent);
    let line = format!(
        "(packings) (dt not measured in this run) {speed} (size not measured in this run) (law not measured in this \
         run)"
    );
    assert_eq!(md.matches(&line).count(), MULTIPLES.len(), "{line}\n{md}");
    assert!(!md.contains("NaN"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Where figure 7's REV is too dear to run twice, the rests are compared on a REV of their
/// own ([`Fig7Config::rest_rev`]): its runs between fixed layers and free, at its own size
/// and speed, are what `rest.csv` holds (not figure 7's runs), and the report names that
/// REV.
#[test]
fn the_rests_compare_on_their_own_rev_where_figure_7_names_one() {
    let cfg = Fig7Config {
        max_displacement_ratio: 0.3,
        free_rest_seeds: 1,
        rest_rev: Some(RestRev {
            particles: 30,
            velocity: 0.25,
            max_displacement_ratio: 0.25,
        }),
        ..tiny_figure()
    };
    let jobs = cfg.jobs();
    let n = MULTIPLES.len();
    // Six saturations on two packings, the speed check, then the first packing's six between
    // fixed layers and the same six free, on the comparison's REV.
    assert_eq!(jobs.len(), 2 * n + 1 + 2 * n);
    let outcomes = run_jobs(&jobs, 2, false).unwrap();
    let (fixed, free) = (&outcomes[2 * n + 1..3 * n + 1], &outcomes[3 * n + 1..]);
    for (m, (a, b)) in fixed.iter().zip(free).enumerate() {
        let (a, b) = (a.rev().unwrap(), b.rev().unwrap());
        for (r, rest) in [(a, Rest::FixedLayers), (b, Rest::FreeLayers)] {
            assert_eq!(
                (
                    r.spec.particles,
                    r.spec.seed,
                    r.spec.velocity,
                    r.spec.max_displacement_ratio,
                    r.spec.rest
                ),
                (30, 5, 0.25, 0.25, rest)
            );
            assert_eq!(r.spec.saturation, MULTIPLES[m] * NU_REF);
            assert_eq!((r.spec.dt, r.spec.law), (cfg.dt, Law::Toroidal));
        }
    }
    let dir = std::env::temp_dir().join(format!("caking-fig7-rest-rev-test-{}", std::process::id()));
    let mut report = Report::default();
    caking_validation::failure_plane::sections(&dir.join("fig7"), &mut report, &cfg, &outcomes).unwrap();
    let rest = read_table(
        &dir.join("fig7/rest.csv"),
        "saturation,fixed_start_pa,fixed_strength_pa,fixed_coordination,\
         free_start_pa,free_strength_pa,free_coordination,free_over_fixed",
    );
    assert_eq!(rest.len(), n);
    for (m, row) in rest.iter().enumerate() {
        // One packing: each cell is that packing's own run, printed in full precision.
        let (a, b) = (fixed[m].rev().unwrap(), free[m].rev().unwrap());
        assert_eq!(row[2], a.strength(), "{row:?}");
        assert_eq!(row[5], b.strength(), "{row:?}");
        assert_eq!(row[7], b.strength() / a.strength(), "{row:?}");
    }
    report.write(&dir.join("REPORT.md"), "test").unwrap();
    let md = std::fs::read_to_string(dir.join("REPORT.md")).unwrap();
    assert!(
        md.contains("on a REV of its own: 30 particles at 0.25 m/s, not figure 7's 40"),
        "{md}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
