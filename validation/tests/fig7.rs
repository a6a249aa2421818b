//! The figure-7 pipeline on a small REV: one packing, two saturations (1x and 20x the
//! seed's 0.64 %), the strength rises with the liquid (seed fig. 7), Rumpf uses the run's
//! own k and F, and the curve table holds every sample.

use std::f64::consts::PI;

use caking_validation::fig7::{curve_table, run_rev, seed_packing, NU_REF, RADIUS};

#[test]
fn strength_rises_with_saturation_and_rumpf_uses_the_runs_statistics() {
    let packing = seed_packing(300, 3).unwrap();
    let pores = packing.domain().volume() - packing.solid_volume();
    let mut strengths = Vec::new();
    for nu in [NU_REF, 20.0 * NU_REF] {
        let run = run_rev(&packing, nu, 0.2, 0.3, &mut |_| {}).unwrap();
        // Liquid given = nu V_pores (the definition of the saturation degree); a sum of
        // equal terms, rounding only.
        assert!((run.liquid.liquid / (nu * pores) - 1.0).abs() < 1e-12);
        assert!(run.equilibrium.converged, "{:?}", run.equilibrium);
        let pk = run.curve.peak_sample();
        // physics.md section 8 by hand: ((1 - eps)/pi) k F / d^2 and ((1 - eps)/eps) F / d^2.
        let d = 2.0 * RADIUS;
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
