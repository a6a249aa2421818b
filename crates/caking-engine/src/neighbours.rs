//! Pair search: a cell list builds a Verlet list of candidate pairs, rebuilt only when a
//! pair within reach is missing from it.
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
//!
//! A pair missing from the list was more than the skin apart at the build, so it can come
//! within reach only once one of its particles has moved more than half the skin. The step's
//! drift notes those particles ([`NeighbourList::note_moved`]); while they are few, the list
//! checks their pairs one by one ([`NeighbourList::covers`]: every pair within reach of a
//! moved particle is listed), and a build is due only when one is missing or too many
//! particles moved. In the seed's REV a few fast particles cross half the skin long before
//! the rest (at the builds, the tenth-fastest particle has moved 2-27 % of the skin), so
//! most of those builds would list the same interacting pairs. A pair that is listed but
//! out of reach carries a zero force and a cleared history, so the forces do not depend on
//! when the builds happen.

use std::sync::atomic::{AtomicU32, AtomicUsize, Ordering};

use crate::domain::Domain;
use crate::exec::Exec;
use crate::vec3::Vec3;

mod grid;
use grid::{cell_index, Grid, Stencil};

/// Most particles beyond half the skin whose pairs a list checks one by one
/// ([`NeighbourList::covers`]) before it asks for a build instead.
pub const MOST_MOVED: usize = 128;

/// The particles that moved more than half the skin since the last build, as the drift
/// notes them (from any thread): the first [`MOST_MOVED`] of them, and how many in all.
#[derive(Debug)]
struct Moved {
    count: AtomicUsize,
    ids: Vec<AtomicU32>,
}

impl Default for Moved {
    fn default() -> Self {
        Moved {
            count: AtomicUsize::new(0),
            ids: (0..MOST_MOVED).map(|_| AtomicU32::new(0)).collect(),
        }
    }
}

impl Clone for Moved {
    /// A fresh record: what a step noted is read in that step.
    fn clone(&self) -> Self {
        Moved::default()
    }
}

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
    moved: Moved,
    /// The moved particles [`NeighbourList::covers`] checks, sorted (reused storage).
    moved_ids: Vec<u32>,
    /// Whether a step's moved particles are checked pair by pair ([`NeighbourList::covers`])
    /// before a build; off, any particle beyond half the skin asks for one.
    pub(crate) check_moved: bool,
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
            moved: Moved::default(),
            moved_ids: Vec::new(),
            check_moved: true,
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

    /// Forgets the particles noted by [`NeighbourList::note_moved`]: a step's drift starts
    /// from none.
    pub fn clear_moved(&mut self) {
        *self.moved.count.get_mut() = 0;
    }

    /// Whether some particle was noted since the last [`NeighbourList::clear_moved`].
    pub fn moved_any(&mut self) -> bool {
        *self.moved.count.get_mut() > 0
    }

    /// Notes that particle `i` moved more than half the skin since the last build (from any
    /// thread; [`NeighbourList::moved_far`] says when).
    #[inline(always)]
    pub fn note_moved(&self, i: usize) {
        let k = self.moved.count.fetch_add(1, Ordering::Relaxed);
        if k < MOST_MOVED {
            self.moved.ids[k].store(i as u32, Ordering::Relaxed);
        }
    }

    /// Whether the list holds every pair now within reach (|x_j - x_i| < R_i + R_j +
    /// [`NeighbourList::build_range`]), given that only the particles noted since the last
    /// [`NeighbourList::clear_moved`] moved more than half the skin since the build: false
    /// when more than [`MOST_MOVED`] did, or when [`NeighbourList::check_moved`] is off and
    /// one did. A pair of two unmoved particles was listed (it was within reach plus the
    /// skin at the build). A moved particle's partner that did not move was, at the build,
    /// within reach plus half the skin of the moved particle's position now, so in one of
    /// the cells around the cell of that position (a cell is at least the largest reach
    /// plus the skin long); two moved particles are compared directly.
    pub fn covers(&mut self, domain: &Domain, positions: &[Vec3], radius: &[f64]) -> bool {
        let noted = *self.moved.count.get_mut();
        if noted == 0 {
            return true;
        }
        // A margin of a thousandth of the skin: a pair at the edge of reach asks for a build.
        let margin = 1e-3 * self.skin;
        if noted > MOST_MOVED
            || !self.check_moved
            || !self
                .grid
                .covers_reach(self.build_range + margin + 0.5 * self.skin)
        {
            return false;
        }
        self.moved_ids.clear();
        self.moved_ids
            .extend(self.moved.ids[..noted].iter_mut().map(|id| *id.get_mut()));
        self.moved_ids.sort_unstable();
        let moved = &self.moved_ids;
        let within = |i: usize, j: usize| {
            let reach = radius[i] + radius[j] + self.build_range + margin;
            domain.min_image(positions[j] - positions[i]).norm2() < reach * reach
        };
        let listed = |i: usize, j: usize| {
            let (a, b) = (i.min(j) as u32, i.max(j) as u32);
            self.adjacency
                .of(a as usize)
                .iter()
                .any(|&e| self.pairs[(e >> 1) as usize] == (a, b))
        };
        let g = &self.grid;
        for (m, &i) in moved.iter().enumerate() {
            let i = i as usize;
            for &j in &moved[m + 1..] {
                if within(i, j as usize) && !listed(i, j as usize) {
                    return false;
                }
            }
            let c = g.cell_of(domain, positions[i]);
            for &cc in g.around[27 * c..27 * c + 27]
                .iter()
                .take_while(|&&cc| cc != u32::MAX)
            {
                let (lo, hi) = (g.start[cc as usize] as usize, g.start[cc as usize + 1] as usize);
                for &j in &g.members[lo..hi] {
                    let j = j as usize;
                    if j != i && moved.binary_search(&(j as u32)).is_err() && within(i, j) && !listed(i, j) {
                        return false;
                    }
                }
            }
        }
        true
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
        let ncell = dims[0] * dims[1] * dims[2];
        let g = &mut self.grid;
        g.dims = dims;
        g.scale = [0, 1, 2].map(|a| dims[a] as f64 / len[a]);
        g.side = [0, 1, 2].map(|a| len[a] / dims[a] as f64);
        g.r_max = r_max;
        // Counting sort of particles into cells.
        g.cell.clear();
        let scale = g.scale;
        g.cell.extend(
            positions
                .iter()
                .map(|&p| cell_index(dims, scale, domain, p) as u32),
        );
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
        self.clear_moved();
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

    /// [`NeighbourList::covers`] says whether every pair now within reach is listed, as
    /// brute force finds it, after a few particles moved beyond half the skin: towards a
    /// new partner that did not move, towards another moved particle, across a periodic
    /// face, and without meeting anyone; and it asks for a build when more than
    /// [`MOST_MOVED`] particles moved or the check is off.
    #[rstest::rstest]
    #[case::periodic([true; 3])]
    #[case::open([false; 3])]
    fn the_moved_particles_check_agrees_with_brute_force(#[case] periodic: [bool; 3]) {
        let boundary = periodic.map(|p| if p { Boundary::Periodic } else { Boundary::Open });
        let side = 12.0;
        let domain = Domain::cube(side, boundary).unwrap();
        let mut next = uniform(4242);
        let x0: Vec<Vec3> = (0..600)
            .map(|_| Vec3::new(next() * side, next() * side, next() * side))
            .collect();
        let r: Vec<f64> = (0..x0.len()).map(|_| 0.3 + 0.2 * next()).collect();
        let exec = Exec::new(1).unwrap();
        let (range, skin) = (0.0, 0.2);
        let reach_listed = |list: &NeighbourList, x: &[Vec3]| -> bool {
            let within = brute_force(&domain, x, &r, range);
            within.iter().all(|p| list.pairs.binary_search(p).is_ok())
        };
        // Moves particles (by steps of 0.15 of the skin, so several steps go beyond half of
        // it) towards targets, notes the ones beyond half the skin, and compares
        // the check with brute force at every step.
        let mut agreements = [0usize; 2];
        let mut trial = |targets: &[(usize, Vec3)], expect_missing: bool| {
            let mut list = NeighbourList::new(range, skin);
            list.build(&exec, &domain, &x0, &r, &[]);
            let mut x = x0.clone();
            let mut went_missing = false;
            for _ in 0..400 {
                list.clear_moved();
                for &(i, target) in targets {
                    let d = domain.min_image(target - x[i]);
                    let step = 0.15 * skin;
                    if d.norm() > step {
                        x[i] = domain.wrap(x[i] + d * (step / d.norm()));
                    }
                }
                let mut moved = false;
                for (i, &xi) in x.iter().enumerate() {
                    if list.moved_far(&domain, i, xi) {
                        list.note_moved(i);
                        moved = true;
                    }
                }
                let covers = list.covers(&domain, &x, &r);
                let truth = reach_listed(&list, &x);
                assert_eq!(
                    covers || !moved,
                    truth || !moved,
                    "the check and brute force differ"
                );
                assert!(!covers || truth, "a pair within reach is missing");
                agreements[usize::from(covers)] += 1;
                if !truth {
                    went_missing = true;
                    break;
                }
            }
            assert_eq!(went_missing, expect_missing);
        };
        // Particle 0 towards particle 1 (which does not move): they meet.
        let towards = |i: usize, j: usize| (i, x0[j]);
        trial(&[towards(0, 1)], true);
        // Two particles 1.2 to 2 skins apart towards the point between them: they meet each
        // other, each beyond half the skin.
        let gap = |i: usize, j: usize| domain.min_image(x0[j] - x0[i]).norm() - r[i] - r[j];
        let (a, b) = (0..x0.len())
            .flat_map(|i| (i + 1..x0.len()).map(move |j| (i, j)))
            .find(|&(i, j)| (1.2 * skin..2.0 * skin).contains(&gap(i, j)))
            .expect("some pair is that far apart");
        let midpoint = domain.wrap(x0[a] + domain.min_image(x0[b] - x0[a]) * 0.5);
        trial(&[(a, midpoint), (b, midpoint)], true);
        // A particle that moves by 1.5 skins into empty space and stops.
        let empty = (0..x0.len())
            .find(|&i| {
                let away = domain.wrap(x0[i] + Vec3::new(1.5 * skin, 0.0, 0.0));
                (0..x0.len())
                    .all(|j| j == i || domain.min_image(x0[j] - away).norm() > r[i] + r[j] + 3.0 * skin)
            })
            .expect("some particle has room");
        trial(
            &[(empty, domain.wrap(x0[empty] + Vec3::new(1.5 * skin, 0.0, 0.0)))],
            false,
        );
        if periodic[0] {
            // Across the face x = 0: a particle near it towards one near the far face.
            let near = |f: &dyn Fn(f64) -> bool| (0..x0.len()).find(|&i| f(x0[i].x)).unwrap();
            let (a, b) = (near(&|x| x < 0.6), near(&|x| x > side - 0.6));
            trial(&[(a, x0[b])], true);
        }
        assert!(
            agreements[0] > 0 && agreements[1] > 0,
            "both answers seen: {agreements:?}"
        );
        // Too many moved particles, or the check off: a build.
        let mut list = NeighbourList::new(range, skin);
        list.build(&exec, &domain, &x0, &r, &[]);
        for i in 0..=MOST_MOVED {
            list.note_moved(i);
        }
        assert!(!list.covers(&domain, &x0, &r));
        list.clear_moved();
        assert!(list.covers(&domain, &x0, &r), "nothing moved");
        list.note_moved(7);
        assert!(list.covers(&domain, &x0, &r), "noted, but in place");
        list.check_moved = false;
        assert!(!list.covers(&domain, &x0, &r));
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
