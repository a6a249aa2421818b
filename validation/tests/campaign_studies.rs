//! `campaigns/study-{speed,dt,law,size}.toml` are the accuracy/cost studies' tensile runs as
//! `cargo xtask validate` runs them: the files on disk are the built-in copies validate
//! reads, their settings give `StudyConfig::quick()`, each run is, in order, the scene of
//! the quick studies' job (value for value, compared here run by run), and files whose runs
//! are not the study's scenes are refused naming the file and the run.

use std::path::Path;

use caking_scene::campaign::Campaign;
use caking_validation::studies::{porosity, radius, rev_scene, seed_packing};
use caking_validation::studies_report::StudyConfig;
use caking_validation::study_campaigns::{tensile_specs as tensile, STUDY_CAMPAIGNS};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

#[test]
fn the_study_campaigns_hold_the_settings_of_validate_s_studies() {
    let quick = StudyConfig::quick();
    let studies = [
        tensile(quick.speed_jobs()),
        tensile(quick.dt_jobs()),
        tensile(quick.law_jobs()),
        tensile(quick.size_jobs()),
    ];
    let any = seed_packing(40, 1).unwrap();
    for ((name, built_in), specs) in STUDY_CAMPAIGNS.iter().zip(&studies) {
        let on_disk = std::fs::read_to_string(Path::new(ROOT).join(name)).unwrap();
        assert_eq!(*built_in, on_disk, "{name}: validate's built-in copy is the file");
        let runs = Campaign::from_text(Path::new(name), &on_disk)
            .unwrap()
            .expand()
            .unwrap();
        assert_eq!(runs.len(), specs.len(), "{name}");
        for (run, spec) in runs.iter().zip(specs) {
            let p = run.scene.particles.packing.as_ref().expect("a generated packing");
            assert_eq!(
                (p.count, p.seed, p.porosity, p.radius),
                (spec.particles, spec.seed, porosity(), Some(radius())),
                "{name}: run {}",
                run.number
            );
            assert!(
                p.radius_min.is_none() && p.radius_max.is_none() && p.median.is_none() && p.sigma.is_none()
            );
            assert_eq!(run.scene.domain.periodic, Some([true, true, false]));
            let mut want = rev_scene(&any, spec);
            want.particles = run.scene.particles.clone();
            want.domain = run.scene.domain.clone();
            assert_eq!(run.scene, want, "{name}: run {}", run.number);
        }
    }
    assert_eq!(StudyConfig::from_study_campaigns().unwrap(), quick);
}

/// A study file whose runs are not the study's scenes is refused by file and run.
#[test]
fn a_changed_study_campaign_is_refused_by_validate() {
    let cases: [(usize, &str, &str, &str); 6] = [
        // A sample spacing that is not 0.002 R at the third speed.
        (
            0,
            "values = [5000, 1828, 609,",
            "values = [5000, 1828, 600,",
            "run 3",
        ),
        // A law that is not one of the studies'.
        (
            0,
            "\"capillary.law\" = \"toroidal\"",
            "\"capillary.law\" = \"washino\"",
            "run 1",
        ),
        // The time-step study at another saturation than the speed study's.
        (
            1,
            "\"phase[distribute_liquid].saturation\" = 0.0256",
            "\"phase[distribute_liquid].saturation\" = 0.03",
            "run 1",
        ),
        // The laws in another order than the study's.
        (
            2,
            "values = [\"toroidal\", \"young-laplace\", \"tabulated\", \"willett-numeric\"]",
            "values = [\"toroidal\", \"tabulated\", \"young-laplace\", \"willett-numeric\"]",
            // The first three runs (toroidal) are the study's; the fourth is not.
            "run 4",
        ),
        // A packing that is not figure 7's third.
        (
            3,
            "values = [20261214, 20261215, 20261216]",
            "values = [20261214, 20261215, 20261299]",
            "run 3",
        ),
        // One speed fewer than sample spacings.
        (0, "values = [1e-4, 1e-3,", "values = [1e-3,", "sweep"),
    ];
    for (k, from, to, says) in cases {
        let mut files = STUDY_CAMPAIGNS;
        let text = files[k].1.replace(from, to);
        assert_ne!(text, files[k].1, "{from}");
        files[k].1 = &text;
        let e = StudyConfig::from_campaigns(files).unwrap_err().to_string();
        assert!(e.contains(says) && e.contains(files[k].0), "{to}: {e}");
    }
}
