//! [`Dynamics`]: an object-safe view of any [`Simulation`], for callers (the scene crate,
//! the CLI) that choose the stage types at run time. One virtual call per step or per
//! query; the pair loops inside stay monomorphic.

use crate::capillary::{Bridge, BridgeEval, Wetting};
use crate::checkpoint::HistoryIo;
use crate::contact::ContactLaw;
use crate::error::EngineError;
use crate::observe::Observables;
use crate::particles::Particles;
use crate::sim::{Simulation, TimeStepCheck, Wall};
use crate::vec3::Vec3;
use crate::vtk::VtkSnapshot;

/// What a caller can do with a simulation whose types it does not know.
pub trait Dynamics: Send {
    /// Advances `n` steps.
    fn run(&mut self, n: u64) -> Result<(), EngineError>;
    /// The stage schedule.
    fn schedule(&self) -> Vec<String>;
    /// The time-step check.
    fn time_step_check(&self) -> TimeStepCheck;
    /// Measurements of the current state.
    fn observe(&self) -> Observables;
    /// The binary VTK snapshot of the current state ([`crate::vtk`]).
    fn vtk(&self) -> VtkSnapshot;
    /// Simulated time [s].
    fn time(&self) -> f64;
    /// Particle state.
    fn particles(&self) -> &Particles;
    /// Live bridges.
    fn bridges(&self) -> &[Bridge];
    /// What the capillary stage computed for each live bridge at the last step (force,
    /// gap), in the order of [`Dynamics::bridges`].
    fn bridge_evaluations(&self) -> &[BridgeEval];
    /// Capillary force on each particle [N] ([`Simulation::capillary_forces`]; zero without
    /// a capillary stage).
    fn capillary_forces(&self) -> Vec<Vec3>;
    /// Walls.
    fn walls(&self) -> &[Wall];
    /// Steps done.
    fn step(&self) -> u64;
    /// Time step [s].
    fn dt(&self) -> f64;
    /// Neighbour range and skin [m].
    fn neighbour_range(&self) -> (f64, f64);
    /// Number of candidate pairs in the Verlet list.
    fn candidate_pairs(&self) -> usize;
    /// Number of neighbour-list builds so far (the first included).
    fn neighbour_builds(&self) -> u64;
    /// Checkpoint text of the current state ([`crate::checkpoint`]).
    fn checkpoint(&self) -> String;
    /// Restores a checkpoint written by the same scene.
    fn restore(&mut self, text: &str) -> Result<(), EngineError>;
}

impl<C: ContactLaw + 'static, W: Wetting + 'static> Dynamics for Simulation<C, W>
where
    C::History: HistoryIo,
{
    fn run(&mut self, n: u64) -> Result<(), EngineError> {
        Simulation::run(self, n)
    }
    fn schedule(&self) -> Vec<String> {
        Simulation::schedule(self)
    }
    fn time_step_check(&self) -> TimeStepCheck {
        Simulation::time_step_check(self)
    }
    fn observe(&self) -> Observables {
        Simulation::observe(self)
    }
    fn vtk(&self) -> VtkSnapshot {
        Simulation::vtk(self)
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn particles(&self) -> &Particles {
        &self.particles
    }
    fn bridges(&self) -> &[Bridge] {
        self.wetting.bridges()
    }
    fn bridge_evaluations(&self) -> &[BridgeEval] {
        self.wetting.evaluations()
    }
    fn capillary_forces(&self) -> Vec<Vec3> {
        Simulation::capillary_forces(self)
    }
    fn walls(&self) -> &[Wall] {
        &self.walls
    }
    fn step(&self) -> u64 {
        self.step
    }
    fn dt(&self) -> f64 {
        self.dt
    }
    fn neighbour_range(&self) -> (f64, f64) {
        (self.neighbours.range, self.neighbours.skin)
    }
    fn candidate_pairs(&self) -> usize {
        self.neighbours.pairs.len()
    }
    fn neighbour_builds(&self) -> u64 {
        self.neighbours.builds
    }
    fn checkpoint(&self) -> String {
        Simulation::checkpoint(self)
    }
    fn restore(&mut self, text: &str) -> Result<(), EngineError> {
        Simulation::restore(self, text)
    }
}
