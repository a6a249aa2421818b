//! The one bridge store of the capillary stages (fixed volume and constant suction): the
//! live bridges, the index of each bridge's shared prepared form, this step's evaluations
//! and the per-particle incidence the force gather walks.
//!
//! The store is structure of arrays: the bridge loop reads the pair list and the form
//! indices (two flat arrays) and writes the evaluations; the bridge records
//! ([`Bridge`]: volume, rupture gap) are the public view for observers and checkpoints.
//! Every array is kept sorted by (i, j) and parallel to the others, so the evaluations of
//! the last step match [`BridgeStore::pairs`] and the gather sums in a fixed order
//! (determinism).

use crate::capillary::{gap_of, Bridge, BridgeEval};
use crate::domain::Domain;
use crate::exec::Exec;
use crate::neighbours::Adjacency;
use crate::particles::Particles;
use crate::vec3::Vec3;

/// Marks a bridge whose prepared form is still to be made (after a restore).
pub(crate) const UNPREPARED: u32 = u32::MAX;

/// The bridges of a capillary stage (see the module docs).
#[derive(Debug, Clone, Default)]
pub(crate) struct BridgeStore {
    records: Vec<Bridge>,
    pairs: Vec<(u32, u32)>,
    form: Vec<u32>,
    eval: Vec<BridgeEval>,
    adjacency: Adjacency,
    /// Liquid of the bridges removed by [`BridgeStore::drop_ruptured`] [m^3].
    pub(crate) released: f64,
    /// Number of bridges removed by [`BridgeStore::drop_ruptured`].
    pub(crate) ruptures: u64,
}

impl BridgeStore {
    /// Replaces every bridge by `records` (sorted by (i, j)) with their forms `form`, for
    /// `n` particles.
    pub(crate) fn replace(&mut self, records: Vec<Bridge>, form: Vec<u32>, n: usize) {
        debug_assert_eq!(records.len(), form.len());
        self.records = records;
        self.form = form;
        self.refresh(n);
        self.eval.clear();
        self.eval.resize(self.records.len(), BridgeEval::default());
    }

    /// Adds the bridges `new` (with their forms; pairs not yet in the store) and keeps the
    /// order by (i, j).
    pub(crate) fn insert(&mut self, new: Vec<(Bridge, u32)>, n: usize) {
        if new.is_empty() {
            return;
        }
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
        self.refresh(n);
    }

    /// Whether the pair (i, j), i < j, has a bridge.
    pub(crate) fn contains(&self, i: u32, j: u32) -> bool {
        self.pairs.binary_search(&(i, j)).is_ok()
    }

    fn refresh(&mut self, n: usize) {
        self.pairs.clear();
        self.pairs.extend(self.records.iter().map(|b| (b.i, b.j)));
        self.adjacency.rebuild(n, &self.pairs);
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

    /// Sets the form of every bridge with `prepare(k, record)` where it is [`UNPREPARED`].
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

    /// Evaluates every bridge, in parallel when worthwhile, each writing its own
    /// evaluation: the gap s and unit normal n of its pair, then `force(form, max(s, 0),
    /// record)`, the attractive force magnitude F [N] of the bridge's prepared form (which
    /// may update the record), or `None` when it ruptured. The force on i is F n minus the
    /// viscous term `damping` (n . (v_i - v_j)) n [N s/m]. Returns whether some bridge
    /// ruptured.
    #[inline(always)]
    pub(crate) fn evaluate<F>(
        &mut self,
        exec: &Exec,
        domain: &Domain,
        particles: &Particles,
        damping: f64,
        force: F,
    ) -> bool
    where
        F: Fn(u32, f64, &mut Bridge) -> Option<f64> + Sync + Send,
    {
        self.eval.resize(self.records.len(), BridgeEval::default());
        let ruptured = std::sync::atomic::AtomicBool::new(false);
        let (pairs, form) = (&self.pairs, &self.form);
        exec.for_each_mut2(
            &mut self.records,
            &mut self.eval,
            #[inline(always)]
            |k, b, out| {
                let (i, j) = (pairs[k].0 as usize, pairs[k].1 as usize);
                let (normal, gap) = gap_of(domain, particles, i, j);
                *out = BridgeEval {
                    gap,
                    ..BridgeEval::default()
                };
                // Never NaN: a NaN gap gives 0 here, and the non-finite check of the
                // positions stops the step.
                match force(form[k], gap.max(0.0), b) {
                    Some(f) => {
                        out.magnitude = f;
                        out.force = normal * f;
                        if damping > 0.0 {
                            let approach = (particles.velocity[i] - particles.velocity[j]).dot(normal);
                            out.force -= normal * (damping * approach);
                        }
                    }
                    None => {
                        out.ruptured = true;
                        ruptured.store(true, std::sync::atomic::Ordering::Relaxed);
                    }
                }
            },
        );
        ruptured.into_inner()
    }

    /// Removes the bridges whose evaluation says ruptured (with their forms and
    /// evaluations), keeping the order of the rest, and counts their liquid as released.
    /// The forces of this step come from the evaluations; ruptured ones are zero.
    pub(crate) fn drop_ruptured(&mut self, n: usize) {
        let mut w = 0;
        for k in 0..self.records.len() {
            if self.eval[k].ruptured {
                self.released += self.records[k].volume;
                self.ruptures += 1;
            } else {
                self.records[w] = self.records[k];
                self.form[w] = self.form[k];
                self.eval[w] = self.eval[k];
                w += 1;
            }
        }
        self.records.truncate(w);
        self.form.truncate(w);
        self.eval.truncate(w);
        self.refresh(n);
    }

    /// Adds to `force` the bridge forces on particle `p` (each evaluation's force acts on
    /// the bridge's i, minus it on its j), in the fixed order of the incidence lists.
    #[inline(always)]
    pub(crate) fn add_forces(&self, p: usize, force: &mut Vec3) {
        for &e in self.adjacency.of(p) {
            let f = self.eval[(e >> 1) as usize].force;
            if e & 1 == 0 {
                *force += f;
            } else {
                *force -= f;
            }
        }
    }
}
