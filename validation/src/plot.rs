//! SVG line and scatter plots for the validation report (plotters, no system fonts needed).

use std::path::Path;

use anyhow::{anyhow, Context, Result};
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// One curve of a line plot.
#[derive(Debug, Clone)]
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Points (x, y) in drawing order; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Draw dashed (used for reference curves such as the exact solution).
    pub dashed: bool,
    /// Colour index into the palette; curves that belong together (the same volume under
    /// two laws) share one.
    pub colour: usize,
}

/// Axis and title settings of a plot.
#[derive(Debug, Clone)]
pub struct PlotSpec<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// Label of the x axis.
    pub x_label: &'a str,
    /// Label of the y axis.
    pub y_label: &'a str,
    /// Logarithmic x axis.
    pub x_log: bool,
    /// Logarithmic y axis.
    pub y_log: bool,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// Colour of the i-th series.
fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Bounds of all finite points (positive ones only on a log axis), padded a little.
fn bounds(values: impl Iterator<Item = f64>, log: bool) -> Result<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return Err(anyhow!("no finite data to plot"));
    }
    if log {
        let (lo, hi) = if hi / lo < 1.01 {
            (lo / 2.0, hi * 2.0)
        } else {
            (lo, hi)
        };
        Ok((lo / 1.2, hi * 1.2))
    } else {
        let span = if hi > lo { hi - lo } else { hi.abs().max(1.0) };
        Ok((lo - 0.04 * span, hi + 0.04 * span))
    }
}

/// Dash and gap lengths of a dashed curve [px].
const DASH: i32 = 6;
const GAP: i32 = 4;
/// Length of a legend swatch [px]: three dashes with their two gaps.
const SWATCH: i32 = 3 * DASH + 2 * GAP;

macro_rules! draw_lines {
    ($root:expr, $spec:expr, $curves:expr, $xr:expr, $yr:expr) => {{
        let mut chart = ChartBuilder::on($root)
            .caption($spec.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d($xr, $yr)
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .configure_mesh()
            .x_desc($spec.x_label)
            .y_desc($spec.y_label)
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        for (i, curve) in $curves.iter().enumerate() {
            let _ = i;
            let c = colour(curve.colour);
            let pts: Vec<(f64, f64)> = curve
                .points
                .iter()
                .copied()
                .filter(|(x, y)| {
                    x.is_finite() && y.is_finite() && (!$spec.x_log || *x > 0.0) && (!$spec.y_log || *y > 0.0)
                })
                .collect();
            let style = ShapeStyle {
                color: c.to_rgba(),
                filled: false,
                stroke_width: 2,
            };
            // The legend swatch is drawn as the curve is: a dashed curve gets a dashed swatch
            // (three dashes of the curve's 6 px dash and 4 px gap), in the curve's width.
            if curve.dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts, DASH, GAP, style))
                    .map_err(|e| anyhow!("{e}"))?
                    .label(curve.label.as_str())
                    .legend(move |(x, y)| {
                        DashedPathElement::new(vec![(x, y), (x + SWATCH, y)], DASH, GAP, style)
                    });
            } else {
                chart
                    .draw_series(LineSeries::new(pts, style))
                    .map_err(|e| anyhow!("{e}"))?
                    .label(curve.label.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + SWATCH, y)], style));
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
    }};
}

/// Draws curves into an SVG file at `path`.
pub fn line_plot(path: &Path, spec: &PlotSpec<'_>, curves: &[Curve]) -> Result<()> {
    let all = || curves.iter().flat_map(|c| c.points.iter());
    let (x0, x1) = bounds(all().map(|p| p.0), spec.x_log)?;
    let (y0, y1) = bounds(all().map(|p| p.1), spec.y_log)?;
    {
        let root = SVGBackend::new(path, (760, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
        match (spec.x_log, spec.y_log) {
            (false, false) => draw_lines!(&root, spec, curves, x0..x1, y0..y1),
            (false, true) => draw_lines!(&root, spec, curves, x0..x1, (y0..y1).log_scale()),
            (true, false) => draw_lines!(&root, spec, curves, (x0..x1).log_scale(), y0..y1),
            (true, true) => draw_lines!(&root, spec, curves, (x0..x1).log_scale(), (y0..y1).log_scale()),
        }
        root.present()
            .map_err(|e| anyhow!("{e}"))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

/// One labelled point of a scatter plot.
#[derive(Debug, Clone)]
pub struct LabelledPoint {
    /// Text written beside the point.
    pub label: String,
    /// Abscissa.
    pub x: f64,
    /// Ordinate.
    pub y: f64,
}

/// Draws labelled points on log-log axes into an SVG file at `path`.
pub fn labelled_scatter_loglog(path: &Path, spec: &PlotSpec<'_>, points: &[LabelledPoint]) -> Result<()> {
    let (x0, x1) = bounds(points.iter().map(|p| p.x), true)?;
    let (y0, y1) = bounds(points.iter().map(|p| p.y), true)?;
    let root = SVGBackend::new(path, (760, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(spec.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d((x0 / 1.5..x1 * 3.0).log_scale(), (y0 / 1.5..y1 * 1.5).log_scale())
        .map_err(|e| anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .x_desc(spec.x_label)
        .y_desc(spec.y_label)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    for (i, p) in points.iter().filter(|p| p.x > 0.0 && p.y > 0.0).enumerate() {
        let c = colour(i);
        chart
            .draw_series(std::iter::once(Circle::new((p.x, p.y), 5, c.filled())))
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .draw_series(std::iter::once(Text::new(
                p.label.clone(),
                (p.x * 1.08, p.y),
                ("sans-serif", 13),
            )))
            .map_err(|e| anyhow!("{e}"))?;
    }
    root.present()
        .map_err(|e| anyhow!("{e}"))
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}
