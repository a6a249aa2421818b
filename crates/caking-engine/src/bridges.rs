//! The one bridge store of the capillary stages (fixed volume and constant suction): the
//! live bridges, the index of each bridge's shared prepared form, this step's evaluations
//! and the link from the neighbour list's candidate pairs to the bridges.
//!
//! The store is structure of arrays: the step's pass over the candidate pairs
//! ([`BridgeStore::evaluate`]) walks the bridges with a cursor on their slots (each
//! bridge's candidate pair) and reads their form indices, and writes the evaluations and
//! each pair's bridge force; the bridge records ([`Bridge`]: volume, rupture gap) are the
//! public view for observers and checkpoints.
//! Every array is kept sorted by (i, j) and parallel to the others, so the evaluations of
//! the last step match [`BridgeStore::pairs`].
//!
//! A bridge that ruptures is marked dead where it stands ([`BridgeStore::mark_ruptured`]:
//! its pair's force zero, skipped by the pass) and removed later, at
//! [`BridgeStore::compact`]. Compaction moves every array behind the first dead bridge, so
//! the engine does it once per `run`/`advance` and before a neighbour rebuild, not at every
//! step with a rupture; the views ([`BridgeStore::records`], [`BridgeStore::pairs`],
//! [`BridgeStore::evaluations`], `released`, `ruptures`) are those of the live bridges
//! after a compaction.
//!
//! Every bridge is one of the neighbour list's candidate pairs (the list keeps the bridges'
//! pairs, [`crate::neighbours::NeighbourList::build`]). The store links each bridge to its
//! candidate pair ([`BridgeStore::link`]) and keeps a bridge force per candidate pair, so
//! the force gather walks the candidate pairs of a particle once and adds each pair's
//! bridge force with its contact force: no incidence lists of its own to rebuild when a
//! bridge ruptures.

use crate::capillary::{normal_and_gap, Bridge, BridgeEval};
use crate::domain::Domain;
use crate::error::EngineError;
use crate::exec::Exec;
use crate::lanes::LANES;
use crate::neighbours::NeighbourList;
use crate::pair_pass::{periods, PairGroup, PairPass};
use crate::particles::Particles;
use crate::vec3::Vec3;

/// Marks a bridge whose prepared form is still to be made (after a restore).
pub(crate) const UNPREPARED: u32 = u32::MAX;
/// Marks a bridge that ruptured and waits for [`BridgeStore::compact`].
const DEAD: u32 = u32::MAX - 1;
/// Marks a store not linked to any build of the neighbour list.
const UNLINKED: u64 = u64::MAX;

/// The bridges of a capillary stage (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct BridgeStore {
    records: Vec<Bridge>,
    pairs: Vec<(u32, u32)>,
    form: Vec<u32>,
    eval: Vec<BridgeEval>,
    /// Per bridge, the index of its pair in the linked neighbour list.
    slot: Vec<u32>,
    /// Per candidate pair of the linked neighbour list, the force on i of its live bridge
    /// at the last evaluation, zero (+0.0) where it has none: the gather adds it to every
    /// pair's contact force without a branch (adding +0.0 leaves a per-particle sum's bits
    /// as they are, since such a sum, starting from +0.0, is never -0.0).
    force_at: Vec<Vec3>,
    /// The build count ([`NeighbourList::builds`]) the link was made for, or [`UNLINKED`].
    linked_build: u64,
    /// Liquid of the bridges removed by [`BridgeStore::drop_ruptured`] [m^3].
    pub(crate) released: f64,
    /// Number of bridges removed by [`BridgeStore::drop_ruptured`] (the stage's rupture
    /// count).
    pub(crate) ruptures: u64,
    /// Number of bridges marked dead and not yet removed.
    dead: usize,
    /// Whether [`BridgeStore::evaluate`] writes every live bridge's evaluation, or only
    /// those of the bridges that rupture ([`crate::capillary::Wetting::record_evaluations`]).
    pub(crate) record: bool,
}

impl Default for BridgeStore {
    fn default() -> Self {
        BridgeStore {
            records: Vec::new(),
            pairs: Vec::new(),
            form: Vec::new(),
            eval: Vec::new(),
            slot: Vec::new(),
            force_at: Vec::new(),
            linked_build: UNLINKED,
            released: 0.0,
            ruptures: 0,
            dead: 0,
            record: true,
        }
    }
}

impl BridgeStore {
    /// Replaces every bridge by `records` (sorted by (i, j)) with their forms `form`.
    pub(crate) fn replace(&mut self, records: Vec<Bridge>, form: Vec<u32>) {
        debug_assert_eq!(records.len(), form.len());
        self.records = records;
        self.form = form;
        self.dead = 0;
        self.refresh();
        self.eval.clear();
        self.eval.resize(self.records.len(), BridgeEval::default());
    }

    /// Adds the bridges `new` (with their forms; pairs not yet in the store) and keeps the
    /// order by (i, j); the dead bridges are removed first.
    pub(crate) fn insert(&mut self, new: Vec<(Bridge, u32)>) {
        if new.is_empty() {
            return;
        }
        self.compact();
        let mut all: Vec<(Bridge, u32)> = self
            .records
            .drain(..)
            .zip(self.form.drain(..))
            .chain(new)
            .collect();
        all.sort_by_key(|(b, _)| (b.i, b.j));
        let (records, form) = all.into_iter().unzip();
        self.records = records;
        self.form = form;
        self.refresh();
    }

    /// Whether the pair (i, j), i < j, has a live bridge.
    pub(crate) fn contains(&self, i: u32, j: u32) -> bool {
        self.pairs
            .binary_search(&(i, j))
            .is_ok_and(|b| self.form[b] != DEAD)
    }

    /// The bridges changed: their pairs again, and a new link at the next
    /// [`BridgeStore::link`].
    fn refresh(&mut self) {
        self.pairs.clear();
        self.pairs.extend(self.records.iter().map(|b| (b.i, b.j)));
        self.linked_build = UNLINKED;
    }

    /// Links the candidate pairs of `neighbours` to the bridges (a merge of the two sorted
    /// lists), unless the store is already linked to this build. Fails, naming the pair,
    /// when a bridge is not a candidate pair (the list was built without keeping it).
    pub(crate) fn link(&mut self, neighbours: &NeighbourList) -> Result<(), EngineError> {
        if self.linked_build == neighbours.builds {
            return Ok(());
        }
        let candidates = &neighbours.pairs;
        self.force_at.clear();
        self.force_at.resize(candidates.len(), Vec3::ZERO);
        self.slot.clear();
        let mut k = 0;
        for &p in &self.pairs {
            while k < candidates.len() && candidates[k] < p {
                k += 1;
            }
            if candidates.get(k) != Some(&p) {
                return Err(EngineError::InvalidSetup(format!(
                    "bridge ({}, {}) is not among the neighbour list's candidate pairs (the list must keep \
                     every bridge's pair)",
                    p.0, p.1
                )));
            }
            self.slot.push(k as u32);
        }
        self.linked_build = neighbours.builds;
        Ok(())
    }

    /// The force on i of the bridge of candidate pair `k` of the linked neighbour list
    /// after this step's evaluation: zero (+0.0) where the pair has no live bridge.
    #[inline(always)]
    pub(crate) fn pair_force(&self, k: usize) -> Vec3 {
        self.force_at[k]
    }

    /// The bridge records.
    pub(crate) fn records(&self) -> &[Bridge] {
        &self.records
    }

    /// The pairs (i, j) of the bridges, parallel to the records and evaluations.
    pub(crate) fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// This step's evaluations, parallel to the pairs.
    pub(crate) fn evaluations(&self) -> &[BridgeEval] {
        &self.eval
    }

    /// Sets the form of every live bridge with `prepare(k, record)` where it is
    /// [`UNPREPARED`].
    pub(crate) fn prepare_missing<E>(
        &mut self,
        mut prepare: impl FnMut(&mut Bridge) -> Result<u32, E>,
    ) -> Result<(), E> {
        for (b, f) in self.records.iter_mut().zip(self.form.iter_mut()) {
            if *f == UNPREPARED {
                *f = prepare(b)?;
            }
        }
        Ok(())
    }

    /// The step's pass over the candidate pairs of `neighbours`, in parallel when
    /// worthwhile. It links the bridges to the pairs first ([`BridgeStore::link`]; an error
    /// when a bridge is not a candidate pair). Then each pair's minimum-image separation
    /// d = x_j - x_i is computed once and given to the contact stage's `pass` (writing the
    /// pair's `pair_out` and `history` element), and where the pair has a live bridge, the
    /// bridge is evaluated with the same d, writing its own evaluation (at every step the
    /// store's `record` asks for, and at its rupture): the gap s and unit
    /// normal n ([`normal_and_gap`]), then `force(form, max(s, 0), record)`, the attractive
    /// force magnitude F [N] of the bridge's prepared form (which may update the record),
    /// or `None` when it ruptured. The force on i is F n minus the viscous term `damping`
    /// (n . (v_i - v_j)) n [N s/m]. The pairs go four at a time ([`PairPass::pair4`]), and
    /// where the live bridges of a group of four share one form, `force4(form, gaps)` may
    /// evaluate them together (`None`: that form has no vector evaluation, so `force` is
    /// called per bridge); both give the same bits. The bridges that ruptured are marked dead
    /// ([`BridgeStore::mark_ruptured`]; they are collected under a lock taken only on a
    /// rupture, rather than found by a scan); a dead bridge keeps the evaluation of the
    /// step it ruptured at.
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    pub(crate) fn evaluate<F, F4, P>(
        &mut self,
        exec: &Exec,
        domain: &Domain,
        particles: &Particles,
        damping: f64,
        (force, force4): (F, F4),
        (neighbours, pass, pair_out, history): (&NeighbourList, &P, &mut [P::Force], &mut [P::History]),
    ) -> Result<(), EngineError>
    where
        F: Fn(u32, f64, &mut Bridge) -> Option<f64> + Sync + Send,
        F4: Fn(u32, [f64; LANES]) -> Option<[Option<f64>; LANES]> + Sync + Send,
        P: PairPass,
    {
        self.link(neighbours)?;
        self.eval.resize(self.records.len(), BridgeEval::default());
        let ruptured = std::sync::Mutex::new(Vec::new());
        let (slot, form, record) = (&self.slot, &self.form, self.record);
        let (pairs, position, radius) = (&neighbours.pairs, &particles.position, &particles.radius);
        let periods = periods(domain);
        exec.for_each_block_with(
            (pair_out, history, &mut self.force_at[..]),
            (&mut self.records[..], &mut self.eval[..]),
            |k| slot.partition_point(|&s| (s as usize) < k),
            #[inline(always)]
            |k0, (pair_out, history, force_at), b0, (records, eval)| {
                // The next bridge of the block, and the candidate pair it belongs to.
                let mut b = 0;
                let mut next = slot.get(b0).map_or(usize::MAX, |&s| s as usize);
                // The pairs go four at a time to the contact stage (`PairPass::pair4`),
                // the tail of the block one at a time; then the group's bridges.
                let n = pair_out.len();
                let mut dk = 0;
                while dk < n {
                    let m = (n - dk).min(LANES);
                    let mut ij = [(0usize, 0usize); LANES];
                    for (l, ij) in ij.iter_mut().enumerate().take(m) {
                        let k = k0 + dk + l;
                        *ij = (pairs[k].0 as usize, pairs[k].1 as usize);
                    }
                    // A full group's separations in lanes; the tail's pair by pair.
                    let group = (m == LANES).then(|| PairGroup::at(ij, position, radius, domain, &periods));
                    let (d, dist2) = match &group {
                        Some(g) => (g.d, g.dist2),
                        None => {
                            let mut d = [Vec3::ZERO; LANES];
                            for l in 0..m {
                                d[l] = domain.min_image(position[ij[l].1] - position[ij[l].0]);
                            }
                            (d, d.map(|v| v.norm2()))
                        }
                    };
                    let chunks = (
                        pair_out[dk..].first_chunk_mut::<LANES>(),
                        history[dk..].first_chunk_mut::<LANES>(),
                    );
                    match (&group, chunks) {
                        (Some(g), (Some(out), Some(hist))) => pass.pair4(g, out, hist),
                        _ => {
                            for l in 0..m {
                                let (i, j) = ij[l];
                                pass.pair(i, j, d[l], dist2[l], &mut pair_out[dk + l], &mut history[dk + l]);
                            }
                        }
                    }
                    // The group's live bridges, lane by lane, and the form they share, if
                    // they all have one.
                    let mut lane_bridge = [None; LANES];
                    let (mut live, mut shared) = (0, None);
                    for (l, slot_of_lane) in lane_bridge.iter_mut().enumerate().take(m) {
                        if k0 + dk + l != next || b >= records.len() {
                            continue;
                        }
                        let bridge = b0 + b;
                        b += 1;
                        next = slot.get(b0 + b).map_or(usize::MAX, |&s| s as usize);
                        if form[bridge] != DEAD {
                            *slot_of_lane = Some(bridge);
                            shared = match (live, shared) {
                                (0, _) => Some(form[bridge]),
                                (_, Some(f)) if f == form[bridge] => Some(f),
                                _ => None,
                            };
                            live += 1;
                        }
                    }
                    if live == 0 {
                        dk += m;
                        continue;
                    }
                    // The group's normals and gaps (the bits of `normal_and_gap`), for every
                    // lane of a full group; the tail's pairs take `normal_and_gap` below.
                    let geometry = group.as_ref().map(|g| (g.normal.lanes(), g.gap().to_array()));
                    // Two or more bridges of one form go together where the form has a
                    // vector evaluation (`force4`); else bridge by bridge.
                    let batched = match (shared.filter(|_| live > 1), &geometry) {
                        (Some(f), Some((_, gap))) => {
                            // A lane without a live bridge asks at gap 0 (its answer unused).
                            force4(
                                f,
                                std::array::from_fn(|l| lane_bridge[l].map_or(0.0, |_| gap[l].max(0.0))),
                            )
                        }
                        _ => None,
                    };
                    for (l, bridge) in lane_bridge.iter().enumerate() {
                        let Some(&bridge) = bridge.as_ref() else { continue };
                        let (i, j) = ij[l];
                        let (normal, gap) = match &geometry {
                            Some((normal, gap)) => (normal[l], gap[l]),
                            None => normal_and_gap(d[l], dist2[l], radius[i], radius[j]),
                        };
                        // Never NaN: a NaN gap gives 0 here, and the non-finite check of the
                        // positions stops the step.
                        let result = match &batched {
                            Some(result) => result[l],
                            None => force(form[bridge], gap.max(0.0), &mut records[bridge - b0]),
                        };
                        match result {
                            Some(f) => {
                                let mut force = normal * f;
                                if damping > 0.0 {
                                    let approach =
                                        (particles.velocity[i] - particles.velocity[j]).dot(normal);
                                    force -= normal * (damping * approach);
                                }
                                force_at[dk + l] = force;
                                if record {
                                    eval[bridge - b0] = BridgeEval::live(force, f, gap);
                                }
                            }
                            None => {
                                // Its force at this pair goes to zero at `mark_ruptured`.
                                eval[bridge - b0] = BridgeEval::ruptured(gap);
                                ruptured.lock().unwrap_or_else(|e| e.into_inner()).push(bridge);
                            }
                        }
                    }
                    dk += m;
                }
            },
        );
        let ruptured = ruptured.into_inner().unwrap_or_else(|e| e.into_inner());
        self.mark_ruptured(&ruptured);
        Ok(())
    }

    /// Marks dead the bridges `ruptured` (those of the last evaluation): their candidate
    /// pair's bridge force goes to zero (the gather adds none for them) and the next
    /// evaluations skip them, until [`BridgeStore::compact`] removes them.
    fn mark_ruptured(&mut self, ruptured: &[usize]) {
        for &k in ruptured {
            debug_assert!(self.eval[k].ruptured && self.form[k] != DEAD);
            self.form[k] = DEAD;
            self.dead += 1;
            self.force_at[self.slot[k] as usize] = Vec3::ZERO;
        }
    }

    /// Removes the dead bridges ([`BridgeStore::mark_ruptured`]), counting their liquid as
    /// released; nothing to do when none is dead.
    pub(crate) fn compact(&mut self) {
        if self.dead > 0 {
            self.drop_ruptured();
            self.dead = 0;
        }
    }

    /// Removes the bridges whose evaluation says ruptured (with their forms and
    /// evaluations), keeping the order of the rest, and counts their liquid as released.
    /// The forces of this step come from the evaluations; ruptured ones are zero.
    /// The link to the neighbour list stays valid (the candidate pairs did not change): the
    /// bridges after the first ruptured one move down in runs (block copies) with their
    /// slots, and the dead bridges' pairs already hold zero force.
    fn drop_ruptured(&mut self) {
        let linked = self.linked_build != UNLINKED;
        let n = self.records.len();
        let Some(first) = self.eval.iter().position(|e| e.ruptured) else {
            return;
        };
        let mut w = first;
        let mut k = first;
        while k < n {
            // k is ruptured: release it, then move the run of kept bridges after it.
            self.released += self.records[k].volume;
            self.ruptures += 1;
            let start = k + 1;
            let end = start
                + self.eval[start..]
                    .iter()
                    .position(|e| e.ruptured)
                    .unwrap_or(n - start);
            self.records.copy_within(start..end, w);
            self.pairs.copy_within(start..end, w);
            self.form.copy_within(start..end, w);
            self.eval.copy_within(start..end, w);
            if linked {
                self.slot.copy_within(start..end, w);
            }
            w += end - start;
            k = end;
        }
        self.records.truncate(w);
        self.pairs.truncate(w);
        self.form.truncate(w);
        self.eval.truncate(w);
        if linked {
            self.slot.truncate(w);
        }
    }
}
