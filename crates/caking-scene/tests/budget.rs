//! The error budget's runs and arithmetic: each run changes exactly the one setting it is
//! named for (checked by undoing that change and comparing with the base scene), and the
//! budget of known strengths is the hand-computed one.

use caking_scene::budget::{budget_runs, BudgetRun, ErrorBudget, Part, EXACT_LAW};
use caking_scene::file::PhaseTable;
use caking_scene::phases::DEFAULT_SAMPLE_EVERY;
use caking_scene::seed::rev_tensile;

#[test]
fn each_run_changes_only_its_setting() {
    let base = rev_tensile();
    let runs = budget_runs(&base, 3).unwrap();
    let names: Vec<&str> = runs.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "packing-seed-2",
            "packing-seed-3",
            "half-time-step",
            "half-speed",
            "double-size",
            "exact-law"
        ]
    );
    let seed = base.particles.packing.as_ref().unwrap().seed;
    let base_sample = base.clone().tensile_mut().unwrap().sample_every;
    let doubled = Some(2 * base_sample.unwrap_or(DEFAULT_SAMPLE_EVERY));
    for run in &runs {
        let mut undone = run.scene.clone();
        let sample = |s: &mut caking_scene::file::SceneFile| s.tensile_mut().unwrap().sample_every;
        match run.part {
            Part::Packing => {
                let p = undone.particles.packing.as_mut().unwrap();
                assert!(p.seed > seed);
                p.seed = seed;
            }
            Part::TimeStep => {
                assert_eq!(undone.simulation.dt, 0.5 * base.simulation.dt);
                assert_eq!(sample(&mut undone), doubled);
                undone.simulation.dt = base.simulation.dt;
                undone.tensile_mut().unwrap().sample_every = base_sample;
            }
            Part::Speed => {
                let t = undone.tensile_mut().unwrap();
                assert_eq!(t.sample_every, doubled);
                t.velocity *= 2.0;
                t.sample_every = base_sample;
            }
            Part::Size => {
                let p = undone.particles.packing.as_mut().unwrap();
                p.count /= 2;
            }
            Part::Law => {
                let c = undone.capillary.as_mut().unwrap();
                assert_eq!(c.law, EXACT_LAW);
                c.law = base.capillary.as_ref().unwrap().law.clone();
            }
        }
        assert_eq!(undone, base, "{}", run.name);
    }
}

#[test]
fn the_exact_law_is_not_measured_against_itself_and_one_packing_has_no_scatter() {
    let mut base = rev_tensile();
    base.capillary.as_mut().unwrap().law = EXACT_LAW.into();
    let runs = budget_runs(&base, 1).unwrap();
    assert!(runs
        .iter()
        .all(|r| r.part != Part::Law && r.part != Part::Packing));
}

#[test]
fn scenes_without_what_the_budget_reruns_are_refused_by_name() {
    let mut no_packing = rev_tensile();
    no_packing.particles.packing = None;
    assert!(budget_runs(&no_packing, 2)
        .unwrap_err()
        .contains("[particles.packing]"));
    let mut no_pull = rev_tensile();
    no_pull.phases.retain(|p| !matches!(p, PhaseTable::Tensile(_)));
    assert!(budget_runs(&no_pull, 2).unwrap_err().contains("tensile phase"));
}

#[test]
fn budget_of_known_strengths() {
    let runs = budget_runs(&rev_tensile(), 3).unwrap();
    // Base 100 Pa; the other packings 110 and 90: mean 100, sample std 10, standard error
    // 10 / sqrt(3); the refined runs 98, 101, 105 and 120 Pa.
    let strengths = [110.0, 90.0, 98.0, 101.0, 105.0, 120.0];
    let results: Vec<(&BudgetRun, f64)> = runs.iter().zip(strengths).collect();
    let b = ErrorBudget::from_runs(100.0, &results).unwrap();
    let p = b.packings.as_ref().unwrap();
    assert_eq!(p.packings, 3);
    assert_eq!(p.strengths_pa, vec![100.0, 110.0, 90.0]);
    assert!((p.mean_pa - 100.0).abs() < 1e-12);
    assert!((p.standard_error_pa - 10.0 / 3f64.sqrt()).abs() < 1e-12);
    let rel = |s: &Option<caking_scene::budget::Shift>| s.as_ref().unwrap().relative;
    assert!((rel(&b.time_step) + 0.02).abs() < 1e-12);
    assert!((rel(&b.speed) - 0.01).abs() < 1e-12);
    assert!((rel(&b.size) - 0.05).abs() < 1e-12);
    assert!((rel(&b.law) - 0.20).abs() < 1e-12);
    assert_eq!(b.time_step.as_ref().unwrap().run, "half-time-step");
    let line = b.line();
    for part in [
        "3 packings",
        "-2.00 % (dt / 2)",
        "+1.00 % (speed / 2)",
        "+5.00 % (2x particles)",
        "+20.00 % (young-laplace)",
    ] {
        assert!(line.contains(part), "{line} lacks {part}");
    }
    assert!(ErrorBudget::from_runs(f64::NAN, &results).is_err());
    let nan: Vec<(&BudgetRun, f64)> = runs.iter().map(|r| (r, f64::NAN)).collect();
    assert!(ErrorBudget::from_runs(100.0, &nan)
        .unwrap_err()
        .contains("packing-seed-2"));
}
