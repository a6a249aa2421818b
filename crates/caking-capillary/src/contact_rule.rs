//! What a bridge gives while its spheres overlap (the engine evaluates a law at gap 0
//! then): the law's own value at contact, or a peer code's rule, so that caking can run a
//! peer's scene with the peer's behaviour at contact ([`AtContact`], [`WithContactRule`]).
//!
//! - LIGGGHTS 3.8.0 `washino/capillary/viscous` (`surfacesIntersect`): Rabinovich et al.
//!   2005 eq. A11 at zero overlap, 2 pi R_eff gamma cos(theta) with R_eff = R1 R2 / (R1 + R2)
//!   (its growth with the overlap, a factor 1 + delta sqrt(pi R_eff / 2V), is not reproduced;
//!   it is below 2 % at overlaps of a few 1e-3 R).
//! - YADE 2023.02a ViscElCap: no capillary force while the spheres overlap, the bridge kept.

use std::fmt;
use std::str::FromStr;

use crate::law::{BridgeForce, BridgeInput, BridgeLaw, BridgeOutcome, NoBridgeReason};
use crate::prepared::{BridgeSpec, Prepared};
use crate::CapillaryError;

/// The force of a bridge whose spheres overlap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AtContact {
    /// The law's own value at gap 0 (`law`, the default).
    #[default]
    Law,
    /// Rabinovich et al. 2005 eq. A11 at zero overlap, 2 pi R_eff gamma cos(theta)
    /// (`rabinovich-a11`, LIGGGHTS washino's rule).
    RabinovichA11,
    /// No capillary force while overlapping, the bridge kept (`none`, YADE's rule).
    None,
}

impl AtContact {
    /// Every rule, in the order messages list them.
    pub const ALL: [AtContact; 3] = [AtContact::Law, AtContact::RabinovichA11, AtContact::None];

    /// The rule's name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            AtContact::Law => "law",
            AtContact::RabinovichA11 => "rabinovich-a11",
            AtContact::None => "none",
        }
    }

    /// The force of an overlapping pair under this rule, where the rule replaces the law's.
    fn replaced(self, input: &BridgeInput) -> Option<BridgeOutcome> {
        match self {
            AtContact::Law => None,
            AtContact::RabinovichA11 => {
                let r_eff = input.radius1 * input.radius2 / (input.radius1 + input.radius2);
                Some(BridgeOutcome::Bridge(BridgeForce {
                    force: 2.0
                        * std::f64::consts::PI
                        * r_eff
                        * input.surface_tension
                        * input.contact_angle.cos(),
                    filling_angle: None,
                    suction: None,
                }))
            }
            AtContact::None => Some(BridgeOutcome::NoBridge(NoBridgeReason::OutsideLawDomain)),
        }
    }
}

impl fmt::Display for AtContact {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A contact rule's name that is not one of [`AtContact::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown contact rule {0:?}: expected one of {names}", names = AtContact::ALL.map(|a| format!("\"{a}\"")).join(", "))]
pub struct UnknownContactRule(pub String);

impl FromStr for AtContact {
    type Err = UnknownContactRule;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        AtContact::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| UnknownContactRule(s.to_string()))
    }
}

/// A law whose force while the spheres overlap follows `at_contact`; at positive gaps, and
/// everywhere with [`AtContact::Law`], it is the law itself (the same prepared form).
#[derive(Debug, Clone)]
pub struct WithContactRule<L> {
    /// The law.
    pub law: L,
    /// The rule at gap 0 and below.
    pub at_contact: AtContact,
}

impl<L: BridgeLaw> BridgeLaw for WithContactRule<L> {
    fn name(&self) -> &'static str {
        self.law.name()
    }
    fn rupture_gap(&self, input: &BridgeInput) -> Result<Option<f64>, CapillaryError> {
        self.law.rupture_gap(input)
    }
    fn evaluate(&self, input: &BridgeInput) -> Result<BridgeOutcome, CapillaryError> {
        if input.gap <= 0.0 {
            if let Some(outcome) = self.at_contact.replaced(input) {
                input.validate()?;
                return Ok(outcome);
            }
        }
        self.law.evaluate(input)
    }
    /// The law's prepared form, with the rule's value at contact where it replaces the law's.
    fn prepare(&self, spec: &BridgeSpec) -> Result<Prepared, CapillaryError> {
        let prepared = self.law.prepare(spec)?;
        Ok(match self.at_contact.replaced(&spec.at(0.0)) {
            None => prepared,
            Some(outcome) => prepared.with_contact_force(outcome.force()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::closed_form::{Washino, WillettNumeric};
    use crate::law::BridgeInput;

    const R: f64 = 2.285e-6;
    const GAMMA: f64 = 0.07197;

    fn input(gap_star: f64, theta: f64) -> BridgeInput {
        BridgeInput::from_star(R, gap_star, 1e-3, theta, GAMMA)
    }

    fn spec(i: &BridgeInput) -> BridgeSpec {
        BridgeSpec {
            radius1: i.radius1,
            radius2: i.radius2,
            volume: i.volume,
            contact_angle: i.contact_angle,
            surface_tension: i.surface_tension,
        }
    }

    #[test]
    fn names_round_trip_and_unknown_names_list_the_rules() {
        for a in AtContact::ALL {
            assert_eq!(a.name().parse::<AtContact>(), Ok(a));
        }
        let e = "rabinovich".parse::<AtContact>().unwrap_err().to_string();
        assert!(
            e.contains("\"rabinovich\"") && e.contains("\"rabinovich-a11\""),
            "{e}"
        );
    }

    /// Rabinovich A11 at equal radii: R_eff = R/2, so F = pi R gamma cos(theta) (closed form).
    #[test]
    fn rabinovich_a11_at_contact_is_pi_r_gamma_cos_theta() {
        let law = WithContactRule {
            law: Washino,
            at_contact: AtContact::RabinovichA11,
        };
        let theta = 0.3_f64;
        let f = law.evaluate(&input(0.0, theta)).unwrap().force();
        let expected = std::f64::consts::PI * R * GAMMA * theta.cos();
        assert!((f - expected).abs() <= 1e-15 * expected, "{f} vs {expected}");
        let p = law.prepare(&spec(&input(0.0, theta))).unwrap();
        assert_eq!(p.force(0.0), Some(f));
    }

    #[test]
    fn none_gives_no_force_at_contact_and_the_law_beyond() {
        let law = WithContactRule {
            law: WillettNumeric,
            at_contact: AtContact::None,
        };
        assert_eq!(law.evaluate(&input(0.0, 0.0)).unwrap().force(), 0.0);
        let s = spec(&input(0.0, 0.0));
        assert_eq!(law.prepare(&s).unwrap().force(0.0), Some(0.0));
        let beyond = input(0.01, 0.0);
        assert_eq!(
            law.evaluate(&beyond).unwrap().force(),
            WillettNumeric.evaluate(&beyond).unwrap().force()
        );
    }

    /// The default rule is the law, bit for bit, at contact and beyond.
    #[test]
    fn the_law_rule_is_the_law() {
        let law = WithContactRule {
            law: Washino,
            at_contact: AtContact::Law,
        };
        for gap_star in [0.0, 0.01, 0.05] {
            let i = input(gap_star, 0.2);
            assert_eq!(law.evaluate(&i).unwrap(), Washino.evaluate(&i).unwrap());
            let s = spec(&i);
            assert_eq!(
                law.prepare(&s).unwrap().force(i.gap),
                Washino.prepare(&s).unwrap().force(i.gap)
            );
        }
    }
}
