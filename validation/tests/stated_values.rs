//! The exact and toroidal bridges reproduce the values physics.md states (to their rounding).

#[test]
fn exact_and_toroidal_bridges_match_stated_values() {
    for check in caking_validation::stated_values::checks() {
        assert!(check.passed, "{}: {}", check.name, check.detail);
    }
}
