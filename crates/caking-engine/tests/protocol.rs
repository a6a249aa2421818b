//! The REV protocol (distribute_liquid, equilibrate, tensile) on small REVs from
//! caking-packing, and the stress measures on a layer pair whose answer is known.
//!
//! References: liquid conservation nu V_pores (the definition, physics.md section 7); the
//! number of pairs within 0.3 R counted by brute force here; the layer pair's force is
//! N F(s) with F from the toroidal law (tested against the seed and physics.md in
//! caking-capillary), its stress N F / A and its Love-Weber stress N F (2R + s) / V by
//! hand; at static equilibrium the force balance of every slab makes the measures equal.

use std::f64::consts::PI;

use caking_capillary::toroidal::Toroidal;
use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome};
use caking_engine::protocol::{
    census, distribute_humidity, distribute_liquid, equilibrate, measure, tensile, EquilibrateOptions,
    Layers, TensileOptions,
};
use caking_engine::{
    CapillaryParams, CapillaryStage, Composed, Coulomb, Domain, Formation, LinearSpringDashpot, Particles,
    Settings, Simulation, Sphere, Vec3, VolumeRule, Wetting,
};
use caking_packing::{pack, PackRequest, SizeDistribution};

/// The seed's REV particle (section 3.2).
const R: f64 = 2.285e-6;
const RHO: f64 = 1500.0;
const GAMMA: f64 = 0.072;
/// 0.08 of the critical step pi sqrt(m*/K_n) = 6.1e-8 s (physics.md 6). At 5e-9 s (the
/// seed-rev-wet scene's step) the frictional wet REV does not come to rest: its kinetic
/// energy stays near 7e-6 E_cap even under the quench; at 2.5e-9 s it falls below 1e-9.
const DT: f64 = 2.5e-9;

type Rev = Simulation<Composed<LinearSpringDashpot, Coulomb>, CapillaryStage<Toroidal>>;

fn params(saturation: f64) -> CapillaryParams {
    CapillaryParams {
        surface_tension: GAMMA,
        contact_angle: 0.0,
        formation: Formation::Condensation { cutoff_ratio: 0.3 },
        volume: VolumeRule::Saturation(saturation),
        viscous_damping: 0.0,
    }
}

fn contact() -> Composed<LinearSpringDashpot, Coulomb> {
    Composed {
        normal: LinearSpringDashpot::new(100.0, 1.0).unwrap(),
        tangential: Coulomb::new(0.3, 2.0 / 7.0, 1.0).unwrap(),
    }
}

fn settings() -> Settings {
    Settings::new(DT)
}

/// A packing of `n` spheres at porosity 0.5, periodic in x and y, walls in z (so the box
/// is open in z for the engine), wetted at `saturation`.
fn rev(n: usize, saturation: f64, seed: u64) -> Rev {
    let request = PackRequest {
        count: n,
        porosity: 0.5,
        sizes: SizeDistribution::Mono { radius: R },
        periodic: [true, true, false],
        seed,
    };
    let (packing, _) = pack(&request, &mut |_| {}).unwrap();
    let d = packing.domain();
    let domain = Domain::new(
        Vec3::new(d.min[0], d.min[1], d.min[2]),
        Vec3::new(d.max[0], d.max[1], d.max[2]),
        [true, true, false],
    )
    .unwrap();
    let spheres: Vec<Sphere> = packing
        .centres()
        .iter()
        .zip(packing.radii())
        .map(|(c, &r)| Sphere::at_rest(Vec3::new(c[0], c[1], c[2]), r, RHO))
        .collect();
    let particles = Particles::new(&spheres).unwrap();
    let stage = CapillaryStage::new(Toroidal::boundary(), params(saturation)).unwrap();
    Simulation::new(particles, domain, contact(), stage, settings()).unwrap()
}

/// Pairs with gap <= 0.3 R, counted over all pairs with the minimum image in x and y.
fn brute_force_pairs(sim: &Rev) -> usize {
    let p = &sim.particles;
    let l = sim.domain().lengths();
    let mut count = 0;
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            let mut d = p.position[j] - p.position[i];
            d.x -= l.x * (d.x / l.x).round();
            d.y -= l.y * (d.y / l.y).round();
            if d.norm() - p.radius[i] - p.radius[j] <= 0.3 * R {
                count += 1;
            }
        }
    }
    count
}

#[test]
fn distribute_liquid_conserves_the_saturation_volume() {
    let nu = 0.0064 * 4.0;
    let mut sim = rev(300, 0.0064, 7);
    let report = distribute_liquid(&mut sim, nu, 0.3).unwrap();
    let pores = sim.domain().volume() - sim.particles.solid_volume();
    // Porosity 0.5 is exact by construction in caking-packing: V_pores = V_solid.
    assert!((pores / sim.particles.solid_volume() - 1.0).abs() < 1e-9);
    assert_eq!(report.bridges, brute_force_pairs(&sim));
    // Pairs within 0.3 R but beyond the toroidal rupture gap for V_b rupture at once; the
    // liquid in bridges plus the released liquid is what was given.
    let liquid: f64 =
        sim.wetting().bridges().iter().map(|b| b.volume).sum::<f64>() + sim.wetting().released_liquid();
    assert_eq!(
        report.ruptured_at_once + sim.wetting().bridges().len(),
        report.bridges
    );
    assert!((report.liquid / (nu * pores) - 1.0).abs() < 1e-12);
    // A sum of N_b equal terms: relative rounding ~ N_b eps.
    assert!(
        (liquid / (nu * pores) - 1.0).abs() < 1e-12,
        "{liquid} vs {}",
        nu * pores
    );
    assert!((report.volume_per_bridge * report.bridges as f64 / (nu * pores) - 1.0).abs() < 1e-12);
    // Re-distributing replaces the bridges, it does not add to them.
    let again = distribute_liquid(&mut sim, nu, 0.3).unwrap();
    assert_eq!(again.bridges, report.bridges);
    assert!((again.liquid / (nu * pores) - 1.0).abs() < 1e-12);
}

#[test]
fn distribute_liquid_rejects_bad_input() {
    let mut sim = rev(200, 0.0064, 3);
    assert!(distribute_liquid(&mut sim, 0.0, 0.3).is_err());
    assert!(distribute_liquid(&mut sim, f64::NAN, 0.3).is_err());
    // The neighbour search was sized for the 0.3 R cut-off.
    assert!(distribute_liquid(&mut sim, 0.01, 0.5).is_err());
}

/// Two square layers of `side x side` spheres (spacing 3R: no bridge inside a layer, gap R >
/// 0.3 R), the top one at gap `s` above the bottom one: one vertical bridge per column.
fn layer_pair(side: usize, s: f64, volume: f64) -> (Rev, Layers) {
    layer_pair_shifted(side, s, volume, 0.0)
}

/// As [`layer_pair`] with the top layer moved by `shift` [m] along x (at most R / 2, so
/// that a sphere still bridges only the one below it) and lowered so that each column's gap
/// stays `s`: the bridges lean, cos theta = h / (2R + s) to the vertical, h the layers'
/// distance.
fn layer_pair_shifted(side: usize, s: f64, volume: f64, shift: f64) -> (Rev, Layers) {
    let a = 3.0 * R;
    let l = side as f64 * a;
    let h = ((2.0 * R + s).powi(2) - shift * shift).sqrt();
    let mut spheres = Vec::new();
    for (dx, z) in [(0.0, 2.0 * R), (shift, 2.0 * R + h)] {
        for ix in 0..side {
            for iy in 0..side {
                spheres.push(Sphere::at_rest(
                    Vec3::new((ix as f64 + 0.5) * a + dx, (iy as f64 + 0.5) * a, z),
                    R,
                    RHO,
                ));
            }
        }
    }
    let domain = Domain::new(Vec3::ZERO, Vec3::new(l, l, 4.0 * R + h), [true, true, false]).unwrap();
    let mut p = params(0.0);
    p.volume = VolumeRule::PerBridge(volume);
    let stage = CapillaryStage::new(Toroidal::boundary(), p).unwrap();
    let mut sim = Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        contact(),
        stage,
        settings(),
    )
    .unwrap();
    // Layer thickness 2.5 R: the bottom centres are 2R above the box bottom, the top ones 2R
    // below its top.
    let layers = Layers::fix(&mut sim, 2.5 * R).unwrap();
    (sim, layers)
}

/// The toroidal (boundary) force between two spheres of radius R at gap `s` with liquid
/// `volume` (the law is tested against the seed in caking-capillary).
fn toroidal_force(s: f64, volume: f64) -> f64 {
    let input = BridgeInput {
        radius1: R,
        radius2: R,
        gap: s,
        volume,
        contact_angle: 0.0,
        surface_tension: GAMMA,
    };
    match Toroidal::boundary().evaluate(&input).unwrap() {
        BridgeOutcome::Bridge(b) => b.force,
        other => panic!("no bridge: {other:?}"),
    }
}

#[test]
fn layer_pair_cross_section_equals_reactions_and_hand_stress() {
    let (side, s, v) = (4, 0.05 * R, 1e-3 * R * R * R);
    let (mut sim, layers) = layer_pair(side, s, v);
    assert_eq!(layers.bottom_count, side * side);
    assert_eq!(layers.top_count, side * side);
    assert_eq!(sim.wetting().bridges().len(), side * side);
    // Both layers are kinematic and at rest: running changes nothing.
    sim.run(10).unwrap();
    let m = measure(&sim, &layers, 0.0, true);
    let f = toroidal_force(s, v);
    let n = (side * side) as f64;
    let area = sim.domain().lengths().x * sim.domain().lengths().y;
    let expected = n * f / area;
    // Sums of 16 equal terms: a few ulps.
    let tol = 1e-12 * expected;
    assert!(
        (m.cross_section - expected).abs() < tol,
        "{} vs {expected}",
        m.cross_section
    );
    assert!((m.cross_section_capillary - expected).abs() < tol);
    assert!(
        (m.reaction_top - expected).abs() < tol,
        "{} vs {expected}",
        m.reaction_top
    );
    assert!((m.reaction_bottom - expected).abs() < tol);
    let love_weber = n * f * (2.0 * R + s) / sim.domain().volume();
    assert!((m.love_weber_zz - love_weber).abs() < 1e-12 * love_weber);
    assert_eq!(m.bridges, side * side);
    assert!((m.coordination - 1.0).abs() < 1e-15, "one bridge per particle");
    assert!((m.mean_bridge_force - f).abs() < 1e-12 * f);
}

#[test]
fn layer_pair_pulled_apart_ruptures_at_the_law_gap() {
    // Pulling the top layer: the stress follows N F(s) / A and drops to zero past the
    // rupture gap of the law.
    let (s0, v) = (0.02 * R, 1e-3 * R * R * R);
    let (mut sim, layers) = layer_pair(3, s0, v);
    let rupture = sim.wetting().bridges()[0].rupture_gap;
    let opts = TensileOptions {
        velocity: 0.5,
        max_displacement_ratio: (rupture - s0) / R + 0.05,
        stop_below_fraction: None,
        stop_window_ratio: 0.05,
        sample_every: 20,
    };
    let curve = tensile(&mut sim, &layers, &opts, &mut |_| {}).unwrap();
    // Toroidal force decreases with the gap: the peak is the first sample.
    assert_eq!(curve.peak, 0);
    let last = curve.samples.last().unwrap();
    assert_eq!(last.bridges, 0);
    assert_eq!(last.cross_section, 0.0);
    // The stress is zero once the displacement passes the rupture gap minus the start gap,
    // within one sampling interval of displacement.
    let step_d = opts.velocity * DT * opts.sample_every as f64;
    for smp in &curve.samples {
        if smp.displacement > rupture - s0 + step_d {
            assert_eq!(smp.bridges, 0, "at displacement {:e}", smp.displacement);
        }
        if smp.displacement < rupture - s0 - step_d {
            assert_eq!(smp.bridges, 9, "at displacement {:e}", smp.displacement);
        }
    }
    // Liquid conserved: in bridges + released.
    let total =
        sim.wetting().released_liquid() + sim.wetting().bridges().iter().map(|b| b.volume).sum::<f64>();
    assert!((total / (9.0 * v) - 1.0).abs() < 1e-12);
}

#[test]
fn equilibrate_converges_and_the_measures_agree_at_rest() {
    let mut sim = rev(300, 0.0064 * 4.0, 11);
    let layers = Layers::fix(&mut sim, 2.0 * R).unwrap();
    let t = std::time::Instant::now();
    let eq = equilibrate(&mut sim, &EquilibrateOptions::default()).unwrap();
    eprintln!("equilibrium: {eq:?} in {:?}", t.elapsed());
    assert!(eq.converged, "{eq:?}");
    assert!(eq.kinetic_energy < eq.threshold);
    let m = measure(&sim, &layers, 0.0, true);
    eprintln!("{m:?}");
    // Stress scale: Rumpf's (1 - eps)/pi k F / d^2 with the state's own k and F.
    let scale = 0.5 / PI * m.coordination * m.mean_bridge_force / (4.0 * R * R);
    // At rest the net force on each slab is its mass times a residual acceleration; with
    // KE < 1e-6 E_cap it is small: 0.1 % of the scale (measured 0.012 %, 4 Pa of 33 kPa).
    let tol = 1e-3 * scale;
    assert!(
        (m.cross_section - m.reaction_top).abs() < tol,
        "{m:?} scale {scale}"
    );
    assert!(
        (m.cross_section - m.reaction_bottom).abs() < tol,
        "{m:?} scale {scale}"
    );
}

#[test]
fn rev_tensile_rises_peaks_and_softens() {
    let nu = 0.0064 * 4.0;
    let mut sim = rev(250, nu, 5);
    let pores = sim.domain().volume() - sim.particles.solid_volume();
    let layers = Layers::fix(&mut sim, 2.0 * R).unwrap();
    let eq = equilibrate(&mut sim, &EquilibrateOptions::default()).unwrap();
    assert!(eq.converged, "{eq:?}");
    let t = std::time::Instant::now();
    let opts = TensileOptions {
        velocity: 0.1,
        max_displacement_ratio: 0.4,
        stop_below_fraction: Some(0.1),
        stop_window_ratio: 0.05,
        sample_every: 50,
    };
    let curve = tensile(&mut sim, &layers, &opts, &mut |_| {}).unwrap();
    eprintln!(
        "tensile: {} steps in {:?}, strength {} Pa at d/R {}",
        curve.steps,
        t.elapsed(),
        curve.strength,
        curve.peak_sample().displacement_ratio
    );
    // Measured at 0.05 m/s on 300 particles: 7.7 kPa at rest, peak 15.3 kPa at d = 0.07 R,
    // 8.2 kPa at 0.3 R; here (250 particles, 0.1 m/s) 9.9 kPa, 20.1 kPa, under half the peak
    // at 0.4 R. A rise and a softening of a fifth of the peak are well inside that.
    assert!(curve.rises_peaks_softens(0.2, 0.2), "{:?}", curve.peak_sample());
    let pk = curve.peak_sample();
    // The census at the peak sees the peak's cross-section stress (the same forces summed
    // in another order: rounding only).
    let c = curve.peak_census.expect("a census at the peak");
    let sigma = (c.crossing_pull + c.contact_push) / c.area;
    assert!(
        (sigma / curve.strength - 1.0).abs() < 1e-9,
        "{c:?} vs {}",
        curve.strength
    );
    assert_eq!(c.bridges, pk.bridges);
    // Quasi-static: the slab's inertia is small (measured within 1 % at 0.05 m/s); 10 %
    // leaves room for the faster pull here.
    let tol = 0.1 * pk.cross_section;
    assert!((pk.reaction_top - pk.cross_section).abs() < tol, "{pk:?}");
    let total =
        sim.wetting().released_liquid() + sim.wetting().bridges().iter().map(|b| b.volume).sum::<f64>();
    assert!((total / (nu * pores) - 1.0).abs() < 1e-12);
}

/// Two spheres of radius R on the x axis at gap `s`, in a closed box, no bridge yet.
fn pair(s: f64) -> Rev {
    let spheres = [
        Sphere::at_rest(Vec3::new(-R - 0.5 * s, 0.0, 0.0), R, RHO),
        Sphere::at_rest(Vec3::new(R + 0.5 * s, 0.0, 0.0), R, RHO),
    ];
    let domain = Domain::new(
        Vec3::new(-10.0 * R, -10.0 * R, -10.0 * R),
        Vec3::new(10.0 * R, 10.0 * R, 10.0 * R),
        [false; 3],
    )
    .unwrap();
    let mut p = params(0.0);
    p.volume = VolumeRule::PerBridge(1e-3 * 4.0 / 3.0 * PI * R.powi(3));
    let stage = CapillaryStage::new(Toroidal::boundary(), p).unwrap();
    Simulation::new(
        Particles::new(&spheres).unwrap(),
        domain,
        contact(),
        stage,
        settings(),
    )
    .unwrap()
}

/// The Kelvin suction by hand (physics.md section 5: R_g = 8.314462618 J/(mol K),
/// T = 298.15 K, V_m = 1.8069e-5 m^3/mol).
fn kelvin_suction(humidity: f64) -> f64 {
    -8.314462618 * 298.15 / 1.8069e-5 * humidity.ln()
}

/// physics.md section 5: for R = 2.285 um, a_w = 0.99 gives u* = 43.8 and a contact bridge
/// of V* = 4.6e-4 (exact meniscus); a_w = 0.999: u* = 4.36, V* = 1.4e-2.
#[rstest::rstest]
// The toroidal meniscus is the seed's approximation of the exact one: its contact volume
// at a given suction lies within a few per cent of the exact one at these volumes; 10 %
// bounds that and the two-figure reference values.
#[case(0.99, 4.6e-4, 0.1)]
#[case(0.999, 1.4e-2, 0.1)]
fn humidity_gives_the_kelvin_contact_volume(#[case] humidity: f64, #[case] v_star: f64, #[case] tol: f64) {
    let mut sim = pair(0.0);
    let water = caking_capillary::kelvin::Liquid::water_25c();
    let r = distribute_humidity(&mut sim, humidity, &water, 0.3).unwrap();
    assert!(
        (r.suction / kelvin_suction(humidity) - 1.0).abs() < 1e-12,
        "{r:?}"
    );
    // u* = Dp R / gamma with the physics.md gamma 0.07197 (the REV stage uses 0.072).
    assert!((r.suction * R / 0.07197 / (if humidity == 0.99 { 43.8 } else { 4.36 }) - 1.0).abs() < 2e-3);
    assert_eq!(r.liquid.bridges, 1);
    let v = sim.wetting().bridges()[0].volume / (4.0 / 3.0 * PI * R.powi(3));
    eprintln!(
        "a_w {humidity}: V* = {v:.4e} (physics.md {v_star:e}), u* = {}",
        r.suction * R / GAMMA
    );
    assert!((v / v_star - 1.0).abs() < tol, "V* = {v} vs {v_star}");
}

#[test]
fn humidity_bridges_sit_at_the_kelvin_suction_and_wide_gaps_stay_dry() {
    let water = caking_capillary::kelvin::Liquid::water_25c();
    // physics.md section 5 / caking-capillary's suction tests: u* = 43.8 (a_w = 0.99) has no
    // toroidal bridge at s = 0.1 R, u* = 4.36 (0.999) has one.
    let mut dry = pair(0.1 * R);
    assert!(distribute_humidity(&mut dry, 0.99, &water, 0.3).is_err());
    let mut wet = pair(0.1 * R);
    let r = distribute_humidity(&mut wet, 0.999, &water, 0.3).unwrap();
    assert_eq!((r.pairs_within_cutoff, r.liquid.bridges), (1, 1));
    // Every bridge of a REV: its volume, solved back to a filling angle at its gap, gives the
    // Kelvin suction (volume -> angle is a different solve from suction -> angle).
    let mut sim = rev(250, 0.01, 9);
    let r = distribute_humidity(&mut sim, 0.999, &water, 0.3).unwrap();
    eprintln!("{r:?}");
    assert!(
        r.liquid.bridges > 100 && r.liquid.bridges <= r.pairs_within_cutoff,
        "{r:?}"
    );
    let p = &sim.particles;
    let target = kelvin_suction(0.999);
    for b in sim.wetting().bridges() {
        let (i, j) = (b.i as usize, b.j as usize);
        let d = sim.domain().min_image(p.position[j] - p.position[i]);
        let gap = (d.norm() - 2.0 * R).max(0.0);
        let psi = caking_capillary::toroidal::filling_angle(R, gap, b.volume, 0.0)
            .unwrap()
            .expect("a bridge");
        let u = caking_capillary::toroidal::suction(R, gap, psi, 0.0, GAMMA);
        // Both solves converge to ~1e-14 in the angle; the suction is steep in psi near the
        // window's edge, so 1e-6 relative.
        assert!((u / target - 1.0).abs() < 1e-6, "gap {gap:e}: {u} vs {target}");
    }
    let total: f64 =
        sim.wetting().bridges().iter().map(|b| b.volume).sum::<f64>() + sim.wetting().released_liquid();
    assert!((total / r.liquid.liquid - 1.0).abs() < 1e-12);
    assert!((r.liquid.saturation * r.liquid.pore_volume / r.liquid.liquid - 1.0).abs() < 1e-12);
    for bad in [0.0, -0.5, 1.01, f64::NAN] {
        let e = distribute_humidity(&mut sim, bad, &water, 0.3).unwrap_err();
        assert!(e.to_string().contains("humidity"), "{e}");
    }
}

/// The failure-plane census of a layer pair whose answer is known: `side^2` columns, each
/// one bridge (force F at gap s, leaning by cos theta) and, when the spheres overlap, one
/// linear contact pushing with K overlap (both layers at rest: no dashpot, no friction).
fn check_census(side: usize, s: f64, shift: f64) {
    let v = 1e-3 * R * R * R;
    let (mut sim, layers) = layer_pair_shifted(side, s, v, shift);
    sim.run(10).unwrap();
    let c = census(&sim, &layers, 0.0);
    let n = side * side;
    let f = toroidal_force(s.max(0.0), v);
    let cos = ((2.0 * R + s).powi(2) - shift * shift).sqrt() / (2.0 * R + s);
    let push = if s < 0.0 { -100.0 * -s * cos } else { 0.0 };
    assert_eq!((c.particles, c.bridges, c.bridges_crossing), (2 * n, n, n));
    assert_eq!(c.bridges_open, if s > 0.0 { n } else { 0 });
    assert_eq!(c.contacts_crossing, if s < 0.0 { n } else { 0 });
    // Sums of n equal terms: a few ulps each.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1e-30);
    // The engine's force is the law's prepared form: within its build bound of the law.
    let bound = caking_capillary::prepared::BUILD_TOLERANCE;
    assert!(
        (c.bridge_force_sum / (n as f64 * f) - 1.0).abs() < bound,
        "{c:?} F {f}"
    );
    assert!(close(c.crossing_force_sum, c.bridge_force_sum));
    assert!(
        close(c.crossing_pull, c.crossing_force_sum * cos),
        "{c:?} cos {cos}"
    );
    assert!(close(c.contact_push, n as f64 * push), "{c:?} push {push}");
    // The census sees the stress the tensile measure sees.
    let m = measure(&sim, &layers, 0.0, false);
    assert!(close(
        (c.crossing_pull + c.contact_push) / c.area,
        m.cross_section
    ));
    // Rumpf's factors by hand: k = 1, eps 0.5, d = 2R; n_R = 1.5 (1 - eps) k / (pi d^2).
    let d = 2.0 * R;
    let r = c.decompose(0.5, d).unwrap();
    let n_rumpf = 1.5 * 0.5 / (PI * d * d);
    assert!(close(r.count, n as f64 / c.area / n_rumpf));
    assert!(close(r.force, 1.0));
    assert!(close(r.orientation, 1.5 * cos));
    let f_engine = c.bridge_force_sum / n as f64;
    assert!(close(r.contacts, (f_engine * cos + push) / (f_engine * cos)));
    assert!(close(r.sigma_rumpf, 0.5 * f_engine / (PI * d * d)));
    // The product of the factors is the measured ratio.
    assert!((r.product() / (r.sigma / r.sigma_rumpf) - 1.0).abs() < 1e-13);
}

#[test]
fn census_of_vertical_bridges_counts_every_column() {
    check_census(3, 0.05 * R, 0.0);
}

#[test]
fn census_of_leaning_bridges_takes_their_vertical_part() {
    check_census(3, 0.05 * R, 0.4 * R);
}

#[test]
fn census_of_overlapping_columns_counts_the_contacts_push() {
    check_census(3, -0.01 * R, 0.3 * R);
}

#[test]
fn census_without_bridges_has_no_decomposition() {
    // Layers 0.5 R apart, beyond the condensation cut-off (0.3 R): no bridge forms.
    let (mut sim, layers) = layer_pair(2, 0.5 * R, 1e-3 * R * R * R);
    sim.run(1).unwrap();
    let c = census(&sim, &layers, 0.0);
    assert_eq!(c.bridges, 0);
    assert!(c.decompose(0.5, 2.0 * R).is_none());
}
