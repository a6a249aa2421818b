//! The cell grid of a neighbour build: particles sorted into cells at least the largest
//! reach plus the skin long, each cell's table of the cells around it, and the search of a
//! particle's partners in them.

use crate::domain::Domain;
use crate::vec3::Vec3;

/// The cell grid of one build, in the form the pair search reads.
pub(super) struct Stencil<'a> {
    pub(super) members: &'a [u32],
    pub(super) start: &'a [u32],
    pub(super) around: &'a [u32],
    pub(super) cell: &'a [u32],
    pub(super) sorted: &'a [(Vec3, f64)],
    pub(super) extra: f64,
}

impl Stencil<'_> {
    /// Appends to `out` the pairs (i, j), j > i, of particle i (at `pi`, radius `ri`) with
    /// the particles of the cells around its own within reach, cell by cell; `sep(x_j -
    /// x_i, e)` is the separation of a partner found through entry `e` of the table.
    #[inline(always)]
    pub(super) fn collect<S: Fn(Vec3, usize) -> Vec3>(
        &self,
        i: usize,
        pi: Vec3,
        ri: f64,
        out: &mut Vec<(u32, u32)>,
        sep: S,
    ) {
        let c = self.cell[i] as usize;
        for (s, &cc) in self.around[27 * c..27 * c + 27].iter().enumerate() {
            if cc == u32::MAX {
                break;
            }
            let cc = cc as usize;
            let (lo, hi) = (self.start[cc] as usize, self.start[cc + 1] as usize);
            // Members of a cell are in increasing index order.
            for (&j, &(pj, rj)) in self.members[lo..hi].iter().zip(&self.sorted[lo..hi]) {
                if j as usize <= i {
                    continue;
                }
                let reach = ri + rj + self.extra;
                if sep(pj - pi, 27 * c + s).norm2() < reach * reach {
                    out.push((i as u32, j));
                }
            }
        }
    }
}

/// The flat index of the cell of a particle at `p` in a grid of `dims` cells, `scale`
/// cells per metre, over `domain`, clamped to the grid.
#[inline(always)]
pub(super) fn cell_index(dims: [usize; 3], scale: [f64; 3], domain: &Domain, p: Vec3) -> usize {
    let mut c = [0usize; 3];
    for a in 0..3 {
        let f = (p[a] - domain.min[a]) * scale[a];
        // `as` truncates towards zero (= floor for f >= 0) and saturates (NaN -> 0).
        c[a] = if f > 0.0 { (f as usize).min(dims[a] - 1) } else { 0 };
    }
    (c[2] * dims[1] + c[1]) * dims[0] + c[0]
}

/// Reused storage of the cell grid.
#[derive(Debug, Clone, Default)]
pub(super) struct Grid {
    pub(super) cell: Vec<u32>,
    pub(super) start: Vec<u32>,
    pub(super) fill: Vec<u32>,
    pub(super) members: Vec<u32>,
    pub(super) around: Vec<u32>,
    /// Per entry of `around`, the periods w (-1, 0 or 1 per axis) its offset crosses, as
    /// (w_x + 1) + 3 (w_y + 1) + 9 (w_z + 1): the image of that cell's particles next to
    /// the cell is x + w L.
    pub(super) around_wrap: Vec<u8>,
    /// The cell counts and periodic axes `around` was made for.
    pub(super) around_for: Option<([usize; 3], [bool; 3])>,
    pub(super) sorted: Vec<(Vec3, f64)>,
    /// Cells along each axis.
    pub(super) dims: [usize; 3],
    /// Cells per metre along each axis.
    pub(super) scale: [f64; 3],
    /// Cell length along each axis [m].
    pub(super) side: [f64; 3],
    /// The largest radius at the build [m].
    pub(super) r_max: f64,
}

impl Grid {
    /// The cell of a particle at `p` ([`cell_index`]).
    #[inline(always)]
    pub(super) fn cell_of(&self, domain: &Domain, p: Vec3) -> usize {
        cell_index(self.dims, self.scale, domain, p)
    }

    /// Whether every cell is at least 2 R_max + `extra` long along every axis of more than
    /// two cells (so the cells around a particle's hold every particle within that), and
    /// the grid has been built.
    pub(super) fn covers_reach(&self, extra: f64) -> bool {
        let need = 2.0 * self.r_max + extra;
        !self.around.is_empty() && (0..3).all(|a| self.dims[a] <= 2 || self.side[a] >= need)
    }

    /// Makes `around`, the neighbour cells of every cell of a grid of `dims` cells
    /// (wrapping along the `periodic` axes), deduplicated (a periodic axis with fewer than
    /// 3 cells would list a cell twice) and padded with u32::MAX to 27; kept while the grid
    /// stays the same (in a fixed box, every build).
    pub(super) fn refresh_around(&mut self, dims: [usize; 3], periodic: [bool; 3]) {
        if self.around_for == Some((dims, periodic)) {
            return;
        }
        let flat = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
        let ncell = dims[0] * dims[1] * dims[2];
        self.around.clear();
        self.around.resize(27 * ncell, u32::MAX);
        self.around_wrap.clear();
        self.around_wrap.resize(27 * ncell, 13);
        for cz in 0..dims[2] {
            for cy in 0..dims[1] {
                for cx in 0..dims[0] {
                    let c = [cx, cy, cz];
                    let mut row: Vec<(u32, u8)> = Vec::with_capacity(27);
                    for dz in -1i64..=1 {
                        for dy in -1i64..=1 {
                            for dx in -1i64..=1 {
                                let d = [dx, dy, dz];
                                let mut cc = [0usize; 3];
                                let mut wrap = [0i8; 3];
                                let mut ok = true;
                                for a in 0..3 {
                                    let v = c[a] as i64 + d[a];
                                    let m = dims[a] as i64;
                                    if v < 0 || v >= m {
                                        if periodic[a] {
                                            cc[a] = v.rem_euclid(m) as usize;
                                            // Below the first cell: the image of the last
                                            // cell's particles is one period down.
                                            wrap[a] = if v < 0 { -1 } else { 1 };
                                        } else {
                                            ok = false;
                                        }
                                    } else {
                                        cc[a] = v as usize;
                                    }
                                }
                                if ok {
                                    let code = (wrap[0] + 1) + 3 * (wrap[1] + 1) + 9 * (wrap[2] + 1);
                                    row.push((flat(cc) as u32, code as u8));
                                }
                            }
                        }
                    }
                    // Sorted by cell and deduplicated (a periodic axis of fewer than 3 cells
                    // reaches a cell by two offsets; such a grid takes the minimum image, so
                    // the offset kept does not matter).
                    row.sort_unstable_by_key(|e| e.0);
                    row.dedup_by_key(|e| e.0);
                    let base = 27 * flat(c);
                    for (k, &(cell, wrap)) in row.iter().enumerate() {
                        self.around[base + k] = cell;
                        self.around_wrap[base + k] = wrap;
                    }
                }
            }
        }
        self.around_for = Some((dims, periodic));
    }
}
