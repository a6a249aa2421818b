//! The experiment runner: a validated [`Scene`] runs its phases (or its plain steps) on the
//! simulation it builds, and reports to an [`Observer`]. The runner holds the protocol's
//! logic (the order of the phases, the failure point of the tensile curve, when a series
//! row, a snapshot or a checkpoint is due); observers only present or store what they are
//! given: the CLI's draws progress bars and writes files, validation's keeps the outcome
//! in memory.
//!
//! A run can be stopped and resumed with the same bits: a checkpoint is the engine's
//! checkpoint text followed by a `caking-phases 1` section holding the [`RunState`] (the
//! phase in progress and its state: the layers, the equilibration, the pull so far), and
//! [`Experiment::resume`] rebuilds the scene, restores both and carries on.

use std::time::Instant;

use caking_engine::protocol::{
    Equilibrium, HumidityReport, Layers, LiquidReport, Protocol, Pull, Rest, StressSample, TensileCurve,
};
use caking_engine::{Dynamics, EngineError};
use serde::{Deserialize, Serialize};

use crate::phases::{LiquidSource, Phase};
use crate::{Scene, SceneError};

/// The line that opens the runner's section of a checkpoint.
pub const PHASES_HEADER: &str = "caking-phases 1";

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The scene cannot be built or resumed.
    #[error("{0}")]
    Scene(#[from] SceneError),
    /// The engine failed while running.
    #[error("{context} stopped at step {step}: {source}")]
    Engine {
        /// What was running (`tensile`, `equilibrate`, `run`, ...).
        context: String,
        /// Step reached.
        step: u64,
        /// The engine's error.
        source: EngineError,
    },
    /// An equilibrate phase with `require_converged = true` hit its time limit.
    #[error(
        "phase {phase} (equilibrate, require_converged = true): time limit {max_time:e} s reached; {report}"
    )]
    NotConverged {
        /// Phase number (1-based).
        phase: usize,
        /// The time limit [s].
        max_time: f64,
        /// The equilibrium line.
        report: String,
    },
    /// The observer asked to stop (a signal); a checkpoint of this step was handed to it.
    #[error("stopped at step {step} in phase {phase} ({kind}) on request")]
    Stopped {
        /// Step reached.
        step: u64,
        /// Phase number (1-based; 1 for a scene without phases).
        phase: usize,
        /// Its kind.
        kind: &'static str,
    },
    /// An observer failed (a file could not be written).
    #[error("{0}")]
    Observer(String),
    /// A checkpoint cannot be read.
    #[error("checkpoint: {0}")]
    Checkpoint(String),
}

/// Snapshots the runner offers an observer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Snapshot {
    /// At an absolute step of a plain run (the `[output] vtk_every` cadence).
    Step(u64),
    /// Before the pull.
    Start,
    /// At the highest peak so far (offered again at every new peak).
    Peak,
    /// At the failure point: the first sample after the peak below the failure fraction
    /// of it (a later, higher peak makes it void: [`Observer::snapshot`] gets a new one).
    Failure,
    /// At the end of the pull.
    End,
}

/// What a run reports as it goes. Every method has a default that ignores the event, so an
/// observer implements only what it shows or stores.
pub trait Observer {
    /// Phase `index` (0-based) of `count` starts.
    fn phase_start(&mut self, _index: usize, _count: usize, _phase: &Phase) {}
    /// The phase ended after `seconds` of wall time.
    fn phase_end(&mut self, _index: usize, _phase: &Phase, _seconds: f64) {}
    /// A line of a phase's report.
    fn report(&mut self, _line: &str) {}
    /// A warning that does not stop the run.
    fn warning(&mut self, _line: &str) {}
    /// Progress within the current phase, a fraction in [0, 1], with a short status.
    fn progress(&mut self, _fraction: f64, _status: &str) {}
    /// A sample of the tensile curve (the first at zero displacement).
    fn tensile_sample(&mut self, _sample: &StressSample) {}
    /// A row of the series: the state after a phase, or at an output step of a run phase;
    /// `phase` is the kind of the phase it belongs to.
    fn series(&mut self, _sim: &dyn Dynamics, _phase: &str) -> Result<(), String> {
        Ok(())
    }
    /// A snapshot of the state.
    fn snapshot(&mut self, _which: Snapshot, _sim: &dyn Dynamics) -> Result<(), String> {
        Ok(())
    }
    /// A checkpoint (the text [`Experiment::resume`] reads), with the run state it holds.
    fn checkpoint(&mut self, _text: &str, _state: &RunState) -> Result<(), String> {
        Ok(())
    }
    /// The tensile phase ended.
    fn tensile(&mut self, _result: &TensileResult) -> Result<(), String> {
        Ok(())
    }
    /// Whether the run should stop now (checked between chunks of steps); the runner then
    /// hands a checkpoint to [`Observer::checkpoint`] and returns [`RunError::Stopped`].
    fn stop_requested(&self) -> bool {
        false
    }
}

/// An observer that ignores everything (the outcome still comes back from the run).
#[derive(Debug, Default, Clone, Copy)]
pub struct Quiet;

impl Observer for Quiet {}

/// The summary of a tensile test (what `tensile.json` holds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TensileSummary {
    /// Strength: the peak cross-section stress [Pa].
    pub strength_pa: f64,
    /// Displacement of the top layer at the peak, over the mean radius [-].
    pub peak_displacement_ratio: f64,
    /// Coordination number at the peak [-].
    pub coordination_at_peak: f64,
    /// Mean bridge force at the peak [N].
    pub mean_bridge_force_at_peak_n: f64,
    /// Live bridges at the peak.
    pub bridges_at_peak: usize,
    /// Cross-section stress of the first sample [Pa].
    pub start_stress_pa: f64,
    /// Cross-section stress of the last sample [Pa].
    pub end_stress_pa: f64,
    /// Displacement of the last sample, over the radius [-].
    pub end_displacement_ratio: f64,
    /// Failure: below this fraction of the peak after it [-].
    pub failure_fraction: f64,
    /// Displacement over the radius of the failure point, if the curve fell that low.
    pub failure_displacement_ratio: Option<f64>,
    /// Top-layer speed [m/s].
    pub velocity_m_per_s: f64,
    /// Cross-section area [m^2].
    pub area_m2: f64,
    /// Mean radius [m].
    pub mean_radius_m: f64,
    /// Particles.
    pub particles: usize,
    /// Steps of the pull.
    pub steps: u64,
    /// Wall time of the tensile phase [s] (summed over restarts).
    pub wall_time_s: f64,
}

/// The tensile phase's result: the curve and its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct TensileResult {
    /// The curve.
    pub curve: TensileCurve,
    /// Its summary.
    pub summary: TensileSummary,
    /// Index of the failure sample in the curve, if any.
    pub failure: Option<usize>,
}

/// A pull in progress with its failure bookkeeping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PullState {
    /// The engine's pull.
    pub pull: Pull,
    /// Index of the failure sample after the current peak, if reached.
    pub failure: Option<usize>,
}

/// Where a run stands: everything a checkpoint records beside the engine's state.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RunState {
    /// Index of the phase in progress (the number of phases done; 0 without phases).
    pub phase: usize,
    /// The layers held by a fix_layers phase, or the tensile phase's.
    pub layers: Option<Layers>,
    /// The equilibration in progress.
    pub rest: Option<Rest>,
    /// The pull in progress.
    pub pull: Option<PullState>,
    /// Absolute step a run phase runs to, once started.
    pub run_target: Option<u64>,
    /// What the liquid phase placed.
    pub liquid: Option<LiquidReport>,
    /// The humidity report of a liquid phase by humidity.
    pub humidity: Option<HumidityReport>,
    /// How the last equilibration ended.
    pub equilibrium: Option<Equilibrium>,
    /// Rows handed to [`Observer::series`] so far.
    pub series_rows: u64,
    /// Wall time spent in the tensile phase before this run (earlier runs of a restart) [s].
    pub tensile_seconds: f64,
}

/// What a whole run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// The final state (its reports: liquid, humidity, equilibrium).
    pub state: RunState,
    /// The tensile result, if the scene has a tensile phase.
    pub tensile: Option<TensileResult>,
    /// Steps run by this call.
    pub steps: u64,
}

/// A scene's simulation with its run state.
pub struct Experiment<'a> {
    scene: &'a Scene,
    sim: Box<dyn Protocol>,
    state: RunState,
    tensile: Option<TensileResult>,
}

impl std::fmt::Debug for Experiment<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Experiment")
            .field("scene", &self.scene.path)
            .field("step", &self.sim.step())
            .field("state", &self.state)
            .finish()
    }
}

fn engine<'s>(context: &str, sim: &'s dyn Protocol) -> impl FnOnce(EngineError) -> RunError + 's {
    let context = context.to_string();
    move |source| RunError::Engine {
        context,
        step: sim.step(),
        source,
    }
}

impl<'a> Experiment<'a> {
    /// Builds the scene's simulation (`threads` overrides the scene's) at its start.
    pub fn new(scene: &'a Scene, threads: Option<usize>) -> Result<Self, RunError> {
        Ok(Experiment {
            scene,
            sim: scene.build_protocol(threads)?,
            state: RunState::default(),
            tensile: None,
        })
    }

    /// Builds the scene's simulation and restores `checkpoint` (written by a run of the same
    /// scene): the engine's state and, where present, the runner's section. A checkpoint
    /// without that section (a plain scene's) resumes a scene without phases.
    pub fn resume(scene: &'a Scene, threads: Option<usize>, checkpoint: &str) -> Result<Self, RunError> {
        let mut x = Experiment::new(scene, threads)?;
        let (engine_text, state) = match checkpoint.find(&format!("\n{PHASES_HEADER}\n")) {
            Some(k) => {
                let toml_text = &checkpoint[k + PHASES_HEADER.len() + 2..];
                let state: RunState =
                    toml::from_str(toml_text).map_err(|e| RunError::Checkpoint(e.message().to_string()))?;
                (&checkpoint[..k + 1], state)
            }
            None if scene.phases.is_empty() => (checkpoint, RunState::default()),
            None => {
                return Err(RunError::Checkpoint(
                    "no phase section: it was written by a scene without [[phase]] tables".into(),
                ))
            }
        };
        if state.phase > scene.phases.len() {
            return Err(RunError::Checkpoint(format!(
                "phase {} recorded, the scene has {}",
                state.phase + 1,
                scene.phases.len()
            )));
        }
        // The layers first: making a particle kinematic resets its velocity, which the
        // engine's checkpoint then restores.
        if let Some(l) = &state.layers {
            x.sim
                .reapply_layers(l)
                .map_err(|e| RunError::Checkpoint(e.to_string()))?;
        }
        x.sim
            .restore(engine_text)
            .map_err(|e| RunError::Checkpoint(e.to_string()))?;
        if let (Some(l), Some(p)) = (&state.layers, &state.pull) {
            x.sim.set_layers_moving(l, p.pull.velocity);
        }
        x.state = state;
        Ok(x)
    }

    /// The simulation.
    pub fn sim(&self) -> &dyn Protocol {
        self.sim.as_ref()
    }

    /// The run state.
    pub fn state(&self) -> &RunState {
        &self.state
    }

    /// The checkpoint text of the current step: the engine's, then the runner's section.
    pub fn checkpoint_text(&self) -> Result<String, RunError> {
        let mut text = self.sim.checkpoint();
        text.push_str(PHASES_HEADER);
        text.push('\n');
        let state = toml::to_string(&self.state).map_err(|e| RunError::Checkpoint(e.to_string()))?;
        text.push_str(&state);
        Ok(text)
    }

    fn checkpoint(&self, observer: &mut dyn Observer) -> Result<(), RunError> {
        let text = self.checkpoint_text()?;
        observer
            .checkpoint(&text, &self.state)
            .map_err(RunError::Observer)
    }

    fn series(&mut self, observer: &mut dyn Observer, phase: &str) -> Result<(), RunError> {
        observer
            .series(self.sim.as_dynamics(), phase)
            .map_err(RunError::Observer)?;
        self.state.series_rows += 1;
        Ok(())
    }

    fn stop(&self, observer: &mut dyn Observer, kind: &'static str) -> Result<(), RunError> {
        if !observer.stop_requested() {
            return Ok(());
        }
        self.checkpoint(observer)?;
        Err(RunError::Stopped {
            step: self.sim.step(),
            phase: self.state.phase + 1,
            kind,
        })
    }

    /// Runs the rest of the scene: its phases in order from the one in progress, or its
    /// plain steps.
    pub fn run(&mut self, observer: &mut dyn Observer) -> Result<RunOutcome, RunError> {
        let first = self.sim.step();
        let fresh = self.state == RunState::default() && first == 0;
        if fresh {
            self.series(observer, self.scene.phases.first().map_or("run", Phase::kind))?;
        }
        if self.scene.phases.is_empty() {
            // A plain scene runs to its absolute step count (a restart may extend it).
            self.run_steps(self.scene.steps, self.scene.csv_every, "run", observer)?;
        }
        let count = self.scene.phases.len();
        while self.state.phase < count {
            let k = self.state.phase;
            let phase = &self.scene.phases[k];
            observer.phase_start(k, count, phase);
            let t = Instant::now();
            self.run_phase(k, observer)?;
            if !matches!(phase, Phase::Run { .. }) {
                // A run phase has written its last row already.
                self.series(observer, phase.kind())?;
            }
            observer.phase_end(k, phase, t.elapsed().as_secs_f64());
            self.state.phase += 1;
            if self.scene.checkpoint_every > 0 && self.state.phase < count {
                self.checkpoint(observer)?;
            }
        }
        Ok(RunOutcome {
            steps: self.sim.step() - first,
            state: self.state.clone(),
            tensile: self.tensile.clone(),
        })
    }

    fn run_phase(&mut self, k: usize, observer: &mut dyn Observer) -> Result<(), RunError> {
        match &self.scene.phases[k] {
            Phase::DistributeLiquid { source, cutoff_ratio } => {
                self.distribute(source, *cutoff_ratio, observer)
            }
            Phase::Equilibrate {
                options,
                require_converged,
            } => self.equilibrate(k, options, *require_converged, observer),
            Phase::FixLayers {
                layer_thickness_radii,
            } => {
                let t = layer_thickness_radii * self.sim.mean_radius();
                let layers = self
                    .sim
                    .fix_layers(t)
                    .map_err(engine("fix_layers", self.sim.as_ref()))?;
                observer.report(&format!(
                    "  layers: {} particles held at the bottom, {} at the top",
                    layers.bottom_count, layers.top_count
                ));
                self.state.layers = Some(layers);
                Ok(())
            }
            Phase::Tensile {
                layer_thickness_radii,
                failure_fraction,
                options,
            } => self.tensile(*layer_thickness_radii, *failure_fraction, options, observer),
            Phase::Run { steps, csv_every } => {
                let target = *self.state.run_target.get_or_insert(self.sim.step() + steps);
                self.run_steps(target, *csv_every, "run", observer)?;
                self.state.run_target = None;
                Ok(())
            }
        }
    }

    fn distribute(
        &mut self,
        source: &LiquidSource,
        cutoff_ratio: f64,
        observer: &mut dyn Observer,
    ) -> Result<(), RunError> {
        let report = match source {
            LiquidSource::Saturation(nu) => self
                .sim
                .distribute_saturation(*nu, cutoff_ratio)
                .map_err(engine("distribute_liquid", self.sim.as_ref()))?,
            LiquidSource::Humidity { humidity, liquid } => {
                let h = self
                    .sim
                    .distribute_humidity(*humidity, liquid, cutoff_ratio)
                    .map_err(engine("distribute_liquid", self.sim.as_ref()))?;
                observer.report(&format!(
                    "  Kelvin suction {:.4e} Pa (Kelvin radius {:.3e} m): {} of {} pairs within the cut-off hold a \
                     bridge; saturation {:.4e}",
                    h.suction, h.kelvin_radius, h.liquid.bridges, h.pairs_within_cutoff, h.liquid.saturation
                ));
                self.state.humidity = Some(h);
                h.liquid
            }
        };
        observer.report(&format!(
            "  {} bridges, {:.4e} m^3 each on average ({:.4e} m^3 of liquid, pore volume {:.4e} m^3); {} ruptured \
             at once (gap beyond the law's rupture gap)",
            report.bridges, report.volume_per_bridge, report.liquid, report.pore_volume, report.ruptured_at_once
        ));
        self.state.liquid = Some(report);
        Ok(())
    }

    fn equilibrate(
        &mut self,
        k: usize,
        options: &caking_engine::protocol::EquilibrateOptions,
        require_converged: bool,
        observer: &mut dyn Observer,
    ) -> Result<(), RunError> {
        let mut rest = match self.state.rest.take() {
            Some(r) => r,
            None => self.sim.rest_start(options),
        };
        let eq = loop {
            let (s, end) = self
                .sim
                .rest_sample(&mut rest, options)
                .map_err(engine("equilibrate", self.sim.as_ref()))?;
            let status = if s.threshold > 0.0 {
                format!("KE {:.2e} of the threshold", s.kinetic_energy / s.threshold)
            } else {
                String::new()
            };
            observer.progress((s.time / options.max_time).min(1.0), &status);
            if let Some(e) = end {
                break e;
            }
            self.state.rest = Some(rest);
            self.checkpoint_due(observer, options.check_every)?;
            self.stop(observer, "equilibrate")?;
            self.state.rest = None;
        };
        let line = format!(
            "  equilibrium {}: KE {:.3e} J (threshold {:.3e} J) after {:.3e} s, {} steps; {} bridges, mean force \
             {:.4e} N",
            if eq.converged { "reached" } else { "NOT reached" },
            eq.kinetic_energy,
            eq.threshold,
            eq.time,
            eq.steps,
            eq.bridges,
            eq.mean_bridge_force
        );
        self.state.equilibrium = Some(eq);
        if !eq.converged && require_converged {
            return Err(RunError::NotConverged {
                phase: k + 1,
                max_time: options.max_time,
                report: line.trim().to_string(),
            });
        }
        if !eq.converged {
            observer.warning(&format!(
                "phase {} (equilibrate): time limit reached before rest",
                k + 1
            ));
        }
        observer.report(&line);
        Ok(())
    }

    /// Hands a checkpoint to the observer when the last `chunk` steps crossed a multiple of
    /// `[output] checkpoint_every`.
    fn checkpoint_due(&self, observer: &mut dyn Observer, chunk: u64) -> Result<(), RunError> {
        let every = self.scene.checkpoint_every;
        let step = self.sim.step();
        if every > 0 && step / every > step.saturating_sub(chunk) / every {
            self.checkpoint(observer)?;
        }
        Ok(())
    }

    fn tensile(
        &mut self,
        thickness: Option<f64>,
        failure_fraction: f64,
        options: &caking_engine::protocol::TensileOptions,
        observer: &mut dyn Observer,
    ) -> Result<(), RunError> {
        let t = Instant::now();
        let mut st = match self.state.pull.take() {
            Some(p) => p,
            None => {
                let layers = match (self.state.layers.clone(), thickness) {
                    (Some(l), _) => l,
                    (None, Some(t)) => {
                        let l = self
                            .sim
                            .fix_layers(t * self.sim.mean_radius())
                            .map_err(engine("tensile", self.sim.as_ref()))?;
                        self.state.layers = Some(l.clone());
                        l
                    }
                    (None, None) => {
                        return Err(RunError::Checkpoint(
                            "tensile: no layers (the scene checks this)".into(),
                        ))
                    }
                };
                observer.report(&format!(
                    "  layers: {} particles fixed at the bottom, {} pulled at the top",
                    layers.bottom_count, layers.top_count
                ));
                observer
                    .snapshot(Snapshot::Start, self.sim.as_dynamics())
                    .map_err(RunError::Observer)?;
                let pull = self
                    .sim
                    .pull_start(&layers, options)
                    .map_err(engine("tensile", self.sim.as_ref()))?;
                observer.tensile_sample(pull.last());
                observer
                    .snapshot(Snapshot::Peak, self.sim.as_dynamics())
                    .map_err(RunError::Observer)?;
                PullState { pull, failure: None }
            }
        };
        let layers = self.state.layers.clone().expect("the pull has layers");
        let total = options.max_displacement_ratio;
        loop {
            let done = self
                .sim
                .pull_sample(&mut st.pull, &layers, options)
                .map_err(engine("tensile", self.sim.as_ref()))?;
            let s = *st.pull.last();
            observer.tensile_sample(&s);
            let index = st.pull.samples.len() - 1;
            if st.pull.peak == index {
                st.failure = None;
                observer
                    .snapshot(Snapshot::Peak, self.sim.as_dynamics())
                    .map_err(RunError::Observer)?;
            } else if st.failure.is_none()
                && st.pull.strength > 0.0
                && s.cross_section < failure_fraction * st.pull.strength
            {
                st.failure = Some(index);
                observer
                    .snapshot(Snapshot::Failure, self.sim.as_dynamics())
                    .map_err(RunError::Observer)?;
            }
            observer.progress(
                (s.displacement_ratio / total).min(1.0),
                &format!(
                    "{:.2} kPa at {:.3} R",
                    s.cross_section / 1e3,
                    s.displacement_ratio
                ),
            );
            if done {
                break;
            }
            self.state.pull = Some(st);
            self.checkpoint_due(observer, options.sample_every)?;
            self.stop(observer, "tensile")?;
            st = self.state.pull.take().expect("just set");
        }
        self.state.tensile_seconds += t.elapsed().as_secs_f64();
        self.finish_tensile(st, failure_fraction, options, observer)
    }

    fn finish_tensile(
        &mut self,
        st: PullState,
        failure_fraction: f64,
        options: &caking_engine::protocol::TensileOptions,
        observer: &mut dyn Observer,
    ) -> Result<(), RunError> {
        match st.failure {
            Some(k) => observer.report(&format!(
                "  failure (stress below {failure_fraction} of the peak) at {:.4} R: failure.vtu",
                st.pull.samples[k].displacement_ratio
            )),
            None => observer.report(&format!(
                "  no failure (stress below {failure_fraction} of the peak) within {} R: end.vtu is the last state",
                options.max_displacement_ratio
            )),
        }
        observer
            .snapshot(Snapshot::End, self.sim.as_dynamics())
            .map_err(RunError::Observer)?;
        let curve = self.sim.pull_curve(&st.pull);
        let first = &curve.samples[0];
        let last = &curve.samples[curve.samples.len() - 1];
        let pk = curve.peak_sample();
        let summary = TensileSummary {
            strength_pa: curve.strength,
            peak_displacement_ratio: pk.displacement_ratio,
            coordination_at_peak: pk.coordination,
            mean_bridge_force_at_peak_n: pk.mean_bridge_force,
            bridges_at_peak: pk.bridges,
            start_stress_pa: first.cross_section,
            end_stress_pa: last.cross_section,
            end_displacement_ratio: last.displacement_ratio,
            failure_fraction,
            failure_displacement_ratio: st.failure.map(|k| curve.samples[k].displacement_ratio),
            velocity_m_per_s: curve.velocity,
            area_m2: curve.area,
            mean_radius_m: curve.radius,
            particles: self.sim.particles().len(),
            steps: curve.steps,
            wall_time_s: self.state.tensile_seconds,
        };
        observer.report(&format!(
            "  strength {:.4e} Pa at {:.4} R; k = {:.3}, mean bridge force {:.4e} N; {} steps",
            curve.strength, pk.displacement_ratio, pk.coordination, pk.mean_bridge_force, curve.steps
        ));
        let result = TensileResult {
            curve,
            summary,
            failure: st.failure,
        };
        observer.tensile(&result).map_err(RunError::Observer)?;
        self.tensile = Some(result);
        Ok(())
    }

    /// Plain steps up to the absolute step `target`, with series rows every `csv_every`
    /// steps and at the end, snapshots and checkpoints at their cadence (absolute step
    /// numbers).
    // `u64::is_multiple_of` needs Rust 1.87; the workspace's rust-version is 1.85.
    #[allow(clippy::manual_is_multiple_of)]
    fn run_steps(
        &mut self,
        target: u64,
        csv_every: u64,
        kind: &'static str,
        observer: &mut dyn Observer,
    ) -> Result<(), RunError> {
        let (vtk, ckpt) = (self.scene.vtk_every, self.scene.checkpoint_every);
        let start = self.sim.step();
        if vtk > 0 && start % vtk == 0 && start < target {
            observer
                .snapshot(Snapshot::Step(start), self.sim.as_dynamics())
                .map_err(RunError::Observer)?;
        }
        let mut done = start;
        while done < target {
            let mut next = (done / csv_every + 1) * csv_every;
            for every in [vtk, ckpt] {
                if every > 0 {
                    next = next.min((done / every + 1) * every);
                }
            }
            let n = next.min(target) - done;
            self.sim.run(n).map_err(engine(kind, self.sim.as_ref()))?;
            done += n;
            observer.progress(
                (done - start) as f64 / (target - start) as f64,
                &format!("step {done} of {target}"),
            );
            if done % csv_every == 0 || done == target {
                self.series(observer, kind)?;
            }
            if vtk > 0 && done % vtk == 0 {
                observer
                    .snapshot(Snapshot::Step(done), self.sim.as_dynamics())
                    .map_err(RunError::Observer)?;
            }
            if ckpt > 0 && done % ckpt == 0 {
                self.checkpoint(observer)?;
            }
            if done < target {
                self.stop(observer, kind)?;
            }
        }
        Ok(())
    }
}
