//! Gathering a campaign: `results.csv` (one row per run: its number, id and status, the
//! sweep keys as columns, then the tensile summary's fields from `tensile.json`),
//! `points.csv` (one row per point, the runs of the `mean_over` keys pooled: their count,
//! and the mean, sample standard deviation and standard error of each field) and
//! `strength.svg` (the mean strength against the swept key, error bars of one standard
//! error). Only complete runs give numbers; the status column says which did.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::folders::{run_dir, state, State};
use super::keys::display;
use super::{mean_std, Campaign, Run};
use crate::folder::FolderError;

fn failure(e: impl std::fmt::Display) -> FolderError {
    FolderError::Failure(e.to_string())
}

/// What [`collect`] found and wrote.
#[derive(Debug)]
pub struct Collected {
    /// Complete runs.
    pub complete: usize,
    /// The others: run number, sweep values, state.
    pub incomplete: Vec<(usize, String, String)>,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// A JSON number as the table writes it: integers as integers, floats in the shortest form
/// that reads back to the same bits; anything else (a missing failure point) empty.
fn cell(v: Option<&serde_json::Value>) -> (String, Option<f64>) {
    match v {
        Some(serde_json::Value::Number(n)) if n.is_u64() || n.is_i64() => (n.to_string(), n.as_f64()),
        Some(serde_json::Value::Number(n)) => match n.as_f64() {
            Some(x) => (format!("{x:e}"), Some(x)),
            None => (String::new(), None),
        },
        _ => (String::new(), None),
    }
}

fn csv_bytes(header: &[String], rows: &[Vec<String>]) -> Result<Vec<u8>, FolderError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(|e| failure(format!("csv: {e}")))?;
    for r in rows {
        w.write_record(r).map_err(|e| failure(format!("csv: {e}")))?;
    }
    w.into_inner().map_err(|e| failure(format!("csv: {e}")))
}

fn write(path: &Path, bytes: &[u8], files: &mut Vec<PathBuf>) -> Result<(), FolderError> {
    caking_atomic::write(path, bytes).map_err(failure)?;
    files.push(path.to_path_buf());
    Ok(())
}

/// One point: the values of the sweeps not pooled, and its runs' field values.
struct Point {
    key: Vec<String>,
    runs: usize,
    values: Vec<Vec<f64>>,
}

/// Reads every run's manifest and summary and writes the tables and the figure into `out`.
pub fn collect(c: &Campaign, runs: &[Run], out: &Path) -> Result<Collected, FolderError> {
    let fields = c.gathered_fields();
    let sweep_keys: Vec<&str> = c.sweeps.iter().map(|s| s.key.text.as_str()).collect();
    let pooled: Vec<bool> = sweep_keys
        .iter()
        .map(|k| c.mean_over.iter().any(|m| m == k))
        .collect();
    let mut header: Vec<String> = ["run", "id", "status"].map(String::from).to_vec();
    header.extend(sweep_keys.iter().map(|k| k.to_string()));
    header.extend(fields.iter().map(|f| f.to_string()));
    let mut rows = Vec::new();
    let mut points: Vec<Point> = Vec::new();
    let mut collected = Collected {
        complete: 0,
        incomplete: Vec::new(),
        files: Vec::new(),
    };
    for run in runs {
        let dir = run_dir(out, run);
        let st = state(&dir, &run.hash);
        let summary: Option<serde_json::Value> = match st {
            State::Complete => std::fs::read_to_string(dir.join("tensile.json"))
                .ok()
                .and_then(|t| serde_json::from_str(&t).ok()),
            _ => None,
        };
        let mut row = vec![
            run.number.to_string(),
            run.id().to_string(),
            st.word().to_string(),
        ];
        row.extend(run.point.iter().map(|(_, v)| display(v)));
        let cells: Vec<(String, Option<f64>)> = fields
            .iter()
            .map(|f| cell(summary.as_ref().and_then(|s| s.get(*f))))
            .collect();
        row.extend(cells.iter().map(|(t, _)| t.clone()));
        rows.push(row);
        let key: Vec<String> = run
            .point
            .iter()
            .zip(&pooled)
            .filter(|(_, p)| !**p)
            .map(|((_, v), _)| display(v))
            .collect();
        let at = match points.iter().position(|p| p.key == key) {
            Some(k) => k,
            None => {
                points.push(Point {
                    key,
                    runs: 0,
                    values: vec![Vec::new(); fields.len()],
                });
                points.len() - 1
            }
        };
        points[at].runs += 1;
        if st == State::Complete {
            collected.complete += 1;
            for (k, (_, v)) in cells.iter().enumerate() {
                if let Some(v) = v {
                    points[at].values[k].push(*v);
                }
            }
        } else {
            collected
                .incomplete
                .push((run.number, run.describe(), st.word().to_string()));
        }
    }
    std::fs::create_dir_all(out).map_err(|e| failure(format!("cannot create {}: {e}", out.display())))?;
    write(
        &out.join("results.csv"),
        &csv_bytes(&header, &rows)?,
        &mut collected.files,
    )?;
    let point_keys: Vec<&str> = sweep_keys
        .iter()
        .zip(&pooled)
        .filter(|(_, p)| !**p)
        .map(|(k, _)| *k)
        .collect();
    let (point_header, point_rows) = point_table(&point_keys, &fields, &points);
    write(
        &out.join("points.csv"),
        &csv_bytes(&point_header, &point_rows)?,
        &mut collected.files,
    )?;
    let x = c
        .plot_x
        .clone()
        .or_else(|| point_keys.first().map(|k| k.to_string()));
    let strength = fields.iter().position(|f| *f == "strength_pa");
    if let (Some(x), Some(s)) = (x, strength) {
        if let Some(svg) = strength_svg(&point_keys, &x, s, &points)? {
            write(&out.join("strength.svg"), svg.as_bytes(), &mut collected.files)?;
        }
    }
    Ok(collected)
}

fn point_table(keys: &[&str], fields: &[&str], points: &[Point]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut header: Vec<String> = keys.iter().map(|k| k.to_string()).collect();
    header.push("runs".into());
    header.push("complete".into());
    for f in fields {
        for stat in ["mean", "std", "stderr"] {
            header.push(format!("{f}_{stat}"));
        }
    }
    let rows = points
        .iter()
        .map(|p| {
            let mut row = p.key.clone();
            row.push(p.runs.to_string());
            let complete = p.values.iter().map(Vec::len).max().unwrap_or(0);
            row.push(complete.to_string());
            for v in &p.values {
                if v.is_empty() {
                    row.extend([String::new(), String::new(), String::new()]);
                    continue;
                }
                let (mean, std) = mean_std(v);
                row.push(format!("{mean:e}"));
                row.push(std.map_or(String::new(), |s| format!("{s:e}")));
                row.push(std.map_or(String::new(), |s| format!("{:e}", s / (v.len() as f64).sqrt())));
            }
            row
        })
        .collect();
    (header, rows)
}

/// The mean strength [kPa] of every point against the key `x` (which must be numeric), one
/// series per value of the other point keys, error bars of one standard error; `None`
/// where `x` is not numeric or no point has a strength.
fn strength_svg(
    keys: &[&str],
    x: &str,
    strength: usize,
    points: &[Point],
) -> Result<Option<String>, FolderError> {
    let e = |e: &dyn std::fmt::Display| failure(format!("plotting the campaign: {e}"));
    let Some(xi) = keys.iter().position(|k| *k == x) else {
        return Ok(None);
    };
    let mut series: Vec<(String, Vec<(f64, f64, f64)>)> = Vec::new();
    for p in points {
        let (Ok(xv), v) = (p.key[xi].parse::<f64>(), &p.values[strength]) else {
            return Ok(None);
        };
        if v.is_empty() {
            continue;
        }
        let (mean, std) = mean_std(v);
        let se = std.map_or(0.0, |s| s / (v.len() as f64).sqrt());
        let label: Vec<String> = keys
            .iter()
            .zip(&p.key)
            .enumerate()
            .filter(|(k, _)| *k != xi)
            .map(|(_, (k, v))| format!("{k} = {v}"))
            .collect();
        let label = if label.is_empty() {
            "mean strength".to_string()
        } else {
            label.join(", ")
        };
        match series.iter_mut().find(|(l, _)| *l == label) {
            Some((_, pts)) => pts.push((xv, mean / 1e3, se / 1e3)),
            None => series.push((label, vec![(xv, mean / 1e3, se / 1e3)])),
        }
    }
    let all: Vec<&(f64, f64, f64)> = series.iter().flat_map(|(_, p)| p).collect();
    if all.is_empty()
        || all
            .iter()
            .any(|(a, b, c)| !(a.is_finite() && b.is_finite() && c.is_finite()))
    {
        return Ok(None);
    }
    let range = |lo: f64, hi: f64| {
        let span = if hi > lo { hi - lo } else { hi.abs().max(1.0) };
        (lo - 0.06 * span, hi + 0.06 * span)
    };
    let (x0, x1) = range(
        all.iter().map(|p| p.0).fold(f64::INFINITY, f64::min),
        all.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max),
    );
    let (y0, y1) = range(
        all.iter().map(|p| p.1 - p.2).fold(0.0, f64::min),
        all.iter().map(|p| p.1 + p.2).fold(f64::NEG_INFINITY, f64::max),
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (760, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(
                "Strength against the swept key (mean, one standard error)",
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(x)
            .y_desc("strength [kPa]")
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        for (k, (label, pts)) in series.iter().enumerate() {
            let colour = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    pts.iter().map(|p| (p.0, p.1)),
                    colour.stroke_width(2),
                ))
                .map_err(|x| e(&x))?
                .label(label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
            chart
                .draw_series(
                    pts.iter()
                        .map(|p| ErrorBar::new_vertical(p.0, p.1 - p.2, p.1, p.1 + p.2, colour.filled(), 8)),
                )
                .map_err(|x| e(&x))?;
        }
        crate::folder::curve::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft).map_err(|x| e(&x))?;
        root.present().map_err(|x| e(&x))?;
    }
    Ok(Some(svg))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_keep_the_bits_of_the_json_numbers() {
        let v: serde_json::Value =
            serde_json::from_str("{\"a\": 0.1, \"b\": 12, \"c\": null, \"d\": 1.2345678901234567e-9}")
                .unwrap();
        assert_eq!(cell(v.get("a")), ("1e-1".to_string(), Some(0.1)));
        assert_eq!(cell(v.get("b")), ("12".to_string(), Some(12.0)));
        assert_eq!(cell(v.get("c")), (String::new(), None));
        assert_eq!(cell(v.get("d")).0.parse::<f64>().unwrap(), 1.2345678901234567e-9);
        assert_eq!(cell(v.get("missing")), (String::new(), None));
    }
}
