//! The capillary stage at constant suction (humidity via Kelvin): each bridge's Laplace
//! pressure is fixed by the relative humidity, its liquid volume follows from the geometry
//! at every step, and the liquid held in bridges is tracked as it changes.
//!
//! In equilibrium with vapour at relative humidity (water activity) a_w, a meniscus has the
//! suction Dp = p_gas - p_liquid = -(R_g T / V_m) ln a_w (Kelvin, seed eq. 2; physics.md
//! section 5; [`caking_capillary::kelvin::Liquid::suction_from_activity`]). The bridge is
//! then the one of that suction at the current gap: [`SuctionLaw::at_suction`] gives its
//! filling angle, force and volume (toroidal: seed eqs. 1-4 solved for psi at given Dp;
//! exact: the Young-Laplace profile). Every bridge shares the suction, so a bridge's force
//! and volume are functions of its gap alone for a given pair of radii: the stage prepares
//! them once per radius pair ([`PreparedSuction`], interpolants built to a stated error
//! bound) and evaluates the prepared form each step, in the same bridge store as the
//! fixed-volume stage. Unlike [`crate::CapillaryStage`] (volume-controlled,
//! the seed's rule), the volume is not conserved: liquid condenses into a bridge or
//! evaporates from it as the gap changes, as in the constant-humidity ("open system",
//! drained) regime of Lian et al. 1993 and Pitois et al. 2000.
//!
//! A bridge
//! - forms by [`Formation::Condensation`] (at the start, every pair with gap <= cut-off
//!   where a bridge of this suction exists) or [`Formation::OnContact`] (when two spheres
//!   touch and a bridge exists at gap 0);
//! - ruptures when no bridge of this suction exists at its gap (the law answers `None`:
//!   toroidal, the condensation window closed or the suction above its maximum); its last
//!   volume is counted as evaporated ([`Wetting::released_liquid`]);
//! - while the spheres overlap, is evaluated at gap 0 (as in the volume-controlled stage).
//!
//! [`Bridge::volume`] holds the volume of the last evaluation, so the observers' liquid in
//! bridges (the sum of the volumes) follows the condensation and evaporation;
//! [`ConstantSuctionStage::liquid_in_bridges`] gives the same sum.
//!
//! The suction laws take equal spheres; for unequal radii the stage passes the effective
//! radius R* = 2 R1 R2 / (R1 + R2) (physics.md section 1, the closed forms' convention), an
//! approximation.

use caking_capillary::kelvin::Liquid;
use caking_capillary::{BridgeLaw, PreparedCache, PreparedSuction, SuctionLaw};

use crate::bridges::{BridgeStore, UNPREPARED};
use crate::capillary::{check_restored, gap_of, Bridge, BridgeEval, Formation, Wetting};
use crate::domain::Domain;
use crate::error::{require_non_negative, require_positive, EngineError};
use crate::exec::Exec;
use crate::neighbours::NeighbourList;
use crate::pair_pass::PairPass;
use crate::particles::Particles;
use crate::vec3::Vec3;

/// Parameters of the constant-suction capillary stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuctionParams {
    /// Surface tension gamma [N/m].
    pub surface_tension: f64,
    /// Contact angle theta [rad].
    pub contact_angle: f64,
    /// Suction Dp = p_gas - p_liquid [Pa] (>= 0: a concave bridge).
    pub suction: f64,
    /// Formation rule.
    pub formation: Formation,
    /// Viscous bridge damping coefficient c [N s/m] (as in
    /// [`crate::CapillaryParams::viscous_damping`]); 0 switches it off.
    pub viscous_damping: f64,
}

impl SuctionParams {
    /// The parameters at relative humidity `relative_humidity` a_w in (0, 1] over the
    /// liquid `liquid` (its surface tension is the bridges'): suction
    /// Dp = -(R_g T / V_m) ln a_w (Kelvin, seed eq. 2). Water at 25 C and a_w = 0.99 give
    /// Dp = 1.379 MPa, a Kelvin radius 2 gamma / Dp = 0.1044 um (physics.md section 5:
    /// u* = Dp R / gamma = 43.8 for R = 2.285 um).
    pub fn from_humidity(
        liquid: &Liquid,
        relative_humidity: f64,
        contact_angle: f64,
        formation: Formation,
        viscous_damping: f64,
    ) -> Result<Self, EngineError> {
        crate::error::require_humidity("capillary.humidity", relative_humidity)?;
        let suction = liquid
            .suction_from_activity(relative_humidity)
            .map_err(|e| EngineError::InvalidSetup(format!("capillary.humidity: {e}")))?;
        let p = SuctionParams {
            surface_tension: liquid.surface_tension,
            contact_angle,
            // -ln(1) = 0 exactly; max() keeps -0.0 out.
            suction: suction.max(0.0),
            formation,
            viscous_damping,
        };
        p.validate()?;
        Ok(p)
    }

    /// Checks the numbers.
    pub fn validate(&self) -> Result<(), EngineError> {
        require_positive("capillary.surface_tension", self.surface_tension)?;
        require_non_negative("capillary.contact_angle", self.contact_angle)?;
        require_non_negative("capillary.suction", self.suction)?;
        require_non_negative("capillary.viscous_damping", self.viscous_damping)?;
        if let Formation::Condensation { cutoff_ratio } = self.formation {
            require_non_negative("capillary.cutoff_ratio", cutoff_ratio)?;
        }
        Ok(())
    }
}

/// The capillary stage at constant suction with the suction law `L` (see the module docs).
#[derive(Debug, Clone)]
pub struct ConstantSuctionStage<L> {
    /// The bridge law (its suction form).
    pub law: L,
    /// Parameters.
    pub params: SuctionParams,
    store: BridgeStore,
    cache: PreparedCache<PreparedSuction>,
    /// Whether some bridge waits for its prepared form (after a restore).
    unprepared: bool,
}

/// Effective radius R* = 2 R1 R2 / (R1 + R2) [m].
fn effective_radius(r1: f64, r2: f64) -> f64 {
    2.0 * r1 * r2 / (r1 + r2)
}

impl<L: SuctionLaw + BridgeLaw> ConstantSuctionStage<L> {
    /// Number of bridges that ruptured so far.
    pub fn ruptures(&self) -> u64 {
        self.store.ruptures
    }

    /// A stage with no bridges yet (they form in [`Wetting::initialise`]). Fails when the
    /// law has no suction form (a closed form inside an [`caking_capillary::AnyLaw`]).
    pub fn new(law: L, params: SuctionParams) -> Result<Self, EngineError> {
        params.validate()?;
        if !law.has_suction_form() {
            return Err(EngineError::InvalidSetup(format!(
                "capillary.law: '{}' has no constant-suction form (humidity needs toroidal, \
                 toroidal-gorge or young-laplace)",
                law.name()
            )));
        }
        Ok(ConstantSuctionStage {
            law,
            params,
            store: BridgeStore::default(),
            cache: PreparedCache::new(),
            unprepared: false,
        })
    }

    /// Liquid held in the bridges now [m^3] (the sum of their last volumes).
    pub fn liquid_in_bridges(&self) -> f64 {
        self.store.records().iter().map(|b| b.volume).sum()
    }

    /// Number of distinct prepared forms (one per effective radius).
    pub fn prepared_forms(&self) -> usize {
        self.cache.len()
    }

    /// The index of the prepared form of a bridge between particles `i` and `j`, preparing
    /// it the first time a pair of its effective radius asks.
    fn form_of(&mut self, particles: &Particles, i: usize, j: usize) -> Result<u32, EngineError> {
        let r = effective_radius(particles.radius[i], particles.radius[j]);
        let p = self.params;
        let key = [
            r.to_bits(),
            p.suction.to_bits(),
            p.contact_angle.to_bits(),
            p.surface_tension.to_bits(),
            0,
        ];
        let law = &self.law;
        self.cache
            .get_or_insert_with(key, || {
                PreparedSuction::build(law, r, p.suction, p.contact_angle, p.surface_tension)
            })
            .map_err(|source| EngineError::BridgeLaw { i, j, source })
    }

    /// The bridge between `i` and `j` at `gap` [m] (negative: evaluated at 0) with its form,
    /// or `None` where no bridge of this suction exists there.
    fn form(
        &mut self,
        particles: &Particles,
        i: u32,
        j: u32,
        gap: f64,
    ) -> Result<Option<(Bridge, u32)>, EngineError> {
        let k = self.form_of(particles, i as usize, j as usize)?;
        let form = &self.cache.forms()[k as usize];
        Ok(form.at(gap.max(0.0)).map(|s| {
            (
                Bridge {
                    i,
                    j,
                    volume: s.volume,
                    rupture_gap: form.max_gap(),
                    hint: f64::NAN,
                },
                k,
            )
        }))
    }
}

impl<L: SuctionLaw + BridgeLaw> Wetting for ConstantSuctionStage<L> {
    fn describe(&self) -> Option<String> {
        let formation = match self.params.formation {
            Formation::Condensation { .. } => "condensation",
            Formation::OnContact => "on-contact",
        };
        Some(format!(
            "capillary<{}, {}, constant suction {:.4e} Pa>",
            self.law.name(),
            formation,
            self.params.suction
        ))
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
        let (mut records, mut forms) = (Vec::new(), Vec::new());
        for &(i, j) in &neighbours.pairs {
            let (_, gap) = gap_of(domain, particles, i as usize, j as usize);
            let (ri, rj) = (particles.radius[i as usize], particles.radius[j as usize]);
            let window = match self.params.formation {
                Formation::Condensation { cutoff_ratio } => cutoff_ratio * effective_radius(ri, rj),
                Formation::OnContact => 0.0,
            };
            if gap <= window {
                if let Some((b, k)) = self.form(particles, i, j, gap)? {
                    records.push(b);
                    forms.push(k);
                }
            }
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
        if let Formation::OnContact = self.params.formation {
            let mut new = Vec::new();
            for &(i, j) in &neighbours.pairs {
                let (_, gap) = gap_of(domain, particles, i as usize, j as usize);
                if gap <= 0.0 && !self.store.contains(i, j) {
                    if let Some(b) = self.form(particles, i, j, gap)? {
                        new.push(b);
                    }
                }
            }
            self.store.insert(new);
        }
        if self.unprepared {
            let mut store = std::mem::take(&mut self.store);
            let result = store.prepare_missing(|b| self.form_of(particles, b.i as usize, b.j as usize));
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
                |form, gap, b| {
                    forms[form as usize].at(gap).map(|s| {
                        b.volume = s.volume;
                        s.force
                    })
                },
                // Each bridge's volume follows its gap: one bridge at a time.
                |_, _| None,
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
    /// Liquid of the bridges that ruptured, at their last volume [m^3] (evaporated).
    fn released_liquid(&self) -> f64 {
        self.store.released
    }
    fn restore(&mut self, bridges: Vec<Bridge>, released: f64, n: usize) -> Result<(), EngineError> {
        check_restored(&bridges, n)?;
        let forms = vec![UNPREPARED; bridges.len()];
        self.unprepared = !bridges.is_empty();
        self.store.replace(bridges, forms);
        self.store.released = released;
        Ok(())
    }
}
