//! Packing statistics: porosity, coordination, gap histogram, fabric tensor and Q6.
//!
//! Gaps are surface-to-surface distances `s = d - r_i - r_j` (physics.md section 1), with
//! the minimum-image separation `d` along periodic axes. A pair's gap is compared with
//! `c R`, where `R = 2 r_i r_j / (r_i + r_j)` is the pair's effective radius (physics.md
//! section 1; `R` is the radius for equal spheres), so "gap <= 0.3 R" is the seed's bridge
//! cut-off `2h* <= 0.3`. Overlaps are reported as a fraction of the smaller radius.
//!
//! For each *shell* (the contacts, and the pairs with `s <= c R` for each requested `c`):
//!
//! - coordination `z = 2 N_pairs / N` (Rumpf's `k`);
//! - fabric tensor `F = <n n>` over the pair directions (Satake 1982; Oda 1982), its
//!   eigenvalues, and its anisotropy `a = 3 max_k |lambda_k - 1/3|`, the largest relative
//!   deviation of an eigenvalue from the isotropic 1/3 (`a = 0.05` is "within 5 %");
//! - bond-orientational order: Steinhardt's global Q6, the mean local q6, and the fraction of
//!   crystal-like spheres (see [`crate::order`]).

use crate::cells::CellGrid;
use crate::order::{self, M};
use crate::{Packing, PackingError};

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct StatsOptions {
    /// A pair is in contact when its gap is at most this fraction of `R` (default 1e-3, the
    /// generator's overlap bound, so that touching pairs count whatever their rounding).
    pub contact_tolerance: f64,
    /// Gap cut-offs `c`: a shell of the pairs with `s <= c R` for each (default `[0.3]`).
    pub gap_cutoffs: Vec<f64>,
    /// Upper end of the gap histogram, as a fraction of `R` (default 0.5).
    pub histogram_max: f64,
    /// Number of histogram bins (default 50).
    pub histogram_bins: usize,
}

impl Default for StatsOptions {
    fn default() -> Self {
        StatsOptions {
            contact_tolerance: 1e-3,
            gap_cutoffs: vec![0.3],
            histogram_max: 0.5,
            histogram_bins: 50,
        }
    }
}

/// Largest cut-off `c` accepted (the pair search reaches `(2 + c) r_max`).
pub const MAX_GAP_CUTOFF: f64 = 2.0;

/// Fabric tensor of a set of pair directions.
#[derive(Debug, Clone, PartialEq)]
pub struct Fabric {
    /// `F_ij = <n_i n_j>` [-], trace 1.
    pub tensor: [[f64; 3]; 3],
    /// Eigenvalues of `F`, descending [-].
    pub eigenvalues: [f64; 3],
    /// `3 max_k |lambda_k - 1/3|` [-]: 0 for isotropic directions, 2 for all along one axis.
    pub anisotropy: f64,
}

/// Bond-orientational order of a set of bonds.
#[derive(Debug, Clone, PartialEq)]
pub struct BondOrder {
    /// Steinhardt's global Q6 over all bonds [-].
    pub q6_global: f64,
    /// Mean of the local q6 over the spheres that have at least one bond [-].
    pub q6_local_mean: f64,
    /// Fraction of all spheres that are crystal-like (ten Wolde et al. 1996) [-].
    pub crystalline_fraction: f64,
}

/// Statistics of one shell of pairs.
#[derive(Debug, Clone, PartialEq)]
pub struct Shell {
    /// The shell holds the pairs with `gap <= cutoff * R` [-].
    pub cutoff: f64,
    /// Number of pairs.
    pub pairs: usize,
    /// Mean number of partners per sphere, `2 pairs / N` [-].
    pub coordination: f64,
    /// Fraction of spheres with no partner in the shell [-].
    pub isolated_fraction: f64,
    /// Fabric tensor; `None` when the shell is empty.
    pub fabric: Option<Fabric>,
    /// Bond order; `None` when the shell is empty.
    pub order: Option<BondOrder>,
}

/// Histogram of pair gaps `s / R` over `[0, max)`.
#[derive(Debug, Clone, PartialEq)]
pub struct GapHistogram {
    /// Bin width, as a fraction of `R` [-].
    pub bin_width: f64,
    /// Pair counts per bin; bin `k` holds `k w <= s/R < (k + 1) w`.
    pub counts: Vec<usize>,
    /// Pairs that overlap (`s < 0`), not in any bin.
    pub overlapping: usize,
}

/// Everything measured on a packing.
#[derive(Debug, Clone, PartialEq)]
pub struct Statistics {
    /// Number of spheres.
    pub count: usize,
    /// Porosity from the box and the radii [-].
    pub porosity: f64,
    /// Box volume [m^3].
    pub box_volume: f64,
    /// Mean radius [m].
    pub mean_radius: f64,
    /// Smallest and largest radius [m].
    pub radius_range: [f64; 2],
    /// Largest overlap, fraction of the smaller radius of its pair (0 if none) [-].
    pub max_overlap: f64,
    /// Contacts: pairs with `gap <= contact_tolerance * R`.
    pub contacts: Shell,
    /// One shell per requested gap cut-off, in the order given.
    pub shells: Vec<Shell>,
    /// Gap histogram.
    pub gap_histogram: GapHistogram,
}

struct Bond {
    i: u32,
    j: u32,
    /// Gap over the effective radius.
    gap: f64,
    n: [f64; 3],
}

/// Enumerates every pair whose gap is at most `c_max R`, with minimum images.
fn bonds(packing: &Packing, c_max: f64) -> Result<(Vec<Bond>, f64), PackingError> {
    let domain = packing.domain();
    let (x, r) = (packing.centres(), packing.radii());
    let r_max = r.iter().fold(0.0f64, |a, &b| a.max(b));
    let range = (2.0 + c_max.max(0.0)) * r_max;
    crate::packing::check_range(domain, range)?;
    let grid = CellGrid::build(domain, x, range);
    let mut out = Vec::new();
    let mut worst = 0.0f64;
    grid.for_each_candidate_pair(|i, j| {
        let d = domain.separation(x[i], x[j]);
        let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        let sum = r[i] + r[j];
        let reff = 2.0 * r[i] * r[j] / sum;
        let reach = sum + c_max * reff;
        if d2 > reach * reach {
            return;
        }
        let dist = d2.sqrt();
        let gap = dist - sum;
        if gap < 0.0 {
            worst = worst.max(-gap / r[i].min(r[j]));
        }
        let n = if dist > 0.0 {
            [d[0] / dist, d[1] / dist, d[2] / dist]
        } else {
            [1.0, 0.0, 0.0]
        };
        out.push(Bond {
            i: i as u32,
            j: j as u32,
            gap: gap / reff,
            n,
        });
    });
    // Deterministic order independent of the cell layout.
    out.sort_unstable_by_key(|b| (b.i, b.j));
    Ok((out, worst))
}

/// Largest overlap of a packing, as a fraction of the smaller radius of its pair (0 if none).
pub fn max_overlap(packing: &Packing) -> Result<f64, PackingError> {
    Ok(bonds(packing, 0.0)?.1)
}

/// Measures a packing.
pub fn statistics(packing: &Packing, options: &StatsOptions) -> Result<Statistics, PackingError> {
    let finite_nonneg = |name: &'static str, v: f64| {
        if v.is_finite() && (0.0..=MAX_GAP_CUTOFF).contains(&v) {
            Ok(())
        } else {
            Err(PackingError::invalid(
                name,
                v,
                format!("must be in [0, {MAX_GAP_CUTOFF}] (a fraction of R)"),
            ))
        }
    };
    finite_nonneg("contact tolerance", options.contact_tolerance)?;
    for &c in &options.gap_cutoffs {
        finite_nonneg("gap cutoff", c)?;
    }
    finite_nonneg("histogram max", options.histogram_max)?;
    if options.histogram_max <= 0.0 {
        return Err(PackingError::invalid(
            "histogram max",
            options.histogram_max,
            "must be > 0",
        ));
    }
    if options.histogram_bins == 0 || options.histogram_bins > 100_000 {
        return Err(PackingError::invalid(
            "histogram bins",
            options.histogram_bins,
            "must be in 1..=100000",
        ));
    }
    let c_max = options
        .gap_cutoffs
        .iter()
        .copied()
        .fold(options.contact_tolerance.max(options.histogram_max), f64::max);
    let (all, worst) = bonds(packing, c_max)?;

    let bin_width = options.histogram_max / options.histogram_bins as f64;
    let mut counts = vec![0usize; options.histogram_bins];
    let mut overlapping = 0;
    for b in &all {
        if b.gap < 0.0 {
            overlapping += 1;
        } else {
            let k = (b.gap / bin_width).floor() as usize;
            if k < counts.len() {
                counts[k] += 1;
            }
        }
    }
    let n = packing.len();
    let r = packing.radii();
    Ok(Statistics {
        count: n,
        porosity: packing.porosity(),
        box_volume: packing.domain().volume(),
        mean_radius: packing.mean_radius(),
        radius_range: [
            r.iter().fold(f64::INFINITY, |a, &b| a.min(b)),
            r.iter().fold(0.0, |a: f64, &b| a.max(b)),
        ],
        max_overlap: worst,
        contacts: shell(&all, n, options.contact_tolerance),
        shells: options.gap_cutoffs.iter().map(|&c| shell(&all, n, c)).collect(),
        gap_histogram: GapHistogram {
            bin_width,
            counts,
            overlapping,
        },
    })
}

fn shell(all: &[Bond], n: usize, cutoff: f64) -> Shell {
    let mut pairs = 0usize;
    let mut fabric = [[0.0; 3]; 3];
    let mut degree = vec![0u32; n];
    let mut local = vec![[[0.0; 2]; M]; n];
    let mut global = [[0.0; 2]; M];
    let mut members = Vec::new();
    for b in all.iter().filter(|b| b.gap <= cutoff) {
        pairs += 1;
        for a in 0..3 {
            for c in 0..3 {
                fabric[a][c] += b.n[a] * b.n[c];
            }
        }
        // Y_6m(-n) = Y_6m(n) (l even): one evaluation serves both ends of the bond.
        let y = order::y6(b.n);
        for i in [b.i as usize, b.j as usize] {
            degree[i] += 1;
            for m in 0..M {
                local[i][m][0] += y[m][0];
                local[i][m][1] += y[m][1];
            }
        }
        for m in 0..M {
            global[m][0] += y[m][0];
            global[m][1] += y[m][1];
        }
        members.push((b.i, b.j));
    }
    let isolated = degree.iter().filter(|&&d| d == 0).count();
    let coordination = 2.0 * pairs as f64 / n as f64;
    let isolated_fraction = isolated as f64 / n as f64;
    if pairs == 0 {
        return Shell {
            cutoff,
            pairs,
            coordination,
            isolated_fraction,
            fabric: None,
            order: None,
        };
    }
    let inv = 1.0 / pairs as f64;
    for row in fabric.iter_mut() {
        for v in row.iter_mut() {
            *v *= inv;
        }
    }
    let eigenvalues = symmetric_eigenvalues(&fabric);
    let trace = fabric[0][0] + fabric[1][1] + fabric[2][2];
    let anisotropy = eigenvalues
        .iter()
        .map(|l| (l - trace / 3.0).abs())
        .fold(0.0, f64::max)
        * 3.0
        / trace;
    for g in global.iter_mut() {
        g[0] *= inv;
        g[1] *= inv;
    }
    // Local q6 and normalised local vectors.
    let mut q6_sum = 0.0;
    let mut bonded = 0usize;
    for (q, &d) in local.iter_mut().zip(&degree) {
        if d == 0 {
            continue;
        }
        for c in q.iter_mut() {
            c[0] /= d as f64;
            c[1] /= d as f64;
        }
        q6_sum += order::q6_of(q);
        bonded += 1;
        let norm = order::norm2(q).sqrt();
        if norm > 0.0 {
            for c in q.iter_mut() {
                c[0] /= norm;
                c[1] /= norm;
            }
        }
    }
    let mut connections = vec![0u32; n];
    for &(i, j) in &members {
        let (i, j) = (i as usize, j as usize);
        if order::dot(&local[i], &local[j]) > order::CONNECTION_THRESHOLD {
            connections[i] += 1;
            connections[j] += 1;
        }
    }
    let crystalline = connections
        .iter()
        .filter(|&&c| c as usize >= order::CRYSTAL_CONNECTIONS)
        .count();
    Shell {
        cutoff,
        pairs,
        coordination,
        isolated_fraction,
        fabric: Some(Fabric {
            tensor: fabric,
            eigenvalues,
            anisotropy,
        }),
        order: Some(BondOrder {
            q6_global: order::q6_of(&global),
            q6_local_mean: q6_sum / bonded as f64,
            crystalline_fraction: crystalline as f64 / n as f64,
        }),
    }
}

/// Eigenvalues of a symmetric 3x3 matrix, descending, by the trigonometric closed form
/// (Smith, Commun. ACM 4, 168, 1961).
pub(crate) fn symmetric_eigenvalues(a: &[[f64; 3]; 3]) -> [f64; 3] {
    let p1 = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
    let p2 = (a[0][0] - q).powi(2) + (a[1][1] - q).powi(2) + (a[2][2] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    if p == 0.0 {
        return [q; 3];
    }
    let mut b = *a;
    for (k, row) in b.iter_mut().enumerate() {
        for v in row.iter_mut() {
            *v /= p;
        }
        row[k] -= q / p;
    }
    let det = b[0][0] * (b[1][1] * b[2][2] - b[1][2] * b[2][1])
        - b[0][1] * (b[1][0] * b[2][2] - b[1][2] * b[2][0])
        + b[0][2] * (b[1][0] * b[2][1] - b[1][1] * b[2][0]);
    let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
    let l1 = q + 2.0 * p * phi.cos();
    let l3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
    [l1, 3.0 * q - l1 - l3, l3]
}

#[cfg(test)]
mod tests {
    use super::symmetric_eigenvalues;

    #[test]
    fn eigenvalues_of_a_rotated_diagonal_matrix() {
        // R diag(0.5, 0.3, 0.2) R^T with R a rotation by 30 degrees about z.
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let a = [
            [0.5 * c * c + 0.3 * s * s, (0.5 - 0.3) * c * s, 0.0],
            [(0.5 - 0.3) * c * s, 0.5 * s * s + 0.3 * c * c, 0.0],
            [0.0, 0.0, 0.2],
        ];
        let l = symmetric_eigenvalues(&a);
        for (got, want) in l.iter().zip([0.5, 0.3, 0.2]) {
            assert!((got - want).abs() < 1e-14, "{l:?}");
        }
        assert_eq!(
            symmetric_eigenvalues(&[
                [1.0 / 3.0, 0.0, 0.0],
                [0.0, 1.0 / 3.0, 0.0],
                [0.0, 0.0, 1.0 / 3.0]
            ]),
            [1.0 / 3.0; 3]
        );
    }
}
