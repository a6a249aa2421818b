//! caking's engine on the peers' engine-level cases (committed `reference-data/`): the
//! two-sphere collision against LIGGGHTS (same integrator) and YADE (leapfrog), and the
//! engine's own unclipped law against the analytic oscillator.

use std::path::PathBuf;

use caking_validation::peers::engine;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn collision_in_cakings_engine_matches_liggghts_to_rounding_and_yade_to_discretisation() {
    let (_, results) = engine::collision_against_peers(&root()).expect("collision comparison");
    for r in &results {
        println!(
            "{}: {} rows, overlap error {:.3e} of v/w_d (tol {:.0e}), e = {:.9} vs {:.9} (rel {:.3e}, tol {:.0e})",
            r.case,
            r.rows,
            r.overlap_error,
            r.tolerance,
            r.restitution,
            r.restitution_reference,
            r.restitution_error(),
            r.restitution_tolerance
        );
    }
    assert_eq!(results.len(), 3);
    for r in &results {
        assert!(r.passes(), "{} fails", r.case);
    }
    // YADE's one extra dashpot step at zero overlap predicts the restitution difference
    // 2 C dt / m to first order; the remainder is O(w0 dt) = 0.5 % of it, so 2 % relative.
    let yade = &results[1];
    let predicted = yade.expected_restitution_difference.expect("prediction");
    let measured = yade.restitution_error();
    println!("YADE restitution difference {measured:.4e}, predicted 2 C dt / m = {predicted:.4e}");
    assert!(
        ((measured - predicted) / predicted).abs() < 2e-2,
        "measured {measured:e} vs predicted {predicted:e}"
    );
}

#[test]
fn bridged_pair_pulled_apart_in_cakings_engine_matches_liggghts_and_yade_through_rupture() {
    use caking_validation::peers::pull;
    let results = pull::pulls(&root()).expect("pull comparison");
    for c in &results {
        println!(
            "{} ({}): {} rows at s > 0, {} contact rows, largest rel. force error {:.3e} at {}, gap mismatch {:.2e} m, \
             rupture peer ({:.6e}, {:.6e}] caking ({:.6e}, {:.6e}] stored {:.6e} m, failures {:?}",
            c.case,
            c.law,
            c.rows,
            c.contact_rows,
            c.worst,
            c.worst_at,
            c.gap_mismatch,
            c.peer_rupture.0,
            c.peer_rupture.1,
            c.caking_rupture.0,
            c.caking_rupture.1,
            c.caking_rupture_gap,
            c.failures.iter().take(3).collect::<Vec<_>>()
        );
    }
    assert_eq!(results.len(), 2);
    for c in &results {
        assert!(c.passes(), "{} fails", c.case);
        // caking breaks the bridge inside the peer's sampled bracket (the bracket's ends are
        // the peer's gaps, equal to caking's within the gap tolerance), at its stored gap.
        assert!(c.peer_rupture.0 < c.caking_rupture.1);
        assert!(c.caking_rupture.1 <= c.peer_rupture.1 + pull::PULL_GAP_TOL);
        assert!(c.caking_rupture.0 <= c.caking_rupture_gap && c.caking_rupture_gap < c.caking_rupture.1);
    }
    // LIGGGHTS's overlapping rows follow its own contact rule (checked in `passes`), and
    // caking's differ from them by the documented jump of washino at contact.
    assert!(results[0].contact_rows >= 4);
    println!(
        "LIGGGHTS contact rows: rule error {:.2e}, caking differs by up to {:.3}",
        results[0].contact_rule_error, results[0].contact_caking_difference
    );
}

#[test]
fn rev_tensile_in_cakings_engine_within_the_seed_to_seed_scatter_of_liggghts_and_yade() {
    use caking_validation::peers::rev;
    let results = rev::revs(&root()).expect("REV comparison");
    for c in &results {
        println!(
            "{} ({}): peaks {:?}; caking {:.4e} +- {:.2e}, peer {:.4e} +- {:.2e} Pa (tol {:.2e}); \
             curve difference {:.3e} Pa vs scatter {:.3e} Pa",
            c.case,
            c.law,
            c.peaks,
            c.caking.0,
            c.caking.1,
            c.peer.0,
            c.peer.1,
            c.peak_tolerance,
            c.curve_difference,
            c.curve_scatter
        );
    }
    assert_eq!(results.len(), 2);
    for c in &results {
        assert!(c.passes(), "{} fails", c.case);
    }
    // The formation rule is matched: caking and YADE form their bridges on the touching
    // pairs of the same packing. 50 steps in, a few contacts have been made since (the
    // dynamics differ in detail), so the counts agree to 1 % rather than exactly.
    let yade = &results[1];
    println!(
        "YADE first-sample bridges (seed, caking, YADE): {:?}",
        yade.first_bridges
    );
    assert_eq!(yade.first_bridges.len(), 3);
    for &(seed, ours, theirs) in &yade.first_bridges {
        assert!(
            (ours - theirs).abs() as f64 <= 0.01 * theirs as f64,
            "seed {seed}: caking {ours} bridges, YADE {theirs}"
        );
    }
}
