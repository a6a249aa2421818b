//! Particle files of the peer codes read as packings: LIGGGHTS `read_data` files (atom style
//! granular), LIGGGHTS `dump custom` snapshots and YADE `ymport.text` files, each checked line
//! by line and converted to SI units. Errors name the file, the line and the value as written.
//!
//! - **LIGGGHTS data** (`write_data`, or caking's export): a title line, a header (`N atoms`,
//!   `N atom types`, `lo hi xlo xhi` per axis; a triclinic `xy xz yz` line is refused), then
//!   sections. `Atoms` holds `id type diameter density x y z` with optional image flags
//!   `ix iy iz`; `Velocities` is read for its shape only (the spheres start at rest, as from
//!   a packing CSV). Atoms are ordered by id (ids 1..N, each once). Periodicity is not in the
//!   file (the scene's `[domain] periodic` gives it).
//! - **LIGGGHTS dump custom**: one snapshot (`ITEM: TIMESTEP`, `NUMBER OF ATOMS`, `BOX BOUNDS`
//!   with its flags, `pp` meaning periodic, and `ATOMS` with named columns: `id`, `x y z` or
//!   `xu yu zu`, `radius` or `diameter`, optionally `density`), ordered by id.
//! - **YADE text** (`export.text`, read by `ymport.text`): `x y z r` per line, in metres, the
//!   separators spaces or tabs, `#` lines comments (a `#format` line must say `x_y_z_r`).
//!
//! LIGGGHTS files carry the unit system of the run that wrote them and do not state it:
//! [`Units`] is given, or inferred from the densities (at most [`CGS_DENSITY_MAX`]: g/cm^3;
//! at least [`SI_DENSITY_MIN`]: kg/m^3; anything between is refused as ambiguous).

use std::path::{Path, PathBuf};

use crate::io::CsvTable;
use crate::PackingError;

/// Largest density read as g/cm^3 when the units are inferred (the densest element, osmium,
/// is 22.6 g/cm^3).
pub const CGS_DENSITY_MAX: f64 = 30.0;
/// Smallest density read as kg/m^3 when the units are inferred.
pub const SI_DENSITY_MIN: f64 = 100.0;

/// A particle file's format (`[particles] format` in a scene).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// caking's packing CSV ([`crate::io`]).
    CakingCsv,
    /// LIGGGHTS `read_data` / `write_data`, atom style granular.
    LiggghtsData,
    /// LIGGGHTS `dump custom`, one snapshot.
    LiggghtsDump,
    /// YADE `ymport.text` / `export.text`.
    YadeText,
}

impl FileFormat {
    /// The names a scene uses.
    pub const NAMES: [&'static str; 4] = ["caking-csv", "liggghts-data", "liggghts-dump", "yade-text"];

    /// The format named `name` (one of [`FileFormat::NAMES`]).
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "caking-csv" => Some(FileFormat::CakingCsv),
            "liggghts-data" => Some(FileFormat::LiggghtsData),
            "liggghts-dump" => Some(FileFormat::LiggghtsDump),
            "yade-text" => Some(FileFormat::YadeText),
            _ => None,
        }
    }

    /// Whether the format's files carry a unit system of their own (LIGGGHTS's).
    pub fn has_units(self) -> bool {
        matches!(self, FileFormat::LiggghtsData | FileFormat::LiggghtsDump)
    }
}

/// A LIGGGHTS unit system (`units si` or `units cgs` in its input script).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    /// Metres, kilograms, seconds.
    Si,
    /// Centimetres, grams, seconds.
    Cgs,
}

impl Units {
    /// `si` or `cgs`.
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "si" => Some(Units::Si),
            "cgs" => Some(Units::Cgs),
            _ => None,
        }
    }

    /// The name, as LIGGGHTS spells it.
    pub fn name(self) -> &'static str {
        match self {
            Units::Si => "si",
            Units::Cgs => "cgs",
        }
    }

    /// Metres per unit of length.
    pub fn length(self) -> f64 {
        match self {
            Units::Si => 1.0,
            Units::Cgs => 0.01,
        }
    }

    /// kg/m^3 per unit of density.
    pub fn density(self) -> f64 {
        match self {
            Units::Si => 1.0,
            Units::Cgs => 1000.0,
        }
    }
}

/// A particle file read, in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleFile {
    /// The spheres and what the file says of the box (as a packing CSV would give them).
    pub table: CsvTable,
    /// Density of each sphere [kg/m^3], where the file gives one (else empty).
    pub densities: Vec<f64>,
    /// What was read, for `caking check`: the format and, for LIGGGHTS, the units and how
    /// they were known.
    pub description: String,
}

/// Reads the particle file `path` in `format`; `units` for LIGGGHTS files (inferred if `None`).
pub fn read_particle_file(
    path: &Path,
    format: FileFormat,
    units: Option<Units>,
) -> Result<ParticleFile, PackingError> {
    let text = std::fs::read_to_string(path).map_err(|source| PackingError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let r = Reader {
        path: path.to_path_buf(),
        last_line: text.lines().count().max(1),
    };
    match format {
        FileFormat::CakingCsv => Ok(ParticleFile {
            table: crate::io::parse_csv_table(&text, path)?,
            densities: Vec::new(),
            description: "caking packing CSV".into(),
        }),
        FileFormat::LiggghtsData => r.liggghts(&text, units, false),
        FileFormat::LiggghtsDump => r.liggghts(&text, units, true),
        FileFormat::YadeText => r.yade(&text),
    }
}

/// Atoms as written, in the file's units, before sorting and conversion.
struct Atom {
    id: u64,
    line: usize,
    centre: [f64; 3],
    radius: f64,
    density: Option<f64>,
}

struct Reader {
    path: PathBuf,
    last_line: usize,
}

impl Reader {
    fn err(&self, line: usize, message: impl Into<String>) -> PackingError {
        PackingError::Parse {
            path: self.path.clone(),
            line,
            message: message.into(),
        }
    }

    /// The number `field` named `name` on `line`, finite.
    fn number(&self, line: usize, name: &str, field: &str) -> Result<f64, PackingError> {
        let v: f64 = field
            .parse()
            .map_err(|_| self.err(line, format!("{name} `{field}` is not a number")))?;
        if !v.is_finite() {
            return Err(self.err(line, format!("{name} = {field} is not finite")));
        }
        Ok(v)
    }

    fn positive(&self, line: usize, name: &str, field: &str) -> Result<f64, PackingError> {
        let v = self.number(line, name, field)?;
        if v <= 0.0 {
            return Err(self.err(line, format!("{name} {field} is not positive")));
        }
        Ok(v)
    }

    fn count(&self, line: usize, name: &str, field: &str) -> Result<u64, PackingError> {
        field
            .parse()
            .map_err(|_| self.err(line, format!("{name} `{field}` is not a whole number")))
    }

    /// A LIGGGHTS data file (`dump` false) or dump snapshot (`dump` true), converted.
    fn liggghts(&self, text: &str, units: Option<Units>, dump: bool) -> Result<ParticleFile, PackingError> {
        let (atoms, lo, hi, periodic, expected) = if dump {
            self.dump_atoms(text)?
        } else {
            let (atoms, lo, hi, expected) = self.data_atoms(text)?;
            (atoms, lo, hi, None, expected)
        };
        let mut atoms = self.ordered(atoms, expected)?;
        let (units, how) = match units {
            Some(u) => (u, "as the scene says".to_string()),
            None => self.infer_units(&atoms)?,
        };
        let (l, rho) = (units.length(), units.density());
        let table = CsvTable {
            box_min: Some((lo.map(|x| x * l), 1)),
            box_max: Some((hi.map(|x| x * l), 1)),
            periodic,
            seed: None,
            porosity: None,
            centres: atoms.iter().map(|a| a.centre.map(|x| x * l)).collect(),
            radii: atoms.iter().map(|a| a.radius * l).collect(),
            lines: atoms.iter().map(|a| a.line).collect(),
            last_line: self.last_line,
        };
        let densities = atoms
            .iter_mut()
            .filter_map(|a| a.density.map(|d| d * rho))
            .collect();
        let kind = if dump { "LIGGGHTS dump" } else { "LIGGGHTS data" };
        Ok(ParticleFile {
            table,
            densities,
            description: format!("{kind}, units {} ({how})", units.name()),
        })
    }

    /// Sorts by id and checks the ids are 1..N once each, N the count the file states.
    fn ordered(&self, mut atoms: Vec<Atom>, expected: (u64, usize)) -> Result<Vec<Atom>, PackingError> {
        let (n, n_line) = expected;
        if atoms.len() as u64 != n {
            return Err(self.err(
                n_line,
                format!("the file states {n} atoms but lists {}", atoms.len()),
            ));
        }
        if atoms.is_empty() {
            return Err(self.err(n_line, "no atoms"));
        }
        if let Some(a) = atoms.iter().find(|a| a.id == 0 || a.id > n) {
            return Err(self.err(a.line, format!("atom id {} not in 1..{n}", a.id)));
        }
        // N ids, each within 1..N and none twice, are 1..N.
        atoms.sort_by_key(|a| (a.id, a.line));
        if let Some(w) = atoms.windows(2).find(|w| w[0].id == w[1].id) {
            return Err(self.err(w[1].line, format!("atom id {} given twice", w[1].id)));
        }
        Ok(atoms)
    }

    fn infer_units(&self, atoms: &[Atom]) -> Result<(Units, String), PackingError> {
        let Some(first) = atoms.iter().find_map(|a| a.density) else {
            return Err(self.err(
                1,
                "the file has no density column to tell its units by: give [particles] units = \"si\" or \"cgs\"",
            ));
        };
        let (lo, hi) = atoms
            .iter()
            .filter_map(|a| a.density)
            .fold((first, first), |(lo, hi), d| (lo.min(d), hi.max(d)));
        let range = if lo == hi {
            format!("density {lo}")
        } else {
            format!("densities {lo} to {hi}")
        };
        if hi <= CGS_DENSITY_MAX {
            Ok((Units::Cgs, format!("inferred: {range} read as g/cm^3")))
        } else if lo >= SI_DENSITY_MIN {
            Ok((Units::Si, format!("inferred: {range} read as kg/m^3")))
        } else {
            let line = atoms
                .iter()
                .find(|a| {
                    a.density
                        .is_some_and(|d| d > CGS_DENSITY_MAX && d < SI_DENSITY_MIN)
                })
                .map_or(1, |a| a.line);
            Err(self.err(
                line,
                format!(
                    "{range}: the units cannot be told (g/cm^3 up to {CGS_DENSITY_MAX}, kg/m^3 from \
                     {SI_DENSITY_MIN}): give [particles] units = \"si\" or \"cgs\""
                ),
            ))
        }
    }

    /// The atoms of a data file, the box and the stated atom count with its line.
    #[allow(clippy::type_complexity)]
    fn data_atoms(&self, text: &str) -> Result<(Vec<Atom>, [f64; 3], [f64; 3], (u64, usize)), PackingError> {
        let mut count: Option<(u64, usize)> = None;
        let (mut lo, mut hi) = ([f64::NAN; 3], [f64::NAN; 3]);
        let mut bounds_seen = [false; 3];
        let mut section: Option<&str> = None;
        let mut atoms = Vec::new();
        for (index, raw) in text.lines().enumerate().skip(1) {
            let line = index + 1;
            let body = raw.split('#').next().unwrap_or("").trim();
            if body.is_empty() {
                continue;
            }
            let fields: Vec<&str> = body.split_whitespace().collect();
            if fields[0].chars().next().is_some_and(|c| c.is_ascii_alphabetic()) {
                section = match body {
                    "Atoms" | "Velocities" => Some(if body == "Atoms" { "Atoms" } else { "Velocities" }),
                    other => {
                        return Err(self.err(
                            line,
                            format!(
                            "section `{other}` is not read (a granular data file has Atoms and Velocities)"
                        ),
                        ))
                    }
                };
                continue;
            }
            match section {
                None => match fields.as_slice() {
                    [n, "atoms"] => count = Some((self.count(line, "atom count", n)?, line)),
                    [_, "atom", "types"] => {}
                    [a, b, lo_name, hi_name]
                        if lo_name.len() == 3 && lo_name.ends_with("lo") && hi_name.ends_with("hi") =>
                    {
                        let axis = match &lo_name[..1] {
                            "x" => 0,
                            "y" => 1,
                            "z" => 2,
                            _ => return Err(self.err(line, format!("unknown header line `{body}`"))),
                        };
                        lo[axis] = self.number(line, lo_name, a)?;
                        hi[axis] = self.number(line, hi_name, b)?;
                        bounds_seen[axis] = true;
                    }
                    [_, _, _, "xy", "xz", "yz"] => {
                        return Err(self.err(line, format!("a triclinic box (`{body}`) is not supported")))
                    }
                    _ => return Err(self.err(line, format!("unknown header line `{body}`"))),
                },
                Some("Atoms") => {
                    if fields.len() != 7 && fields.len() != 10 {
                        return Err(self.err(
                            line,
                            format!(
                                "expected `id type diameter density x y z` (and image flags), found {} values",
                                fields.len()
                            ),
                        ));
                    }
                    for (k, f) in fields.iter().enumerate().skip(7) {
                        f.parse::<i64>().map_err(|_| {
                            self.err(line, format!("image flag {} `{f}` is not a whole number", k - 6))
                        })?;
                    }
                    atoms.push(Atom {
                        id: self.count(line, "atom id", fields[0])?,
                        line,
                        radius: 0.5 * self.positive(line, "diameter", fields[2])?,
                        density: Some(self.positive(line, "density", fields[3])?),
                        centre: [
                            self.number(line, "x", fields[4])?,
                            self.number(line, "y", fields[5])?,
                            self.number(line, "z", fields[6])?,
                        ],
                    });
                }
                _ => {
                    if fields.len() != 7 {
                        return Err(self.err(
                            line,
                            format!("expected `id vx vy vz wx wy wz`, found {} values", fields.len()),
                        ));
                    }
                    for f in &fields[1..] {
                        self.number(line, "velocity", f)?;
                    }
                }
            }
        }
        let count = count.ok_or_else(|| self.err(self.last_line, "missing the header line `N atoms`"))?;
        if let Some(axis) = bounds_seen.iter().position(|s| !s) {
            let name = ["x", "y", "z"][axis];
            return Err(self.err(
                self.last_line,
                format!("missing the header line `lo hi {name}lo {name}hi`"),
            ));
        }
        Ok((atoms, lo, hi, count))
    }

    /// The atoms of a dump snapshot, the box, its periodicity and the stated atom count.
    #[allow(clippy::type_complexity)]
    fn dump_atoms(
        &self,
        text: &str,
    ) -> Result<(Vec<Atom>, [f64; 3], [f64; 3], Option<[bool; 3]>, (u64, usize)), PackingError> {
        let lines: Vec<(usize, &str)> = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty())
            .collect();
        let item = |k: usize, want: &str| -> Result<(usize, &str), PackingError> {
            let (line, l) = *lines
                .get(k)
                .ok_or_else(|| self.err(self.last_line, format!("missing `ITEM: {want}`")))?;
            l.strip_prefix("ITEM: ")
                .filter(|rest| rest.starts_with(want))
                .map(|rest| (line, rest))
                .ok_or_else(|| self.err(line, format!("expected `ITEM: {want}`, found `{l}`")))
        };
        let value = |k: usize| -> Result<(usize, &str), PackingError> {
            lines
                .get(k)
                .copied()
                .ok_or_else(|| self.err(self.last_line, "the file ends early"))
        };
        item(0, "TIMESTEP")?;
        let (l, step) = value(1)?;
        self.count(l, "timestep", step)?;
        item(2, "NUMBER OF ATOMS")?;
        let (n_line, n) = value(3)?;
        let n = self.count(n_line, "atom count", n)?;
        let (box_line, flags) = item(4, "BOX BOUNDS")?;
        let flags: Vec<&str> = flags["BOX BOUNDS".len()..].split_whitespace().collect();
        if flags.len() != 3 {
            return Err(self.err(
                box_line,
                format!("expected three boundary flags (such as `pp pp ff`), found {flags:?}"),
            ));
        }
        let periodic = [flags[0] == "pp", flags[1] == "pp", flags[2] == "pp"];
        let (mut lo, mut hi) = ([0.0; 3], [0.0; 3]);
        for axis in 0..3 {
            let (line, l) = value(5 + axis)?;
            let parts: Vec<&str> = l.split_whitespace().collect();
            if parts.len() != 2 {
                return Err(self.err(line, format!("expected `lo hi`, found `{l}`")));
            }
            lo[axis] = self.number(line, "box lo", parts[0])?;
            hi[axis] = self.number(line, "box hi", parts[1])?;
        }
        let (cols_line, columns) = item(8, "ATOMS")?;
        let columns: Vec<&str> = columns["ATOMS".len()..].split_whitespace().collect();
        let find = |names: &[&str]| names.iter().find_map(|n| columns.iter().position(|c| c == n));
        let need = |names: &[&str]| {
            find(names).ok_or_else(|| {
                self.err(
                    cols_line,
                    format!("no column {} among {columns:?}", names.join(" or ")),
                )
            })
        };
        let id = need(&["id"])?;
        let xyz = [need(&["x", "xu"])?, need(&["y", "yu"])?, need(&["z", "zu"])?];
        let (size, diameter) = match find(&["radius"]) {
            Some(k) => (k, false),
            None => (need(&["radius", "diameter"])?, true),
        };
        let density = find(&["density"]);
        let mut atoms = Vec::with_capacity(n as usize);
        for &(line, l) in &lines[9..] {
            if l.starts_with("ITEM: TIMESTEP") {
                return Err(self.err(line, "a second snapshot: give a dump file holding one"));
            }
            let fields: Vec<&str> = l.split_whitespace().collect();
            if fields.len() != columns.len() {
                return Err(self.err(
                    line,
                    format!(
                        "expected {} values ({}), found {}",
                        columns.len(),
                        columns.join(" "),
                        fields.len()
                    ),
                ));
            }
            let s = self.positive(line, columns[size], fields[size])?;
            atoms.push(Atom {
                id: self.count(line, "atom id", fields[id])?,
                line,
                centre: [
                    self.number(line, columns[xyz[0]], fields[xyz[0]])?,
                    self.number(line, columns[xyz[1]], fields[xyz[1]])?,
                    self.number(line, columns[xyz[2]], fields[xyz[2]])?,
                ],
                radius: if diameter { 0.5 * s } else { s },
                density: density
                    .map(|k| self.positive(line, "density", fields[k]))
                    .transpose()?,
            });
        }
        Ok((atoms, lo, hi, Some(periodic), (n, n_line)))
    }

    /// A YADE text file: `x y z r` per line, SI.
    fn yade(&self, text: &str) -> Result<ParticleFile, PackingError> {
        let (mut centres, mut radii, mut lines) = (Vec::new(), Vec::new(), Vec::new());
        for (index, raw) in text.lines().enumerate() {
            let line = index + 1;
            let l = raw.trim();
            if let Some(format) = l.strip_prefix("#format") {
                if format.trim() != "x_y_z_r" {
                    return Err(self.err(
                        line,
                        format!("format `{}` is not read (only x_y_z_r)", format.trim()),
                    ));
                }
                continue;
            }
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = l.split_whitespace().collect();
            if fields.len() != 4 {
                return Err(self.err(line, format!("expected 4 values x y z r, found {}", fields.len())));
            }
            centres.push([
                self.number(line, "x", fields[0])?,
                self.number(line, "y", fields[1])?,
                self.number(line, "z", fields[2])?,
            ]);
            radii.push(self.positive(line, "radius", fields[3])?);
            lines.push(line);
        }
        if radii.is_empty() {
            return Err(self.err(self.last_line, "no spheres"));
        }
        Ok(ParticleFile {
            table: CsvTable {
                box_min: None,
                box_max: None,
                periodic: None,
                seed: None,
                porosity: None,
                centres,
                radii,
                lines,
                last_line: self.last_line,
            },
            densities: Vec::new(),
            description: "YADE text, SI units (the box from the scene's [domain])".into(),
        })
    }
}
