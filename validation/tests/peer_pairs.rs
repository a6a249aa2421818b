//! The project's closed-form bridge laws against the committed peer data in `reference-data/`
//! (YADE 2023.02a double and 150-bit MPFR runs, LIGGGHTS 3.8.0 runs, made by
//! `cargo xtask reference`; see `reference-data/README.md`).
//!
//! The peers are not needed here: CI reads the committed CSV files. Every comparison is made
//! at the inputs the peer actually used (its recorded gap, volume, angle, radius), so the
//! tolerances measure the law, not the peers' placement of the spheres. The comparisons are
//! the validation report's own (`caking_validation::peers`), written once; each tolerance is
//! defined and justified there ([`peers::YADE_REL_TOL`] and the others), so the report
//! cannot pass what this test fails.

use std::path::PathBuf;

use caking_capillary::closed_form::{Easo, Washino};
use caking_validation::peers::{self, CaseResult};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Prints one case and fails with its first disagreements.
fn assert_case(title: &str, r: &CaseResult, expected_rows: usize) {
    println!(
        "{title}, {}: {} rows, largest error {:.3e} at {}",
        r.case, r.rows, r.worst, r.worst_at
    );
    assert!(
        r.failures.is_empty(),
        "{title}, {}: {} failures, first: {:?}",
        r.case,
        r.failures.len(),
        r.failures.iter().take(5).collect::<Vec<_>>()
    );
    assert_eq!(r.rows, expected_rows, "{title}, {}: rows compared", r.case);
}

#[test]
fn yade_pair_curves_match_the_project_laws_at_the_recorded_gaps() {
    let (laws, _) = peers::yade_pairs(&root()).expect("yade/capillary_pairs");
    assert_eq!(laws.len(), 6, "six CapillarTypes");
    for r in &laws {
        assert_case("YADE pairs (rel. tol. 1e-9)", r, peers::YADE_PAIR_ROWS_PER_LAW);
        assert!(r.worst <= peers::YADE_REL_TOL);
    }
}

#[test]
fn yade_rupture_distance_matches_the_project_rule() {
    let (_, scrit) = peers::yade_pairs(&root()).expect("yade/capillary_pairs");
    assert_case(
        "YADE sCrit (rel. tol. 1e-14)",
        &scrit,
        6 * peers::YADE_PAIR_ROWS_PER_LAW,
    );
    assert!(scrit.worst <= peers::RUPTURE_REL_TOL);
}

#[test]
fn yade_mpfr150_hard_cases_within_a_few_ulps_where_f64_allows() {
    let laws = peers::yade_hard(&root()).expect("yade/capillary_hard");
    assert_eq!(laws.len(), 6, "six CapillarTypes");
    let mut rows = 0;
    for r in &laws {
        println!(
            "yade-mpfr150, {}: worst ulps / (1 + cond) {:.2} at {}",
            r.case, r.worst, r.worst_at
        );
        assert!(r.failures.is_empty(), "{}: {:?}", r.case, r.failures);
        assert!(r.worst <= peers::HARD_ULPS_PER_COND);
        rows += r.rows;
    }
    assert_eq!(rows, peers::HARD_ROWS, "rows compared");
    // Refused as outside the fit: only Willett numeric at V* = 1e-9, both angles, the seven
    // gaps where YADE has a bridge (its force rises with the gap there: the reference data).
    let outside: Vec<(&str, usize)> = laws
        .iter()
        .filter(|r| r.outside_fit > 0)
        .map(|r| (r.case.as_str(), r.outside_fit))
        .collect();
    assert_eq!(outside, [("Willett_numeric", 14)]);
}

#[test]
fn liggghts_easo_pair_curves_match_the_project_law() {
    let r = peers::liggghts_pairs(&root(), "liggghts/easo_pairs/forces.csv", &Easo).expect("easo");
    assert_case("LIGGGHTS easo (rel. tol. 1e-6)", &r, peers::LIGGGHTS_ROWS);
    assert!(r.worst <= peers::LIGGGHTS_REL_TOL);
}

#[test]
fn liggghts_washino_pair_curves_match_the_project_law() {
    let r = peers::liggghts_pairs(&root(), "liggghts/washino_pairs/forces.csv", &Washino).expect("washino");
    assert_case("LIGGGHTS washino (rel. tol. 1e-6)", &r, peers::LIGGGHTS_ROWS);
    assert!(r.worst <= peers::LIGGGHTS_REL_TOL);
}

#[test]
fn peer_collisions_pose_the_same_problem_and_follow_the_analytic_oscillator() {
    let (param_diff, results) = peers::collisions(&root()).expect("collisions");
    // The peers' mass, K and C come from the same SI numbers through cgs (LIGGGHTS) and
    // YADE's series combination of two materials: equal to a few ulps.
    assert!(param_diff < 1e-13, "mass, K, C differ by {param_diff:e}");
    assert_eq!(results.len(), 2);
    for c in &results {
        let e_rel = (c.restitution - c.restitution_exact).abs() / c.restitution_exact;
        println!(
            "{}: {} steps in contact, overlap error {:.3e} of v/w_d, restitution {:.6} vs {:.6}",
            c.case, c.steps, c.overlap_error, c.restitution, c.restitution_exact
        );
        // ~620 steps per contact at dt = 1e-10 s: a shorter one means a wrong K or mass.
        assert!(c.steps > 400, "{}: contact too short ({} steps)", c.case, c.steps);
        assert!(c.overlap_error <= peers::COLLISION_OVERLAP_TOL, "{}", c.case);
        assert!(e_rel <= peers::COLLISION_RESTITUTION_TOL, "{}", c.case);
    }
}
