//! The engine's per-bridge entry points into the bridge laws give exactly what the checked
//! entry points give: `evaluate_prevalidated` (no per-call input checks) against
//! `evaluate_below_rupture`, and `BridgeLaw::visit` (one dispatch per loop) against the law
//! it holds. A fast path may skip work, never change an answer.

use caking_capillary::law::{AnyLaw, LawKind, LawVisitor};
use caking_capillary::{BridgeInput, BridgeLaw};
use rstest::rstest;

#[rstest]
fn prevalidated_matches_checked_for_every_law(
    #[values(1e-4, 1e-3, 1e-2)] volume_star: f64,
    #[values(0.0, 20.0)] theta_deg: f64,
) {
    let radius = 2.285e-6;
    for kind in LawKind::ALL {
        if kind == LawKind::YoungLaplace {
            continue; // its prevalidated path is the default (the checked call) and it is slow
        }
        let law = AnyLaw::new(kind);
        let base = BridgeInput::from_star(radius, 0.0, volume_star, theta_deg.to_radians(), 0.07197);
        let Some(rupture) = law.rupture_gap(&base).unwrap() else {
            continue;
        };
        for step in 0..=24 {
            let input = BridgeInput {
                gap: rupture * step as f64 / 20.0,
                ..base
            };
            let (mut hint_a, mut hint_b) = (f64::NAN, f64::NAN);
            let a = law.evaluate_below_rupture(&input, rupture, &mut hint_a);
            let b = law.evaluate_prevalidated(&input, rupture, &mut hint_b);
            assert_eq!(
                a, b,
                "{kind} V*={volume_star} theta={theta_deg} gap={}",
                input.gap
            );
            assert_eq!(hint_a.to_bits(), hint_b.to_bits(), "{kind}: hints");
        }
    }
}

/// Visits a law and reports its name and its force at one input.
struct Probe(BridgeInput);

impl LawVisitor for Probe {
    type Output = (&'static str, f64);
    fn visit<L: BridgeLaw>(self, law: &L) -> (&'static str, f64) {
        (law.name(), law.evaluate(&self.0).expect("valid input").force())
    }
}

#[test]
fn visit_reaches_the_law_inside_any_law() {
    let input = BridgeInput::from_star(2.285e-6, 0.01, 1e-3, 0.0, 0.07197);
    for kind in LawKind::ALL {
        if kind == LawKind::YoungLaplace {
            continue; // slow, and dispatched by the same match arm pattern as the others
        }
        let law = AnyLaw::new(kind);
        let (name, force) = law.visit(Probe(input));
        assert_eq!(name, kind.name());
        assert_eq!(
            force.to_bits(),
            law.evaluate(&input).unwrap().force().to_bits(),
            "{kind}"
        );
    }
}
