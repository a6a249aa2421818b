//! The four-lane pair pass, seen from outside: after a shaken, wet run, every live bridge's
//! evaluation is its own prepared form's force at its own gap, to the bit, whether the
//! engine evaluated it in a group of four (washino, toroidal: forms with a vector
//! evaluation) or one at a time (Willett numeric). A lane given another lane's gap or pair
//! would fail here; the bench REV's outputs were compared bit for bit with the binary from
//! before the lanes by hand.

use caking_capillary::{AnyLaw, BridgeLaw, BridgeSpec, LawKind};
use caking_engine::{
    CapillaryParams, CapillaryStage, Composed, Coulomb, Formation, LinearSpringDashpot, Particles, Settings,
    Simulation, Vec3, VolumeRule, Wetting,
};
use rstest::rstest;

#[path = "../benches/common/mod.rs"]
mod common;

const R: f64 = 2.285e-6;
const GAMMA: f64 = 0.072;

#[rstest]
#[case::washino(LawKind::Washino, 0.0)]
#[case::toroidal(LawKind::Toroidal, 0.0)]
#[case::toroidal_wetting_angle(LawKind::Toroidal, 0.3)]
#[case::willett_numeric_one_at_a_time(LawKind::WillettNumeric, 0.0)]
fn every_bridge_has_its_prepared_force_at_its_own_gap(#[case] kind: LawKind, #[case] contact_angle: f64) {
    let (mut spheres, domain) = common::jittered_lattice([7, 7, 7], R, 1500.0);
    for (k, s) in spheres.iter_mut().enumerate() {
        let x = k as f64;
        s.velocity = Vec3::new((7.3 * x).sin(), (3.1 * x).sin(), (5.7 * x).sin()) * 0.3;
    }
    let stage = CapillaryStage::new(
        AnyLaw::new(kind),
        CapillaryParams {
            surface_tension: GAMMA,
            contact_angle,
            formation: Formation::Condensation { cutoff_ratio: 0.3 },
            volume: VolumeRule::Saturation(0.0256),
            viscous_damping: 0.0,
        },
    )
    .unwrap();
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        Composed {
            normal: LinearSpringDashpot::new(100.0, 1.0).unwrap(),
            tangential: Coulomb::new(0.3, 2.0 / 7.0, 1.0).unwrap(),
        },
        stage,
        Settings::new(5e-9),
    )
    .unwrap();
    sim.run(80).unwrap();

    let law = AnyLaw::new(kind);
    let p = &sim.particles;
    let w = sim.wetting();
    let (mut touching, mut stretched) = (0, 0);
    // The forms prepared so far, by the bits of their fixed inputs (the engine's cache key).
    let mut forms: Vec<([u64; 3], caking_capillary::prepared::Prepared)> = Vec::new();
    assert!(w.bridges().len() > 300, "{} bridges", w.bridges().len());
    for (b, e) in w.bridges().iter().zip(w.evaluations()) {
        let (i, j) = (b.i as usize, b.j as usize);
        let d = sim.domain().min_image(p.position[j] - p.position[i]);
        let gap = d.norm2().sqrt() - p.radius[i] - p.radius[j];
        let spec = BridgeSpec {
            radius1: p.radius[i],
            radius2: p.radius[j],
            volume: b.volume,
            contact_angle,
            surface_tension: GAMMA,
        };
        let key = [spec.radius1, spec.radius2, spec.volume].map(f64::to_bits);
        if !forms.iter().any(|(k, _)| *k == key) {
            forms.push((key, law.prepare(&spec).unwrap()));
        }
        let form = &forms.iter().find(|(k, _)| *k == key).unwrap().1;
        let want = form.force(gap.max(0.0)).expect("a live bridge");
        assert_eq!(e.gap.to_bits(), gap.to_bits(), "bridge ({i}, {j}): gap");
        assert_eq!(
            e.magnitude.to_bits(),
            want.to_bits(),
            "bridge ({i}, {j}) at gap {gap:e} m"
        );
        touching += (gap <= 0.0) as usize;
        stretched += (gap > 0.1 * R) as usize;
    }
    // The case covers touching bridges and stretched ones.
    assert!(
        touching > 0 && stretched > 0,
        "{touching} touching, {stretched} stretched"
    );
}
