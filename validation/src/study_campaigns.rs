//! The accuracy/cost studies of `cargo xtask validate` as campaign files: the tensile runs
//! of the wall-speed, time-step, bridge-law and REV-size studies
//! (`campaigns/study-speed.toml`, `campaigns/study-dt.toml`, `campaigns/study-law.toml`,
//! `campaigns/study-size.toml`). Validate reads its quick studies' settings from them
//! ([`StudyConfig::from_study_campaigns`]) and refuses a file whose runs are not the study's
//! scenes, value for value, naming the run ([`check_runs`], which figure 7's file goes
//! through too). The time-step study's energy-balance runs are no campaign: they are plain
//! steps of a conservative REV whose capillary work an observer sums in memory, which no
//! run folder holds; their settings stay [`StudyConfig::quick`]'s.

use std::path::Path;

use anyhow::{Context, Result};
use caking_scene::campaign::{Campaign, Run};

use crate::fig7::DEFAULT_DT;
use crate::studies::{porosity, radius, rev_scene, seed_packing, Job, Law, RevSpec};
use crate::studies_report::StudyConfig;

/// The speed study's campaign file, as built into validate.
pub const SPEED_CAMPAIGN: &str = include_str!("../../campaigns/study-speed.toml");
/// The time-step study's (its tensile runs).
pub const DT_CAMPAIGN: &str = include_str!("../../campaigns/study-dt.toml");
/// The bridge-law study's.
pub const LAW_CAMPAIGN: &str = include_str!("../../campaigns/study-law.toml");
/// The REV-size study's.
pub const SIZE_CAMPAIGN: &str = include_str!("../../campaigns/study-size.toml");

/// The speed study's file name, relative to the repository.
pub const SPEED_CAMPAIGN_NAME: &str = "campaigns/study-speed.toml";
/// The time-step study's.
pub const DT_CAMPAIGN_NAME: &str = "campaigns/study-dt.toml";
/// The bridge-law study's.
pub const LAW_CAMPAIGN_NAME: &str = "campaigns/study-law.toml";
/// The REV-size study's.
pub const SIZE_CAMPAIGN_NAME: &str = "campaigns/study-size.toml";

/// The files' names (relative to the repository) and built-in texts: speed, time step,
/// law, size.
pub const STUDY_CAMPAIGNS: [(&str, &str); 4] = [
    (SPEED_CAMPAIGN_NAME, SPEED_CAMPAIGN),
    (DT_CAMPAIGN_NAME, DT_CAMPAIGN),
    (LAW_CAMPAIGN_NAME, LAW_CAMPAIGN),
    (SIZE_CAMPAIGN_NAME, SIZE_CAMPAIGN),
];

/// Checks that `runs` are, in order, the scenes [`rev_scene`] builds for `specs`, on
/// generated packings of the seed's spheres (the spec's count and seed, the seed's
/// porosity and radius); an error names the file and the first run that differs.
pub fn check_runs(name: &Path, runs: &[Run], specs: &[RevSpec], what: &str) -> Result<()> {
    anyhow::ensure!(
        runs.len() == specs.len(),
        "{}: {} runs, not the {} runs of {what}",
        name.display(),
        runs.len(),
        specs.len()
    );
    let any = seed_packing(40, 1)?;
    for (run, spec) in runs.iter().zip(specs) {
        let p = run.scene.particles.packing.as_ref().with_context(|| {
            format!(
                "{}: run {}: {what}'s runs generate their packing",
                name.display(),
                run.number
            )
        })?;
        let seed_spheres = (
            p.count,
            p.seed,
            p.porosity,
            p.radius,
            p.radius_min,
            p.radius_max,
            p.median,
            p.sigma,
        ) == (
            spec.particles,
            spec.seed,
            porosity(),
            Some(radius()),
            None,
            None,
            None,
            None,
        );
        let mut want = rev_scene(&any, spec);
        want.particles = run.scene.particles.clone();
        want.domain.min = None;
        want.domain.max = None;
        anyhow::ensure!(
            seed_spheres && run.scene == want,
            "{}: run {} ({}) is not {what}'s scene for saturation {} on packing {} ({} spheres, {} m/s, dt {} s, \
             law {})",
            name.display(),
            run.number,
            run.describe(),
            spec.saturation,
            spec.seed,
            spec.particles,
            spec.velocity,
            spec.dt,
            spec.law.name()
        );
    }
    Ok(())
}

/// What the study settings read from one run: particles, packing seed, saturation,
/// speed, time step, law and end of the pull.
struct Read {
    particles: usize,
    seed: u64,
    saturation: f64,
    velocity: f64,
    dt: f64,
    law: Law,
    displacement: f64,
}

fn read(name: &Path, run: &Run) -> Result<Read> {
    let at = || format!("{}: run {} ({})", name.display(), run.number, run.describe());
    let mut s = run.scene.clone();
    let p = s
        .particles
        .packing
        .clone()
        .with_context(|| format!("{}: the study's runs generate their packing", at()))?;
    let law = s.capillary.as_ref().map(|c| c.law.clone()).unwrap_or_default();
    let law = Law::ALL
        .into_iter()
        .find(|l| l.name() == law)
        .with_context(|| format!("{}: capillary.law {law:?} is none of the studies' laws", at()))?;
    let saturation = s
        .distribute_liquid_mut()
        .and_then(|l| l.saturation)
        .with_context(|| format!("{}: the study's runs give a saturation", at()))?;
    let dt = s.simulation.dt;
    let t = s
        .tensile_mut()
        .with_context(|| format!("{}: the study's runs have a tensile phase", at()))?;
    Ok(Read {
        particles: p.count,
        seed: p.seed,
        saturation,
        velocity: t.velocity,
        dt,
        law,
        displacement: t.displacement_radii,
    })
}

fn load(name: &str, text: &str) -> Result<(Vec<Run>, Vec<Read>)> {
    let path = Path::new(name);
    let runs = Campaign::from_text(path, text)?.expand()?;
    anyhow::ensure!(!runs.is_empty(), "{name}: no runs");
    let read = runs.iter().map(|r| read(path, r)).collect::<Result<Vec<_>>>()?;
    Ok((runs, read))
}

/// The tensile runs of `jobs`, in order (the energy-balance runs left out).
pub fn tensile_specs(jobs: Vec<Job>) -> Vec<RevSpec> {
    jobs.into_iter()
        .filter_map(|j| match j {
            Job::Rev(s) => Some(s),
            Job::Energy(_) => None,
        })
        .collect()
}

impl StudyConfig {
    /// The studies of `cargo xtask validate`: the quick ones from their campaign files, or
    /// with `full` [`StudyConfig::full`], the size study reaching figure 7's REV of
    /// `particles` spheres ([`StudyConfig::reaching`]).
    pub fn for_validate(full: bool, particles: usize) -> Result<Self> {
        let studies = if full {
            Self::full()
        } else {
            Self::from_study_campaigns()?
        };
        Ok(studies.reaching(particles))
    }

    /// The size study reaching figure 7's REV of `particles` spheres, where the study
    /// stops below it: that size on 3 packings and twice it on 2 are added, so that
    /// figure 7's budget has a size part (twice its size against its size, in the study's
    /// protocol). Unchanged where the study already runs a size at or above `particles`.
    pub fn reaching(mut self, particles: usize) -> Self {
        if self.sizes.iter().all(|&(n, _)| n < particles) {
            self.sizes.extend([(particles, 3), (2 * particles, 2)]);
        }
        self
    }

    /// The quick studies' settings from the built-in [`STUDY_CAMPAIGNS`] (a test checks
    /// that they give [`StudyConfig::quick`]).
    pub fn from_study_campaigns() -> Result<Self> {
        Self::from_campaigns(STUDY_CAMPAIGNS)
    }

    /// The studies' settings from their campaign files (name, text; speed, time step, law,
    /// size): the speed study's REV, packing, saturation, speeds and end; the time-step
    /// factors; the law study's saturations (the runs of its first law); the sizes and
    /// packings per size. The energy-balance settings are [`StudyConfig::quick`]'s. Each
    /// file must then hold exactly its study's runs in the study's order (the law study
    /// law-major over [`Law::ALL`], the size study size-major over the seeds of figure 7),
    /// and the four must agree on the saturation and packing seed.
    pub fn from_campaigns(files: [(&str, &str); 4]) -> Result<Self> {
        let [speed, dt, law, size] = files;
        let (speed_runs, s) = load(speed.0, speed.1)?;
        let (dt_runs, d) = load(dt.0, dt.1)?;
        let (law_runs, l) = load(law.0, law.1)?;
        let (size_runs, z) = load(size.0, size.1)?;
        let mut sizes: Vec<(usize, usize)> = Vec::new();
        for r in &z {
            match sizes.last_mut() {
                Some((n, k)) if *n == r.particles => *k += 1,
                _ => sizes.push((r.particles, 1)),
            }
        }
        let cfg = StudyConfig {
            saturation: s[0].saturation,
            seed: s[0].seed,
            speed_particles: s[0].particles,
            speeds: s.iter().map(|r| r.velocity).collect(),
            speed_max_displacement_ratio: s[0].displacement,
            dt_factors: d.iter().map(|r| r.dt / DEFAULT_DT).collect(),
            particles: d[0].particles,
            law_saturations: l
                .iter()
                .take_while(|r| r.law == l[0].law)
                .map(|r| r.saturation)
                .collect(),
            sizes,
            ..StudyConfig::quick()
        };
        check_runs(
            Path::new(speed.0),
            &speed_runs,
            &tensile_specs(cfg.speed_jobs()),
            "the speed study",
        )?;
        check_runs(
            Path::new(dt.0),
            &dt_runs,
            &tensile_specs(cfg.dt_jobs()),
            "the time-step study",
        )?;
        check_runs(
            Path::new(law.0),
            &law_runs,
            &tensile_specs(cfg.law_jobs()),
            "the law study",
        )?;
        check_runs(
            Path::new(size.0),
            &size_runs,
            &tensile_specs(cfg.size_jobs()),
            "the size study",
        )?;
        Ok(cfg)
    }
}
