//! A cell list (linked-cell method) for O(N) neighbour search in a periodic or walled box.
//!
//! The box is cut into `n_k >= 1` cells per axis of side at least `range`, so every pair of
//! centres closer than `range` lies in the same or in adjacent cells (Allen & Tildesley,
//! *Computer Simulation of Liquids*, 2nd ed. 2017, section 5.3). Along a periodic axis the
//! neighbouring cells wrap around; the neighbour offsets are de-duplicated so that a box
//! only one or two cells wide still reports every pair exactly once. Particles are binned
//! by a counting sort that keeps index order, so the pair order is deterministic.

use crate::Domain;

/// Particles binned into cells of side at least a given range.
#[derive(Debug, Clone)]
pub(crate) struct CellGrid {
    /// Cells per axis.
    n: [usize; 3],
    /// Offsets of the first particle of each cell in `items` (length cells + 1).
    start: Vec<u32>,
    /// Particle indices, grouped by cell, ascending within a cell.
    items: Vec<u32>,
    /// Neighbour cell offsets along each axis, de-duplicated (values -1, 0, 1).
    offsets: [Vec<isize>; 3],
    periodic: [bool; 3],
}

impl CellGrid {
    /// Bins `centres` into cells of side at least `range` [m] (`range > 0`).
    pub(crate) fn build(domain: &Domain, centres: &[[f64; 3]], range: f64) -> Self {
        let l = domain.lengths();
        // At most 4 (2N)^(1/3) cells per axis: finer grids only cost memory.
        let cap = 4.0 * ((2 * centres.len().max(1)) as f64).cbrt().ceil();
        let mut n = [1usize; 3];
        let mut size = [0.0; 3];
        for k in 0..3 {
            let fit = (l[k] / range).floor().clamp(1.0, cap);
            n[k] = fit as usize;
            size[k] = l[k] / n[k] as f64;
        }
        let offsets = std::array::from_fn(|k| {
            if domain.boundary[k].is_periodic() {
                match n[k] {
                    1 => vec![0],
                    2 => vec![0, 1],
                    _ => vec![-1, 0, 1],
                }
            } else if n[k] == 1 {
                vec![0]
            } else {
                vec![-1, 0, 1]
            }
        });
        let cells = n[0] * n[1] * n[2];
        let cell_of = |p: &[f64; 3]| -> usize {
            let mut idx = [0usize; 3];
            for k in 0..3 {
                let c = ((p[k] - domain.min[k]) / size[k]).floor();
                idx[k] = if c.is_nan() {
                    0
                } else {
                    (c.max(0.0) as usize).min(n[k] - 1)
                };
            }
            (idx[2] * n[1] + idx[1]) * n[0] + idx[0]
        };
        let mut count = vec![0u32; cells + 1];
        let which: Vec<usize> = centres.iter().map(cell_of).collect();
        for &c in &which {
            count[c + 1] += 1;
        }
        for c in 0..cells {
            count[c + 1] += count[c];
        }
        let start = count.clone();
        let mut fill = count;
        let mut items = vec![0u32; centres.len()];
        for (i, &c) in which.iter().enumerate() {
            items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        CellGrid {
            n,
            start,
            items,
            offsets,
            periodic: domain.periodic(),
        }
    }

    /// Particle indices in cell order (a spatially coherent ordering).
    pub(crate) fn ordering(&self) -> &[u32] {
        &self.items
    }

    /// Calls `f(i, j)` once for every pair `i < j` in the same or adjacent cells.
    pub(crate) fn for_each_candidate_pair(&self, mut f: impl FnMut(usize, usize)) {
        let n = self.n;
        for cz in 0..n[2] {
            for cy in 0..n[1] {
                for cx in 0..n[0] {
                    let a = (cz * n[1] + cy) * n[0] + cx;
                    let (a0, a1) = (self.start[a] as usize, self.start[a + 1] as usize);
                    if a0 == a1 {
                        continue;
                    }
                    for &dz in &self.offsets[2] {
                        let Some(bz) = self.neighbour(cz, dz, 2) else {
                            continue;
                        };
                        for &dy in &self.offsets[1] {
                            let Some(by) = self.neighbour(cy, dy, 1) else {
                                continue;
                            };
                            for &dx in &self.offsets[0] {
                                let Some(bx) = self.neighbour(cx, dx, 0) else {
                                    continue;
                                };
                                let b = (bz * n[1] + by) * n[0] + bx;
                                let (b0, b1) = (self.start[b] as usize, self.start[b + 1] as usize);
                                for &i in &self.items[a0..a1] {
                                    for &j in &self.items[b0..b1] {
                                        if i < j {
                                            f(i as usize, j as usize);
                                        }
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
    }

    /// The neighbour cell index along axis `k`, wrapped on periodic axes, `None` past a wall.
    #[inline]
    fn neighbour(&self, c: usize, d: isize, k: usize) -> Option<usize> {
        let n = self.n[k] as isize;
        let b = c as isize + d;
        if self.periodic[k] {
            Some(b.rem_euclid(n) as usize)
        } else if (0..n).contains(&b) {
            Some(b as usize)
        } else {
            None
        }
    }
}
