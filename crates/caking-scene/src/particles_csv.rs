//! Reader of the packing CSV format (`x,y,z,radius` rows; `# box_min = x y z`,
//! `# box_max = x y z`, `# periodic = true true true` metadata lines), the format that
//! caking-packing writes, kept here so that scenes do not depend on the generator.

use std::path::Path;

/// Spheres and box metadata of a packing file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ParticleFile {
    /// Centres [m].
    pub positions: Vec<[f64; 3]>,
    /// Radii [m].
    pub radii: Vec<f64>,
    /// `# box_min` [m], if given.
    pub box_min: Option<[f64; 3]>,
    /// `# box_max` [m], if given.
    pub box_max: Option<[f64; 3]>,
    /// `# periodic`, if given.
    pub periodic: Option<[bool; 3]>,
}

fn three<T: std::str::FromStr>(s: &str) -> Option<[T; 3]> {
    let v: Vec<T> = s
        .split_whitespace()
        .map(|w| w.parse().ok())
        .collect::<Option<_>>()?;
    <[T; 3]>::try_from(v).ok()
}

/// Reads a packing CSV; errors give the line.
pub fn read_particles_csv(path: &Path) -> Result<ParticleFile, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut out = ParticleFile::default();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.trim();
        let err = |what: &str| format!("{}:{}: {what}: '{line}'", path.display(), k + 1);
        if line.is_empty() {
            continue;
        }
        if let Some(meta) = line.strip_prefix('#') {
            if let Some((key, value)) = meta.split_once('=') {
                let value = value.trim();
                match key.trim() {
                    "box_min" => out.box_min = Some(three(value).ok_or_else(|| err("bad box_min"))?),
                    "box_max" => out.box_max = Some(three(value).ok_or_else(|| err("bad box_max"))?),
                    "periodic" => out.periodic = Some(three(value).ok_or_else(|| err("bad periodic"))?),
                    _ => {}
                }
            }
            continue;
        }
        if line.starts_with(|c: char| c.is_ascii_alphabetic()) {
            continue; // header row `x,y,z,radius`
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|w| w.trim().parse().ok())
            .collect::<Option<_>>()
            .ok_or_else(|| err("expected four numbers x,y,z,radius"))?;
        if v.len() != 4 {
            return Err(err("expected four numbers x,y,z,radius"));
        }
        out.positions.push([v[0], v[1], v[2]]);
        out.radii.push(v[3]);
    }
    Ok(out)
}
