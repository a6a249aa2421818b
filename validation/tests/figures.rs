//! Seed figures 2-4: snapshot locks on the dimensionless series and reference checks of
//! what the seed and physics.md state about them.

use caking_capillary::LawKind;
use caking_validation::bridge_figures::{condensation_window, figure2, figure3, figure4, seed_checks};

/// Regression lock (insta, 6 significant figures) on figure 2's radii.
#[test]
fn figure2_radii_snapshot() {
    insta::assert_snapshot!("fig2_radii", figure2().to_significant(6));
}

/// Regression lock on the condensation window against gap.
#[test]
fn condensation_window_snapshot() {
    insta::assert_snapshot!("fig2_window", condensation_window().to_significant(6));
}

/// Regression lock on figure 3's toroidal force-gap curves.
#[test]
fn figure3_toroidal_snapshot() {
    insta::assert_snapshot!(
        "fig3_toroidal",
        figure3(LawKind::Toroidal).unwrap().to_significant(6)
    );
}

/// Regression lock on figure 4's force against filling angle.
#[test]
fn figure4_snapshot() {
    insta::assert_snapshot!("fig4_force_filling_angle", figure4().to_significant(6));
}

/// Reference checks: psi_max = atan(4/3) at zero gap, the window closing at
/// s/R = 2(2/sqrt(3) - 1) near the seed's 0.3, F* -> pi, force falling with gap.
#[test]
fn seed_statements_on_figures_2_to_4_hold() {
    let fig3 = figure3(LawKind::Toroidal).unwrap();
    let fig4 = figure4();
    for check in seed_checks(&fig3, &fig4) {
        assert!(check.passed, "{}: {}", check.name, check.detail);
    }
}
