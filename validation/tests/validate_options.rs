//! `cargo xtask validate` options: `--only` and the figure-7 overrides parse, and bad
//! values are errors naming the option and the value.

use caking_validation::ValidateOptions;
use rstest::rstest;

fn args(a: &[&str]) -> Vec<String> {
    a.iter().map(|s| s.to_string()).collect()
}

#[test]
fn only_and_fig7_overrides_parse() {
    let o = ValidateOptions::parse(&args(&[
        "--only",
        "fig7,studies",
        "--fig7-particles",
        "1000",
        "--fig7-velocity",
        "1e-4",
        "--fig7-seeds",
        "3",
        "--fig7-displacement",
        "1.0",
        "--fig7-free-rest",
        "0",
        "--full",
    ]))
    .unwrap();
    assert!(o.full);
    assert!(o.runs("fig7") && o.runs("studies") && !o.runs("peers"));
    assert_eq!(o.fig7_particles, Some(1000));
    assert_eq!(o.fig7_velocity, Some(1e-4));
    assert_eq!(o.fig7_seeds, Some(3));
    assert_eq!(o.fig7_displacement, Some(1.0));
    assert_eq!(o.fig7_free_rest, Some(0));
    assert!(ValidateOptions::parse(&args(&["--seed-rev"])).unwrap().seed_rev);
    // No --only: every section runs.
    assert!(ValidateOptions::parse(&[]).unwrap().runs("bridges"));
}

#[rstest]
#[case(&["--only", "fig8"], "fig8")]
#[case(&["--only"], "--only")]
#[case(&["--fig7-particles", "0"], "'0'")]
#[case(&["--fig7-velocity", "-1"], "'-1'")]
#[case(&["--fig7-velocity", "NaN"], "'NaN'")]
#[case(&["--fig7-seeds", "9"], "'9'")]
#[case(&["--fig7-seeds"], "--fig7-seeds")]
#[case(&["--fig7-displacement", "0"], "'0'")]
#[case(&["--fig7-displacement", "inf"], "'inf'")]
#[case(&["--fig7-free-rest", "-1"], "'-1'")]
#[case(&["--fig7-free-rest", "6"], "'6'")]
#[case(&["--full", "--seed-rev"], "--seed-rev")]
#[case(&["--quick", "--full"], "--quick")]
#[case(&["--fast"], "--fast")]
fn bad_options_name_themselves(#[case] a: &[&str], #[case] named: &str) {
    let e = ValidateOptions::parse(&args(a)).unwrap_err().to_string();
    assert!(e.contains(named), "{e}");
}

/// `--seed-rev` is the seed's REV (section 3.2): 10 000 spheres, at least three packings per
/// saturation, the seed's toroidal law, its speed check at half the speed.
#[test]
fn the_seed_rev_preset_is_the_seeds_rev() {
    use caking_validation::fig7::{Fig7Config, NU_REF};
    use caking_validation::studies::Law;
    let c = Fig7Config::seed_rev();
    assert_eq!(c.particles, 10_000);
    assert!(c.seeds.len() >= 3);
    assert_eq!(c.check_velocity, 0.5 * c.velocity);
    assert_eq!(c.spec(NU_REF, c.seeds[0], c.velocity).law, Law::Toroidal);
}

/// Validate's figure 7 is the seed's REV: without options (from the campaign file),
/// with `--seed-rev` (the flag that chose it before it was the default) and with the flags
/// of the measured run it records (`--fig7-particles 10000 --fig7-seeds 3 --fig7-velocity
/// 0.025 --fig7-displacement 1.0 --fig7-free-rest 2` on `--quick`'s figure, plus the rests
/// compared on the default figure's REV). `--quick` is the 2 500-sphere figure, and the
/// overrides still apply on top of either.
#[test]
fn validate_s_figure_7_is_the_seed_rev_and_quick_the_small_one() {
    use caking_validation::fig7::{Fig7Config, RestRev};
    let config = |a: &[&str]| Fig7Config::for_validate(&ValidateOptions::parse(&args(a)).unwrap()).unwrap();
    let flags = config(&[
        "--quick",
        "--fig7-particles",
        "10000",
        "--fig7-seeds",
        "3",
        "--fig7-velocity",
        "0.025",
        "--fig7-displacement",
        "1.0",
        "--fig7-free-rest",
        "2",
    ]);
    let seed_rev = Fig7Config::seed_rev();
    assert_eq!(
        seed_rev,
        Fig7Config {
            rest_rev: Some(RestRev::default_figure()),
            ..flags
        }
    );
    assert_eq!(config(&[]), seed_rev);
    assert_eq!(config(&["--seed-rev"]), seed_rev);
    assert_eq!(config(&["--quick"]), Fig7Config::quick());
    assert_eq!(config(&["--fig7-free-rest", "1"]).free_rest_seeds, 1);
    assert_eq!(config(&["--quick", "--fig7-seeds", "1"]).seeds.len(), 1);
}
