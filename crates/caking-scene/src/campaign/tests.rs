//! Tests of campaign expansion: order, ranges, hashes, and errors that name the campaign key.

use super::*;

fn campaign(text: &str) -> Result<Campaign, CampaignError> {
    Campaign::from_text(Path::new("c.toml"), text)
}

fn floats(runs: &[Run], k: usize) -> Vec<f64> {
    runs.iter().map(|r| r.point[k].1.as_float().unwrap()).collect()
}

const TWO_SWEEPS: &str = "[campaign]\nbase = \"seed\"\n\n[set]\n\"particles.packing.count\" = 60\n\n\
    [[sweep]]\nkey = \"particles.packing.seed\"\nvalues = [3, 4]\n\n\
    [[sweep]]\nkey = \"phase[distribute_liquid].saturation\"\nvalues = [1, 2, 4]\ntimes = 0.0064\n";

#[test]
fn crossed_sweeps_vary_the_last_fastest_and_set_every_key() {
    let runs = campaign(TWO_SWEEPS).unwrap().expand().unwrap();
    assert_eq!(runs.len(), 6);
    let seeds: Vec<i64> = runs.iter().map(|r| r.point[0].1.as_integer().unwrap()).collect();
    assert_eq!(seeds, [3, 3, 3, 4, 4, 4]);
    // The multiples times the reference are the products f64 computes (what validation's
    // figure 7 uses: multiple * 0.0064).
    let nu = floats(&runs, 1);
    assert_eq!(
        nu,
        [
            0.0064,
            2.0 * 0.0064,
            4.0 * 0.0064,
            0.0064,
            2.0 * 0.0064,
            4.0 * 0.0064
        ]
    );
    for r in &runs {
        let mut f = r.scene.clone();
        assert_eq!(f.particles.packing.as_ref().unwrap().count, 60);
        assert_eq!(
            f.particles.packing.as_ref().unwrap().seed as i64,
            r.point[0].1.as_integer().unwrap()
        );
        assert_eq!(
            f.distribute_liquid_mut().unwrap().saturation,
            r.point[1].1.as_float()
        );
        assert_eq!(r.hash, sha256_hex(&r.text));
        assert_eq!(r.text, f.to_toml().unwrap());
    }
    assert_eq!(
        runs[4].describe(),
        "particles.packing.seed = 4, phase[distribute_liquid].saturation = 0.0128"
    );
}

#[test]
fn hashes_name_the_scene_not_the_campaign() {
    let a = campaign(TWO_SWEEPS).unwrap().expand().unwrap();
    // The same scenes reached by a zipped campaign that lists them in another order.
    let zipped = "[campaign]\nbase = \"seed\"\ncombine = \"zip\"\n[set]\nparticles.packing.count = 60\n\
        [[sweep]]\nkey = \"phase[4].velocity\"\nvalues = [0.1, 0.1]\n\
        [[sweep]]\nkey = \"phase[distribute_liquid].saturation\"\nvalues = [0.0256, 0.0064]\n\
        [[sweep]]\nkey = \"particles.packing.seed\"\nvalues = [4, 3]\n";
    let b = campaign(zipped).unwrap().expand().unwrap();
    assert_eq!(b.len(), 2);
    assert_eq!(b[0].hash, a[5].hash);
    assert_eq!(b[1].hash, a[0].hash);
    let distinct: std::collections::BTreeSet<&str> = a.iter().map(|r| r.id()).collect();
    assert_eq!(distinct.len(), a.len());
}

#[test]
fn ranges_step_and_count() {
    let c = campaign(
        "[campaign]\nbase = \"seed\"\n[[sweep]]\nkey = \"particles.packing.seed\"\nfrom = 1\nto = 7\nstep = 3\n\
         [[sweep]]\nkey = \"phase[tensile].velocity\"\nfrom = 0.1\nto = 0.3\nstep = 0.1\n\
         [[sweep]]\nkey = \"capillary.contact_angle_deg\"\nfrom = 0\nto = 30\ncount = 4\n",
    )
    .unwrap();
    let v: Vec<Vec<Value>> = c.sweeps.iter().map(|s| s.values.clone()).collect();
    assert_eq!(v[0], [1, 4, 7].map(Value::Integer));
    // from + k step, the last within rounding of `to` included.
    assert_eq!(v[1], [0.1, 0.1 + 0.1, 0.1 + 2.0 * 0.1].map(Value::Float));
    assert_eq!(v[2], [0.0, 10.0, 20.0, 30.0].map(Value::Float));
}

fn error(text: &str) -> String {
    match campaign(text).and_then(|c| {
        let runs = c.expand()?;
        runs.iter().try_for_each(|r| c.check_run(r).map(|_| ()))
    }) {
        Ok(()) => panic!("accepted: {text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_campaigns_are_refused_naming_the_key_as_typed() {
    let head = "[campaign]\nbase = \"seed\"\n[set]\nparticles.packing.count = 60\n";
    let cases = [
        (format!("{head}[[sweep]]\nkey = \"particles.packing.sead\"\nvalues = [1]\n"), "unknown field `sead`"),
        (format!("{head}[[sweep]]\nkey = \"phase[9].velocity\"\nvalues = [1]\n"), "`phase[9].velocity`: the scene has 4"),
        (format!("{head}[[sweep]]\nkey = \"phase[tensile].velocity\"\nvalues = [0.1, -1.0]\n"), "run 2 (phase[tensile].velocity = -1)"),
        (format!("{head}[[sweep]]\nkey = \"capillary.law\"\nvalues = [\"toroidal\", \"tororoidal\"]\n"), "capillary.law = tororoidal"),
        (format!("{head}[[sweep]]\nkey = \"phase[x y].a\"\nvalues = [1]\n"), "c.toml:6: sweep[1].key"),
        (format!("{head}[[sweep]]\nkey = \"a\"\nvalues = []\n"), "sweep[1].values: is empty"),
        (format!("{head}[[sweep]]\nkey = \"a\"\nfrom = 1\nto = 0\nstep = 1\n"), "sweep[1].to: 0 is below"),
        (format!("{head}[[sweep]]\nkey = \"a\"\nvalues = [\"x\"]\ntimes = 2.0\n"), "sweep[1].values: \"x\" is not a finite number"),
        (format!("{head}[[sweep]]\nkey = \"phase[tensile].velocity\"\nvalues = [0.1, 0.1]\n"), "the same scene as run 1"),
        (
            "[campaign]\nbase = \"seed\"\ncombine = \"zip\"\n[[sweep]]\nkey = \"a\"\nvalues = [1, 2]\n[[sweep]]\nkey = \"b\"\nvalues = [1]\n".into(),
            "sweep[2]: has 1 values",
        ),
        ("[campaign]\nbase = \"seed\"\nmean_over = [\"x\"]\n".into(), "campaign.mean_over: `x` is not a swept key"),
        ("[campaign]\nbase = \"nowhere.toml\"\n".into(), "c.toml:2: campaign.base: \"nowhere.toml\": cannot read"),
        ("[campaign]\nbase = \"seed\"\nfields = [\"strength\"]\n".into(), "campaign.fields: `strength` is not a field"),
        ("[campaign]\nbsae = \"seed\"\n".into(), "unknown field `bsae`"),
    ];
    for (text, says) in cases {
        let e = error(&text);
        assert!(e.contains(says), "{text}\n-> {e}\n(wanted `{says}`)");
    }
}

#[test]
fn the_cost_estimate_counts_the_pull_and_the_rest() {
    let c = campaign("[campaign]\nbase = \"seed\"\n[set]\nparticles.packing.count = 60\n").unwrap();
    let runs = c.expand().unwrap();
    assert_eq!(runs.len(), 1);
    let scene = c.check_run(&runs[0]).unwrap();
    // 60 particles x (2 500 rest steps + 1.0 R / (0.1 m/s x 2.5e-9 s) pull steps).
    let pull = 2.285e-6 / (0.1 * 2.5e-9);
    let want = 60.0 * (2500.0 + pull);
    assert!(
        (particle_steps(&scene) / want - 1.0).abs() < 1e-12,
        "{}",
        particle_steps(&scene)
    );
}

/// The list of summary fields is the summary's own (every serialised key, no other).
#[test]
fn the_summary_fields_are_the_summary_s_keys() {
    let s = crate::experiment::TensileSummary {
        strength_pa: 1.0,
        peak_displacement_ratio: 0.0,
        coordination_at_peak: 0.0,
        mean_bridge_force_at_peak_n: 0.0,
        bridges_at_peak: 0,
        start_stress_pa: 0.0,
        end_stress_pa: 0.0,
        end_displacement_ratio: 0.0,
        failure_fraction: 0.5,
        failure_displacement_ratio: Some(0.1),
        velocity_m_per_s: 0.1,
        area_m2: 1.0,
        mean_radius_m: 1.0,
        particles: 1,
        steps: 1,
        wall_time_s: 0.0,
    };
    let v = Value::try_from(&s).unwrap();
    let mut keys: Vec<&str> = v.as_table().unwrap().keys().map(String::as_str).collect();
    let mut want = SUMMARY_FIELDS.to_vec();
    keys.sort_unstable();
    want.sort_unstable();
    assert_eq!(keys, want);
}

/// Against values worked by hand: 1, 2, 3, 6 have mean 3, sample variance 14 / 3.
#[test]
fn mean_and_scatter_are_the_sample_statistics() {
    let (m, s) = mean_std(&[1.0, 2.0, 3.0, 6.0]);
    assert_eq!(m, 3.0);
    assert!((s.unwrap() - (14.0f64 / 3.0).sqrt()).abs() < 1e-15);
    assert_eq!(mean_std(&[2.5]), (2.5, None));
}
