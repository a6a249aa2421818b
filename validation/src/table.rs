//! Column tables of numbers: written as CSV for spreadsheets and formatted to significant
//! figures for insta snapshots.

use std::path::Path;

use anyhow::{Context, Result};

/// A table of named columns of f64, one row per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names (the CSV header).
    pub columns: Vec<String>,
    /// Rows, each with one value per column.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// An empty table with these column names.
    pub fn new(columns: &[&str]) -> Self {
        Self {
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row; its length must match the columns.
    pub fn push(&mut self, row: Vec<f64>) {
        assert_eq!(
            row.len(),
            self.columns.len(),
            "row length must match the table's columns"
        );
        self.rows.push(row);
    }

    /// Values of the column named `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }

    /// Writes the table as CSV (full precision), creating parent folders.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        self.write_csv_with(path, &[], &vec![Vec::new(); self.rows.len()])
    }

    /// Writes the table as CSV (full precision), each row followed by its text cells of
    /// `extra` under the columns `extra_columns` (one row of `extra` per row of the table,
    /// each as long as `extra_columns`), creating parent folders.
    pub fn write_csv_with(&self, path: &Path, extra_columns: &[&str], extra: &[Vec<String>]) -> Result<()> {
        assert_eq!(extra.len(), self.rows.len(), "one row of text cells per row");
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        let mut w = csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
        w.write_record(
            self.columns
                .iter()
                .map(String::as_str)
                .chain(extra_columns.iter().copied()),
        )?;
        for (row, cells) in self.rows.iter().zip(extra) {
            assert_eq!(cells.len(), extra_columns.len(), "one text cell per text column");
            w.write_record(row.iter().map(|v| format!("{v:e}")).chain(cells.iter().cloned()))?;
        }
        w.flush()?;
        Ok(())
    }

    /// The table as text with every value to `digits` significant figures, for snapshots.
    pub fn to_significant(&self, digits: usize) -> String {
        let mut out = self.columns.join(",");
        out.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|&v| significant(v, digits)).collect();
            out.push_str(&cells.join(","));
            out.push('\n');
        }
        out
    }
}

/// A CSV cell of a number that may be absent: full precision, or empty where absent.
pub fn optional_cell(value: Option<f64>) -> String {
    value.map_or(String::new(), |v| format!("{v:e}"))
}

/// `value` in scientific notation with `digits` significant figures (`-0` printed as `0`).
pub fn significant(value: f64, digits: usize) -> String {
    if value == 0.0 {
        return "0".to_string();
    }
    if !value.is_finite() {
        return format!("{value}");
    }
    format!("{:.*e}", digits.saturating_sub(1), value)
}
