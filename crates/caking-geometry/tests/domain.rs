//! The minimum image and the wrapping, pinned on the cases where the two boxes that came
//! before this crate disagreed: a separation of exactly L/2, points one or more periods
//! outside, negative coordinates, and the boundary kinds.

use caking_geometry::{Boundary, Domain, GeometryError, Vec3};
use rstest::rstest;

/// A box from -1 to 3 on every axis (L = 4), periodic along x only, open along y.
fn box_x_periodic() -> Domain {
    Domain::new(
        Vec3::new(-1.0, -1.0, -1.0),
        Vec3::new(3.0, 3.0, 3.0),
        [true, false, false],
    )
    .unwrap()
}

/// The image along x of a separation `dx`.
fn image_x(dx: f64) -> f64 {
    box_x_periodic().min_image(Vec3::new(dx, 0.0, 0.0)).x
}

/// Exactly representable separations along a periodic axis of length 4, with the image
/// worked out by hand: the nearest of dx + 4k, and dx itself at a tie. A separation of
/// exactly L/2 keeps its sign (the box that rounded dx / L turned +2 into -2, breaking
/// "an already minimal separation is unchanged"); one period and more outside fold back
/// exactly (the box that folded once gave 5 for dx = 9).
#[rstest]
#[case(0.0, 0.0)]
#[case(1.5, 1.5)]
#[case(2.0, 2.0)]
#[case(-2.0, -2.0)]
#[case(2.5, -1.5)]
#[case(-2.5, 1.5)]
#[case(4.0, 0.0)]
#[case(5.0, 1.0)]
#[case(6.0, 2.0)]
#[case(-6.0, -2.0)]
#[case(7.0, -1.0)]
#[case(9.0, 1.0)]
#[case(10.0, 2.0)]
#[case(-10.0, -2.0)]
#[case(-13.0, -1.0)]
#[case(4.0e6 + 1.0, 1.0)]
fn minimum_image_along_a_periodic_axis(#[case] dx: f64, #[case] expected: f64) {
    assert_eq!(image_x(dx), expected, "dx = {dx}");
}

/// The image is antisymmetric bit for bit (the pair force of i on j and of j on i use
/// opposite vectors), within half a period, and a whole number of periods from the input
/// (exact: the differences below are exact for these magnitudes).
#[test]
fn minimum_image_is_antisymmetric_within_half_a_period_and_exact() {
    let l = 4.0;
    let mut dx = -37.0;
    while dx <= 37.0 {
        let image = image_x(dx);
        assert_eq!(image_x(-dx).to_bits(), (-image).to_bits(), "dx = {dx}");
        assert!(image.abs() <= 0.5 * l, "dx = {dx}: image {image}");
        let periods = (dx - image) / l;
        assert_eq!(periods, periods.round(), "dx = {dx}: image {image}");
        dx += 0.0625 + 1.0 / 1024.0;
    }
}

/// Separations of points with negative coordinates: -0.9 and 2.9 (inside [-1, 3)) are 0.2
/// apart through the face at x = -1; the fold adds exactly one period to the difference.
#[test]
fn separations_of_negative_coordinates_go_through_the_face() {
    let d = box_x_periodic().separation([2.9, 0.0, 0.0], [-0.9, 0.0, 0.0]);
    assert_eq!(d[0], (-0.9 - 2.9) + 4.0);
    assert!((d[0] - 0.2).abs() < 1e-15);
    let back = box_x_periodic().separation([-0.9, 0.0, 0.0], [2.9, 0.0, 0.0]);
    assert_eq!(back[0].to_bits(), (-d[0]).to_bits());
}

/// Open and walled axes leave separations and positions alone, however large.
#[rstest]
#[case(Boundary::Open)]
#[case(Boundary::Walled)]
fn non_periodic_axes_are_untouched(#[case] other: Boundary) {
    let d = Domain::cube(4.0, [Boundary::Periodic, other, other]).unwrap();
    let v = Vec3::new(3.0, 3.0, -9.0);
    assert_eq!(d.min_image(v), Vec3::new(-1.0, 3.0, -9.0));
    assert_eq!(d.wrap(Vec3::new(-1.0, 7.0, -9.0)), Vec3::new(3.0, 7.0, -9.0));
    assert_eq!(d.periodic(), [true, false, false]);
}

/// Wrapping lands in [min, max): unchanged inside, moved by whole periods outside (one
/// and several periods, below and above, negative coordinates), and onto `min` where
/// rounding would put a point just below `min` onto `max`.
#[rstest]
#[case(-1.0, -1.0)]
#[case(2.5, 2.5)]
#[case(3.0, -1.0)]
#[case(3.5, -0.5)]
#[case(-1.5, 2.5)]
#[case(11.0, -1.0)]
#[case(-9.5, 2.5)]
#[case(f64::from_bits((-1.0f64).to_bits() + 1), -1.0)]
fn wrap_lands_in_the_half_open_box(#[case] x: f64, #[case] expected: f64) {
    let w = box_x_periodic().wrap(Vec3::new(x, 0.0, 0.0)).x;
    assert_eq!(w, expected, "x = {x}");
    assert!((-1.0..3.0).contains(&w));
}

/// A point one ulp below a box starting at 0.1: x + L rounds above max, so it lands on min.
#[test]
fn wrap_never_returns_max() {
    let d = Domain::new(Vec3::new(0.1, 0.1, 0.1), Vec3::new(0.3, 0.3, 0.3), [true; 3]).unwrap();
    let below = f64::from_bits(0.1f64.to_bits() - 1);
    let w = d.wrap(Vec3::new(below, below, below));
    assert!(w.x >= 0.1 && w.x < 0.3, "{w:?}");
}

/// Bad corners are errors naming the axis and the value.
#[test]
fn bad_boxes_are_errors_that_name_the_value() {
    let err = Domain::new(Vec3::ZERO, Vec3::new(1.0, f64::NAN, 1.0), [true; 3]).unwrap_err();
    assert!(
        matches!(
            err,
            GeometryError::NotFinite {
                corner: "max",
                axis: 1,
                ..
            }
        ),
        "{err}"
    );
    assert_eq!(err.to_string(), "domain.max[1] = NaN must be finite");
    let err = Domain::cube(-2.0, [Boundary::Walled; 3]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "domain.max[0] = -2 must be greater than domain.min[0] = 0"
    );
}

/// A periodic axis must hold twice the range; open and walled axes need not.
#[test]
fn axis_too_short_only_counts_periodic_axes() {
    let d = Domain::cube(4.0, [Boundary::Walled, Boundary::Periodic, Boundary::Open]).unwrap();
    assert_eq!(d.axis_too_short(1.9), None);
    assert_eq!(d.axis_too_short(2.0), Some(1));
}
