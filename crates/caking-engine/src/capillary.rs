//! The capillary stage (seed eq. 6): liquid bridges with a life cycle, in their own store.
//!
//! A bridge joins two particles, keeps its liquid volume for its whole life (volume
//! controlled, as in the seed), and pulls the two centres together with the force its
//! [`BridgeLaw`] gives at the current gap. Wet pairs live in this stage's list only, so dry
//! pairs never enter the capillary loop. A bridge:
//! - forms by `condensation` (at the start, every pair with gap <= cut-off; the seed) or
//!   `on-contact` (when two particles touch; YADE, LIGGGHTS easo, MercuryDPM);
//! - is prepared once when it forms ([`BridgeLaw::prepare`]: its radii, volume, contact
//!   angle and surface tension are fixed, so its force is a function of the gap alone;
//!   bridges with equal fixed inputs share one prepared form, [`PreparedCache`]), and each
//!   step evaluates that form at the current gap ([`caking_capillary::Prepared::force`]);
//! - survives separation, and ruptures when its gap exceeds the law's rupture gap (the
//!   prepared form's, identical to [`BridgeLaw::rupture_gap`]) or where the law answers
//!   [`caking_capillary::NoBridgeReason::BeyondRupture`]. Its liquid is then counted as
//!   released ([`Wetting::released_liquid`]); the total in bridges plus released is
//!   conserved. Other "no bridge" answers (e.g. outside the toroidal condensation window)
//!   give zero force for that step and keep the bridge;
//! - while the spheres overlap, the law is evaluated at gap 0 (the force stays at its
//!   contact value, as in LIGGGHTS easo; YADE instead switches it off), and the contact
//!   stage adds its repulsion on top.
//!
//! The bridges are tracked explicitly, so their force needs no pair search; the stage's
//! reported range is the condensation cut-off (the search must find those pairs at the
//! start) or 0 for on-contact formation.

use caking_capillary::{BridgeLaw, BridgeSpec, PreparedCache};

use crate::bridges::{BridgeStore, UNPREPARED};

use crate::domain::Domain;
use crate::error::{require_non_negative, require_positive, EngineError};
use crate::exec::Exec;
use crate::neighbours::NeighbourList;
use crate::pair_pass::{each_pair, PairPass};
use crate::particles::Particles;
use crate::vec3::Vec3;

/// When bridges form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Formation {
    /// At the start, every pair with gap <= `cutoff_ratio` R* gets a bridge (R* = 2 R1 R2 /
    /// (R1 + R2), = R for equal spheres); the seed uses 0.3.
    Condensation {
        /// Cut-off gap over the effective radius [-].
        cutoff_ratio: f64,
    },
    /// A bridge forms when two particles touch (gap <= 0) and have none.
    OnContact,
}

/// How much liquid each bridge gets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VolumeRule {
    /// Every bridge holds this volume [m^3].
    PerBridge(f64),
    /// Saturation degree nu [-] spread equally over the bridges present at the start:
    /// V_b = nu V_pores / N_b, V_pores = box volume - solid volume (seed section 3.2).
    /// Bridges formed later (on contact) get the same V_b.
    Saturation(f64),
    /// No liquid yet: the stage starts without bridges and forms none until
    /// [`crate::distribute_liquid`] or [`crate::distribute_humidity`] places the liquid (a
    /// scene whose liquid comes from a distribute_liquid phase).
    Dry,
}

/// Parameters of the capillary stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapillaryParams {
    /// Surface tension gamma [N/m].
    pub surface_tension: f64,
    /// Contact angle theta [rad].
    pub contact_angle: f64,
    /// Formation rule.
    pub formation: Formation,
    /// Volume rule.
    pub volume: VolumeRule,
    /// Viscous bridge damping coefficient c [N s/m]: a force -c v_n n on i, v_n the
    /// approach speed (YADE's `dcap`); 0 switches it off (the seed neglects viscosity).
    pub viscous_damping: f64,
}

impl CapillaryParams {
    /// Checks the numbers.
    pub fn validate(&self) -> Result<(), EngineError> {
        require_positive("capillary.surface_tension", self.surface_tension)?;
        require_non_negative("capillary.contact_angle", self.contact_angle)?;
        require_non_negative("capillary.viscous_damping", self.viscous_damping)?;
        if let Formation::Condensation { cutoff_ratio } = self.formation {
            require_non_negative("capillary.cutoff_ratio", cutoff_ratio)?;
        }
        match self.volume {
            VolumeRule::PerBridge(v) => {
                require_positive("capillary.volume", v)?;
            }
            VolumeRule::Saturation(s) => {
                require_positive("capillary.saturation", s)?;
            }
            VolumeRule::Dry => {}
        }
        Ok(())
    }
}

/// One liquid bridge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bridge {
    /// First particle (i < j).
    pub i: u32,
    /// Second particle.
    pub j: u32,
    /// Liquid volume [m^3].
    pub volume: f64,
    /// Rupture gap [m] (infinity where the law gives none).
    pub rupture_gap: f64,
    /// Filling angle of the last evaluation [rad], where the stage knows it (NaN: not
    /// known; prepared forms do not compute it). Carried by checkpoints.
    pub hint: f64,
}

/// What the capillary stage computed for one bridge this step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BridgeEval {
    /// Force on i [N] (attraction: along +n, towards j).
    pub force: Vec3,
    /// Force magnitude [N] (attraction positive).
    pub magnitude: f64,
    /// Gap at this step [m].
    pub gap: f64,
    /// Whether the bridge ruptured this step.
    pub ruptured: bool,
}

impl BridgeEval {
    /// A live bridge's evaluation: its force on i [N], magnitude [N] and gap [m].
    #[inline(always)]
    pub(crate) fn live(force: Vec3, magnitude: f64, gap: f64) -> Self {
        BridgeEval {
            force,
            magnitude,
            gap,
            ruptured: false,
        }
    }

    /// The evaluation of a bridge that ruptured at `gap` [m]: no force.
    pub(crate) fn ruptured(gap: f64) -> Self {
        BridgeEval {
            gap,
            ruptured: true,
            ..BridgeEval::default()
        }
    }
}

/// The interface the engine's step uses; [`NoCapillary`] (zero-sized) or
/// [`CapillaryStage`].
pub trait Wetting: Send + Sync {
    /// Schedule entry, `None` when there is no stage.
    fn describe(&self) -> Option<String>;
    /// Interaction gap the pair search must cover [m].
    fn range(&self, max_radius: f64) -> f64;
    /// Forms the initial bridges (condensation) and fixes their volumes.
    fn initialise(
        &mut self,
        domain: &Domain,
        particles: &Particles,
        neighbours: &NeighbourList,
    ) -> Result<(), EngineError>;
    /// Runs the step's pass over the candidate pairs of `neighbours`: forms on-contact
    /// bridges, links the candidate pairs to the bridges (which must all be among them),
    /// then, in one loop, gives each pair's separation to the contact stage's `pass`
    /// (writing `force` and `history`, parallel to the pairs) and evaluates the pair's
    /// bridge with it; bridges that ruptured are marked dead ([`Wetting::settle`]).
    #[allow(clippy::too_many_arguments)]
    fn compute<P: PairPass>(
        &mut self,
        exec: &Exec,
        domain: &Domain,
        particles: &Particles,
        neighbours: &NeighbourList,
        pass: &P,
        force: &mut [P::Force],
        history: &mut [P::History],
    ) -> Result<(), EngineError>;
    /// Whether the next [`Wetting::compute`] writes every bridge's evaluation
    /// ([`Wetting::evaluations`]) or only those of the bridges that rupture (the forces are
    /// the same either way). A loop of steps asks for them at its last step only, the one
    /// observers read after it; the default (and after every loop, `Simulation::settle`) is to write them.
    fn record_evaluations(&mut self, _record: bool) {}
    /// The force on i of the bridge of candidate pair `k` of the neighbour list the last
    /// [`Wetting::compute`] was given: every bridge is a candidate pair, so the force
    /// gather adds it with the pair's contact force. `None` where the stage has no
    /// bridges at all ([`NoCapillary`]: the gather's addition compiles away); a stage
    /// with bridges gives zero (+0.0) for a pair without one, so that the gather adds
    /// without a branch and the sums keep their bits.
    fn pair_force(&self, k: usize) -> Option<Vec3>;
    /// Removes the bridges that ruptured since the last settle. Until then a ruptured
    /// bridge is dead where it stands (no force, not evaluated) and still listed by the
    /// views below; the engine settles at the end of every `advance` and `run` and before
    /// a neighbour rebuild, so that callers only ever see settled views.
    fn settle(&mut self);
    /// Live bridges.
    fn bridges(&self) -> &[Bridge];
    /// This step's evaluations, parallel to the bridges of the last compute (before
    /// ruptured bridges were removed); see [`Wetting::last_pairs`].
    fn evaluations(&self) -> &[BridgeEval];
    /// Pairs of the last evaluation, parallel to [`Wetting::evaluations`].
    fn last_pairs(&self) -> &[(u32, u32)];
    /// Liquid released by ruptured bridges [m^3].
    fn released_liquid(&self) -> f64;
    /// Replaces the bridges (restart from a checkpoint) for `n` particles.
    fn restore(&mut self, bridges: Vec<Bridge>, released: f64, n: usize) -> Result<(), EngineError>;
}

/// No capillary stage: zero-sized, every method a no-op.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoCapillary;

impl Wetting for NoCapillary {
    fn describe(&self) -> Option<String> {
        None
    }
    fn range(&self, _: f64) -> f64 {
        0.0
    }
    fn initialise(&mut self, _: &Domain, _: &Particles, _: &NeighbourList) -> Result<(), EngineError> {
        Ok(())
    }
    #[inline(always)]
    fn compute<P: PairPass>(
        &mut self,
        exec: &Exec,
        domain: &Domain,
        particles: &Particles,
        neighbours: &NeighbourList,
        pass: &P,
        force: &mut [P::Force],
        history: &mut [P::History],
    ) -> Result<(), EngineError> {
        each_pair(
            exec,
            domain,
            &particles.position,
            &neighbours.pairs,
            pass,
            force,
            history,
        );
        Ok(())
    }
    #[inline(always)]
    fn pair_force(&self, _: usize) -> Option<Vec3> {
        None
    }
    #[inline(always)]
    fn settle(&mut self) {}
    fn bridges(&self) -> &[Bridge] {
        &[]
    }
    fn evaluations(&self) -> &[BridgeEval] {
        &[]
    }
    fn last_pairs(&self) -> &[(u32, u32)] {
        &[]
    }
    fn released_liquid(&self) -> f64 {
        0.0
    }
    fn restore(&mut self, bridges: Vec<Bridge>, _: f64, _: usize) -> Result<(), EngineError> {
        if bridges.is_empty() {
            Ok(())
        } else {
            Err(EngineError::InvalidSetup(format!(
                "the checkpoint has {} bridges but the scene has no capillary stage",
                bridges.len()
            )))
        }
    }
}

/// The capillary stage with bridge law `L`.
#[derive(Debug, Clone)]
pub struct CapillaryStage<L> {
    /// The bridge law.
    pub law: L,
    /// Parameters.
    pub params: CapillaryParams,
    store: BridgeStore,
    cache: PreparedCache,
    volume_per_new_bridge: f64,
    /// Whether some bridge waits for its prepared form (after a restore).
    unprepared: bool,
}

impl<L: BridgeLaw> CapillaryStage<L> {
    /// A stage with no bridges yet (they form in [`Wetting::initialise`]).
    pub fn new(law: L, params: CapillaryParams) -> Result<Self, EngineError> {
        params.validate()?;
        Ok(CapillaryStage {
            law,
            params,
            store: BridgeStore::default(),
            cache: PreparedCache::new(),
            volume_per_new_bridge: match params.volume {
                VolumeRule::PerBridge(v) => v,
                VolumeRule::Saturation(_) | VolumeRule::Dry => f64::NAN,
            },
            unprepared: false,
        })
    }

    /// The index of the prepared form of a bridge of `volume` [m^3] between spheres of
    /// radii `r1`, `r2` [m] (bridge `i`-`j`, for the error), preparing it if no bridge with
    /// the same fixed inputs has one yet.
    fn form_of(&mut self, r1: f64, r2: f64, volume: f64, i: u32, j: u32) -> Result<u32, EngineError> {
        let spec = BridgeSpec {
            radius1: r1,
            radius2: r2,
            volume,
            contact_angle: self.params.contact_angle,
            surface_tension: self.params.surface_tension,
        };
        let law = &self.law;
        self.cache
            .get_or_prepare(&spec, |s| law.prepare(s))
            .map_err(|source| EngineError::BridgeLaw {
                i: i as usize,
                j: j as usize,
                source,
            })
    }

    fn make_bridge(
        &mut self,
        particles: &Particles,
        i: u32,
        j: u32,
        volume: f64,
    ) -> Result<(Bridge, u32), EngineError> {
        let (ri, rj) = (particles.radius[i as usize], particles.radius[j as usize]);
        let form = self.form_of(ri, rj, volume, i, j)?;
        Ok((
            Bridge {
                i,
                j,
                volume,
                rupture_gap: self.cache.forms()[form as usize].rupture_gap(),
                hint: f64::NAN,
            },
            form,
        ))
    }

    /// Number of bridges that ruptured so far.
    pub fn ruptures(&self) -> u64 {
        self.store.ruptures
    }

    /// Volume given to each bridge formed after the start [m^3].
    pub fn volume_per_bridge(&self) -> f64 {
        self.volume_per_new_bridge
    }

    /// Number of distinct prepared forms the bridges share.
    pub fn prepared_forms(&self) -> usize {
        self.cache.len()
    }

    /// Removes every bridge and the count of liquid released so far (before the liquid is
    /// placed again); the rupture count stays.
    pub(crate) fn remove_all_bridges(&mut self) {
        self.store.replace(Vec::new(), Vec::new());
        self.store.released = 0.0;
        self.unprepared = false;
    }
}

/// The unit normal from i to j and the gap s = |d| - R_i - R_j [m] of the pair (i, j).
#[inline(always)]
pub(crate) fn gap_of(domain: &Domain, particles: &Particles, i: usize, j: usize) -> (Vec3, f64) {
    let d = domain.min_image(particles.position[j] - particles.position[i]);
    normal_and_gap(d, d.norm2(), particles.radius[i], particles.radius[j])
}

/// The unit normal d / |d| and the gap |d| - R_i - R_j [m] of a pair at separation `d`
/// (|d|^2 = `dist2`): the one definition of a bridge's gap, for the pair pass and for
/// formation alike, so both see the same bits.
#[inline(always)]
pub(crate) fn normal_and_gap(d: Vec3, dist2: f64, ri: f64, rj: f64) -> (Vec3, f64) {
    let dist = dist2.sqrt();
    (d * (1.0 / dist), dist - ri - rj)
}

impl<L: BridgeLaw> Wetting for CapillaryStage<L> {
    fn describe(&self) -> Option<String> {
        let formation = match self.params.formation {
            Formation::Condensation { .. } => "condensation",
            Formation::OnContact => "on-contact",
        };
        Some(format!("capillary<{}, {}>", self.law.name(), formation))
    }

    fn range(&self, max_radius: f64) -> f64 {
        match self.params.formation {
            Formation::Condensation { cutoff_ratio } => cutoff_ratio * max_radius,
            Formation::OnContact => 0.0,
        }
    }

    fn initialise(
        &mut self,
        domain: &Domain,
        particles: &Particles,
        neighbours: &NeighbourList,
    ) -> Result<(), EngineError> {
        if self.params.volume == VolumeRule::Dry {
            self.remove_all_bridges();
            return Ok(());
        }
        let mut pairs = Vec::new();
        for &(i, j) in &neighbours.pairs {
            let (_, gap) = gap_of(domain, particles, i as usize, j as usize);
            let (ri, rj) = (particles.radius[i as usize], particles.radius[j as usize]);
            let window = match self.params.formation {
                Formation::Condensation { cutoff_ratio } => cutoff_ratio * 2.0 * ri * rj / (ri + rj),
                Formation::OnContact => 0.0,
            };
            if gap <= window {
                pairs.push((i, j));
            }
        }
        if let VolumeRule::Saturation(nu) = self.params.volume {
            if pairs.is_empty() {
                return Err(EngineError::InvalidSetup(
                    "capillary.saturation: no pair is within the formation range at the start, so the \
                     liquid cannot be spread over bridges"
                        .into(),
                ));
            }
            let pores = domain.volume() - particles.solid_volume();
            if pores <= 0.0 {
                return Err(EngineError::InvalidSetup(format!(
                    "capillary.saturation: pore volume {pores:e} m^3 is not positive (box volume minus solid volume)"
                )));
            }
            self.volume_per_new_bridge = nu * pores / pairs.len() as f64;
        }
        let v = self.volume_per_new_bridge;
        let mut records = Vec::with_capacity(pairs.len());
        let mut forms = Vec::with_capacity(pairs.len());
        for &(i, j) in &pairs {
            let (b, f) = self.make_bridge(particles, i, j, v)?;
            records.push(b);
            forms.push(f);
        }
        self.store.replace(records, forms);
        Ok(())
    }

    fn compute<P: PairPass>(
        &mut self,
        exec: &Exec,
        domain: &Domain,
        particles: &Particles,
        neighbours: &NeighbourList,
        pass: &P,
        force: &mut [P::Force],
        history: &mut [P::History],
    ) -> Result<(), EngineError> {
        if self.params.formation == Formation::OnContact && self.params.volume != VolumeRule::Dry {
            let mut new = Vec::new();
            for &(i, j) in &neighbours.pairs {
                let (_, gap) = gap_of(domain, particles, i as usize, j as usize);
                if gap <= 0.0 && !self.store.contains(i, j) {
                    new.push(self.make_bridge(particles, i, j, self.volume_per_new_bridge)?);
                }
            }
            self.store.insert(new);
        }
        if self.unprepared {
            let mut store = std::mem::take(&mut self.store);
            let result = store.prepare_missing(|b| {
                let (ri, rj) = (particles.radius[b.i as usize], particles.radius[b.j as usize]);
                let k = self.form_of(ri, rj, b.volume, b.i, b.j)?;
                b.rupture_gap = self.cache.forms()[k as usize].rupture_gap();
                Ok::<u32, EngineError>(k)
            });
            self.store = store;
            result?;
            self.unprepared = false;
        }
        let forms = self.cache.forms();
        self.store.evaluate(
            exec,
            domain,
            particles,
            self.params.viscous_damping,
            (
                #[inline(always)]
                |form, gap, _| forms[form as usize].force(gap),
                #[inline(always)]
                |form, gaps| forms[form as usize].force4(gaps),
            ),
            (neighbours, pass, force, history),
        )
    }

    fn settle(&mut self) {
        self.store.compact();
    }

    fn record_evaluations(&mut self, record: bool) {
        self.store.record = record;
    }

    #[inline(always)]
    fn pair_force(&self, k: usize) -> Option<Vec3> {
        Some(self.store.pair_force(k))
    }

    fn bridges(&self) -> &[Bridge] {
        self.store.records()
    }
    fn evaluations(&self) -> &[BridgeEval] {
        self.store.evaluations()
    }
    fn last_pairs(&self) -> &[(u32, u32)] {
        self.store.pairs()
    }
    fn released_liquid(&self) -> f64 {
        self.store.released
    }
    fn restore(&mut self, bridges: Vec<Bridge>, released: f64, n: usize) -> Result<(), EngineError> {
        check_restored(&bridges, n)?;
        if let Some(b) = bridges.first() {
            if self.volume_per_new_bridge.is_nan() {
                self.volume_per_new_bridge = b.volume;
            }
        }
        // The forms are prepared at the next evaluation, where the radii are known.
        let forms = vec![UNPREPARED; bridges.len()];
        self.unprepared = !bridges.is_empty();
        self.store.replace(bridges, forms);
        self.store.released = released;
        Ok(())
    }
}

/// Checks restored bridges: sorted by (i, j), each joining two of the `n` particles with
/// i < j, with a finite, non-negative volume. Shared by both capillary stages.
pub(crate) fn check_restored(bridges: &[Bridge], n: usize) -> Result<(), EngineError> {
    if !bridges.windows(2).all(|w| (w[0].i, w[0].j) < (w[1].i, w[1].j)) {
        return Err(EngineError::InvalidSetup(
            "checkpoint bridges must be sorted by (i, j)".into(),
        ));
    }
    if let Some(b) = bridges.iter().find(|b| b.i >= b.j || b.j as usize >= n) {
        return Err(EngineError::InvalidSetup(format!(
            "checkpoint bridge ({}, {}) does not join two of the {n} particles with i < j",
            b.i, b.j
        )));
    }
    if let Some(b) = bridges
        .iter()
        .find(|b| !(b.volume.is_finite() && b.volume >= 0.0))
    {
        return Err(EngineError::InvalidParameter {
            name: format!("checkpoint bridge ({}, {}) volume", b.i, b.j),
            value: b.volume,
            requirement: "finite and non-negative",
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{Composed, Coulomb, LinearSpringDashpot};
    use crate::particles::Sphere;
    use crate::sim::{Settings, Simulation};
    use caking_capillary::toroidal::Toroidal;
    use caking_packing::{pack, PackRequest, SizeDistribution};

    const R: f64 = 2.285e-6;

    /// A periodic REV of 300 spheres at porosity 0.5 (caking-packing, not relaxed, so the
    /// bridges pull it together and the list is rebuilt), wetted by condensation within
    /// 0.3 R at saturation 2.56 %, toroidal bridges, frictional contacts.
    fn wet_rev() -> Simulation<Composed<LinearSpringDashpot, Coulomb>, CapillaryStage<Toroidal>> {
        let request = PackRequest {
            count: 300,
            porosity: 0.5,
            sizes: SizeDistribution::Mono { radius: R },
            periodic: [true; 3],
            seed: 11,
        };
        let (packing, _) = pack(&request, &mut |_| {}).unwrap();
        let d = packing.domain();
        let domain = Domain::new(
            Vec3::new(d.min[0], d.min[1], d.min[2]),
            Vec3::new(d.max[0], d.max[1], d.max[2]),
            [true; 3],
        )
        .unwrap();
        let spheres: Vec<Sphere> = packing
            .centres()
            .iter()
            .zip(packing.radii())
            .map(|(c, &r)| Sphere::at_rest(Vec3::new(c[0], c[1], c[2]), r, 1500.0))
            .collect();
        let params = CapillaryParams {
            surface_tension: 0.072,
            contact_angle: 0.0,
            formation: Formation::Condensation { cutoff_ratio: 0.3 },
            volume: VolumeRule::Saturation(0.0256),
            viscous_damping: 0.0,
        };
        let contact = Composed {
            normal: LinearSpringDashpot::new(100.0, 1.0).unwrap(),
            tangential: Coulomb::new(0.3, 2.0 / 7.0, 1.0).unwrap(),
        };
        let stage = CapillaryStage::new(Toroidal::boundary(), params).unwrap();
        Simulation::new(
            Particles::new(&spheres).unwrap(),
            domain,
            contact,
            stage,
            Settings::new(5e-9),
        )
        .unwrap()
    }

    /// The bridges formed at the start: from then on the list need not hold the pairs
    /// across the condensation range without a bridge (they carry no force), and a run
    /// on the narrowed list has the bits of one on the whole range, while it visits fewer
    /// pairs.
    #[test]
    fn the_narrowed_candidate_list_gives_the_bits_of_the_whole_range() {
        let mut narrowed = wet_rev();
        let mut whole = wet_rev();
        whole.neighbours.widen();
        type Rev = Simulation<Composed<LinearSpringDashpot, Coulomb>, CapillaryStage<Toroidal>>;
        let bits = |sim: &Rev| -> Vec<[u64; 6]> {
            let p = &sim.particles;
            (0..p.len())
                .map(|i| {
                    let (x, f) = (p.position[i], p.force[i]);
                    [x.x, x.y, x.z, f.x, f.y, f.z].map(f64::to_bits)
                })
                .collect()
        };
        for _ in 0..8 {
            narrowed.run(100).unwrap();
            whole.run(100).unwrap();
            assert_eq!(bits(&narrowed), bits(&whole), "at step {}", narrowed.step);
            let pairs = |sim: &Rev| -> Vec<(u32, u32)> {
                sim.wetting().bridges().iter().map(|b| (b.i, b.j)).collect()
            };
            assert!(
                pairs(&narrowed) == pairs(&whole),
                "the bridges differ at step {}",
                narrowed.step
            );
        }
        assert!(
            narrowed.neighbours.builds > 3,
            "builds: {}",
            narrowed.neighbours.builds
        );
        assert_eq!(narrowed.neighbours.builds, whole.neighbours.builds - 1);
        let (a, b) = (narrowed.neighbours.pairs.len(), whole.neighbours.pairs.len());
        assert!(a < b, "narrowed {a} pairs, whole range {b}");
        assert!(narrowed.wetting().bridges().len() > 300);
    }

    /// A step whose moved particles bring no new pair within reach keeps the list
    /// ([`NeighbourList::covers`]): a run with that check has the bits of one that
    /// rebuilds whenever a particle moves beyond half the skin, with fewer builds.
    #[test]
    fn checking_the_moved_particles_gives_the_bits_of_rebuilding() {
        let mut checked = wet_rev();
        let mut rebuilt = wet_rev();
        rebuilt.neighbours.check_moved = false;
        type Rev = Simulation<Composed<LinearSpringDashpot, Coulomb>, CapillaryStage<Toroidal>>;
        let bits = |sim: &Rev| -> Vec<[u64; 9]> {
            let p = &sim.particles;
            (0..p.len())
                .map(|i| {
                    let (x, v, f) = (p.position[i], p.velocity[i], p.force[i]);
                    [x.x, x.y, x.z, v.x, v.y, v.z, f.x, f.y, f.z].map(f64::to_bits)
                })
                .collect()
        };
        for _ in 0..8 {
            checked.run(100).unwrap();
            rebuilt.run(100).unwrap();
            assert_eq!(bits(&checked), bits(&rebuilt), "at step {}", checked.step);
            assert_eq!(checked.wetting().ruptures(), rebuilt.wetting().ruptures());
        }
        let (a, b) = (checked.neighbours.builds, rebuilt.neighbours.builds);
        assert!(b > 5, "the case must rebuild: {b} builds");
        assert!(a < b, "checked {a} builds, rebuilt {b}");
    }

    /// A loop of steps writes the bridges' evaluations at its last step only (and those of
    /// the bridges that rupture): after it they are those of a loop of single steps, which
    /// writes them at every step, bit for bit, ruptured bridges included.
    #[test]
    fn a_loop_leaves_the_evaluations_of_its_last_step() {
        let mut looped = wet_rev();
        let mut stepped = wet_rev();
        let bits = |e: &[BridgeEval]| -> Vec<[u64; 6]> {
            e.iter()
                .map(|e| {
                    let f = e.force.to_array().map(f64::to_bits);
                    [
                        f[0],
                        f[1],
                        f[2],
                        e.magnitude.to_bits(),
                        e.gap.to_bits(),
                        u64::from(e.ruptured),
                    ]
                })
                .collect()
        };
        let ruptures = looped.wetting().ruptures();
        for _ in 0..4 {
            looped.run(150).unwrap();
            for _ in 0..150 {
                stepped.run(1).unwrap();
            }
            assert_eq!(
                bits(looped.wetting().evaluations()),
                bits(stepped.wetting().evaluations()),
                "at step {}",
                looped.step
            );
            assert!(!looped.wetting().evaluations().is_empty());
        }
        assert!(
            looped.wetting().ruptures() > ruptures,
            "no bridge ruptured: the test needs some"
        );
    }
}
