//! Four bridges of one prepared form at once ([`Prepared::force4`]): the washino form, the
//! interpolants (toroidal, exact Young-Laplace) and the tabulated law's slice in vector
//! operations (`wide::f64x4`), each lane with the bits [`Prepared::force`] gives at its gap.
//!
//! A lane does the scalar evaluation's operations in its order; the vector add, multiply,
//! divide and square root round as the scalar ones do (IEEE 754, no fused multiply-add),
//! the washino sine and the table's asin and exp are [`crate::lane_math`]'s four-lane
//! ones in both, and each branch of the scalar code is taken lane by lane on the vector
//! results.

use super::{Form, Interpolant, Prepared, DEGREE};
use crate::closed_form::WashinoBridge;
use wide::{f64x4, CmpGt, CmpLt};

/// The number of bridges [`Prepared::force4`] evaluates at once.
pub const LANES: usize = 4;

impl Prepared {
    /// [`Prepared::force`] at four finite, non-negative gaps [m], one per lane (0 for a lane
    /// whose answer is not wanted: the cheapest to evaluate), where the
    /// form has a vector evaluation (washino, an interpolant, a table slice, zero); `None` where it has
    /// none (the caller evaluates lane by lane). A lane's answer is `None` once its bridge
    /// has ruptured, as [`Prepared::force`]'s.
    #[inline(always)]
    pub fn force4(&self, gap: [f64; LANES]) -> Option<[Option<f64>; LANES]> {
        // Four bridges of touching spheres (their gaps +0.0 exactly; in a settled REV four
        // in ten groups): the kept answer at contact, the same bits as the form's.
        if gap.iter().all(|g| g.to_bits() == 0) {
            return Some([self.at_contact; LANES]);
        }
        let rupture = self.rupture_gap;
        match &self.form {
            Form::Zero => Some(gap.map(|s| (s <= rupture).then_some(0.0))),
            Form::Washino { bridge, bound } => {
                let f = washino4(bridge, gap);
                Some(std::array::from_fn(|l| {
                    // The rules of `closed_form::checked` (which include `force`'s own test).
                    if gap[l] >= rupture || rupture.is_nan() {
                        return None;
                    }
                    Some(if f[l] > 0.0 && f[l] <= *bound { f[l] } else { 0.0 })
                }))
            }
            Form::Interpolated(i) => {
                let v = interpolated4(i, gap);
                Some(std::array::from_fn(|l| {
                    (gap[l] <= rupture).then(|| if gap[l] < i.lower() { 0.0 } else { v[l] })
                }))
            }
            Form::Table(t) => {
                let f = t.force4(gap);
                // `Prepared::force`'s test of the rupture gap, then the table's own.
                Some(std::array::from_fn(
                    |l| if gap[l] > rupture { None } else { f[l] },
                ))
            }
            _ => None,
        }
    }
}

/// [`WashinoBridge::force`] at four gaps: the vector form where the gap is positive and the
/// prefactor finite, the scalar one in the lanes where it is not (contact, or a gap so
/// small that the prefactor overflows).
#[inline(always)]
fn washino4(bridge: &WashinoBridge, gap: [f64; LANES]) -> [f64; LANES] {
    let s = f64x4::splat;
    let g = f64x4::new(gap);
    let prefactor = s(-1.0) + (s(1.0) + s(bridge.two_volume) / (s(bridge.pi_r_eff) * g * g)).sqrt();
    let d_sp_sp = s(0.5) * g * prefactor;
    let ratio = g / (s(2.0) * d_sp_sp);
    let alpha = (g / s(bridge.r_eff) * prefactor).sqrt();
    // A gap of 0 stands for a lane without a bridge (its angle is NaN, and `sin4` passes
    // it through); it takes the touching value below.
    let kept: [bool; LANES] = std::array::from_fn(|l| gap[l] > 0.0);
    let sin_alpha = crate::lane_math::sin4(alpha);
    let sin_alpha_theta = if bridge.contact_angle == 0.0 {
        sin_alpha
    } else {
        crate::lane_math::sin4(alpha + s(bridge.contact_angle))
    };
    let value = s(bridge.scale) * (s(bridge.cos_theta) / (s(1.0) + ratio) + sin_alpha * sin_alpha_theta);
    let (value, prefactor) = (value.to_array(), prefactor.to_array());
    std::array::from_fn(|l| {
        if kept[l] && prefactor[l].is_finite() {
            value[l]
        } else {
            bridge.force(gap[l])
        }
    })
}

/// [`Interpolant::value`] at four gaps.
#[inline(always)]
fn interpolated4(i: &Interpolant, gap: [f64; LANES]) -> [f64; LANES] {
    let s = f64x4::splat;
    let g = f64x4::new(gap);
    let x = (s(i.hi) - g) * s(i.inv_width);
    // f64::clamp(x, 0, 1): below 0 gives 0, above 1 gives 1, NaN stays NaN.
    let x = x.cmp_lt(s(0.0)).blend(s(0.0), x);
    let x = x.cmp_gt(s(1.0)).blend(s(1.0), x);
    let t = x.sqrt() * s(i.pieces as f64);
    // The piece, min(floor(t), pieces - 1), in the vector (fast_min answers pieces - 1 for
    // a NaN lane, whose value stays NaN).
    let piece_at = t.floor().fast_min(s((i.pieces - 1) as f64));
    let piece = crate::lane_math::small_indices4(piece_at);
    let u = s(2.0) * (t - piece_at) - s(1.0);
    // A piece's coefficients as a fixed-size row: one bounds check, none per coefficient.
    let row = |p: usize| -> &[f64; DEGREE + 1] {
        i.coefficients[p * (DEGREE + 1)..]
            .first_chunk()
            .expect("every piece has DEGREE + 1 coefficients")
    };
    // Four lanes on one piece (most groups of a REV: its bridges near contact share the
    // last piece) read the row once and broadcast each coefficient; the same values as a
    // gather, so the same bits.
    if piece.iter().all(|&p| p == piece[0]) {
        let shared = row(piece[0]);
        return estrin(|k| s(shared[k]), u, g, i);
    }
    let rows: [&[f64; DEGREE + 1]; LANES] = piece.map(row);
    estrin(|k| f64x4::new(rows.map(|row| row[k])), u, g, i)
}

/// [`Interpolant::scaled`]'s Estrin scheme on the lanes' coefficients `c(k)` at local
/// coordinates `u`, divided by the decay factor at the gaps `g`, lane by lane.
#[inline(always)]
fn estrin(c: impl Fn(usize) -> f64x4, u: f64x4, g: f64x4, i: &Interpolant) -> [f64; LANES] {
    let s = f64x4::splat;
    let u2 = u * u;
    let u4 = u2 * u2;
    let u8 = u4 * u4;
    let q0 = (c(0) + c(1) * u) + (c(2) + c(3) * u) * u2;
    let q1 = (c(4) + c(5) * u) + (c(6) + c(7) * u) * u2;
    let q2 = (c(8) + c(9) * u) + (c(10) + c(11) * u) * u2;
    let scaled = (q0 + q1 * u4) + (q2 + c(12) * u4) * u8;
    let decay = s(1.0) + g * (s(i.c1) + s(i.c2) * g);
    (scaled * (s(1.0) / decay)).to_array()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::{AnyLaw, BridgeLaw, LawKind};
    use crate::prepared::BridgeSpec;
    use rstest::rstest;

    const R: f64 = 2.285e-6;

    /// Gaps across a bridge's whole range: contact, tiny gaps, the middle, within 1e-9 of
    /// rupture, at it and beyond.
    fn gaps(rupture: f64) -> Vec<f64> {
        let mut g = vec![
            0.0,
            1e-300,
            1e-18,
            1e-12,
            rupture * (1.0 - 1e-9),
            rupture,
            rupture * 1.01,
        ];
        g.extend((1..40).map(|k| rupture * k as f64 / 40.0));
        g
    }

    /// Every lane of `force4` answers what `force` answers at its gap, to the bit, for the
    /// forms that have a vector evaluation (the others answer `None`).
    #[rstest]
    fn four_bridges_at_once_have_the_bits_of_one_at_a_time(
        #[values("washino", "toroidal", "young-laplace")] law: &str,
        #[values(1e-5, 2.56e-3, 0.1)] volume_star: f64,
        #[values(0.0, 0.35)] contact_angle: f64,
    ) {
        four_lanes_match_one_at_a_time(law, volume_star, contact_angle);
    }

    /// The tabulated law within its table's range (V / (4/3 pi R_eff^3) from 1e-5 to 0.1,
    /// contact angle to 60 deg; R_eff = 1.048 R here).
    #[rstest]
    fn four_table_lanes_have_the_bits_of_one_at_a_time(
        #[values(1e-4, 2.56e-3, 0.4)] volume_star: f64,
        #[values(0.0, 0.35, 1.0)] contact_angle: f64,
    ) {
        four_lanes_match_one_at_a_time("tabulated", volume_star, contact_angle);
    }

    /// The fixed inputs of a bridge of radii R and 1.1 R, volume `volume_star` R^3.
    fn spec(volume_star: f64, contact_angle: f64) -> BridgeSpec {
        BridgeSpec {
            radius1: R,
            radius2: 1.1 * R,
            volume: volume_star * R * R * R,
            contact_angle,
            surface_tension: 0.072,
        }
    }

    /// [`Prepared::force4`] against [`Prepared::force`] lane by lane, bit for bit, for
    /// [`spec`]'s bridge.
    fn four_lanes_match_one_at_a_time(law: &str, volume_star: f64, contact_angle: f64) {
        let kind: LawKind = law.parse().unwrap();
        let prepared = AnyLaw::new(kind)
            .prepare(&spec(volume_star, contact_angle))
            .unwrap();
        let g = gaps(prepared.rupture_gap().min(R));
        // Groups of consecutive gaps (lanes on one piece of an interpolant or on two), and
        // four lanes at each gap (one piece).
        let mixed = g.chunks_exact(LANES).map(|group| group.try_into().unwrap());
        for four in mixed.chain(g.iter().map(|&s| [s; LANES])) {
            let got = prepared.force4(four).expect("a form with a vector evaluation");
            for l in 0..LANES {
                let want = prepared.force(four[l]);
                assert_eq!(
                    got[l].map(f64::to_bits),
                    want.map(f64::to_bits),
                    "gap {:e} m",
                    four[l]
                );
            }
        }
    }

    /// The answer kept for gap +0.0 is the one the form computes there, for every law and
    /// for a form whose contact value a peer's rule replaces; -0.0 and the smallest gap
    /// take the form's computation; four lanes at +0.0 answer it too.
    #[rstest]
    fn the_kept_contact_answer_is_the_forms_own(
        #[values(1e-4, 2.56e-3)] volume_star: f64,
        #[values(0.0, 0.35)] contact_angle: f64,
        #[values(false, true)] replaced: bool,
    ) {
        for kind in LawKind::ALL {
            kept_contact_answer(kind, volume_star, contact_angle, replaced);
        }
    }

    fn kept_contact_answer(kind: LawKind, volume_star: f64, contact_angle: f64, replaced: bool) {
        let mut prepared = AnyLaw::new(kind)
            .prepare(&spec(volume_star, contact_angle))
            .unwrap();
        if replaced {
            prepared = prepared.with_contact_force(1.25e-7);
        }
        let computed = prepared.evaluated(0.0);
        assert!(computed.is_some(), "{kind}: a bridge at contact has a force");
        assert_eq!(
            prepared.force(0.0).map(f64::to_bits),
            computed.map(f64::to_bits),
            "{kind}"
        );
        assert_eq!(
            prepared
                .force4([0.0; LANES])
                .unwrap()
                .map(|f| f.map(f64::to_bits)),
            [computed.map(f64::to_bits); LANES]
        );
        for gap in [-0.0, f64::from_bits(1)] {
            assert_eq!(
                prepared.force(gap).map(f64::to_bits),
                prepared.evaluated(gap).map(f64::to_bits)
            );
        }
        if replaced {
            assert_eq!(prepared.force(0.0), Some(1.25e-7));
        }
    }
}
