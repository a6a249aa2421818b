//! The scene's protocol phases (`[[phase]]` tables): validated values, run in order
//! by [`crate::experiment::Experiment`] through [`caking_engine::protocol::Protocol`].
//!
//! ```toml
//! [[phase]]
//! kind = "distribute_liquid"   # liquid into bridges within the [capillary] cut-off
//! saturation = 0.0064          # nu = liquid / pore volume; or: humidity = 0.8 (Kelvin)
//!
//! [[phase]]
//! kind = "fix_layers"          # optional: hold the layers while equilibrating (the seed)
//! layer_thickness_radii = 2.0
//!
//! [[phase]]
//! kind = "equilibrate"         # until KE < kinetic_energy_ratio x N_b F R
//! kinetic_energy_ratio = 1e-6
//! max_time = 1e-4              # s
//!
//! [[phase]]
//! kind = "tensile"             # bottom layer fixed, top layer pulled up
//! velocity = 0.1               # m/s
//! displacement_radii = 0.6
//!
//! [[phase]]
//! kind = "run"                 # plain steps with the [output] series
//! steps = 1000
//! ```
//!
//! Humidity: `distribute_liquid` with `humidity = a_w` gives each pair within the cut-off
//! the volume of a toroidal bridge at the Kelvin suction Dp = -(R_g T / V_m) ln a_w (seed
//! eq. 2) at its gap when the phase runs, then keeps that volume fixed (the seed's rule);
//! see [`caking_engine::protocol::distribute_humidity`].

use std::fmt;

use caking_capillary::kelvin::Liquid;
use caking_engine::protocol::{EquilibrateOptions, TensileOptions};

/// Where a `distribute_liquid` phase takes its liquid from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LiquidSource {
    /// Saturation degree nu [-], spread equally over the bridges (the seed).
    Saturation(f64),
    /// Relative humidity a_w [-] and the liquid for the Kelvin equation.
    Humidity {
        /// a_w in (0, 1].
        humidity: f64,
        /// Molar volume and temperature (the surface tension is the stage's).
        liquid: Liquid,
    },
}

/// A validated protocol phase.
#[derive(Debug, Clone, PartialEq)]
pub enum Phase {
    /// Fill the bridges.
    DistributeLiquid {
        /// Saturation or humidity.
        source: LiquidSource,
        /// Cut-off gap over R* (from `[capillary] cutoff_ratio`).
        cutoff_ratio: f64,
    },
    /// Run to rest.
    Equilibrate {
        /// Engine options.
        options: EquilibrateOptions,
        /// Whether the time limit is an error.
        require_converged: bool,
    },
    /// Hold the bottom and top layers at rest.
    FixLayers {
        /// Layer thickness over the mean radius [-].
        layer_thickness_radii: f64,
    },
    /// The tensile test.
    Tensile {
        /// Layer thickness over the mean radius [-]; `None`: the layers of the fix_layers
        /// phase before.
        layer_thickness_radii: Option<f64>,
        /// Failure: the stress falls below this fraction of the peak after it [-].
        failure_fraction: f64,
        /// Engine options.
        options: TensileOptions,
    },
    /// Plain steps.
    Run {
        /// Steps.
        steps: u64,
        /// Steps between CSV rows.
        csv_every: u64,
    },
}

impl Phase {
    /// The kind as written in the scene.
    pub fn kind(&self) -> &'static str {
        match self {
            Phase::DistributeLiquid { .. } => "distribute_liquid",
            Phase::Equilibrate { .. } => "equilibrate",
            Phase::FixLayers { .. } => "fix_layers",
            Phase::Tensile { .. } => "tensile",
            Phase::Run { .. } => "run",
        }
    }
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Phase::DistributeLiquid {
                source: LiquidSource::Saturation(nu),
                cutoff_ratio,
            } => write!(
                f,
                "distribute_liquid: saturation {nu} (nu V_pores spread equally over the pairs with gap <= \
                 {cutoff_ratio} R*), volume fixed per bridge"
            ),
            Phase::DistributeLiquid {
                source: LiquidSource::Humidity { humidity, liquid },
                cutoff_ratio,
            } => {
                let dp = -liquid.pressure_scale() * humidity.ln();
                write!(
                    f,
                    "distribute_liquid: humidity {humidity} (Kelvin suction {dp:.4e} Pa at {} K): each pair with \
                     gap <= {cutoff_ratio} R* gets the toroidal volume at that suction, volume then fixed",
                    liquid.temperature
                )
            }
            Phase::Equilibrate {
                options: o,
                require_converged,
            } => {
                write!(
                    f,
                    "equilibrate: until KE < {:e} N_b F R for {} critical steps (sampled every {} steps), at most \
                     {:e} s ({})",
                    o.relative_threshold,
                    o.window_critical_steps,
                    o.check_every,
                    o.max_time,
                    if *require_converged {
                        "error if not reached"
                    } else {
                        "warning if not reached"
                    }
                )?;
                match o.quench_critical_steps {
                    Some(q) => write!(f, "; velocity quench tau = {q} critical steps"),
                    None => write!(f, "; no quench"),
                }
            }
            Phase::FixLayers { layer_thickness_radii } => write!(
                f,
                "fix_layers: the particles within {layer_thickness_radii} R of the box bottom and top held at rest \
                 (the tensile test's walls)"
            ),
            Phase::Tensile {
                layer_thickness_radii,
                failure_fraction,
                options: o,
            } => {
                match layer_thickness_radii {
                    Some(t) => write!(f, "tensile: layers {t} R thick")?,
                    None => write!(f, "tensile: the fix_layers layers")?,
                }
                write!(
                    f,
                    ", top layer at {:e} m/s up to {} R, sample every {} steps; failure below {} of the peak",
                    o.velocity, o.max_displacement_ratio, o.sample_every, failure_fraction
                )?;
                if let Some(s) = o.stop_below_fraction {
                    write!(
                        f,
                        ", ends early below {s} of the peak for {} R",
                        o.stop_window_ratio
                    )?;
                }
                Ok(())
            }
            Phase::Run { steps, csv_every } => write!(f, "run: {steps} steps (CSV every {csv_every})"),
        }
    }
}

/// A phase error: `(phase index, key, message)` to the scene's error.
pub(crate) type PhaseError<'a> = &'a dyn Fn(usize, &str, String) -> crate::SceneError;

fn positive(bad: PhaseError, n: usize, key: &str, v: f64) -> Result<f64, crate::SceneError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad(n, key, format!("must be finite and > 0, got {v}")))
    }
}

/// Most steps one run or phase may take: 1e12 (a 10 000-sphere REV at 1e7 particle-steps/s
/// would take 30 years), so that a mistyped duration is refused instead of running for ever
/// or overflowing a step counter.
pub const MAX_STEPS: u64 = 1_000_000_000_000;

/// Steps between the samples of a tensile curve when the scene does not say.
pub const DEFAULT_SAMPLE_EVERY: u64 = 50;

/// Checks that `steps` (a count, or a duration over the time step) is at most [`MAX_STEPS`].
pub(crate) fn step_rule(steps: f64, what: impl FnOnce() -> String) -> Result<(), String> {
    if steps <= MAX_STEPS as f64 {
        Ok(())
    } else {
        Err(format!(
            "{} is {steps:.3e} steps, more than the {MAX_STEPS:e} a run may take",
            what()
        ))
    }
}

/// Checks that a phase lasting `seconds` (described by `what`) takes at most [`MAX_STEPS`]
/// steps of the scene's time step (an invalid time step is refused by its own rule).
fn duration_rule(
    f: &crate::file::SceneFile,
    bad: PhaseError,
    n: usize,
    key: &str,
    seconds: f64,
    what: impl FnOnce() -> String,
) -> Result<(), crate::SceneError> {
    let dt = f.simulation.dt;
    if dt.is_finite() && dt > 0.0 {
        step_rule(seconds / dt, || format!("{} at dt = {dt:e} s", what())).map_err(|m| bad(n, key, m))?;
    }
    Ok(())
}

/// A fraction in (0, 1).
fn fraction(bad: PhaseError, n: usize, key: &str, v: f64) -> Result<f64, crate::SceneError> {
    if v.is_finite() && v > 0.0 && v < 1.0 {
        Ok(v)
    } else {
        Err(bad(n, key, format!("must be in (0, 1), got {v}")))
    }
}

/// The rule of a saturation degree nu = liquid volume / pore volume, wherever a scene gives
/// one: in (0, 1) (the pores cannot hold more liquid than their volume).
pub(crate) fn saturation_rule(nu: f64) -> Result<f64, String> {
    if nu.is_finite() && nu > 0.0 && nu < 1.0 {
        Ok(nu)
    } else {
        Err(format!(
            "must be in (0, 1) (liquid volume over pore volume), got {nu}"
        ))
    }
}

/// An equilibrate phase (the `n`-th) needs bridges before it: its rest threshold is
/// kinetic_energy_ratio x N_b F R, 0 J without them, so it could never converge.
fn liquid_before(f: &crate::file::SceneFile, n: usize, bad: PhaseError) -> Result<(), crate::SceneError> {
    let at_start = f
        .capillary
        .as_ref()
        .is_some_and(|c| c.volume.is_some() || c.saturation.is_some() || c.humidity.is_some());
    let distributed = f.phases[..n]
        .iter()
        .any(|p| matches!(p, crate::file::PhaseTable::DistributeLiquid(_)));
    if at_start || distributed {
        return Ok(());
    }
    Err(bad(
        n,
        "kind",
        "equilibrate needs bridges before it: its rest threshold is kinetic_energy_ratio x N_b F R, 0 J without \
         bridges, so it could never converge (give [capillary] liquid, or a distribute_liquid phase before it)"
            .into(),
    ))
}

/// Validates the `[[phase]]` tables of `f` (box `domain`, particles of `mean_radius`).
pub(crate) fn lower_phases(
    f: &crate::file::SceneFile,
    domain: &caking_engine::Domain,
    mean_radius: f64,
    csv_every: Option<u64>,
    bad: PhaseError,
) -> Result<Vec<Phase>, crate::SceneError> {
    use crate::file::PhaseTable;
    let mut out = Vec::with_capacity(f.phases.len());
    let mut tensile_at: Option<usize> = None;
    let mut layers_at: Option<usize> = None;
    // Layer thickness over R: positive, two layers fit in the box, the box open along z.
    let layer_thickness = |n: usize, given: Option<f64>| -> Result<f64, crate::SceneError> {
        if domain.boundary[2].is_periodic() {
            return Err(bad(
                n,
                "kind",
                "the tensile layers need a box open along z ([domain] periodic = [.., .., false]): they are the \
                 box's bottom and top"
                    .into(),
            ));
        }
        let thickness = positive(bad, n, "layer_thickness_radii", given.unwrap_or(2.0))?;
        let height = domain.lengths().z;
        if 2.0 * thickness * mean_radius >= height {
            return Err(bad(
                n,
                "layer_thickness_radii",
                format!(
                    "{thickness} R = {:e} m: two layers do not fit in the box height {height:e} m",
                    thickness * mean_radius
                ),
            ));
        }
        Ok(thickness)
    };
    for (n, t) in f.phases.iter().enumerate() {
        let phase = match t {
            PhaseTable::DistributeLiquid(d) => {
                let Some(cap) = &f.capillary else {
                    return Err(bad(
                        n,
                        "kind",
                        "distribute_liquid needs a [capillary] table (the bridge law)".into(),
                    ));
                };
                if cap.formation.as_deref().unwrap_or("condensation") != "condensation" {
                    return Err(bad(
                        n,
                        "kind",
                        "distribute_liquid needs [capillary] formation = \"condensation\" (it fills the pairs \
                         within the cut-off)"
                            .into(),
                    ));
                }
                let cutoff_ratio = cap.cutoff_ratio();
                let source = match (d.saturation, d.humidity) {
                    (Some(nu), None) => {
                        saturation_rule(nu).map_err(|m| bad(n, "saturation", m))?;
                        for (key, v) in [("temperature", d.temperature), ("molar_volume", d.molar_volume)] {
                            if v.is_some() {
                                return Err(bad(n, key, "only with `humidity` (the Kelvin equation)".into()));
                            }
                        }
                        LiquidSource::Saturation(nu)
                    }
                    (None, Some(a)) => {
                        if !(a.is_finite() && a > 0.0 && a <= 1.0) {
                            return Err(bad(
                                n,
                                "humidity",
                                format!("must be in (0, 1] (a fraction, not per cent), got {a}"),
                            ));
                        }
                        let water = Liquid::water_25c();
                        let temperature =
                            positive(bad, n, "temperature", d.temperature.unwrap_or(water.temperature))?;
                        let molar_volume = positive(
                            bad,
                            n,
                            "molar_volume",
                            d.molar_volume.unwrap_or(water.molar_volume),
                        )?;
                        let gamma = cap.surface_tension.unwrap_or(0.072);
                        let liquid = Liquid::new(gamma, molar_volume, temperature)
                            .map_err(|e| bad(n, "humidity", e.to_string()))?;
                        LiquidSource::Humidity { humidity: a, liquid }
                    }
                    _ => {
                        return Err(bad(
                            n,
                            "saturation",
                            "give exactly one of `saturation` or `humidity`".into(),
                        ))
                    }
                };
                Phase::DistributeLiquid { source, cutoff_ratio }
            }
            PhaseTable::Equilibrate(e) => {
                liquid_before(f, n, bad)?;
                let d = EquilibrateOptions::default();
                let relative_threshold = positive(
                    bad,
                    n,
                    "kinetic_energy_ratio",
                    e.kinetic_energy_ratio.unwrap_or(d.relative_threshold),
                )?;
                let max_time = positive(bad, n, "max_time", e.max_time.unwrap_or(d.max_time))?;
                duration_rule(f, bad, n, "max_time", max_time, || format!("{max_time:e} s"))?;
                let window_critical_steps = positive(
                    bad,
                    n,
                    "window_critical_steps",
                    e.window_critical_steps.unwrap_or(d.window_critical_steps),
                )?;
                let check_every = e.check_every.unwrap_or(d.check_every);
                if check_every == 0 {
                    return Err(bad(n, "check_every", "must be >= 1".into()));
                }
                let quench_critical_steps = match (e.quench.unwrap_or(true), e.quench_critical_steps) {
                    (true, q) => Some(positive(
                        bad,
                        n,
                        "quench_critical_steps",
                        q.or(d.quench_critical_steps).unwrap_or(50.0),
                    )?),
                    (false, None) => None,
                    (false, Some(_)) => {
                        return Err(bad(
                            n,
                            "quench_critical_steps",
                            "given with quench = false".into(),
                        ))
                    }
                };
                Phase::Equilibrate {
                    options: EquilibrateOptions {
                        relative_threshold,
                        max_time,
                        window_critical_steps,
                        check_every,
                        quench_critical_steps,
                    },
                    require_converged: e.require_converged.unwrap_or(false),
                }
            }
            PhaseTable::FixLayers(t) => {
                if let Some(first) = layers_at {
                    return Err(bad(
                        n,
                        "kind",
                        format!(
                            "a second fix_layers phase (the first is phase {}): one per scene",
                            first + 1
                        ),
                    ));
                }
                if let Some(first) = tensile_at {
                    return Err(bad(
                        n,
                        "kind",
                        format!(
                            "fix_layers after the tensile phase {}: it must come before",
                            first + 1
                        ),
                    ));
                }
                layers_at = Some(n);
                let thickness = layer_thickness(n, t.layer_thickness_radii)?;
                Phase::FixLayers {
                    layer_thickness_radii: thickness,
                }
            }
            PhaseTable::Tensile(t) => {
                if let Some(first) = tensile_at {
                    return Err(bad(
                        n,
                        "kind",
                        format!(
                            "a second tensile phase (the first is phase {}): one per scene",
                            first + 1
                        ),
                    ));
                }
                tensile_at = Some(n);
                let velocity = positive(bad, n, "velocity", t.velocity)?;
                let displacement = positive(bad, n, "displacement_radii", t.displacement_radii)?;
                let pull_time = displacement * mean_radius / velocity;
                duration_rule(f, bad, n, "displacement_radii", pull_time, || {
                    format!("{displacement} R at {velocity:e} m/s")
                })?;
                let thickness = match (layers_at, t.layer_thickness_radii) {
                    (Some(first), Some(_)) => {
                        return Err(bad(
                            n,
                            "layer_thickness_radii",
                            format!(
                                "the layers are those of the fix_layers phase {}: remove this key",
                                first + 1
                            ),
                        ))
                    }
                    (Some(_), None) => None,
                    (None, given) => Some(layer_thickness(n, given)?),
                };
                let sample_every = t.sample_every.unwrap_or(DEFAULT_SAMPLE_EVERY);
                if sample_every == 0 {
                    return Err(bad(n, "sample_every", "must be >= 1".into()));
                }
                if let Some(s) = t.stop_below_fraction {
                    fraction(bad, n, "stop_below_fraction", s)?;
                }
                let stop_window_ratio =
                    positive(bad, n, "stop_window_radii", t.stop_window_radii.unwrap_or(0.05))?;
                let failure_fraction =
                    fraction(bad, n, "failure_fraction", t.failure_fraction.unwrap_or(0.5))?;
                Phase::Tensile {
                    layer_thickness_radii: thickness,
                    failure_fraction,
                    options: TensileOptions {
                        velocity,
                        max_displacement_ratio: displacement,
                        stop_below_fraction: t.stop_below_fraction,
                        stop_window_ratio,
                        sample_every,
                    },
                }
            }
            PhaseTable::Run(r) => {
                if r.steps == 0 {
                    return Err(bad(n, "steps", "must be >= 1".into()));
                }
                step_rule(r.steps as f64, || "steps".into()).map_err(|m| bad(n, "steps", m))?;
                Phase::Run {
                    steps: r.steps,
                    csv_every: csv_every.unwrap_or((r.steps / 100).max(1)),
                }
            }
        };
        out.push(phase);
    }
    Ok(out)
}
