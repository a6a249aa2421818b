//! Pair search: a cell list builds a Verlet list of candidate pairs, rebuilt only when some
//! particle has moved more than half the skin since the last build.
//!
//! A pair (i < j) is listed when |x_j - x_i| < R_i + R_j + range + skin, where `range` is
//! the largest interaction gap any enabled stage reports (contact: 0; capillary
//! condensation: its cut-off) while bridges are still to form across gaps, and only the
//! contact law's reach after ([`NeighbourList::narrow`]); and every pair a build is asked
//! to keep (the live liquid bridges, which may stretch beyond that reach before they
//! rupture), so that each bridge is one of the candidate pairs and its force is summed
//! with the pair's contact force. The
//! list is sorted by (i, j); a per-particle adjacency (CSR) lets forces be summed per
//! particle in a fixed order (determinism).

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
        let mut a = Adjacency::default();
        a.rebuild(n, pairs);
        a
    }

    /// As [`Adjacency::build`], reusing this adjacency's storage.
    pub fn rebuild(&mut self, n: usize, pairs: &[(u32, u32)]) {
        let start = &mut self.start;
        start.clear();
        start.resize(n + 1, 0);
        for &(i, j) in pairs {
            start[i as usize + 1] += 1;
            start[j as usize + 1] += 1;
        }
        for p in 0..n {
            start[p + 1] += start[p];
        }
        // Fill from the back of each range, walking the pairs backwards, so that entries
        // end in pair order without a second offset array.
        self.entries.clear();
        self.entries.resize(2 * pairs.len(), 0);
        let mut end: Vec<u32> = Vec::new();
        end.extend_from_slice(&start[1..]);
        for (k, &(i, j)) in pairs.iter().enumerate().rev() {
            end[j as usize] -= 1;
            self.entries[end[j as usize] as usize] = 2 * k as u32 + 1;
            end[i as usize] -= 1;
            self.entries[end[i as usize] as usize] = 2 * k as u32;
        }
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
    /// Interaction gap beyond contact that stages need [m]: the widest a build may list.
    pub range: f64,
    /// The gap beyond contact the builds list pairs within now [m]: `range` while some
    /// stage is still to form bridges across gaps, then only what the step's forces reach
    /// ([`NeighbourList::narrow`]).
    build_range: f64,
    /// Verlet skin [m].
    pub skin: f64,
    /// Candidate pairs, i < j, sorted.
    pub pairs: Vec<(u32, u32)>,
    /// Incidence of `pairs`.
    pub adjacency: Adjacency,
    reference: Vec<Vec3>,
    /// Number of builds so far.
    pub builds: u64,
    previous: Vec<(u32, u32)>,
    chunks: Vec<Vec<(u32, u32)>>,
    merged: Vec<(u32, u32)>,
    grid: Grid,
}

impl NeighbourList {
    /// An empty list for `range` and `skin` [m]; call [`NeighbourList::build`] next.
    pub fn new(range: f64, skin: f64) -> Self {
        NeighbourList {
            range,
            build_range: range,
            skin,
            pairs: Vec::new(),
            adjacency: Adjacency::default(),
            reference: Vec::new(),
            builds: 0,
            previous: Vec::new(),
            chunks: Vec::new(),
            merged: Vec::new(),
            grid: Grid::default(),
        }
    }

    /// Lists, from the next build on, only the pairs within `reach` [m] beyond contact (at
    /// most [`NeighbourList::range`]) and the pairs the builds are asked to keep. For a
    /// capillary stage whose bridges formed at the start: the pairs across the gaps they
    /// formed in carry no force without a bridge, so the step need not visit them. The list
    /// in place stays valid (it holds more pairs than the step needs).
    pub fn narrow(&mut self, reach: f64) {
        self.build_range = reach.min(self.range);
    }

    /// Lists every pair within [`NeighbourList::range`] again, from a build that the next
    /// step (or force computation) makes: before bridges are formed across gaps anew.
    pub fn widen(&mut self) {
        if self.build_range < self.range {
            self.build_range = self.range;
            self.reference.clear();
        }
    }

    /// The gap beyond contact within which the builds list pairs now [m].
    pub fn build_range(&self) -> f64 {
        self.build_range
    }

    /// Whether particle `i`, now at `x`, moved more than skin/2 since the last build (false
    /// when the list has no reference for it: see [`NeighbourList::has_reference_for`]).
    #[inline(always)]
    pub fn moved_far(&self, domain: &Domain, i: usize, x: Vec3) -> bool {
        match self.reference.get(i) {
            Some(&r) => domain.min_image(x - r).norm2() > 0.25 * self.skin * self.skin,
            None => false,
        }
    }

    /// Whether the last build had `n` particles (else a rebuild is due).
    pub fn has_reference_for(&self, n: usize) -> bool {
        self.reference.len() == n
    }

    /// Whether some particle moved more than skin/2 since the last build.
    pub fn needs_rebuild(&self, exec: &Exec, domain: &Domain, positions: &[Vec3]) -> bool {
        if !self.has_reference_for(positions.len()) {
            return true;
        }
        exec.any(
            positions.len(),
            #[inline(always)]
            |i| self.moved_far(domain, i, positions[i]),
        )
    }

    /// Builds the list with a cell grid. Allocation-free once warm: the cell arrays, the
    /// per-chunk pair buffers, the pair list and its adjacency reuse their storage, and the
    /// previous pair list is kept ([`NeighbourList::previous_pairs`]) for carrying
    /// per-pair state over.
    ///
    /// Each particle i collects its partners j > i from the 27 cells around its own (the
    /// cell's neighbour table is made once per build), sorts them, and writes them in i
    /// order into the buffer of the contiguous chunk of particles it belongs to; the
    /// chunks are concatenated in order, so the list is the same whatever the threads.
    /// The pairs of `keep` (sorted by (i, j), i < j) are listed whatever their distance.
    pub fn build(
        &mut self,
        exec: &Exec,
        domain: &Domain,
        positions: &[Vec3],
        radius: &[f64],
        keep: &[(u32, u32)],
    ) {
        let n = positions.len();
        let r_max = radius.iter().copied().fold(0.0, f64::max);
        let extra = self.build_range + self.skin;
        let cell_min = 2.0 * r_max + extra;
        let len = domain.lengths();
        let mut dims = [1usize; 3];
        for a in 0..3 {
            dims[a] = ((len[a] / cell_min).floor() as usize).clamp(1, 1 << 10);
        }
        let scale = [
            dims[0] as f64 / len[0],
            dims[1] as f64 / len[1],
            dims[2] as f64 / len[2],
        ];
        let cell_of = |p: Vec3| -> [usize; 3] {
            let mut c = [0usize; 3];
            for a in 0..3 {
                let f = (p[a] - domain.min[a]) * scale[a];
                // `as` truncates towards zero (= floor for f >= 0) and saturates (NaN -> 0).
                c[a] = if f > 0.0 { (f as usize).min(dims[a] - 1) } else { 0 };
            }
            c
        };
        let ncell = dims[0] * dims[1] * dims[2];
        let flat = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
        let g = &mut self.grid;
        // Counting sort of particles into cells.
        g.cell.clear();
        g.cell.extend(positions.iter().map(|&p| flat(cell_of(p)) as u32));
        g.start.clear();
        g.start.resize(ncell + 1, 0);
        for &c in &g.cell {
            g.start[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            g.start[c + 1] += g.start[c];
        }
        g.fill.clear();
        g.fill.extend_from_slice(&g.start[..ncell]);
        g.members.clear();
        g.members.resize(n, 0);
        for (i, &c) in g.cell.iter().enumerate() {
            let slot = &mut g.fill[c as usize];
            g.members[*slot as usize] = i as u32;
            *slot += 1;
        }
        let periodic = [0, 1, 2].map(|a| domain.boundary[a].is_periodic());
        g.refresh_around(dims, periodic);
        // Positions and radii in cell order, so that a cell's candidates are read from
        // contiguous memory.
        g.sorted.clear();
        g.sorted.extend(
            g.members
                .iter()
                .map(|&j| (positions[j as usize], radius[j as usize])),
        );
        // Along a periodic axis of at least 3 cells, a neighbour cell is reached across the
        // boundary by one stencil offset only, so the image of a partner within reach is
        // the one that offset gives: its separation is x_j - x_i plus that offset's period,
        // the bits of `Domain::min_image` for every pair within reach (which the cell
        // length bounds by a third of the period), without its comparisons. With fewer
        // cells the table lists a cell for two offsets, so the minimum image is taken.
        let by_offset = (0..3).all(|a| !periodic[a] || dims[a] >= 3);
        // The 27 offsets' period shifts, indexed by `around_wrap`.
        let mut shift = [Vec3::ZERO; 27];
        for (code, sh) in shift.iter_mut().enumerate() {
            let w = [code % 3, code / 3 % 3, code / 9].map(|x| x as f64 - 1.0);
            *sh = Vec3::new(w[0] * len[0], w[1] * len[1], w[2] * len[2]);
        }
        let wrap = &g.around_wrap;
        let stencil = Stencil {
            members: &g.members,
            start: &g.start,
            around: &g.around,
            cell: &g.cell,
            sorted: &g.sorted,
            extra,
        };
        exec.fill_chunks(n, &mut self.chunks, |range, out| {
            for i in range {
                let first = out.len();
                if by_offset {
                    stencil.collect(i, positions[i], radius[i], out, |d, e| {
                        d + shift[wrap[e] as usize]
                    });
                } else {
                    stencil.collect(i, positions[i], radius[i], out, |d, _| domain.min_image(d));
                }
                out[first..].sort_unstable_by_key(|p| p.1);
            }
        });
        std::mem::swap(&mut self.pairs, &mut self.previous);
        self.pairs.clear();
        for chunk in &self.chunks {
            self.pairs.extend_from_slice(chunk);
        }
        union_into(&mut self.pairs, keep, &mut self.merged);
        self.adjacency.rebuild(n, &self.pairs);
        self.reference.clear();
        self.reference.extend_from_slice(positions);
        self.builds += 1;
    }

    /// The pair list before the last build (sorted by (i, j); empty before the second
    /// build), for carrying per-pair state over with [`carry_over_into`].
    pub fn previous_pairs(&self) -> &[(u32, u32)] {
        &self.previous
    }
}

/// Adds to the sorted `pairs` the pairs of the sorted `keep` it lacks, keeping it sorted:
/// a merge through `scratch` (whose storage is reused from build to build), since after a
/// [`NeighbourList::narrow`] many bridges stretch beyond the search reach.
fn union_into(pairs: &mut Vec<(u32, u32)>, keep: &[(u32, u32)], scratch: &mut Vec<(u32, u32)>) {
    scratch.clear();
    scratch.reserve(pairs.len() + keep.len());
    let (mut a, mut b) = (0, 0);
    while a < pairs.len() && b < keep.len() {
        let (x, y) = (pairs[a], keep[b]);
        scratch.push(x.min(y));
        a += usize::from(x <= y);
        b += usize::from(y <= x);
    }
    scratch.extend_from_slice(&pairs[a..]);
    scratch.extend_from_slice(&keep[b..]);
    std::mem::swap(pairs, scratch);
}

/// The cell grid of one build, in the form the pair search reads.
struct Stencil<'a> {
    members: &'a [u32],
    start: &'a [u32],
    around: &'a [u32],
    cell: &'a [u32],
    sorted: &'a [(Vec3, f64)],
    extra: f64,
}

impl Stencil<'_> {
    /// Appends to `out` the pairs (i, j), j > i, of particle i (at `pi`, radius `ri`) with
    /// the particles of the cells around its own within reach, cell by cell; `sep(x_j -
    /// x_i, e)` is the separation of a partner found through entry `e` of the table.
    #[inline(always)]
    fn collect<S: Fn(Vec3, usize) -> Vec3>(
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

/// Reused storage of the cell grid.
#[derive(Debug, Clone, Default)]
struct Grid {
    cell: Vec<u32>,
    start: Vec<u32>,
    fill: Vec<u32>,
    members: Vec<u32>,
    around: Vec<u32>,
    /// Per entry of `around`, the periods w (-1, 0 or 1 per axis) its offset crosses, as
    /// (w_x + 1) + 3 (w_y + 1) + 9 (w_z + 1): the image of that cell's particles next to
    /// the cell is x + w L.
    around_wrap: Vec<u8>,
    /// The cell counts and periodic axes `around` was made for.
    around_for: Option<([usize; 3], [bool; 3])>,
    sorted: Vec<(Vec3, f64)>,
}

impl Grid {
    /// Makes `around`, the neighbour cells of every cell of a grid of `dims` cells
    /// (wrapping along the `periodic` axes), deduplicated (a periodic axis with fewer than
    /// 3 cells would list a cell twice) and padded with u32::MAX to 27; kept while the grid
    /// stays the same (in a fixed box, every build).
    fn refresh_around(&mut self, dims: [usize; 3], periodic: [bool; 3]) {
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

/// As [`carry_over`], into `out` (cleared first; its storage is reused).
pub fn carry_over_into<H: Copy + Default>(
    old_pairs: &[(u32, u32)],
    old: &[H],
    new_pairs: &[(u32, u32)],
    out: &mut Vec<H>,
) {
    out.clear();
    out.reserve(new_pairs.len());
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::Boundary;

    #[test]
    fn union_adds_only_the_missing_pairs_in_order() {
        let mut scratch = vec![(7, 8)];
        let mut pairs = vec![(0, 1), (0, 3), (2, 5)];
        union_into(&mut pairs, &[(0, 1), (0, 2), (2, 5), (4, 6)], &mut scratch);
        assert_eq!(pairs, vec![(0, 1), (0, 2), (0, 3), (2, 5), (4, 6)]);
        let mut same = vec![(0, 1), (1, 2)];
        union_into(&mut same, &[(1, 2)], &mut scratch);
        assert_eq!(same, vec![(0, 1), (1, 2)]);
        let mut empty = Vec::new();
        union_into(&mut empty, &[(3, 4)], &mut scratch);
        assert_eq!(empty, vec![(3, 4)]);
        union_into(&mut empty, &[], &mut scratch);
        assert_eq!(empty, vec![(3, 4)]);
    }

    /// A reproducible sequence of numbers in [0, 1) (a linear congruential generator).
    fn uniform(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Every pair (i < j) with |minimum image of x_j - x_i| < R_i + R_j + range + skin,
    /// by brute force.
    fn brute_force(domain: &Domain, x: &[Vec3], r: &[f64], extra: f64) -> Vec<(u32, u32)> {
        let mut pairs = Vec::new();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let reach = r[i] + r[j] + extra;
                if domain.min_image(x[j] - x[i]).norm2() < reach * reach {
                    pairs.push((i as u32, j as u32));
                }
            }
        }
        pairs
    }

    /// The cell search against brute force in boxes whose periodic axes have many cells
    /// (partners across a boundary found by the stencil offset's period) and 1 or 2 cells
    /// (the minimum image), open axes included, with particles on the faces and corners.
    #[rstest::rstest]
    #[case::periodic_many_cells([true; 3], 10.0)]
    #[case::periodic_three_cells([true; 3], 5.0)]
    #[case::periodic_two_cells([true; 3], 3.5)]
    #[case::mixed([true, false, true], 9.0)]
    #[case::open([false; 3], 9.0)]
    fn the_cell_search_lists_the_pairs_brute_force_finds(#[case] periodic: [bool; 3], #[case] side: f64) {
        let boundary = periodic.map(|p| if p { Boundary::Periodic } else { Boundary::Open });
        let domain = Domain::cube(side, boundary).unwrap();
        // A reproducible scatter (a linear congruential sequence), radii 0.3 to 0.6, and
        // particles on the box's faces and corners.
        let mut next = uniform(12345);
        let mut x: Vec<Vec3> = (0..400)
            .map(|_| Vec3::new(next() * side, next() * side, next() * side))
            .collect();
        x.extend([
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(side * (1.0 - 1e-15), side * 0.5, 0.0),
            Vec3::new(side * (1.0 - 1e-15), side * (1.0 - 1e-15), side * (1.0 - 1e-15)),
            Vec3::new(side * 0.5, 0.0, side * (1.0 - 1e-15)),
        ]);
        let r: Vec<f64> = (0..x.len()).map(|_| 0.3 + 0.3 * next()).collect();
        let exec = Exec::new(1).unwrap();
        let mut list = NeighbourList::new(0.25, 0.1);
        list.build(&exec, &domain, &x, &r, &[]);
        let expected = brute_force(&domain, &x, &r, 0.35);
        assert!(expected.len() > 100, "too few pairs to test: {}", expected.len());
        assert_eq!(list.pairs, expected);
    }

    /// After [`NeighbourList::narrow`], a build lists the pairs within the narrow reach and
    /// the kept pairs (here far apart), whatever the range; [`NeighbourList::widen`] asks
    /// for a build and that build lists the whole range again.
    #[test]
    fn a_narrowed_list_holds_the_pairs_within_its_reach_and_the_kept_ones() {
        let side = 10.0;
        let domain = Domain::cube(side, [Boundary::Periodic; 3]).unwrap();
        let mut next = uniform(777);
        let x: Vec<Vec3> = (0..500)
            .map(|_| Vec3::new(next() * side, next() * side, next() * side))
            .collect();
        let r = vec![0.4; x.len()];
        let exec = Exec::new(1).unwrap();
        let (range, skin) = (0.3, 0.1);
        let mut list = NeighbourList::new(range, skin);
        list.build(&exec, &domain, &x, &r, &[]);
        let wide = brute_force(&domain, &x, &r, range + skin);
        assert_eq!(list.pairs, wide);
        // Keep some pairs beyond the narrow reach (every fifth of the wide list's pairs
        // that are), and one far pair.
        let narrow_reach = brute_force(&domain, &x, &r, skin);
        let mut keep: Vec<(u32, u32)> = wide
            .iter()
            .filter(|p| !narrow_reach.contains(p))
            .step_by(5)
            .copied()
            .collect();
        keep.push((0, 499));
        keep.sort();
        assert!(keep.len() > 10, "too few kept pairs to test: {}", keep.len());
        list.narrow(0.0);
        assert_eq!(list.build_range(), 0.0);
        assert!(list.has_reference_for(x.len()), "narrowing asks for no build");
        list.build(&exec, &domain, &x, &r, &keep);
        let mut expected = narrow_reach.clone();
        expected.extend(&keep);
        expected.sort();
        expected.dedup();
        assert!(expected.len() < wide.len());
        assert_eq!(list.pairs, expected);
        assert_eq!(list.adjacency, Adjacency::build(x.len(), &expected));
        // A narrowing never goes beyond the range.
        list.narrow(2.0 * range);
        assert_eq!(list.build_range(), range);
        list.narrow(0.0);
        list.widen();
        assert_eq!(list.build_range(), range);
        assert!(!list.has_reference_for(x.len()), "widening asks for a build");
        list.build(&exec, &domain, &x, &r, &keep);
        let mut expected = wide.clone();
        expected.push((0, 499));
        expected.sort();
        assert_eq!(list.pairs, expected);
    }

    #[test]
    fn a_kept_pair_is_listed_beyond_the_reach() {
        let domain = Domain::cube(10.0, [Boundary::Open; 3]).unwrap();
        // Three unit spheres: 0-1 within reach, 0-2 far apart.
        let x = [
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(3.1, 1.0, 1.0),
            Vec3::new(8.0, 8.0, 8.0),
        ];
        let r = [1.0; 3];
        let exec = Exec::new(1).unwrap();
        let mut list = NeighbourList::new(0.0, 0.2);
        list.build(&exec, &domain, &x, &r, &[]);
        assert_eq!(list.pairs, vec![(0, 1)]);
        list.build(&exec, &domain, &x, &r, &[(0, 2)]);
        assert_eq!(list.pairs, vec![(0, 1), (0, 2)]);
        assert_eq!(list.adjacency.of(2), &[3]);
    }
}
