//! `[capillary]` lowered to a capillary stage: the law, the formation rule, the force at
//! contact, and either a fixed volume per bridge or a constant suction (Kelvin); every
//! error names its key.

use std::path::Path;

use caking_capillary::contact_rule::{AtContact, UnknownContactRule};
use caking_capillary::LawKind;
use caking_engine::{CapillaryParams, Formation, VolumeRule};

use super::{engine_error, invalid_in, WetChoice, WetRule};
use crate::file::{CapillaryTable, SceneFile};
use crate::SceneError;

/// The capillary stage of `[capillary]` `c` of scene `f`; errors name the key.
pub(super) fn lower_capillary(
    path: &Path,
    text: &str,
    f: &SceneFile,
    c: &CapillaryTable,
) -> Result<WetChoice, SceneError> {
    let bad = |table: &str, key: &str, message: String| invalid_in(path, text, table, key, message);
    let at_contact: AtContact = match c.at_contact.as_deref() {
        None => AtContact::Law,
        Some(name) => name
            .parse()
            .map_err(|e: UnknownContactRule| bad("capillary", "at_contact", e.to_string()))?,
    };
    if at_contact != AtContact::Law && c.humidity.is_some() {
        return Err(bad(
            "capillary",
            "at_contact",
            format!("\"{at_contact}\" is for bridges of fixed volume; with `humidity` the law's own value at contact applies"),
        ));
    }
    let law: LawKind = c
        .law
        .parse()
        .map_err(|e: caking_capillary::law::UnknownLaw| bad("capillary", "law", e.to_string()))?;
    let (g_lo, g_hi) = caking_capillary::SURFACE_TENSION_RANGE;
    if let Some(g) = c.surface_tension.filter(|g| !(g_lo..=g_hi).contains(g)) {
        return Err(bad(
            "capillary",
            "surface_tension",
            format!("must be from {g_lo:e} to {g_hi} N/m (a liquid's), got {g}"),
        ));
    }
    let formation = match c.formation.as_deref().unwrap_or("condensation") {
        "condensation" => Formation::Condensation {
            cutoff_ratio: c.cutoff_ratio(),
        },
        "on-contact" => {
            if c.cutoff_ratio.is_some() {
                return Err(bad(
                    "capillary",
                    "cutoff_ratio",
                    "only for formation = \"condensation\"".into(),
                ));
            }
            Formation::OnContact
        }
        other => {
            return Err(bad(
                "capillary",
                "formation",
                format!("unknown formation '{other}'; known: condensation, on-contact"),
            ))
        }
    };
    let distributes = f
        .phases
        .iter()
        .any(|p| matches!(p, crate::file::PhaseTable::DistributeLiquid(_)));
    let theta = c.contact_angle_deg.unwrap_or(0.0);
    if !(0.0..90.0).contains(&theta) {
        return Err(bad(
            "capillary",
            "contact_angle_deg",
            format!("must be in [0, 90), got {theta}"),
        ));
    }
    if c.humidity.is_none() {
        for (key, v) in [("temperature", c.temperature), ("molar_volume", c.molar_volume)] {
            if v.is_some() {
                return Err(bad(
                    "capillary",
                    key,
                    "only with `humidity` (the Kelvin equation)".into(),
                ));
            }
        }
    }
    let capillary = Capillary {
        path,
        text,
        c,
        law,
        theta,
        formation,
        distributes,
    };
    match c.humidity {
        Some(a) => capillary.suction(a),
        None => capillary.volume(at_contact),
    }
}

/// `[capillary]` with what both kinds of stage read from it.
#[derive(Clone, Copy)]
struct Capillary<'a> {
    path: &'a Path,
    text: &'a str,
    c: &'a CapillaryTable,
    law: LawKind,
    /// Contact angle [deg].
    theta: f64,
    formation: Formation,
    /// Whether a distribute_liquid phase gives the liquid.
    distributes: bool,
}

impl Capillary<'_> {
    fn bad(&self, table: &str, key: &str, message: String) -> SceneError {
        invalid_in(self.path, self.text, table, key, message)
    }

    fn engine(&self, e: caking_engine::EngineError) -> SceneError {
        engine_error(self.path, self.text, e)
    }

    /// The constant-suction stage at humidity `a` (Kelvin).
    fn suction(&self, a: f64) -> Result<WetChoice, SceneError> {
        if let Some(key) = [
            ("volume", self.c.volume.is_some()),
            ("saturation", self.c.saturation.is_some()),
        ]
        .into_iter()
        .find_map(|(k, given)| given.then_some(k))
        {
            return Err(self.bad(
                "capillary",
                key,
                "give one of `volume`, `saturation` or `humidity` (constant suction)".into(),
            ));
        }
        if self.distributes {
            return Err(self.bad(
                "capillary",
                "humidity",
                "a constant-suction stage sets the liquid itself: remove the distribute_liquid phase \
                                 (or give the humidity there, for bridges of fixed volume)"
                    .into(),
            ));
        }
        if !(a.is_finite() && a > 0.0 && a <= 1.0) {
            return Err(self.bad(
                "capillary",
                "humidity",
                format!("must be in (0, 1] (a fraction, not per cent), got {a}"),
            ));
        }
        let water = caking_capillary::kelvin::Liquid::water_25c();
        let positive_or = |key: &str, v: Option<f64>, d: f64| -> Result<f64, SceneError> {
            let v = v.unwrap_or(d);
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(self.bad("capillary", key, format!("must be finite and > 0, got {v}")))
            }
        };
        let liquid = caking_capillary::kelvin::Liquid::new(
            positive_or("surface_tension", self.c.surface_tension, 0.072)?,
            positive_or("molar_volume", self.c.molar_volume, water.molar_volume)?,
            positive_or("temperature", self.c.temperature, water.temperature)?,
        )
        .map_err(|e| self.bad("capillary", "humidity", e.to_string()))?;
        if caking_capillary::AnyLaw::new(self.law).suction_law().is_none() {
            return Err(self.bad(
                "capillary",
                "law",
                format!(
                    "'{}' has no constant-suction form; with `humidity` use toroidal, toroidal-gorge or \
                                     young-laplace",
                    self.c.law
                ),
            ));
        }
        let params = caking_engine::SuctionParams::from_humidity(
            &liquid,
            a,
            self.theta.to_radians(),
            self.formation,
            self.c.viscous_damping.unwrap_or(0.0),
        )
        .map_err(|e| self.engine(e))?;
        Ok(WetChoice {
            law: self.law,
            rule: WetRule::Suction(params),
        })
    }

    /// The fixed-volume stage (`volume`, `saturation`, or the liquid of a distribute_liquid
    /// phase).
    fn volume(&self, at_contact: AtContact) -> Result<WetChoice, SceneError> {
        let volume = match (self.c.volume, self.c.saturation) {
            (Some(_), _) | (_, Some(_)) if self.distributes => {
                let key = if self.c.volume.is_some() {
                    "volume"
                } else {
                    "saturation"
                };
                return Err(self.bad(
                    "capillary",
                    key,
                    "not used with a distribute_liquid phase, which gives the liquid: remove it".into(),
                ));
            }
            // No liquid before the distribute_liquid phase, which places it once.
            (None, None) if self.distributes => VolumeRule::Dry,
            (Some(v), None) => VolumeRule::PerBridge(v),
            (None, Some(s)) => VolumeRule::Saturation(
                crate::phases::saturation_rule(s).map_err(|m| self.bad("capillary", "saturation", m))?,
            ),
            _ => {
                return Err(self.bad(
                    "capillary",
                    "volume",
                    "give exactly one of `volume` or `saturation`".into(),
                ))
            }
        };
        let params = CapillaryParams {
            surface_tension: self.c.surface_tension.unwrap_or(0.072),
            contact_angle: self.theta.to_radians(),
            formation: self.formation,
            volume,
            viscous_damping: self.c.viscous_damping.unwrap_or(0.0),
        };
        params.validate().map_err(|e| self.engine(e))?;
        Ok(WetChoice {
            law: self.law,
            rule: WetRule::Volume(params, at_contact),
        })
    }
}
