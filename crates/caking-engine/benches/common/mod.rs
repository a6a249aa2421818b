//! The engine benches' shared scene: a jittered simple cubic lattice at porosity 0.5.

use std::f64::consts::PI;

use caking_engine::{Domain, Sphere, Vec3};

/// `count` spheres per axis of radius `radius` [m] and density `density` [kg/m^3] on a simple
/// cubic lattice at porosity 0.5, each moved by a deterministic pseudo-random jitter (an LCG)
/// of up to 0.45 of the free space between neighbours, in a box periodic on every axis.
pub fn jittered_lattice(count: [usize; 3], radius: f64, density: f64) -> (Vec<Sphere>, Domain) {
    let a = radius * (4.0 * PI / (3.0 * 0.5)).cbrt();
    let mut state: u64 = 0x9E3779B97F4A7C15;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut spheres = Vec::new();
    for k in 0..count[2] {
        for j in 0..count[1] {
            for i in 0..count[0] {
                let c = Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * a
                    + Vec3::new(next(), next(), next()) * (0.9 * (a - 2.0 * radius));
                spheres.push(Sphere::at_rest(c, radius, density));
            }
        }
    }
    let max = Vec3::new(count[0] as f64 * a, count[1] as f64 * a, count[2] as f64 * a);
    (
        spheres,
        Domain::new(Vec3::ZERO, max, [true; 3]).expect("valid box"),
    )
}
