//! `[[phase]]` tables and `[particles.packing]`: parse errors with their lines, validated
//! values named in the errors, the lowered phase list.

use std::path::PathBuf;

use caking_scene::phases::{LiquidSource, Phase};
use caking_scene::{load, SceneError};

/// Writes `text` to a fresh file (tests run in parallel: every call gets its own name).
fn write(name: &str, text: &str) -> PathBuf {
    static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = format!("{k}-{name}");
    let dir = std::env::temp_dir().join(format!("caking-scene-phases-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p
}

fn line_of(err: &SceneError) -> Option<usize> {
    match err {
        SceneError::Parse { line, .. } => Some(*line),
        SceneError::Invalid { line, .. } => *line,
        _ => None,
    }
}

/// A small REV: 60 spheres from caking-packing, periodic in x and y, open in z, wet.
const REV: &str = r#"[simulation]
dt = 2.5e-9

[domain]
periodic = [true, true, false]

[particles]
density = 1500.0

[particles.packing]
count = 60
radius = 2.285e-6
porosity = 0.5
seed = 4

[contact]
model = "linear"
stiffness = 100.0

[capillary]
law = "toroidal"

[[phase]]
kind = "distribute_liquid"
saturation = 0.0256

[[phase]]
kind = "equilibrate"
max_time = 2e-5

[[phase]]
kind = "tensile"
velocity = 0.2
displacement_radii = 0.3
"#;

fn line_in(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("needle") + 1
}

#[test]
fn three_phases_lower_in_order_with_their_values() {
    let scene = load(&write("rev.toml", REV)).unwrap();
    assert_eq!(scene.spheres.len(), 60);
    assert_eq!(scene.domain.periodic(), [true, true, false]);
    let kinds: Vec<&str> = scene.phases.iter().map(Phase::kind).collect();
    assert_eq!(kinds, ["distribute_liquid", "equilibrate", "tensile"]);
    assert_eq!(
        scene.phases[0],
        Phase::DistributeLiquid {
            source: LiquidSource::Saturation(0.0256),
            cutoff_ratio: 0.3
        }
    );
    let Phase::Tensile {
        layer_thickness_radii,
        failure_fraction,
        options,
    } = &scene.phases[2]
    else {
        panic!("{:?}", scene.phases[2])
    };
    // Given values, and the defaults: layers 2 R, failure below half the peak.
    assert_eq!(
        (
            *layer_thickness_radii,
            *failure_fraction,
            options.velocity,
            options.max_displacement_ratio
        ),
        (Some(2.0), 0.5, 0.2, 0.3)
    );
    // The stage starts dry: the phase gives the liquid.
    let sim = scene.build(None).unwrap();
    assert_eq!(sim.bridges().len(), 0);
}

#[test]
fn misspelled_phase_key_fails_with_its_line() {
    let text = REV.replace("velocity = 0.2", "velocty = 0.2");
    let err = load(&write("typo.toml", &text)).expect_err("typo");
    assert_eq!(line_of(&err), Some(line_in(&text, "velocty")), "{err}");
    assert!(err.to_string().contains("velocty"), "{err}");
    let text = REV.replace("kind = \"equilibrate\"", "kind = \"equilibriate\"");
    let err = load(&write("kind.toml", &text)).expect_err("unknown kind");
    assert_eq!(line_of(&err), Some(line_in(&text, "equilibriate")), "{err}");
    assert!(err.to_string().contains("tensile"), "lists the kinds: {err}");
}

#[rstest::rstest]
#[case("velocity = 0.2", "velocity = -0.2", "phase[3].velocity", "-0.2")]
#[case("velocity = 0.2", "velocity = nan", "phase[3].velocity", "NaN")]
#[case(
    "displacement_radii = 0.3",
    "displacement_radii = 0.0",
    "phase[3].displacement_radii",
    "0"
)]
#[case("saturation = 0.0256", "saturation = 1.5", "phase[1].saturation", "1.5")]
#[case("saturation = 0.0256", "humidity = 80.0", "phase[1].humidity", "80")]
#[case(
    "saturation = 0.0256",
    "saturation = 0.01\nhumidity = 0.8",
    "phase[1].saturation",
    "exactly one"
)]
#[case("max_time = 2e-5", "max_time = -1.0", "phase[2].max_time", "-1")]
#[case(
    "velocity = 0.2",
    "velocity = 0.2\nfailure_fraction = 1.5",
    "phase[3].failure_fraction",
    "1.5"
)]
#[case(
    "velocity = 0.2",
    "velocity = 0.2\nlayer_thickness_radii = 50.0",
    "phase[3].layer_thickness_radii",
    "do not fit"
)]
#[case(
    "law = \"toroidal\"",
    "law = \"toroidal\"\nsaturation = 0.01",
    "capillary.saturation",
    "distribute_liquid"
)]
#[case(
    "periodic = [true, true, false]",
    "periodic = [true, true, true]",
    "phase[3].kind",
    "open along z"
)]
#[case("dt = 2.5e-9", "dt = 2.5e-9\nsteps = 100", "simulation.steps", "run")]
fn bad_phase_values_are_named_with_their_line(
    #[case] from: &str,
    #[case] to: &str,
    #[case] key: &str,
    #[case] needle: &str,
) {
    let text = REV.replacen(from, to, 1);
    let err = load(&write("bad.toml", &text)).expect_err("bad value");
    let msg = err.to_string();
    assert!(msg.contains(key) && msg.contains(needle), "{msg}");
    let SceneError::Invalid { line: Some(line), .. } = err else {
        panic!("no line: {msg}")
    };
    // The line holds the named key (or, for `kind`, the phase's kind line).
    let short = key.rsplit('.').next().unwrap();
    assert!(
        text.lines().nth(line - 1).unwrap().starts_with(short),
        "line {line} of\n{text}\n{msg}"
    );
}

#[test]
fn second_tensile_phase_and_dry_distribution_are_refused() {
    let text = format!("{REV}\n[[phase]]\nkind = \"tensile\"\nvelocity = 0.1\ndisplacement_radii = 0.1\n");
    let err = load(&write("two.toml", &text)).expect_err("two tensile phases");
    assert!(err.to_string().contains("second tensile"), "{err}");
    let text = REV.replace("[capillary]\nlaw = \"toroidal\"\n", "");
    let err = load(&write("dry.toml", &text)).expect_err("dry");
    assert!(err.to_string().contains("needs a [capillary] table"), "{err}");
}

#[test]
fn humidity_phase_carries_the_kelvin_liquid() {
    let text = REV.replace("saturation = 0.0256", "humidity = 0.8\ntemperature = 293.15");
    let scene = load(&write("rh.toml", &text)).unwrap();
    let Phase::DistributeLiquid {
        source: LiquidSource::Humidity { humidity, liquid },
        ..
    } = scene.phases[0]
    else {
        panic!("{:?}", scene.phases[0])
    };
    assert_eq!(
        (humidity, liquid.temperature, liquid.molar_volume),
        (0.8, 293.15, 1.8069e-5)
    );
    let text = REV.replace("saturation = 0.0256", "saturation = 0.01\ntemperature = 293.15");
    let err = load(&write("rh-bad.toml", &text)).expect_err("temperature without humidity");
    assert!(err.to_string().contains("phase[1].temperature"), "{err}");
}

#[test]
fn packing_table_makes_a_random_packing_at_its_porosity() {
    let scene = load(&write("pk.toml", REV)).unwrap();
    let l = scene.domain.lengths();
    let solid: f64 = scene
        .spheres
        .iter()
        .map(|s| 4.0 / 3.0 * std::f64::consts::PI * s.radius.powi(3))
        .sum();
    // caking-packing sizes the box for the porosity exactly; rounding only.
    assert!((1.0 - solid / (l.x * l.y * l.z) - 0.5).abs() < 1e-9);
    // The same seed gives the same packing, a different one another.
    let again = load(&write("pk2.toml", REV)).unwrap();
    assert_eq!(scene.spheres[7].position, again.spheres[7].position);
    let other = load(&write("pk3.toml", &REV.replace("seed = 4", "seed = 5"))).unwrap();
    assert_ne!(scene.spheres[7].position, other.spheres[7].position);
    let err = load(&write(
        "pk4.toml",
        &REV.replace("porosity = 0.5", "porosity = 0.1"),
    ))
    .expect_err("jams");
    assert!(err.to_string().contains("particles.packing.porosity"), "{err}");
}

#[test]
fn built_protocol_runs_the_phases_and_conserves_the_liquid() {
    let scene = load(&write("run.toml", REV)).unwrap();
    let mut sim = scene.build_protocol(None).unwrap();
    let Phase::DistributeLiquid {
        source: LiquidSource::Saturation(nu),
        cutoff_ratio,
    } = scene.phases[0]
    else {
        panic!("{:?}", scene.phases[0])
    };
    // The liquid is placed once, by the phase: the stage is built dry (no stand-in bridges
    // formed and removed) and holds no bridge and no liquid before it.
    let Some(caking_scene::WetChoice {
        rule: caking_scene::WetRule::Volume(params, _),
        ..
    }) = scene.wet
    else {
        panic!("{:?}", scene.wet)
    };
    assert_eq!(params.volume, caking_engine::VolumeRule::Dry);
    let before = sim.as_dynamics().observe();
    assert_eq!(
        (before.bridges, before.liquid_in_bridges, before.liquid_released),
        (0, 0.0, 0.0)
    );
    let report = sim.distribute_saturation(nu, cutoff_ratio).unwrap();
    let l = scene.domain.lengths();
    let solid: f64 = scene
        .spheres
        .iter()
        .map(|s| 4.0 / 3.0 * std::f64::consts::PI * s.radius.powi(3))
        .sum();
    let pores = l.x * l.y * l.z - solid;
    // Liquid = nu V_pores (physics.md section 7), in bridges or released at once by pairs
    // beyond their rupture gap; a sum of N_b equal terms, so ~N_b eps.
    let (held, released) = sim.liquid();
    assert!(
        ((held + released) / (nu * pores) - 1.0).abs() < 1e-12,
        "{report:?}"
    );
    let Phase::Tensile { options, .. } = &scene.phases[2] else {
        panic!("{:?}", scene.phases[2])
    };
    let layers = sim.fix_layers(2.0 * sim.mean_radius()).unwrap();
    let mut seen = 0;
    let curve = sim.tensile(&layers, options, &mut |_, _| seen += 1).unwrap();
    assert_eq!(seen, curve.samples.len());
    assert!(curve.samples.last().unwrap().displacement_ratio >= options.max_displacement_ratio);
    let (held2, released2) = sim.liquid();
    // Bridges keep their volume; ruptures move it to the released account.
    assert!(((held2 + released2) / (nu * pores) - 1.0).abs() < 1e-12);
}

#[test]
fn dry_scene_refuses_liquid_through_the_protocol_object() {
    let text = REV.replace("[capillary]\nlaw = \"toroidal\"\n", "").replace(
        "[[phase]]\nkind = \"distribute_liquid\"\nsaturation = 0.0256\n",
        "",
    );
    // A dry scene's equilibrate phase could never converge (its threshold is 0 J): refused.
    let err = load(&write("dry-rest.toml", &text)).unwrap_err();
    assert!(
        err.to_string().contains("phase[1].kind") && err.to_string().contains("never converge"),
        "{err}"
    );
    let text = text.replace("[[phase]]\nkind = \"equilibrate\"\nmax_time = 2e-5\n", "");
    let scene = load(&write("dry-run.toml", &text)).unwrap();
    let mut sim = scene.build_protocol(None).unwrap();
    let err = sim.distribute_saturation(0.01, 0.3).unwrap_err();
    assert!(err.to_string().contains("no capillary stage"), "{err}");
}

/// REV at constant suction: `[capillary] humidity`, no distribute_liquid phase.
fn suction_rev() -> String {
    REV.replace("law = \"toroidal\"\n", "law = \"toroidal\"\nhumidity = 0.999\n")
        .replace(
            "[[phase]]\nkind = \"distribute_liquid\"\nsaturation = 0.0256\n",
            "",
        )
}

#[test]
fn capillary_humidity_builds_a_constant_suction_stage() {
    let scene = load(&write("suction.toml", &suction_rev())).unwrap();
    let sim = scene.build(None).unwrap();
    let schedule = sim.schedule().join(" -> ");
    assert!(schedule.contains("capillary"), "{schedule}");
    // Condensation at the Kelvin suction of a_w = 0.999 (u* = 4.36): pairs near contact
    // hold a bridge from the start (physics.md section 5: a bridge exists at s = 0.1 R).
    assert!(!sim.bridges().is_empty());
    let liquid: f64 = sim.bridges().iter().map(|b| b.volume).sum();
    assert!(liquid > 0.0 && liquid.is_finite());
    let mut p = scene.build_protocol(None).unwrap();
    let err = p.distribute_saturation(0.01, 0.3).unwrap_err();
    assert!(err.to_string().contains("constant suction"), "{err}");
}

#[rstest::rstest]
#[case(
    "humidity = 0.999",
    "humidity = 0.999\nvolume = 1e-20",
    "capillary.volume",
    "humidity"
)]
#[case("humidity = 0.999", "humidity = 99.9", "capillary.humidity", "99.9")]
#[case(
    "law = \"toroidal\"",
    "law = \"rabinovich\"",
    "capillary.law",
    "no constant-suction form"
)]
#[case(
    "humidity = 0.999",
    "humidity = 0.999\ntemperature = -3.0",
    "capillary.temperature",
    "-3"
)]
fn bad_capillary_humidity_is_named(
    #[case] from: &str,
    #[case] to: &str,
    #[case] key: &str,
    #[case] needle: &str,
) {
    let text = suction_rev().replacen(from, to, 1);
    let err = load(&write("bad-suction.toml", &text)).expect_err("bad humidity");
    let msg = err.to_string();
    assert!(msg.contains(key) && msg.contains(needle), "{msg}");
    assert!(line_of(&err).is_some(), "{msg}");
}

#[test]
fn capillary_humidity_with_a_distribute_phase_is_refused() {
    let text = REV.replace("law = \"toroidal\"\n", "law = \"toroidal\"\nhumidity = 0.999\n");
    let err = load(&write("both.toml", &text)).expect_err("two sources of liquid");
    assert!(err.to_string().contains("capillary.humidity"), "{err}");
    let text = REV.replace(
        "law = \"toroidal\"\n",
        "law = \"toroidal\"\ntemperature = 300.0\n",
    );
    let err = load(&write("temp.toml", &text)).expect_err("temperature without humidity");
    assert!(err.to_string().contains("capillary.temperature"), "{err}");
}
