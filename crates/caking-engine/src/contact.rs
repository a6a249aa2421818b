//! Contact laws: a normal model composed with a tangential model (seed eq. 5).
//!
//! A law is `Composed<N, T>`: `N` a [`NormalModel`] ([`LinearSpringDashpot`] or [`Hertz`]),
//! `T` a [`TangentialModel`] ([`Coulomb`] or the zero-sized [`Off`], whose history is `()`).
//! The engine is generic over the composed law, so the choice is made once (when the scene
//! is lowered) and the pair loop has no branch on it.
//!
//! Sign conventions: `normal` is the unit vector from particle i to particle j, `overlap`
//! is R_i + R_j - |x_j - x_i| (positive when touching), `normal_speed` is the approach
//! speed (v_i - v_j) . n (positive when approaching). Forces are returned as the force on
//! particle i; particle j receives the opposite.

use crate::error::{require_non_negative, require_positive, EngineError};
use crate::lanes::{gather, greater, positive_part, Lanes, Vec3x4, LANES};
use crate::vec3::Vec3;

/// What a pair contributes, for one step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairGeometry {
    /// Unit normal from i to j.
    pub normal: Vec3,
    /// Overlap delta_n = R_i + R_j - d [m] (positive when touching).
    pub overlap: f64,
    /// Relative velocity of i with respect to j at the contact point [m/s]:
    /// v_i - v_j + (R_i w_i + R_j w_j) x n.
    pub relative_velocity: Vec3,
    /// Reduced mass m* = m_i m_j / (m_i + m_j) [kg] (m_i for a wall).
    pub reduced_mass: f64,
    /// Effective radius R* = R_i R_j / (R_i + R_j) [m] (R_i for a wall).
    pub reduced_radius: f64,
}

/// The [`PairGeometry`] of four pairs, one per lane ([`crate::lanes`]).
#[derive(Debug, Clone, Copy)]
pub struct PairGeometry4 {
    /// Unit normal from i to j.
    pub normal: Vec3x4,
    /// Overlap [m].
    pub overlap: Lanes,
    /// Relative velocity at the contact point [m/s].
    pub relative_velocity: Vec3x4,
    /// Reduced mass [kg].
    pub reduced_mass: Lanes,
    /// Effective radius [m].
    pub reduced_radius: Lanes,
}

/// A normal force model.
pub trait NormalModel: Send + Sync + Clone {
    /// Name in schedules (`linear`, `hertz`).
    fn name(&self) -> &'static str;
    /// Repulsive normal force magnitude along -n on i [N] (may be negative when the
    /// dashpot pulls during unloading, as in the seed's eq. 5), and the tangent stiffness
    /// dF/d(delta) [N/m] at this overlap, for an overlap > 0.
    fn force(&self, overlap: f64, normal_speed: f64, reduced_mass: f64, reduced_radius: f64) -> (f64, f64);
    /// [`NormalModel::force`] of four pairs, one per lane, with its operations in its order
    /// (the same bits lane by lane); by default lane by lane.
    #[inline(always)]
    fn force4(
        &self,
        overlap: Lanes,
        normal_speed: Lanes,
        reduced_mass: Lanes,
        reduced_radius: Lanes,
    ) -> (Lanes, Lanes) {
        let (o, v, m, r) = (
            overlap.to_array(),
            normal_speed.to_array(),
            reduced_mass.to_array(),
            reduced_radius.to_array(),
        );
        let each: [(f64, f64); LANES] = std::array::from_fn(|l| self.force(o[l], v[l], m[l], r[l]));
        (gather(|l| each[l].0), gather(|l| each[l].1))
    }
    /// Elastic energy stored at `overlap` [J].
    fn energy(&self, overlap: f64, reduced_radius: f64) -> f64;
    /// Duration of an undamped contact pi sqrt(m*/k) [s] with the stiffness it has at a
    /// reference overlap (linear: exact; Hertz: at 1e-3 R*).
    fn contact_time(&self, reduced_mass: f64, reduced_radius: f64) -> f64;
    /// Damping ratio zeta of the dashpot, relative to the pair's reduced mass [-].
    fn damping_ratio(&self) -> f64 {
        0.0
    }
}

/// Linear spring-dashpot F = K delta + C v_n with C = 2 zeta sqrt(K m*) (seed eq. 5; the
/// seed takes zeta = 1, critical damping).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearSpringDashpot {
    /// Normal stiffness K_n [N/m].
    pub stiffness: f64,
    /// Damping ratio zeta [-] (1 = critical, the seed's value).
    pub damping_ratio: f64,
}

impl LinearSpringDashpot {
    /// A validated model (stiffness > 0, damping ratio >= 0).
    pub fn new(stiffness: f64, damping_ratio: f64) -> Result<Self, EngineError> {
        Ok(Self {
            stiffness: require_positive("contact.stiffness", stiffness)?,
            damping_ratio: require_non_negative("contact.damping_ratio", damping_ratio)?,
        })
    }
}

impl NormalModel for LinearSpringDashpot {
    fn name(&self) -> &'static str {
        "linear"
    }
    #[inline(always)]
    fn force(&self, overlap: f64, normal_speed: f64, reduced_mass: f64, _r: f64) -> (f64, f64) {
        // sqrt(K) sqrt(m*) rather than sqrt(K m*): sqrt(K) is loop-invariant and sqrt(m*) is
        // shared with the tangential dashpot once both are inlined in the pair loop.
        let c = 2.0 * self.damping_ratio * self.stiffness.sqrt() * reduced_mass.sqrt();
        (self.stiffness * overlap + c * normal_speed, self.stiffness)
    }
    #[inline(always)]
    fn force4(&self, overlap: Lanes, normal_speed: Lanes, reduced_mass: Lanes, _r: Lanes) -> (Lanes, Lanes) {
        let c = Lanes::splat(2.0 * self.damping_ratio * self.stiffness.sqrt()) * reduced_mass.sqrt();
        let k = Lanes::splat(self.stiffness);
        (k * overlap + c * normal_speed, k)
    }
    fn energy(&self, overlap: f64, _r: f64) -> f64 {
        0.5 * self.stiffness * overlap * overlap
    }
    fn contact_time(&self, reduced_mass: f64, _r: f64) -> f64 {
        std::f64::consts::PI * (reduced_mass / self.stiffness).sqrt()
    }
    fn damping_ratio(&self) -> f64 {
        self.damping_ratio
    }
}

/// Hertz normal force F = 4/3 E* sqrt(R*) delta^(3/2) + C v_n, with C = 2 zeta sqrt(k m*)
/// and k = 2 E* sqrt(R* delta) the tangent stiffness (Johnson 1985, eq. 4.23; the damping
/// form is the one LIGGGHTS' `hertz` uses up to its constant).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hertz {
    /// Effective Young's modulus E* = E / (2 (1 - nu^2)) for equal materials [Pa].
    pub effective_modulus: f64,
    /// Damping ratio zeta [-].
    pub damping_ratio: f64,
}

impl Hertz {
    /// A validated model.
    pub fn new(effective_modulus: f64, damping_ratio: f64) -> Result<Self, EngineError> {
        Ok(Self {
            effective_modulus: require_positive("contact.effective_modulus", effective_modulus)?,
            damping_ratio: require_non_negative("contact.damping_ratio", damping_ratio)?,
        })
    }
}

impl NormalModel for Hertz {
    fn name(&self) -> &'static str {
        "hertz"
    }
    #[inline]
    fn force(&self, overlap: f64, normal_speed: f64, reduced_mass: f64, reduced_radius: f64) -> (f64, f64) {
        let root = (reduced_radius * overlap).sqrt();
        let k = 2.0 * self.effective_modulus * root;
        let c = 2.0 * self.damping_ratio * (k * reduced_mass).sqrt();
        (
            4.0 / 3.0 * self.effective_modulus * root * overlap + c * normal_speed,
            k,
        )
    }
    #[inline]
    fn force4(
        &self,
        overlap: Lanes,
        normal_speed: Lanes,
        reduced_mass: Lanes,
        reduced_radius: Lanes,
    ) -> (Lanes, Lanes) {
        let root = (reduced_radius * overlap).sqrt();
        let k = Lanes::splat(2.0 * self.effective_modulus) * root;
        let c = Lanes::splat(2.0 * self.damping_ratio) * (k * reduced_mass).sqrt();
        (
            Lanes::splat(4.0 / 3.0 * self.effective_modulus) * root * overlap + c * normal_speed,
            k,
        )
    }
    fn energy(&self, overlap: f64, reduced_radius: f64) -> f64 {
        8.0 / 15.0 * self.effective_modulus * reduced_radius.sqrt() * overlap.powf(2.5)
    }
    fn contact_time(&self, reduced_mass: f64, reduced_radius: f64) -> f64 {
        let k = 2.0 * self.effective_modulus * (reduced_radius * 1e-3 * reduced_radius).sqrt();
        std::f64::consts::PI * (reduced_mass / k).sqrt()
    }
    fn damping_ratio(&self) -> f64 {
        self.damping_ratio
    }
}

/// What the pair loop stores per pair for the torques: `n x F_t` [N] (torque on i is
/// R_i n x F_t, on j R_j n x F_t), or nothing (`()`) for a law without tangential force, so
/// a frictionless scene neither computes, stores nor sums torques.
pub trait TorqueArm: Copy + Default + Send + Sync + std::fmt::Debug + PartialEq {
    /// Whether torques exist (a compile-time constant: the branches on it vanish).
    const ON: bool;
    /// From n x F_t [N].
    fn from_arm(arm: Vec3) -> Self;
    /// n x F_t [N] (zero when off).
    fn arm(&self) -> Vec3;
}

impl TorqueArm for () {
    const ON: bool = false;
    #[inline(always)]
    fn from_arm(_: Vec3) -> Self {}
    #[inline(always)]
    fn arm(&self) -> Vec3 {
        Vec3::ZERO
    }
}

impl TorqueArm for Vec3 {
    const ON: bool = true;
    #[inline(always)]
    fn from_arm(arm: Vec3) -> Self {
        arm
    }
    #[inline(always)]
    fn arm(&self) -> Vec3 {
        *self
    }
}

/// A tangential force model with its per-contact history.
pub trait TangentialModel: Send + Sync + Clone {
    /// Per-contact state (zero-sized for [`Off`]).
    type History: Copy + Default + Send + Sync + std::fmt::Debug + PartialEq + crate::checkpoint::HistoryIo;
    /// Per-pair torque storage: `()` for [`Off`], [`Vec3`] otherwise.
    type Arm: TorqueArm;
    /// Name in schedules.
    fn name(&self) -> &'static str;
    /// Tangential force on i [N] for tangential relative velocity `tangential_velocity`
    /// [m/s], normal force magnitude `normal_force` [N], normal tangent stiffness
    /// `normal_stiffness` [N/m]; updates the history.
    #[allow(clippy::too_many_arguments)]
    fn force(
        &self,
        history: &mut Self::History,
        normal: Vec3,
        tangential_velocity: Vec3,
        normal_force: f64,
        normal_stiffness: f64,
        reduced_mass: f64,
        dt: f64,
    ) -> Vec3;
    /// [`TangentialModel::force`] of four pairs, one per lane, with its operations in its
    /// order (the same bits lane by lane; each branch a per-lane selection).
    #[allow(clippy::too_many_arguments)]
    fn force4(
        &self,
        history: &mut [Self::History; LANES],
        normal: Vec3x4,
        tangential_velocity: Vec3x4,
        normal_force: Lanes,
        normal_stiffness: Lanes,
        reduced_mass: Lanes,
        dt: f64,
    ) -> Vec3x4;
    /// Elastic energy in the tangential spring [J].
    fn energy(&self, history: &Self::History, normal_stiffness: f64) -> f64;
    /// K_t / K_n, where the model has a tangential spring.
    fn stiffness_ratio(&self) -> Option<f64> {
        None
    }
    /// Tangential damping ratio zeta_t, relative to the pair's reduced mass [-].
    fn damping_ratio(&self) -> f64 {
        0.0
    }
}

/// No tangential force (frictionless); zero-sized, history `()`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Off;

impl TangentialModel for Off {
    type History = ();
    type Arm = ();
    fn name(&self) -> &'static str {
        "off"
    }
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn force(&self, _: &mut (), _: Vec3, _: Vec3, _: f64, _: f64, _: f64, _: f64) -> Vec3 {
        Vec3::ZERO
    }
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn force4(
        &self,
        _: &mut [(); LANES],
        _: Vec3x4,
        _: Vec3x4,
        _: Lanes,
        _: Lanes,
        _: Lanes,
        _: f64,
    ) -> Vec3x4 {
        let zero = Lanes::splat(0.0);
        Vec3x4 {
            x: zero,
            y: zero,
            z: zero,
        }
    }
    fn energy(&self, _: &(), _: f64) -> f64 {
        0.0
    }
}

/// Incremental tangential spring-dashpot with a Coulomb limit (seed eq. 5):
/// delta_t += v_t dt, F_t = -(K_t delta_t + C_t v_t), |F_t| <= mu |F_n|, with
/// K_t = `stiffness_ratio` K_n and C_t = 2 zeta_t sqrt(K_t m*).
///
/// The accumulated displacement is rotated with the contact frame each step (projected on
/// the current tangent plane, its length kept, as LIGGGHTS' `tangential_history` does).
/// While sliding the spring is reset to carry exactly the Coulomb force. The Coulomb
/// limit uses the contact's own normal force (spring + dashpot, clamped at 0); capillary
/// attraction, a separate stage, is not included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coulomb {
    /// Friction coefficient mu [-].
    pub friction: f64,
    /// K_t / K_n [-].
    pub stiffness_ratio: f64,
    /// Tangential damping ratio zeta_t [-] (the seed: 1).
    pub damping_ratio: f64,
}

impl Coulomb {
    /// A validated model.
    pub fn new(friction: f64, stiffness_ratio: f64, damping_ratio: f64) -> Result<Self, EngineError> {
        Ok(Self {
            friction: require_non_negative("friction.coefficient", friction)?,
            stiffness_ratio: require_positive("friction.stiffness_ratio", stiffness_ratio)?,
            damping_ratio: require_non_negative("friction.damping_ratio", damping_ratio)?,
        })
    }
}

/// History of [`Coulomb`]: the accumulated tangential displacement [m].
pub type TangentialDisplacement = Vec3;

impl TangentialModel for Coulomb {
    type History = TangentialDisplacement;
    type Arm = Vec3;
    fn name(&self) -> &'static str {
        "coulomb"
    }
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn force(
        &self,
        history: &mut Vec3,
        normal: Vec3,
        tangential_velocity: Vec3,
        normal_force: f64,
        normal_stiffness: f64,
        reduced_mass: f64,
        dt: f64,
    ) -> Vec3 {
        // Rotate the stored displacement into the current tangent plane, keeping its length.
        let old = history.norm2();
        let mut d = *history - normal * normal.dot(*history);
        let new = d.norm2();
        if new > 0.0 {
            d *= (old / new).sqrt();
        }
        d += tangential_velocity * dt;
        let kt = self.stiffness_ratio * normal_stiffness;
        // As the normal dashpot: sqrt(K_t) sqrt(m*), sqrt(m*) shared.
        let ct = 2.0 * self.damping_ratio * kt.sqrt() * reduced_mass.sqrt();
        let mut f = -(d * kt) - tangential_velocity * ct;
        let limit = self.friction * normal_force.max(0.0);
        let mag2 = f.norm2();
        if mag2 > limit * limit {
            f *= limit / mag2.sqrt();
            // Times 1 / K_t, not over K_t: one division for the three components (and
            // none per pair where K_t is the same for all, the linear spring).
            d = -(f * (1.0 / kt));
        }
        *history = d;
        f
    }
    /// [`Coulomb::force`]'s operations on four pairs at once, each branch a selection.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn force4(
        &self,
        history: &mut [Vec3; LANES],
        normal: Vec3x4,
        tangential_velocity: Vec3x4,
        normal_force: Lanes,
        normal_stiffness: Lanes,
        reduced_mass: Lanes,
        dt: f64,
    ) -> Vec3x4 {
        let zero = Lanes::splat(0.0);
        let stored = Vec3x4::gather(|l| history[l]);
        let old = stored.norm2();
        let d = stored - normal * normal.dot(stored);
        let new = d.norm2();
        let d = Vec3x4::select(greater(new, zero), d * (old / new).sqrt(), d);
        let d = d + tangential_velocity * Lanes::splat(dt);
        let kt = Lanes::splat(self.stiffness_ratio) * normal_stiffness;
        let ct = Lanes::splat(2.0 * self.damping_ratio) * kt.sqrt() * reduced_mass.sqrt();
        let f = -(d * kt) - tangential_velocity * ct;
        let limit = Lanes::splat(self.friction) * positive_part(normal_force);
        let mag2 = f.norm2();
        let sliding = greater(mag2, limit * limit);
        let slid = f * (limit / mag2.sqrt());
        let f = Vec3x4::select(sliding, slid, f);
        let d = Vec3x4::select(sliding, -(slid * (Lanes::splat(1.0) / kt)), d);
        *history = d.lanes();
        f
    }
    fn energy(&self, history: &Vec3, normal_stiffness: f64) -> f64 {
        0.5 * self.stiffness_ratio * normal_stiffness * history.norm2()
    }
    fn stiffness_ratio(&self) -> Option<f64> {
        Some(self.stiffness_ratio)
    }
    fn damping_ratio(&self) -> f64 {
        self.damping_ratio
    }
}

/// A full contact law: the engine's pair loop calls [`ContactLaw::pair`].
pub trait ContactLaw: Send + Sync + Clone {
    /// Per-contact state.
    type History: Copy + Default + Send + Sync + std::fmt::Debug + PartialEq + crate::checkpoint::HistoryIo;
    /// Per-pair torque storage.
    type Arm: TorqueArm;
    /// `contact<normal, tangential>` for schedules.
    fn describe(&self) -> String;
    /// Force on i [N] (normal + tangential) and the tangential part [N] (for torques) of a
    /// touching pair (`geometry.overlap > 0`); updates the history.
    fn pair(&self, geometry: &PairGeometry, history: &mut Self::History, dt: f64) -> (Vec3, Vec3);
    /// [`ContactLaw::pair`] of four pairs, one per lane, with its operations in its order
    /// (the caller keeps the lanes that touch).
    fn pair4(
        &self,
        geometry: &PairGeometry4,
        history: &mut [Self::History; LANES],
        dt: f64,
    ) -> (Vec3x4, Vec3x4);
    /// Normal force magnitude on a touching sphere-wall pair [N] (walls are frictionless).
    fn wall(&self, overlap: f64, normal_speed: f64, mass: f64, radius: f64) -> f64;
    /// Elastic energy of a touching pair [J].
    fn energy(&self, geometry: &PairGeometry, history: &Self::History) -> f64;
    /// Undamped contact time for this reduced mass and radius [s].
    fn contact_time(&self, reduced_mass: f64, reduced_radius: f64) -> f64;
    /// The oscillation modes of one contact with this reduced mass and radius, for the
    /// time-step estimate ([`crate::sim::stable_time_step`]): the normal mode and, for a
    /// law with a tangential spring, the sliding mode. The default: one undamped mode of
    /// the contact time.
    fn modes(&self, reduced_mass: f64, reduced_radius: f64) -> Vec<ContactMode> {
        vec![ContactMode {
            omega: std::f64::consts::PI / self.contact_time(reduced_mass, reduced_radius),
            damping_ratio: 0.0,
        }]
    }
    /// Whether the law also acts between separated spheres (a compile-time constant: the
    /// pair loop's branch on it vanishes for laws that do not).
    const DISTANT: bool = false;
    /// Largest gap at which the law acts [m] (reported to the neighbour search).
    fn reach(&self) -> f64 {
        0.0
    }
    /// Attractive force magnitude [N] between spheres at `gap` >= 0 (touching pairs get it
    /// at gap 0 on top of [`ContactLaw::pair`]).
    fn distant(&self, _gap: f64, _reduced_radius: f64) -> f64 {
        0.0
    }
}

/// Van der Waals attraction between spheres (Hamaker; Derjaguin approximation):
/// F = A R* / (6 D^2), R* = R_i R_j / (R_i + R_j), D = max(gap, min_gap), acting for
/// gap < cutoff (Israelachvili, Intermolecular and Surface Forces, 3rd ed., eq. 13.11 and
/// table 13.1). For overlapping spheres D = min_gap (the usual saturation at contact,
/// ~0.4 nm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VanDerWaals {
    /// Hamaker constant A [J].
    pub hamaker: f64,
    /// Saturation distance D_0 [m].
    pub min_gap: f64,
    /// Range [m].
    pub cutoff: f64,
}

impl VanDerWaals {
    /// A validated model (all three positive, cutoff > min_gap).
    pub fn new(hamaker: f64, min_gap: f64, cutoff: f64) -> Result<Self, EngineError> {
        let v = Self {
            hamaker: require_positive("van_der_waals.hamaker", hamaker)?,
            min_gap: require_positive("van_der_waals.min_gap", min_gap)?,
            cutoff: require_positive("van_der_waals.cutoff", cutoff)?,
        };
        if cutoff <= min_gap {
            return Err(EngineError::InvalidParameter {
                name: "van_der_waals.cutoff".into(),
                value: cutoff,
                requirement: "greater than van_der_waals.min_gap",
            });
        }
        Ok(v)
    }
}

/// A contact law `L` with van der Waals attraction added (dry caking).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WithVdw<L> {
    /// The contact law.
    pub contact: L,
    /// The attraction.
    pub vdw: VanDerWaals,
}

impl<L: ContactLaw> ContactLaw for WithVdw<L> {
    type History = L::History;
    type Arm = L::Arm;
    const DISTANT: bool = true;
    fn describe(&self) -> String {
        format!("{} + van-der-waals", self.contact.describe())
    }
    #[inline(always)]
    fn pair(&self, g: &PairGeometry, history: &mut Self::History, dt: f64) -> (Vec3, Vec3) {
        self.contact.pair(g, history, dt)
    }
    #[inline(always)]
    fn pair4(&self, g: &PairGeometry4, history: &mut [Self::History; LANES], dt: f64) -> (Vec3x4, Vec3x4) {
        self.contact.pair4(g, history, dt)
    }
    #[inline]
    fn wall(&self, overlap: f64, normal_speed: f64, mass: f64, radius: f64) -> f64 {
        self.contact.wall(overlap, normal_speed, mass, radius)
    }
    fn energy(&self, g: &PairGeometry, history: &Self::History) -> f64 {
        self.contact.energy(g, history)
    }
    fn contact_time(&self, reduced_mass: f64, reduced_radius: f64) -> f64 {
        self.contact.contact_time(reduced_mass, reduced_radius)
    }
    fn modes(&self, reduced_mass: f64, reduced_radius: f64) -> Vec<ContactMode> {
        self.contact.modes(reduced_mass, reduced_radius)
    }
    fn reach(&self) -> f64 {
        self.vdw.cutoff
    }
    #[inline]
    fn distant(&self, gap: f64, reduced_radius: f64) -> f64 {
        if gap >= self.vdw.cutoff {
            return 0.0;
        }
        let d = gap.max(self.vdw.min_gap);
        self.vdw.hamaker * reduced_radius / (6.0 * d * d)
    }
}

/// A normal model composed with a tangential model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Composed<N, T> {
    /// Normal part.
    pub normal: N,
    /// Tangential part.
    pub tangential: T,
}

impl<N: NormalModel, T: TangentialModel> ContactLaw for Composed<N, T> {
    type History = T::History;
    type Arm = T::Arm;
    fn describe(&self) -> String {
        format!("contact<{}, {}>", self.normal.name(), self.tangential.name())
    }
    #[inline(always)]
    fn pair(&self, g: &PairGeometry, history: &mut T::History, dt: f64) -> (Vec3, Vec3) {
        let vn = g.relative_velocity.dot(g.normal);
        let (fn_mag, kn) = self.normal.force(g.overlap, vn, g.reduced_mass, g.reduced_radius);
        let vt = g.relative_velocity - g.normal * vn;
        let ft = self
            .tangential
            .force(history, g.normal, vt, fn_mag, kn, g.reduced_mass, dt);
        (ft - g.normal * fn_mag, ft)
    }
    #[inline(always)]
    fn pair4(&self, g: &PairGeometry4, history: &mut [T::History; LANES], dt: f64) -> (Vec3x4, Vec3x4) {
        let vn = g.relative_velocity.dot(g.normal);
        let (fn_mag, kn) = self
            .normal
            .force4(g.overlap, vn, g.reduced_mass, g.reduced_radius);
        let vt = g.relative_velocity - g.normal * vn;
        let ft = self
            .tangential
            .force4(history, g.normal, vt, fn_mag, kn, g.reduced_mass, dt);
        (ft - g.normal * fn_mag, ft)
    }
    #[inline]
    fn wall(&self, overlap: f64, normal_speed: f64, mass: f64, radius: f64) -> f64 {
        self.normal.force(overlap, normal_speed, mass, radius).0
    }
    fn energy(&self, g: &PairGeometry, history: &T::History) -> f64 {
        let (_, kn) = self
            .normal
            .force(g.overlap, 0.0, g.reduced_mass, g.reduced_radius);
        self.normal.energy(g.overlap, g.reduced_radius) + self.tangential.energy(history, kn)
    }
    /// The shorter of the normal contact time and the tangential one,
    /// pi sqrt(m_t / K_t) with m_t = (2/7) m*: a tangential impulse also spins both solid
    /// spheres (R^2 / I = 5 / (2 m)), so the sliding mode's effective mass is 2/7 of m*.
    fn contact_time(&self, reduced_mass: f64, reduced_radius: f64) -> f64 {
        let normal = self.normal.contact_time(reduced_mass, reduced_radius);
        match self.tangential.stiffness_ratio() {
            // contact_time scales as sqrt(m / k): m -> 2/7 m, k -> ratio k.
            Some(ratio) => normal.min(normal * (2.0 / 7.0 / ratio).sqrt()),
            None => normal,
        }
    }
    /// Normal: omega_n = pi / t_n (t_n the normal contact time; sqrt(K/m*) for the linear
    /// spring), zeta_n the dashpot's ratio. Sliding: K_t = ratio K_n on the sliding mass
    /// m_t = (2/7) m* (translation and spin of both solid spheres, see
    /// [`ContactLaw::contact_time`]), omega_t = omega_n sqrt(7 ratio / 2); its dashpot
    /// C_t = 2 zeta_t sqrt(K_t m*) is defined on m*, so on m_t its ratio is
    /// zeta_t sqrt(m*/m_t) = zeta_t sqrt(7/2).
    fn modes(&self, reduced_mass: f64, reduced_radius: f64) -> Vec<ContactMode> {
        let omega = std::f64::consts::PI / self.normal.contact_time(reduced_mass, reduced_radius);
        let mut modes = vec![ContactMode {
            omega,
            damping_ratio: self.normal.damping_ratio(),
        }];
        if let Some(ratio) = self.tangential.stiffness_ratio() {
            modes.push(ContactMode {
                omega: omega * (3.5 * ratio).sqrt(),
                damping_ratio: self.tangential.damping_ratio() * 3.5f64.sqrt(),
            });
        }
        modes
    }
}

/// One oscillation mode of a contact: angular frequency omega = sqrt(k/m) [rad/s] and
/// damping ratio zeta = c / (2 sqrt(k m)) [-].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMode {
    /// Undamped angular frequency [rad/s].
    pub omega: f64,
    /// Damping ratio [-].
    pub damping_ratio: f64,
}
