//! The lock of a campaign's output folder: one `caking campaign run` (or one Python
//! `Campaign.run`) at a time per `--out`. The lock is the operating system's exclusive
//! lock on `<out>/campaign.lock` (std's `File::try_lock`), which the system drops when the
//! holder exits, however it exits; the file's text names the holder (pid and host) for the
//! message a second run gets. A file that still names a holder while nobody holds the lock
//! is stale (the holder was killed): on the same host it is taken over with a warning; a
//! holder named on another host is refused, since a file system shared between hosts may
//! not carry the lock across them.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::folder::FolderError;

/// The lock file's name in the campaign's output folder.
pub const LOCK: &str = "campaign.lock";

/// A held lock; dropping it clears the holder's name and releases the lock.
#[derive(Debug)]
pub struct CampaignLock {
    file: File,
    path: PathBuf,
}

/// Who holds (or held) a lock: the lock file's text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Holder {
    /// Process id.
    pub pid: u32,
    /// Host name.
    pub host: String,
}

impl Holder {
    fn me() -> Self {
        Holder {
            pid: std::process::id(),
            host: host_name(),
        }
    }

    fn text(&self) -> String {
        format!("pid {}\nhost {}\n", self.pid, self.host)
    }

    fn parse(text: &str) -> Option<Self> {
        let mut pid = None;
        let mut host = None;
        for line in text.lines() {
            match line.split_once(' ') {
                Some(("pid", v)) => pid = v.trim().parse().ok(),
                Some(("host", v)) => host = Some(v.trim().to_string()),
                _ => {}
            }
        }
        Some(Holder {
            pid: pid?,
            host: host?,
        })
    }
}

impl std::fmt::Display for Holder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "pid {} on host {}", self.pid, self.host)
    }
}

/// This machine's name (`/proc/sys/kernel/hostname`, else `$HOSTNAME`, else `unknown`).
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok().filter(|s| !s.is_empty()))
        .unwrap_or_else(|| "unknown".into())
}

fn failure(e: impl std::fmt::Display) -> FolderError {
    FolderError::Failure(e.to_string())
}

fn read_all(file: &mut File) -> std::io::Result<String> {
    let mut text = String::new();
    file.seek(SeekFrom::Start(0))?;
    file.read_to_string(&mut text)?;
    Ok(text)
}

impl CampaignLock {
    /// Takes the lock of the campaign folder `out` (made if missing). Refused, naming the
    /// folder and the holder, while another process holds it. Returns the lock and, where a
    /// stale lock of a killed holder on this host was taken over, the warning to show.
    pub fn take(out: &Path) -> Result<(Self, Option<String>), FolderError> {
        std::fs::create_dir_all(out).map_err(|e| failure(format!("cannot create {}: {e}", out.display())))?;
        let path = out.join(LOCK);
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| {
                failure(format!(
                    "{}: cannot open the campaign's lock: {e}",
                    path.display()
                ))
            })?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let holder = read_all(&mut file)
                    .ok()
                    .and_then(|t| Holder::parse(&t))
                    .map_or("a process that has not yet written its name".to_string(), |h| {
                        h.to_string()
                    });
                return Err(failure(format!(
                    "{}: another campaign run is working in this folder ({holder}, lock {}): wait for it to end \
                     or stop it; two runs at once would write the same run folders",
                    out.display(),
                    path.display()
                )));
            }
            Err(TryLockError::Error(e)) => {
                return Err(failure(format!("{}: cannot lock: {e}", path.display())));
            }
        }
        let me = Holder::me();
        let old = read_all(&mut file).map_err(|e| failure(format!("{}: {e}", path.display())))?;
        let warning = match Holder::parse(&old) {
            None => None,
            Some(h) if h.host == me.host => Some(format!(
                "{}: took over the stale lock of {h} (that process is gone; it was killed, or its machine \
                 stopped): its runs in progress resume from their checkpoints",
                out.display()
            )),
            Some(h) => {
                return Err(failure(format!(
                    "{}: the lock {} names {h}, another host, whose process this host cannot see: if no \
                     campaign run is working there, remove the lock file and run again",
                    out.display(),
                    path.display()
                )))
            }
        };
        // The holder's name is written in place: the lock belongs to this file, and a
        // rename (the atomic writer's way) would put a new, unlocked file in its place.
        let write = |f: &mut File| -> std::io::Result<()> {
            f.set_len(0)?;
            f.seek(SeekFrom::Start(0))?;
            f.write_all(me.text().as_bytes())?;
            f.sync_all()
        };
        write(&mut file).map_err(|e| failure(format!("{}: {e}", path.display())))?;
        Ok((CampaignLock { file, path }, warning))
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for CampaignLock {
    fn drop(&mut self) {
        // A clean release leaves no holder's name behind: the next taker has nothing to warn of.
        let _ = self.file.set_len(0);
        let _ = self.file.unlock();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A second taker is refused while the first holds the lock, naming the holder; a
    /// clean release leaves nothing to warn of; a file naming a holder that holds no lock
    /// is taken over with a warning on this host and refused for another host.
    #[test]
    fn one_holder_at_a_time_and_stale_locks() {
        let dir = std::env::temp_dir().join(format!("caking-campaign-lock-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let (first, warning) = CampaignLock::take(&dir).unwrap();
        assert_eq!(warning, None);
        let e = CampaignLock::take(&dir).unwrap_err().to_string();
        assert!(e.contains(&dir.display().to_string()), "{e}");
        assert!(
            e.contains(&format!("pid {} on host {}", std::process::id(), host_name())),
            "{e}"
        );
        drop(first);
        assert_eq!(std::fs::read_to_string(dir.join(LOCK)).unwrap(), "");
        let (again, warning) = CampaignLock::take(&dir).unwrap();
        assert_eq!(warning, None);
        drop(again);
        std::fs::write(dir.join(LOCK), format!("pid 4000000\nhost {}\n", host_name())).unwrap();
        let (taken, warning) = CampaignLock::take(&dir).unwrap();
        let w = warning.expect("a stale lock is reported");
        assert!(w.contains("pid 4000000") && w.contains("stale"), "{w}");
        drop(taken);
        std::fs::write(dir.join(LOCK), "pid 12\nhost elsewhere.example\n").unwrap();
        let e = CampaignLock::take(&dir).unwrap_err().to_string();
        assert!(e.contains("pid 12 on host elsewhere.example"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
