//! Bond-orientational order: the l = 6 spherical harmonics and Steinhardt's Q6 and q6.
//!
//! For a bond of unit direction `n`, `Y_6m(n)` (m = -6..6) are the spherical harmonics.
//! The global order parameter (Steinhardt, Nelson & Ronchetti, Phys. Rev. B 28, 784, 1983,
//! eqs. 1.2-1.3) averages them over all bonds,
//!
//! ```text
//! Q6 = sqrt( 4 pi / 13  sum_m |<Y_6m>_bonds|^2 )
//! ```
//!
//! and the local one `q6(i)` does the same over the bonds of sphere `i` only. Reference
//! values for perfect lattices with their nearest-neighbour bonds: simple cubic 0.35355,
//! BCC (8 bonds) 0.50918, HCP 0.48476, FCC 0.57452 (Steinhardt et al. 1983, table I;
//! Mickel et al., J. Chem. Phys. 138, 044501, 2013). An isotropic random set of `N_b` bonds
//! gives `Q6 ~ 1/sqrt(N_b)`.
//!
//! Crystal-like spheres are counted by the dot-product test of ten Wolde, Ruiz-Montero &
//! Frenkel (J. Chem. Phys. 104, 9932, 1996): the normalised local vectors `q6(i)` of two
//! bonded spheres are "connected" when their scalar product exceeds
//! [`CONNECTION_THRESHOLD`], and a sphere with at least [`CRYSTAL_CONNECTIONS`] connections
//! is crystal-like (threshold values as commonly used after ten Wolde et al.; a perfect FCC
//! or HCP lattice gives 1 and 12 connections, a random packing almost none).

use std::f64::consts::PI;

/// Number of stored `m >= 0` components; `m < 0` follow from `Y_l,-m = (-1)^m conj(Y_lm)`.
pub(crate) const M: usize = 7;

/// Scalar-product threshold above which two bonded spheres count as connected.
pub const CONNECTION_THRESHOLD: f64 = 0.7;
/// Connections at or above which a sphere counts as crystal-like.
pub const CRYSTAL_CONNECTIONS: usize = 7;

/// `Y_6m(n)` for m = 0..=6 as (re, im) pairs, for a unit vector `n`.
///
/// Uses `Y_lm = N_lm P~_l^m(z) (x + i y)^m`, where `P~_l^m` is the associated Legendre
/// function divided by `(1 - z^2)^(m/2)`, so no angles are computed. The Condon-Shortley
/// phase is included; it cancels in every quantity reported here.
pub(crate) fn y6(n: [f64; 3]) -> [[f64; 2]; M] {
    let (x, y, z) = (n[0], n[1], n[2]);
    let mut out = [[0.0; 2]; M];
    // (x + i y)^m
    let mut pow = [1.0f64, 0.0f64];
    for (m, slot) in out.iter_mut().enumerate() {
        // P~_m^m = (-1)^m (2m - 1)!!
        let mut pmm = 1.0;
        for k in 1..=m {
            pmm *= -((2 * k - 1) as f64);
        }
        let p = if m == 6 {
            pmm
        } else {
            // Upward recurrence in l: (l - m) P_l = (2l - 1) z P_{l-1} - (l + m - 1) P_{l-2}.
            let mut p_lm2 = pmm;
            let mut p_lm1 = z * (2 * m + 1) as f64 * pmm;
            for l in (m + 2)..=6 {
                let p_l = ((2 * l - 1) as f64 * z * p_lm1 - (l + m - 1) as f64 * p_lm2) / (l - m) as f64;
                p_lm2 = p_lm1;
                p_lm1 = p_l;
            }
            p_lm1
        };
        // N_6m = sqrt(13/(4 pi) (6 - m)!/(6 + m)!)
        let mut ratio = 1.0;
        for k in (6 - m + 1)..=(6 + m) {
            ratio /= k as f64;
        }
        let norm = (13.0 / (4.0 * PI) * ratio).sqrt();
        *slot = [norm * p * pow[0], norm * p * pow[1]];
        pow = [pow[0] * x - pow[1] * y, pow[0] * y + pow[1] * x];
    }
    out
}

/// `sum_{m=-6..6} |q_m|^2` from the stored `m >= 0` components.
pub(crate) fn norm2(q: &[[f64; 2]; M]) -> f64 {
    let mut s = q[0][0] * q[0][0] + q[0][1] * q[0][1];
    for c in &q[1..] {
        s += 2.0 * (c[0] * c[0] + c[1] * c[1]);
    }
    s
}

/// `sum_{m=-6..6} Re(a_m conj(b_m))` from the stored `m >= 0` components.
pub(crate) fn dot(a: &[[f64; 2]; M], b: &[[f64; 2]; M]) -> f64 {
    let mut s = a[0][0] * b[0][0] + a[0][1] * b[0][1];
    for m in 1..M {
        s += 2.0 * (a[m][0] * b[m][0] + a[m][1] * b[m][1]);
    }
    s
}

/// `sqrt(4 pi / 13 sum_m |q_m|^2)`: Q6 from averaged harmonics.
pub(crate) fn q6_of(q: &[[f64; 2]; M]) -> f64 {
    (4.0 * PI / 13.0 * norm2(q)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonics_obey_the_addition_theorem() {
        // sum_m |Y_6m(n)|^2 = 13 / (4 pi) for every unit vector (Unsöld's theorem).
        for n in [
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.6, 0.0, 0.8],
            [0.48, 0.6, 0.64],
            [-0.36, 0.48, -0.8],
        ] {
            let y = y6(n);
            assert!((norm2(&y) - 13.0 / (4.0 * PI)).abs() < 1e-12, "{n:?}");
            // A single bond is perfectly ordered: Q6 = 1.
            assert!((q6_of(&y) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn y60_is_the_legendre_polynomial() {
        // Y_60 = sqrt(13 / (4 pi)) P_6(z), P_6(z) = (231 z^6 - 315 z^4 + 105 z^2 - 5) / 16.
        let z: f64 = 0.3;
        let p6 = (231.0 * z.powi(6) - 315.0 * z.powi(4) + 105.0 * z * z - 5.0) / 16.0;
        let s = (1.0 - z * z).sqrt();
        let y = y6([s, 0.0, z]);
        assert!((y[0][0] - (13.0 / (4.0 * PI)).sqrt() * p6).abs() < 1e-14);
        assert_eq!(y[0][1], 0.0);
    }
}
