//! Reference checks of the exact and toroidal bridges against the values physics.md
//! states (sections 2 and 3): contact forces, rupture gaps, the physical branch near
//! rupture. Each stated value has four significant figures, so the tolerance is half a
//! unit in its last place: the check passes only if our value rounds to the stated one.

use caking_capillary::exact::ExactSolver;
use caking_capillary::law::AnyLaw;
use caking_capillary::{BridgeInput, BridgeLaw, LawKind};

use crate::report::Check;

const RADIUS: f64 = 1e-6;
const GAMMA: f64 = 0.07197;

fn particle_volume() -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3)
}

/// Contact (s = 0, theta = 0) forces F/(2 pi R gamma) stated in physics.md section 3:
/// (V*, exact, toroidal boundary).
pub const CONTACT_VALUES: [(f64, f64, f64); 5] = [
    (0.0005, 0.9228, 0.8987),
    (0.001, 0.9077, 0.8787),
    (0.005, 0.8598, 0.8164),
    (0.01, 0.8317, 0.7817),
    (0.04, 0.7559, 0.6982),
];

/// Exact rupture gaps s_c/R (theta = 0) stated in physics.md section 3: (V/R^3, s_c/R).
pub const RUPTURE_GAPS: [(f64, f64); 4] = [
    (1e-3, 0.1008),
    (1e-2, 0.2190),
    (5e-2, 0.3815),
    (0.01 * 4.0 / 3.0 * std::f64::consts::PI, 0.3585),
];

/// Half a unit in the fourth decimal place: the rounding of the stated values (plus a
/// hair for the binary representation of the stated decimal).
const HALF_LAST_PLACE: f64 = 0.5e-4 + 1e-12;

fn normalised(force: f64) -> f64 {
    force / (2.0 * std::f64::consts::PI * RADIUS * GAMMA)
}

/// All the checks, in the order the report lists them.
pub fn checks() -> Vec<Check> {
    let mut out = Vec::new();
    for kind in [LawKind::YoungLaplace, LawKind::Toroidal] {
        let law = AnyLaw::new(kind);
        let mut worst: f64 = 0.0;
        let mut detail = Vec::new();
        for &(v_star, exact, toroidal) in &CONTACT_VALUES {
            let stated = if kind == LawKind::YoungLaplace {
                exact
            } else {
                toroidal
            };
            let input = BridgeInput::equal(RADIUS, 0.0, v_star * particle_volume(), 0.0, GAMMA);
            let got = law
                .evaluate(&input)
                .map(|o| normalised(o.force()))
                .unwrap_or(f64::NAN);
            worst = worst.max((got - stated).abs());
            if got.is_nan() {
                worst = f64::INFINITY;
            }
            detail.push(format!("V*={v_star}: {got:.6} (stated {stated})"));
        }
        out.push(Check::new(
            format!("{kind}: contact force F/(2 pi R gamma) rounds to physics.md's values (tolerance 5e-5)"),
            worst <= HALF_LAST_PLACE,
            detail.join("; "),
        ));
    }
    let solver = ExactSolver::default();
    let mut worst: f64 = 0.0;
    let mut detail = Vec::new();
    for &(v_r3, stated) in &RUPTURE_GAPS {
        let got = solver
            .rupture_gap(RADIUS, v_r3 * RADIUS.powi(3), 0.0)
            .map(|g| g / RADIUS)
            .unwrap_or(f64::NAN);
        worst = if got.is_nan() {
            f64::INFINITY
        } else {
            worst.max((got - stated).abs())
        };
        detail.push(format!("V/R^3={v_r3:.4}: {got:.6} (stated {stated})"));
    }
    out.push(Check::new(
        "young-laplace: rupture gap s_c/R rounds to physics.md's values (tolerance 5e-5)",
        worst <= HALF_LAST_PLACE,
        detail.join("; "),
    ));
    // Physical branch (physics.md 3): V/R^3 = 0.01, s = 0.2 R gives 0.0925 on the physical
    // branch and 0.039 on the unstable one; three stated figures, tolerance 5e-4.
    let input = BridgeInput::equal(RADIUS, 0.2 * RADIUS, 0.01 * RADIUS.powi(3), 0.0, GAMMA);
    let got = AnyLaw::new(LawKind::YoungLaplace)
        .evaluate(&input)
        .map(|o| normalised(o.force()))
        .unwrap_or(f64::NAN);
    out.push(Check::new(
        "young-laplace: physical branch near rupture (V/R^3 = 0.01, s = 0.2 R: 0.0925, not 0.039)",
        (got - 0.0925).abs() <= 5e-4,
        format!("F/(2 pi R gamma) = {got:.6}"),
    ));
    out
}
