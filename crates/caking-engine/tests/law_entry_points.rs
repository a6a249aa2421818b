//! The engine's one per-bridge entry point into the bridge laws (a prepared form, made once
//! when the bridge forms) gives the force the law's own `evaluate` gives at the bridge's
//! gap, for every law, in a two-sphere simulation; equal bridges share one form; and a law
//! answering NaN is refused when its bridge forms.
//!
//! Reference: `BridgeLaw::evaluate` at the gap the stage reports. Tolerances: the prepared
//! forms' own (tests/prepared.rs of caking-capillary): closed forms the same bits, the
//! tabulated law 1e-12 (its sums in another order), the interpolated toroidal law 1e-6.

use caking_capillary::law::{AnyLaw, LawKind};
use caking_capillary::{BridgeForce, BridgeInput, BridgeLaw, BridgeOutcome, CapillaryError};
use caking_engine::contact::Off;
use caking_engine::{
    CapillaryParams, CapillaryStage, Composed, Domain, EngineError, Formation, LinearSpringDashpot,
    Particles, Settings, Simulation, Sphere, Vec3, VolumeRule, Wetting,
};
use rstest::rstest;

const R: f64 = 2.285e-6;
const GAMMA: f64 = 0.07197;

type Wet<L> = Simulation<Composed<LinearSpringDashpot, Off>, CapillaryStage<L>>;

fn simulation(kind: LawKind, gap_star: f64, volume_star: f64, n_pairs: usize) -> Wet<AnyLaw> {
    build(AnyLaw::new(kind), gap_star, volume_star, n_pairs).unwrap()
}

/// `n_pairs` separate pairs of spheres along y, each at the gap `gap_star` R, bridged with
/// `law` at V* `volume_star`.
fn build<L: BridgeLaw>(
    law: L,
    gap_star: f64,
    volume_star: f64,
    n_pairs: usize,
) -> Result<Wet<L>, EngineError> {
    let mut spheres = Vec::new();
    for k in 0..n_pairs {
        let y = 10.0 * R * k as f64;
        let half = R + 0.5 * gap_star * R;
        spheres.push(Sphere::at_rest(Vec3::new(-half, y, 0.0), R, 1500.0));
        spheres.push(Sphere::at_rest(Vec3::new(half, y, 0.0), R, 1500.0));
    }
    let params = CapillaryParams {
        surface_tension: GAMMA,
        contact_angle: 0.2,
        formation: Formation::Condensation { cutoff_ratio: 0.3 },
        volume: VolumeRule::PerBridge(volume_star * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3)),
        viscous_damping: 0.0,
    };
    let contact = Composed {
        normal: LinearSpringDashpot::new(100.0, 1.0).unwrap(),
        tangential: Off,
    };
    let size = 10.0 * R * n_pairs as f64 + 10.0 * R;
    Simulation::new(
        Particles::new(&spheres).unwrap(),
        Domain::new(
            Vec3::new(-size, -size, -size),
            Vec3::new(size, size, size),
            [false; 3],
        )
        .unwrap(),
        contact,
        CapillaryStage::new(law, params)?,
        Settings::new(1e-10),
    )
}

#[rstest]
fn stage_force_is_the_laws_force(
    #[values(
        LawKind::Toroidal,
        LawKind::ToroidalGorge,
        LawKind::Tabulated,
        LawKind::WillettNumeric,
        LawKind::WillettAnalytic,
        LawKind::Rabinovich,
        LawKind::Lambert,
        LawKind::Soulie,
        LawKind::Weigert,
        LawKind::Easo,
        LawKind::Washino
    )]
    kind: LawKind,
    #[values(0.0, 0.05, 0.12)] gap_star: f64,
) {
    let volume_star = 1e-3;
    let sim = simulation(kind, gap_star, volume_star, 1);
    let eval = sim.wetting().evaluations();
    assert_eq!(eval.len(), 1, "{kind}: one bridge");
    let law = AnyLaw::new(kind);
    let input = BridgeInput::from_star(R, 0.0, volume_star, 0.2, GAMMA);
    let input = BridgeInput {
        gap: eval[0].gap.max(0.0),
        ..input
    };
    let tolerance = match kind {
        LawKind::Toroidal | LawKind::ToroidalGorge => 1e-6,
        LawKind::Tabulated => 1e-12,
        _ => 0.0,
    };
    match law.evaluate(&input).unwrap() {
        BridgeOutcome::Bridge(f) => {
            let rel = (eval[0].magnitude - f.force).abs() / f.force;
            assert!(
                rel <= tolerance,
                "{kind} gap* {gap_star}: stage {} law {} ({rel:.2e})",
                eval[0].magnitude,
                f.force
            );
        }
        BridgeOutcome::NoBridge(_) => assert_eq!(eval[0].magnitude, 0.0, "{kind}"),
    }
    assert_eq!(
        sim.wetting().bridges()[0].rupture_gap.to_bits(),
        law.rupture_gap(&input).unwrap().unwrap().to_bits(),
        "{kind}: rupture gap"
    );
}

/// Equal radii and volumes: every bridge of the scene shares one prepared form.
#[test]
fn equal_bridges_share_one_prepared_form() {
    let sim = simulation(LawKind::Toroidal, 0.05, 1e-3, 5);
    assert_eq!(sim.wetting().bridges().len(), 5);
    assert_eq!(sim.wetting().prepared_forms(), 1);
}

/// A law that returns NaN is refused when its bridge forms, with the particle ids: a
/// prepared form holds finite values only, so no NaN force can enter the run.
#[test]
fn nan_law_is_refused_when_the_bridge_forms_with_particle_ids() {
    #[derive(Clone, Copy)]
    struct NanLaw;
    impl BridgeLaw for NanLaw {
        fn name(&self) -> &'static str {
            "nan"
        }
        fn rupture_gap(&self, _: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
            Ok(Some(0.3 * R))
        }
        fn evaluate(&self, _: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
            Ok(BridgeOutcome::Bridge(BridgeForce {
                force: f64::NAN,
                filling_angle: None,
                suction: None,
            }))
        }
    }
    match build(NanLaw, 0.05, 1e-3, 2) {
        Err(e @ EngineError::BridgeLaw { i: 0, j: 1, .. }) => {
            assert!(e.to_string().contains("no finite value"), "{e}")
        }
        other => panic!(
            "expected a bridge-law error for (0, 1), got {:?}",
            other.map(|_| ())
        ),
    }
}
