//! Validation of a parsed scene and lowering to engine types; [`Scene::build`] makes the
//! one exhaustive choice of concrete stage types.

use std::path::{Path, PathBuf};

use caking_capillary::contact_rule::{AtContact, WithContactRule};
use caking_capillary::law::AnyLaw;
use caking_capillary::LawKind;
use caking_engine::protocol::Protocol;
use caking_engine::{
    CapillaryParams, CapillaryStage, Composed, ContactLaw, Coulomb, Domain, Dynamics, EngineError, Hertz,
    LinearSpringDashpot, NoCapillary, NumericalDamping, Off, Particles, Settings, Simulation, Sphere, Vec3,
    Wall,
};
use rand::{Rng, SeedableRng};

use crate::file::{PackingTable, SceneFile};
use crate::phases::Phase;
use crate::{locate_key, SceneError};

mod capillary;

/// The normal contact model chosen by `[contact] model`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactChoice {
    /// `linear`.
    Linear(LinearSpringDashpot),
    /// `hertz`.
    Hertz(Hertz),
}

/// The capillary stage chosen by `[capillary]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WetChoice {
    /// The law.
    pub law: LawKind,
    /// The stage's rule and parameters.
    pub rule: WetRule,
}

/// How the bridges' liquid is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WetRule {
    /// Fixed volume per bridge (`volume`, `saturation`, or a distribute_liquid phase): the
    /// seed's [`CapillaryStage`], with the force while the spheres overlap (`at_contact`).
    Volume(CapillaryParams, AtContact),
    /// Constant suction from `humidity` (Kelvin): [`caking_engine::ConstantSuctionStage`].
    Suction(caking_engine::SuctionParams),
}

/// A kinematic group.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// Name.
    pub name: String,
    /// Velocity [m/s].
    pub velocity: Vec3,
    /// Member ids.
    pub members: Vec<usize>,
}

/// A validated scene, ready to build.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene file.
    pub path: PathBuf,
    text: String,
    /// Spheres.
    pub spheres: Vec<Sphere>,
    /// The particle file and how it was read (format, units), where the spheres come from one.
    pub particle_file: Option<String>,
    /// Box.
    pub domain: Domain,
    /// Engine settings.
    pub settings: Settings,
    /// Steps to run without phases (`[simulation] steps`; 0 with phases).
    pub steps: u64,
    /// Protocol phases in order (empty: run `steps`).
    pub phases: Vec<Phase>,
    /// Normal model.
    pub contact: ContactChoice,
    /// Friction, if any.
    pub friction: Option<Coulomb>,
    /// Capillary stage, if any.
    pub wet: Option<WetChoice>,
    /// Van der Waals attraction, if any.
    pub vdw: Option<caking_engine::VanDerWaals>,
    /// Kinematic groups.
    pub groups: Vec<Group>,
    /// Steps between CSV rows.
    pub csv_every: u64,
    /// Steps between VTK snapshots (0: none).
    pub vtk_every: u64,
    /// Steps between checkpoints (0: none).
    pub checkpoint_every: u64,
}

/// Box corners and periodicity a particle source may define.
pub(crate) type FileBox = (Option<[f64; 3]>, Option<[f64; 3]>, Option<[bool; 3]>);

fn v3(a: [f64; 3]) -> Vec3 {
    Vec3::from_array(a)
}

impl Scene {
    fn invalid(&self, table: &str, key: &str, message: impl Into<String>) -> SceneError {
        invalid_in(&self.path, &self.text, table, key, message)
    }

    /// Validates a parsed file and lowers it; `dir` resolves relative file names.
    pub fn lower(path: &Path, text: &str, dir: &Path, f: SceneFile) -> Result<Scene, SceneError> {
        let bad = |table: &str, key: &str, message: String| invalid_in(path, text, table, key, message);
        let positive = |table: &str, key: &str, v: f64| -> Result<f64, SceneError> {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(bad(table, key, format!("must be finite and > 0, got {v}")))
            }
        };
        let density = positive("particles", "density", f.particles.density)?;
        // Particles and, where they define one, the box.
        let sources = [
            f.particles.spheres.is_some(),
            f.particles.file.is_some(),
            f.particles.lattice.is_some(),
            f.particles.packing.is_some(),
        ];
        if sources.iter().filter(|&&s| s).count() != 1 {
            return Err(bad(
                "particles",
                "spheres",
                "give exactly one of `spheres`, `file`, `[particles.lattice]` or `[particles.packing]`"
                    .into(),
            ));
        }
        crate::sources::check_keys(path, text, &f.particles)?;
        let (mut file_box, mut particle_file): (FileBox, _) = ((None, None, None), None);
        let spheres: Vec<Sphere> = if let Some(list) = &f.particles.spheres {
            crate::groups::check_inline_spheres(path, text, list)?;
            list.iter()
                .map(|s| Sphere {
                    velocity: v3(s.velocity.unwrap_or([0.0; 3])),
                    ..Sphere::at_rest(v3(s.position), s.radius, density)
                })
                .collect()
        } else if let Some(name) = &f.particles.file {
            let loaded = crate::sources::load(path, text, &dir.join(name), &f.particles, density)?;
            (file_box, particle_file) = (loaded.file_box, Some(loaded.description));
            loaded.spheres
        } else if let Some(pk) = &f.particles.packing {
            let periodic = f.domain.periodic.unwrap_or([true; 3]);
            let packing =
                generate_packing(pk, periodic).map_err(|(key, m)| bad("particles.packing", key, m))?;
            let d = packing.domain();
            file_box = (Some(d.min.to_array()), Some(d.max.to_array()), Some(periodic));
            packing
                .centres()
                .iter()
                .zip(packing.radii())
                .map(|(&x, &r)| Sphere::at_rest(v3(x), r, density))
                .collect()
        } else {
            let l = f.particles.lattice.as_ref().expect("one source is present");
            let r = positive("particles.lattice", "radius", l.radius)?;
            let solid = 1.0 - l.porosity;
            if !(solid > 0.0 && solid <= std::f64::consts::PI / 6.0) {
                return Err(bad(
                    "particles.lattice",
                    "porosity",
                    format!(
                        "must be in [1 - pi/6, 1) = [0.4764, 1) for a cubic lattice, got {}",
                        l.porosity
                    ),
                ));
            }
            let total = l.count.iter().try_fold(1usize, |n, &c| n.checked_mul(c));
            if l.count.contains(&0) || total.is_none_or(|n| n > caking_packing::MAX_COUNT) {
                return Err(bad(
                    "particles.lattice",
                    "count",
                    format!(
                        "every count must be >= 1 and their product at most {} spheres, got {:?}",
                        caking_packing::MAX_COUNT,
                        l.count
                    ),
                ));
            }
            let a = r * (4.0 * std::f64::consts::PI / (3.0 * solid)).cbrt();
            let jitter = l.jitter.unwrap_or(0.9);
            if !(0.0..=1.0).contains(&jitter) {
                return Err(bad(
                    "particles.lattice",
                    "jitter",
                    format!("must be in [0, 1], got {jitter}"),
                ));
            }
            let amp = 0.5 * jitter * (a - 2.0 * r);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(l.seed.unwrap_or(12345));
            let mut out = Vec::with_capacity(l.count.iter().product());
            for k in 0..l.count[2] {
                for j in 0..l.count[1] {
                    for i in 0..l.count[0] {
                        let mut c = Vec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5) * a;
                        if amp > 0.0 {
                            c += Vec3::new(
                                rng.gen_range(-amp..=amp),
                                rng.gen_range(-amp..=amp),
                                rng.gen_range(-amp..=amp),
                            );
                        }
                        out.push(Sphere::at_rest(c, r, density));
                    }
                }
            }
            let n = l.count.map(|c| c as f64 * a);
            file_box = (Some([0.0; 3]), Some(n), Some([true; 3]));
            out
        };
        crate::groups::check_centres(path, text, &spheres, f.particles.file.is_some())?;
        let min = f
            .domain
            .min
            .or(file_box.0)
            .ok_or_else(|| bad("domain", "min", "missing: give [domain] min".into()))?;
        let max = f
            .domain
            .max
            .or(file_box.1)
            .ok_or_else(|| bad("domain", "max", "missing: give [domain] max".into()))?;
        let periodic = f.domain.periodic.or(file_box.2).unwrap_or([false; 3]);
        let domain = Domain::new(v3(min), v3(max), periodic).map_err(|e| engine_error(path, text, e))?;
        // Contact.
        let zeta = f.contact.damping_ratio.unwrap_or(1.0);
        let contact = match f.contact.model.as_str() {
            "linear" => {
                let k = f
                    .contact
                    .stiffness
                    .ok_or_else(|| bad("contact", "stiffness", "missing for model = \"linear\"".into()))?;
                ContactChoice::Linear(
                    LinearSpringDashpot::new(k, zeta).map_err(|e| engine_error(path, text, e))?,
                )
            }
            "hertz" => {
                let e = f.contact.effective_modulus.ok_or_else(|| {
                    bad(
                        "contact",
                        "effective_modulus",
                        "missing for model = \"hertz\"".into(),
                    )
                })?;
                ContactChoice::Hertz(Hertz::new(e, zeta).map_err(|e| engine_error(path, text, e))?)
            }
            other => {
                return Err(bad(
                    "contact",
                    "model",
                    format!("unknown model '{other}'; known: linear, hertz"),
                ))
            }
        };
        let friction = match &f.friction {
            None => None,
            Some(t) => Some(
                Coulomb::new(
                    t.coefficient,
                    t.stiffness_ratio.unwrap_or(2.0 / 7.0),
                    t.damping_ratio.unwrap_or(1.0),
                )
                .map_err(|e| engine_error(path, text, e))?,
            ),
        };
        let wet = match &f.capillary {
            None => None,
            Some(c) => Some(capillary::lower_capillary(path, text, &f, c)?),
        };
        let mut walls = Vec::with_capacity(f.walls.len());
        for w in &f.walls {
            let wall = match (w.target_force, w.gain, w.max_speed) {
                (None, None, None) => {
                    Wall::new(v3(w.point), v3(w.normal), v3(w.velocity.unwrap_or([0.0; 3])))
                }
                (Some(target_force), Some(gain), Some(max_speed)) if w.velocity.is_none() => Wall::servo(
                    v3(w.point),
                    v3(w.normal),
                    caking_engine::Servo {
                        target_force,
                        gain,
                        max_speed,
                    },
                ),
                _ => {
                    return Err(bad(
                        "wall",
                        "target_force",
                        "a servo wall needs target_force, gain and max_speed, and no velocity".into(),
                    ))
                }
            };
            walls.push(wall.map_err(|e| engine_error(path, text, e))?);
        }
        let groups = crate::groups::lower_groups(path, text, &f.groups, &spheres)?;
        let vdw = match &f.van_der_waals {
            None => None,
            Some(v) => Some(
                caking_engine::VanDerWaals::new(
                    v.hamaker,
                    v.min_gap.unwrap_or(0.4e-9),
                    v.cutoff.unwrap_or(10e-9),
                )
                .map_err(|e| engine_error(path, text, e))?,
            ),
        };
        let out = f.output.clone();
        let csv_given = out.as_ref().and_then(|o| o.csv_every);
        if csv_given == Some(0) {
            return Err(bad("output", "csv_every", "must be >= 1".into()));
        }
        let steps = plain_steps(f.simulation.steps, !f.phases.is_empty())
            .map_err(|m| bad("simulation", "steps", m))?;
        let csv_every = csv_given.unwrap_or((steps / 100).max(1));
        let mean_radius = spheres.iter().map(|s| s.radius).sum::<f64>() / spheres.len().max(1) as f64;
        let phases = crate::phases::lower_phases(
            &f,
            &domain,
            mean_radius,
            csv_given,
            &|n: usize, key: &str, m: String| invalid_phase(path, text, n, key, m),
        )?;
        Ok(Scene {
            path: path.to_path_buf(),
            text: text.to_string(),
            spheres,
            particle_file,
            domain,
            settings: Settings {
                dt: f.simulation.dt,
                skin: f.simulation.skin,
                gravity: f.gravity.map(|g| v3(g.acceleration)),
                damping: f.numerical_damping.map(|d| NumericalDamping {
                    coefficient: d.coefficient,
                }),
                walls,
                threads: f.simulation.threads.unwrap_or(1),
                energy: f.simulation.energy.unwrap_or(false),
            },
            steps,
            phases,
            contact,
            friction,
            wet,
            vdw,
            groups,
            csv_every,
            vtk_every: out.as_ref().and_then(|o| o.vtk_every).unwrap_or(0),
            checkpoint_every: out.and_then(|o| o.checkpoint_every).unwrap_or(0),
        })
    }

    /// The scene's TOML text (what its run folder's manifest hashes).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The observers a run writes, for the schedule line.
    pub fn observers(&self) -> Vec<&'static str> {
        let mut v = vec!["csv"];
        if self.vtk_every > 0 {
            v.push("vtk");
        }
        v
    }

    /// Builds the simulation with `threads` (overriding the scene's) worker threads.
    pub fn build(&self, threads: Option<usize>) -> Result<Box<dyn Dynamics>, SceneError> {
        Ok(self.build_protocol(threads)?.into_dynamics())
    }

    /// Builds the simulation as a [`Protocol`] object, which also runs the phases.
    pub fn build_protocol(&self, threads: Option<usize>) -> Result<Box<dyn Protocol>, SceneError> {
        let mut settings = self.settings.clone();
        if let Some(t) = threads {
            settings.threads = t;
        }
        let mut particles = Particles::new(&self.spheres).map_err(|e| self.engine(e))?;
        for g in &self.groups {
            let k = particles.add_group(g.velocity);
            for &id in &g.members {
                particles.set_kinematic(id, k).map_err(|e| self.engine(e))?;
            }
        }
        match (self.contact, self.friction) {
            (ContactChoice::Linear(n), None) => self.with_vdw(
                particles,
                settings,
                Composed {
                    normal: n,
                    tangential: Off,
                },
            ),
            (ContactChoice::Linear(n), Some(t)) => self.with_vdw(
                particles,
                settings,
                Composed {
                    normal: n,
                    tangential: t,
                },
            ),
            (ContactChoice::Hertz(n), None) => self.with_vdw(
                particles,
                settings,
                Composed {
                    normal: n,
                    tangential: Off,
                },
            ),
            (ContactChoice::Hertz(n), Some(t)) => self.with_vdw(
                particles,
                settings,
                Composed {
                    normal: n,
                    tangential: t,
                },
            ),
        }
    }

    fn with_vdw<C: ContactLaw + 'static>(
        &self,
        particles: Particles,
        settings: Settings,
        contact: C,
    ) -> Result<Box<dyn Protocol>, SceneError> {
        match self.vdw {
            None => self.finish(particles, settings, contact),
            Some(vdw) => self.finish(particles, settings, caking_engine::WithVdw { contact, vdw }),
        }
    }

    fn finish<C: ContactLaw + 'static>(
        &self,
        particles: Particles,
        settings: Settings,
        contact: C,
    ) -> Result<Box<dyn Protocol>, SceneError> {
        let sim: Box<dyn Protocol> = match &self.wet {
            None => Box::new(
                Simulation::new(particles, self.domain, contact, NoCapillary, settings)
                    .map_err(|e| self.engine(e))?,
            ),
            Some(WetChoice {
                law,
                rule: WetRule::Suction(params),
            }) => {
                let stage = caking_engine::ConstantSuctionStage::new(AnyLaw::new(*law), *params)
                    .map_err(|e| self.engine(e))?;
                Box::new(
                    Simulation::new(particles, self.domain, contact, stage, settings)
                        .map_err(|e| self.engine(e))?,
                )
            }
            Some(WetChoice {
                law,
                rule: WetRule::Volume(params, at_contact),
            }) => {
                let law = WithContactRule {
                    law: AnyLaw::new(*law),
                    at_contact: *at_contact,
                };
                let stage = CapillaryStage::new(law, *params).map_err(|e| self.engine(e))?;
                Box::new(
                    Simulation::new(particles, self.domain, contact, stage, settings)
                        .map_err(|e| self.engine(e))?,
                )
            }
        };
        Ok(sim)
    }

    /// Whether a distribute_liquid phase gives the liquid (the stage starts without bridges).
    pub fn liquid_from_phase(&self) -> bool {
        self.phases
            .iter()
            .any(|p| matches!(p, Phase::DistributeLiquid { .. }))
    }

    fn engine(&self, e: EngineError) -> SceneError {
        engine_error(&self.path, &self.text, e)
    }

    /// An error about `table.key` of this scene, with the key's line where found.
    pub fn error_at(&self, table: &str, key: &str, message: impl Into<String>) -> SceneError {
        self.invalid(table, key, message)
    }
}

/// The steps of a scene without phases (`[simulation] steps`, at most `MAX_STEPS`); 0 with
/// phases, which give their own durations. `Err` is the message about `simulation.steps`.
fn plain_steps(steps: Option<u64>, has_phases: bool) -> Result<u64, String> {
    match (steps, has_phases) {
        (Some(s), false) => crate::phases::step_rule(s as f64, || "steps".into()).map(|()| s),
        (None, false) => Err("missing: give [simulation] steps, or [[phase]] tables".into()),
        (Some(_), true) => {
            Err("not used with [[phase]] tables: give a phase with kind = \"run\" and steps instead".into())
        }
        (None, true) => Ok(0),
    }
}

/// An error about `key` of the `index`-th (0-based) `[[phase]]` table.
fn invalid_phase(path: &Path, text: &str, index: usize, key: &str, message: String) -> SceneError {
    SceneError::Invalid {
        path: path.display().to_string(),
        line: crate::locate_nth_key(text, "phase", index, key),
        key: format!("phase[{}].{key}", index + 1),
        message,
    }
}

/// Generates the `[particles.packing]` packing; errors name the key.
fn generate_packing(
    t: &PackingTable,
    periodic: [bool; 3],
) -> Result<caking_packing::Packing, (&'static str, String)> {
    use caking_packing::{PackRequest, PackingError, SizeDistribution};
    let sizes = match (t.radius, t.radius_min, t.radius_max, t.median, t.sigma) {
        (Some(radius), None, None, None, None) => SizeDistribution::Mono { radius },
        (None, Some(min), Some(max), None, None) => SizeDistribution::Uniform { min, max },
        (None, None, None, Some(median), Some(sigma)) => SizeDistribution::LogNormal { median, sigma },
        _ => {
            return Err((
                "radius",
                "give `radius` (monosized), or `radius_min` and `radius_max` (uniform), or `median` and \
                 `sigma` (log-normal)"
                    .into(),
            ))
        }
    };
    let request = PackRequest {
        count: t.count,
        porosity: t.porosity,
        sizes,
        periodic,
        seed: t.seed,
    };
    caking_packing::pack(&request, &mut |_| {})
        .map(|(p, _)| p)
        .map_err(|e| {
            let key = match &e {
                PackingError::InvalidParameter { name, .. } => match *name {
                    "porosity" => "porosity",
                    "count" => "count",
                    "psd min radius" => "radius_min",
                    "psd max radius" | "psd max/min" => "radius_max",
                    "psd median radius" => "median",
                    "psd sigma" => "sigma",
                    "radius" | "min" | "max" | "median" | "sigma" => "radius",
                    _ => "count",
                },
                PackingError::Jammed { .. } => "porosity",
                _ => "count",
            };
            (key, format!("caking-packing: {e}"))
        })
}

pub(crate) fn invalid_in(
    path: &Path,
    text: &str,
    table: &str,
    key: &str,
    message: impl Into<String>,
) -> SceneError {
    SceneError::Invalid {
        path: path.display().to_string(),
        line: locate_key(text, table, key),
        key: format!("{table}.{key}"),
        message: message.into(),
    }
}

/// Maps an engine error (or a box error, named as the engine names it) to a scene error at
/// the key it names, where it names one.
fn engine_error(path: &Path, text: &str, e: impl Into<EngineError>) -> SceneError {
    let e = e.into();
    let key = match &e {
        EngineError::InvalidParameter { name, .. } => {
            name.split_once('.').map(|(t, k)| (t.to_string(), k.to_string()))
        }
        EngineError::TimeStepTooLarge { .. } => Some(("simulation".into(), "dt".into())),
        _ => None,
    };
    match key {
        Some((table, k)) => invalid_in(path, text, &table, &k, e.to_string()),
        None => SceneError::Engine {
            path: path.display().to_string(),
            source: e,
        },
    }
}
