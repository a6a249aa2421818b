//! Packing files: the CSV that scenes load (reader and writer), and exports for LIGGGHTS
//! (`read_data`, SI or cgs units) and YADE (`ymport.text`, with the periodic cell as a Python
//! line); the peers' own files are read by [`crate::peer_io`]. Every file is written
//! atomically.
//!
//! The CSV file, lengths in metres:
//!
//! ```text
//! # box_min = 0e0 0e0 0e0
//! # box_max = 9.998e-5 9.998e-5 9.998e-5
//! # periodic = true true true
//! # seed = 1
//! # porosity = 0.5
//! x,y,z,radius
//! 1.2345e-5,6.789e-6,4.4e-5,2.285e-6
//! ```
//!
//! Metadata lines `# key = value` come before the header; `box_min`, `box_max` and
//! `periodic` are required, `seed` (a number or `none`) and `porosity` optional, and a
//! stated porosity must agree with the box and radii to [`POROSITY_CHECK`]. Other `#` lines
//! without `=` are comments. Numbers are written in the shortest form that reads back to the
//! same `f64`, so a packing survives a write and a read bit for bit.

use std::fmt::Write as _;
use std::path::Path;

pub use crate::peer_io::Units;
use crate::{Boundary, Domain, Packing, PackingError, Vec3};

/// Largest difference allowed between a file's stated porosity and the one its box and
/// radii give (writers that round to four decimals still pass).
pub const POROSITY_CHECK: f64 = 1e-4;

/// The prefix of the YADE export's Python line (the periodic cell); YADE runs what follows.
pub const YADE_CELL_PREFIX: &str = "# yade: ";

/// Default particle density for the LIGGGHTS export: the seed's 1500 kg/m^3.
pub const DEFAULT_DENSITY: f64 = 1500.0;

impl Packing {
    /// The CSV text of the packing (see the module documentation for the format).
    pub fn to_csv_string(&self) -> String {
        let d = self.domain();
        let p = d.periodic();
        let mut s = String::with_capacity(64 * (self.len() + 8));
        let _ = writeln!(s, "# box_min = {:e} {:e} {:e}", d.min[0], d.min[1], d.min[2]);
        let _ = writeln!(s, "# box_max = {:e} {:e} {:e}", d.max[0], d.max[1], d.max[2]);
        let _ = writeln!(s, "# periodic = {} {} {}", p[0], p[1], p[2]);
        match self.seed() {
            Some(seed) => {
                let _ = writeln!(s, "# seed = {seed}");
            }
            None => s.push_str("# seed = none\n"),
        }
        let _ = writeln!(s, "# porosity = {}", self.porosity());
        s.push_str("x,y,z,radius\n");
        for (c, r) in self.centres().iter().zip(self.radii()) {
            let _ = writeln!(s, "{:e},{:e},{:e},{:e}", c[0], c[1], c[2], r);
        }
        s
    }

    /// Writes the CSV file atomically (a temporary file in the same folder, then a rename).
    pub fn write_csv(&self, path: impl AsRef<Path>) -> Result<(), PackingError> {
        write_atomically(path.as_ref(), self.to_csv_string().as_bytes())
    }

    /// Reads a CSV packing file; errors name the file and the line.
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Packing, PackingError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| PackingError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_csv_str(&text, path)
    }

    /// Parses CSV text; `path` only names the source in error messages.
    pub fn from_csv_str(text: &str, path: impl AsRef<Path>) -> Result<Packing, PackingError> {
        parse_csv(text, path.as_ref())
    }

    /// The LIGGGHTS `read_data` text in `units` (the input script's `units si` or
    /// `units cgs`): `atom_style granular`, one atom type.
    ///
    /// Columns `atom-ID atom-type diameter density x y z` (LIGGGHTS-PUBLIC `atom_vec_sphere`,
    /// read by `read_data` with `atom_style granular`); in cgs lengths are in cm and the
    /// density in g/cm^3, in SI in m and kg/m^3. `density` is in kg/m^3. The title line
    /// states the units and the periodic axes (`read_data` ignores it).
    pub fn to_liggghts_string(&self, density: f64, units: Units) -> Result<String, PackingError> {
        if !(density.is_finite() && density > 0.0) {
            return Err(PackingError::invalid(
                "density",
                density,
                "must be finite and positive (kg/m^3)",
            ));
        }
        let l = 1.0 / units.length();
        let rho = density / units.density();
        let d = self.domain();
        let p = d.periodic();
        let mut s = String::with_capacity(80 * (self.len() + 12));
        let _ = writeln!(
            s,
            "LIGGGHTS data file from caking-packing: units {}, atom_style granular, {} spheres, porosity {}, \
             periodic {} {} {}",
            units.name(),
            self.len(),
            self.porosity(),
            p[0],
            p[1],
            p[2]
        );
        s.push('\n');
        let _ = writeln!(s, "{} atoms", self.len());
        s.push_str("1 atom types\n\n");
        for (k, name) in ["x", "y", "z"].iter().enumerate() {
            let _ = writeln!(s, "{:e} {:e} {name}lo {name}hi", d.min[k] * l, d.max[k] * l);
        }
        s.push_str("\nAtoms\n\n");
        for (i, (c, r)) in self.centres().iter().zip(self.radii()).enumerate() {
            let _ = writeln!(
                s,
                "{} 1 {:e} {:e} {:e} {:e} {:e}",
                i + 1,
                2.0 * r * l,
                rho,
                c[0] * l,
                c[1] * l,
                c[2] * l
            );
        }
        Ok(s)
    }

    /// Writes the LIGGGHTS `read_data` file atomically; `density` in kg/m^3.
    pub fn write_liggghts(
        &self,
        path: impl AsRef<Path>,
        density: f64,
        units: Units,
    ) -> Result<(), PackingError> {
        write_atomically(path.as_ref(), self.to_liggghts_string(density, units)?.as_bytes())
    }

    /// The YADE text for `ymport.text(file)` (`x y z r` per line, SI units).
    ///
    /// The first line `#format x_y_z_r` names the format as YADE's `export.text` does; the
    /// second, a comment, records the box. A box periodic on every axis adds the line
    /// `# yade: O.periodic = True; O.cell.setBox(Lx, Ly, Lz)`: after its `# yade: ` prefix, the
    /// Python that gives YADE the same periodic cell (YADE's cell starts at the origin; the
    /// spheres are wrapped into it, which changes no pair). YADE's cell is periodic on all
    /// three axes or none, so a box periodic on some axes only gets no such line. There are
    /// no blank lines (`ymport.textExt` reads the first token of every line).
    pub fn to_yade_string(&self) -> String {
        let d = self.domain();
        let p = d.periodic();
        let mut s = String::with_capacity(64 * (self.len() + 3));
        s.push_str("#format x_y_z_r\n");
        let _ = writeln!(
            s,
            "# caking-packing, SI units: box_min = {:e} {:e} {:e}, box_max = {:e} {:e} {:e}, periodic = {} {} {}",
            d.min[0], d.min[1], d.min[2], d.max[0], d.max[1], d.max[2], p[0], p[1], p[2]
        );
        if p == [true; 3] {
            let l = d.max - d.min;
            let _ = writeln!(
                s,
                "{YADE_CELL_PREFIX}O.periodic = True; O.cell.setBox({:e}, {:e}, {:e})",
                l[0], l[1], l[2]
            );
        }
        for (c, r) in self.centres().iter().zip(self.radii()) {
            let _ = writeln!(s, "{:e} {:e} {:e} {:e}", c[0], c[1], c[2], r);
        }
        s
    }

    /// Writes the YADE text file atomically.
    pub fn write_yade(&self, path: impl AsRef<Path>) -> Result<(), PackingError> {
        write_atomically(path.as_ref(), self.to_yade_string().as_bytes())
    }
}

/// Writes `bytes` to `path` with the one atomic writer (`caking_atomic::write`: a temporary
/// file in the same folder, then a rename; never over anything but a regular file).
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), PackingError> {
    caking_atomic::write(path, bytes).map_err(PackingError::from)
}

/// A packing CSV as written, every line checked (numbers finite, radii positive, the
/// header exactly `x,y,z,radius`, metadata known and given once) but not yet against a box:
/// the scene reader takes the box from the scene where the file gives none.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvTable {
    /// `# box_min` [m] and its line, if given.
    pub box_min: Option<([f64; 3], usize)>,
    /// `# box_max` [m] and its line, if given.
    pub box_max: Option<([f64; 3], usize)>,
    /// `# periodic`, if given.
    pub periodic: Option<[bool; 3]>,
    /// `# seed` (absent or `none`: no seed).
    pub seed: Option<u64>,
    /// `# porosity` and its line, if given.
    pub porosity: Option<(f64, usize)>,
    /// Sphere centres [m].
    pub centres: Vec<[f64; 3]>,
    /// Sphere radii [m].
    pub radii: Vec<f64>,
    /// The line of each sphere.
    pub lines: Vec<usize>,
    /// The number of lines of the file.
    pub last_line: usize,
}

/// Reads a packing CSV strictly (see [`CsvTable`]); errors name the file and the line. A row
/// that starts with `NaN`, `inf` or text is an error, never a second header.
pub fn read_csv_table(path: &Path) -> Result<CsvTable, PackingError> {
    let text = std::fs::read_to_string(path).map_err(|source| PackingError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_csv_table(&text, path)
}

/// Parses packing CSV text strictly; `path` only names the source in error messages.
pub fn parse_csv_table(text: &str, path: &Path) -> Result<CsvTable, PackingError> {
    let err = |line: usize, message: String| PackingError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut box_min: Option<([f64; 3], usize)> = None;
    let mut box_max: Option<([f64; 3], usize)> = None;
    let mut periodic: Option<[bool; 3]> = None;
    let mut seed: Option<u64> = None;
    let mut porosity: Option<(f64, usize)> = None;
    let mut seen: Vec<&str> = Vec::new();
    let mut header_line: Option<usize> = None;
    let mut centres = Vec::new();
    let mut radii = Vec::new();
    let mut lines = Vec::new();

    for (index, raw) in text.lines().enumerate() {
        let line_no = index + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(comment) = line.strip_prefix('#') {
            let Some((key, value)) = comment.split_once('=') else {
                continue;
            };
            let (key, value) = (key.trim(), value.trim());
            if header_line.is_some() {
                return Err(err(line_no, format!("metadata `{key}` after the header line")));
            }
            if seen.contains(&key) {
                return Err(err(line_no, format!("metadata `{key}` given twice")));
            }
            match key {
                "box_min" => box_min = Some((parse_triple(value).map_err(|m| err(line_no, m))?, line_no)),
                "box_max" => box_max = Some((parse_triple(value).map_err(|m| err(line_no, m))?, line_no)),
                "periodic" => periodic = Some(parse_bools(value).map_err(|m| err(line_no, m))?),
                "seed" => {
                    seed = if value == "none" {
                        None
                    } else {
                        Some(value.parse().map_err(|_| {
                            err(
                                line_no,
                                format!("seed `{value}` is not a non-negative integer or `none`"),
                            )
                        })?)
                    }
                }
                "porosity" => {
                    let p: f64 = value
                        .parse()
                        .map_err(|_| err(line_no, format!("porosity `{value}` is not a number")))?;
                    porosity = Some((p, line_no));
                }
                other => {
                    return Err(err(
                        line_no,
                        format!(
                            "unknown metadata `{other}` (known: box_min, box_max, periodic, seed, porosity)"
                        ),
                    ))
                }
            }
            seen.push(key);
            continue;
        }
        if header_line.is_none() {
            let columns: Vec<&str> = line.split(',').map(str::trim).collect();
            if columns != ["x", "y", "z", "radius"] {
                return Err(err(
                    line_no,
                    format!("expected the header `x,y,z,radius`, found `{line}`"),
                ));
            }
            header_line = Some(line_no);
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 4 {
            return Err(err(
                line_no,
                format!("expected 4 values x,y,z,radius, found {}", fields.len()),
            ));
        }
        let mut v = [0.0f64; 4];
        for (k, (slot, field)) in v.iter_mut().zip(&fields).enumerate() {
            let name = ["x", "y", "z", "radius"][k];
            *slot = field
                .parse()
                .map_err(|_| err(line_no, format!("{name} `{field}` is not a number")))?;
            if !slot.is_finite() {
                return Err(err(line_no, format!("{name} = {field} is not finite")));
            }
        }
        if v[3] <= 0.0 {
            return Err(err(line_no, format!("radius {} is not positive", fields[3])));
        }
        centres.push([v[0], v[1], v[2]]);
        radii.push(v[3]);
        lines.push(line_no);
    }
    let last_line = text.lines().count().max(1);
    let err_last = |m: &str| err(last_line, m.into());
    if header_line.is_none() {
        return Err(err_last("missing the header line `x,y,z,radius`"));
    }
    if radii.is_empty() {
        return Err(err_last("no spheres after the header"));
    }
    Ok(CsvTable {
        box_min,
        box_max,
        periodic,
        seed,
        porosity,
        centres,
        radii,
        lines,
        last_line,
    })
}

fn parse_csv(text: &str, path: &Path) -> Result<Packing, PackingError> {
    let err = |line: usize, message: String| PackingError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let CsvTable {
        box_min,
        box_max,
        periodic,
        seed,
        porosity,
        centres,
        radii,
        lines: lines_of,
        last_line: last,
    } = parse_csv_table(text, path)?;
    let (min, _) = box_min.ok_or_else(|| err(1, "missing metadata `# box_min = x y z`".into()))?;
    let (max, max_line) = box_max.ok_or_else(|| err(1, "missing metadata `# box_max = x y z`".into()))?;
    let periodic = periodic.ok_or_else(|| err(1, "missing metadata `# periodic = bool bool bool`".into()))?;
    let boundary = Boundary::periodic_or(periodic, Boundary::Walled);
    let domain = Domain::with_boundary(Vec3::from_array(min), Vec3::from_array(max), boundary)
        .map_err(|e| err(max_line, PackingError::from(e).to_string()))?;
    if let Some(i) = crate::packing::first_outside(&domain, &centres, &radii) {
        let c = centres[i];
        return Err(err(
            lines_of[i],
            format!(
                "sphere at ({:e}, {:e}, {:e}) m with radius {:e} m is outside the box (walls: the whole sphere \
                 must be inside; periodic axes: the centre)",
                c[0], c[1], c[2], radii[i]
            ),
        ));
    }
    let packing = Packing::new(domain, centres, radii, seed).map_err(|e| err(last, e.to_string()))?;
    if let Some((stated, line)) = porosity {
        let actual = packing.porosity();
        if stated.is_nan() || (stated - actual).abs() > POROSITY_CHECK {
            return Err(err(
                line,
                format!("the file states porosity {stated} but its box and radii give {actual}"),
            ));
        }
    }
    Ok(packing)
}

fn parse_triple(value: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = value.split_whitespace().collect();
    if parts.len() != 3 {
        return Err(format!("expected three numbers, found `{value}`"));
    }
    let mut out = [0.0f64; 3];
    for (slot, p) in out.iter_mut().zip(&parts) {
        *slot = p.parse().map_err(|_| format!("`{p}` is not a number"))?;
        if !slot.is_finite() {
            return Err(format!("`{p}` is not finite"));
        }
    }
    Ok(out)
}

fn parse_bools(value: &str) -> Result<[bool; 3], String> {
    let parts: Vec<&str> = value.split_whitespace().collect();
    if parts.len() != 3 {
        return Err(format!("expected three of true/false, found `{value}`"));
    }
    let mut out = [false; 3];
    for (slot, p) in out.iter_mut().zip(&parts) {
        *slot = match *p {
            "true" => true,
            "false" => false,
            other => return Err(format!("`{other}` is not true or false")),
        };
    }
    Ok(out)
}
