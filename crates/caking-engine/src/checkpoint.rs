//! Versioned checkpoints: the full dynamic state (particles, walls, bridges, contact
//! histories) as text with round-trip floats, and restart from one.
//!
//! Format version 1 (line-oriented, whitespace-separated):
//! `caking-checkpoint 1` / `step S time T` / `particles N` then N lines
//! `x y z vx vy vz wx wy wz fx fy fz tx ty tz` (the step's forces and torques: velocity
//! Verlet's next half kick uses them, and recomputing them would add a second tangential
//! increment) / `walls W` then W lines `px py pz` / `bridges B released V`
//! then B lines `i j volume rupture_gap hint` / `histories H L` then H lines `i j h_1..h_L`.
//! A restart rebuilds the same scene (same particles, stages, walls) and then
//! [`Simulation::restore`]s the state; the run then continues with the same bits as an
//! uninterrupted one (tested). The energy account is not saved.

use std::fmt::Write as _;

use crate::capillary::{Bridge, Wetting};
use crate::contact::{ContactLaw, TorqueArm};
use crate::error::EngineError;
use crate::neighbours::carry_over;
use crate::sim::Simulation;
use crate::vec3::Vec3;

/// The format version this engine writes and reads.
pub const CHECKPOINT_VERSION: u32 = 1;

/// A contact history that can be written as floats.
pub trait HistoryIo: Sized {
    /// Number of floats.
    const LEN: usize;
    /// Appends the floats.
    fn push_to(&self, out: &mut Vec<f64>);
    /// Reads from exactly `LEN` floats.
    fn read_from(v: &[f64]) -> Self;
}

impl HistoryIo for () {
    const LEN: usize = 0;
    fn push_to(&self, _: &mut Vec<f64>) {}
    fn read_from(_: &[f64]) -> Self {}
}

impl HistoryIo for Vec3 {
    const LEN: usize = 3;
    fn push_to(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&[self.x, self.y, self.z]);
    }
    fn read_from(v: &[f64]) -> Self {
        Vec3::new(v[0], v[1], v[2])
    }
}

fn bad(line: usize, what: &str) -> EngineError {
    EngineError::InvalidSetup(format!("checkpoint line {line}: {what}"))
}

impl<C: ContactLaw, W: Wetting> Simulation<C, W>
where
    C::History: HistoryIo,
{
    /// The current state as checkpoint text.
    pub fn checkpoint(&self) -> String {
        let p = &self.particles;
        let mut s = String::with_capacity(200 * p.len());
        let _ = writeln!(s, "caking-checkpoint {CHECKPOINT_VERSION}");
        let _ = writeln!(s, "step {} time {:e}", self.step, self.time);
        let _ = writeln!(s, "particles {}", p.len());
        for i in 0..p.len() {
            for v in [
                p.position[i],
                p.velocity[i],
                p.angular_velocity[i],
                p.force[i],
                p.torque[i],
            ] {
                let _ = write!(s, "{:e} {:e} {:e} ", v.x, v.y, v.z);
            }
            s.push('\n');
        }
        let _ = writeln!(s, "walls {}", self.walls.len());
        for w in &self.walls {
            let _ = writeln!(s, "{:e} {:e} {:e}", w.point.x, w.point.y, w.point.z);
        }
        let bridges = self.wetting.bridges();
        let _ = writeln!(
            s,
            "bridges {} released {:e}",
            bridges.len(),
            self.wetting.released_liquid()
        );
        for b in bridges {
            let _ = writeln!(
                s,
                "{} {} {:e} {:e} {:e}",
                b.i, b.j, b.volume, b.rupture_gap, b.hint
            );
        }
        let live: Vec<usize> = (0..self.history.len())
            .filter(|&k| self.history[k] != C::History::default())
            .collect();
        let _ = writeln!(s, "histories {} {}", live.len(), C::History::LEN);
        let mut buf = Vec::new();
        for k in live {
            let (i, j) = self.neighbours.pairs[k];
            buf.clear();
            self.history[k].push_to(&mut buf);
            let _ = write!(s, "{i} {j}");
            for x in &buf {
                let _ = write!(s, " {x:e}");
            }
            s.push('\n');
        }
        s
    }

    /// Replaces the dynamic state with a checkpoint's (the simulation must have been built
    /// from the same scene: same particle and wall counts). The per-pair and per-bridge
    /// force buffers are zero until the next step (observables that read them, the stress
    /// and contact counts, are complete again after one step).
    pub fn restore(&mut self, text: &str) -> Result<(), EngineError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(k, l)| (k + 1, l.split_whitespace().collect::<Vec<_>>()));
        let mut next = |what: &str| lines.next().ok_or_else(|| bad(0, &format!("ends before {what}")));
        let num = |line: usize, w: &str| -> Result<f64, EngineError> {
            w.parse::<f64>()
                .map_err(|_| bad(line, &format!("'{w}' is not a number")))
        };
        let int = |line: usize, w: &str| -> Result<usize, EngineError> {
            w.parse::<usize>()
                .map_err(|_| bad(line, &format!("'{w}' is not a count")))
        };
        let (l, head) = next("the header")?;
        if head.len() != 2 || head[0] != "caking-checkpoint" {
            return Err(bad(l, "not a caking checkpoint"));
        }
        if int(l, head[1])? != CHECKPOINT_VERSION as usize {
            return Err(bad(
                l,
                &format!("version {} (this engine reads {CHECKPOINT_VERSION})", head[1]),
            ));
        }
        let (l, st) = next("the step line")?;
        if st.len() != 4 {
            return Err(bad(l, "expected 'step S time T'"));
        }
        let step = int(l, st[1])? as u64;
        let time = num(l, st[3])?;
        let (l, pl) = next("particles")?;
        let n = int(l, pl.get(1).copied().unwrap_or(""))?;
        if n != self.particles.len() {
            return Err(bad(
                l,
                &format!("{n} particles, the scene has {}", self.particles.len()),
            ));
        }
        for i in 0..n {
            let (l, v) = next("a particle line")?;
            if v.len() != 15 {
                return Err(bad(l, "expected 15 numbers"));
            }
            let f: Vec<f64> = v.iter().map(|w| num(l, w)).collect::<Result<_, _>>()?;
            // A hand-edited position outside a periodic box is wrapped, as at construction.
            self.particles.position[i] = self.domain.wrap(Vec3::new(f[0], f[1], f[2]));
            self.particles.velocity[i] = Vec3::new(f[3], f[4], f[5]);
            self.particles.angular_velocity[i] = Vec3::new(f[6], f[7], f[8]);
            self.particles.force[i] = Vec3::new(f[9], f[10], f[11]);
            // A law without torques never writes them (the step keeps them zero).
            self.particles.torque[i] = if <C::Arm as TorqueArm>::ON {
                Vec3::new(f[12], f[13], f[14])
            } else {
                Vec3::ZERO
            };
        }
        let (l, wl) = next("walls")?;
        let nw = int(l, wl.get(1).copied().unwrap_or(""))?;
        if nw != self.walls.len() {
            return Err(bad(l, &format!("{nw} walls, the scene has {}", self.walls.len())));
        }
        for w in 0..nw {
            let (l, v) = next("a wall line")?;
            if v.len() != 3 {
                return Err(bad(l, "expected 3 numbers"));
            }
            self.walls[w].point = Vec3::new(num(l, v[0])?, num(l, v[1])?, num(l, v[2])?);
        }
        let (l, bl) = next("bridges")?;
        if bl.len() != 4 {
            return Err(bad(l, "expected 'bridges B released V'"));
        }
        let nb = int(l, bl[1])?;
        let released = num(l, bl[3])?;
        let mut bridges = Vec::with_capacity(nb);
        for _ in 0..nb {
            let (l, v) = next("a bridge line")?;
            if v.len() != 5 {
                return Err(bad(l, "expected 'i j volume rupture_gap hint'"));
            }
            let (i, j) = (int(l, v[0])?, int(l, v[1])?);
            if i >= j || j >= n {
                return Err(bad(l, "bridge ids must satisfy i < j < particles"));
            }
            bridges.push(Bridge {
                i: i as u32,
                j: j as u32,
                volume: num(l, v[2])?,
                rupture_gap: num(l, v[3])?,
                hint: num(l, v[4])?,
            });
        }
        let (l, hl) = next("histories")?;
        if hl.len() != 3 || int(l, hl[2])? != C::History::LEN {
            return Err(bad(l, &format!("expected 'histories H {}'", C::History::LEN)));
        }
        let nh = int(l, hl[1])?;
        let mut pairs = Vec::with_capacity(nh);
        let mut hist = Vec::with_capacity(nh);
        for _ in 0..nh {
            let (l, v) = next("a history line")?;
            if v.len() != 2 + C::History::LEN {
                return Err(bad(l, "wrong number of history values"));
            }
            pairs.push((int(l, v[0])? as u32, int(l, v[1])? as u32));
            let f: Vec<f64> = v[2..].iter().map(|w| num(l, w)).collect::<Result<_, _>>()?;
            hist.push(C::History::read_from(&f));
        }
        if !pairs.windows(2).all(|w| w[0] < w[1]) {
            return Err(bad(0, "history pairs must be sorted"));
        }
        self.wetting.restore(bridges, released, self.particles.len())?;
        self.step = step;
        self.time = time;
        self.neighbours.build(
            &self.exec,
            &self.domain,
            &self.particles.position,
            &self.particles.radius,
            self.wetting.last_pairs(),
        );
        self.history = carry_over(&pairs, &hist, &self.neighbours.pairs);
        self.pair_force.clear();
        self.pair_force
            .resize(self.neighbours.pairs.len(), Default::default());
        Ok(())
    }
}
