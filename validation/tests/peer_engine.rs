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
