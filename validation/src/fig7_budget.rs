//! The error budget of figure 7's strengths: besides the scatter over the packings (the
//! standard error of the mean, in [`crate::fig7`]), the parts that the accuracy/cost studies
//! ([`crate::studies_report`]) measured in the same validate run: time step, pull speed, REV
//! size, and the bridge law against the exact bridge. The speed part comes from figure 7's
//! own speed check where it ran (half figure 7's speed on its own REV), the speed study's
//! value then in its source.
//!
//! Each part is (refined - default) / default of a strength the study measured: "default" the
//! study's run at figure 7's setting, "refined" its run at the refined one, so a positive part
//! says that the converged strength is that much higher. Time step and speed: the study's
//! step (speed) below figure 7's nearest to half of it (in ratio); the source also gives the
//! change to the study's most refined run. Size: the mean over the
//! packings of the largest size the study ran against the mean at figure 7's size. Law: the
//! exact Young-Laplace bridge itself against the seed's toroidal law, at the saturation the
//! law study ran nearest to the row's (in ratio, the lower on a tie). The studies run on their
//! own REVs (size, packing, saturation), not on figure 7's: every part names its study and the
//! settings it was measured at ([`Part::source`]). A study that did not run, or did not run
//! figure 7's setting, gives no part: it is written as absent, never guessed.

use anyhow::{ensure, Context, Result};

use crate::fig7::{Fig7Config, SaturationRow, MULTIPLES, NU_REF};
use crate::studies::{mean_std, EnergyOutcome, Law, Outcome, RevOutcome, RevSpec};
use crate::studies_report::{pct, StudyConfig};
use crate::study_campaigns::{DT_CAMPAIGN_NAME, LAW_CAMPAIGN_NAME, SIZE_CAMPAIGN_NAME, SPEED_CAMPAIGN_NAME};
use crate::table::optional_cell;

/// The outcomes of [`StudyConfig::jobs`], by study.
#[derive(Debug, Clone)]
pub struct StudyOutcomes<'a> {
    /// The speed study's runs, one per speed.
    pub speed: Vec<&'a RevOutcome>,
    /// The time-step study's tensile runs, one per step.
    pub dt: Vec<&'a RevOutcome>,
    /// Its energy-balance runs.
    pub energy: Vec<&'a EnergyOutcome>,
    /// The law study's runs, law-major.
    pub law: Vec<&'a RevOutcome>,
    /// The size study's runs, size-major.
    pub size: Vec<&'a RevOutcome>,
}

impl StudyConfig {
    /// The outcomes of [`StudyConfig::jobs`] (same order) by study; errors if they are not
    /// as many as the jobs or a tensile job gave no tensile run.
    pub fn split<'a>(&self, outcomes: &'a [Outcome]) -> Result<StudyOutcomes<'a>> {
        let revs = |o: &'a [Outcome]| -> Result<Vec<&'a RevOutcome>> {
            o.iter().map(|o| o.rev().context("a tensile run")).collect()
        };
        let n_speed = self.speeds.len();
        let n_dt = self.dt_factors.len();
        let n_energy = self.energy_dt_factors.len();
        let n_law = Law::ALL.len() * self.law_saturations.len();
        let n_size: usize = self.sizes.iter().map(|(_, seeds)| seeds).sum();
        ensure!(
            outcomes.len() == n_speed + n_dt + n_energy + n_law + n_size,
            "{} study outcomes for {} jobs",
            outcomes.len(),
            n_speed + n_dt + n_energy + n_law + n_size
        );
        let (speed, rest) = outcomes.split_at(n_speed);
        let (dt, rest) = rest.split_at(n_dt);
        let (energy, rest) = rest.split_at(n_energy);
        let (law, size) = rest.split_at(n_law);
        Ok(StudyOutcomes {
            speed: revs(speed)?,
            dt: revs(dt)?,
            energy: energy
                .iter()
                .map(|o| o.energy().context("an energy run"))
                .collect::<Result<_>>()?,
            law: revs(law)?,
            size: revs(size)?,
        })
    }
}

/// A strength a study measured: the run's settings and its strength [Pa].
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// The run.
    pub spec: RevSpec,
    /// Its strength [Pa].
    pub strength: f64,
}

/// Figure 7's own speed check: its run at the check saturation on the first packing at
/// figure 7's speed, and the same run at the check's slower speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedCheck {
    /// The run at figure 7's speed.
    pub default: Measured,
    /// The run at the slower speed.
    pub slower: Measured,
}

/// The strengths of the studies' tensile runs in one validate run, by study; an empty list
/// is a study that did not run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StudyStrengths {
    /// The speed study's.
    pub speed: Vec<Measured>,
    /// The time-step study's (its tensile runs).
    pub dt: Vec<Measured>,
    /// The law study's.
    pub law: Vec<Measured>,
    /// The size study's.
    pub size: Vec<Measured>,
}

impl StudyStrengths {
    /// The strengths of `outcomes`' tensile runs.
    pub fn from_outcomes(outcomes: &StudyOutcomes) -> Self {
        let measured = |runs: &[&RevOutcome]| {
            runs.iter()
                .map(|r| Measured {
                    spec: r.spec.clone(),
                    strength: r.strength(),
                })
                .collect()
        };
        StudyStrengths {
            speed: measured(&outcomes.speed),
            dt: measured(&outcomes.dt),
            law: measured(&outcomes.law),
            size: measured(&outcomes.size),
        }
    }

    /// The runs of `study`.
    pub fn runs(&self, study: Study) -> &[Measured] {
        match study {
            Study::TimeStep => &self.dt,
            Study::Speed => &self.speed,
            Study::Size => &self.size,
            Study::Law => &self.law,
        }
    }
}

/// The study a part comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Study {
    /// Time step.
    TimeStep,
    /// Pull speed.
    Speed,
    /// REV size.
    Size,
    /// Bridge law against the exact bridge.
    Law,
}

impl Study {
    /// The four, in the order of the budget's line and columns.
    pub const ALL: [Study; 4] = [Study::TimeStep, Study::Speed, Study::Size, Study::Law];

    /// The part's short name: its label in the line, its columns' prefix.
    pub fn name(self) -> &'static str {
        match self {
            Study::TimeStep => "dt",
            Study::Speed => "speed",
            Study::Size => "size",
            Study::Law => "law",
        }
    }

    /// The study with its campaign file, for the sources.
    pub fn title(self) -> String {
        let (what, file) = match self {
            Study::TimeStep => ("time-step", DT_CAMPAIGN_NAME),
            Study::Speed => ("speed", SPEED_CAMPAIGN_NAME),
            Study::Size => ("size", SIZE_CAMPAIGN_NAME),
            Study::Law => ("law", LAW_CAMPAIGN_NAME),
        };
        format!("the {what} study ({file})")
    }
}

/// One part of a strength's budget.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// (refined - default) / default [-], finite; `None` where not measured in this run.
    pub relative: Option<f64>,
    /// The study and settings it was measured at, or why it is absent.
    pub source: String,
}

impl Part {
    fn absent(why: String) -> Self {
        Part {
            relative: None,
            source: format!("not measured in this run: {why}"),
        }
    }

    /// The part from the study's `default` and `refined` strengths [Pa]; `compared` says
    /// what the two runs are, `spec` is the default run's (for its other settings).
    fn measured(study: Study, default: f64, refined: f64, compared: String, spec: &RevSpec) -> Self {
        let relative = refined / default - 1.0;
        if !(default > 0.0 && relative.is_finite()) {
            return Part::absent(format!(
                "{} gave strengths {default:e} and {refined:e} Pa",
                study.title()
            ));
        }
        Part {
            relative: Some(relative),
            source: format!("{}: {compared}; {}", study.title(), conditions(spec, study)),
        }
    }
}

/// The settings of `spec` but the one `varied` compares.
fn conditions(spec: &RevSpec, varied: Study) -> String {
    let mut c = Vec::new();
    if varied != Study::Size {
        c.push(format!("{} particles, packing {}", spec.particles, spec.seed));
    }
    if varied != Study::Law {
        c.push(format!("nu {:.2} %", 100.0 * spec.saturation));
    }
    if varied != Study::Speed {
        c.push(format!("{} m/s", spec.velocity));
    }
    if varied != Study::TimeStep {
        c.push(format!("dt {:e} s", spec.dt));
    }
    if varied != Study::Law {
        c.push(format!("{} law", spec.law.name()));
    }
    c.push(format!("pull to {} R", spec.max_displacement_ratio));
    c.join(", ")
}

/// Whether two settings are the same to rounding.
fn same(a: f64, b: f64) -> bool {
    (a / b - 1.0).abs() <= 1e-9
}

/// The part of a setting refined downwards (time step, speed): the run at figure 7's
/// `default` against the run below it nearest to half of it, in ratio; the source adds what
/// the study's most refined run gives, where that is another run.
fn halved_part(
    study: Study,
    runs: &[Measured],
    default: f64,
    setting: fn(&RevSpec) -> f64,
    unit: &str,
) -> Part {
    let what = study.name();
    let Some(base) = runs.iter().find(|m| same(setting(&m.spec), default)) else {
        return Part::absent(format!(
            "{} did not run figure 7's {what} {default:e} {unit}",
            study.title()
        ));
    };
    let from_half = |m: &&Measured| (setting(&m.spec) / (0.5 * default)).ln().abs();
    let Some(refined) = runs
        .iter()
        .filter(|m| setting(&m.spec) < default && !same(setting(&m.spec), default))
        .min_by(|a, b| from_half(a).total_cmp(&from_half(b)))
    else {
        return Part::absent(format!(
            "{} ran no {what} below figure 7's {default:e} {unit}",
            study.title()
        ));
    };
    // The study's most refined run, for the reader to see how far the halving is from it.
    let finest = runs
        .iter()
        .min_by(|a, b| setting(&a.spec).total_cmp(&setting(&b.spec)))
        .filter(|m| !std::ptr::eq(*m, refined))
        .map(|m| (setting(&m.spec), m.strength / base.strength - 1.0))
        .filter(|(_, r)| r.is_finite())
        .map_or(String::new(), |(x, r)| {
            format!(
                " (the study's most refined {what}, {x:e} {unit}, gives {})",
                pct(r)
            )
        });
    Part::measured(
        study,
        base.strength,
        refined.strength,
        format!(
            "{what} {:e} {unit} against figure 7's {default:e} {unit}{finest}",
            setting(&refined.spec)
        ),
        &base.spec,
    )
}

/// The size part: the mean strength over the packings of the largest size the study ran
/// against the mean at figure 7's `particles`.
fn size_part(runs: &[Measured], particles: usize) -> Part {
    let group = |n: usize| -> Vec<f64> {
        runs.iter()
            .filter(|m| m.spec.particles == n)
            .map(|m| m.strength)
            .collect()
    };
    let base = group(particles);
    let largest = runs.iter().map(|m| m.spec.particles).max().unwrap_or(0);
    if base.is_empty() {
        return Part::absent(format!(
            "{} did not run figure 7's {particles} particles",
            Study::Size.title()
        ));
    }
    if largest == particles {
        return Part::absent(format!(
            "{} ran no size above figure 7's {particles} particles",
            Study::Size.title()
        ));
    }
    let big = group(largest);
    let spec = &runs
        .iter()
        .find(|m| m.spec.particles == particles)
        .expect("a run at figure 7's size")
        .spec;
    Part::measured(
        Study::Size,
        mean_std(&base).0,
        mean_std(&big).0,
        format!(
            "mean of {} packings at {largest} particles against {} at figure 7's {particles}",
            big.len(),
            base.len()
        ),
        spec,
    )
}

/// The law part at `saturation`: the exact Young-Laplace bridge against the toroidal law, at the
/// saturation the study ran both nearest to `saturation` (in ratio, the lower on a tie).
fn law_part(runs: &[Measured], saturation: f64) -> Part {
    let mut pairs: Vec<(&Measured, &Measured)> = runs
        .iter()
        .filter(|t| t.spec.law == Law::Toroidal)
        .filter_map(|t| {
            runs.iter()
                .find(|x| x.spec.law == Law::YoungLaplace && same(x.spec.saturation, t.spec.saturation))
                .map(|x| (t, x))
        })
        .collect();
    pairs.sort_by(|a, b| a.0.spec.saturation.total_cmp(&b.0.spec.saturation));
    let away = |p: &&(&Measured, &Measured)| (p.0.spec.saturation / saturation).ln().abs();
    let Some((toroidal, exact)) = pairs.iter().min_by(|a, b| away(a).total_cmp(&away(b))) else {
        return Part::absent(format!(
            "{} ran no saturation with both the toroidal and the young-laplace law",
            Study::Law.title()
        ));
    };
    let nu = toroidal.spec.saturation;
    let at = if same(nu, saturation) {
        format!("at nu {:.2} %, this row's", 100.0 * nu)
    } else {
        format!(
            "at nu {:.2} %, the study's nearest to this row's {:.2} %",
            100.0 * nu,
            100.0 * saturation
        )
    };
    Part::measured(
        Study::Law,
        toroidal.strength,
        exact.strength,
        format!("exact Young-Laplace bridge against the toroidal law {at}"),
        &toroidal.spec,
    )
}

/// The speed part from figure 7's own speed check, on figure 7's REV; the source adds what
/// the speed study gives (`study`, its part), where it ran. `None` where the check is not
/// slower than figure 7's speed or gave no finite part.
fn own_speed_part(check: &SpeedCheck, study: Option<&Part>) -> Option<Part> {
    let (d, s) = (&check.default, &check.slower);
    let relative = s.strength / d.strength - 1.0;
    if !(s.spec.velocity < d.spec.velocity && d.strength > 0.0 && relative.is_finite()) {
        return None;
    }
    let title = Study::Speed.title();
    let also = study
        .and_then(|p| Some((p.relative?, p.source.strip_prefix(&format!("{title}: "))?)))
        .map_or(String::new(), |(r, what)| {
            format!("; {title} gives {} ({what})", pct(r))
        });
    Some(Part {
        relative: Some(relative),
        source: format!(
            "figure 7's own speed check: {} m/s against figure 7's {} m/s on its REV ({}){also}",
            s.spec.velocity,
            d.spec.velocity,
            conditions(&d.spec, Study::Speed)
        ),
    })
}

/// The budget of one saturation of figure 7.
#[derive(Debug, Clone, PartialEq)]
pub struct SaturationBudget {
    /// Saturation degree.
    pub saturation: f64,
    /// The parts, in the order of [`Study::ALL`].
    pub parts: [Part; 4],
}

/// The budget of each of figure 7's saturations ([`MULTIPLES`] x [`NU_REF`]) from the
/// studies of this run (`None`: they did not run) and, for the speed part, figure 7's own
/// speed check where it ran slower than figure 7 (it is measured on figure 7's REV; the
/// speed study's part is then given in its source).
pub fn budget(
    cfg: &Fig7Config,
    studies: Option<&StudyStrengths>,
    own_speed: Option<&SpeedCheck>,
) -> Vec<SaturationBudget> {
    MULTIPLES
        .iter()
        .map(|m| {
            let nu = m * NU_REF;
            SaturationBudget {
                saturation: nu,
                parts: Study::ALL.map(|study| {
                    let runs = studies.map_or(&[][..], |s| s.runs(study));
                    let from_study = if runs.is_empty() {
                        Part::absent(format!("{} did not run", study.title()))
                    } else {
                        match study {
                            Study::TimeStep => halved_part(study, runs, cfg.dt, |s| s.dt, "s"),
                            Study::Speed => halved_part(study, runs, cfg.velocity, |s| s.velocity, "m/s"),
                            Study::Size => size_part(runs, cfg.particles),
                            Study::Law => law_part(runs, nu),
                        }
                    };
                    match (study, own_speed) {
                        (Study::Speed, Some(check)) => {
                            own_speed_part(check, Some(&from_study)).unwrap_or(from_study)
                        }
                        _ => from_study,
                    }
                }),
            }
        })
        .collect()
}

impl SaturationBudget {
    /// The discretisation parts added up, dt + speed + size [-]: to first order the change of
    /// the strength when all three are refined together (each was measured refining one
    /// alone). `None` unless all three were measured. The law part is a model's error, not
    /// a discretisation's, and stays apart.
    pub fn discretisation(&self) -> Option<f64> {
        let [dt, speed, size, _] = &self.parts;
        Some(dt.relative? + speed.relative? + size.relative?)
    }
}

/// The budget's columns of `strength.csv`: per part its value in percent (empty where
/// absent) and its source, then the discretisation parts added up
/// ([`SaturationBudget::discretisation`]).
pub const CSV_COLUMNS: [&str; 9] = [
    "dt_part_percent",
    "dt_source",
    "speed_part_percent",
    "speed_source",
    "size_part_percent",
    "size_source",
    "law_part_percent",
    "law_source",
    "discretisation_percent",
];

/// The cells of [`CSV_COLUMNS`] for one saturation.
pub fn csv_cells(budget: &SaturationBudget) -> Vec<String> {
    budget
        .parts
        .iter()
        .flat_map(|p| [optional_cell(p.relative.map(|r| 100.0 * r)), p.source.clone()])
        .chain([optional_cell(budget.discretisation().map(|r| 100.0 * r))])
        .collect()
}

/// One line: `13.10 kPa +- 0.21 (packings) -1.70 % (dt) +0.50 % (speed) ...`, the mean
/// strength `mean` [Pa] with the standard error over `packings` packings, then the parts
/// (`(dt not measured in this run)` where absent), then their discretisation sum where
/// measured (`; dt + speed + size +1.20 %`).
pub fn line(mean: f64, standard_error: f64, packings: usize, budget: &SaturationBudget) -> String {
    let mut s = format!("{:.2} kPa", mean / 1e3);
    if packings > 1 {
        s += &format!(" +- {:.2} (packings)", standard_error / 1e3);
    } else {
        s += " (one packing: no scatter)";
    }
    for (study, part) in Study::ALL.iter().zip(&budget.parts) {
        s += &match part.relative {
            Some(r) => format!(" {} ({})", pct(r), study.name()),
            None => format!(" ({} not measured in this run)", study.name()),
        };
    }
    if let Some(d) = budget.discretisation() {
        s += &format!("; dt + speed + size {}", pct(d));
    }
    s
}

/// The report's budget block: one line per saturation, then where each part comes from.
pub fn report_md(rows: &[SaturationRow], budget: &[SaturationBudget]) -> String {
    let mut md = String::from(
        "\nError budget of each strength: the mean +- its standard error over the packings, then the \
         relative change of the strength that the accuracy/cost studies of this run measured when one \
         setting is refined, (refined - default) / default: a positive part says the converged strength \
         is that much higher. The parts are measured on the studies' REVs, not on figure 7's (which \
         study and settings: below). The three discretisation parts are also given added up (to first \
         order, refining all three together); the law part, a model's error, stays apart.\n\n",
    );
    for (r, b) in rows.iter().zip(budget) {
        md.push_str(&format!(
            "- nu = {:.2} %: {}\n",
            100.0 * r.saturation,
            line(r.mean, r.standard_error(), r.strengths.len(), b)
        ));
    }
    md.push_str("\nWhere the parts come from:\n\n");
    for (k, study) in Study::ALL.iter().enumerate() {
        let first = budget.first().map(|b| &b.parts[k].source);
        if budget.iter().all(|b| Some(&b.parts[k].source) == first) {
            md.push_str(&format!(
                "- {} (every saturation): {}\n",
                study.name(),
                first.map_or("-", |s| s.as_str())
            ));
        } else {
            for b in budget {
                md.push_str(&format!(
                    "- {} at nu = {:.2} %: {}\n",
                    study.name(),
                    100.0 * b.saturation,
                    b.parts[k].source
                ));
            }
        }
    }
    md
}
