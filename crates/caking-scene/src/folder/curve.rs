//! The tensile curve for users: CSV (every stress measure) and an SVG plot (plotters, the
//! validation report's style); the run's observer writes them atomically.

use caking_engine::protocol::TensileCurve;
use plotters::prelude::*;

/// Header of `tensile.csv`.
pub const CSV_HEADER: &str =
    "displacement_ratio,cross_section_pa,cross_section_capillary_pa,reaction_top_pa,\
                              reaction_bottom_pa,love_weber_zz_pa,bridges,coordination,mean_bridge_force_n,\
                              kinetic_energy_j";

/// The curve as CSV text (one row per sample); an error names the first non-finite value.
pub fn csv_text(curve: &TensileCurve) -> Result<String, String> {
    let mut text = String::from(CSV_HEADER);
    text.push('\n');
    for (k, s) in curve.samples.iter().enumerate() {
        let values = [
            ("displacement_ratio", s.displacement_ratio),
            ("cross_section", s.cross_section),
            ("cross_section_capillary", s.cross_section_capillary),
            ("reaction_top", s.reaction_top),
            ("reaction_bottom", s.reaction_bottom),
            ("love_weber_zz", s.love_weber_zz),
            ("coordination", s.coordination),
            ("mean_bridge_force", s.mean_bridge_force),
            ("kinetic_energy", s.kinetic_energy),
        ];
        if let Some((name, v)) = values.iter().find(|(_, v)| !v.is_finite()) {
            return Err(format!("tensile curve sample {k}: {name} is {v}, not finite"));
        }
        text.push_str(&format!(
            "{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e}\n",
            s.displacement_ratio,
            s.cross_section,
            s.cross_section_capillary,
            s.reaction_top,
            s.reaction_bottom,
            s.love_weber_zz,
            s.bridges,
            s.coordination,
            s.mean_bridge_force,
            s.kinetic_energy
        ));
    }
    Ok(text)
}

/// The palette of validation/src/plot.rs.
const BLUE: RGBColor = RGBColor(31, 119, 180);
const ORANGE: RGBColor = RGBColor(255, 127, 14);
const GREEN: RGBColor = RGBColor(44, 160, 44);
const RED: RGBColor = RGBColor(214, 39, 40);

/// SVG of the curve: the cross-section stress (the seed's measure), the top-layer reaction
/// and Love-Weber sigma_zz in kPa against the displacement over R, the peak marked.
pub fn svg_text(curve: &TensileCurve, title: &str) -> Result<String, String> {
    let e = |e: &dyn std::fmt::Display| format!("plotting the tensile curve: {e}");
    let x: Vec<f64> = curve.samples.iter().map(|s| s.displacement_ratio).collect();
    let series: [(&str, RGBColor, Vec<f64>); 3] = [
        (
            "cross-section (seed)",
            BLUE,
            curve.samples.iter().map(|s| s.cross_section / 1e3).collect(),
        ),
        (
            "top-layer reaction",
            ORANGE,
            curve.samples.iter().map(|s| s.reaction_top / 1e3).collect(),
        ),
        (
            "Love-Weber zz",
            GREEN,
            curve.samples.iter().map(|s| s.love_weber_zz / 1e3).collect(),
        ),
    ];
    let finite = |v: &f64| v.is_finite();
    let (x0, x1) = x
        .iter()
        .copied()
        .filter(finite)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let (y0, y1) = series
        .iter()
        .flat_map(|s| s.2.iter().copied())
        .filter(finite)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !(x0.is_finite() && y0.is_finite()) {
        return Err("tensile curve: no finite point to plot".to_string());
    }
    let pad = |lo: f64, hi: f64| {
        let span = if hi > lo { hi - lo } else { hi.abs().max(1.0) };
        (lo - 0.04 * span, hi + 0.04 * span)
    };
    let (x0, x1) = pad(x0, x1);
    let (y0, y1) = pad(y0.min(0.0), y1);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (760, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc("top-layer displacement / R")
            .y_desc("tensile stress [kPa]")
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        for (label, c, y) in &series {
            let c = *c;
            let pts: Vec<(f64, f64)> = x
                .iter()
                .copied()
                .zip(y.iter().copied())
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect();
            let style = ShapeStyle {
                color: c.to_rgba(),
                filled: false,
                stroke_width: 2,
            };
            chart
                .draw_series(LineSeries::new(pts, style))
                .map_err(|x| e(&x))?
                .label(*label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
        }
        let pk = curve.peak_sample();
        chart
            .draw_series(std::iter::once(Circle::new(
                (pk.displacement_ratio, pk.cross_section / 1e3),
                5,
                RED.filled(),
            )))
            .map_err(|x| e(&x))?
            .label(format!(
                "peak {:.3} kPa at {:.3} R",
                pk.cross_section / 1e3,
                pk.displacement_ratio
            ))
            .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.filled()));
        draw_legend(&mut chart, SeriesLabelPosition::UpperRight).map_err(|x| e(&x))?;
        root.present().map_err(|x| e(&x))?;
    }
    Ok(svg)
}

/// The legend box of the project's plots (white, framed) at `position`.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(position)
        .draw()
}
