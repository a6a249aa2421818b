//! Scene files: a TOML description of a DEM run, validated and lowered to the engine.
//!
//! A scene names the effects it needs by optional tables (`[friction]`, `[capillary]`,
//! `[gravity]`, `[numerical_damping]`, `[[wall]]`, `[[group]]`); absent tables give no
//! stage. [`load`] parses (every table rejects unknown keys, errors name file, line and
//! key), [`Scene::build`] makes the one exhaustive choice of concrete engine types and
//! returns a [`caking_engine::Dynamics`].
//!
//! Particles come inline (`spheres`), from a particle file (`file`: caking's packing CSV, or
//! with `format` a LIGGGHTS data or dump file or a YADE text file), from a jittered lattice
//! (`[particles.lattice]`) or from a random packing that caking-packing generates at load
//! time (`[particles.packing]`). A scene runs `[simulation] steps`, or its `[[phase]]` tables
//! in order ([`phases`]: distribute_liquid, fix_layers, equilibrate, tensile, run).
//!
//! Shipped examples live in the repository's `scenes/` folder.

pub mod budget;
pub mod campaign;
pub mod experiment;
pub mod file;
pub mod folder;
mod groups;
mod lower;
pub mod phases;
pub mod seed;
pub mod series;
mod sources;

use std::path::{Path, PathBuf};

pub use lower::{ContactChoice, Scene, WetChoice, WetRule};

/// Why a scene cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file cannot be read.
    #[error("{path}: cannot read: {message}")]
    Read {
        /// File.
        path: String,
        /// What happened.
        message: String,
    },
    /// TOML syntax or structure (unknown key, wrong type, missing key).
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        /// File.
        path: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// The parser's message (names the key).
        message: String,
    },
    /// A value is not acceptable.
    #[error("{path}{}: {key}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        /// File.
        path: String,
        /// Line of the key, where found.
        line: Option<usize>,
        /// The key, as `table.key`.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The engine refused the lowered setup.
    #[error("{path}: {source}")]
    Engine {
        /// File.
        path: String,
        /// The engine's error.
        source: caking_engine::EngineError,
    },
}

/// 1-based line and column of byte offset `offset` in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
    (line, column)
}

/// The line where `key` is set inside `[table]` (or `[[table]]`), if it can be found.
/// `table` is dotted for sub-tables (`particles.lattice`); an empty table means the top.
pub fn locate_key(text: &str, table: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.starts_with('[') {
            current = line.trim_matches(|c| c == '[' || c == ']').trim().to_string();
            continue;
        }
        if current == table {
            if let Some((lhs, _)) = line.split_once('=') {
                if lhs.trim() == key {
                    return Some(k + 1);
                }
            }
        }
    }
    None
}

/// The line where `key` is set inside the `index`-th (0-based) `[[table]]` array entry.
pub fn locate_nth_key(text: &str, table: &str, index: usize, key: &str) -> Option<usize> {
    let header = format!("[[{table}]]");
    let mut seen: Option<usize> = None;
    let mut inside = false;
    for (k, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.starts_with('[') {
            inside = line.replace(' ', "") == header && {
                let n = seen.map_or(0, |s| s + 1);
                seen = Some(n);
                n == index
            };
            continue;
        }
        if inside {
            if let Some((lhs, _)) = line.split_once('=') {
                if lhs.trim() == key {
                    return Some(k + 1);
                }
            }
        }
    }
    None
}

/// The line of the `index`-th (0-based) `[[table]]` header.
pub fn locate_nth_table(text: &str, table: &str, index: usize) -> Option<usize> {
    let header = format!("[[{table}]]");
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.split('#').next().unwrap_or("").trim().replace(' ', "") == header)
        .nth(index)
        .map(|(k, _)| k + 1)
}

/// The value a serde type or value error found, as TOML writes it: `string "x"` gives
/// `"x"`, ``integer `-1` `` gives `-1`.
fn found_literal(message: &str) -> Option<String> {
    let rest = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "))?;
    if let Some(s) = rest.strip_prefix("string \"") {
        return Some(format!("\"{}\"", &s[..s.find('"')?]));
    }
    let start = rest.find('`')? + 1;
    let end = start + rest[start..].find('`')?;
    Some(rest[start..end].to_string())
}

/// Inside an array of tables (`[[phase]]`, whose entries are parsed through a tagged enum)
/// the parser's span covers the whole array; for an unknown field or variant, or a value of
/// the wrong type, the offending key or value is found inside that span.
fn refine_span(text: &str, span: std::ops::Range<usize>, message: &str) -> Option<usize> {
    let quoted = |prefix: &str| {
        let rest = message.strip_prefix(prefix)?;
        let end = rest.find('`')?;
        Some(rest[..end].to_string())
    };
    let region = text.get(span.clone())?;
    let mut offset = span.start;
    for line in region.split_inclusive('\n') {
        let t = line.trim_start();
        let code = t.split('#').next().unwrap_or("");
        if let Some(field) = quoted("unknown field `") {
            if code.split_once('=').is_some_and(|(lhs, _)| lhs.trim() == field) {
                return Some(offset + line.len() - t.len());
            }
        } else if let Some(variant) = quoted("unknown variant `") {
            if code
                .split_once('=')
                .is_some_and(|(_, rhs)| rhs.trim().trim_matches('"') == variant)
            {
                return Some(offset + line.len() - t.len());
            }
        } else if let Some(found) = found_literal(message) {
            // A type or value error: the line whose value is the one the parser found.
            if code.split_once('=').is_some_and(|(_, rhs)| rhs.trim() == found) {
                return Some(offset + line.len() - t.len());
            }
        } else {
            return None;
        }
        offset += line.len();
    }
    None
}

/// Reads and parses a scene file (no validation of values yet: see [`Scene::from_file`]).
pub fn parse(path: &Path, text: &str) -> Result<file::SceneFile, SceneError> {
    toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map_or((1, 1), |s| {
            let start = refine_span(text, s.clone(), e.message()).unwrap_or(s.start);
            line_col(text, start)
        });
        // The line itself names the key a type error is about.
        let at = text
            .lines()
            .nth(line.saturating_sub(1))
            .map(str::trim)
            .unwrap_or("");
        let message = if at.is_empty() {
            e.message().to_string()
        } else {
            format!("{} (at `{at}`)", e.message())
        };
        SceneError::Parse {
            path: path.display().to_string(),
            line,
            column,
            message,
        }
    })
}

/// A scene given as a value of another form (a Python dict, JSON) written as TOML text, to
/// be read by [`parse`] and [`Scene::lower`] like a file, so it meets the same checks and
/// messages (their lines are lines of this text).
pub fn toml_text<T: serde::Serialize + ?Sized>(value: &T) -> Result<String, String> {
    toml::to_string(value).map_err(|e| e.to_string())
}

/// Loads, parses, validates and lowers the scene at `path`.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| SceneError::Read {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let parsed = parse(path, &text)?;
    let dir: PathBuf = path.parent().map(Path::to_path_buf).unwrap_or_default();
    Scene::lower(path, &text, &dir, parsed)
}
