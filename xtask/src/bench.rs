//! `cargo xtask bench [--peers] [--steps N] [--threads 1,2] [--repeat K] [--caking LIST]`: throughput of caking's engine on
//! the seed's REV, side by side with LIGGGHTS 3.8.0 and YADE 2023.02a on the same packing.
//!
//! One command, in order:
//! 1. the REV packing from caking-packing (10 000 spheres, R = 2.285 um, porosity 0.5,
//!    periodic in x, y, z, fixed seed), exported to CSV (caking), LIGGGHTS `read_data` (cgs)
//!    and YADE text, under `target/bench/`;
//! 2. caking's engine on it (a scene file, `target/bench/caking_<law>.toml`, loaded by
//!    caking-scene and run by its experiment runner, as `caking run` runs it): linear
//!    spring-dashpot, tangential spring with Coulomb limit, capillary bridges on every pair
//!    with gap <= 0.3 R (condensation) with LIGGGHTS's closed-form `washino` law, the seed's
//!    `toroidal` law, the exact `young-laplace` law and its `tabulated` form (every law
//!    prepared once per bridge, then one short evaluation per bridge per step), on 1 and 2
//!    threads; the floor (a hand-written lean step, one thread); two dry variants (no
//!    capillary stage; frictionless) to show where the time goes; and two one-thread copies
//!    of the toroidal run at once (`two-copies`), what two cores of the host give at that
//!    moment, against which a two-thread speed-up can be read;
//! 3. with `--peers`: the same scene in LIGGGHTS (1 rank and 2 MPI ranks, hooke/stiffness,
//!    tangential history, washino/capillary/viscous) and YADE (-j1, -j2, ViscElCapMat
//!    Willett_numeric; bridges there form only on contact, see [`peers`]);
//! 4. a table and `target/bench/peers.json` with every figure, the machine, the date and
//!    the commands.
//!
//! Only the stepping is timed: caking's `Experiment::run` of the scene's plain steps (setup,
//! neighbour build and bridge formation excluded), LIGGGHTS's own "Loop time of" line, YADE's wall time around
//! `O.run(steps, True)` after one warm-up step. The figure is particle-steps per second,
//! N_particles x steps / seconds. `--repeat K` runs everything K times and keeps the fastest
//! (the least disturbed on a shared machine; every time is recorded). Nothing here is committed as reference data: timings
//! depend on the machine and its load (the load average is recorded with every run).

mod caking;
mod floor;
mod peers;
mod report;

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde::Serialize;

/// The benchmark scene, in SI units; every code receives these numbers (converted to cgs
/// for LIGGGHTS).
#[derive(Debug, Clone, Serialize)]
pub struct BenchScene {
    /// Number of spheres.
    pub count: usize,
    /// Radius [m] (the seed's REV, physics.md section 1).
    pub radius: f64,
    /// Porosity [-].
    pub porosity: f64,
    /// Packing seed.
    pub seed: u64,
    /// Density [kg/m^3] (the seed's).
    pub density: f64,
    /// Normal stiffness K_n [N/m] (physics.md section 6: 100-1000 N/m).
    pub stiffness: f64,
    /// Normal damping ratio (1: the seed's critical damping, C_n = 2 sqrt(K_n m*)).
    pub damping_ratio: f64,
    /// Coulomb friction coefficient [-].
    pub friction: f64,
    /// K_t / K_n [-].
    pub tangential_stiffness_ratio: f64,
    /// Tangential damping ratio (C_t = 2 zeta_t sqrt(K_t m*)).
    pub tangential_damping_ratio: f64,
    /// Surface tension [N/m].
    pub surface_tension: f64,
    /// Condensation cut-off gap over R [-].
    pub cutoff_ratio: f64,
    /// Bridge volume over the particle volume [-].
    pub bridge_volume_fraction: f64,
    /// Time step [s].
    pub dt: f64,
    /// Steps timed.
    pub steps: u64,
    /// Verlet skin over R [-] (caking's default 0.1 R; the same skin is given to the peers).
    pub skin_ratio: f64,
}

impl Default for BenchScene {
    /// The seed's REV ([`caking_scene::seed::rev_tensile`], where its materials are
    /// defined) at the bench's size, packing seed, tangential numbers, liquid, step and skin.
    fn default() -> Self {
        let seed = caking_scene::seed::rev_tensile();
        let packing = seed
            .particles
            .packing
            .as_ref()
            .expect("the seed's REV is a generated packing");
        let capillary = seed.capillary.as_ref().expect("the seed's REV is wet");
        let given = "the seed's REV scene gives it";
        BenchScene {
            count: 10_000,
            radius: packing.radius.expect(given),
            porosity: packing.porosity,
            seed: 20_261_214,
            density: seed.particles.density,
            stiffness: seed.contact.stiffness.expect(given),
            damping_ratio: seed.contact.damping_ratio.expect(given),
            friction: seed.friction.as_ref().expect(given).coefficient,
            tangential_stiffness_ratio: 2.0 / 7.0,
            tangential_damping_ratio: 1.0,
            surface_tension: capillary.surface_tension.expect(given),
            cutoff_ratio: capillary.cutoff_ratio.expect(given),
            // V_b = 0.01 V_p: V_b^(1/3) = 0.347 R exceeds the 0.3 R cut-off, so that the
            // stateless washino law (bridge while s < V^(1/3)) keeps every bridge that the
            // condensation rule forms, in caking and in LIGGGHTS alike.
            bridge_volume_fraction: 0.01,
            dt: 5e-9,
            steps: 1000,
            skin_ratio: 0.1,
        }
    }
}

impl BenchScene {
    /// Mass of one sphere [kg].
    pub fn mass(&self) -> f64 {
        self.density * self.particle_volume()
    }
    /// Volume of one sphere [m^3].
    pub fn particle_volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }
    /// Reduced mass of a pair of equal spheres [kg].
    pub fn reduced_mass(&self) -> f64 {
        0.5 * self.mass()
    }
    /// Normal dashpot C_n = 2 zeta sqrt(K_n m*) [N s/m] (caking's LinearSpringDashpot).
    pub fn normal_damping(&self) -> f64 {
        2.0 * self.damping_ratio * (self.stiffness * self.reduced_mass()).sqrt()
    }
    /// Tangential stiffness K_t [N/m].
    pub fn tangential_stiffness(&self) -> f64 {
        self.tangential_stiffness_ratio * self.stiffness
    }
    /// Tangential dashpot C_t = 2 zeta_t sqrt(K_t m*) [N s/m] (caking's Coulomb).
    pub fn tangential_damping(&self) -> f64 {
        2.0 * self.tangential_damping_ratio * (self.tangential_stiffness() * self.reduced_mass()).sqrt()
    }
    /// Bridge volume [m^3].
    pub fn bridge_volume(&self) -> f64 {
        self.bridge_volume_fraction * self.particle_volume()
    }
    /// Skin [m].
    pub fn skin(&self) -> f64 {
        self.skin_ratio * self.radius
    }
}

/// One timed run of one code. A code fills what it measured and leaves the rest at `Default` (the rates and the CPU
/// share are derived by [`Measurement::finish`], the repeats by [`best_of`]).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Measurement {
    /// `caking`, `LIGGGHTS` or `YADE`.
    pub code: String,
    /// What was run (`washino`, `toroidal`, `dry`, `Willett_numeric`, ...).
    pub law: String,
    /// Threads (caking, YADE) or MPI ranks (LIGGGHTS).
    pub threads: usize,
    /// Steps timed.
    pub steps: u64,
    /// Particles.
    pub particles: usize,
    /// Seconds of stepping, by the code's own timer.
    pub seconds: f64,
    /// Particle-steps per second.
    pub particle_steps_per_s: f64,
    /// Wall time of the whole process or call, setup included [s].
    pub total_seconds: f64,
    /// CPU time [s], all threads: caking's stepping only; a peer's whole process (setup
    /// included: a few per cent for LIGGGHTS, the Python start-up and bridge formation for
    /// YADE), all ranks and threads.
    pub cpu_seconds: f64,
    /// `cpu_seconds` over the wall time it covers: the cores the run actually got (on a
    /// loaded machine below the thread count).
    pub cpu_share: f64,
    /// Particle-steps per CPU-second: on one thread, a rate that load disturbs less than
    /// the wall-clock one (it still includes cache and memory-bandwidth contention).
    pub particle_steps_per_cpu_s: f64,
    /// Bridges (or wet interactions) before the timed steps, where known.
    pub bridges_start: Option<usize>,
    /// Bridges after the timed steps, where known.
    pub bridges_end: Option<usize>,
    /// Other counts the code reports (pairs, contacts, neighbour builds), as text.
    pub detail: String,
    /// The command line.
    pub command: String,
    /// `/proc/loadavg` just before the run.
    pub load_before: String,
    /// `/proc/loadavg` just after the run.
    pub load_after: String,
    /// Seconds of every repetition (the figure above is the fastest).
    pub repeats: Vec<f64>,
}

/// Runs `f` `times` times and keeps the fastest run, recording every time: on a shared
/// machine the fastest of several runs is the one least disturbed by other load.
pub fn best_of(times: usize, mut f: impl FnMut() -> Result<Measurement>) -> Result<Measurement> {
    let mut best: Option<Measurement> = None;
    let mut all = Vec::new();
    for k in 0..times.max(1) {
        let m = f()?;
        if times > 1 {
            println!("    repetition {}/{times}: {:.3} s", k + 1, m.seconds);
        }
        all.push(m.seconds);
        if best.as_ref().is_none_or(|b| m.seconds < b.seconds) {
            best = Some(m);
        }
    }
    let mut m = best.expect("at least one run");
    m.repeats = all;
    Ok(m)
}

impl Measurement {
    /// Fills `particle_steps_per_s` from the other fields.
    pub fn finish(mut self) -> Self {
        let work = self.particles as f64 * self.steps as f64;
        self.particle_steps_per_s = work / self.seconds.max(1e-12);
        self.particle_steps_per_cpu_s = work / self.cpu_seconds.max(1e-12);
        let wall = if self.code == "caking" {
            self.seconds
        } else {
            self.total_seconds
        };
        self.cpu_share = self.cpu_seconds / wall.max(1e-12);
        self
    }
}

/// `/proc/loadavg`, trimmed (empty where unreadable).
pub fn loadavg() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// CPU time of this process so far (user + system, all threads) [s], from /proc/self/stat
/// (fields 14 and 15, in clock ticks of 1/100 s on Linux); 0 where unreadable.
pub fn process_cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // The command name (field 2) is in parentheses and may hold spaces: split after it.
    let Some(rest) = stat.rsplit_once(')').map(|(_, r)| r) else {
        return 0.0;
    };
    let f: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3, so utime (14) and stime (15) are at 11 and 12.
    let tick = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

/// The workspace root (the parent of `xtask/`).
fn workspace_root() -> Result<PathBuf> {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    Ok(here
        .parent()
        .context("xtask has no parent directory")?
        .to_path_buf())
}

/// caking's runs: the bridge laws (LIGGGHTS's closed form, the seed's toroidal law, the
/// exact Young-Laplace law and its table, each prepared once per bridge), the floor (a
/// hand-written lean step, [`floor`]), the dry variants (no capillary stage; also
/// frictionless) that show what each stage costs, and two one-thread copies of the
/// toroidal run at once ([`caking::run_two_copies`]: what two cores of the host give at
/// that moment, the ceiling of a two-thread speed-up).
const CAKING_RUNS: [&str; 8] = [
    "washino",
    "toroidal",
    "young-laplace",
    "tabulated",
    "floor",
    "dry",
    "dry-frictionless",
    "two-copies",
];

/// The law of the `two-copies` run: the seed's.
const TWO_COPIES_LAW: &str = "toroidal";

struct Options {
    peers: bool,
    steps: u64,
    threads: Vec<usize>,
    runs: Vec<String>,
    repeat: usize,
}

fn parse_args(args: &[String]) -> Result<Options> {
    let mut o = Options {
        peers: false,
        steps: BenchScene::default().steps,
        threads: vec![1, 2],
        runs: CAKING_RUNS.iter().map(|s| s.to_string()).collect(),
        repeat: 1,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--peers" => o.peers = true,
            "--steps" => {
                let v = it.next().context("--steps needs a number")?;
                o.steps = v.parse().with_context(|| format!("--steps: not a number: {v}"))?;
                if o.steps == 0 {
                    bail!("--steps must be at least 1");
                }
            }
            "--threads" => {
                let v = it.next().context("--threads needs a list such as 1,2")?;
                o.threads = v
                    .split(',')
                    .map(|t| t.trim().parse::<usize>())
                    .collect::<Result<_, _>>()
                    .with_context(|| format!("--threads: not a list of numbers: {v}"))?;
                if o.threads.is_empty() || o.threads.contains(&0) {
                    bail!("--threads: every count must be at least 1, got {v}");
                }
            }
            "--repeat" => {
                let v = it.next().context("--repeat needs a number")?;
                o.repeat = v.parse().with_context(|| format!("--repeat: not a number: {v}"))?;
                if o.repeat == 0 {
                    bail!("--repeat must be at least 1");
                }
            }
            "--caking" => {
                let v = it
                    .next()
                    .context("--caking needs a list such as washino,toroidal")?;
                o.runs = v.split(',').map(|s| s.trim().to_string()).collect();
                if let Some(bad) = o.runs.iter().find(|r| !CAKING_RUNS.contains(&r.as_str())) {
                    bail!("--caking: unknown run '{bad}'; known: {}", CAKING_RUNS.join(", "));
                }
            }
            "-h" | "--help" => {
                println!(
                    "usage: cargo xtask bench [--peers] [--steps N (default 1000)] [--threads 1,2] [--repeat K] [--caking washino,toroidal,young-laplace,tabulated,floor,dry,dry-frictionless,two-copies]\n\
                     Times caking on the seed's REV (10 000 spheres, bridges on every pair within 0.3 R) and, with\n\
                     --peers, LIGGGHTS 3.8.0 and YADE 2023.02a on the same packing; writes target/bench/peers.json."
                );
                std::process::exit(0);
            }
            other => bail!(
                "unknown argument '{other}'; usage: cargo xtask bench [--peers] [--steps N] [--threads 1,2] [--repeat K] [--caking LIST]"
            ),
        }
    }
    Ok(o)
}

/// Runs `cargo xtask bench [--peers]`.
pub fn main(args: &[String]) -> Result<()> {
    let opts = parse_args(args)?;
    let root = workspace_root()?;
    let out = root.join("target").join("bench");
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let scene = BenchScene {
        steps: opts.steps,
        ..BenchScene::default()
    };
    if opts.peers {
        peers::require_installed()?;
    }
    println!(
        "bench: machine {} ({} cores), load {}",
        report::cpu_model(),
        report::nproc(),
        loadavg()
    );

    // 1. Packing and exports.
    let files = caking::make_packing(&scene, &out)?;

    // 2. caking.
    let mut runs: Vec<Measurement> = Vec::new();
    let mut plan: Vec<(&str, usize)> = Vec::new();
    for law in &opts.runs {
        if law.starts_with("dry") || law == "floor" {
            // The dry variants only show the cost of the stages, the floor is one core's:
            // one thread.
            plan.push((law, 1));
        } else if law == "two-copies" {
            // Two one-thread copies at once.
            plan.push((law, 2));
        } else {
            for &t in &opts.threads {
                plan.push((law, t));
            }
        }
    }
    for (k, (law, threads)) in plan.iter().enumerate() {
        println!(
            "[caking {}/{}] {law}, {threads} thread(s), {} steps ...",
            k + 1,
            plan.len(),
            scene.steps
        );
        let m = if *law == "floor" {
            best_of(opts.repeat, || floor::run(&scene, &files))?
        } else if *law == "two-copies" {
            best_of(opts.repeat, || {
                caking::run_two_copies(&scene, &out, &files, TWO_COPIES_LAW)
            })?
        } else {
            best_of(opts.repeat, || caking::run(&scene, &out, &files, law, *threads))?
        };
        println!(
            "    {:.3} s, {:.3e} particle-steps/s ({}), load {}",
            m.seconds, m.particle_steps_per_s, m.detail, m.load_after
        );
        runs.push(m);
    }

    // 3. Peers.
    let mut notes: Vec<String> = vec![caking::NOTE.to_string(), floor::NOTE.to_string()];
    if opts.peers {
        let (peer_runs, peer_notes) =
            peers::run_all(&root, &scene, &out, &files, &opts.threads, opts.repeat)?;
        runs.extend(peer_runs);
        notes.extend(peer_notes);
    } else {
        notes.push("peers not run (add --peers; they need `apt-get install -y liggghts yade`)".into());
    }

    // 4. Report.
    report::print_table(&runs);
    let path = out.join("peers.json");
    report::write_json(&path, &scene, &files, &runs, &notes, args)?;
    println!("wrote {}", path.display());
    for n in &notes {
        println!("note: {n}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bench's published figures were measured on the seed's REV materials (seed section
    /// 3.2, physics.md section 6: R = 2.285 um, porosity 0.5, rho = 1500 kg/m^3, K_n = 100
    /// N/m at critical damping, mu = 0.3, water, condensation within 0.3 R); they are read
    /// from the shipped scene, and a change there shows here.
    #[test]
    fn the_bench_scene_has_the_seeds_materials() {
        let b = BenchScene::default();
        assert_eq!(
            [b.radius, b.porosity, b.density, b.stiffness, b.damping_ratio],
            [2.285e-6, 0.5, 1500.0, 100.0, 1.0]
        );
        assert_eq!([b.friction, b.surface_tension, b.cutoff_ratio], [0.3, 0.072, 0.3]);
    }
}
