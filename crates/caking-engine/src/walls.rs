//! Planar walls: fixed, moving at a prescribed velocity, or servo-controlled to a target
//! force (the step moves them and sums their reactions, `crate::sim`).

use crate::error::{require_non_negative, require_positive, EngineError};
use crate::vec3::Vec3;

/// A planar wall: the half-space (x - point) . normal < 0 is solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wall {
    /// A point of the plane [m].
    pub point: Vec3,
    /// Unit normal pointing into the domain.
    pub normal: Vec3,
    /// Prescribed velocity [m/s] (zero: fixed); for a servo wall, its current velocity.
    pub velocity: Vec3,
    /// Servo control, if the wall seeks a target force.
    pub servo: Option<Servo>,
}

/// A servo-controlled wall: each step its normal velocity is set to
/// v = clamp(gain (F_target - F), -max_speed, max_speed) along its normal, F the
/// compressive force the particles exert on it (the usual DEM stress servo, e.g. YADE's
/// `TriaxialStressController` in its simplest form).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    /// Target compressive force [N] (a target stress times the wall's area).
    pub target_force: f64,
    /// Gain [m/(s N)].
    pub gain: f64,
    /// Speed limit [m/s].
    pub max_speed: f64,
}

impl Wall {
    /// A validated wall (the normal is normalised).
    pub fn new(point: Vec3, normal: Vec3, velocity: Vec3) -> Result<Self, EngineError> {
        let n = normal.norm();
        if !(n.is_finite() && n > 0.0 && point.is_finite() && velocity.is_finite()) {
            return Err(EngineError::InvalidSetup(format!(
                "wall: point {point:?}, normal {normal:?} and velocity {velocity:?} must be finite, normal non-zero"
            )));
        }
        Ok(Wall {
            point,
            normal: normal / n,
            velocity,
            servo: None,
        })
    }

    /// A servo wall starting at rest (see [`Servo`]).
    pub fn servo(point: Vec3, normal: Vec3, servo: Servo) -> Result<Self, EngineError> {
        require_non_negative("wall.target_force", servo.target_force)?;
        require_positive("wall.gain", servo.gain)?;
        require_positive("wall.max_speed", servo.max_speed)?;
        Ok(Wall {
            servo: Some(servo),
            ..Wall::new(point, normal, Vec3::ZERO)?
        })
    }
}
