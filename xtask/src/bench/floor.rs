//! The floor figure of the benchmark: the leanest step of the same REV, written by hand,
//! which the engine should reach with friction and rebuilds and then beat.
//!
//! Structure of arrays (x, y, z apart), a fixed pair list (every pair with gap <= 0.3 R at
//! the start, found once, never rebuilt), a linear spring-dashpot in contact and LIGGGHTS's
//! washino bridge force (caking-capillary's closed form, called with the bridge's fixed
//! inputs as loop constants) on every pair below its rupture gap, no friction, forces
//! summed straight into the particle arrays, velocity Verlet, one thread. It is what the
//! engine's step costs without its generality: no candidate-pair list with a skin, no
//! tangential history, no separate bridge store, no per-particle gather.

use std::time::Instant;

use anyhow::{anyhow, Result};
use caking_capillary::closed_form::washino_force;
use caking_capillary::rupture;
use caking_packing::Packing;

use super::caking::PackingFiles;
use super::{loadavg, BenchScene, Measurement};

/// What the floor run is, for the report's notes.
pub const NOTE: &str = "floor: a hand-written single-thread step of the same REV (structure of arrays, \
    fixed pair list of the pairs within 0.3 R, linear spring-dashpot, washino bridge force, no friction, \
    no neighbour rebuild, forces summed straight into the particle arrays): the rate the engine should reach \
    with friction and rebuilds, then beat";

/// Runs the floor step on the packing for the scene's number of steps.
pub fn run(scene: &BenchScene, files: &PackingFiles) -> Result<Measurement> {
    let packing = Packing::read_csv(&files.csv).map_err(|e| anyhow!("{e}"))?;
    let n = packing.len();
    let (lo, hi) = (files.box_min, files.box_max);
    let len = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
    let (x, y, z): (Vec<f64>, Vec<f64>, Vec<f64>) = (
        packing.centres().iter().map(|c| c[0]).collect(),
        packing.centres().iter().map(|c| c[1]).collect(),
        packing.centres().iter().map(|c| c[2]).collect(),
    );
    let r = scene.radius;
    // The fixed pair list: every pair with gap <= cut-off (brute force, once).
    let cutoff = scene.cutoff_ratio * r;
    let mut pi: Vec<u32> = Vec::new();
    let mut pj: Vec<u32> = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let dx = image(x[j] - x[i], len[0]);
            let dy = image(y[j] - y[i], len[1]);
            let dz = image(z[j] - z[i], len[2]);
            let reach = 2.0 * r + cutoff;
            if dx * dx + dy * dy + dz * dz <= reach * reach {
                pi.push(i as u32);
                pj.push(j as u32);
            }
        }
    }
    let volume = scene.bridge_volume();
    let rupture = rupture::lian(volume, 0.0);
    let mut lean = Lean {
        len,
        radius: r,
        stiffness: scene.stiffness,
        damping: scene.normal_damping(),
        volume,
        rupture,
        surface_tension: scene.surface_tension,
        pi,
        pj,
        v: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
        f: [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
        x: [x, y, z],
    };
    let (inv_m, dt) = (1.0 / scene.mass(), scene.dt);
    lean.forces();
    let load_before = loadavg();
    let cpu = super::process_cpu_seconds();
    let t = Instant::now();
    for _ in 0..scene.steps {
        for a in 0..3 {
            let (x, v, f) = (&mut lean.x[a], &mut lean.v[a], &lean.f[a]);
            for p in 0..n {
                v[p] += 0.5 * dt * f[p] * inv_m;
                x[p] += v[p] * dt;
            }
        }
        lean.forces();
        for a in 0..3 {
            let (v, f) = (&mut lean.v[a], &lean.f[a]);
            for p in 0..n {
                v[p] += 0.5 * dt * f[p] * inv_m;
            }
        }
    }
    let seconds = t.elapsed().as_secs_f64();
    let cpu_seconds = super::process_cpu_seconds() - cpu;
    let ke: f64 = lean.v.iter().flatten().map(|v| v * v).sum();
    if !ke.is_finite() {
        return Err(anyhow!("floor: the lean step blew up (kinetic energy {ke})"));
    }
    Ok(Measurement {
        code: "floor".into(),
        law: "washino-lean".into(),
        threads: 1,
        steps: scene.steps,
        particles: n,
        seconds,
        total_seconds: seconds,
        cpu_seconds,
        bridges_start: Some(lean.pi.len()),
        bridges_end: None,
        detail: format!(
            "fixed pairs {} (gap <= {} R), rupture gap {:.3} R",
            lean.pi.len(),
            scene.cutoff_ratio,
            rupture / r
        ),
        command: "xtask bench floor loop (xtask/src/bench/floor.rs)".into(),
        load_before,
        load_after: loadavg(),
        ..Measurement::default()
    }
    .finish())
}

/// Minimum image of `d` on a periodic axis of length `l`.
#[inline(always)]
fn image(d: f64, l: f64) -> f64 {
    d - l * (d / l).round()
}

/// The state of the lean step, structure of arrays (x, y, z apart).
struct Lean {
    len: [f64; 3],
    radius: f64,
    stiffness: f64,
    damping: f64,
    volume: f64,
    rupture: f64,
    surface_tension: f64,
    pi: Vec<u32>,
    pj: Vec<u32>,
    x: [Vec<f64>; 3],
    v: [Vec<f64>; 3],
    f: [Vec<f64>; 3],
}

impl Lean {
    /// Every pair's spring-dashpot and bridge force, summed straight into `f`.
    fn forces(&mut self) {
        for f in &mut self.f {
            f.iter_mut().for_each(|v| *v = 0.0);
        }
        let [x, y, z] = &self.x;
        let [vx, vy, vz] = &self.v;
        let [fx, fy, fz] = &mut self.f;
        let (r, len) = (self.radius, self.len);
        for (&i, &j) in self.pi.iter().zip(&self.pj) {
            let (i, j) = (i as usize, j as usize);
            let dx = image(x[j] - x[i], len[0]);
            let dy = image(y[j] - y[i], len[1]);
            let dz = image(z[j] - z[i], len[2]);
            let dist = (dx * dx + dy * dy + dz * dz).sqrt();
            let inv = 1.0 / dist;
            let (nx, ny, nz) = (dx * inv, dy * inv, dz * inv);
            let gap = dist - 2.0 * r;
            // Attraction along +n on i.
            let mut f = 0.0;
            if gap < 0.0 {
                let vn = (vx[i] - vx[j]) * nx + (vy[i] - vy[j]) * ny + (vz[i] - vz[j]) * nz;
                f -= self.stiffness * (-gap) + self.damping * vn;
            }
            if gap < self.rupture {
                f += washino_force(r, r, gap.max(0.0), self.volume, 0.0, self.surface_tension);
            }
            fx[i] += f * nx;
            fy[i] += f * ny;
            fz[i] += f * nz;
            fx[j] -= f * nx;
            fy[j] -= f * ny;
            fz[j] -= f * nz;
        }
    }
}
