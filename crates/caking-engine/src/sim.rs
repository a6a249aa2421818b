//! The simulation: particles, boundaries and the stages of one step, in the engine's order.
//!
//! One step of velocity Verlet (Allen & Tildesley 1987, section 3.2.1):
//! 1. half kick v += F/m dt/2 (free particles; kinematic ones take their group's velocity);
//! 2. drift x += v dt (wrapped into periodic axes); walls move;
//! 3. neighbours: rebuild the Verlet list when some particle moved more than skin/2;
//! 4. forces: gravity, contact and capillary (one pass over the candidate pairs, each
//!    pair's separation computed once: [`crate::pair_pass`]), walls, summed per
//!    particle in a fixed order (over its candidate pairs, each pair's contact force then
//!    its bridge's); numerical damping if enabled;
//! 5. half kick v += F/m dt/2.
//!
//! Within a run, step 5 is folded into the next step's step 1 and step 2 (one pass over the
//! particles: two half kicks with the same force, then the drift), and the last one is
//! applied when the run ends; observers and callers only see the state after step 5.
//!
//! The dashpots see the half-step velocity v(t + dt/2), as in LIGGGHTS and YADE. This lags
//! the damping by dt/2, an O(dt) error in the restitution (about 5 % at 32 steps per
//! contact for a damping ratio 0.3), but keeps explicit damping stable up to C dt / m* < 2;
//! a first-order predictor v(t + dt/2) + F(t) dt / 2m makes the restitution O(dt^2) but
//! halves that bound, and made the wet REV with friction (6 contacts per particle,
//! tangential damping on the rotational effective mass) blow up: it was tried and removed.
//!
//! The simulation is generic over the contact law `C` and the capillary stage `W`
//! ([`NoCapillary`] for a dry scene), so each stage is chosen once, not per pair.

use crate::capillary::{NoCapillary, Wetting};
use crate::contact::{ContactLaw, ContactMode, TorqueArm};
use crate::domain::Domain;
use crate::error::{require_non_negative, require_positive, EngineError};
use crate::exec::Exec;
use crate::neighbours::{carry_over_into, NeighbourList};
use crate::pair_pass::ContactPass;
use crate::particles::{Kick, Motion, Particles};
use crate::vec3::Vec3;
pub use crate::walls::{Servo, Wall};

/// Numerical (non-physical) damping for relaxation: Cundall's local damping
/// F_i -= alpha |F_i| sgn(v_i), per component (Cundall & Strack 1979; YADE's
/// `NewtonIntegrator.damping`). It breaks force balance: use it only to relax a state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NumericalDamping {
    /// alpha in [0, 1).
    pub coefficient: f64,
}

/// How the time step compares with the critical one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepCheck {
    /// Scene time step [s].
    pub dt: f64,
    /// Critical time step pi sqrt(m*/K) for the lightest pair [s].
    pub critical: f64,
    /// Whether dt exceeds the warning fraction.
    pub warning: bool,
    /// The stability limit of the integrator for a particle in the packing
    /// ([`stable_time_step`]: damping, sliding mode and coordination included) [s].
    pub stable: f64,
    /// Coordination z used for [`TimeStepCheck::stable`]: candidate pairs per particle at
    /// the start, 2 N_pairs / N, at least 1 [-].
    pub coordination: f64,
    /// Whether dt exceeds [`TimeStepCheck::stable`] (a warning: the estimate is an upper
    /// bound on the stiffest mode, so a run past it may still be stable, but its damped
    /// modes are not resolved and it may fail to come to rest).
    pub beyond_stable: bool,
}

/// Stability limit of the engine's velocity Verlet for one damped mode of angular
/// frequency `omega` [rad/s] and damping ratio `zeta` [-]:
/// dt_c = (2 / omega) (sqrt(1 + zeta^2) - zeta) [s].
///
/// Derivation: with the dashpot seeing the half-step velocity u = v(t + dt/2), one step of
/// m x'' = -k x - c v is x' = x + dt u, u' = u - dt (omega^2 x' + 2 zeta omega u), whose
/// amplification matrix has trace 2 - 2 zeta a - a^2 and determinant 1 - 2 zeta a
/// (a = omega dt). Both eigenvalues lie in the unit disc iff 2 zeta a <= 2 and
/// a^2 + 4 zeta a - 4 <= 0, i.e. a <= 2 (sqrt(1 + zeta^2) - zeta) (the second bound is the
/// tighter); zeta = 0 gives the undamped omega dt <= 2. This is the central-difference
/// limit of Belytschko, Liu & Moran, Nonlinear Finite Elements (2000), eq. 6.3.17. Written
/// as 2 / (omega (sqrt(1 + zeta^2) + zeta)) to avoid cancellation at large zeta.
pub fn damped_critical_step(omega: f64, zeta: f64) -> f64 {
    2.0 / (omega * ((1.0 + zeta * zeta).sqrt() + zeta))
}

/// The time-step estimate for a particle held by `coordination` z contacts, each with the
/// modes `modes`: the smallest [`damped_critical_step`] over the modes with
/// omega_eff = sqrt(z) omega and zeta_eff = sqrt(z) zeta [s].
///
/// Derivation: for springs k_c between particles, the largest eigenvalue of M^-1 K is at
/// most max_i sum_c k_c (1/m_i + 1/m_j) (Gershgorin's theorem on the rows of M^-1 K), which
/// is z omega^2 for z equal contacts of omega^2 = k / m* (a 1-D chain, z = 2, reaches it:
/// its highest mode is 4 k/m = 2 omega^2). Dashpots proportional to the springs
/// (c = 2 zeta sqrt(k m*) = (2 zeta / omega) k) are damped in that mode with the ratio
/// (c/k) omega_eff / 2 = zeta sqrt(z). The same bound is taken for the sliding mode (its
/// springs couple translations and spins the same way). For the seed's REV (zeta_n = 1,
/// K_t / K_n = 2/7, zeta_t = 1, z ~ 7) the sliding mode binds: about 0.08 / omega_n.
pub fn stable_time_step(modes: &[ContactMode], coordination: f64) -> f64 {
    let s = coordination.max(1.0).sqrt();
    modes
        .iter()
        .map(|m| damped_critical_step(s * m.omega, s * m.damping_ratio))
        .fold(f64::INFINITY, f64::min)
}

/// Above this fraction of the critical step (fewer than ~15 steps per contact) a warning is
/// given.
pub const DT_WARNING_FRACTION: f64 = 0.2;
/// Velocity Verlet of an undamped spring is unstable for omega dt > 2, i.e.
/// dt > (2/pi) pi sqrt(m/K): an error.
pub const DT_HARD_FRACTION: f64 = 2.0 / std::f64::consts::PI;

/// Settings of a simulation other than particles and stages.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Time step [s].
    pub dt: f64,
    /// Verlet skin [m]; `None`: 0.1 R_max.
    pub skin: Option<f64>,
    /// Gravity [m/s^2], if any.
    pub gravity: Option<Vec3>,
    /// Numerical damping, if any.
    pub damping: Option<NumericalDamping>,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Worker threads.
    pub threads: usize,
    /// Track the work of the capillary forces and of gravity (an energy balance; costs
    /// two O(N) passes per step).
    pub energy: bool,
}

impl Settings {
    /// Time step `dt` [s] and nothing else: the default skin (0.1 R_max), no gravity, no
    /// numerical damping, no walls, one thread, no energy account.
    pub fn new(dt: f64) -> Self {
        Settings {
            dt,
            skin: None,
            gravity: None,
            damping: None,
            walls: vec![],
            threads: 1,
            energy: false,
        }
    }
}

/// Per-pair output of the contact stage for one step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairForce<A> {
    /// Force on i [N] (j gets the opposite); exactly zero when the pair does not touch.
    pub force: Vec3,
    /// n x F_t [N] for the torques (`()` without tangential force).
    pub arm: A,
}

impl<A> PairForce<A> {
    /// Whether the pair touched (non-zero force; a touching pair at exactly zero overlap
    /// and zero approach speed counts as not touching).
    #[inline]
    pub fn touching(&self) -> bool {
        self.force != Vec3::ZERO
    }
}

/// A running simulation.
///
/// A caller may write the particle state (`particles`: positions, velocities, kinematic
/// groups), the walls and the gravity and damping settings between steps; the engine's own
/// state (box, laws, bridge store, pair search, contact histories and forces, step count and
/// clock) is `pub(crate)`, read through accessors where callers need it, and changed only
/// by the engine's methods, so that the invariants between them (every live bridge is a
/// candidate pair, histories parallel to the pairs, the clock equal to the steps times dt)
/// hold. Writing them outside the engine does not compile:
///
/// ```compile_fail,E0616
/// fn rewind<C: caking_engine::ContactLaw>(sim: &mut caking_engine::Simulation<C>) {
///     sim.step = 0;
/// }
/// ```
///
/// ```compile_fail,E0616
/// fn forget_pairs<C: caking_engine::ContactLaw>(sim: &mut caking_engine::Simulation<C>) {
///     sim.neighbours.pairs.clear();
/// }
/// ```
#[derive(Debug)]
pub struct Simulation<C: ContactLaw, W: Wetting = NoCapillary> {
    /// Particle state.
    pub particles: Particles,
    /// Box.
    pub(crate) domain: Domain,
    /// Contact law.
    pub(crate) contact: C,
    /// Capillary stage.
    pub(crate) wetting: W,
    /// Walls.
    pub walls: Vec<Wall>,
    /// Force of the particles on each wall, last step [N].
    pub(crate) wall_force: Vec<Vec3>,
    /// Gravity [m/s^2].
    pub gravity: Option<Vec3>,
    /// Numerical damping.
    pub damping: Option<NumericalDamping>,
    /// Time step [s].
    pub(crate) dt: f64,
    /// Steps done.
    pub(crate) step: u64,
    /// Simulated time [s].
    pub(crate) time: f64,
    /// Pair search.
    pub(crate) neighbours: NeighbourList,
    /// Contact histories, parallel to `neighbours.pairs`.
    pub(crate) history: Vec<C::History>,
    /// Contact forces of the last step, parallel to `neighbours.pairs`.
    pub(crate) pair_force: Vec<PairForce<C::Arm>>,
    pub(crate) exec: Exec,
    history_scratch: Vec<C::History>,
    time_step: TimeStepCheck,
    energy: Option<EnergyAccount>,
    /// Whether the last step's closing half kick is still to be applied (it is folded into
    /// the next step's opening pass; [`Simulation::settle`] applies it at the end of a run).
    kick_pending: bool,
}

/// Work done on the particles since the start, for the energy balance
/// KE + E_elastic = E_0 + W_capillary + W_gravity - dissipated.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EnergyAccount {
    /// Kinetic + elastic energy at the start [J].
    pub initial: f64,
    /// Work of the capillary forces [J] (trapezoidal in time over each step's
    /// displacement: second order, like the integrator).
    pub work_capillary: f64,
    /// Work of gravity on the free particles [J].
    pub work_gravity: f64,
    capillary_force: Vec<Vec3>,
}

impl<C: ContactLaw, W: Wetting> Simulation<C, W> {
    /// The box.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The capillary stage (its bridges, their last evaluations, the liquid bookkeeping).
    pub fn wetting(&self) -> &W {
        &self.wetting
    }

    /// Force of the particles on each wall in the last step [N], parallel to `walls`.
    pub fn wall_force(&self) -> &[Vec3] {
        &self.wall_force
    }

    /// Time step [s].
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Steps done.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// Simulated time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The pair search: the candidate pairs of this step.
    pub fn neighbours(&self) -> &NeighbourList {
        &self.neighbours
    }

    /// Contact forces of the last step, parallel to `neighbours().pairs`.
    pub fn pair_force(&self) -> &[PairForce<C::Arm>] {
        &self.pair_force
    }

    /// Builds and initialises a simulation: checks dt, builds the neighbour list with the
    /// range the stages report, forms the initial bridges and computes the first forces.
    pub fn new(
        mut particles: Particles,
        domain: Domain,
        contact: C,
        wetting: W,
        settings: Settings,
    ) -> Result<Self, EngineError> {
        let dt = require_positive("simulation.dt", settings.dt)?;
        // Positions outside a periodic box (a packing shifted by a period) are wrapped before
        // the first neighbour search: minimum image assumes positions within the box.
        for x in particles.position.iter_mut() {
            *x = domain.wrap(*x);
        }
        if let Some(d) = settings.damping {
            if !(0.0..1.0).contains(&d.coefficient) {
                return Err(EngineError::InvalidParameter {
                    name: "numerical_damping.coefficient".into(),
                    value: d.coefficient,
                    requirement: "in [0, 1)",
                });
            }
        }
        if let Some(g) = settings.gravity {
            if !g.is_finite() {
                return Err(EngineError::InvalidSetup(format!("gravity {g:?} must be finite")));
            }
        }
        let r_max = particles.max_radius();
        let skin = match settings.skin {
            Some(s) => require_non_negative("simulation.skin", s)?,
            None => 0.1 * r_max,
        };
        let range = wetting.range(r_max).max(contact.reach());
        let reach = 2.0 * r_max + range + skin;
        let len = domain.lengths();
        for a in 0..3 {
            if domain.boundary[a] == crate::domain::Boundary::Walled {
                return Err(EngineError::InvalidSetup(format!(
                    "domain axis {a} is walled: the engine's box has no walls of its own (make the axis \
                     open and add planar walls, `[[wall]]` in a scene, or layers of particles)"
                )));
            }
            if domain.boundary[a].is_periodic() && len[a] < 2.0 * reach {
                return Err(EngineError::InvalidParameter {
                    name: format!("domain length along axis {a}"),
                    value: len[a],
                    requirement: "at least twice the pair reach (2 R_max + range + skin) on a periodic axis",
                });
            }
        }
        let m_min = particles.min_mass();
        let r_min = particles.radius.iter().copied().fold(f64::INFINITY, f64::min);
        let critical = contact.contact_time(0.5 * m_min, 0.5 * r_min);
        if dt > DT_HARD_FRACTION * critical {
            return Err(EngineError::TimeStepTooLarge {
                dt,
                critical,
                limit: DT_HARD_FRACTION,
            });
        }
        let exec = Exec::new(settings.threads)?;
        let mut neighbours = NeighbourList::new(range, skin);
        // No bridges exist yet: the stage forms them from this list.
        neighbours.build(&exec, &domain, &particles.position, &particles.radius, &[]);
        let coordination = (2.0 * neighbours.pairs.len() as f64 / particles.len().max(1) as f64).max(1.0);
        let stable = stable_time_step(&contact.modes(0.5 * m_min, 0.5 * r_min), coordination);
        let time_step = TimeStepCheck {
            dt,
            critical,
            warning: dt > DT_WARNING_FRACTION * critical,
            stable,
            coordination,
            beyond_stable: dt > stable,
        };
        let n_walls = settings.walls.len();
        let mut sim = Simulation {
            history: vec![C::History::default(); neighbours.pairs.len()],
            pair_force: vec![PairForce::<C::Arm>::default(); neighbours.pairs.len()],
            particles,
            domain,
            contact,
            wetting,
            walls: settings.walls,
            wall_force: vec![Vec3::ZERO; n_walls],
            gravity: settings.gravity,
            damping: settings.damping,
            dt,
            step: 0,
            time: 0.0,
            neighbours,
            exec,
            history_scratch: Vec::new(),
            time_step,
            energy: None,
            kick_pending: false,
        };
        sim.wetting
            .initialise(&sim.domain, &sim.particles, &sim.neighbours)?;
        sim.narrow_neighbours();
        sim.compute_forces()?;
        if settings.energy {
            // The balance starts from the state just built: its kinetic and elastic energy,
            // and the capillary forces the first step's trapezoid needs.
            let start = sim.observe();
            sim.energy = Some(EnergyAccount {
                initial: start.kinetic_energy + start.elastic_energy,
                work_capillary: 0.0,
                work_gravity: 0.0,
                capillary_force: sim.capillary_forces(),
            });
        }
        Ok(sim)
    }

    /// The time-step check made at construction.
    pub fn time_step_check(&self) -> TimeStepCheck {
        self.time_step
    }

    /// Number of worker threads.
    pub fn threads(&self) -> usize {
        self.exec.threads()
    }

    /// The resolved stage schedule, in execution order.
    pub fn schedule(&self) -> Vec<String> {
        let mut s = vec![format!(
            "neighbours(cell, range {:.3e} m + skin {:.3e} m)",
            self.neighbours.range, self.neighbours.skin
        )];
        if self.gravity.is_some() {
            s.push("gravity".into());
        }
        s.push(self.contact.describe());
        if let Some(w) = self.wetting.describe() {
            s.push(w);
        }
        if !self.walls.is_empty() {
            s.push(format!("walls({})", self.walls.len()));
        }
        if self.damping.is_some() {
            s.push("numerical-damping".into());
        }
        s.push("integrate(verlet)".into());
        s
    }

    /// Advances `n` steps; stops with [`EngineError::NonFinite`] if the state blows up
    /// (checked every step on the forces, which every non-finite state reaches).
    pub fn run(&mut self, n: u64) -> Result<(), EngineError> {
        let result = self.exec.handle().install(|| {
            (0..n).try_for_each(|s| {
                // The bridges' evaluations are read after the loop: its last step's.
                self.wetting.record_evaluations(s + 1 == n);
                self.advance_unsettled()
            })
        });
        self.settle();
        result
    }

    /// One velocity-Verlet step.
    pub fn advance(&mut self) -> Result<(), EngineError> {
        self.run(1)
    }

    /// Ends a loop of [`Simulation::advance_unsettled`]: applies the last step's closing
    /// half kick and removes the bridges that ruptured ([`Wetting::settle`]), so that
    /// velocities and bridges are those of the end of the step; the steps after write the
    /// bridges' evaluations again (a loop may have asked for them at its last step only,
    /// [`Wetting::record_evaluations`]).
    pub(crate) fn settle(&mut self) {
        self.finish_kick();
        self.wetting.settle();
        self.wetting.record_evaluations(true);
    }

    /// Applies the last step's closing half kick if it is pending.
    pub(crate) fn finish_kick(&mut self) {
        if std::mem::take(&mut self.kick_pending) {
            self.kick(0.5 * self.dt);
        }
    }

    /// One velocity-Verlet step that leaves the bridges it ruptured dead in the store and
    /// its closing half kick pending (the next step applies it in its opening pass, with the
    /// same force and the same two additions as two separate kicks): a loop of them ends
    /// with [`Simulation::settle`] before anything reads the velocities or the bridges. A
    /// loop of steps runs inside the pool (`self.exec.handle().install`), so that each of
    /// the step's parallel loops starts from a pool thread: started from outside, each
    /// loop cost a hand-over to the pool and back (2 threads: 12 % of the bench REV's step).
    pub(crate) fn advance_unsettled(&mut self) -> Result<(), EngineError> {
        let dt = self.dt;
        let pending = std::mem::take(&mut self.kick_pending);
        self.neighbours.clear_moved();
        let (kick, velocity, angular_velocity, position) = Kick::split(&mut self.particles);
        let (domain, neighbours) = (&self.domain, &self.neighbours);
        // One pass: the last step's closing half kick if pending, this step's opening one,
        // the drift, and which particles moved far enough for the list to check their pairs.
        self.exec.for_each_mut3(
            velocity,
            angular_velocity,
            position,
            #[inline(always)]
            |i, v, w, x| {
                // On copies, stored once: compiled as the pool's threads run it, the second
                // kick's wide load of what the first had just stored in narrower pieces
                // waited for the stores (a failed store-to-load forwarding, a third of
                // this pass's samples).
                let (mut vi, mut wi) = (*v, *w);
                if pending {
                    kick.apply(i, 0.5 * dt, &mut vi, &mut wi);
                }
                kick.apply(i, 0.5 * dt, &mut vi, &mut wi);
                (*v, *w) = (vi, wi);
                *x = domain.wrap(*x + vi * dt);
                if neighbours.moved_far(domain, i, *x) {
                    neighbours.note_moved(i);
                }
            },
        );
        for w in &mut self.walls {
            w.point += w.velocity * dt;
        }
        self.step += 1;
        self.time += dt;
        let moved_far = self.neighbours.moved_any();
        self.forces(Some(moved_far))?;
        if self.energy.is_some() {
            self.account_work();
        }
        for (w, wall) in self.walls.iter_mut().enumerate() {
            if let Some(servo) = wall.servo {
                let compression = -self.wall_force[w].dot(wall.normal);
                let v = (servo.gain * (servo.target_force - compression))
                    .clamp(-servo.max_speed, servo.max_speed);
                wall.velocity = wall.normal * v;
            }
        }
        self.kick_pending = true;
        Ok(())
    }

    /// The energy account, when the settings asked for one.
    pub fn energy_account(&self) -> Option<&EnergyAccount> {
        self.energy.as_ref()
    }

    /// Capillary force on each particle [N]: the sum over its bridges, in the order of its
    /// candidate pairs (the order the step adds them in).
    pub fn capillary_forces(&self) -> Vec<Vec3> {
        (0..self.particles.len())
            .map(|i| {
                let mut f = Vec3::ZERO;
                for &e in self.neighbours.adjacency.of(i) {
                    if let Some(b) = self.wetting.pair_force((e >> 1) as usize) {
                        if e & 1 == 0 {
                            f += b;
                        } else {
                            f -= b;
                        }
                    }
                }
                f
            })
            .collect()
    }

    /// Adds this step's work: the displacement of the step is v(t + dt/2) dt (the velocity
    /// is still the half-step one here).
    #[allow(clippy::needless_range_loop)]
    fn account_work(&mut self) {
        let new = self.capillary_forces();
        let p = &self.particles;
        let dt = self.dt;
        let Some(a) = self.energy.as_mut() else { return };
        let (mut w_cap, mut w_g) = (0.0, 0.0);
        for i in 0..p.len() {
            let dx = p.velocity[i] * dt;
            w_cap += 0.5 * (a.capillary_force[i] + new[i]).dot(dx);
            if let (Some(g), Motion::Free) = (self.gravity, p.motion[i]) {
                w_g += p.mass[i] * g.dot(dx);
            }
        }
        a.work_capillary += w_cap;
        a.work_gravity += w_g;
        a.capillary_force = new;
    }

    fn kick(&mut self, h: f64) {
        let (kick, velocity, angular_velocity, _) = Kick::split(&mut self.particles);
        self.exec.for_each_mut2(
            velocity,
            angular_velocity,
            #[inline(always)]
            |i, v, w| kick.apply(i, h, v, w),
        );
    }

    /// From the next neighbour build on, lists only the pairs the step's forces reach (the
    /// contact law's reach) and the bridges: both formation rules form bridges across gaps
    /// only when the stage is initialised (condensation; a protocol's distribution of
    /// liquid widens the list again first), later at contact alone.
    pub(crate) fn narrow_neighbours(&mut self) {
        self.neighbours.narrow(self.contact.reach());
    }

    /// Recomputes every force and torque of the current state.
    pub fn compute_forces(&mut self) -> Result<(), EngineError> {
        self.finish_kick();
        let result = self.forces(None);
        self.wetting.settle();
        result
    }

    /// [`Simulation::compute_forces`], where `moved_far` says whether the step's drift moved
    /// some particle more than half the skin (it noted them in the list, which then checks
    /// their pairs: [`NeighbourList::covers`]); `None`: not known, any such particle asks
    /// for a rebuild.
    fn forces(&mut self, moved_far: Option<bool>) -> Result<(), EngineError> {
        let rebuild = match moved_far {
            Some(moved) => {
                !self.neighbours.has_reference_for(self.particles.len())
                    || (moved
                        && !self.neighbours.covers(
                            &self.domain,
                            &self.particles.position,
                            &self.particles.radius,
                        ))
            }
            None => self
                .neighbours
                .needs_rebuild(&self.exec, &self.domain, &self.particles.position),
        };
        if rebuild {
            // The list keeps the live bridges' pairs: the dead ones go first.
            self.wetting.settle();
            self.neighbours.build(
                &self.exec,
                &self.domain,
                &self.particles.position,
                &self.particles.radius,
                self.wetting.last_pairs(),
            );
            std::mem::swap(&mut self.history, &mut self.history_scratch);
            carry_over_into(
                self.neighbours.previous_pairs(),
                &self.history_scratch,
                &self.neighbours.pairs,
                &mut self.history,
            );
            self.pair_force
                .resize(self.neighbours.pairs.len(), PairForce::<C::Arm>::default());
        }
        // One pass over the candidate pairs: contact forces, and the bridges' forces where the
        // capillary stage has them (it drives the pass, `pair_pass`).
        let pass = ContactPass {
            particles: &self.particles,
            law: &self.contact,
            dt: self.dt,
        };
        self.wetting.compute(
            &self.exec,
            &self.domain,
            &self.particles,
            &self.neighbours,
            &pass,
            &mut self.pair_force,
            &mut self.history,
        )?;
        let non_finite = self.gather();
        // Wall reactions: summed per wall in particle order (deterministic).
        for (w, wall) in self.walls.iter().enumerate() {
            let mut total = Vec3::ZERO;
            let p = &self.particles;
            for i in 0..p.len() {
                let overlap = p.radius[i] - (p.position[i] - wall.point).dot(wall.normal);
                if overlap > 0.0 {
                    let vn = -(p.velocity[i] - wall.velocity).dot(wall.normal);
                    total += wall.normal * self.contact.wall(overlap, vn, p.mass[i], p.radius[i]);
                }
            }
            self.wall_force[w] = -total;
        }
        if non_finite {
            let ids: Vec<usize> = (0..self.particles.len())
                .filter(|&i| !(self.particles.force[i].is_finite() && self.particles.position[i].is_finite()))
                .take(16)
                .collect();
            return Err(EngineError::NonFinite { step: self.step, ids });
        }
        Ok(())
    }

    /// Sums every particle's force and torque; returns whether some force or position is
    /// not finite (the step's blow-up check, in the same pass).
    fn gather(&mut self) -> bool {
        let pair_force = &self.pair_force;
        let adjacency = &self.neighbours.adjacency;
        let wetting = &self.wetting;
        let gravity = self.gravity;
        let damping = self.damping;
        let walls = &self.walls;
        let contact = &self.contact;
        let mut force = std::mem::take(&mut self.particles.force);
        let mut torque = std::mem::take(&mut self.particles.torque);
        let (mass, position, velocity, radius) = (
            &self.particles.mass,
            &self.particles.position,
            &self.particles.velocity,
            &self.particles.radius,
        );
        // One particle's total force and torque, in a fixed order (determinism).
        // (Only one of the two loops below is compiled per law, so it has one caller.)
        let total = |i: usize| -> (Vec3, Vec3) {
            let mut fi = Vec3::ZERO;
            let mut arms = Vec3::ZERO;
            for &e in adjacency.of(i) {
                let k = (e >> 1) as usize;
                let pf = &pair_force[k];
                // The pair's contact force, then its bridge's (every bridge is a candidate
                // pair; a dry scene has none and compiles this away).
                // On j the forces count negated: adding x (-1) subtracts x exactly, so a
                // multiply by the side's sign replaces a branch the sides would mispredict.
                let sign = if e & 1 == 0 { 1.0 } else { -1.0 };
                fi += pf.force * sign;
                if let Some(b) = wetting.pair_force(k) {
                    fi += b * sign;
                }
                if <C::Arm as TorqueArm>::ON {
                    arms += pf.arm.arm();
                }
            }
            // Torque on i: R_i n x F_t for every contact (the same arm for i and j).
            let ti = arms * radius[i];
            for wall in walls {
                let h = (position[i] - wall.point).dot(wall.normal);
                let overlap = radius[i] - h;
                if overlap > 0.0 {
                    let vn = -(velocity[i] - wall.velocity).dot(wall.normal);
                    fi += wall.normal * contact.wall(overlap, vn, mass[i], radius[i]);
                }
            }
            if let Some(g) = gravity {
                fi += g * mass[i];
            }
            if let Some(d) = damping {
                let v = velocity[i];
                fi.x -= d.coefficient * fi.x.abs() * v.x.signum();
                fi.y -= d.coefficient * fi.y.abs() * v.y.signum();
                fi.z -= d.coefficient * fi.z.abs() * v.z.signum();
            }
            (fi, ti)
        };
        let non_finite = std::sync::atomic::AtomicBool::new(false);
        let check = |i: usize, f: Vec3| {
            if !(f.is_finite() && position[i].is_finite()) {
                non_finite.store(true, std::sync::atomic::Ordering::Relaxed);
            }
        };
        if <C::Arm as TorqueArm>::ON {
            self.exec.for_each_mut2(
                &mut force,
                &mut torque,
                #[inline(always)]
                |i, f, t| {
                    (*f, *t) = total(i);
                    check(i, *f);
                },
            );
        } else {
            // No torques exist: the torque array stays zero and is not written.
            self.exec.for_each_mut(
                &mut force,
                #[inline(always)]
                |i, f| {
                    *f = total(i).0;
                    check(i, *f);
                },
            );
        }
        self.particles.force = force;
        self.particles.torque = torque;
        non_finite.into_inner()
    }
}
