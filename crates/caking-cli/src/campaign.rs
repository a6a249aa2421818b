//! `caking campaign check | run | status | collect`: many runs of one base scene, declared
//! in a campaign file ([`caking_scene::campaign`]), each run in a folder named by the hash
//! of its resolved scene under `<out>/runs/`; run by local worker processes or as one Slurm
//! job array, resumable (complete runs skipped, failed ones reported, incomplete ones
//! resumed from their checkpoint), gathered into tables and a figure with error bars.

mod local;
mod slurm;

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use caking_scene::campaign::folders::{action, prepare, run_dir, state, Action, State};
use caking_scene::campaign::lock::CampaignLock;
use caking_scene::campaign::{gather, particle_steps, Campaign, CampaignError, Run};

use crate::run::folder_error;
use crate::CliError;
use local::{Ended, Task};

/// Arguments of `caking campaign`.
#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example: caking campaign check campaigns/fig7.toml; caking campaign run campaigns/fig7.toml \
                  --jobs 2; on a Slurm cluster: caking campaign run campaigns/fig7.toml --executor slurm \
                  --partition main --time 04:00:00, then caking campaign status / collect campaigns/fig7.toml."
)]
pub struct CampaignArgs {
    #[command(subcommand)]
    command: Sub,
}

#[derive(Debug, clap::Subcommand)]
enum Sub {
    /// List the runs a campaign expands to (keys, hashes) with an estimate of their cost;
    /// every run's scene is checked as `caking check` checks a scene.
    Check(CheckArgs),
    /// Run the runs not yet complete (locally, or as one Slurm job array).
    Run(RunArgs),
    /// The state of every run, from the run folders' manifests.
    Status(FolderArgs),
    /// Gather the complete runs into results.csv, points.csv and strength.svg.
    Collect(FolderArgs),
}

#[derive(Debug, clap::Args)]
struct CheckArgs {
    /// The campaign file (TOML).
    file: PathBuf,
    /// Particle-steps per second of one core for the estimate (default: the measured rates
    /// of the README's throughput table, per bridge law).
    #[arg(long, allow_hyphen_values = true)]
    rate: Option<f64>,
}

#[derive(Debug, clap::Args)]
struct FolderArgs {
    /// The campaign file (TOML).
    file: PathBuf,
    /// The campaign's folder (default: `out/campaign-<file name>`).
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Where runs run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Executor {
    /// Worker processes on this machine.
    Local,
    /// One `sbatch --array` job, one task per run.
    Slurm,
}

#[derive(Debug, clap::Args)]
struct RunArgs {
    #[command(flatten)]
    folder: FolderArgs,
    /// Where the runs run.
    #[arg(long, value_enum, default_value_t = Executor::Local)]
    executor: Executor,
    /// Runs at once with the local executor, 1 to 1024 (default: the cores).
    #[arg(long, allow_hyphen_values = true, value_parser = crate::args::threads)]
    jobs: Option<usize>,
    /// Run again the runs that failed (reported and left alone otherwise).
    #[arg(long)]
    retry_failed: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Slurm: the partition.
    #[arg(long)]
    partition: Option<String>,
    /// Slurm: the time limit of each task (`HH:MM:SS`, `D-HH`, minutes...).
    #[arg(long)]
    time: Option<String>,
    /// Slurm: cores per task, also each run's `--threads` (1 to 1024).
    #[arg(long, allow_hyphen_values = true, value_parser = crate::args::threads)]
    cpus_per_task: Option<usize>,
    /// The `caking` binary the runs use (default: this one; give the path on the
    /// cluster's nodes where it differs).
    #[arg(long)]
    caking: Option<PathBuf>,
}

/// Runs `caking campaign`.
pub fn main(args: CampaignArgs) -> Result<(), CliError> {
    match args.command {
        Sub::Check(a) => check(&a),
        Sub::Run(a) => run(&a),
        Sub::Status(a) => status(&a),
        Sub::Collect(a) => collect(&a),
    }
}

fn campaign_error(e: CampaignError) -> CliError {
    match e {
        CampaignError::Read { .. }
        | CampaignError::Invalid { .. }
        | CampaignError::Base { .. }
        | CampaignError::Run { .. } => CliError::Usage(anyhow!("{e}")),
    }
}

/// The campaign and its runs; `check`: every run's scene lowered and built (as `caking
/// check` does), before anything runs.
fn open(file: &Path, check: bool) -> Result<(Campaign, Vec<Run>, Vec<caking_scene::Scene>), CliError> {
    let c = Campaign::load(file).map_err(campaign_error)?;
    let runs = c.expand().map_err(campaign_error)?;
    let scenes = if check {
        runs.iter()
            .map(|r| c.check_run(r))
            .collect::<Result<Vec<_>, _>>()
            .map_err(campaign_error)?
    } else {
        Vec::new()
    };
    Ok((c, runs, scenes))
}

fn out_dir(a: &FolderArgs) -> PathBuf {
    a.out.clone().unwrap_or_else(|| {
        let stem = a
            .file
            .file_stem()
            .map_or("campaign".into(), |s| s.to_string_lossy().into_owned());
        PathBuf::from("out").join(format!("campaign-{stem}"))
    })
}

/// Particle-steps per second of one thread on the seed's REV of 10 000 spheres, per bridge
/// law: the README's throughput table (`cargo xtask bench --peers --threads 1,2 --repeat 3`,
/// the 2-core AMD EPYC, 2026-12-18 19:35 UTC at a2b4fa7, fastest of three); a dry scene at
/// the dry rate; other laws at the slowest measured.
const MEASURED_RATES: [(&str, f64); 4] = [
    ("washino", 5.71e6),
    ("toroidal", 6.68e6),
    ("young-laplace", 6.03e6),
    ("tabulated", 5.72e6),
];
const DRY_RATE: f64 = 23.0e6;
const RATE_SOURCE: &str =
    "the README's throughput table: `cargo xtask bench`, one thread, the seed's REV of 10 000 \
                           spheres, the 2-core AMD EPYC, 2026-12-18; --rate R for your machine";

/// The rate of a law the table does not list: the slowest it lists.
fn slowest_rate() -> f64 {
    MEASURED_RATES
        .iter()
        .map(|(_, r)| *r)
        .fold(f64::INFINITY, f64::min)
}

fn rate_of(run: &Run) -> f64 {
    match &run.scene.capillary {
        None => DRY_RATE,
        Some(c) => MEASURED_RATES
            .iter()
            .find(|(l, _)| *l == c.law)
            .map_or(slowest_rate(), |(_, r)| *r),
    }
}

fn hours(seconds: f64) -> String {
    match seconds {
        s if s < 120.0 => format!("{s:.1} s"),
        s if s < 7200.0 => format!("{:.0} min", s / 60.0),
        s => format!("{:.1} h", s / 3600.0),
    }
}

fn check(a: &CheckArgs) -> Result<(), CliError> {
    if let Some(r) = a.rate.filter(|r| !(r.is_finite() && *r > 0.0)) {
        return Err(crate::usage!(
            "--rate {r}: must be a positive number of particle-steps per second"
        ));
    }
    let (c, runs, scenes) = open(&a.file, true)?;
    use std::fmt::Write as _;
    let mut out = String::new();
    let how = match c.combine {
        caking_scene::campaign::Combine::Cross => "crossed",
        caking_scene::campaign::Combine::Zip => "zipped",
    };
    let _ = writeln!(
        out,
        "campaign: {} ({} sweep(s) {how}: {} run(s))",
        a.file.display(),
        c.sweeps.len(),
        runs.len()
    );
    let _ = writeln!(
        out,
        "{:>5}  {:<16}  {:>9}  {:>14}  {:>9}  sweep values",
        "run", "id", "particles", "particle-steps", "estimate"
    );
    let (mut total_steps, mut total_s) = (0.0, 0.0);
    for (run, scene) in runs.iter().zip(&scenes) {
        let steps = particle_steps(scene);
        let secs = steps / a.rate.unwrap_or_else(|| rate_of(run));
        total_steps += steps;
        total_s += secs;
        let _ = writeln!(
            out,
            "{:>5}  {:<16}  {:>9}  {:>14.3e}  {:>9}  {}",
            run.number,
            run.id(),
            scene.spheres.len(),
            steps,
            hours(secs),
            run.describe()
        );
    }
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let _ = writeln!(
        out,
        "total: {} run(s), {total_steps:.3e} particle-steps: about {} on one core, {} on {jobs} (--jobs {jobs})",
        runs.len(),
        hours(total_s),
        hours(total_s / jobs as f64)
    );
    let source = match a.rate {
        Some(r) => format!("--rate {r}"),
        None => {
            let table: Vec<String> = MEASURED_RATES
                .iter()
                .map(|(l, r)| format!("{l} {r:.2e}"))
                .collect();
            format!(
                "per law ({} particle-steps/s per core): {RATE_SOURCE}",
                table.join(", ")
            )
        }
    };
    let _ = writeln!(out, "rate: {source}; the equilibration is estimated as measured on the seed's REV (2 500 steps at 2.5e-9 s)");
    crate::args::print(&out)
}

/// The tasks of a run: each run's state, what to do, the folders prepared.
fn plan(
    runs: &[Run],
    out: &Path,
    retry_failed: bool,
) -> Result<(Vec<Task>, Vec<(usize, State)>, usize), CliError> {
    let (mut tasks, mut reported, mut skipped) = (Vec::new(), Vec::new(), 0);
    for run in runs {
        let dir = run_dir(out, run);
        let st = state(&dir, &run.hash);
        match action(&st, retry_failed) {
            Action::Skip => skipped += 1,
            Action::Report => reported.push((run.number, st)),
            act => {
                prepare(&dir, run).map_err(folder_error)?;
                tasks.push(Task {
                    number: run.number,
                    label: run.describe(),
                    dir,
                    action: act,
                });
            }
        }
    }
    Ok((tasks, reported, skipped))
}

fn run(a: &RunArgs) -> Result<(), CliError> {
    let out = out_dir(&a.folder);
    crate::args::check_output_folder("--out", &out)?;
    if a.executor == Executor::Local
        && (a.partition.is_some() || a.time.is_some() || a.cpus_per_task.is_some())
    {
        return Err(crate::usage!(
            "--partition, --time and --cpus-per-task are options of --executor slurm"
        ));
    }
    let (c, runs, _) = open(&a.folder.file, true)?;
    let caking = match &a.caking {
        Some(p) => p.clone(),
        None => std::env::current_exe().map_err(|e| anyhow!("cannot find this program's path: {e}"))?,
    };
    std::fs::create_dir_all(&out).map_err(|e| anyhow!("cannot create {}: {e}", out.display()))?;
    // Absolute folders: the runs' command lines work from any directory (a Slurm task's).
    let out = std::fs::canonicalize(&out).map_err(|e| anyhow!("{}: {e}", out.display()))?;
    // One campaign run per folder at a time (held until this function returns).
    let (_lock, warning) = CampaignLock::take(&out).map_err(folder_error)?;
    if let Some(w) = warning {
        eprintln!("warning: {w}");
    }
    let (tasks, reported, skipped) = plan(&runs, &out, a.retry_failed)?;
    for (n, st) in &reported {
        let run = &runs[n - 1];
        let why = match st {
            State::Foreign(h) => format!(
                "its folder holds a run of another scene (sha256 {})",
                &h[..12.min(h.len())]
            ),
            _ => "failed before: give --retry-failed to run it again".to_string(),
        };
        eprintln!(
            "run {n} ({}): {why}; see {}",
            run.describe(),
            run_dir(&out, run).display()
        );
    }
    let head = format!(
        "campaign {}: {} run(s): {skipped} complete (skipped), {} to run ({} to resume), {} failed before",
        a.folder.file.display(),
        runs.len(),
        tasks.len(),
        tasks.iter().filter(|t| t.action == Action::Resume).count(),
        reported.len()
    );
    match a.executor {
        Executor::Slurm => {
            crate::args::print(&format!("{head}\n"))?;
            if tasks.is_empty() {
                return crate::args::print("nothing to submit\n");
            }
            let req = slurm::Request {
                partition: a.partition.clone(),
                time: a.time.clone(),
                cpus_per_task: a.cpus_per_task,
            };
            let stem = a
                .folder
                .file
                .file_stem()
                .map_or("campaign".into(), |s| s.to_string_lossy().into_owned());
            let (id, script) = slurm::submit(&stem, &tasks, &out, &caking, &req)?;
            crate::args::print(&format!(
                "submitted Slurm job {id}: {} array task(s), script {}; follow with: caking campaign status {} --out {}; \
                 then: caking campaign collect\n",
                tasks.len(),
                script.display(),
                a.folder.file.display(),
                out.display()
            ))
        }
        Executor::Local => {
            if !a.quiet {
                eprintln!("{head}");
            }
            let stop = crate::phases::stop_flag()?;
            let jobs = a
                .jobs
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
            let ended = local::run(&tasks, jobs, &caking, None, a.quiet, &stop);
            finish_local(
                &c,
                &runs,
                &out,
                &tasks,
                &ended,
                &reported,
                crate::phases::raised(&stop),
            )
        }
    }
}

/// Reports how the local runs ended and gathers the campaign when every run is complete.
fn finish_local(
    c: &Campaign,
    runs: &[Run],
    out: &Path,
    tasks: &[Task],
    ended: &[Ended],
    reported: &[(usize, State)],
    stopped: bool,
) -> Result<(), CliError> {
    let done = ended.iter().filter(|e| **e == Ended::Complete).count();
    let failed: Vec<String> = tasks
        .iter()
        .zip(ended)
        .filter(|(_, e)| matches!(e, Ended::Failed(_) | Ended::Spawn(_)))
        .map(|(t, _)| t.number.to_string())
        .collect();
    let line = format!("ran {done} of {} run(s) to completion", tasks.len());
    if stopped {
        return Err(CliError::Interrupted(anyhow!(
            "{line}; stopped by a signal: the runs in progress checkpointed; `caking campaign run` again resumes them"
        )));
    }
    if !failed.is_empty() || !reported.is_empty() {
        let before: Vec<String> = reported.iter().map(|(n, _)| n.to_string()).collect();
        return Err(CliError::Failure(anyhow!(
            "{line}; failed now: [{}], failed before: [{}] (each run's log.txt and manifest.json are in its folder; \
             `caking campaign status` lists them)",
            failed.join(", "),
            before.join(", ")
        )));
    }
    let g = gather::collect(c, runs, out).map_err(folder_error)?;
    let files: Vec<String> = g.files.iter().map(|f| f.display().to_string()).collect();
    crate::args::print(&format!(
        "{line}; all {} complete; gathered into {}\n",
        g.complete,
        files.join(", ")
    ))
}

fn status(a: &FolderArgs) -> Result<(), CliError> {
    let out = out_dir(a);
    let (_, runs, _) = open(&a.file, false)?;
    use std::fmt::Write as _;
    let mut text = String::new();
    let mut counts: Vec<(&'static str, usize)> = Vec::new();
    for run in &runs {
        let st = state(&run_dir(&out, run), &run.hash);
        let word = st.word();
        match counts.iter_mut().find(|(w, _)| *w == word) {
            Some((_, n)) => *n += 1,
            None => counts.push((word, 1)),
        }
        let _ = writeln!(
            text,
            "{:>5}  {}  {:<24}  {}",
            run.number,
            run.id(),
            word,
            run.describe()
        );
    }
    let summary: Vec<String> = counts.iter().map(|(w, n)| format!("{n} {w}")).collect();
    let _ = writeln!(
        text,
        "{} run(s) in {}: {}",
        runs.len(),
        out.display(),
        summary.join(", ")
    );
    crate::args::print(&text)
}

fn collect(a: &FolderArgs) -> Result<(), CliError> {
    let out = out_dir(a);
    let (c, runs, _) = open(&a.file, false)?;
    let g = gather::collect(&c, &runs, &out).map_err(folder_error)?;
    let files: Vec<String> = g.files.iter().map(|f| f.display().to_string()).collect();
    let line = format!(
        "{} of {} run(s) complete; wrote {}",
        g.complete,
        runs.len(),
        files.join(", ")
    );
    if g.incomplete.is_empty() {
        return crate::args::print(&format!("{line}\n"));
    }
    let missing: Vec<String> = g
        .incomplete
        .iter()
        .map(|(n, d, s)| format!("run {n} ({d}): {s}"))
        .collect();
    Err(CliError::Failure(anyhow!(
        "{line}; the tables mark the runs that are not complete (status column):\n  {}",
        missing.join("\n  ")
    )))
}
