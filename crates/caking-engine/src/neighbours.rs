//! Pair search: a cell list builds a Verlet list of candidate pairs, rebuilt only when some
//! particle has moved more than half the skin since the last build.
//!
//! A pair (i < j) is listed when |x_j - x_i| < R_i + R_j + range + skin, where `range` is
//! the largest interaction gap any enabled stage reports (contact: 0; capillary
//! condensation: its cut-off). The list is sorted by (i, j); a per-particle adjacency
//! (CSR) lets forces be summed per particle in a fixed order (determinism).

use crate::domain::Domain;
use crate::exec::Exec;
use crate::vec3::Vec3;

/// Per-particle incidence lists of a pair list: for particle `p`, entries
/// `entries[start[p]..start[p + 1]]`, each `2 * pair + side` (side 0: p is the pair's i).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Adjacency {
    /// Offsets, length n + 1.
    pub start: Vec<u32>,
    /// Entries.
    pub entries: Vec<u32>,
}

impl Adjacency {
    /// Builds the incidence of `pairs` over `n` particles (entries in pair order).
    pub fn build(n: usize, pairs: &[(u32, u32)]) -> Self {
        let mut count = vec![0u32; n + 1];
        for &(i, j) in pairs {
            count[i as usize + 1] += 1;
            count[j as usize + 1] += 1;
        }
        for p in 0..n {
            count[p + 1] += count[p];
        }
        let start = count.clone();
        let mut fill = count;
        let mut entries = vec![0u32; 2 * pairs.len()];
        for (k, &(i, j)) in pairs.iter().enumerate() {
            entries[fill[i as usize] as usize] = 2 * k as u32;
            fill[i as usize] += 1;
            entries[fill[j as usize] as usize] = 2 * k as u32 + 1;
            fill[j as usize] += 1;
        }
        Adjacency { start, entries }
    }

    /// The entries of particle `p`.
    #[inline]
    pub fn of(&self, p: usize) -> &[u32] {
        &self.entries[self.start[p] as usize..self.start[p + 1] as usize]
    }
}

/// The Verlet list.
#[derive(Debug, Clone)]
pub struct NeighbourList {
    /// Interaction gap beyond contact that stages need [m].
    pub range: f64,
    /// Verlet skin [m].
    pub skin: f64,
    /// Candidate pairs, i < j, sorted.
    pub pairs: Vec<(u32, u32)>,
    /// Incidence of `pairs`.
    pub adjacency: Adjacency,
    reference: Vec<Vec3>,
    /// Number of builds so far.
    pub builds: u64,
}

impl NeighbourList {
    /// An empty list for `range` and `skin` [m]; call [`NeighbourList::build`] next.
    pub fn new(range: f64, skin: f64) -> Self {
        NeighbourList {
            range,
            skin,
            pairs: Vec::new(),
            adjacency: Adjacency::default(),
            reference: Vec::new(),
            builds: 0,
        }
    }

    /// Whether some particle moved more than skin/2 since the last build.
    pub fn needs_rebuild(&self, exec: &Exec, domain: &Domain, positions: &[Vec3]) -> bool {
        if self.reference.len() != positions.len() {
            return true;
        }
        let limit2 = 0.25 * self.skin * self.skin;
        let reference = &self.reference;
        exec.any(positions.len(), |i| {
            domain.min_image(positions[i] - reference[i]).norm2() > limit2
        })
    }

    /// Builds the list with a cell grid.
    pub fn build(&mut self, exec: &Exec, domain: &Domain, positions: &[Vec3], radius: &[f64]) {
        let n = positions.len();
        let r_max = radius.iter().copied().fold(0.0, f64::max);
        let extra = self.range + self.skin;
        let cell_min = 2.0 * r_max + extra;
        let len = domain.lengths();
        let mut dims = [1usize; 3];
        for a in 0..3 {
            dims[a] = ((len[a] / cell_min).floor() as usize).clamp(1, 1 << 10);
        }
        let cell_of = |p: Vec3| -> [usize; 3] {
            let mut c = [0usize; 3];
            for a in 0..3 {
                let f = (p[a] - domain.min[a]) / len[a] * dims[a] as f64;
                c[a] = (f.floor().max(0.0) as usize).min(dims[a] - 1);
            }
            c
        };
        let ncell = dims[0] * dims[1] * dims[2];
        let flat = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
        // Counting sort of particles into cells.
        let cells: Vec<usize> = positions.iter().map(|&p| flat(cell_of(p))).collect();
        let mut start = vec![0usize; ncell + 1];
        for &c in &cells {
            start[c + 1] += 1;
        }
        for c in 0..ncell {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut members = vec![0u32; n];
        for (i, &c) in cells.iter().enumerate() {
            members[fill[c]] = i as u32;
            fill[c] += 1;
        }
        // Neighbour cells (deduplicated: a periodic axis with fewer than 3 cells would list
        // a cell twice).
        let neighbour_cells = |c: [usize; 3]| -> Vec<usize> {
            let mut out = Vec::with_capacity(27);
            for dz in -1i64..=1 {
                for dy in -1i64..=1 {
                    for dx in -1i64..=1 {
                        let d = [dx, dy, dz];
                        let mut cc = [0usize; 3];
                        let mut ok = true;
                        for a in 0..3 {
                            let v = c[a] as i64 + d[a];
                            let m = dims[a] as i64;
                            if v < 0 || v >= m {
                                if domain.periodic[a] {
                                    cc[a] = v.rem_euclid(m) as usize;
                                } else {
                                    ok = false;
                                }
                            } else {
                                cc[a] = v as usize;
                            }
                        }
                        if ok {
                            out.push(flat(cc));
                        }
                    }
                }
            }
            out.sort_unstable();
            out.dedup();
            out
        };
        let per_particle: Vec<Vec<u32>> = exec.map(n, |i| {
            let pi = positions[i];
            let ri = radius[i];
            let mut found = Vec::new();
            for c in neighbour_cells(cell_of(pi)) {
                for &j in &members[start[c]..start[c + 1]] {
                    if (j as usize) <= i {
                        continue;
                    }
                    let reach = ri + radius[j as usize] + extra;
                    if domain.min_image(positions[j as usize] - pi).norm2() < reach * reach {
                        found.push(j);
                    }
                }
            }
            found.sort_unstable();
            found
        });
        self.pairs.clear();
        for (i, js) in per_particle.iter().enumerate() {
            self.pairs.extend(js.iter().map(|&j| (i as u32, j)));
        }
        self.adjacency = Adjacency::build(n, &self.pairs);
        self.reference.clear();
        self.reference.extend_from_slice(positions);
        self.builds += 1;
    }
}

/// Carries per-pair values from an old sorted pair list to a new one (new pairs get the
/// default). Both lists must be sorted by (i, j).
pub fn carry_over<H: Copy + Default>(
    old_pairs: &[(u32, u32)],
    old: &[H],
    new_pairs: &[(u32, u32)],
) -> Vec<H> {
    let mut out = Vec::with_capacity(new_pairs.len());
    let mut k = 0;
    for p in new_pairs {
        while k < old_pairs.len() && old_pairs[k] < *p {
            k += 1;
        }
        if k < old_pairs.len() && old_pairs[k] == *p {
            out.push(old[k]);
        } else {
            out.push(H::default());
        }
    }
    out
}
