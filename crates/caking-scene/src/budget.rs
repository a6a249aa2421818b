//! The error budget of a tensile strength: the runs that measure each of its parts, built as
//! scene values from the one scene (other packings; half the time step; half the pull
//! speed; twice the particles; the exact Young-Laplace bridge), and the budget from their
//! strengths ([`ErrorBudget`]). Each part is what the strength moves by when that one
//! setting is refined, measured, not assumed; the packing part is the standard error of the
//! mean over the packings.
//!
//! The refined runs keep the curve's sampling in displacement (a run at half the step or
//! half the speed samples every twice as many steps), so that the peak is read at the same
//! displacements.

use serde::{Deserialize, Serialize};

use crate::file::{PhaseTable, SceneFile};
use crate::phases::DEFAULT_SAMPLE_EVERY;

/// The law every other law is measured against (caking-capillary's exact bridge).
pub const EXACT_LAW: &str = "young-laplace";

/// What a budget run measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Part {
    /// Another packing of the same statistics (another seed).
    Packing,
    /// Half the time step.
    TimeStep,
    /// Half the pull speed.
    Speed,
    /// Twice the particles (a larger REV at the same porosity).
    Size,
    /// The exact bridge law instead of the scene's.
    Law,
}

/// One run of a budget: its name (a folder name), what it measures and its scene.
#[derive(Debug, Clone, PartialEq)]
pub struct BudgetRun {
    /// Name, unique in the budget (`packing-seed-2`, `half-time-step`, ...).
    pub name: String,
    /// The part it measures.
    pub part: Part,
    /// The scene: the base scene with one setting changed.
    pub scene: SceneFile,
}

/// The runs of the budget of `base` (a scene with a generated packing, a capillary law and a
/// tensile phase), with `packings` packings in all (the base's and `packings - 1` more, on
/// the following seeds). Errors name what the scene lacks.
pub fn budget_runs(base: &SceneFile, packings: usize) -> Result<Vec<BudgetRun>, String> {
    let packing = base.particles.packing.as_ref().ok_or(
        "the error budget needs a generated packing ([particles.packing]): it reruns other seeds and sizes",
    )?;
    let tensile = base
        .phases
        .iter()
        .find_map(|p| match p {
            PhaseTable::Tensile(t) => Some(t),
            _ => None,
        })
        .ok_or("the error budget needs a tensile phase")?;
    let law = &base
        .capillary
        .as_ref()
        .ok_or("the error budget needs a [capillary] law")?
        .law;
    let sample_every = tensile.sample_every.unwrap_or(DEFAULT_SAMPLE_EVERY);
    let doubled = sample_every
        .checked_mul(2)
        .ok_or_else(|| format!("tensile sample_every {sample_every} is too large to double"))?;
    let mut runs = Vec::new();
    let variant = |name: String, part: Part, edit: &dyn Fn(&mut SceneFile)| {
        let mut scene = base.clone();
        edit(&mut scene);
        BudgetRun { name, part, scene }
    };
    for k in 1..packings.max(1) as u64 {
        let seed = packing
            .seed
            .checked_add(k)
            .filter(|s| i64::try_from(*s).is_ok())
            .ok_or_else(|| format!("packing seed {} + {k} is too large", packing.seed))?;
        runs.push(variant(format!("packing-seed-{seed}"), Part::Packing, &|s| {
            if let Some(p) = s.particles.packing.as_mut() {
                p.seed = seed;
            }
        }));
    }
    let resample = |s: &mut SceneFile| {
        if let Some(t) = s.tensile_mut() {
            t.sample_every = Some(doubled);
        }
    };
    runs.push(variant("half-time-step".into(), Part::TimeStep, &|s| {
        s.simulation.dt *= 0.5;
        resample(s);
    }));
    runs.push(variant("half-speed".into(), Part::Speed, &|s| {
        if let Some(t) = s.tensile_mut() {
            t.velocity *= 0.5;
        }
        resample(s);
    }));
    let count = packing
        .count
        .checked_mul(2)
        .ok_or_else(|| format!("{} particles are too many to double", packing.count))?;
    runs.push(variant("double-size".into(), Part::Size, &|s| {
        if let Some(p) = s.particles.packing.as_mut() {
            p.count = count;
        }
    }));
    if law != EXACT_LAW {
        runs.push(variant("exact-law".into(), Part::Law, &|s| {
            if let Some(c) = s.capillary.as_mut() {
                c.law = EXACT_LAW.into();
            }
        }));
    }
    Ok(runs)
}

/// A part measured by one run: its strength and the relative change from the base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Shift {
    /// The run (a [`BudgetRun::name`]).
    pub run: String,
    /// Its strength [Pa].
    pub strength_pa: f64,
    /// strength / base strength - 1 [-].
    pub relative: f64,
}

/// The packing part: the mean over the packings and its standard error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PackingScatter {
    /// Packings (the base's included).
    pub packings: usize,
    /// The runs of the other packings.
    pub runs: Vec<String>,
    /// Strength of each packing, the base's first [Pa].
    pub strengths_pa: Vec<f64>,
    /// Mean strength [Pa].
    pub mean_pa: f64,
    /// Standard error of the mean: sample standard deviation / sqrt(packings) [Pa].
    pub standard_error_pa: f64,
}

/// The error budget of one strength (module docs). Parts whose run is absent are `None`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ErrorBudget {
    /// The base run's strength [Pa].
    pub strength_pa: f64,
    /// Scatter between packings (with two or more).
    pub packings: Option<PackingScatter>,
    /// Half the time step.
    pub time_step: Option<Shift>,
    /// Half the pull speed.
    pub speed: Option<Shift>,
    /// Twice the particles.
    pub size: Option<Shift>,
    /// The exact bridge law.
    pub law: Option<Shift>,
}

impl ErrorBudget {
    /// The budget of `strength` [Pa] from the strengths of its runs (`(run, strength)`, the
    /// runs of [`budget_runs`]). Errors: a non-finite or non-positive strength.
    pub fn from_runs(strength: f64, results: &[(&BudgetRun, f64)]) -> Result<Self, String> {
        let bad = |name: &str, s: f64| format!("the strength of {name} is {s}: no budget from it");
        if !(strength.is_finite() && strength > 0.0) {
            return Err(bad("the base run", strength));
        }
        if let Some((r, s)) = results.iter().find(|(_, s)| !s.is_finite()) {
            return Err(bad(&r.name, *s));
        }
        let shift = |part: Part| {
            results.iter().find(|(r, _)| r.part == part).map(|(r, s)| Shift {
                run: r.name.clone(),
                strength_pa: *s,
                relative: s / strength - 1.0,
            })
        };
        let others: Vec<&(&BudgetRun, f64)> =
            results.iter().filter(|(r, _)| r.part == Part::Packing).collect();
        let packings = (!others.is_empty()).then(|| {
            let mut strengths = vec![strength];
            strengths.extend(others.iter().map(|(_, s)| *s));
            let n = strengths.len() as f64;
            let mean = strengths.iter().sum::<f64>() / n;
            let var = strengths.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / (n - 1.0);
            PackingScatter {
                packings: strengths.len(),
                runs: others.iter().map(|(r, _)| r.name.clone()).collect(),
                strengths_pa: strengths,
                mean_pa: mean,
                standard_error_pa: (var / n).sqrt(),
            }
        });
        Ok(ErrorBudget {
            strength_pa: strength,
            packings,
            time_step: shift(Part::TimeStep),
            speed: shift(Part::Speed),
            size: shift(Part::Size),
            law: shift(Part::Law),
        })
    }

    /// One line: `1.310e4 Pa +- 1.9e2 (3 packings) -1.7 % (dt / 2) ...`.
    pub fn line(&self) -> String {
        let mut s = format!("{:.4e} Pa", self.strength_pa);
        if let Some(p) = &self.packings {
            s += &format!(
                " +- {:.2e} (standard error of the mean {:.4e} Pa over {} packings)",
                p.standard_error_pa, p.mean_pa, p.packings
            );
        }
        for (shift, what) in [
            (&self.time_step, "dt / 2"),
            (&self.speed, "speed / 2"),
            (&self.size, "2x particles"),
            (&self.law, EXACT_LAW),
        ] {
            if let Some(x) = shift {
                s += &format!(" {:+.2} % ({what})", 100.0 * x.relative);
            }
        }
        s
    }
}
