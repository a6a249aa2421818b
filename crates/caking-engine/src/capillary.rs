//! The capillary stage (seed eq. 6): liquid bridges with a life cycle, in their own store.
//!
//! A bridge joins two particles, keeps its liquid volume for its whole life (volume
//! controlled, as in the seed), and pulls the two centres together with the force its
//! [`BridgeLaw`] gives at the current gap. Wet pairs live in this stage's list only, so dry
//! pairs never enter the capillary loop. A bridge:
//! - forms by `condensation` (at the start, every pair with gap <= cut-off; the seed) or
//!   `on-contact` (when two particles touch; YADE, LIGGGHTS easo, MercuryDPM);
//! - survives separation, and ruptures when its gap exceeds the law's rupture gap
//!   ([`BridgeLaw::rupture_gap`], computed once at formation since the volume is fixed) or
//!   when the law answers [`NoBridgeReason::BeyondRupture`]. Its liquid is then counted as
//!   released ([`CapillaryStage::released_liquid`]); the total in bridges plus released is
//!   conserved. Other "no bridge" answers (e.g. outside the toroidal condensation window)
//!   give zero force for that step and keep the bridge;
//! - while the spheres overlap, the law is evaluated at gap 0 (the force stays at its
//!   contact value, as in LIGGGHTS easo; YADE instead switches it off), and the contact
//!   stage adds its repulsion on top.
//!
//! The bridges are tracked explicitly, so their force needs no pair search; the stage's
//! reported range is the condensation cut-off (the search must find those pairs at the
//! start) or 0 for on-contact formation.

use caking_capillary::{BridgeInput, BridgeLaw, BridgeOutcome, CapillaryError, LawVisitor, NoBridgeReason};

use crate::domain::Domain;
use crate::error::{require_non_negative, require_positive, EngineError};
use crate::exec::Exec;
use crate::neighbours::{Adjacency, NeighbourList};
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
            VolumeRule::PerBridge(v) => require_positive("capillary.volume", v)?,
            VolumeRule::Saturation(s) => require_positive("capillary.saturation", s)?,
        };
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
    /// Warm-start hint for laws with an inner solve (NaN: none).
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
    /// Whether the law failed (the error is recomputed, serially, for the report).
    pub failed: bool,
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
    /// Forms on-contact bridges, evaluates forces, removes ruptured bridges.
    fn compute(
        &mut self,
        exec: &Exec,
        domain: &Domain,
        particles: &Particles,
        neighbours: &NeighbourList,
    ) -> Result<(), EngineError>;
    /// Adds the bridge forces acting on particle `p` to `force`.
    fn add_forces(&self, p: usize, force: &mut Vec3);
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
    fn compute(&mut self, _: &Exec, _: &Domain, _: &Particles, _: &NeighbourList) -> Result<(), EngineError> {
        Ok(())
    }
    #[inline(always)]
    fn add_forces(&self, _: usize, _: &mut Vec3) {}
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
    bridges: Vec<Bridge>,
    eval: Vec<BridgeEval>,
    eval_pairs: Vec<(u32, u32)>,
    adjacency: Adjacency,
    volume_per_new_bridge: f64,
    released: f64,
    /// Whether `eval_pairs` must be refreshed from `bridges` at the next evaluation.
    pairs_stale: bool,
    /// Number of bridges that ruptured so far.
    pub ruptures: u64,
}

impl<L: BridgeLaw> CapillaryStage<L> {
    /// A stage with no bridges yet (they form in [`Wetting::initialise`]).
    pub fn new(law: L, params: CapillaryParams) -> Result<Self, EngineError> {
        params.validate()?;
        Ok(CapillaryStage {
            law,
            params,
            bridges: Vec::new(),
            eval: Vec::new(),
            eval_pairs: Vec::new(),
            adjacency: Adjacency::default(),
            volume_per_new_bridge: match params.volume {
                VolumeRule::PerBridge(v) => v,
                VolumeRule::Saturation(_) => f64::NAN,
            },
            released: 0.0,
            pairs_stale: true,
            ruptures: 0,
        })
    }

    fn input(&self, r1: f64, r2: f64, gap: f64, volume: f64) -> BridgeInput {
        BridgeInput {
            radius1: r1,
            radius2: r2,
            gap,
            volume,
            contact_angle: self.params.contact_angle,
            surface_tension: self.params.surface_tension,
        }
    }

    fn make_bridge(&self, particles: &Particles, i: u32, j: u32, volume: f64) -> Result<Bridge, EngineError> {
        let (ri, rj) = (particles.radius[i as usize], particles.radius[j as usize]);
        let rupture = self
            .law
            .rupture_gap(&self.input(ri, rj, 0.0, volume))
            .map_err(|source| EngineError::BridgeLaw {
                i: i as usize,
                j: j as usize,
                source,
            })?
            .unwrap_or(f64::INFINITY);
        Ok(Bridge {
            i,
            j,
            volume,
            rupture_gap: rupture,
            hint: f64::NAN,
        })
    }

    /// Volume given to each bridge formed after the start [m^3].
    pub fn volume_per_bridge(&self) -> f64 {
        self.volume_per_new_bridge
    }
}

#[inline(always)]
pub(crate) fn gap_of(domain: &Domain, particles: &Particles, i: usize, j: usize) -> (Vec3, f64) {
    let d = domain.min_image(particles.position[j] - particles.position[i]);
    let dist = d.norm();
    (d * (1.0 / dist), dist - particles.radius[i] - particles.radius[j])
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
        self.bridges = pairs
            .iter()
            .map(|&(i, j)| self.make_bridge(particles, i, j, v))
            .collect::<Result<_, _>>()?;
        self.adjacency = Adjacency::build(particles.len(), &self.bridge_pairs());
        self.pairs_stale = true;
        Ok(())
    }

    fn compute(
        &mut self,
        exec: &Exec,
        domain: &Domain,
        particles: &Particles,
        neighbours: &NeighbourList,
    ) -> Result<(), EngineError> {
        if let Formation::OnContact = self.params.formation {
            let mut new = Vec::new();
            for &(i, j) in &neighbours.pairs {
                let (_, gap) = gap_of(domain, particles, i as usize, j as usize);
                if gap <= 0.0
                    && self
                        .bridges
                        .binary_search_by(|b| (b.i, b.j).cmp(&(i, j)))
                        .is_err()
                {
                    new.push(self.make_bridge(particles, i, j, self.volume_per_new_bridge)?);
                }
            }
            if !new.is_empty() {
                self.bridges.extend(new);
                self.bridges.sort_by_key(|b| (b.i, b.j));
                self.adjacency = Adjacency::build(particles.len(), &self.bridge_pairs());
                self.pairs_stale = true;
            }
        }
        self.eval.resize(self.bridges.len(), BridgeEval::default());
        let (failed, ruptured) = self.law.visit(EvalLoop {
            exec,
            domain,
            particles,
            params: self.params,
            bridges: &mut self.bridges,
            eval: &mut self.eval,
        });
        if !failed {
            if self.pairs_stale {
                self.eval_pairs.clear();
                self.eval_pairs.extend(self.bridges.iter().map(|b| (b.i, b.j)));
                self.pairs_stale = false;
            }
            if !ruptured {
                return Ok(());
            }
        }
        if let Some(k) = self.eval.iter().position(|e| e.failed) {
            let b = self.bridges[k];
            let input = self.input(
                particles.radius[b.i as usize],
                particles.radius[b.j as usize],
                self.eval[k].gap.max(0.0),
                b.volume,
            );
            let mut hint = b.hint;
            let source = match self.law.evaluate_below_rupture(&input, b.rupture_gap, &mut hint) {
                Err(e) => e,
                Ok(_) => CapillaryError::NoConvergence {
                    solver: "bridge law",
                    detail: "failed in the parallel loop but not when repeated".into(),
                },
            };
            return Err(EngineError::BridgeLaw {
                i: b.i as usize,
                j: b.j as usize,
                source,
            });
        }
        {
            let (released, count) = drop_ruptured(&mut self.bridges, &mut self.eval);
            self.released += released;
            self.ruptures += count;
            self.eval_pairs.clear();
            self.eval_pairs.extend(self.bridges.iter().map(|b| (b.i, b.j)));
            self.adjacency.rebuild(particles.len(), &self.eval_pairs);
        }
        Ok(())
    }

    #[inline]
    fn add_forces(&self, p: usize, force: &mut Vec3) {
        add_bridge_forces(&self.adjacency, &self.eval, p, force);
    }

    fn bridges(&self) -> &[Bridge] {
        &self.bridges
    }
    fn evaluations(&self) -> &[BridgeEval] {
        &self.eval
    }
    fn last_pairs(&self) -> &[(u32, u32)] {
        &self.eval_pairs
    }
    fn released_liquid(&self) -> f64 {
        self.released
    }
    fn restore(&mut self, bridges: Vec<Bridge>, released: f64, n: usize) -> Result<(), EngineError> {
        if !bridges.windows(2).all(|w| (w[0].i, w[0].j) < (w[1].i, w[1].j)) {
            return Err(EngineError::InvalidSetup(
                "checkpoint bridges must be sorted by (i, j)".into(),
            ));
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
        self.bridges = bridges;
        self.released = released;
        self.eval_pairs = self.bridge_pairs();
        self.pairs_stale = false;
        self.adjacency = Adjacency::build(n, &self.eval_pairs);
        self.eval.clear();
        self.eval.resize(self.bridges.len(), BridgeEval::default());
        if let Some(b) = self.bridges.first() {
            if self.volume_per_new_bridge.is_nan() {
                self.volume_per_new_bridge = b.volume;
            }
        }
        Ok(())
    }
}

/// Removes the bridges whose evaluation says ruptured, and their evaluations, keeping the
/// order of the rest (forces of this step come from `eval`, ruptured ones are zero; the
/// gather walks the live list, so the evaluations must match it). Returns the liquid of the
/// removed bridges [m^3] and their count. Shared by the fixed-volume and constant-suction
/// stages.
pub(crate) fn drop_ruptured(bridges: &mut Vec<Bridge>, eval: &mut Vec<BridgeEval>) -> (f64, u64) {
    let mut k = 0;
    let (mut released, mut count) = (0.0, 0);
    bridges.retain(|b| {
        let keep = !eval[k].ruptured;
        if !keep {
            released += b.volume;
            count += 1;
        }
        k += 1;
        keep
    });
    eval.retain(|e| !e.ruptured);
    (released, count)
}

/// Adds to `force` the bridge forces on particle `p`: `adjacency` lists its bridges as
/// `2 k + (0 if p is the bridge's i, 1 if its j)`, `eval[k].force` acts on i, minus it on j.
#[inline(always)]
pub(crate) fn add_bridge_forces(adjacency: &Adjacency, eval: &[BridgeEval], p: usize, force: &mut Vec3) {
    for &e in adjacency.of(p) {
        let f = eval[(e >> 1) as usize].force;
        if e & 1 == 0 {
            *force += f;
        } else {
            *force -= f;
        }
    }
}

impl<L> CapillaryStage<L> {
    fn bridge_pairs(&self) -> Vec<(u32, u32)> {
        self.bridges.iter().map(|b| (b.i, b.j)).collect()
    }
}

/// The per-bridge evaluation loop, compiled once per concrete law (through
/// [`BridgeLaw::visit`], so a run-time [`caking_capillary::AnyLaw`] dispatches once per step, not
/// once per bridge). Returns whether some law call failed and whether some bridge ruptured.
struct EvalLoop<'a> {
    exec: &'a Exec,
    domain: &'a Domain,
    particles: &'a Particles,
    params: CapillaryParams,
    bridges: &'a mut [Bridge],
    eval: &'a mut [BridgeEval],
}

impl LawVisitor for EvalLoop<'_> {
    type Output = (bool, bool);

    fn visit<L: BridgeLaw>(self, law: &L) -> (bool, bool) {
        let EvalLoop {
            exec,
            domain,
            particles,
            params,
            bridges,
            eval,
        } = self;
        let failed = std::sync::atomic::AtomicBool::new(false);
        let ruptured = std::sync::atomic::AtomicBool::new(false);
        let flag = |f: &std::sync::atomic::AtomicBool| f.store(true, std::sync::atomic::Ordering::Relaxed);
        exec.for_each_mut2(
            bridges,
            eval,
            #[inline(always)]
            |_, b, out| {
                let (i, j) = (b.i as usize, b.j as usize);
                let (normal, gap) = gap_of(domain, particles, i, j);
                *out = BridgeEval {
                    gap,
                    ..BridgeEval::default()
                };
                if gap > b.rupture_gap {
                    out.ruptured = true;
                    flag(&ruptured);
                    return;
                }
                let input = BridgeInput {
                    radius1: particles.radius[i],
                    radius2: particles.radius[j],
                    // Never NaN: a NaN gap gives 0 here, and the non-finite check of the
                    // positions stops the step.
                    gap: gap.max(0.0),
                    volume: b.volume,
                    contact_angle: params.contact_angle,
                    surface_tension: params.surface_tension,
                };
                // The fixed inputs were validated when the bridge formed (`rupture_gap`) or was
                // restored (volume checked); the gap is finite and non-negative.
                match law.evaluate_prevalidated(&input, b.rupture_gap, &mut b.hint) {
                    Ok(BridgeOutcome::Bridge(f)) => {
                        out.magnitude = f.force;
                        out.force = normal * f.force;
                        if params.viscous_damping > 0.0 {
                            let approach = (particles.velocity[i] - particles.velocity[j]).dot(normal);
                            out.force -= normal * (params.viscous_damping * approach);
                        }
                    }
                    Ok(BridgeOutcome::NoBridge(NoBridgeReason::BeyondRupture)) => {
                        out.ruptured = true;
                        flag(&ruptured);
                    }
                    Ok(BridgeOutcome::NoBridge(_)) => {}
                    Err(_) => {
                        out.failed = true;
                        flag(&failed);
                    }
                }
            },
        );
        (failed.into_inner(), ruptured.into_inner())
    }
}
