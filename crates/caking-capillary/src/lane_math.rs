//! Four-lane exp and asin(sqrt q) for the prepared tabulated bridge, and sin for the
//! washino bridge's filling angle: vector operations
//! (`wide::f64x4`) in place of libm's scalar calls, each within a few units in the last
//! place of libm's (the tests measure it on dense grids), a lane's result independent of
//! the other lanes'; and whole-number lanes as indices ([`small_indices4`]: the table
//! slice's stencil nodes, an interpolant's pieces).
//!
//! Each is a series on a reduced range, with coefficients that are exact ratios of
//! integers (below 2^53) rounded once:
//! - exp x = 2^k exp r, k = floor(x / ln 2 + 1/2), r = x - k ln 2 (ln 2 split in a high
//!   part with trailing zeros, so k ln2_hi is exact, and a low part, as fdlibm's e_exp.c
//!   does), |r| <= ln 2 / 2; exp r by its Taylor series to r^13 (the first dropped term,
//!   r^14 / 14!, is about 4e-18 of the sum);
//! - asin y, y = sqrt q in [0, 1]: for q <= 1/4, y (1 + q P(q)); above, pi/2 - 2 asin t
//!   with t^2 = (1 - y) / 2 <= 1/4 (asin y = pi/2 - 2 asin sqrt((1 - y) / 2)); P is asin's
//!   Taylor series, asin y / y = sum binom(2n, n) / (4^n (2n + 1)) y^(2n), to n = 21 (the
//!   rest of the series is below 3e-16 of the sum at z = 1/4);
//! - sin x for |x| <= pi/4 (libm's answer beyond): x + x (x^2 S(x^2)), S sin's Taylor
//!   series past x, (-1)^k / (2k + 1)! x^(2k), to k = 8 (the first dropped term,
//!   x^19 / 19!, is below 2e-19 of sin x at pi/4).

use std::f64::consts::{FRAC_PI_2, LOG2_E};
use wide::{f64x4, u64x4, CmpGe, CmpGt, CmpLe, CmpLt};

/// ln 2's high part: its 32 leading bits, so that k ln2_hi is exact for |k| < 2^21.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// ln 2 - LN2_HI.
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
/// 2^52: a double of this magnitude has unit spacing, so adding it to a small integer
/// leaves the integer in the low mantissa bits.
const TWO_TO_52: f64 = 4_503_599_627_370_496.0;
/// Beyond these arguments exp over- or underflows (or is subnormal): libm's answer.
const EXP_LIMITS: (f64, f64) = (-708.0, 709.0);

/// 1 / k!, k = 0..=13.
const EXP_SERIES: [f64; 14] = {
    let mut c = [0.0; 14];
    let mut factorial: u64 = 1;
    let mut k = 0;
    while k < 14 {
        if k > 0 {
            factorial *= k as u64;
        }
        c[k] = 1.0 / factorial as f64;
        k += 1;
    }
    c
};

/// binom(2n, n) / (4^n (2n + 1)), n = 0..=21: asin y / y as a series in y^2.
const ASIN_SERIES: [f64; 22] = {
    let mut c = [0.0; 22];
    let mut binom: u64 = 1; // binom(2n, n)
    let mut n = 0;
    while n < 22 {
        if n > 0 {
            // binom(2n, n) = binom(2n - 2, n - 1) (2n - 1) 2n / n^2, exact in u64.
            let m = n as u64;
            binom = binom * (2 * m - 1) * (2 * m) / (m * m);
        }
        let denominator = (1u64 << (2 * n)) * (2 * n as u64 + 1);
        c[n] = binom as f64 / denominator as f64;
        n += 1;
    }
    c
};

/// [`ASIN_SERIES`] past its first term: (asin y / y - 1) / y^2 as a series in y^2.
const ASIN_TAIL: [f64; 21] = {
    let mut c = [0.0; 21];
    let mut n = 0;
    while n < 21 {
        c[n] = ASIN_SERIES[n + 1];
        n += 1;
    }
    c
};

/// (-1)^k / (2k + 1)!, k = 1..=8: sin's Taylor series past its first term, in x^2.
const SIN_TAIL: [f64; 8] = {
    let mut c = [0.0; 8];
    let mut factorial: u64 = 1;
    let mut k = 1;
    while k <= 8 {
        factorial *= (2 * k as u64) * (2 * k as u64 + 1);
        c[k - 1] = if k % 2 == 1 { -1.0 } else { 1.0 } / factorial as f64;
        k += 1;
    }
    c
};
/// Beyond this |x| sin is libm's (the series is written for the first octant).
const SIN_SERIES_LIMIT: f64 = std::f64::consts::FRAC_PI_4;

/// Sum of c[k] x^k by Estrin's scheme (pairs, then pairs of pairs).
#[inline(always)]
fn estrin<const N: usize>(c: &[f64; N], x: f64x4) -> f64x4 {
    let s = f64x4::splat;
    let mut terms: [f64x4; N] = [s(0.0); N];
    let mut len = N;
    for (k, t) in terms.iter_mut().enumerate() {
        *t = s(c[k]);
    }
    let mut power = x;
    while len > 1 {
        let half = len.div_ceil(2);
        for k in 0..half {
            terms[k] = if 2 * k + 1 < len {
                terms[2 * k] + terms[2 * k + 1] * power
            } else {
                terms[2 * k]
            };
        }
        len = half;
        power = power * power;
    }
    terms[0]
}

/// The lanes of `x`, each a whole number in [0, 2^32), as indices: the low mantissa bits
/// of x + 2^52, which holds such an x exactly. Four conversions in the vector, where `as
/// usize` on each lane is a saturating conversion of a dozen instructions (1.5 % of the
/// tabulated bench REV's instructions under cachegrind). A NaN lane gives 0.
#[inline(always)]
pub fn small_indices4(x: f64x4) -> [usize; 4] {
    let bits: u64x4 = bytemuck::cast(x + f64x4::splat(TWO_TO_52));
    (bits & u64x4::splat(0xffff_ffff)).to_array().map(|b| b as usize)
}

/// exp of each lane.
#[inline(always)]
pub fn exp4(x: f64x4) -> f64x4 {
    let s = f64x4::splat;
    let k = (x * s(LOG2_E) + s(0.5)).floor();
    let r = (x - k * s(LN2_HI)) - k * s(LN2_LO);
    let e = estrin(&EXP_SERIES, r);
    if (x.cmp_ge(s(EXP_LIMITS.0)) & x.cmp_le(s(EXP_LIMITS.1))).all() {
        // 2^k in the vector: k + 1023 + 2^52 holds k + 1023 (in [1, 2046]) in its low
        // mantissa bits, which the shift moves into the exponent field: the bits the
        // scalar f64::from_bits((k + 1023) << 52) below gives.
        let biased: u64x4 = bytemuck::cast(k + s(1023.0 + TWO_TO_52));
        return e * bytemuck::cast::<u64x4, f64x4>(biased << 52);
    }
    let (e, k, x) = (e.to_array(), k.to_array(), x.to_array());
    f64x4::new(std::array::from_fn(|l| {
        if x[l] >= EXP_LIMITS.0 && x[l] <= EXP_LIMITS.1 {
            // 2^k as a double: k is in [-1022, 1023] here.
            e[l] * f64::from_bits(((k[l] as i64 + 1023) as u64) << 52)
        } else {
            x[l].exp()
        }
    }))
}

/// sin of one lane given its series value: the series for 0 < |x| <= pi/4, x itself for a
/// zero (its sign kept) or NaN, libm's sin in the far range (not called for the lanes the
/// washino form leaves unused, whose angle is NaN).
#[inline(always)]
fn sine_of_lane(x: f64, series: f64) -> f64 {
    if x.abs() <= SIN_SERIES_LIMIT {
        if x == 0.0 {
            x
        } else {
            series
        }
    } else if x.is_nan() {
        x
    } else {
        x.sin()
    }
}

/// The series part of [`sin4`].
#[inline(always)]
fn sine_series4(x: f64x4) -> f64x4 {
    let x2 = x * x;
    x + x * (x2 * estrin(&SIN_TAIL, x2))
}

/// sin of each lane: the series for 0 < |x| <= pi/4, libm's sin beyond.
#[inline(always)]
pub fn sin4(x: f64x4) -> f64x4 {
    let series = sine_series4(x).to_array();
    let x = x.to_array();
    f64x4::new(std::array::from_fn(|l| sine_of_lane(x[l], series[l])))
}

/// [`sin4`] of one value: the same bits as its lane.
#[inline(always)]
pub fn sin(x: f64) -> f64 {
    let series = if x.abs() <= SIN_SERIES_LIMIT {
        sine_series4(f64x4::splat(x)).to_array()[0]
    } else {
        f64::NAN
    };
    sine_of_lane(x, series)
}

/// asin(sqrt q) of each lane, q in [0, 1] (NaN elsewhere).
#[inline(always)]
pub fn asin_of_sqrt4(q: f64x4) -> f64x4 {
    let s = f64x4::splat;
    let y = q.sqrt();
    let outside = q.cmp_lt(s(0.0)) | q.cmp_gt(s(1.0));
    let small = q.cmp_le(s(0.25));
    let z = small.blend(q, (s(1.0) - y) * s(0.5));
    let t = small.blend(y, z.sqrt());
    let asin_t = t + t * (z * estrin(&ASIN_TAIL, z));
    let asin_y = small.blend(asin_t, s(FRAC_PI_2) - s(2.0) * asin_t);
    outside.blend(s(f64::NAN), asin_y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lanes(f: impl Fn(f64x4) -> f64x4, x: f64) -> f64 {
        f(f64x4::splat(x)).to_array()[0]
    }

    fn worst_relative(f: impl Fn(f64x4) -> f64x4, libm: impl Fn(f64) -> f64, xs: &[f64]) -> f64 {
        xs.iter()
            .map(|&x| {
                let (got, want) = (lanes(&f, x), libm(x));
                if want == 0.0 {
                    assert_eq!(got, 0.0, "at {x:e}");
                    0.0
                } else {
                    ((got - want) / want).abs()
                }
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_coefficients_are_the_series_ratios() {
        // binom(2n, n) / (4^n (2n + 1)) for n = 1, 2, 3: 1/6, 3/40, 5/112 (asin's series).
        assert_eq!(ASIN_SERIES[..4], [1.0, 1.0 / 6.0, 3.0 / 40.0, 5.0 / 112.0]);
        assert_eq!(EXP_SERIES[..4], [1.0, 1.0, 0.5, 1.0 / 6.0]);
        assert_eq!(EXP_SERIES[13], 1.0 / 6_227_020_800.0);
        assert_eq!(LN2_HI + LN2_LO, std::f64::consts::LN_2);
    }

    #[test]
    fn exp_is_libms_within_a_few_ulps() {
        // The tabulated law's exponents lie in about [-40, 5]; the grid covers more, and
        // the fall-back beyond the limits.
        let mut xs: Vec<f64> = (0..=400_000)
            .map(|k| -60.0 + 70.0 * k as f64 / 400_000.0)
            .collect();
        xs.extend([
            0.0, -0.0, 1e-300, -1e-17, 700.0, -700.0, 709.5, -745.0, -800.0, 800.0,
        ]);
        let worst = worst_relative(exp4, f64::exp, &xs);
        // Within 4 ulps: the series and the final scaling each round a few times.
        assert!(
            worst <= 4.0 * f64::EPSILON,
            "largest relative difference from libm {worst:e}"
        );
        assert!(lanes(exp4, f64::NAN).is_nan());
        assert_eq!(lanes(exp4, f64::INFINITY), f64::INFINITY);
        assert_eq!(lanes(exp4, f64::NEG_INFINITY), 0.0);
    }

    #[test]
    fn asin_of_sqrt_is_libms_within_a_few_ulps() {
        let n = 400_000;
        let mut qs: Vec<f64> = (0..=n).map(|k| k as f64 / n as f64).collect();
        // The ends and the switch between the two forms, and tiny fractions.
        qs.extend([
            0.25,
            0.25 * (1.0 + f64::EPSILON),
            0.25 * (1.0 - f64::EPSILON),
            1.0 - f64::EPSILON,
            1e-300,
            1e-20,
        ]);
        qs.extend((1..200).map(|k| 1.0 - k as f64 * 1e-12));
        let worst = worst_relative(asin_of_sqrt4, |q| q.sqrt().asin(), &qs);
        assert!(
            worst <= 4.0 * f64::EPSILON,
            "largest relative difference from libm {worst:e}"
        );
        assert_eq!(lanes(asin_of_sqrt4, 1.0), FRAC_PI_2);
        for bad in [-1e-300, 1.0 + f64::EPSILON, f64::NAN] {
            assert!(lanes(asin_of_sqrt4, bad).is_nan(), "at {bad:e}");
        }
    }

    #[test]
    fn sin_is_libms_within_a_few_ulps() {
        let n = 400_000;
        let mut xs: Vec<f64> = (0..=n).map(|k| -1.0 + 2.0 * k as f64 / n as f64).collect();
        // The switch to libm, tiny angles, and the fall-back far out.
        let limit = SIN_SERIES_LIMIT;
        xs.extend([
            limit,
            -limit,
            f64::from_bits(limit.to_bits() + 1),
            f64::from_bits(limit.to_bits() - 1),
            1e-300,
            -1e-20,
            0.0,
            -0.0,
            3.0,
            100.0,
        ]);
        let worst = worst_relative(sin4, f64::sin, &xs);
        // Within 2 ulps: the series' terms are small beside x, so x + x (...) rounds once
        // where it matters; libm's own sin is within 1 ulp.
        assert!(
            worst <= 2.0 * f64::EPSILON,
            "largest relative difference from libm {worst:e}"
        );
        assert_eq!(lanes(sin4, -0.0).to_bits(), (-0.0f64).to_bits());
        assert!(lanes(sin4, f64::NAN).is_nan());
        assert!(lanes(sin4, f64::INFINITY).is_nan());
        for &x in &xs {
            assert_eq!(sin(x).to_bits(), lanes(sin4, x).to_bits(), "at {x:e}");
        }
    }

    #[test]
    fn exps_vector_scale_is_the_lane_by_lane_one() {
        // One lane past the limits sends all four through the lane-by-lane scaling; the
        // other three must keep the bits the vector scaling gave them.
        for k in 0..=20_000 {
            let x = -708.0 + 1417.0 * k as f64 / 20_000.0;
            let alone = lanes(exp4, x);
            let beside_far = exp4(f64x4::new([x, 800.0, x, x])).to_array();
            assert_eq!(alone.to_bits(), beside_far[0].to_bits(), "at {x:e}");
            assert_eq!(beside_far[1], f64::INFINITY);
        }
    }

    #[test]
    fn small_indices_are_the_whole_numbers() {
        let whole = [0.0, 1.0, 22.0, 255.0, 65_536.0, 4_294_967_295.0];
        for w in whole.windows(4) {
            let got = small_indices4(f64x4::new([w[0], w[1], w[2], w[3]]));
            assert_eq!(got, [w[0] as usize, w[1] as usize, w[2] as usize, w[3] as usize]);
        }
        assert_eq!(
            small_indices4(f64x4::new([f64::NAN, 3.0, -0.0, 7.0])),
            [0, 3, 0, 7]
        );
    }

    #[test]
    fn the_sine_series_is_the_factorials() {
        // -1/3!, 1/5!, -1/7! and 1/17!.
        assert_eq!(SIN_TAIL[..3], [-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0]);
        assert_eq!(SIN_TAIL[7], 1.0 / 355_687_428_096_000.0);
    }

    #[test]
    fn a_lane_does_not_depend_on_the_others() {
        let q = [0.01, 0.3, 0.9999, 0.25];
        let x = [-30.0, 0.5, 3.7, -1e-9];
        let a = [0.3, -2.0, 1e-8, 0.78];
        let together = (
            asin_of_sqrt4(f64x4::new(q)).to_array(),
            exp4(f64x4::new(x)).to_array(),
            sin4(f64x4::new(a)).to_array(),
        );
        for l in 0..4 {
            assert_eq!(together.0[l].to_bits(), lanes(asin_of_sqrt4, q[l]).to_bits());
            assert_eq!(together.1[l].to_bits(), lanes(exp4, x[l]).to_bits());
            assert_eq!(together.2[l].to_bits(), lanes(sin4, a[l]).to_bits());
        }
    }
}
