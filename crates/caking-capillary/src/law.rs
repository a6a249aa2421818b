//! The one interface through which the engine, the CLI and validation take any bridge law.
//!
//! Every law answers the same question: for two spheres at a surface-to-surface gap,
//! joined by a liquid bridge of a given volume, what is the attractive force, and does the
//! bridge exist at all? [`BridgeLaw`] is the trait; [`LawKind`] names the laws (the CLI's
//! `--model` names and the scene file's `law` key); [`AnyLaw`] is a concrete law chosen at
//! run time, dispatched by one `match` per call. The engine does not call a law per step:
//! it prepares each bridge once ([`BridgeLaw::prepare`], [`crate::prepared`]).

use std::fmt;
use std::str::FromStr;

use crate::error::{require_finite, require_non_negative, require_positive, CapillaryError};
use crate::prepared::{willett_decay, BridgeSpec, Form, Interpolant, Prepared, BUILD_TOLERANCE};

/// Geometry and liquid of one bridge, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeInput {
    /// Radius of the first sphere [m].
    pub radius1: f64,
    /// Radius of the second sphere [m].
    pub radius2: f64,
    /// Surface-to-surface gap s [m] (the seed's `2h`). Must be non-negative: the engine
    /// passes 0 for overlapping spheres.
    pub gap: f64,
    /// Liquid volume of the bridge V [m^3].
    pub volume: f64,
    /// Liquid-solid contact angle theta [rad].
    pub contact_angle: f64,
    /// Liquid-vapour surface tension gamma [N/m].
    pub surface_tension: f64,
}

impl BridgeInput {
    /// A bridge between two equal spheres of radius `radius` [m].
    pub fn equal(radius: f64, gap: f64, volume: f64, contact_angle: f64, surface_tension: f64) -> Self {
        Self {
            radius1: radius,
            radius2: radius,
            gap,
            volume,
            contact_angle,
            surface_tension,
        }
    }

    /// A bridge between equal spheres of `radius` R [m] from dimensionless inputs: gap
    /// s = `gap_star` R (the seed's 2h*) and volume V = `volume_star` (4/3) pi R^3 (the
    /// seed's V*), contact angle [rad] and surface tension [N/m].
    pub fn from_star(
        radius: f64,
        gap_star: f64,
        volume_star: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> Self {
        Self::equal(
            radius,
            gap_star * radius,
            volume_star * particle_volume(radius),
            contact_angle,
            surface_tension,
        )
    }

    /// Effective radius R = 2 R1 R2 / (R1 + R2) [m] (equal to R for equal spheres), the
    /// radius the closed-form fits take for unequal spheres (physics.md section 1).
    pub fn effective_radius(&self) -> f64 {
        2.0 * self.radius1 * self.radius2 / (self.radius1 + self.radius2)
    }

    /// Checks every field: radii and surface tension positive, gap and volume non-negative,
    /// all finite, contact angle in [0, pi/2). Laws with narrower ranges check more.
    pub fn validate(&self) -> Result<(), CapillaryError> {
        require_positive("radius1", self.radius1)?;
        require_positive("radius2", self.radius2)?;
        require_non_negative("gap", self.gap)?;
        require_non_negative("volume", self.volume)?;
        require_positive("surface_tension", self.surface_tension)?;
        let theta = require_finite("contact_angle", self.contact_angle)?;
        if !(0.0..std::f64::consts::FRAC_PI_2).contains(&theta) {
            return Err(CapillaryError::OutOfRange {
                name: "contact_angle",
                value: theta,
                requirement: "in [0, pi/2) rad",
            });
        }
        Ok(())
    }
}

/// The force of an existing bridge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeForce {
    /// Capillary force [N], attraction positive.
    pub force: f64,
    /// Filling (half-filling) angle psi [rad], where the law defines it.
    pub filling_angle: Option<f64>,
    /// Suction Dp = p_gas - p_liquid [Pa] (positive for a concave bridge), where the law
    /// defines it.
    pub suction: Option<f64>,
}

/// Why a law says there is no bridge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoBridgeReason {
    /// The volume is zero.
    NoLiquid,
    /// The gap is past the law's rupture distance.
    BeyondRupture,
    /// Toroidal model: the volume lies outside [V(psi_min), V(psi_max)] for this gap, or the
    /// condensation window is closed at this gap.
    OutsideCondensationWindow,
    /// The law's formula is undefined here (e.g. Weigert's asin argument exceeds 1).
    OutsideLawDomain,
}

impl NoBridgeReason {
    /// The reason's name as `caking bridge` prints it and the Python package returns it
    /// (`no-liquid`, `beyond-rupture`, `outside-condensation-window`, `outside-law-domain`).
    pub fn name(self) -> &'static str {
        match self {
            NoBridgeReason::NoLiquid => "no-liquid",
            NoBridgeReason::BeyondRupture => "beyond-rupture",
            NoBridgeReason::OutsideCondensationWindow => "outside-condensation-window",
            NoBridgeReason::OutsideLawDomain => "outside-law-domain",
        }
    }
}

/// What a law answers for one bridge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BridgeOutcome {
    /// The bridge exists and pulls with this force.
    Bridge(BridgeForce),
    /// There is no bridge (force zero), for this reason.
    NoBridge(NoBridgeReason),
}

impl BridgeOutcome {
    /// Attractive force [N]; zero where there is no bridge.
    pub fn force(&self) -> f64 {
        match self {
            BridgeOutcome::Bridge(f) => f.force,
            BridgeOutcome::NoBridge(_) => 0.0,
        }
    }

    /// Whether a bridge exists.
    pub fn exists(&self) -> bool {
        matches!(self, BridgeOutcome::Bridge(_))
    }
}

/// A liquid-bridge force law (volume-controlled: the bridge keeps its liquid).
pub trait BridgeLaw: Send + Sync {
    /// The law's name as the CLI and scene files spell it.
    fn name(&self) -> &'static str;

    /// Rupture gap s_c [m] for the input's radii, volume and contact angle (its gap is
    /// ignored); `None` where the law defines no rupture distance.
    fn rupture_gap(&self, input: &BridgeInput) -> Result<Option<f64>, CapillaryError>;

    /// Force of the bridge described by `input`.
    fn evaluate(&self, input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError>;

    /// Prepares the bridge of fixed inputs `spec` (every input but the gap) for repeated
    /// evaluation: [`Prepared::force`] at any gap, with the rupture gap identical to
    /// [`BridgeLaw::rupture_gap`]'s (see [`crate::prepared`]). This is the engine's one
    /// per-bridge entry point. The default interpolates [`BridgeLaw::evaluate`]
    /// ([`prepare_by_interpolation`]); closed forms and the tabulated law prepare their own
    /// formula.
    fn prepare(&self, spec: &BridgeSpec) -> Result<Prepared, CapillaryError> {
        prepare_by_interpolation(self, spec, |input| self.evaluate(input))
    }
}

/// Prepares `spec` for `law` as an [`crate::prepared::Interpolant`] of the force on
/// [s_lo, s_c], s_c the law's rupture gap and s_lo the smallest gap with a bridge (0 unless
/// the law has none at contact, as the toroidal model for volumes beyond its window at
/// contact), built to [`crate::prepared::BUILD_TOLERANCE`] from `evaluate` (the law's own, or
/// a faster path giving the same answers, called at ascending gaps). Zero volume, or no gap
/// with a bridge, give a zero force up to the rupture gap.
pub fn prepare_by_interpolation<L, E>(
    law: &L,
    spec: &BridgeSpec,
    mut evaluate: E,
) -> Result<Prepared, CapillaryError>
where
    L: BridgeLaw + ?Sized,
    E: FnMut(&BridgeInput) -> Result<BridgeOutcome, CapillaryError>,
{
    let contact = spec.at(0.0);
    contact.validate()?;
    let rupture = law.rupture_gap(&contact)?.unwrap_or(f64::INFINITY);
    if spec.volume == 0.0 || rupture == 0.0 {
        return Ok(Prepared::new(rupture, Form::Zero));
    }
    if !rupture.is_finite() {
        return Err(CapillaryError::OutOfRange {
            name: "rupture gap",
            value: rupture,
            requirement: "finite for a prepared (interpolated) bridge",
        });
    }
    let mut exists = |gap: f64| -> Result<bool, CapillaryError> { Ok(evaluate(&spec.at(gap))?.exists()) };
    let lower = if exists(0.0)? {
        0.0
    } else {
        // The smallest gap with a bridge, by bisection (the law has one just below rupture).
        let (mut no, mut yes) = (0.0, rupture * (1.0 - 1e-9));
        if !exists(yes)? {
            return Ok(Prepared::new(rupture, Form::Zero));
        }
        for _ in 0..200 {
            let mid = 0.5 * (no + yes);
            if mid <= no || mid >= yes {
                break;
            }
            if exists(mid)? {
                yes = mid;
            } else {
                no = mid;
            }
        }
        yes
    };
    let (c1, c2) = willett_decay(spec);
    let interpolant = Interpolant::build(lower, rupture, c1, c2, BUILD_TOLERANCE, |gaps| {
        gaps.iter()
            .map(|&g| {
                Ok(match evaluate(&spec.at(g))? {
                    BridgeOutcome::Bridge(f) => Some(f.force),
                    BridgeOutcome::NoBridge(_) => None,
                })
            })
            .collect()
    })?;
    Ok(Prepared::new(rupture, Form::Interpolated(interpolant)))
}

/// A bridge at a prescribed suction (humidity via Kelvin): the liquid volume follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuctionBridge {
    /// Capillary force [N], attraction positive.
    pub force: f64,
    /// Filling angle psi [rad].
    pub filling_angle: f64,
    /// Liquid volume of the bridge [m^3].
    pub volume: f64,
}

/// A law that can also be evaluated at a given suction (constant-humidity bridges).
pub trait SuctionLaw {
    /// Bridge between equal spheres of `radius` [m] at `gap` [m], suction `suction` [Pa]
    /// (Dp = p_gas - p_liquid), contact angle [rad] and surface tension [N/m]. `None` where
    /// no bridge exists at this suction and gap.
    fn at_suction(
        &self,
        radius: f64,
        gap: f64,
        suction: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> Result<Option<SuctionBridge>, CapillaryError>;

    /// Whether [`SuctionLaw::at_suction`] is available (true for a concrete suction law;
    /// [`AnyLaw`] answers for the law it holds).
    fn has_suction_form(&self) -> bool {
        true
    }
}

/// The laws `caking` offers, by the names the CLI (`--model`) and scene files use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LawKind {
    /// The seed's toroidal model, boundary (seed eq. 4) force.
    Toroidal,
    /// Toroidal model, gorge (neck) force.
    ToroidalGorge,
    /// Exact axisymmetric Young-Laplace bridge (the reference; slow).
    YoungLaplace,
    /// Table of the exact solution, interpolated.
    Tabulated,
    /// Willett et al. 2000 numeric fit, as YADE computes it.
    WillettNumeric,
    /// Willett et al. 2000 analytic approximation, as YADE computes it.
    WillettAnalytic,
    /// Rabinovich et al. 2005, as YADE computes it.
    Rabinovich,
    /// Lambert et al. 2008, as YADE computes it.
    Lambert,
    /// Soulie et al. 2006, as YADE computes it.
    Soulie,
    /// Weigert & Ripperger 1999, as YADE computes it.
    Weigert,
    /// LIGGGHTS `easo/capillary/viscous` (Soulie fit), as LIGGGHTS 3.8.0 computes it.
    Easo,
    /// LIGGGHTS `washino/capillary/viscous` (Rabinovich with R_eff = R/2).
    Washino,
}

impl LawKind {
    /// Every law, in the order reports list them.
    pub const ALL: [LawKind; 12] = [
        LawKind::Toroidal,
        LawKind::ToroidalGorge,
        LawKind::YoungLaplace,
        LawKind::Tabulated,
        LawKind::WillettNumeric,
        LawKind::WillettAnalytic,
        LawKind::Rabinovich,
        LawKind::Lambert,
        LawKind::Soulie,
        LawKind::Weigert,
        LawKind::Easo,
        LawKind::Washino,
    ];

    /// The law's name as the CLI and scene files spell it.
    pub fn name(self) -> &'static str {
        match self {
            LawKind::Toroidal => "toroidal",
            LawKind::ToroidalGorge => "toroidal-gorge",
            LawKind::YoungLaplace => "young-laplace",
            LawKind::Tabulated => "tabulated",
            LawKind::WillettNumeric => "willett-numeric",
            LawKind::WillettAnalytic => "willett-analytic",
            LawKind::Rabinovich => "rabinovich",
            LawKind::Lambert => "lambert",
            LawKind::Soulie => "soulie",
            LawKind::Weigert => "weigert",
            LawKind::Easo => "easo",
            LawKind::Washino => "washino",
        }
    }
}

impl fmt::Display for LawKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A law name that `caking` does not know.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown bridge law '{0}'; known laws: toroidal, toroidal-gorge, young-laplace, tabulated, willett-numeric, willett-analytic, rabinovich, lambert, soulie, weigert, easo, washino")]
pub struct UnknownLaw(pub String);

impl FromStr for LawKind {
    type Err = UnknownLaw;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        LawKind::ALL
            .iter()
            .copied()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownLaw(s.to_string()))
    }
}

/// Volume of a sphere of `radius` R [m]: (4/3) pi R^3 [m^3], the seed's unit of V*.
pub fn particle_volume(radius: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * radius * radius * radius
}

/// The seed's dimensionless force F* = F / (gamma d), d = 2R (pi at contact for a vanishing
/// bridge at theta = 0): `force` [N], `surface_tension` gamma [N/m], `radius` R [m].
pub fn force_star(force: f64, surface_tension: f64, radius: f64) -> f64 {
    force / (surface_tension * 2.0 * radius)
}

/// Willett's and YADE's normalisation F / (2 pi R gamma) (1 at contact for a vanishing
/// bridge at theta = 0): `force` [N], `surface_tension` gamma [N/m], `radius` R [m].
pub fn force_willett(force: f64, surface_tension: f64, radius: f64) -> f64 {
    force / (2.0 * std::f64::consts::PI * radius * surface_tension)
}

/// Any of the laws of [`LawKind`], chosen at run time; [`BridgeLaw`] by one `match` per call.
#[derive(Debug, Clone)]
pub enum AnyLaw {
    /// [`crate::toroidal::Toroidal`] with the boundary force (`toroidal`).
    Toroidal(crate::toroidal::Toroidal),
    /// [`crate::toroidal::Toroidal`] with the gorge force (`toroidal-gorge`).
    ToroidalGorge(crate::toroidal::Toroidal),
    /// [`crate::exact::YoungLaplace`] (`young-laplace`).
    YoungLaplace(crate::exact::YoungLaplace),
    /// [`crate::tabulated::TabulatedExact`], the crate's shared table (`tabulated`).
    Tabulated(&'static crate::tabulated::TabulatedExact),
    /// [`crate::closed_form::WillettNumeric`].
    WillettNumeric(crate::closed_form::WillettNumeric),
    /// [`crate::closed_form::WillettAnalytic`].
    WillettAnalytic(crate::closed_form::WillettAnalytic),
    /// [`crate::closed_form::Rabinovich`].
    Rabinovich(crate::closed_form::Rabinovich),
    /// [`crate::closed_form::Lambert`].
    Lambert(crate::closed_form::Lambert),
    /// [`crate::closed_form::Soulie`].
    Soulie(crate::closed_form::Soulie),
    /// [`crate::closed_form::Weigert`].
    Weigert(crate::closed_form::Weigert),
    /// [`crate::closed_form::Easo`].
    Easo(crate::closed_form::Easo),
    /// [`crate::closed_form::Washino`].
    Washino(crate::closed_form::Washino),
}

macro_rules! dispatch {
    ($self:expr, $law:ident => $e:expr) => {
        match $self {
            AnyLaw::Toroidal($law) => $e,
            AnyLaw::ToroidalGorge($law) => $e,
            AnyLaw::YoungLaplace($law) => $e,
            AnyLaw::Tabulated($law) => $e,
            AnyLaw::WillettNumeric($law) => $e,
            AnyLaw::WillettAnalytic($law) => $e,
            AnyLaw::Rabinovich($law) => $e,
            AnyLaw::Lambert($law) => $e,
            AnyLaw::Soulie($law) => $e,
            AnyLaw::Weigert($law) => $e,
            AnyLaw::Easo($law) => $e,
            AnyLaw::Washino($law) => $e,
        }
    };
}

impl AnyLaw {
    /// The law named by `kind`, with its default settings (the tabulated law takes the
    /// crate's shared table, [`crate::tabulated::TabulatedExact::shared`]).
    pub fn new(kind: LawKind) -> Self {
        use crate::closed_form as cf;
        match kind {
            LawKind::Toroidal => AnyLaw::Toroidal(crate::toroidal::Toroidal::boundary()),
            LawKind::ToroidalGorge => AnyLaw::ToroidalGorge(crate::toroidal::Toroidal::gorge()),
            // `default()` keeps working if the exact law grows settings.
            #[allow(clippy::default_constructed_unit_structs)]
            LawKind::YoungLaplace => AnyLaw::YoungLaplace(crate::exact::YoungLaplace::default()),
            LawKind::Tabulated => AnyLaw::Tabulated(crate::tabulated::TabulatedExact::shared()),
            LawKind::WillettNumeric => AnyLaw::WillettNumeric(cf::WillettNumeric),
            LawKind::WillettAnalytic => AnyLaw::WillettAnalytic(cf::WillettAnalytic),
            LawKind::Rabinovich => AnyLaw::Rabinovich(cf::Rabinovich),
            LawKind::Lambert => AnyLaw::Lambert(cf::Lambert),
            LawKind::Soulie => AnyLaw::Soulie(cf::Soulie),
            LawKind::Weigert => AnyLaw::Weigert(cf::Weigert),
            LawKind::Easo => AnyLaw::Easo(cf::Easo),
            LawKind::Washino => AnyLaw::Washino(cf::Washino),
        }
    }

    /// Which law this is.
    pub fn kind(&self) -> LawKind {
        match self {
            AnyLaw::Toroidal(_) => LawKind::Toroidal,
            AnyLaw::ToroidalGorge(_) => LawKind::ToroidalGorge,
            AnyLaw::YoungLaplace(_) => LawKind::YoungLaplace,
            AnyLaw::Tabulated(_) => LawKind::Tabulated,
            AnyLaw::WillettNumeric(_) => LawKind::WillettNumeric,
            AnyLaw::WillettAnalytic(_) => LawKind::WillettAnalytic,
            AnyLaw::Rabinovich(_) => LawKind::Rabinovich,
            AnyLaw::Lambert(_) => LawKind::Lambert,
            AnyLaw::Soulie(_) => LawKind::Soulie,
            AnyLaw::Weigert(_) => LawKind::Weigert,
            AnyLaw::Easo(_) => LawKind::Easo,
            AnyLaw::Washino(_) => LawKind::Washino,
        }
    }

    /// The law as a suction-controlled law, where it is one (toroidal and exact).
    pub fn suction_law(&self) -> Option<&dyn SuctionLaw> {
        match self {
            AnyLaw::Toroidal(l) | AnyLaw::ToroidalGorge(l) => Some(l),
            AnyLaw::YoungLaplace(l) => Some(l),
            _ => None,
        }
    }
}

/// [`SuctionLaw`] for the laws that have a suction form (toroidal, toroidal-gorge,
/// young-laplace); the others answer an error naming the requirement.
impl SuctionLaw for AnyLaw {
    fn at_suction(
        &self,
        radius: f64,
        gap: f64,
        suction: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> Result<Option<SuctionBridge>, CapillaryError> {
        match self.suction_law() {
            Some(law) => law.at_suction(radius, gap, suction, contact_angle, surface_tension),
            None => Err(CapillaryError::OutOfRange {
                name: "law",
                value: f64::NAN,
                requirement: "a law with a constant-suction form (toroidal, toroidal-gorge, young-laplace)",
            }),
        }
    }

    fn has_suction_form(&self) -> bool {
        self.suction_law().is_some()
    }
}

impl From<LawKind> for AnyLaw {
    fn from(kind: LawKind) -> Self {
        AnyLaw::new(kind)
    }
}

impl BridgeLaw for AnyLaw {
    fn name(&self) -> &'static str {
        self.kind().name()
    }

    fn rupture_gap(&self, input: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
        dispatch!(self, law => law.rupture_gap(input))
    }

    fn evaluate(&self, input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
        dispatch!(self, law => law.evaluate(input))
    }

    fn prepare(&self, spec: &BridgeSpec) -> Result<Prepared, CapillaryError> {
        dispatch!(self, law => law.prepare(spec))
    }
}
