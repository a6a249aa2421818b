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

/// The horizontal strokes in the first palette colour of a plot of one vertical curve: the
/// curve's own dashes are vertical, so these are its legend swatch. (x from, x to) in px.
fn swatch_strokes(dashed: bool) -> Vec<(i64, i64)> {
    use caking_validation::plot::{line_plot, Curve, PlotSpec};
    let path = std::env::temp_dir().join(format!("caking-legend-{dashed}-{}.svg", std::process::id()));
    let curve = Curve {
        label: "curve".into(),
        points: vec![(0.0, 0.0), (0.0, 1.0)],
        dashed,
        colour: 0,
    };
    let spec = PlotSpec {
        title: "legend",
        x_label: "x",
        y_label: "y",
        x_log: false,
        y_log: false,
    };
    line_plot(&path, &spec, &[curve]).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    let mut strokes = Vec::new();
    for element in svg
        .split('<')
        .filter(|e| e.starts_with("polyline") && e.contains("#1F77B4"))
    {
        let points = element
            .split("points=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        let xy: Vec<(i64, i64)> = points
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        if xy.len() >= 2 && xy.iter().all(|p| p.1 == xy[0].1) {
            strokes.push((xy[0].0, xy[xy.len() - 1].0));
        }
    }
    strokes
}

/// A dashed curve's legend swatch is dashed like the curve (6 px dashes, 4 px gaps), a solid
/// curve's is one stroke, so "toroidal V* = 0.01" and "exact V* = 0.01" (one colour) differ
/// in the legend of figure 3.
#[test]
fn legend_swatch_is_dashed_for_a_dashed_curve() {
    let solid = swatch_strokes(false);
    assert_eq!(solid.len(), 1, "{solid:?}");
    assert_eq!(solid[0].1 - solid[0].0, 26, "{solid:?}");
    let dashed = swatch_strokes(true);
    let x0 = solid[0].0;
    assert_eq!(dashed, vec![(x0, x0 + 6), (x0 + 10, x0 + 16), (x0 + 20, x0 + 26)]);
}
