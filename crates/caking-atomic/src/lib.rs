//! The one atomic file writer of caking, and the check that a command's outputs do not collide.
//!
//! [`write`] puts the bytes into a temporary file in the target's folder, flushes it to disk
//! and renames it over the target, so a reader (or a run killed half-way, or a full disk)
//! never leaves a half-written file under the target's name: the old file stays whole until
//! the new one is complete. It refuses to replace anything but a regular file or a missing
//! path: a directory, a symbolic link, a device node (`/dev/full`, `/dev/null`), a FIFO or a
//! socket is left alone and named in the error.
//!
//! [`Outputs`] collects the files one command is about to write, each under the flag or name
//! the user knows it by, and refuses a second output that is the same file as an earlier one
//! (the same path spelled differently, a hard link, or a link to it) before any work starts.

use std::collections::HashMap;
use std::io::Write as _;
use std::path::{Component, Path, PathBuf};

/// Why an output could not be written or would not be safe to write.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The path names something that is not a regular file.
    #[error("{}: refusing to replace a {kind}: outputs replace only regular files or missing paths", path.display())]
    NotRegularFile {
        /// The path, as given.
        path: PathBuf,
        /// What is there: `directory`, `symbolic link` or `special file (device, FIFO or socket)`.
        kind: &'static str,
    },
    /// The path has no file name (`/`, `..`, an empty path).
    #[error("{path:?}: not a file name")]
    NoFileName {
        /// The path, as given.
        path: PathBuf,
    },
    /// Two outputs of one command are the same file.
    #[error("{second} {} is the same file as {first} {}: give each output its own path", second_path.display(), first_path.display())]
    Collision {
        /// The earlier output's name (a flag such as `--out`).
        first: String,
        /// The earlier output's path, as given.
        first_path: PathBuf,
        /// The later output's name.
        second: String,
        /// The later output's path, as given.
        second_path: PathBuf,
    },
    /// The file system refused (missing folder, no permission, disk full, ...).
    #[error("{}: {error}", path.display())]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The underlying error (in the message, not a second link of the error chain, so
        /// that `{:#}` does not print it twice).
        error: std::io::Error,
    },
}

/// What is at `path`, if anything that an output must not replace.
fn refused_kind(path: &Path) -> Result<Option<&'static str>, WriteError> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_file() => Ok(None),
        Ok(m) if m.file_type().is_dir() => Ok(Some("directory")),
        Ok(m) if m.file_type().is_symlink() => Ok(Some("symbolic link")),
        Ok(_) => Ok(Some("special file (device, FIFO or socket)")),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(error) => Err(WriteError::Io {
            path: path.to_path_buf(),
            error,
        }),
    }
}

/// Checks that `path` may be written by [`write`]: it is a regular file or missing, and it
/// has a file name. Its folder is not checked (a command may create it first).
pub fn check_target(path: &Path) -> Result<(), WriteError> {
    if path.file_name().is_none() {
        return Err(WriteError::NoFileName {
            path: path.to_path_buf(),
        });
    }
    match refused_kind(path)? {
        Some(kind) => Err(WriteError::NotRegularFile {
            path: path.to_path_buf(),
            kind,
        }),
        None => Ok(()),
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, flushed to disk,
/// then renamed over `path`. On any failure the temporary file is removed and `path` is as it
/// was. Refuses (see [`check_target`]) to replace anything but a regular file.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    check_target(path)?;
    let io = |error| WriteError::Io {
        path: path.to_path_buf(),
        error,
    };
    let name = path.file_name().unwrap_or_default();
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(name);
    prefix.push(".");
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        // The same mode as `File::create` (0666 less the umask), not tempfile's private 0600.
        use std::os::unix::fs::PermissionsExt as _;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    // Dropping the temporary file on an early return deletes it.
    let mut tmp = builder.tempfile_in(dir).map_err(io)?;
    tmp.write_all(bytes).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    // Make the rename itself durable where the platform allows opening a folder.
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}

/// The identity of an output path for collision checks.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum Identity {
    /// Where the path will be: its folder resolved (links followed) plus its file name.
    Location(PathBuf),
    /// An existing file's device and inode (catches hard links).
    #[cfg(unix)]
    Inode(u64, u64),
}

/// `path` made absolute and its `.` and `..` parts folded away, without touching the disk.
fn lexical_absolute(path: &Path) -> PathBuf {
    let base = if path.is_absolute() {
        PathBuf::new()
    } else {
        std::env::current_dir().unwrap_or_default()
    };
    let mut out = PathBuf::new();
    for c in base.join(path).components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other.as_os_str()),
        }
    }
    out
}

/// Every identity of `path`: its resolved location, and its inode if it exists.
fn identities(path: &Path) -> Vec<Identity> {
    let absolute = lexical_absolute(path);
    let location = match (absolute.parent(), absolute.file_name()) {
        (Some(dir), Some(name)) => match std::fs::canonicalize(dir) {
            Ok(dir) => dir.join(name),
            Err(_) => absolute.clone(),
        },
        _ => absolute.clone(),
    };
    let mut ids = vec![Identity::Location(location)];
    #[cfg(unix)]
    if let Ok(m) = std::fs::metadata(path) {
        use std::os::unix::fs::MetadataExt as _;
        ids.push(Identity::Inode(m.dev(), m.ino()));
    }
    ids
}

/// The files one command will write, checked before any work starts.
#[derive(Debug, Default)]
pub struct Outputs {
    seen: HashMap<Identity, (String, PathBuf)>,
    paths: Vec<PathBuf>,
}

impl Outputs {
    /// No outputs yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the output `path`, known to the user as `name` (a flag such as `--out`, or a file
    /// name such as `series.csv`). Refuses a path that [`check_target`] refuses, and a path
    /// that is the same file as an output added before.
    pub fn add(&mut self, name: &str, path: &Path) -> Result<(), WriteError> {
        check_target(path)?;
        let ids = identities(path);
        if let Some((first, first_path)) = ids.iter().find_map(|id| self.seen.get(id)) {
            return Err(WriteError::Collision {
                first: first.clone(),
                first_path: first_path.clone(),
                second: name.to_string(),
                second_path: path.to_path_buf(),
            });
        }
        for id in ids {
            self.seen.insert(id, (name.to_string(), path.to_path_buf()));
        }
        self.paths.push(path.to_path_buf());
        Ok(())
    }

    /// The paths added, in order.
    pub fn paths(&self) -> &[PathBuf] {
        &self.paths
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir() -> tempfile::TempDir {
        tempfile::tempdir().expect("temporary folder")
    }

    fn leftovers(d: &Path) -> Vec<String> {
        std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect()
    }

    #[test]
    fn writes_and_replaces_a_regular_file() {
        let d = dir();
        let p = d.path().join("a.csv");
        write(&p, b"one").unwrap();
        write(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert!(leftovers(d.path()).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn new_files_get_the_usual_mode_not_a_private_one() {
        use std::os::unix::fs::PermissionsExt as _;
        let d = dir();
        let p = d.path().join("a.csv");
        write(&p, b"x").unwrap();
        let q = d.path().join("b.csv");
        std::fs::File::create(&q).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&p), mode(&q));
    }

    #[test]
    fn refuses_a_directory_and_leaves_it() {
        let d = dir();
        let p = d.path().join("sub");
        std::fs::create_dir(&p).unwrap();
        let e = write(&p, b"x").unwrap_err();
        assert!(
            matches!(
                e,
                WriteError::NotRegularFile {
                    kind: "directory",
                    ..
                }
            ),
            "{e}"
        );
        assert!(p.is_dir());
        assert!(leftovers(d.path()).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn refuses_a_symbolic_link_and_a_device_node() {
        let d = dir();
        let target = d.path().join("target.csv");
        std::fs::write(&target, b"keep").unwrap();
        let link = d.path().join("link.csv");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let e = write(&link, b"x").unwrap_err();
        assert!(e.to_string().contains("symbolic link"), "{e}");
        assert_eq!(std::fs::read(&target).unwrap(), b"keep");
        let e = write(Path::new("/dev/null"), b"x").unwrap_err();
        assert!(e.to_string().contains("special file"), "{e}");
        assert!(!std::fs::symlink_metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_file());
    }

    #[test]
    fn a_missing_folder_is_an_error_naming_the_path() {
        let d = dir();
        let p = d.path().join("no").join("a.csv");
        let e = write(&p, b"x").unwrap_err();
        assert!(e.to_string().contains("a.csv"), "{e}");
    }

    #[test]
    fn refuses_a_path_without_a_file_name() {
        assert!(matches!(
            check_target(Path::new("")),
            Err(WriteError::NoFileName { .. })
        ));
        assert!(matches!(
            check_target(Path::new("..")),
            Err(WriteError::NoFileName { .. })
        ));
    }

    #[test]
    fn outputs_refuse_the_same_path_spelled_twice() {
        let d = dir();
        let mut o = Outputs::new();
        o.add("--out", &d.path().join("p.csv")).unwrap();
        let again = d.path().join(".").join("sub").join("..").join("p.csv");
        let e = o.add("--liggghts", &again).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("--liggghts") && text.contains("--out"), "{text}");
        o.add("--yade", &d.path().join("p.txt")).unwrap();
        assert_eq!(o.paths().len(), 2);
    }

    #[cfg(unix)]
    #[test]
    fn outputs_refuse_a_hard_link_and_a_linked_folder() {
        let d = dir();
        let a = d.path().join("a.csv");
        std::fs::write(&a, b"x").unwrap();
        let b = d.path().join("b.csv");
        std::fs::hard_link(&a, &b).unwrap();
        let mut o = Outputs::new();
        o.add("--out", &a).unwrap();
        assert!(matches!(o.add("--yade", &b), Err(WriteError::Collision { .. })));
        let sub = d.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        let alias = d.path().join("alias");
        std::os::unix::fs::symlink(&sub, &alias).unwrap();
        o.add("--liggghts", &sub.join("c.data")).unwrap();
        assert!(matches!(
            o.add("--yade", &alias.join("c.data")),
            Err(WriteError::Collision { .. })
        ));
    }
}
