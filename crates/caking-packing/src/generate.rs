//! Packing generation: random placement, stepwise growth, and overlap removal by FIRE.
//!
//! The algorithm is growth with collective rearrangement (Clarke & Wiley 1987; He, Ekere &
//! Cai 1999), with each rearrangement done as an energy minimisation (O'Hern et al. 2003)
//! by FIRE (Bitzek et al. 2006; the semi-implicit variant of Guénolé et al. 2020). See the
//! crate documentation for the references and the reasons for the choice.
//!
//! 1. The radii are drawn and the box side is fixed so that the target porosity holds
//!    exactly: `L^3 = sum(4/3 pi r^3) / (1 - porosity)`.
//! 2. Centres are placed uniformly at random (walls: the whole final sphere inside), and the
//!    spheres are renumbered in cell order for memory locality.
//! 3. The radii start scaled down to a solid fraction `phi_0` (`phi = 1 - porosity`) and
//!    grow in steps of at most `dphi`; after each step the overlaps are relaxed by minimising
//!    the harmonic overlap energy `E = 1/2 sum(delta^2)` (`delta = r_i + r_j - d_ij > 0`,
//!    walls likewise) with FIRE, until the largest overlap is below a tolerance. A step whose
//!    relaxation does not converge within its iteration cap is retried from the partly
//!    relaxed state at half the increment and twice the cap (an adaptive compression rate,
//!    slow only near jamming); a converged step lets the increment grow back. The final step
//!    at full size stops when the largest overlap is below [`RELAX_TOLERANCE`] of the smaller
//!    radius. An increment below `1e-4` or too many iterations in all is reported as
//!    [`PackingError::Jammed`].
//! 4. Periodic centres are wrapped into the box, walled centres are clamped inside by a
//!    relative `1e-12` margin, and the largest overlap is measured afresh with a cell list.

use std::time::Instant;

use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha20Rng;

use crate::cells::CellGrid;
use crate::packing::{check_range, AXES};
use crate::psd::unit;
use crate::{Boundary, Domain, Packing, PackingError, SizeDistribution, Vec3};

/// Smallest porosity `caking pack` accepts [-] (random close packing of equal spheres is
/// near 0.36).
pub const MIN_POROSITY: f64 = 0.36;
/// Largest porosity accepted [-].
pub const MAX_POROSITY: f64 = 0.70;
/// Guaranteed bound on the largest overlap, as a fraction of the smaller radius of a pair.
pub const MAX_OVERLAP: f64 = 1e-3;
/// Overlap (fraction of the smaller radius) at which the final relaxation stops.
pub const RELAX_TOLERANCE: f64 = 1e-5;
/// Smallest growth increment of the solid fraction before the request counts as jammed.
const MIN_GROWTH_STEP: f64 = 1e-4;
/// Largest number of spheres (indices are stored as `u32`).
pub const MAX_COUNT: usize = 50_000_000;

/// What to generate.
#[derive(Debug, Clone, PartialEq)]
pub struct PackRequest {
    /// Number of spheres (1 ..= [`MAX_COUNT`]).
    pub count: usize,
    /// Target porosity [-], in [`MIN_POROSITY`] ..= [`MAX_POROSITY`].
    pub porosity: f64,
    /// Radius distribution [m].
    pub sizes: SizeDistribution,
    /// Periodic axes (x, y, z); the other axes are bounded by walls.
    pub periodic: [bool; 3],
    /// Seed of the ChaCha20 random stream; the same seed gives the same packing, bit for bit.
    pub seed: u64,
}

/// Tuning of the growth schedule and the minimiser; the defaults suit the whole porosity range.
#[derive(Debug, Clone, PartialEq)]
pub struct PackOptions {
    /// Solid fraction at which the spheres are first placed and relaxed [-].
    pub initial_solid_fraction: f64,
    /// Solid-fraction increment per growth step [-].
    pub growth_step: f64,
    /// Overlap tolerance of the intermediate relaxations (fraction of the smaller radius).
    pub intermediate_tolerance: f64,
    /// Iteration cap of one growth step's relaxation; past it the step is halved and the cap
    /// doubled (up to eight times this value).
    pub step_iterations: usize,
    /// Overlap (fraction of the smaller radius) at which the final relaxation stops; at most
    /// a tenth of [`MAX_OVERLAP`].
    pub final_tolerance: f64,
    /// Cap on all minimiser iterations; past it the request counts as jammed.
    pub max_iterations: usize,
}

impl Default for PackOptions {
    fn default() -> Self {
        PackOptions {
            initial_solid_fraction: 0.30,
            growth_step: 0.02,
            intermediate_tolerance: 1e-4,
            step_iterations: 2_000,
            final_tolerance: RELAX_TOLERANCE,
            max_iterations: 60_000,
        }
    }
}

/// Wall-clock time and work of one stage of generation.
#[derive(Debug, Clone, PartialEq)]
pub struct StageTiming {
    /// Stage name: `place`, `grow`, `relax` or `verify`.
    pub name: &'static str,
    /// Wall-clock time [s].
    pub seconds: f64,
    /// Minimiser iterations spent in the stage.
    pub iterations: usize,
}

/// How the generation went.
#[derive(Debug, Clone, PartialEq)]
pub struct PackReport {
    /// Stages in order, with their times.
    pub stages: Vec<StageTiming>,
    /// Growth steps taken (including the final one at full size).
    pub growth_steps: usize,
    /// Total minimiser iterations.
    pub iterations: usize,
    /// Verlet-list rebuilds.
    pub neighbour_rebuilds: usize,
    /// Largest overlap of the result, fraction of the smaller radius (0 if none).
    pub max_overlap: f64,
}

/// Progress of a generation, reported to a callback.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Current stage name.
    pub stage: &'static str,
    /// Fraction of the growth schedule done, 0 to 1.
    pub fraction: f64,
}

/// Checks a request; errors name the parameter and its value.
pub fn validate(request: &PackRequest) -> Result<(), PackingError> {
    if request.count < 1 || request.count > MAX_COUNT {
        return Err(PackingError::invalid(
            "n",
            request.count,
            format!("the number of spheres must be in 1..={MAX_COUNT}"),
        ));
    }
    let p = request.porosity;
    if !(p.is_finite() && (MIN_POROSITY..=MAX_POROSITY).contains(&p)) {
        return Err(PackingError::invalid(
            "porosity",
            p,
            format!("the porosity must be in [{MIN_POROSITY}, {MAX_POROSITY}]"),
        ));
    }
    request.sizes.validate()
}

/// Generates a packing with the default options; `progress` is called between stages.
pub fn pack(
    request: &PackRequest,
    progress: &mut dyn FnMut(Progress),
) -> Result<(Packing, PackReport), PackingError> {
    pack_with(request, &PackOptions::default(), progress)
}

/// Generates a packing with explicit options.
pub fn pack_with(
    request: &PackRequest,
    options: &PackOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<(Packing, PackReport), PackingError> {
    validate(request)?;
    check_options(options)?;
    let mut stages = Vec::new();
    let t = Instant::now();
    progress(Progress {
        stage: "place",
        fraction: 0.0,
    });

    // 1. Radii and box.
    let mut rng = ChaCha20Rng::seed_from_u64(request.seed);
    let radii: Vec<f64> = (0..request.count)
        .map(|_| request.sizes.sample(&mut rng))
        .collect();
    let solid: f64 = radii.iter().map(|r| crate::packing::sphere_volume(*r)).sum();
    let side = (solid / (1.0 - request.porosity)).cbrt();
    let domain = Domain::cube(side, Boundary::periodic_or(request.periodic, Boundary::Walled))?;
    let r_max = radii.iter().fold(0.0f64, |a, &b| a.max(b));
    let r_mean = radii.iter().sum::<f64>() / radii.len() as f64;
    let skin = 0.3 * r_mean;
    check_range(&domain, 2.0 * r_max + skin)?;
    for k in 0..3 {
        if !request.periodic[k] && side <= 2.0 * r_max {
            return Err(PackingError::BoxTooSmall {
                axis: AXES[k],
                side,
                range: 2.0 * r_max,
            });
        }
    }

    // 2. Uniform random centres; walled axes keep the whole final sphere inside.
    let mut centres = Vec::with_capacity(request.count);
    for &r in &radii {
        let mut c = [0.0; 3];
        for k in 0..3 {
            let u = unit(&mut rng);
            c[k] = if request.periodic[k] {
                side * u
            } else {
                r + (side - 2.0 * r) * u
            };
        }
        centres.push(c);
    }
    // Renumber in cell order: neighbours in space become neighbours in memory.
    let order = CellGrid::build(&domain, &centres, 2.0 * r_max + skin)
        .ordering()
        .to_vec();
    let centres: Vec<[f64; 3]> = order.iter().map(|&i| centres[i as usize]).collect();
    let radii: Vec<f64> = order.iter().map(|&i| radii[i as usize]).collect();
    stages.push(StageTiming {
        name: "place",
        seconds: t.elapsed().as_secs_f64(),
        iterations: 0,
    });

    // 3. Growth with collective rearrangement, at an adaptive rate: a step whose relaxation
    //    does not converge within its iteration cap is retried at half the increment from
    //    the partly relaxed state, and a converged step lets the increment grow back.
    let target = 1.0 - request.porosity;
    let start = options.initial_solid_fraction.min(target);
    let mut relax = Relaxer::new(domain, centres, radii, skin);
    let (mut grow_seconds, mut relax_seconds) = (0.0, 0.0);
    let (mut grow_iterations, mut relax_iterations) = (0, 0);
    let mut phi_done: Option<f64> = None;
    let mut step = options.growth_step;
    let mut steps = 0usize;
    let mut cap = options.step_iterations;
    loop {
        let phi = match phi_done {
            None => start,
            Some(done) => (done + step).min(target),
        };
        let at_target = phi >= target;
        progress(Progress {
            stage: if at_target { "relax" } else { "grow" },
            fraction: if target > start {
                (phi_done.unwrap_or(start) - start) / (target - start)
            } else {
                0.0
            },
        });
        let t = Instant::now();
        let before = relax.iterations;
        relax.set_scale((phi / target).cbrt());
        let tolerance = if at_target {
            options.final_tolerance
        } else {
            options.intermediate_tolerance
        };
        let budget = options.max_iterations.saturating_sub(relax.iterations);
        let converged = relax.minimise(tolerance, cap.min(budget));
        if at_target {
            relax_seconds += t.elapsed().as_secs_f64();
            relax_iterations += relax.iterations - before;
        } else {
            grow_seconds += t.elapsed().as_secs_f64();
            grow_iterations += relax.iterations - before;
        }
        if converged {
            steps += 1;
            phi_done = Some(phi);
            if at_target {
                break;
            }
            step = (step * 1.5).min(options.growth_step);
        } else {
            if phi_done.is_some() {
                step *= 0.5;
            }
            // Near jamming relaxations are slow: be more patient with each smaller step.
            cap = (2 * cap).min(8 * options.step_iterations);
            if step < MIN_GROWTH_STEP || relax.iterations >= options.max_iterations {
                return Err(PackingError::Jammed {
                    porosity: request.porosity,
                    max_overlap: relax.max_overlap,
                    iterations: relax.iterations,
                });
            }
        }
    }
    stages.push(StageTiming {
        name: "grow",
        seconds: grow_seconds,
        iterations: grow_iterations,
    });
    stages.push(StageTiming {
        name: "relax",
        seconds: relax_seconds,
        iterations: relax_iterations,
    });

    // 4. Wrap, clamp, verify.
    let t = Instant::now();
    progress(Progress {
        stage: "verify",
        fraction: 1.0,
    });
    let Relaxer {
        x: mut centres,
        radii,
        iterations,
        rebuilds,
        ..
    } = relax;
    for (c, &r) in centres.iter_mut().zip(&radii) {
        *c = domain.wrap(Vec3::from_array(*c)).to_array();
        for k in 0..3 {
            if !domain.boundary[k].is_periodic() {
                let margin = r * (1.0 + 1e-12);
                c[k] = c[k].clamp(domain.min[k] + margin, domain.max[k] - margin);
            }
        }
    }
    let packing = Packing::new(domain, centres, radii, Some(request.seed))?;
    let max_overlap = crate::stats::max_overlap(&packing)?;
    if max_overlap >= MAX_OVERLAP {
        return Err(PackingError::Jammed {
            porosity: request.porosity,
            max_overlap,
            iterations,
        });
    }
    stages.push(StageTiming {
        name: "verify",
        seconds: t.elapsed().as_secs_f64(),
        iterations: 0,
    });
    Ok((
        packing,
        PackReport {
            stages,
            growth_steps: steps,
            iterations,
            neighbour_rebuilds: rebuilds,
            max_overlap,
        },
    ))
}

fn check_options(o: &PackOptions) -> Result<(), PackingError> {
    if !(o.initial_solid_fraction.is_finite() && o.initial_solid_fraction > 0.0) {
        return Err(PackingError::invalid(
            "initial_solid_fraction",
            o.initial_solid_fraction,
            "must be > 0",
        ));
    }
    if !(o.growth_step.is_finite() && o.growth_step > 0.0) {
        return Err(PackingError::invalid("growth_step", o.growth_step, "must be > 0"));
    }
    if !(o.intermediate_tolerance.is_finite() && o.intermediate_tolerance > 0.0) {
        return Err(PackingError::invalid(
            "intermediate_tolerance",
            o.intermediate_tolerance,
            "must be > 0",
        ));
    }
    if !(o.final_tolerance.is_finite() && o.final_tolerance > 0.0 && o.final_tolerance <= 0.1 * MAX_OVERLAP) {
        return Err(PackingError::invalid(
            "final_tolerance",
            o.final_tolerance,
            format!("must be in (0, {}]", 0.1 * MAX_OVERLAP),
        ));
    }
    Ok(())
}

// FIRE parameters (Bitzek et al. 2006, table in section 2; Guénolé et al. 2020), in the
// time unit sqrt(m/k) of a unit mass on a unit spring (the overlap force is `delta`).
const FIRE_N_MIN: usize = 5;
const FIRE_F_INC: f64 = 1.1;
const FIRE_F_DEC: f64 = 0.5;
const FIRE_ALPHA_START: f64 = 0.1;
const FIRE_F_ALPHA: f64 = 0.99;
const FIRE_DT_START: f64 = 0.1;
/// Largest time step: below 2/omega_max for a sphere pressed by about twelve neighbours.
const FIRE_DT_MAX: f64 = 0.35;

/// Overlap relaxation state: positions, velocities, forces and a Verlet pair list.
struct Relaxer {
    domain: Domain,
    x: Vec<[f64; 3]>,
    v: Vec<[f64; 3]>,
    f: Vec<[f64; 3]>,
    /// Final radii [m].
    radii: Vec<f64>,
    /// Current (scaled) radii [m].
    r: Vec<f64>,
    /// Verlet pairs: centres closer than r_i + r_j + skin at the last rebuild.
    pairs: Vec<[u32; 2]>,
    /// Positions at the last rebuild.
    x_ref: Vec<[f64; 3]>,
    skin: f64,
    r_max: f64,
    /// Largest displacement allowed in one step [m].
    max_step: f64,
    walls: Vec<usize>,
    iterations: usize,
    rebuilds: usize,
    /// Largest overlap at the last force evaluation (fraction of the smaller radius).
    max_overlap: f64,
    need_rebuild: bool,
}

impl Relaxer {
    fn new(domain: Domain, x: Vec<[f64; 3]>, radii: Vec<f64>, skin: f64) -> Self {
        let n = x.len();
        let r_max = radii.iter().fold(0.0f64, |a, &b| a.max(b));
        let r_min = radii.iter().fold(f64::INFINITY, |a, &b| a.min(b));
        Relaxer {
            domain,
            v: vec![[0.0; 3]; n],
            f: vec![[0.0; 3]; n],
            r: radii.clone(),
            x_ref: x.clone(),
            x,
            radii,
            pairs: Vec::new(),
            skin,
            r_max,
            max_step: 0.1 * r_min,
            walls: (0..3).filter(|&k| !domain.boundary[k].is_periodic()).collect(),
            iterations: 0,
            rebuilds: 0,
            max_overlap: f64::INFINITY,
            need_rebuild: true,
        }
    }

    /// Scales every radius to `scale` times its final value.
    fn set_scale(&mut self, scale: f64) {
        for (r, &r0) in self.r.iter_mut().zip(&self.radii) {
            *r = r0 * scale;
        }
        self.need_rebuild = true;
    }

    fn rebuild(&mut self) {
        for (x, x_ref) in self.x.iter_mut().zip(self.x_ref.iter_mut()) {
            *x = self.domain.wrap(Vec3::from_array(*x)).to_array();
            *x_ref = *x;
        }
        let r_max = self.r.iter().fold(0.0f64, |a, &b| a.max(b));
        let range = 2.0 * r_max + self.skin;
        debug_assert!(r_max <= self.r_max);
        let grid = CellGrid::build(&self.domain, &self.x, range);
        self.pairs.clear();
        let (x, r, skin, domain, pairs) = (&self.x, &self.r, self.skin, &self.domain, &mut self.pairs);
        grid.for_each_candidate_pair(|i, j| {
            let d = domain.separation(x[i], x[j]);
            let reach = r[i] + r[j] + skin;
            if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < reach * reach {
                pairs.push([i as u32, j as u32]);
            }
        });
        // Sorted pairs walk memory in order; the order is a pure function of the positions.
        pairs.sort_unstable();
        self.rebuilds += 1;
        self.need_rebuild = false;
    }

    /// Overlap forces; returns the power `F . v` and sets `max_overlap`.
    fn forces(&mut self) {
        for f in self.f.iter_mut() {
            *f = [0.0; 3];
        }
        let mut worst = 0.0f64;
        let (x, r, f, domain) = (&self.x, &self.r, &mut self.f, &self.domain);
        for &[i, j] in &self.pairs {
            let (i, j) = (i as usize, j as usize);
            let d = domain.separation(x[i], x[j]);
            let contact = r[i] + r[j];
            let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            if d2 >= contact * contact {
                continue;
            }
            let dist = d2.sqrt();
            let overlap = contact - dist;
            // Coincident centres (probability zero) are pushed apart along x.
            let n = if dist > 0.0 {
                [d[0] / dist, d[1] / dist, d[2] / dist]
            } else {
                [1.0, 0.0, 0.0]
            };
            for k in 0..3 {
                f[i][k] -= overlap * n[k];
                f[j][k] += overlap * n[k];
            }
            worst = worst.max(overlap / r[i].min(r[j]));
        }
        for &k in &self.walls {
            let (lo, hi) = (domain.min[k], domain.max[k]);
            for i in 0..x.len() {
                let below = lo + r[i] - x[i][k];
                if below > 0.0 {
                    f[i][k] += below;
                    worst = worst.max(below / r[i]);
                }
                let above = x[i][k] + r[i] - hi;
                if above > 0.0 {
                    f[i][k] -= above;
                    worst = worst.max(above / r[i]);
                }
            }
        }
        self.max_overlap = worst;
    }

    /// FIRE minimisation until the largest overlap is at most `tolerance` (fraction of the
    /// smaller radius) or `max_iterations` pass; returns whether it converged.
    fn minimise(&mut self, tolerance: f64, max_iterations: usize) -> bool {
        for v in self.v.iter_mut() {
            *v = [0.0; 3];
        }
        let mut dt = FIRE_DT_START;
        let mut alpha = FIRE_ALPHA_START;
        let mut positive_steps = 0usize;
        for _ in 0..max_iterations {
            if self.need_rebuild {
                self.rebuild();
            }
            self.forces();
            if self.max_overlap <= tolerance {
                return true;
            }
            self.iterations += 1;
            // Semi-implicit Euler velocity update, then FIRE mixing (Guénolé et al. 2020, alg. 2).
            let mut power = 0.0;
            let mut v2 = 0.0;
            let mut f2 = 0.0;
            for (v, f) in self.v.iter_mut().zip(&self.f) {
                for k in 0..3 {
                    v[k] += dt * f[k];
                    power += f[k] * v[k];
                    v2 += v[k] * v[k];
                    f2 += f[k] * f[k];
                }
            }
            if power > 0.0 {
                let mix = if f2 > 0.0 { alpha * (v2 / f2).sqrt() } else { 0.0 };
                for (v, f) in self.v.iter_mut().zip(&self.f) {
                    for k in 0..3 {
                        v[k] = (1.0 - alpha) * v[k] + mix * f[k];
                    }
                }
                positive_steps += 1;
                if positive_steps > FIRE_N_MIN {
                    dt = (dt * FIRE_F_INC).min(FIRE_DT_MAX);
                    alpha *= FIRE_F_ALPHA;
                }
            } else {
                positive_steps = 0;
                dt *= FIRE_F_DEC;
                alpha = FIRE_ALPHA_START;
                for (x, v) in self.x.iter_mut().zip(self.v.iter_mut()) {
                    for k in 0..3 {
                        x[k] -= 0.5 * dt * v[k];
                    }
                    *v = [0.0; 3];
                }
            }
            // Move, capping the step, and track the largest displacement since the rebuild.
            let mut worst2 = 0.0f64;
            let cap2 = self.max_step * self.max_step;
            for ((x, v), x_ref) in self.x.iter_mut().zip(self.v.iter_mut()).zip(&self.x_ref) {
                let s = [dt * v[0], dt * v[1], dt * v[2]];
                let s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
                let scale = if s2 > cap2 { (cap2 / s2).sqrt() } else { 1.0 };
                for k in 0..3 {
                    x[k] += scale * s[k];
                }
                if scale < 1.0 {
                    for vk in v.iter_mut() {
                        *vk *= scale;
                    }
                }
                let d = [x[0] - x_ref[0], x[1] - x_ref[1], x[2] - x_ref[2]];
                worst2 = worst2.max(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            }
            if 2.0 * worst2.sqrt() > self.skin {
                self.need_rebuild = true;
            }
        }
        if self.need_rebuild {
            self.rebuild();
        }
        self.forces();
        self.max_overlap <= tolerance
    }
}
