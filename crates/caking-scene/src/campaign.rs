//! Campaign files: many runs of one base scene. A campaign (TOML) names a base scene (a
//! file, or `seed` for the seed's REV of [`crate::seed::rev_tensile`]), fixed changes to it
//! (`[set]`, `unset`), and sweeps over any scene key by its dotted name (lists or ranges),
//! crossed or zipped. [`Campaign::expand`] turns it into runs, each a resolved scene value
//! whose TOML text's SHA-256 names the run ([`Run::hash`]): the same scene is the same run,
//! wherever and whenever it is run. [`Campaign::check_run`] applies to a run every check
//! `caking check` applies to a scene.
//!
//! ```toml
//! [campaign]
//! base = "seed"                    # or a scene file, relative to the campaign file
//! combine = "cross"                # or "zip": the k-th value of every sweep together
//! mean_over = ["particles.packing.seed"]   # the keys a point's scatter is taken over
//!
//! [set]
//! "particles.packing.count" = 1000
//!
//! [[sweep]]
//! key = "phase[distribute_liquid].saturation"
//! values = [1, 2, 4]
//! times = 0.0064                   # each value multiplied by this
//!
//! [[sweep]]
//! key = "particles.packing.seed"
//! from = 1
//! to = 3
//! step = 1
//! ```

pub mod folders;
pub mod gather;
pub mod keys;
pub mod lock;

use std::path::{Path, PathBuf};

use serde::Deserialize;
use sha2::{Digest, Sha256};
use toml::Value;

use crate::file::SceneFile;
use crate::phases::Phase;
use crate::{Scene, SceneError};
use keys::KeyPath;

/// At most this many runs in one campaign.
pub const MAX_RUNS: usize = 100_000;

/// Why a campaign cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    /// The file cannot be read.
    #[error("{path}: cannot read: {message}")]
    Read {
        /// File.
        path: String,
        /// What happened.
        message: String,
    },
    /// A key or value of the campaign file is not acceptable.
    #[error("{path}{}: {key}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        /// File.
        path: String,
        /// Line, where found.
        line: Option<usize>,
        /// The campaign key (`sweep[2].values`, `campaign.base`).
        key: String,
        /// What is wrong.
        message: String,
    },
    /// The base scene is not a valid scene.
    #[error("{path}: campaign.base: {source}")]
    Base {
        /// The campaign file.
        path: String,
        /// The scene's error.
        source: SceneError,
    },
    /// One expanded run's scene is refused.
    #[error("{path}: run {run} ({point}): {message}")]
    Run {
        /// The campaign file.
        path: String,
        /// The run's number, from 1.
        run: usize,
        /// The run's sweep values, `key = value, ...`, keys as typed.
        point: String,
        /// What is wrong (the scene's error names the scene key).
        message: String,
    },
}

/// How sweeps combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    /// Every combination; the first sweep varies slowest.
    Cross,
    /// The k-th value of every sweep together (all sweeps the same length).
    Zip,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignFile {
    campaign: CampaignTable,
    #[serde(default)]
    set: toml::Table,
    #[serde(default, rename = "sweep")]
    sweeps: Vec<SweepTable>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignTable {
    base: String,
    combine: Option<Combine>,
    #[serde(default)]
    unset: Vec<String>,
    #[serde(default)]
    mean_over: Vec<String>,
    plot_x: Option<String>,
    fields: Option<Vec<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepTable {
    key: String,
    values: Option<Vec<Value>>,
    from: Option<Value>,
    to: Option<Value>,
    step: Option<Value>,
    count: Option<usize>,
    times: Option<f64>,
}

/// One swept key and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The key, as typed.
    pub key: KeyPath,
    /// Its values, in order.
    pub values: Vec<Value>,
}

/// A parsed, checked campaign file.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// The campaign file.
    pub path: PathBuf,
    text: String,
    base: SceneFile,
    base_dir: PathBuf,
    set: Vec<(KeyPath, Value)>,
    unset: Vec<KeyPath>,
    /// The sweeps, in the file's order.
    pub sweeps: Vec<Sweep>,
    /// How they combine.
    pub combine: Combine,
    /// Sweep keys whose runs are the scatter of one point (packings, seeds).
    pub mean_over: Vec<String>,
    /// The sweep key of the figure's x axis (default: the first sweep not in `mean_over`).
    pub plot_x: Option<String>,
    /// The tensile summary's fields to gather (default: all).
    pub fields: Option<Vec<String>>,
}

/// One run of a campaign: a resolved scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Position in the expansion, from 1.
    pub number: usize,
    /// The sweep values of this run, keys as typed, in the sweeps' order.
    pub point: Vec<(String, Value)>,
    /// The resolved scene.
    pub scene: SceneFile,
    /// Its TOML text (what the run folder's `scene.toml` holds).
    pub text: String,
    /// SHA-256 of `text`, hex: the run's name.
    pub hash: String,
}

impl Run {
    /// The run folder's name: the first 16 hex digits of the hash.
    pub fn id(&self) -> &str {
        &self.hash[..16]
    }

    /// `key = value, ...` (keys as typed; "no sweep" for a campaign without sweeps).
    pub fn describe(&self) -> String {
        describe(&self.point)
    }
}

/// The tensile summary's fields as `tensile.json` names them
/// ([`crate::experiment::TensileSummary`], in its order).
pub const SUMMARY_FIELDS: [&str; 16] = [
    "strength_pa",
    "peak_displacement_ratio",
    "coordination_at_peak",
    "mean_bridge_force_at_peak_n",
    "bridges_at_peak",
    "start_stress_pa",
    "end_stress_pa",
    "end_displacement_ratio",
    "failure_fraction",
    "failure_displacement_ratio",
    "velocity_m_per_s",
    "area_m2",
    "mean_radius_m",
    "particles",
    "steps",
    "wall_time_s",
];

/// Mean and sample standard deviation (n - 1) of `values`, summed in order (figure 7's
/// means over packings in validation and a campaign's points are this one function);
/// `None` for the deviation of fewer than two values, NaN for the mean of none.
pub fn mean_std(values: &[f64]) -> (f64, Option<f64>) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, None);
    }
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, Some(var.sqrt()))
}

/// SHA-256 of `text`, hex.
pub fn sha256_hex(text: &str) -> String {
    Sha256::digest(text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl Campaign {
    fn invalid(&self, line: Option<usize>, key: &str, message: impl Into<String>) -> CampaignError {
        CampaignError::Invalid {
            path: self.path.display().to_string(),
            line,
            key: key.to_string(),
            message: message.into(),
        }
    }

    fn sweep_line(&self, index: usize, key: &str) -> Option<usize> {
        crate::locate_nth_key(&self.text, "sweep", index, key)
            .or_else(|| crate::locate_nth_table(&self.text, "sweep", index))
    }

    /// Reads, parses and checks the campaign file at `path` (the runs are checked by
    /// [`Campaign::expand`] and [`Campaign::check_run`]).
    pub fn load(path: &Path) -> Result<Self, CampaignError> {
        let text = std::fs::read_to_string(path).map_err(|e| CampaignError::Read {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_text(path, &text)
    }

    /// Parses and checks campaign text named `path` (relative base scenes are read from
    /// the folder of `path`).
    pub fn from_text(path: &Path, text: &str) -> Result<Self, CampaignError> {
        let file: CampaignFile = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|s| crate::line_col(text, s.start).0);
            CampaignError::Invalid {
                path: path.display().to_string(),
                line,
                key: "campaign".into(),
                message: e.message().to_string(),
            }
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let (base, base_dir) = load_base(path, &dir, &file.campaign.base, text)?;
        let mut c = Campaign {
            path: path.to_path_buf(),
            text: text.to_string(),
            base,
            base_dir,
            set: Vec::new(),
            unset: Vec::new(),
            sweeps: Vec::new(),
            combine: file.campaign.combine.unwrap_or(Combine::Cross),
            mean_over: file.campaign.mean_over,
            plot_x: file.campaign.plot_x,
            fields: file.campaign.fields,
        };
        for k in &file.campaign.unset {
            let key = KeyPath::parse(k)
                .map_err(|m| c.invalid(crate::locate_key(text, "campaign", "unset"), "campaign.unset", m))?;
            c.unset.push(key);
        }
        let mut set = Vec::new();
        flatten("", &file.set, &mut set);
        for (k, v) in set {
            let line = text.lines().position(|l| l.contains(k.as_str())).map(|n| n + 1);
            let key = KeyPath::parse(&k).map_err(|m| c.invalid(line, &format!("set.{k}"), m))?;
            c.set.push((key, v));
        }
        for (i, s) in file.sweeps.into_iter().enumerate() {
            let key = KeyPath::parse(&s.key)
                .map_err(|m| c.invalid(c.sweep_line(i, "key"), &format!("sweep[{}].key", i + 1), m))?;
            let values = sweep_values(&s).map_err(|(field, m)| {
                c.invalid(c.sweep_line(i, field), &format!("sweep[{}].{field}", i + 1), m)
            })?;
            if c.sweeps.iter().any(|o| o.key.text == key.text) {
                return Err(c.invalid(
                    c.sweep_line(i, "key"),
                    &format!("sweep[{}].key", i + 1),
                    format!("`{}` is swept twice", key.text),
                ));
            }
            c.sweeps.push(Sweep { key, values });
        }
        c.check_names()?;
        Ok(c)
    }

    /// The summary fields to gather: `fields`, or every field but the wall time (which
    /// differs from run to run, so that two executors' tables can be compared bit for bit).
    pub fn gathered_fields(&self) -> Vec<&str> {
        match &self.fields {
            Some(f) => f.iter().map(String::as_str).collect(),
            None => SUMMARY_FIELDS
                .iter()
                .copied()
                .filter(|f| *f != "wall_time_s")
                .collect(),
        }
    }

    /// `mean_over`, `plot_x` name sweep keys; `fields` name summary fields; zipped sweeps have one length; the number
    /// of runs is bounded.
    fn check_names(&self) -> Result<(), CampaignError> {
        let line = |k: &str| crate::locate_key(&self.text, "campaign", k);
        let swept = |k: &str| self.sweeps.iter().any(|s| s.key.text == k);
        for k in &self.mean_over {
            if !swept(k) {
                return Err(self.invalid(
                    line("mean_over"),
                    "campaign.mean_over",
                    format!("`{k}` is not a swept key"),
                ));
            }
        }
        if let Some(f) = self
            .fields
            .iter()
            .flatten()
            .find(|f| !SUMMARY_FIELDS.contains(&f.as_str()))
        {
            return Err(self.invalid(
                line("fields"),
                "campaign.fields",
                format!(
                    "`{f}` is not a field of the tensile summary ({})",
                    SUMMARY_FIELDS.join(", ")
                ),
            ));
        }
        if let Some(k) = self.plot_x.as_deref().filter(|k| !swept(k)) {
            return Err(self.invalid(
                line("plot_x"),
                "campaign.plot_x",
                format!("`{k}` is not a swept key"),
            ));
        }
        let runs = match self.combine {
            Combine::Zip => {
                let n = self.sweeps.first().map_or(1, |s| s.values.len());
                if let Some((i, s)) = self.sweeps.iter().enumerate().find(|(_, s)| s.values.len() != n) {
                    return Err(self.invalid(
                        self.sweep_line(i, "key"),
                        &format!("sweep[{}]", i + 1),
                        format!(
                            "has {} values, the first sweep {n}: zipped sweeps have one length",
                            s.values.len()
                        ),
                    ));
                }
                n
            }
            Combine::Cross => self
                .sweeps
                .iter()
                .try_fold(1usize, |n, s| n.checked_mul(s.values.len()))
                .unwrap_or(usize::MAX),
        };
        if runs > MAX_RUNS {
            return Err(self.invalid(
                None,
                "sweep",
                format!("{runs} runs: at most {MAX_RUNS} in one campaign"),
            ));
        }
        Ok(())
    }

    /// The sweep values of every run, in order.
    fn points(&self) -> Vec<Vec<(String, Value)>> {
        let n = match self.combine {
            Combine::Zip => self.sweeps.first().map_or(1, |s| s.values.len()),
            Combine::Cross => self.sweeps.iter().map(|s| s.values.len()).product(),
        };
        (0..n)
            .map(|k| {
                let mut rest = k;
                let mut idx = vec![0; self.sweeps.len()];
                for (j, s) in self.sweeps.iter().enumerate().rev() {
                    idx[j] = match self.combine {
                        Combine::Zip => k,
                        Combine::Cross => {
                            let i = rest % s.values.len();
                            rest /= s.values.len();
                            i
                        }
                    };
                }
                self.sweeps
                    .iter()
                    .zip(idx)
                    .map(|(s, i)| (s.key.text.clone(), s.values[i].clone()))
                    .collect()
            })
            .collect()
    }

    /// The runs: the base scene with `unset`, `[set]` and each point's sweep values applied,
    /// read back as a scene (unknown keys and wrong types refused, naming the run), file
    /// paths made absolute, hashed. Two runs of one scene are refused.
    pub fn expand(&self) -> Result<Vec<Run>, CampaignError> {
        let base =
            Value::try_from(&self.base).map_err(|e| self.invalid(None, "campaign.base", e.to_string()))?;
        let mut runs: Vec<Run> = Vec::new();
        for (k, point) in self.points().into_iter().enumerate() {
            let number = k + 1;
            let fail = |message: String| CampaignError::Run {
                path: self.path.display().to_string(),
                run: number,
                point: describe(&point),
                message,
            };
            let mut scene = base.clone();
            for key in &self.unset {
                key.unset(&mut scene)
                    .map_err(|m| fail(format!("campaign.unset: {m}")))?;
            }
            for (key, v) in &self.set {
                key.set(&mut scene, v.clone())
                    .map_err(|m| fail(format!("set: {m}")))?;
            }
            for (s, (_, v)) in self.sweeps.iter().zip(&point) {
                s.key.set(&mut scene, v.clone()).map_err(&fail)?;
            }
            let text =
                toml::to_string(&scene).map_err(|e| fail(format!("cannot be written as TOML: {e}")))?;
            let mut file: SceneFile =
                toml::from_str(&text).map_err(|e| fail(format!("the scene refuses it: {}", e.message())))?;
            if let Some(f) = file
                .particles
                .file
                .as_mut()
                .filter(|f| Path::new(f.as_str()).is_relative())
            {
                let p = std::path::absolute(self.base_dir.join(&*f))
                    .map_err(|e| fail(format!("particles.file {f}: {e}")))?;
                *f = p.display().to_string();
            }
            let text = file
                .to_toml()
                .map_err(|e| fail(format!("cannot be written as TOML: {e}")))?;
            let hash = sha256_hex(&text);
            if let Some(o) = runs.iter().find(|o| o.hash == hash) {
                return Err(fail(format!(
                    "the same scene as run {} ({}): a campaign runs each scene once",
                    o.number,
                    o.describe()
                )));
            }
            runs.push(Run {
                number,
                point,
                scene: file,
                text,
                hash,
            });
        }
        Ok(runs)
    }

    /// Validates and lowers a run's scene and builds its simulation: every check `caking
    /// check` applies. The scene's errors name the scene key; the message names the run.
    pub fn check_run(&self, run: &Run) -> Result<Scene, CampaignError> {
        let fail = |e: SceneError| CampaignError::Run {
            path: self.path.display().to_string(),
            run: run.number,
            point: run.describe(),
            message: e.to_string(),
        };
        let name = PathBuf::from(format!("run-{}/scene.toml", run.id()));
        let scene = crate::seed::lower_value(&name, &self.base_dir, &run.scene).map_err(fail)?;
        scene.build(None).map_err(fail)?;
        Ok(scene)
    }
}

fn describe(point: &[(String, Value)]) -> String {
    if point.is_empty() {
        return "no sweep".into();
    }
    point
        .iter()
        .map(|(k, v)| format!("{k} = {}", keys::display(v)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `[set]` as dotted keys: nested tables (`particles.packing.count = 1` unquoted) are
/// joined with dots; a quoted key (`"phase[tensile].velocity"`) stays as written.
fn flatten(prefix: &str, table: &toml::Table, out: &mut Vec<(String, Value)>) {
    for (k, v) in table {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            Value::Table(t) => flatten(&key, t, out),
            v => out.push((key, v.clone())),
        }
    }
}

/// The base scene: the seed's REV, or a scene file relative to the campaign's folder.
fn load_base(path: &Path, dir: &Path, base: &str, text: &str) -> Result<(SceneFile, PathBuf), CampaignError> {
    if base == "seed" {
        return Ok((crate::seed::rev_tensile(), dir.to_path_buf()));
    }
    let scene_path = dir.join(base);
    let scene_text = std::fs::read_to_string(&scene_path).map_err(|e| CampaignError::Invalid {
        path: path.display().to_string(),
        line: crate::locate_key(text, "campaign", "base"),
        key: "campaign.base".into(),
        message: format!(
            "\"{base}\": cannot read {}: {e} (give a scene file or \"seed\")",
            scene_path.display()
        ),
    })?;
    let file = crate::parse(&scene_path, &scene_text).map_err(|source| CampaignError::Base {
        path: path.display().to_string(),
        source,
    })?;
    let scene_dir = scene_path.parent().map(Path::to_path_buf).unwrap_or_default();
    Ok((file, scene_dir))
}

/// A sweep's values: a list (each multiplied by `times`), or `from`..`to` by `step`
/// (integers stay integers) or in `count` equal steps; the error names the field.
fn sweep_values(s: &SweepTable) -> Result<Vec<Value>, (&'static str, String)> {
    let values = match (&s.values, &s.from, &s.to, &s.step, s.count) {
        (Some(v), None, None, None, None) => v.clone(),
        (None, Some(a), Some(b), Some(step), None) => stepped(a, b, step)?,
        (None, Some(a), Some(b), None, Some(n)) => {
            let (a, b) = (number(a, "from")?, number(b, "to")?);
            if n < 2 {
                return Err(("count", format!("{n}: at least 2 (from and to)")));
            }
            (0..n)
                .map(|k| Value::Float(a + (b - a) * k as f64 / (n - 1) as f64))
                .collect()
        }
        _ => {
            return Err((
                "values",
                "give `values = [...]`, or `from`, `to` and `step`, or `from`, `to` and `count`".into(),
            ))
        }
    };
    if values.is_empty() {
        return Err(("values", "is empty: a sweep has at least one value".into()));
    }
    if values.len() > MAX_RUNS {
        return Err(("values", format!("{} values: at most {MAX_RUNS}", values.len())));
    }
    match s.times {
        None => Ok(values),
        Some(t) if !t.is_finite() => Err(("times", format!("{t} is not finite"))),
        Some(t) => values
            .iter()
            .map(|v| number(v, "values").map(|x| Value::Float(x * t)))
            .collect(),
    }
}

fn number(v: &Value, field: &'static str) -> Result<f64, (&'static str, String)> {
    match v {
        Value::Integer(n) => Ok(*n as f64),
        Value::Float(x) if x.is_finite() => Ok(*x),
        other => Err((field, format!("{other} is not a finite number"))),
    }
}

fn stepped(a: &Value, b: &Value, step: &Value) -> Result<Vec<Value>, (&'static str, String)> {
    if let (Value::Integer(a), Value::Integer(b), Value::Integer(s)) = (a, b, step) {
        if *s <= 0 {
            return Err(("step", format!("{s}: must be positive")));
        }
        if b < a {
            return Err(("to", format!("{b} is below from = {a}")));
        }
        let n = ((b - a) / s) as usize + 1;
        if n > MAX_RUNS {
            return Err(("step", format!("{n} values: at most {MAX_RUNS}")));
        }
        return Ok((0..n as i64).map(|k| Value::Integer(a + k * s)).collect());
    }
    let (a, b, s) = (number(a, "from")?, number(b, "to")?, number(step, "step")?);
    if s <= 0.0 {
        return Err(("step", format!("{s}: must be positive")));
    }
    if b < a {
        return Err(("to", format!("{b} is below from = {a}")));
    }
    // Whole steps up to `to`, allowing for the rounding of (to - from) / step.
    let n = ((b - a) / s * (1.0 + 1e-12)).floor() + 1.0;
    if n > MAX_RUNS as f64 {
        return Err(("step", format!("{n} values: at most {MAX_RUNS}")));
    }
    Ok((0..n as usize).map(|k| Value::Float(a + k as f64 * s)).collect())
}

/// Steps the equilibration of the seed's REV takes at dt = 2.5e-9 s (validation's studies
/// measured about 2 500 on 1 000 particles); an estimate, scaled by the time step.
const EQUILIBRATION_STEPS_AT_REF_DT: f64 = 2500.0;
/// The time step of that measurement [s].
const REF_DT: f64 = 2.5e-9;

/// Estimated particle-steps of a scene: `[simulation] steps`, or per phase: run steps, the
/// pull's displacement over speed and time step, an equilibration as measured on the seed's
/// REV (at most its time limit).
pub fn particle_steps(scene: &Scene) -> f64 {
    let dt = scene.settings.dt;
    let n = scene.spheres.len() as f64;
    let r = scene.spheres.iter().map(|s| s.radius).sum::<f64>() / n.max(1.0);
    if scene.phases.is_empty() {
        return n * scene.steps as f64;
    }
    let steps: f64 = scene
        .phases
        .iter()
        .map(|p| match p {
            Phase::Run { steps, .. } => *steps as f64,
            Phase::Equilibrate { options, .. } => {
                (options.max_time / dt).min(EQUILIBRATION_STEPS_AT_REF_DT * REF_DT / dt)
            }
            Phase::Tensile { options, .. } => options.max_displacement_ratio * r / (options.velocity * dt),
            Phase::DistributeLiquid { .. } | Phase::FixLayers { .. } => 0.0,
        })
        .sum();
    n * steps
}

#[cfg(test)]
mod tests;
