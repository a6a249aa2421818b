//! The series file of a run (`series.csv`), appended row by row through a buffer.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use caking_atomic::WriteError;
use caking_engine::observe::{csv_header, csv_row, Observables};

/// The series file (`series.csv`): a header, then rows appended through a buffer, so that a
/// row costs what formatting it costs (the file is not rewritten). [`SeriesFile::flush`]
/// pushes the buffered rows to the file (a run does so at checkpoints and at its end); a
/// resumed run reopens the file at the row count its checkpoint recorded
/// ([`SeriesFile::resume`]), so the rows written after that checkpoint by the killed run are
/// replaced by the same rows, and none is lost or repeated.
#[derive(Debug)]
pub struct SeriesFile {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    rows: u64,
}

impl SeriesFile {
    fn io(path: &Path) -> impl Fn(std::io::Error) -> WriteError + '_ {
        move |error| WriteError::Io {
            path: path.to_path_buf(),
            error,
        }
    }

    fn invalid(path: &Path, message: String) -> WriteError {
        WriteError::Io {
            path: path.to_path_buf(),
            error: std::io::Error::new(std::io::ErrorKind::InvalidData, message),
        }
    }

    /// Creates (or truncates) the file at `path` with the header for `walls` walls; refused
    /// where `path` is not a regular file or missing ([`caking_atomic::check_target`]).
    pub fn create(path: &Path, walls: usize) -> Result<Self, WriteError> {
        caking_atomic::check_target(path)?;
        let io = Self::io(path);
        let file = std::fs::File::create(path).map_err(&io)?;
        let mut out = std::io::BufWriter::new(file);
        writeln!(out, "{}", csv_header(walls)).map_err(&io)?;
        Ok(SeriesFile {
            path: path.to_path_buf(),
            out,
            rows: 0,
        })
    }

    /// Reopens the series at `path` keeping its header and its first `rows` rows (those a
    /// checkpoint recorded), to append after them. Errors: a missing file, another header,
    /// or fewer rows than recorded.
    pub fn resume(path: &Path, walls: usize, rows: u64) -> Result<Self, WriteError> {
        caking_atomic::check_target(path)?;
        let io = Self::io(path);
        let text = std::fs::read_to_string(path).map_err(&io)?;
        let header = csv_header(walls);
        let mut keep = 0;
        for (k, line) in text.split_inclusive('\n').enumerate() {
            if k == 0 && line.trim_end() != header {
                return Err(Self::invalid(
                    path,
                    "not the series of this scene (its header differs)".into(),
                ));
            }
            if k as u64 > rows {
                break;
            }
            if !line.ends_with('\n') {
                break;
            }
            keep += line.len();
            if k as u64 == rows {
                let file = std::fs::OpenOptions::new().write(true).open(path).map_err(&io)?;
                file.set_len(keep as u64).map_err(&io)?;
                let mut out = std::io::BufWriter::new(file);
                use std::io::Seek as _;
                out.seek(std::io::SeekFrom::End(0)).map_err(&io)?;
                return Ok(SeriesFile {
                    path: path.to_path_buf(),
                    out,
                    rows,
                });
            }
        }
        Err(Self::invalid(
            path,
            format!("holds fewer complete rows than the {rows} its checkpoint recorded"),
        ))
    }

    /// Appends a row of `o` in the phase of kind `phase` (buffered).
    pub fn push(&mut self, o: &Observables, phase: &str) -> Result<(), WriteError> {
        let io = Self::io(&self.path);
        writeln!(self.out, "{}", csv_row(o, phase)).map_err(io)?;
        self.rows += 1;
        Ok(())
    }

    /// Rows written (without the header).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Writes the buffered rows to the file.
    pub fn flush(&mut self) -> Result<(), WriteError> {
        let io = Self::io(&self.path);
        self.out.flush().map_err(io)
    }
}
