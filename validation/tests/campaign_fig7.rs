//! `campaigns/fig7.toml` is figure 7 as `cargo xtask validate` runs it: its runs are, in
//! order, the scenes of `Fig7Config::seed_rev()`'s figure-7 jobs (the settings, value for
//! value), and a campaign run (its scene through the experiment runner, as `caking run`
//! runs it) gives the bits of validate's run on the same settings (checked on small REVs:
//! the 10 000-sphere runs belong to `cargo xtask validate`, which reads its figure 7 from
//! the file through `Fig7Config::from_campaign`).

use std::path::Path;

use caking_scene::campaign::{Campaign, Run};
use caking_scene::experiment::{Experiment, Quiet};
use caking_validation::fig7::{
    porosity, radius, run_rev_on, seed_packing, Fig7Config, FIG7_CAMPAIGN, FIG7_CAMPAIGN_NAME, MULTIPLES,
    NU_REF,
};
use caking_validation::studies::{rev_scene, Job, RevSpec};

const FIG7: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../campaigns/fig7.toml");

fn load(text: &str) -> (Campaign, Vec<Run>) {
    let c = Campaign::from_text(Path::new(FIG7), text).unwrap();
    let runs = c.expand().unwrap();
    (c, runs)
}

fn specs(cfg: &Fig7Config) -> Vec<RevSpec> {
    cfg.jobs()
        .into_iter()
        .take(cfg.seeds.len() * MULTIPLES.len())
        .map(|j| match j {
            Job::Rev(s) => s,
            Job::Energy(_) => panic!("figure 7's jobs are tensile runs"),
        })
        .collect()
}

#[test]
fn the_fig7_campaign_holds_the_settings_of_validate_s_figure_7() {
    let (_, runs) = load(&std::fs::read_to_string(FIG7).unwrap());
    let cfg = Fig7Config::seed_rev();
    let specs = specs(&cfg);
    assert_eq!(runs.len(), specs.len());
    let any = seed_packing(40, 1).unwrap();
    for (run, spec) in runs.iter().zip(&specs) {
        // The particles: validate's packing request, made when the scene loads.
        let p = run.scene.particles.packing.as_ref().expect("a generated packing");
        assert_eq!(
            (p.count, p.seed, p.porosity, p.radius),
            (spec.particles, spec.seed, porosity(), Some(radius()))
        );
        assert!(p.radius_min.is_none() && p.radius_max.is_none() && p.median.is_none() && p.sigma.is_none());
        assert_eq!(run.scene.domain.periodic, Some([true, true, false]));
        assert!(run.scene.domain.min.is_none() && run.scene.domain.max.is_none());
        // Everything else: validate's scene for this spec, value for value.
        let mut want = rev_scene(&any, spec);
        want.particles = run.scene.particles.clone();
        want.domain = run.scene.domain.clone();
        assert_eq!(run.scene, want, "run {}", run.number);
    }
    // `cargo xtask validate` reads its figure 7 from the built-in copy of the file.
    assert_eq!(FIG7_CAMPAIGN, std::fs::read_to_string(FIG7).unwrap());
    let from_file = Fig7Config::from_fig7_campaign().unwrap();
    assert_eq!(from_file, cfg);
    // The saturations are validate's products, multiple x 0.64 %, to the bit.
    let nu: Vec<f64> = runs[..6]
        .iter()
        .map(|r| r.point[1].1.as_float().unwrap())
        .collect();
    assert_eq!(nu, MULTIPLES.map(|m| m * NU_REF));
}

/// The campaign with 60 particles pulled at 0.1 m/s (one sample per 0.002 R: 18 steps) to
/// 0.15 R, against validate's run of the same settings on validate's packing (explicit
/// spheres): the same curve, bit for bit. The file, read as validate reads it, gives those
/// settings, the rests compared on its own REV (a REV that small is no dearer than the
/// default one).
#[test]
fn a_fig7_campaign_run_gives_the_bits_of_validate_s_run() {
    let text = std::fs::read_to_string(FIG7).unwrap();
    let mut small = text.clone();
    for (from, to) in [
        (
            "\"particles.packing.count\" = 10000",
            "\"particles.packing.count\" = 60",
        ),
        (
            "\"phase[tensile].velocity\" = 0.025",
            "\"phase[tensile].velocity\" = 0.1",
        ),
        (
            "\"phase[tensile].sample_every\" = 73",
            "\"phase[tensile].sample_every\" = 18",
        ),
        (
            "\"phase[tensile].displacement_radii\" = 1.0",
            "\"phase[tensile].displacement_radii\" = 0.15",
        ),
    ] {
        assert!(small.contains(from), "{from}");
        small = small.replace(from, to);
    }
    let (c, runs) = load(&small);
    let cfg = Fig7Config {
        particles: 60,
        velocity: 0.1,
        check_velocity: 0.05,
        max_displacement_ratio: 0.15,
        free_rest_seeds: 3,
        rest_rev: None,
        ..Fig7Config::seed_rev()
    };
    assert_eq!(
        Fig7Config::from_campaign(Path::new(FIG7_CAMPAIGN_NAME), &small).unwrap(),
        cfg
    );
    let specs = specs(&cfg);
    for k in [0, 11] {
        let (run, spec) = (&runs[k], &specs[k]);
        let scene = c.check_run(run).unwrap();
        let mut experiment = Experiment::new(&scene, None).unwrap();
        let ours = experiment
            .run(&mut Quiet)
            .unwrap()
            .tensile
            .expect("a tensile phase")
            .curve;
        let theirs = run_rev_on(
            &seed_packing(spec.particles, spec.seed).unwrap(),
            spec,
            &mut |_| {},
        )
        .unwrap()
        .curve;
        assert!(ours.samples.len() > 10);
        assert_eq!(
            ours.strength.to_bits(),
            theirs.strength.to_bits(),
            "run {}",
            run.number
        );
        assert_eq!(ours, theirs, "run {}", run.number);
    }
}

/// A campaign file that is not figure 7's is refused by name, not run as figure 7.
#[test]
fn a_changed_fig7_campaign_is_refused_by_validate() {
    for (from, to, says) in [
        (
            "values = [1, 2, 4, 8, 12, 20]",
            "values = [1, 2, 4, 8, 12, 21]",
            "run 6",
        ),
        (
            "\"capillary.law\" = \"toroidal\"",
            "\"capillary.law\" = \"washino\"",
            "run 1",
        ),
        (
            "values = [1, 2, 4, 8, 12, 20]",
            "values = [1, 2, 4, 8, 12]",
            "not packings x the 6 saturations",
        ),
    ] {
        let text = FIG7_CAMPAIGN.replace(from, to);
        assert_ne!(text, FIG7_CAMPAIGN);
        let e = Fig7Config::from_campaign(Path::new(FIG7_CAMPAIGN_NAME), &text)
            .unwrap_err()
            .to_string();
        assert!(e.contains(says) && e.contains(FIG7_CAMPAIGN_NAME), "{to}: {e}");
    }
}
