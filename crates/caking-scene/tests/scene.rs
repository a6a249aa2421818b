//! Scene files: parsing errors with lines, particle sources, lowering to stages.

use std::path::PathBuf;

use caking_scene::{load, SceneError};

fn write(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caking-scene-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p
}

const BASE: &str = r#"[simulation]
dt = 2e-9
steps = 10

[domain]
min = [-1e-5, -1e-5, -1e-5]
max = [1e-5, 1e-5, 1e-5]

[particles]
density = 1500.0
spheres = [ { position = [-2.3e-6, 0.0, 0.0], radius = 2.285e-6 }, { position = [2.3e-6, 0.0, 0.0], radius = 2.285e-6 } ]

[contact]
model = "linear"
stiffness = 100.0
"#;

fn line_of(err: &SceneError) -> Option<usize> {
    match err {
        SceneError::Parse { line, .. } => Some(*line),
        SceneError::Invalid { line, .. } => *line,
        _ => None,
    }
}

#[test]
fn unknown_key_in_an_optional_table_names_its_line() {
    let text = format!("{BASE}\n[capillary]\nlaw = \"toroidal\"\nvolume = 1e-20\nsurface_tensoin = 0.072\n");
    let err = load(&write("typo.toml", &text)).expect_err("typo");
    // Line 20 of the file: BASE has 15 lines, then a blank, [capillary], law, volume.
    assert_eq!(line_of(&err), Some(20), "{err}");
    assert!(err.to_string().contains("surface_tensoin"), "{err}");
}

#[test]
fn unknown_law_lists_the_known_ones_at_its_line() {
    let text = format!("{BASE}\n[capillary]\nlaw = \"torodial\"\nvolume = 1e-20\n");
    let err = load(&write("law.toml", &text)).expect_err("unknown law");
    assert_eq!(line_of(&err), Some(18), "{err}");
    assert!(err.to_string().contains("willett-numeric"), "{err}");
}

#[test]
fn on_contact_formation_refuses_a_cutoff() {
    let text = format!("{BASE}\n[capillary]\nlaw = \"rabinovich\"\nformation = \"on-contact\"\ncutoff_ratio = 0.3\nvolume = 1e-20\n");
    let err = load(&write("cutoff.toml", &text)).expect_err("cutoff with on-contact");
    assert!(err.to_string().contains("capillary.cutoff_ratio"), "{err}");
}

#[test]
fn dry_scene_builds_without_capillary_and_wet_with_it() {
    let dry = load(&write("dry.toml", BASE))
        .expect("valid")
        .build(None)
        .expect("builds");
    assert!(dry.schedule().iter().all(|s| !s.contains("capillary")));
    let wet_text = format!("{BASE}\n[capillary]\nlaw = \"willett-numeric\"\nvolume = 1e-20\n");
    let wet = load(&write("wet.toml", &wet_text))
        .expect("valid")
        .build(None)
        .expect("builds");
    assert!(
        wet.schedule()
            .contains(&"capillary<willett-numeric, condensation>".to_string()),
        "{:?}",
        wet.schedule()
    );
    // Gap 0.03 um = 0.013 R <= 0.3 R: one bridge.
    assert_eq!(wet.bridges().len(), 1);
}

#[test]
fn particles_from_a_packing_csv_take_the_box_from_its_metadata() {
    let csv = "# box_min = 0 0 0\n# box_max = 2e-5 2e-5 2e-5\n# periodic = true true false\nx,y,z,radius\n\
               5e-6,5e-6,5e-6,2e-6\n1e-5,5e-6,5e-6,2e-6\n";
    let csv_path = write("pack.csv", csv);
    let text = BASE
        .replace("min = [-1e-5, -1e-5, -1e-5]\nmax = [1e-5, 1e-5, 1e-5]\n", "")
        .replace(
            "spheres = [ { position = [-2.3e-6, 0.0, 0.0], radius = 2.285e-6 }, { position = [2.3e-6, 0.0, 0.0], radius = 2.285e-6 } ]",
            "file = \"pack.csv\"",
        );
    let scene = load(&csv_path.with_file_name("from-csv.toml").tap_write(&text)).expect("valid");
    assert_eq!(scene.spheres.len(), 2);
    assert_eq!(scene.domain.periodic(), [true, true, false]);
    assert_eq!(scene.domain.max.x, 2e-5);
    assert_eq!(scene.spheres[1].radius, 2e-6);
}

#[test]
fn lattice_has_the_requested_porosity() {
    let text = BASE
        .replace("min = [-1e-5, -1e-5, -1e-5]\nmax = [1e-5, 1e-5, 1e-5]\n", "")
        .replace(
            "spheres = [ { position = [-2.3e-6, 0.0, 0.0], radius = 2.285e-6 }, { position = [2.3e-6, 0.0, 0.0], radius = 2.285e-6 } ]",
            "\n[particles.lattice]\ncount = [4, 5, 6]\nradius = 2.285e-6\nporosity = 0.5\nseed = 7",
        );
    let scene = load(&write("lattice.toml", &text)).expect("valid");
    assert_eq!(scene.spheres.len(), 120);
    let solid: f64 = scene
        .spheres
        .iter()
        .map(|s| 4.0 / 3.0 * std::f64::consts::PI * s.radius.powi(3))
        .sum();
    let porosity = 1.0 - solid / scene.domain.volume();
    // Exact by construction up to rounding.
    assert!((porosity - 0.5).abs() < 1e-12, "porosity {porosity}");
    assert_eq!(scene.domain.periodic(), [true; 3]);
    // No two spheres overlap (the jitter stays within the lattice gap).
    let sim = scene.build(None).expect("builds");
    assert_eq!(sim.observe().contacts, 0);
}

#[test]
fn exactly_one_particle_source() {
    let text = BASE.replace("density = 1500.0\n", "density = 1500.0\nfile = \"x.csv\"\n");
    let err = load(&write("two.toml", &text)).expect_err("two sources");
    assert!(err.to_string().contains("exactly one of"), "{err}");
}

trait TapWrite {
    fn tap_write(self, text: &str) -> PathBuf;
}

impl TapWrite for PathBuf {
    fn tap_write(self, text: &str) -> PathBuf {
        std::fs::write(&self, text).expect("write");
        self
    }
}

#[test]
fn van_der_waals_table_adds_the_attraction_to_the_contact_stage() {
    let text = format!("{BASE}\n[van_der_waals]\nhamaker = 1e-19\n");
    let sim = load(&write("vdw.toml", &text))
        .expect("valid")
        .build(None)
        .expect("builds");
    assert!(
        sim.schedule()
            .iter()
            .any(|s| s == "contact<linear, off> + van-der-waals"),
        "{:?}",
        sim.schedule()
    );
    // The default 10 nm cut-off is the search range.
    assert_eq!(sim.neighbour_range().0, 10e-9);
}

/// A packing whose spheres are shifted by one period (or several, either way) along its
/// periodic axes is the same packing: the same candidate pairs and the same bridges.
#[test]
fn a_packing_shifted_by_whole_periods_gives_the_same_pairs_and_bridges() {
    let side = 1.4e-5;
    let csv = |shift: [f64; 3]| {
        let mut s = format!(
            "# box_min = 0e0 0e0 0e0\n# box_max = {side:e} {side:e} {side:e}\n# periodic = true true true\nx,y,z,radius\n"
        );
        for k in 0..27 {
            let c = |n: usize| (n as f64 + 0.5) * side / 3.0;
            let (i, j, l) = (k % 3, (k / 3) % 3, k / 9);
            s.push_str(&format!(
                "{:e},{:e},{:e},2.285e-6\n",
                c(i) + shift[0] * side,
                c(j) + shift[1] * side,
                c(l) + shift[2] * side
            ));
        }
        s
    };
    let scene = |name: &str, shift: [f64; 3]| {
        write(&format!("{name}.csv"), &csv(shift));
        let text = format!(
            "[simulation]\ndt = 1e-9\nsteps = 1\n\n[domain]\nperiodic = [true, true, true]\n\n[particles]\n\
             density = 1500.0\nfile = \"{name}.csv\"\n\n[contact]\nmodel = \"linear\"\nstiffness = 100.0\n\n\
             [capillary]\nlaw = \"toroidal\"\nvolume = 1e-19\n"
        );
        let sim = load(&write(&format!("{name}.toml"), &text))
            .unwrap()
            .build(None)
            .unwrap();
        (sim.candidate_pairs(), sim.observe().bridges)
    };
    let unshifted = scene("unshifted", [0.0; 3]);
    assert!(unshifted.1 > 0, "{unshifted:?}");
    for (name, shift) in [
        ("plus-x", [1.0, 0.0, 0.0]),
        ("minus-yz", [0.0, -1.0, -2.0]),
        ("plus-xyz", [3.0, 1.0, 2.0]),
    ] {
        assert_eq!(scene(name, shift), unshifted, "{name}");
    }
}

/// Two overlapping spheres (gap -1e-8 m) with `at_contact` = `rule`: the bridge's force
/// magnitude after one step [N].
fn force_at_contact(rule: &str) -> f64 {
    let overlapping = BASE
        .replace("-2.3e-6, 0.0", "-2.28e-6, 0.0")
        .replace("[2.3e-6", "[2.28e-6");
    let text = format!(
        "{overlapping}\n[capillary]\nlaw = \"willett-numeric\"\nvolume = 1e-19\ncontact_angle_deg = 20.0\nsurface_tension = 0.07\nat_contact = \"{rule}\"\n"
    );
    let mut sim = load(&write(&format!("at-contact-{rule}.toml"), &text))
        .expect("valid")
        .build(None)
        .expect("builds");
    sim.run(1).expect("one step");
    let evals = sim.bridge_evaluations();
    assert_eq!(evals.len(), 1, "one bridge");
    assert!(evals[0].gap <= 0.0, "the spheres overlap: gap {}", evals[0].gap);
    evals[0].magnitude
}

/// LIGGGHTS washino's rule at contact is Rabinovich eq. A11 at zero overlap, 2 pi R_eff gamma
/// cos(theta), R_eff = R/2 for equal spheres (closed form); YADE's is no force; the default
/// is the law's own value (Willett's, near 2 pi R gamma cos(theta), about twice A11).
#[test]
fn at_contact_picks_the_force_while_the_spheres_overlap() {
    let a11 = std::f64::consts::PI * 2.285e-6 * 0.07 * 20f64.to_radians().cos();
    let got = force_at_contact("rabinovich-a11");
    assert!((got - a11).abs() <= 1e-14 * a11, "{got} vs {a11}");
    assert_eq!(force_at_contact("none"), 0.0);
    let law = force_at_contact("law");
    assert!(
        law > 0.0 && (law - a11).abs() > 1e-3 * a11,
        "law {law}, A11 {a11}"
    );
}

#[test]
fn an_unknown_contact_rule_names_the_key_its_line_and_the_known_rules() {
    let text = format!("{BASE}\n[capillary]\nlaw = \"washino\"\nvolume = 1e-20\nat_contact = \"yade\"\n");
    let err = load(&write("rule.toml", &text)).expect_err("unknown rule");
    assert_eq!(line_of(&err), Some(20), "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains("capillary.at_contact") && msg.contains("\"yade\""),
        "{msg}"
    );
    assert!(
        msg.contains("\"rabinovich-a11\"") && msg.contains("\"none\""),
        "{msg}"
    );
}

#[test]
fn a_contact_rule_is_refused_at_constant_suction() {
    let text = format!("{BASE}\n[capillary]\nlaw = \"toroidal\"\nhumidity = 0.8\nat_contact = \"none\"\n");
    let err = load(&write("rule-suction.toml", &text)).expect_err("rule with humidity");
    assert!(err.to_string().contains("capillary.at_contact"), "{err}");
}
