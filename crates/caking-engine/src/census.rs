//! What Rumpf's model assumes, counted on the failure plane of a tensile test: the bridges
//! and contacts that cross the plane z = z_mid of [`crate::tensile::measure`], their forces
//! and orientations, and the state of every bridge ([`PlaneCensus`], taken at each new peak
//! of a pull).
//!
//! Rumpf (1958; physics.md section 8) writes the strength of an isotropic random packing of
//! spheres of diameter d, porosity eps, coordination k and mean bond force F as
//! sigma_R = (1 - eps) k F / (pi d^2). Its derivation counts, per unit area of a plane, the
//! bonds of length d crossing it, n_R = N_v (k / 2) d <|cos theta|> = 3 (1 - eps) k /
//! (2 pi d^2) (N_v = 6 (1 - eps) / (pi d^3) spheres per volume, <|cos theta|> = 1/2 over
//! isotropic orientations), each carrying on average the normal component
//! F <cos^2 theta> / <|cos theta|> = (2/3) F, and no contact force across the plane.
//! [`PlaneCensus::decompose`] writes the measured cross-section stress as sigma_R times one
//! factor per assumption; each factor is 1 where the assumption holds, and their product
//! is the measured ratio sigma / sigma_R exactly (up to rounding).

use serde::{Deserialize, Serialize};

use crate::capillary::Wetting;
use crate::contact::ContactLaw;
use crate::sim::Simulation;
use crate::tensile::{lower_z_force, Layers};

/// The bridges and contacts crossing the failure plane in one state (forces of the last
/// step). Forces are z-components on the particle below the plane, so a bridge's pull is
/// positive (tension) and a contact's push negative.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlaneCensus {
    /// Height of the plane [m] (the middle between the layers).
    pub plane_z: f64,
    /// Cross-section of the box [m^2].
    pub area: f64,
    /// Particles.
    pub particles: usize,
    /// Bridges evaluated this step (those that ruptured in it included, at zero force).
    pub bridges: usize,
    /// Bridges whose gap is positive (the spheres apart, the bridge stretched).
    pub bridges_open: usize,
    /// Bridges that ruptured in this step.
    pub bridges_ruptured_now: usize,
    /// Sum of the bridge force magnitudes, over every bridge [N].
    pub bridge_force_sum: f64,
    /// Bridges joining a particle below the plane to one above it.
    pub bridges_crossing: usize,
    /// Sum of the crossing bridges' force magnitudes [N].
    pub crossing_force_sum: f64,
    /// Sum of the crossing bridges' z-forces on the lower particle [N] (positive).
    pub crossing_pull: f64,
    /// Contacts crossing the plane.
    pub contacts_crossing: usize,
    /// Sum of the crossing contacts' z-forces on the lower particle [N] (negative when
    /// they push).
    pub contact_push: f64,
}

/// [`PlaneCensus::decompose`]: the measured cross-section stress against Rumpf's, factor by
/// factor (module docs). `sigma = sigma_rumpf * count * force * orientation * contacts`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RumpfFactors {
    /// Rumpf's strength (1 - eps) k F / (pi d^2) [Pa], k and F of this state.
    pub sigma_rumpf: f64,
    /// The measured cross-section stress (bridges and contacts) [Pa].
    pub sigma: f64,
    /// The bridges-only cross-section stress [Pa].
    pub sigma_bridges: f64,
    /// Crossing bridges per area over Rumpf's 3 (1 - eps) k / (2 pi d^2).
    pub count: f64,
    /// Mean force of the crossing bridges over the mean bridge force F.
    pub force: f64,
    /// Sum of the crossing z-forces over the sum of their magnitudes, over Rumpf's 2/3.
    pub orientation: f64,
    /// sigma / sigma_bridges: what the contacts across the plane leave of the bridges' pull.
    pub contacts: f64,
    /// The share of bridges that are stretched (positive gap).
    pub open_share: f64,
}

impl RumpfFactors {
    /// The product of the four factors (equal to `sigma / sigma_rumpf` up to rounding).
    pub fn product(&self) -> f64 {
        self.count * self.force * self.orientation * self.contacts
    }
}

impl PlaneCensus {
    /// Coordination k = 2 N_b / N.
    pub fn coordination(&self) -> f64 {
        2.0 * self.bridges as f64 / self.particles as f64
    }

    /// Mean bridge force F [N] (0 without bridges).
    pub fn mean_bridge_force(&self) -> f64 {
        if self.bridges == 0 {
            0.0
        } else {
            self.bridge_force_sum / self.bridges as f64
        }
    }

    /// The decomposition against Rumpf for a packing of `porosity` and sphere `diameter`
    /// [m]; `None` when a factor is undefined (no bridge, none crossing, no pull).
    pub fn decompose(&self, porosity: f64, diameter: f64) -> Option<RumpfFactors> {
        let (k, f) = (self.coordination(), self.mean_bridge_force());
        let d2 = diameter * diameter;
        let sigma_rumpf = (1.0 - porosity) * k * f / (std::f64::consts::PI * d2);
        let n_rumpf = 1.5 * (1.0 - porosity) * k / (std::f64::consts::PI * d2);
        let crossing = self.bridges_crossing as f64;
        let sigma_bridges = self.crossing_pull / self.area;
        let sigma = (self.crossing_pull + self.contact_push) / self.area;
        let factors = RumpfFactors {
            sigma_rumpf,
            sigma,
            sigma_bridges,
            count: crossing / self.area / n_rumpf,
            force: self.crossing_force_sum / crossing / f,
            orientation: self.crossing_pull / self.crossing_force_sum / (2.0 / 3.0),
            contacts: sigma / sigma_bridges,
            open_share: self.bridges_open as f64 / self.bridges as f64,
        };
        let finite = [
            factors.sigma_rumpf,
            factors.count,
            factors.force,
            factors.orientation,
            factors.contacts,
        ]
        .iter()
        .all(|v| v.is_finite() && *v != 0.0);
        (finite && porosity > 0.0 && porosity < 1.0 && diameter > 0.0).then_some(factors)
    }
}

/// The census of the current state on the plane of [`crate::tensile::measure`] at top-layer
/// `displacement` [m].
pub fn census<C: ContactLaw, W: Wetting>(
    sim: &Simulation<C, W>,
    layers: &Layers,
    displacement: f64,
) -> PlaneCensus {
    let p = &sim.particles;
    let l = sim.domain.lengths();
    let plane_z = 0.5 * (layers.z_bottom + layers.z_top + displacement);
    let crossing = |i: usize, j: usize, f_on_i: f64| lower_z_force(&p.position, plane_z, i, j, f_on_i);
    let mut c = PlaneCensus {
        plane_z,
        area: l.x * l.y,
        particles: p.len(),
        bridges: 0,
        bridges_open: 0,
        bridges_ruptured_now: 0,
        bridge_force_sum: 0.0,
        bridges_crossing: 0,
        crossing_force_sum: 0.0,
        crossing_pull: 0.0,
        contacts_crossing: 0,
        contact_push: 0.0,
    };
    for (k, &(i, j)) in sim.neighbours.pairs.iter().enumerate() {
        let pf = &sim.pair_force[k];
        if pf.touching() {
            if let Some(f) = crossing(i as usize, j as usize, pf.force.z) {
                c.contacts_crossing += 1;
                c.contact_push += f;
            }
        }
    }
    let evals = sim.wetting.evaluations();
    for (&(i, j), e) in sim.wetting.last_pairs().iter().zip(evals) {
        c.bridges += 1;
        c.bridges_open += usize::from(e.gap > 0.0);
        c.bridges_ruptured_now += usize::from(e.ruptured);
        c.bridge_force_sum += e.magnitude;
        if let Some(f) = crossing(i as usize, j as usize, e.force.z) {
            c.bridges_crossing += 1;
            c.crossing_force_sum += e.magnitude;
            c.crossing_pull += f;
        }
    }
    c
}
