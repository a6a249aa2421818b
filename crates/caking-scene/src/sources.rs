//! The particle file of a scene: `[particles] file` in its `format` (caking's CSV, LIGGGHTS
//! `read_data` or `dump custom`, YADE text), read by caking-packing's strict readers
//! (`caking_packing::io`, `caking_packing::peer_io`), checked against the scene's keys and
//! density, and turned into spheres at rest.

use std::path::Path;

use caking_engine::{Sphere, Vec3};
use caking_packing::peer_io::{read_particle_file, FileFormat, Units};

use crate::file::ParticlesTable;
use crate::lower::{invalid_in, FileBox};
use crate::SceneError;

/// Largest relative difference allowed between a file's densities and the scene's
/// `[particles] density` (a LIGGGHTS dump prints 6 significant digits; a cgs file's
/// conversion to kg/m^3 rounds in the last bit).
pub const DENSITY_MATCH: f64 = 1e-5;

/// The spheres of a particle file, the box it states and what was read.
pub(crate) struct FileParticles {
    /// Spheres at rest, in SI units, with the scene's density.
    pub spheres: Vec<Sphere>,
    /// The box and periodicity the file states, if any.
    pub file_box: FileBox,
    /// The file and how it was read (format, units), for `caking check`.
    pub description: String,
}

/// Refuses `format` and `units` where they do not apply (no `file`; units of a format that
/// has none).
pub(crate) fn check_keys(path: &Path, text: &str, t: &ParticlesTable) -> Result<(), SceneError> {
    let bad = |key: &str, m: String| invalid_in(path, text, "particles", key, m);
    if t.file.is_none() {
        for (key, given) in [("format", t.format.is_some()), ("units", t.units.is_some())] {
            if given {
                return Err(bad(
                    key,
                    "only with `file` (the format and units of a particle file)".into(),
                ));
            }
        }
        return Ok(());
    }
    let format = format_of(path, text, t)?;
    if t.units.is_some() && !format.has_units() {
        return Err(bad(
            "units",
            format!(
                "only for the LIGGGHTS formats (liggghts-data, liggghts-dump); {} files are in SI units",
                t.format.as_deref().unwrap_or("caking-csv")
            ),
        ));
    }
    Ok(())
}

fn format_of(path: &Path, text: &str, t: &ParticlesTable) -> Result<FileFormat, SceneError> {
    let name = t.format.as_deref().unwrap_or("caking-csv");
    FileFormat::parse(name).ok_or_else(|| {
        invalid_in(
            path,
            text,
            "particles",
            "format",
            format!("unknown format {name:?}; known: {}", FileFormat::NAMES.join(", ")),
        )
    })
}

/// Reads the particle file `file` of the scene `path` (whose text is `text`).
pub(crate) fn load(
    path: &Path,
    text: &str,
    file: &Path,
    t: &ParticlesTable,
    density: f64,
) -> Result<FileParticles, SceneError> {
    let bad = |key: &str, m: String| invalid_in(path, text, "particles", key, m);
    let format = format_of(path, text, t)?;
    let units = match t.units.as_deref() {
        None => None,
        Some(u) => Some(
            Units::parse(u).ok_or_else(|| bad("units", format!("unknown units {u:?}; known: si, cgs")))?,
        ),
    };
    let pf = read_particle_file(file, format, units).map_err(|e| bad("file", e.to_string()))?;
    for (d, line) in pf.densities.iter().zip(&pf.table.lines) {
        if (d - density).abs() > DENSITY_MATCH * density {
            return Err(bad(
                "file",
                format!(
                    "{}:{line}: density {d} kg/m^3 differs from [particles] density = {density} (every sphere \
                     has the scene's density)",
                    file.display()
                ),
            ));
        }
    }
    let table = pf.table;
    Ok(FileParticles {
        spheres: table
            .centres
            .iter()
            .zip(&table.radii)
            .map(|(&x, &r)| Sphere::at_rest(Vec3::from_array(x), r, density))
            .collect(),
        file_box: (
            table.box_min.map(|b| b.0),
            table.box_max.map(|b| b.0),
            table.periodic,
        ),
        description: format!("{} ({})", file.display(), pf.description),
    })
}
