//! The Slurm executor: one `sbatch --array` job with one task per run to do, each task
//! running `caking run` on its run folder's scene (the same command line the local executor
//! runs), so that any Slurm cluster runs a campaign as it is. The job script is written to
//! `<out>/slurm/array.sh`; each task's output goes to `<out>/slurm/task-<n>.log`. Progress
//! and results are read from the run manifests (`caking campaign status`, `collect`), never
//! from the scheduler.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::anyhow;

use super::local::run_args;
use super::local::Task;
use crate::CliError;

/// What the job asks of the scheduler.
#[derive(Debug, Clone, Default)]
pub struct Request {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` (Slurm's forms: `MM`, `HH:MM:SS`, `D-HH`...).
    pub time: Option<String>,
    /// `--cpus-per-task` (also each run's `--threads`).
    pub cpus_per_task: Option<usize>,
}

/// `text` quoted for a POSIX shell.
fn quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', "'\\''"))
}

/// A Slurm option value: refused where it holds a character that would end the `#SBATCH`
/// line or a shell word.
fn option_value(flag: &str, value: &str) -> Result<String, CliError> {
    if value.is_empty()
        || value
            .chars()
            .any(|c| c.is_whitespace() || c.is_control() || "'\"\\$`#".contains(c))
    {
        return Err(crate::usage!(
            "{flag} {value:?}: not a Slurm value (no spaces, quotes or `$#\\`)"
        ));
    }
    Ok(value.to_string())
}

/// The job script: `#SBATCH` lines, then one `case` branch per array task.
pub fn script(
    name: &str,
    tasks: &[Task],
    caking: &Path,
    logs: &Path,
    req: &Request,
) -> Result<String, CliError> {
    let mut s = String::from("#!/bin/bash\n");
    s.push_str(&format!(
        "#SBATCH --job-name={}\n",
        option_value("campaign name", &format!("caking-{name}"))?
    ));
    s.push_str(&format!("#SBATCH --array=0-{}\n", tasks.len().saturating_sub(1)));
    s.push_str(&format!(
        "#SBATCH --cpus-per-task={}\n",
        req.cpus_per_task.unwrap_or(1)
    ));
    let log = logs.join("task-%a.log").display().to_string();
    s.push_str(&format!("#SBATCH --output={}\n", option_value("--out", &log)?));
    if let Some(p) = &req.partition {
        s.push_str(&format!(
            "#SBATCH --partition={}\n",
            option_value("--partition", p)?
        ));
    }
    if let Some(t) = &req.time {
        s.push_str(&format!("#SBATCH --time={}\n", option_value("--time", t)?));
    }
    s.push_str(
        "# Written by `caking campaign run --executor slurm`: task n runs `caking run` on one run folder.\n\
         # `caking campaign status` and `caking campaign collect` read the folders' manifests.\n\
         set -u\ncase \"$SLURM_ARRAY_TASK_ID\" in\n",
    );
    for (k, t) in tasks.iter().enumerate() {
        let words: Vec<String> = std::iter::once(caking.display().to_string())
            .chain(
                run_args(&t.dir, t.action, req.cpus_per_task)
                    .iter()
                    .map(|a| a.to_string_lossy().into_owned()),
            )
            .map(|w| quote(&w))
            .collect();
        s.push_str(&format!(
            "  {k}) exec {} ;;  # run {}: {}\n",
            words.join(" "),
            t.number,
            t.label.replace('\n', " ")
        ));
    }
    s.push_str("  *) echo \"no run for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\nesac\n");
    Ok(s)
}

/// Writes the job script into `<out>/slurm/` and submits it with `sbatch --parsable`;
/// returns the job id and the script's path.
pub fn submit(
    name: &str,
    tasks: &[Task],
    out: &Path,
    caking: &Path,
    req: &Request,
) -> Result<(String, PathBuf), CliError> {
    let dir = out.join("slurm");
    std::fs::create_dir_all(&dir).map_err(|e| anyhow!("cannot create {}: {e}", dir.display()))?;
    let path = dir.join("array.sh");
    let text = script(name, tasks, caking, &dir, req)?;
    caking_atomic::write(&path, text.as_bytes()).map_err(|e| CliError::Failure(anyhow!(e)))?;
    let output = Command::new("sbatch")
        .arg("--parsable")
        .arg(&path)
        .output()
        .map_err(|e| CliError::Failure(anyhow!("cannot run sbatch (is Slurm installed here?): {e}")))?;
    if !output.status.success() {
        return Err(CliError::Failure(anyhow!(
            "sbatch {} failed ({}): {}",
            path.display(),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        )));
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    // `--parsable` prints `jobid` or `jobid;cluster`.
    let id = stdout.trim().split(';').next().unwrap_or("").to_string();
    Ok((id, path))
}

#[cfg(test)]
mod tests {
    use super::*;
    use caking_scene::campaign::folders::Action;

    #[test]
    fn the_job_script_has_one_task_per_run_and_refuses_odd_values() {
        let tasks: Vec<Task> = (0..3)
            .map(|k| Task {
                number: k + 2,
                label: format!("seed = {k}"),
                dir: PathBuf::from(format!("/o/runs/it's-{k}")),
                action: if k == 1 { Action::Resume } else { Action::Start },
            })
            .collect();
        let req = Request {
            partition: Some("main".into()),
            time: Some("01:00:00".into()),
            cpus_per_task: Some(2),
        };
        let s = script("c", &tasks, Path::new("/bin/caking"), Path::new("/o/slurm"), &req).unwrap();
        for line in [
            "#SBATCH --array=0-2\n",
            "#SBATCH --cpus-per-task=2\n",
            "#SBATCH --partition=main\n",
            "#SBATCH --time=01:00:00\n",
            "#SBATCH --output=/o/slurm/task-%a.log\n",
            "  1) exec '/bin/caking' 'run' '/o/runs/it'\\''s-1/scene.toml' '--out' '/o/runs/it'\\''s-1' '--quiet' \
             '--restart' '/o/runs/it'\\''s-1/checkpoint.txt' '--threads' '2' ;;  # run 3: seed = 1\n",
        ] {
            assert!(s.contains(line), "{line}\nin\n{s}");
        }
        let bad = Request {
            partition: Some("a b".into()),
            ..Request::default()
        };
        let e = script("c", &tasks, Path::new("/bin/caking"), Path::new("/o"), &bad).unwrap_err();
        let CliError::Usage(e) = e else {
            panic!("a usage error")
        };
        assert!(e.to_string().contains("--partition \"a b\""), "{e}");
    }
}
