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
        "--full",
    ]))
    .unwrap();
    assert!(o.full);
    assert!(o.runs("fig7") && o.runs("studies") && !o.runs("peers"));
    assert_eq!(o.fig7_particles, Some(1000));
    assert_eq!(o.fig7_velocity, Some(1e-4));
    assert_eq!(o.fig7_seeds, Some(3));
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
#[case(&["--fast"], "--fast")]
fn bad_options_name_themselves(#[case] a: &[&str], #[case] named: &str) {
    let e = ValidateOptions::parse(&args(a)).unwrap_err().to_string();
    assert!(e.contains(named), "{e}");
}
