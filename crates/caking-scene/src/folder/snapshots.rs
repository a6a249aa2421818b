//! The VTK snapshots of a run folder: each snapshot `NAME` is `NAME.vtu` (the particles) and
//! `NAME_bridges.vtu` (the bridge network), and the collections `particles.pvd` and
//! `bridges.pvd` list every snapshot in the folder with its simulated time. The collections
//! are rewritten (atomically) after every snapshot, so a killed run leaves them valid and
//! naming only files that exist.

use std::path::Path;

use caking_atomic::write as write_atomic;
use caking_engine::vtk::{pvd, VtkSnapshot};

/// The particles' collection file.
pub const PARTICLES_PVD: &str = "particles.pvd";
/// The bridges' collection file.
pub const BRIDGES_PVD: &str = "bridges.pvd";

/// The bridge file of the snapshot whose particle file is `name` (`x.vtu` -> `x_bridges.vtu`).
pub fn bridges_name(name: &str) -> String {
    format!("{}_bridges.vtu", name.trim_end_matches(".vtu"))
}

/// Whether `name` is a snapshot file of a run (either part) or a collection.
pub fn is_snapshot_file(name: &str) -> bool {
    name == PARTICLES_PVD || name == BRIDGES_PVD || (name.starts_with("snapshot_") && name.ends_with(".vtu"))
}

/// The snapshots of one folder, in the order of their times.
#[derive(Debug, Default)]
pub struct Collection {
    /// `(time [s], particle file name)`, sorted by time, then name.
    entries: Vec<(f64, String)>,
}

impl Collection {
    /// The collection of `dir`: empty for a new run, or the entries of the folder's
    /// `particles.pvd` whose files are still there (a resumed run goes on adding to it).
    pub fn open(dir: &Path) -> Self {
        let text = std::fs::read_to_string(dir.join(PARTICLES_PVD)).unwrap_or_default();
        let mut c = Collection::default();
        for line in text.lines() {
            let attr = |key: &str| {
                let start = line.find(&format!("{key}=\""))? + key.len() + 2;
                let len = line[start..].find('"')?;
                Some(line[start..start + len].to_string())
            };
            if let (Some(time), Some(file)) = (attr("timestep"), attr("file")) {
                if let Ok(time) = time.parse::<f64>() {
                    if dir.join(&file).is_file() && dir.join(bridges_name(&file)).is_file() {
                        c.entries.push((time, file));
                    }
                }
            }
        }
        c
    }

    /// Writes the snapshot `name` (`x.vtu`) and its bridge file, then both collections; returns
    /// the names of the files written.
    pub fn write(&mut self, dir: &Path, name: &str, snapshot: &VtkSnapshot) -> Result<Vec<String>, String> {
        let bridges = bridges_name(name);
        write_atomic(&dir.join(name), &snapshot.particles).map_err(|e| e.to_string())?;
        write_atomic(&dir.join(&bridges), &snapshot.bridges).map_err(|e| e.to_string())?;
        self.entries.retain(|(_, n)| n != name);
        self.entries.push((snapshot.time, name.to_string()));
        self.entries
            .sort_by(|a, b| a.0.total_cmp(&b.0).then_with(|| a.1.cmp(&b.1)));
        self.write_collections(dir)?;
        Ok(vec![
            name.to_string(),
            bridges,
            PARTICLES_PVD.into(),
            BRIDGES_PVD.into(),
        ])
    }

    /// Removes the snapshot `name` from the collections, then its files; returns their names.
    pub fn remove(&mut self, dir: &Path, name: &str) -> Result<Vec<String>, String> {
        self.entries.retain(|(_, n)| n != name);
        self.write_collections(dir)?;
        let names = vec![name.to_string(), bridges_name(name)];
        for n in &names {
            let p = dir.join(n);
            if p.exists() {
                std::fs::remove_file(&p).map_err(|e| format!("{}: {e}", p.display()))?;
            }
        }
        Ok(names)
    }

    fn write_collections(&self, dir: &Path) -> Result<(), String> {
        let bridges: Vec<(f64, String)> = self.entries.iter().map(|(t, n)| (*t, bridges_name(n))).collect();
        write_atomic(&dir.join(PARTICLES_PVD), pvd(&self.entries).as_bytes()).map_err(|e| e.to_string())?;
        write_atomic(&dir.join(BRIDGES_PVD), pvd(&bridges).as_bytes()).map_err(|e| e.to_string())
    }
}
