//! The local executor: worker threads, each running `caking run` as a child process on one
//! run folder at a time (`--jobs` of them at once), with one progress bar for the campaign.
//! A run's standard output and error go to its folder's `log.txt`. SIGINT or SIGTERM stops
//! the campaign from starting more runs; the runs in progress get the signal from the
//! terminal too, checkpoint and stop, and the next `caking campaign run` resumes them.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};

use caking_scene::campaign::folders::{Action, LOG, SCENE};

/// The arguments of `caking` that run `action` in `dir` (`threads`: `--threads`).
pub fn run_args(dir: &Path, action: Action, threads: Option<usize>) -> Vec<OsString> {
    let mut a: Vec<OsString> = vec![
        "run".into(),
        dir.join(SCENE).into(),
        "--out".into(),
        dir.into(),
        "--quiet".into(),
    ];
    match action {
        Action::Resume => {
            a.push("--restart".into());
            a.push(dir.join("checkpoint.txt").into());
        }
        Action::Start => a.push("--force".into()),
        Action::Skip | Action::Report => {}
    }
    if let Some(t) = threads {
        a.push("--threads".into());
        a.push(t.to_string().into());
    }
    a
}

/// One run to do.
#[derive(Debug, Clone)]
pub struct Task {
    /// The run's number in the campaign, from 1.
    pub number: usize,
    /// Its sweep values, for messages.
    pub label: String,
    /// Its folder.
    pub dir: PathBuf,
    /// Start or resume.
    pub action: Action,
}

/// How a task ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Ended {
    /// `caking run` exited 0.
    Complete,
    /// It exited with this code (130: stopped by a signal after a checkpoint), or none
    /// where it was killed.
    Failed(Option<i32>),
    /// Not started: the campaign was stopped first.
    NotStarted,
    /// The child could not be started (the message says why).
    Spawn(String),
}

/// Runs `tasks` on `jobs` workers with the binary `caking`; returns how each ended, in the
/// tasks' order.
pub fn run(
    tasks: &[Task],
    jobs: usize,
    caking: &Path,
    threads: Option<usize>,
    quiet: bool,
    stop: &AtomicBool,
) -> Vec<Ended> {
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(tasks.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {pos}/{len} runs done {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        b
    };
    let next = AtomicUsize::new(0);
    let running = AtomicUsize::new(0);
    let ended: Mutex<Vec<Ended>> = Mutex::new(vec![Ended::NotStarted; tasks.len()]);
    std::thread::scope(|s| {
        for _ in 0..jobs.clamp(1, tasks.len().max(1)) {
            s.spawn(|| loop {
                if crate::phases::raised(stop) {
                    return;
                }
                let k = next.fetch_add(1, Ordering::SeqCst);
                let Some(task) = tasks.get(k) else { return };
                let now = running.fetch_add(1, Ordering::SeqCst) + 1;
                bar.set_message(format!("({now} running)"));
                let result = run_one(task, caking, threads);
                let now = running.fetch_sub(1, Ordering::SeqCst) - 1;
                bar.set_message(format!("({now} running)"));
                match &result {
                    Ended::Complete => {}
                    Ended::Failed(code) => bar.println(format!(
                        "run {} ({}) failed (exit {}): see {}",
                        task.number,
                        task.label,
                        code.map_or("by a signal".to_string(), |c| c.to_string()),
                        task.dir.join(LOG).display()
                    )),
                    Ended::Spawn(m) => bar.println(format!("run {} ({}): {m}", task.number, task.label)),
                    Ended::NotStarted => {}
                }
                bar.inc(1);
                ended.lock().expect("no worker panics")[k] = result;
            });
        }
    });
    bar.finish_and_clear();
    ended.into_inner().expect("no worker panics")
}

/// Runs one task as a child `caking run`, its output captured into the folder's log.
fn run_one(task: &Task, caking: &Path, threads: Option<usize>) -> Ended {
    let output = Command::new(caking)
        .args(run_args(&task.dir, task.action, threads))
        .stdin(Stdio::null())
        .output();
    let output = match output {
        Ok(o) => o,
        Err(e) => return Ended::Spawn(format!("cannot start {}: {e}", caking.display())),
    };
    let mut log = output.stdout;
    log.extend_from_slice(&output.stderr);
    if let Err(e) = caking_atomic::write(&task.dir.join(LOG), &log) {
        return Ended::Spawn(format!("cannot write its log: {e}"));
    }
    if output.status.success() {
        Ended::Complete
    } else {
        Ended::Failed(output.status.code())
    }
}
