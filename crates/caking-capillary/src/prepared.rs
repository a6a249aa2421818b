//! Prepared bridges: a law's force as a function of the gap alone, prepared once from the
//! bridge's fixed inputs and then evaluated per step for the price of a short polynomial.
//!
//! A liquid bridge keeps its radii, volume, contact angle and surface tension for its whole
//! life (the seed's volume-controlled rule), so its force is a function F(s) of one
//! variable, the gap s, on [0, s_c] (s_c the law's rupture gap). [`crate::BridgeLaw::prepare`]
//! turns the fixed inputs ([`BridgeSpec`]) into a [`Prepared`] form; [`Prepared::force`] is
//! the per-step evaluation. The law's own [`crate::BridgeLaw::evaluate`] stays the reference
//! (CLI, validation, the accuracy tests).
//!
//! # The forms
//!
//! - Closed forms (the peers' fits): the validated inputs and the rupture gap, computed once;
//!   the force is the law's own formula, so a prepared closed form gives the same bits as
//!   `evaluate`.
//! - Tabulated exact law: the table's (ln V*, theta) interpolation is contracted once, leaving
//!   a 1-D cubic in the gap coordinate (the same arithmetic as `evaluate`, summed in another
//!   order: equal to rounding).
//! - Toroidal and exact Young-Laplace laws: an [`Interpolant`], piecewise Chebyshev in the
//!   stretched coordinate t = sqrt((s_c - s) / (s_c - s_lo)) of the scaled force
//!   G(t) = F(s) (1 + 2.1 S + 10 S^2), S = (s/2) / sqrt(V / R*) (Willett's analytic decay,
//!   Willett et al., Langmuir 16 (2000) 9396, eq. 11). At the exact law's rupture (a fold of
//!   the solution branch) F(s) - F(s_c) goes as sqrt(s_c - s), which is smooth in t; the decay
//!   factor takes out the fast fall of the force over the first few hundredths of R at small
//!   volumes. The interpolant is built to a stated error bound ([`BUILD_TOLERANCE`]) checked
//!   against the law at points between the nodes; the crate's tests measure it against
//!   `evaluate` on a dense grid (tests/prepared.rs).
//!
//! Bridges with equal fixed inputs share one prepared form: [`PreparedCache`] keys the forms
//! by the exact bits of the fixed inputs.

use std::collections::HashMap;
use std::f64::consts::PI;

use crate::error::CapillaryError;
use crate::law::BridgeInput;

mod batched;
pub use batched::LANES;

/// The fixed inputs of one bridge: everything [`BridgeInput`] holds but the gap, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BridgeSpec {
    /// Radius of the first sphere [m].
    pub radius1: f64,
    /// Radius of the second sphere [m].
    pub radius2: f64,
    /// Liquid volume of the bridge V [m^3].
    pub volume: f64,
    /// Liquid-solid contact angle theta [rad].
    pub contact_angle: f64,
    /// Liquid-vapour surface tension gamma [N/m].
    pub surface_tension: f64,
}

impl BridgeSpec {
    /// The input of this bridge at surface-to-surface `gap` s [m].
    #[inline]
    pub fn at(&self, gap: f64) -> BridgeInput {
        BridgeInput {
            radius1: self.radius1,
            radius2: self.radius2,
            gap,
            volume: self.volume,
            contact_angle: self.contact_angle,
            surface_tension: self.surface_tension,
        }
    }

    /// The fixed inputs of `input` (its gap dropped).
    pub fn of(input: &BridgeInput) -> Self {
        Self {
            radius1: input.radius1,
            radius2: input.radius2,
            volume: input.volume,
            contact_angle: input.contact_angle,
            surface_tension: input.surface_tension,
        }
    }

    /// The exact bits of the fixed inputs: equal keys, equal bridges.
    pub fn key(&self) -> [u64; 5] {
        [
            self.radius1.to_bits(),
            self.radius2.to_bits(),
            self.volume.to_bits(),
            self.contact_angle.to_bits(),
            self.surface_tension.to_bits(),
        ]
    }
}

/// The largest relative error of an [`Interpolant`] at its check points (between the
/// interpolation nodes) against the law it was built from; a build stops refining when
/// every check point is within it. One tenth of the 1e-6 the accuracy tests allow on a
/// dense grid, so that the error between the check points stays within that.
pub const BUILD_TOLERANCE: f64 = 1e-7;

/// Degree of the Chebyshev polynomial on each piece of an [`Interpolant`].
const DEGREE: usize = 12;
/// Most pieces an [`Interpolant`] may use (pieces double from 1 until the bound holds).
const MAX_PIECES: usize = 256;

/// A smooth function of the gap on [s_lo, s_hi], piecewise Chebyshev in the stretched
/// coordinate t = sqrt((s_hi - s) / (s_hi - s_lo)) in [0, 1] (t = 0 at s_hi), over
/// `pieces` equal intervals of t, each of degree [`DEGREE`] in power form of the local
/// coordinate u in [-1, 1] (Estrin's scheme). The value is G(t) / (1 + c1 s + c2 s^2).
#[derive(Debug, Clone, PartialEq)]
pub struct Interpolant {
    lo: f64,
    hi: f64,
    inv_width: f64,
    pieces: usize,
    c1: f64,
    c2: f64,
    /// Power-form coefficients, `DEGREE + 1` per piece, lowest first.
    coefficients: Vec<f64>,
    checked_error: f64,
}

impl Interpolant {
    /// Builds the interpolant of `f` on [lo, hi] for the decay factor
    /// 1 + c1 s + c2 s^2: `f` answers a batch of gaps (ascending) with the function's value
    /// at each (`None`: the law has no value there, a build error). Pieces double from 1 to
    /// [`MAX_PIECES`] until the relative error at every check point is within `tolerance`;
    /// fails when it never is, or when `f` fails.
    pub fn build<F>(
        lo: f64,
        hi: f64,
        c1: f64,
        c2: f64,
        tolerance: f64,
        mut f: F,
    ) -> Result<Self, CapillaryError>
    where
        F: FnMut(&[f64]) -> Result<Vec<Option<f64>>, CapillaryError>,
    {
        let n = DEGREE + 1;
        // Chebyshev nodes (first kind) and check points (the extrema of T_n inside the
        // piece, between the nodes) in the local coordinate u.
        let nodes: Vec<f64> = (0..n).map(|j| (PI * (j as f64 + 0.5) / n as f64).cos()).collect();
        let checks: Vec<f64> = (1..n).map(|j| (PI * j as f64 / n as f64).cos()).collect();
        let mut pieces = 1;
        let mut worst = f64::INFINITY;
        loop {
            let mut this = Interpolant {
                lo,
                hi,
                inv_width: 1.0 / (hi - lo),
                pieces,
                c1,
                c2,
                coefficients: Vec::with_capacity(pieces * n),
                checked_error: 0.0,
            };
            let gap_at = |piece: usize, u: f64| -> f64 {
                let t = (piece as f64 + 0.5 * (u + 1.0)) / pieces as f64;
                hi - (hi - lo) * t * t
            };
            let mut gaps: Vec<f64> = Vec::with_capacity(pieces * (2 * n - 1));
            for p in 0..pieces {
                gaps.extend(nodes.iter().map(|&u| gap_at(p, u)));
                gaps.extend(checks.iter().map(|&u| gap_at(p, u)));
            }
            let mut order: Vec<usize> = (0..gaps.len()).collect();
            order.sort_by(|&a, &b| gaps[a].total_cmp(&gaps[b]));
            let sorted: Vec<f64> = order.iter().map(|&k| gaps[k]).collect();
            let answers = f(&sorted)?;
            let mut values = vec![0.0; gaps.len()];
            for (slot, &k) in order.iter().enumerate() {
                let gap = gaps[k];
                values[k] = match answers.get(slot).copied().flatten() {
                    Some(v) if v.is_finite() => v * this.decay(gap),
                    _ => {
                        return Err(CapillaryError::NoConvergence {
                            solver: "prepared bridge",
                            detail: format!(
                                "the law has no finite value at gap {gap:e} m inside [{lo:e}, {hi:e}] m"
                            ),
                        })
                    }
                };
            }
            let stride = 2 * n - 1;
            for p in 0..pieces {
                let at_nodes = &values[p * stride..p * stride + n];
                this.coefficients
                    .extend(power_form(&chebyshev_coefficients(at_nodes)));
            }
            let mut err: f64 = 0.0;
            for p in 0..pieces {
                for (c, &u) in checks.iter().enumerate() {
                    let want = values[p * stride + n + c];
                    let got = this.scaled(p, u);
                    err = err.max(((got - want) / want).abs());
                }
            }
            this.checked_error = err;
            worst = worst.min(err);
            if err <= tolerance {
                return Ok(this);
            }
            if pieces >= MAX_PIECES {
                return Err(CapillaryError::NoConvergence {
                    solver: "prepared bridge",
                    detail: format!(
                        "relative error {worst:.2e} at the check points with {MAX_PIECES} pieces on [{lo:e}, {hi:e}] m \
                         (bound {tolerance:.1e})"
                    ),
                });
            }
            pieces *= 2;
        }
    }

    /// The decay factor 1 + c1 s + c2 s^2 at `gap` s [m].
    #[inline(always)]
    fn decay(&self, gap: f64) -> f64 {
        1.0 + gap * (self.c1 + self.c2 * gap)
    }

    /// G on piece `p` at local coordinate `u` in [-1, 1], by Estrin's scheme (Knuth, TAOCP
    /// vol. 2, section 4.6.4): pairs of coefficients joined with u, then with u^2, u^4 and
    /// u^8. Its longest chain of dependent operations is about a third of Horner's rule
    /// (twelve multiply-adds in a row), so the engine's bridge loop overlaps consecutive
    /// bridges instead of waiting on each; the build checks its error with this same
    /// evaluation.
    #[inline(always)]
    fn scaled(&self, p: usize, u: f64) -> f64 {
        const _: () = assert!(DEGREE == 12, "scaled() is written out for degree 12");
        let c = &self.coefficients[p * (DEGREE + 1)..(p + 1) * (DEGREE + 1)];
        let u2 = u * u;
        let u4 = u2 * u2;
        let u8 = u4 * u4;
        let q0 = (c[0] + c[1] * u) + (c[2] + c[3] * u) * u2;
        let q1 = (c[4] + c[5] * u) + (c[6] + c[7] * u) * u2;
        let q2 = (c[8] + c[9] * u) + (c[10] + c[11] * u) * u2;
        (q0 + q1 * u4) + (q2 + c[12] * u4) * u8
    }

    /// The value at `gap` s [m], for s in [lo, hi] (clamped there).
    #[inline(always)]
    pub fn value(&self, gap: f64) -> f64 {
        let x = ((self.hi - gap) * self.inv_width).clamp(0.0, 1.0);
        let t = x.sqrt() * self.pieces as f64;
        let p = (t as usize).min(self.pieces - 1);
        let u = 2.0 * (t - p as f64) - 1.0;
        // The reciprocal of the decay factor beside the polynomial, then a product: a
        // division after the polynomial lengthened the bridge's chain of dependent
        // operations (`cargo bench -p caking-engine --bench bridge_loop`).
        self.scaled(p, u) * (1.0 / self.decay(gap))
    }

    /// The lower end of the domain s_lo [m].
    pub fn lower(&self) -> f64 {
        self.lo
    }

    /// Number of pieces the build needed.
    pub fn pieces(&self) -> usize {
        self.pieces
    }

    /// Largest relative error at the build's check points [-] (at most the tolerance it
    /// was built to).
    pub fn checked_error(&self) -> f64 {
        self.checked_error
    }
}

/// Chebyshev coefficients c_k of the interpolant through values at the first-kind nodes
/// u_j = cos(pi (j + 1/2) / n), j = 0..n: f(u) = sum c_k T_k(u).
fn chebyshev_coefficients(values: &[f64]) -> Vec<f64> {
    let n = values.len();
    (0..n)
        .map(|k| {
            let s: f64 = values
                .iter()
                .enumerate()
                .map(|(j, v)| v * (PI * k as f64 * (j as f64 + 0.5) / n as f64).cos())
                .sum();
            if k == 0 {
                s / n as f64
            } else {
                2.0 * s / n as f64
            }
        })
        .collect()
}

/// Power-form coefficients (lowest first) of sum c_k T_k(u), from T_{k+1} = 2u T_k - T_{k-1}.
fn power_form(cheb: &[f64]) -> Vec<f64> {
    let n = cheb.len();
    let mut out = vec![0.0; n];
    let mut prev = vec![0.0; n]; // T_{k-1}
    let mut cur = vec![0.0; n]; // T_k
    prev[0] = 1.0;
    if n > 0 {
        out[0] += cheb[0];
    }
    if n > 1 {
        cur[1] = 1.0;
        out[1] += cheb[1];
    }
    for c in cheb.iter().skip(2) {
        let mut next = vec![0.0; n];
        for i in 0..n {
            let shifted = if i > 0 { 2.0 * cur[i - 1] } else { 0.0 };
            next[i] = shifted - prev[i];
        }
        for i in 0..n {
            out[i] += c * next[i];
        }
        prev = std::mem::replace(&mut cur, next);
    }
    out
}

/// Willett's decay coefficients for [`Interpolant::build`]: 1 + 2.1 S + 10 S^2 with
/// S = (s/2) / sqrt(V / R*) is 1 + c1 s + c2 s^2, c1 = 1.05 / sqrt(V / R*) [1/m],
/// c2 = 2.5 / (V / R*) [1/m^2] (R* the effective radius).
pub fn willett_decay(spec: &BridgeSpec) -> (f64, f64) {
    let r = 2.0 * spec.radius1 * spec.radius2 / (spec.radius1 + spec.radius2);
    let l2 = spec.volume / r;
    (1.05 / l2.sqrt(), 2.5 / l2)
}

/// Which closed form a [`Prepared`] form evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClosedKind {
    /// [`crate::closed_form::WillettNumeric`].
    WillettNumeric,
    /// [`crate::closed_form::WillettAnalytic`].
    WillettAnalytic,
    /// [`crate::closed_form::Rabinovich`].
    Rabinovich,
    /// [`crate::closed_form::Lambert`].
    Lambert,
    /// [`crate::closed_form::Soulie`].
    Soulie,
    /// [`crate::closed_form::Weigert`].
    Weigert,
    /// [`crate::closed_form::Easo`].
    Easo,
    /// [`crate::closed_form::Washino`].
    Washino,
}

/// The per-step part of a prepared bridge.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Form {
    /// No liquid below the law's minimum volume, or no gap with a bridge: zero force until
    /// rupture.
    Zero,
    /// A closed form, evaluated with the law's own formula at the gap; `bound` [N] is the
    /// largest force of a bridge with these fixed inputs
    /// ([`crate::closed_form::MAX_FORCE_OVER_2PI_R_GAMMA`] 2 pi R gamma), computed once.
    Closed {
        kind: ClosedKind,
        input: BridgeInput,
        bound: f64,
    },
    /// LIGGGHTS's washino form with its fixed inputs folded into constants (the bench's
    /// and the peers' law; the same bits as [`Form::Closed`] would give).
    Washino {
        bridge: crate::closed_form::WashinoBridge,
        bound: f64,
    },
    /// The tabulated law's 1-D slice (see [`crate::tabulated::TableSlice`]).
    Table(crate::tabulated::TableSlice),
    /// An interpolant of the force on [s_lo, s_c]; zero force below s_lo.
    Interpolated(Interpolant),
    /// A form whose value at contact (gap 0) is replaced by `force` [N] (the peers' contact
    /// rules in validation).
    AtContact { inner: Box<Form>, force: f64 },
}

/// A bridge prepared from its fixed inputs: its rupture gap and its force at any gap.
#[derive(Debug, Clone, PartialEq)]
pub struct Prepared {
    rupture_gap: f64,
    form: Form,
    /// The force at gap +0.0, the form's own answer there, kept: most bridges of a settled
    /// REV join touching spheres, whose gap the engine gives as +0.0.
    at_contact: Option<f64>,
}

impl Prepared {
    pub(crate) fn new(rupture_gap: f64, form: Form) -> Self {
        let mut prepared = Self {
            rupture_gap,
            form,
            at_contact: None,
        };
        prepared.at_contact = prepared.evaluated(0.0);
        prepared
    }

    /// The rupture gap s_c [m], identical to the law's [`crate::BridgeLaw::rupture_gap`]
    /// for the same fixed inputs (infinity where the law gives none).
    #[inline(always)]
    pub fn rupture_gap(&self) -> f64 {
        self.rupture_gap
    }

    /// The force [N] (attraction positive) at the finite, non-negative `gap` s [m]; `None`
    /// once the bridge has ruptured (s > s_c, or where the law itself answers
    /// [`crate::NoBridgeReason::BeyondRupture`]). Zero where the law answers another "no
    /// bridge" (no liquid, outside the law's domain, outside the toroidal window) and the
    /// bridge is kept.
    #[inline(always)]
    pub fn force(&self, gap: f64) -> Option<f64> {
        // +0.0 exactly (its bits are zero): the kept answer, the same bits.
        if gap.to_bits() == 0 {
            return self.at_contact;
        }
        self.evaluated(gap)
    }

    /// [`Prepared::force`] computed by the form.
    #[inline(always)]
    fn evaluated(&self, gap: f64) -> Option<f64> {
        if gap > self.rupture_gap {
            return None;
        }
        self.form.force(gap, self.rupture_gap)
    }

    /// Replaces the force at contact (gap 0) by `force` [N], keeping the rest.
    pub fn with_contact_force(self, force: f64) -> Self {
        Self::new(
            self.rupture_gap,
            Form::AtContact {
                inner: Box::new(self.form),
                force,
            },
        )
    }

    /// The interpolant behind this form, where it has one (toroidal, exact).
    pub fn interpolant(&self) -> Option<&Interpolant> {
        match &self.form {
            Form::Interpolated(i) => Some(i),
            Form::AtContact { inner, .. } => match inner.as_ref() {
                Form::Interpolated(i) => Some(i),
                _ => None,
            },
            _ => None,
        }
    }
}

impl Form {
    /// The form of a closed-form law `kind` with fixed inputs `input` and force bound
    /// `bound` [N].
    pub(crate) fn closed(kind: ClosedKind, input: BridgeInput, bound: f64) -> Self {
        match kind {
            ClosedKind::Washino => Form::Washino {
                bridge: crate::closed_form::WashinoBridge::new(
                    input.radius1,
                    input.radius2,
                    input.volume,
                    input.contact_angle,
                    input.surface_tension,
                ),
                bound,
            },
            _ => Form::Closed { kind, input, bound },
        }
    }

    #[inline(always)]
    fn force(&self, gap: f64, rupture_gap: f64) -> Option<f64> {
        match self {
            Form::Zero => Some(0.0),
            Form::Closed { kind, input, bound } => {
                crate::closed_form::prepared_force(*kind, input, *bound, gap, rupture_gap)
            }
            Form::Washino { bridge, bound } => {
                crate::closed_form::prepared_washino(bridge, *bound, gap, rupture_gap)
            }
            Form::Table(t) => t.force(gap),
            Form::Interpolated(i) => Some(if gap < i.lower() { 0.0 } else { i.value(gap) }),
            Form::AtContact { inner, force } => {
                if gap <= 0.0 {
                    Some(*force)
                } else {
                    inner.force_out_of_line(gap, rupture_gap)
                }
            }
        }
    }

    /// [`Form::force`] as a call: the contact-rule wrapper's inner form (validation's peer
    /// rules), so that `force` is not recursive and inlines into the engine's loop.
    #[inline(never)]
    fn force_out_of_line(&self, gap: f64, rupture_gap: f64) -> Option<f64> {
        self.force(gap, rupture_gap)
    }
}

/// Prepared forms shared by the bridges with equal fixed inputs: each distinct key (for a
/// [`Prepared`] form, the bits of its [`BridgeSpec`], [`BridgeSpec::key`]) is prepared once,
/// and a bridge holds the index of its form.
#[derive(Debug, Clone)]
pub struct PreparedCache<T = Prepared> {
    index: HashMap<[u64; 5], u32>,
    forms: Vec<T>,
}

impl<T> Default for PreparedCache<T> {
    fn default() -> Self {
        Self {
            index: HashMap::new(),
            forms: Vec::new(),
        }
    }
}

impl<T> PreparedCache<T> {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// The index of the form for `key`, made by `make` the first time.
    pub fn get_or_insert_with<E, F>(&mut self, key: [u64; 5], make: F) -> Result<u32, E>
    where
        F: FnOnce() -> Result<T, E>,
    {
        if let Some(&k) = self.index.get(&key) {
            return Ok(k);
        }
        let form = make()?;
        let k = self.forms.len() as u32;
        self.forms.push(form);
        self.index.insert(key, k);
        Ok(k)
    }

    /// The forms, by index.
    #[inline(always)]
    pub fn forms(&self) -> &[T] {
        &self.forms
    }

    /// Number of distinct forms.
    pub fn len(&self) -> usize {
        self.forms.len()
    }

    /// Whether no form was prepared.
    pub fn is_empty(&self) -> bool {
        self.forms.is_empty()
    }

    /// Forgets every form.
    pub fn clear(&mut self) {
        self.index.clear();
        self.forms.clear();
    }
}

impl PreparedCache<Prepared> {
    /// The index of the form for `spec`, preparing it with `prepare` the first time.
    pub fn get_or_prepare<F>(&mut self, spec: &BridgeSpec, prepare: F) -> Result<u32, CapillaryError>
    where
        F: FnOnce(&BridgeSpec) -> Result<Prepared, CapillaryError>,
    {
        self.get_or_insert_with(spec.key(), || prepare(spec))
    }
}

/// A bridge at a fixed suction, prepared for one pair of spheres: its force and liquid
/// volume as functions of the gap on [0, s_max], s_max the largest gap with a bridge of this
/// suction (located by bisection on the law's answer, to rounding), each an [`Interpolant`]
/// built to [`BUILD_TOLERANCE`] from [`crate::SuctionLaw::at_suction`].
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedSuction {
    max_gap: f64,
    force: Option<Interpolant>,
    volume: Option<Interpolant>,
}

/// Force [N] and liquid volume [m^3] of a bridge at a fixed suction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SuctionState {
    /// Capillary force [N], attraction positive.
    pub force: f64,
    /// Liquid volume [m^3].
    pub volume: f64,
}

impl PreparedSuction {
    /// Prepares the bridge of `law` between spheres of `radius` [m] at `suction` [Pa],
    /// `contact_angle` [rad], `surface_tension` [N/m]. No bridge at contact gives a form with
    /// no bridge at any gap.
    pub fn build<L: crate::SuctionLaw + ?Sized>(
        law: &L,
        radius: f64,
        suction: f64,
        contact_angle: f64,
        surface_tension: f64,
    ) -> Result<Self, CapillaryError> {
        let mut memo: HashMap<u64, Option<SuctionState>> = HashMap::new();
        let mut at = |gap: f64| -> Result<Option<SuctionState>, CapillaryError> {
            if let Some(v) = memo.get(&gap.to_bits()) {
                return Ok(*v);
            }
            let v = law
                .at_suction(radius, gap, suction, contact_angle, surface_tension)?
                .map(|b| SuctionState {
                    force: b.force,
                    volume: b.volume,
                });
            memo.insert(gap.to_bits(), v);
            Ok(v)
        };
        if at(0.0)?.is_none() {
            return Ok(Self {
                max_gap: -1.0,
                force: None,
                volume: None,
            });
        }
        // Bracket the largest gap, then bisect to rounding.
        let (mut yes, mut no) = (0.0, 0.05 * radius);
        while at(no)?.is_some() {
            yes = no;
            no *= 2.0;
            if no > 8.0 * radius {
                return Err(CapillaryError::NoConvergence {
                    solver: "prepared suction bridge",
                    detail: format!("a bridge of suction {suction:e} Pa exists past gap {yes:e} m"),
                });
            }
        }
        for _ in 0..200 {
            let mid = 0.5 * (yes + no);
            if mid <= yes || mid >= no {
                break;
            }
            if at(mid)?.is_some() {
                yes = mid;
            } else {
                no = mid;
            }
        }
        let max_gap = yes;
        if max_gap == 0.0 {
            return Ok(Self {
                max_gap,
                force: None,
                volume: None,
            });
        }
        let mut batch =
            |gaps: &[f64], pick: fn(&SuctionState) -> f64| -> Result<Vec<Option<f64>>, CapillaryError> {
                gaps.iter().map(|&g| Ok(at(g)?.as_ref().map(pick))).collect()
            };
        let force = Interpolant::build(0.0, max_gap, 0.0, 0.0, BUILD_TOLERANCE, |g| batch(g, |s| s.force))?;
        let volume = Interpolant::build(0.0, max_gap, 0.0, 0.0, BUILD_TOLERANCE, |g| {
            batch(g, |s| s.volume)
        })?;
        Ok(Self {
            max_gap,
            force: Some(force),
            volume: Some(volume),
        })
    }

    /// The largest gap with a bridge [m] (negative where there is none even at contact).
    pub fn max_gap(&self) -> f64 {
        self.max_gap
    }

    /// Force and volume at the finite, non-negative `gap` s [m]; `None` where no bridge of
    /// this suction exists (s > s_max).
    #[inline(always)]
    pub fn at(&self, gap: f64) -> Option<SuctionState> {
        if gap > self.max_gap {
            return None;
        }
        match (&self.force, &self.volume) {
            (Some(f), Some(v)) => Some(SuctionState {
                force: f.value(gap),
                volume: v.value(gap),
            }),
            _ => None,
        }
    }
}
