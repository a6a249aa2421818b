//! Measurements of a simulation state, and the text of the CSV series they go to; callers
//! write that text with the one atomic writer, `caking_atomic::write` (VTK snapshots:
//! [`crate::vtk`]).

use std::fmt::Write as _;

use crate::capillary::Wetting;
use crate::contact::{ContactLaw, PairGeometry};
use crate::sim::Simulation;
use crate::vec3::Vec3;

/// The scalar and tensor measurements of one state.
#[derive(Debug, Clone, PartialEq)]
pub struct Observables {
    /// Step number.
    pub step: u64,
    /// Time [s].
    pub time: f64,
    /// Kinetic energy of the free particles (translation + rotation) [J].
    pub kinetic_energy: f64,
    /// Elastic energy stored in the contacts [J].
    pub elastic_energy: f64,
    /// Number of touching pairs.
    pub contacts: usize,
    /// Number of live bridges.
    pub bridges: usize,
    /// Liquid held in live bridges [m^3].
    pub liquid_in_bridges: f64,
    /// Liquid released by ruptured bridges [m^3].
    pub liquid_released: f64,
    /// Love-Weber stress tensor, tension positive [Pa]:
    /// sigma_ab = -(1/V) sum_pairs f_a l_b, f the force on j from i (contact + bridge),
    /// l = x_j - x_i (minimum image), V the box volume (Love 1927; Weber 1966).
    pub stress: [[f64; 3]; 3],
    /// Force of the particles on each wall [N].
    pub wall_forces: Vec<Vec3>,
    /// Work of the capillary forces since the start [J] (NaN unless energy tracking is on).
    pub work_capillary: f64,
    /// Work of gravity since the start [J] (NaN unless energy tracking is on).
    pub work_gravity: f64,
    /// Energy dissipated since the start, E_0 + W_capillary + W_gravity - KE - E_elastic
    /// [J] (NaN unless energy tracking is on; without walls and kinematic groups, whose
    /// work is not counted).
    pub dissipated: f64,
}

impl<C: ContactLaw, W: Wetting> Simulation<C, W> {
    /// Measures the current state (from the forces of the last step).
    pub fn observe(&self) -> Observables {
        let p = &self.particles;
        let mut stress = [[0.0; 3]; 3];
        let mut elastic = 0.0;
        let mut contacts = 0;
        let mut add = |f_on_j: Vec3, l: Vec3| {
            for a in 0..3 {
                for b in 0..3 {
                    stress[a][b] -= f_on_j[a] * l[b];
                }
            }
        };
        for (k, &(i, j)) in self.neighbours.pairs.iter().enumerate() {
            let pf = &self.pair_force[k];
            if !pf.touching() {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            let l = self.domain.min_image(p.position[j] - p.position[i]);
            add(-pf.force, l);
            let dist = l.norm();
            let (ri, rj) = (p.radius[i], p.radius[j]);
            if ri + rj <= dist {
                continue; // a force at a distance (van der Waals): no contact
            }
            contacts += 1;
            let g = PairGeometry {
                normal: l / dist,
                overlap: ri + rj - dist,
                relative_velocity: Vec3::ZERO,
                reduced_mass: p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]),
                reduced_radius: ri * rj / (ri + rj),
            };
            elastic += self.contact.energy(&g, &self.history[k]);
        }
        let bridges = self.wetting.bridges();
        for (b, e) in bridges.iter().zip(self.wetting.evaluations()) {
            let (i, j) = (b.i as usize, b.j as usize);
            let l = self.domain.min_image(p.position[j] - p.position[i]);
            add(-e.force, l);
        }
        let v = self.domain.volume();
        for row in &mut stress {
            for x in row.iter_mut() {
                *x /= v;
            }
        }
        Observables {
            step: self.step,
            time: self.time,
            kinetic_energy: p.kinetic_energy(),
            elastic_energy: elastic,
            contacts,
            bridges: bridges.len(),
            liquid_in_bridges: bridges.iter().fold(0.0, |s, b| s + b.volume),
            liquid_released: self.wetting.released_liquid(),
            stress,
            wall_forces: self.wall_force.clone(),
            work_capillary: self.energy_account().map_or(f64::NAN, |a| a.work_capillary),
            work_gravity: self.energy_account().map_or(f64::NAN, |a| a.work_gravity),
            dissipated: self.energy_account().map_or(f64::NAN, |a| {
                a.initial + a.work_capillary + a.work_gravity - p.kinetic_energy() - elastic
            }),
        }
    }
}

/// The CSV header of [`csv_row`]: every column named with its unit (`_s`, `_j`, `_m3`,
/// `_pa`, `_n`; counts and the phase's kind have none), after the step and the phase.
pub fn csv_header(walls: usize) -> String {
    let mut s = String::from(
        "step,phase,time_s,kinetic_energy_j,elastic_energy_j,contacts,bridges,liquid_in_bridges_m3,\
         liquid_released_m3,stress_xx_pa,stress_yy_pa,stress_zz_pa,stress_xy_pa,stress_xz_pa,stress_yz_pa,\
         work_capillary_j,work_gravity_j,dissipated_j",
    );
    for w in 0..walls {
        let _ = write!(s, ",wall{w}_fx_n,wall{w}_fy_n,wall{w}_fz_n");
    }
    s
}

/// One CSV row of observables (full precision) in the phase of kind `phase`. Quantities the
/// run does not track (the energy columns without energy tracking, NaN in [`Observables`])
/// are left empty rather than written as NaN.
pub fn csv_row(o: &Observables, phase: &str) -> String {
    let st = &o.stress;
    let mut s = format!("{},{phase}", o.step);
    let values = [
        o.time,
        o.kinetic_energy,
        o.elastic_energy,
        f64::NAN,
        f64::NAN,
        o.liquid_in_bridges,
        o.liquid_released,
        st[0][0],
        st[1][1],
        st[2][2],
        st[0][1],
        st[0][2],
        st[1][2],
        o.work_capillary,
        o.work_gravity,
        o.dissipated,
    ];
    for (k, v) in values.iter().enumerate() {
        match k {
            3 => {
                let _ = write!(s, ",{}", o.contacts);
            }
            4 => {
                let _ = write!(s, ",{}", o.bridges);
            }
            _ if v.is_nan() => s.push(','),
            _ => {
                let _ = write!(s, ",{v:e}");
            }
        }
    }
    for f in &o.wall_forces {
        let _ = write!(s, ",{:e},{:e},{:e}", f.x, f.y, f.z);
    }
    s
}
