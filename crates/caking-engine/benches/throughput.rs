//! Throughput of the engine alone on the benchmark REV of `cargo xtask bench` (the same
//! caking-packing packing: 10 000 spheres, R = 2.285 um, porosity 0.5, seed 20261214,
//! periodic; linear spring-dashpot K = 100 N/m critically damped, Coulomb friction 0.3 with
//! K_t / K_n = 2/7, a bridge of V = 0.01 V_p on every pair within 0.3 R, dt = 5e-9 s),
//! built without the scene crate, so it measures the engine even while other crates change.
//!
//! Prints wall time, process CPU time and particle-steps per second of wall and of CPU
//! time (the machine is shared: the CPU-time rate is the steadier figure).
//! Run: `cargo bench -p caking-engine --bench throughput -- [law,law] [threads,threads] [steps]`
//! with laws among `washino`, `toroidal`, `willett-numeric`, `dry`.

// A measuring program, not library code.
#![allow(missing_docs)]

use std::time::Instant;

use caking_capillary::law::{AnyLaw, LawKind};
use caking_engine::{
    CapillaryParams, CapillaryStage, Composed, ContactLaw, Coulomb, Domain, Formation, LinearSpringDashpot,
    NoCapillary, Particles, Settings, Simulation, Sphere, Vec3, VolumeRule, Wetting,
};
use caking_packing::{pack, PackRequest, SizeDistribution};

const R: f64 = 2.285e-6;
const RHO: f64 = 1500.0;

/// Process CPU time [s] (user + system, all threads) from /proc/self/stat.
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let rest = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
    // Fields 14 and 15 of stat (utime, stime) are 11 and 12 after the ')'; 100 ticks/s.
    (ticks(11) + ticks(12)) / 100.0
}

fn packing() -> (Vec<Sphere>, Domain) {
    let request = PackRequest {
        count: 10_000,
        porosity: 0.5,
        sizes: SizeDistribution::Mono { radius: R },
        periodic: [true; 3],
        seed: 20_261_214,
    };
    let (p, _) = pack(&request, &mut |_| {}).expect("packing");
    let d = p.domain();
    let spheres = p
        .centres()
        .iter()
        .zip(p.radii())
        .map(|(c, &r)| Sphere::at_rest(Vec3::new(c[0], c[1], c[2]), r, RHO))
        .collect();
    let domain = Domain::new(
        Vec3::new(d.min[0], d.min[1], d.min[2]),
        Vec3::new(d.max[0], d.max[1], d.max[2]),
        [true; 3],
    )
    .expect("box");
    (spheres, domain)
}

fn time<C: ContactLaw, W: Wetting>(name: &str, threads: usize, steps: u64, mut sim: Simulation<C, W>) {
    let check = sim.time_step_check();
    println!(
        "{name:<16} dt {:.2e} s, critical {:.3e} s, stable estimate {:.3e} s (z = {:.2}){}",
        check.dt,
        check.critical,
        check.stable,
        check.coordination,
        if check.beyond_stable {
            ": dt is beyond it"
        } else {
            ""
        }
    );
    let (t0, c0) = (Instant::now(), cpu_seconds());
    sim.run(steps).expect("runs");
    let (wall, cpu) = (t0.elapsed().as_secs_f64(), cpu_seconds() - c0);
    let ps = sim.particles.len() as f64 * steps as f64;
    println!(
        "{name:<16} threads {threads}  steps {steps}  wall {wall:7.3} s  cpu {cpu:7.2} s  \
         {:.3e} p-st/s  {:.3e} p-st/CPU-s  bridges {}  pairs {}  builds {}",
        ps / wall,
        ps / cpu,
        sim.wetting().bridges().len(),
        sim.neighbours().pairs.len(),
        sim.neighbours().builds
    );
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let laws = args.first().map(String::as_str).unwrap_or("washino").to_string();
    let threads: Vec<usize> = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("1")
        .split(',')
        .map(|t| t.parse().expect("threads"))
        .collect();
    let steps: u64 = args.get(2).map(|s| s.parse().expect("steps")).unwrap_or(1000);
    let (spheres, domain) = packing();
    let contact = Composed {
        normal: LinearSpringDashpot::new(100.0, 1.0).expect("valid"),
        tangential: Coulomb::new(0.3, 2.0 / 7.0, 1.0).expect("valid"),
    };
    let settings = |threads| Settings {
        dt: 5e-9,
        skin: Some(0.1 * R),
        gravity: None,
        damping: None,
        walls: vec![],
        threads,
        energy: false,
    };
    let volume = 0.01 * 4.0 / 3.0 * std::f64::consts::PI * R * R * R;
    for law in laws.split(',') {
        for &t in &threads {
            let particles = Particles::new(&spheres).expect("valid");
            if law == "dry" {
                let sim =
                    Simulation::new(particles, domain, contact, NoCapillary, settings(t)).expect("scene");
                time(law, t, steps, sim);
                continue;
            }
            let kind: LawKind = law.parse().expect("law");
            let stage = CapillaryStage::new(
                AnyLaw::new(kind),
                CapillaryParams {
                    surface_tension: 0.072,
                    contact_angle: 0.0,
                    formation: Formation::Condensation { cutoff_ratio: 0.3 },
                    volume: VolumeRule::PerBridge(volume),
                    viscous_damping: 0.0,
                },
            )
            .expect("stage");
            let sim = Simulation::new(particles, domain, contact, stage, settings(t)).expect("scene");
            time(law, t, steps, sim);
        }
    }
}
