//! Particle-size distributions: monosized, uniform and truncated log-normal radii.
//!
//! Text form (the `--psd` option of `caking pack`), radii in metres:
//!
//! - `mono:R`: every radius `R`;
//! - `uniform:MIN,MAX`: radius uniform in `[MIN, MAX]`;
//! - `lognormal:MEDIAN,SIGMA`: `ln r` normal with mean `ln MEDIAN` and standard deviation
//!   `SIGMA` (dimensionless), truncated at three standard deviations (`r` within
//!   `MEDIAN exp(+-3 SIGMA)`) by rejection, so that no single huge sphere sets the cell size.
//!
//! The ratio of the largest to the smallest possible radius is limited to
//! [`MAX_SIZE_RATIO`], which keeps the cell list efficient.

use std::fmt;
use std::str::FromStr;

use rand_chacha::rand_core::RngCore;

use crate::PackingError;

/// Largest allowed ratio of the largest to the smallest possible radius.
pub const MAX_SIZE_RATIO: f64 = 20.0;

/// Truncation of the log-normal distribution, in standard deviations of `ln r`.
const LOGNORMAL_TRUNCATION: f64 = 3.0;

/// A distribution of sphere radii [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SizeDistribution {
    /// Every sphere has the same radius.
    Mono {
        /// Radius [m].
        radius: f64,
    },
    /// Radius uniform in `[min, max]`.
    Uniform {
        /// Smallest radius [m].
        min: f64,
        /// Largest radius [m].
        max: f64,
    },
    /// `ln r` normal with mean `ln median` and standard deviation `sigma`, truncated at
    /// `+-3 sigma`.
    LogNormal {
        /// Median radius [m].
        median: f64,
        /// Standard deviation of `ln r` [-].
        sigma: f64,
    },
}

/// The radii a sphere may have [m]: from a picometre (below any particle) to a kilometre
/// (beyond any granular sample), so that a mistyped exponent is refused before it makes a
/// box or a volume overflow.
pub const RADIUS_RANGE: (f64, f64) = (1e-12, 1e3);

impl SizeDistribution {
    /// Checks every parameter: finite, within [`RADIUS_RANGE`], ordered and within
    /// [`MAX_SIZE_RATIO`].
    pub fn validate(&self) -> Result<(), PackingError> {
        let positive = |name: &'static str, v: f64| {
            if v.is_finite() && (RADIUS_RANGE.0..=RADIUS_RANGE.1).contains(&v) {
                Ok(())
            } else {
                Err(PackingError::invalid(
                    name,
                    format!("{v:e}"),
                    format!(
                        "a radius must be from {:e} to {:e} m",
                        RADIUS_RANGE.0, RADIUS_RANGE.1
                    ),
                ))
            }
        };
        match *self {
            SizeDistribution::Mono { radius } => positive("radius", radius),
            SizeDistribution::Uniform { min, max } => {
                positive("psd min radius", min)?;
                positive("psd max radius", max)?;
                if max < min {
                    return Err(PackingError::invalid(
                        "psd max radius",
                        format!("{max:e}"),
                        format!("must be >= min {min:e}"),
                    ));
                }
                if max / min > MAX_SIZE_RATIO {
                    return Err(PackingError::invalid(
                        "psd max/min",
                        max / min,
                        format!("the size ratio must be at most {MAX_SIZE_RATIO}"),
                    ));
                }
                Ok(())
            }
            SizeDistribution::LogNormal { median, sigma } => {
                positive("psd median radius", median)?;
                let limit = MAX_SIZE_RATIO.ln() / (2.0 * LOGNORMAL_TRUNCATION);
                if !(sigma.is_finite() && (0.0..=limit).contains(&sigma)) {
                    return Err(PackingError::invalid(
                        "psd sigma",
                        sigma,
                        format!(
                            "sigma (standard deviation of ln r) must be in [0, {limit:.4}] \
                             (size ratio at most {MAX_SIZE_RATIO} over +-3 sigma)"
                        ),
                    ));
                }
                Ok(())
            }
        }
    }

    /// Largest radius the distribution can produce [m].
    pub fn max_radius(&self) -> f64 {
        match *self {
            SizeDistribution::Mono { radius } => radius,
            SizeDistribution::Uniform { max, .. } => max,
            SizeDistribution::LogNormal { median, sigma } => median * (LOGNORMAL_TRUNCATION * sigma).exp(),
        }
    }

    /// Draws one radius [m].
    pub(crate) fn sample(&self, rng: &mut impl RngCore) -> f64 {
        match *self {
            SizeDistribution::Mono { radius } => radius,
            SizeDistribution::Uniform { min, max } => min + (max - min) * unit(rng),
            SizeDistribution::LogNormal { median, sigma } => loop {
                let z = standard_normal(rng);
                if z.abs() <= LOGNORMAL_TRUNCATION {
                    break median * (sigma * z).exp();
                }
            },
        }
    }
}

impl fmt::Display for SizeDistribution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SizeDistribution::Mono { radius } => write!(f, "mono:{radius:e}"),
            SizeDistribution::Uniform { min, max } => write!(f, "uniform:{min:e},{max:e}"),
            SizeDistribution::LogNormal { median, sigma } => write!(f, "lognormal:{median:e},{sigma}"),
        }
    }
}

impl FromStr for SizeDistribution {
    type Err = PackingError;

    /// Parses `mono:R`, `uniform:MIN,MAX` or `lognormal:MEDIAN,SIGMA` and validates it.
    fn from_str(text: &str) -> Result<Self, PackingError> {
        let bad = |reason: &str| PackingError::InvalidDistribution {
            text: text.to_string(),
            reason: reason.to_string(),
        };
        let (kind, rest) = text.split_once(':').ok_or_else(|| {
            bad("expected KIND:PARAMETERS, e.g. lognormal:2.285e-6,0.2 or uniform:2e-6,3e-6")
        })?;
        let values: Vec<f64> = rest
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| bad(&format!("a parameter is not a number ({e})")))?;
        let dist = match (kind.trim(), values.as_slice()) {
            ("mono", [r]) => SizeDistribution::Mono { radius: *r },
            ("uniform", [min, max]) => SizeDistribution::Uniform { min: *min, max: *max },
            ("lognormal", [median, sigma]) => SizeDistribution::LogNormal {
                median: *median,
                sigma: *sigma,
            },
            ("mono", _) => return Err(bad("mono takes one radius: mono:R")),
            ("uniform", _) => return Err(bad("uniform takes two radii: uniform:MIN,MAX")),
            ("lognormal", _) => {
                return Err(bad(
                    "lognormal takes the median radius and sigma: lognormal:MEDIAN,SIGMA",
                ))
            }
            _ => return Err(bad("unknown kind; use mono, uniform or lognormal")),
        };
        dist.validate()?;
        Ok(dist)
    }
}

/// A uniform number in `[0, 1)` from the top 53 bits of one 64-bit draw.
#[inline]
pub(crate) fn unit(rng: &mut impl RngCore) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A standard normal number by the Box-Muller transform (one of the pair is used).
fn standard_normal(rng: &mut impl RngCore) -> f64 {
    // 1 - unit is in (0, 1], so the logarithm is finite.
    let u1 = 1.0 - unit(rng);
    let u2 = unit(rng);
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}
