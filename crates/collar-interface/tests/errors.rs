//! Bad input gives errors that name the spline and the point, never a panic.

use collar_interface::{
    BeamSpline, InfinitePlate, InterfaceError, MovingLeastSquares, NearestNeighbour, PointSet, RadialBasis, Spline,
};

fn all() -> Vec<Box<dyn Spline>> {
    vec![
        Box::new(InfinitePlate::default()),
        Box::new(RadialBasis::thin_plate()),
        Box::new(RadialBasis::wendland_c2(1.0)),
        Box::new(MovingLeastSquares::nearest(3, 1.5)),
        Box::new(BeamSpline::cubic()),
        Box::new(NearestNeighbour),
    ]
}

#[test]
fn non_finite_coordinates_are_named() {
    let s = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]];
    for spline in all() {
        let mut bad = s;
        bad[2][1] = f64::NAN;
        let e = spline.operator(&bad, &[[0.5, 0.5, 0.0]]).unwrap_err();
        assert_eq!(e, InterfaceError::NonFinite { spline: spline.name(), set: PointSet::Structural, index: 2 });
        let e = spline.operator(&s, &[[0.5, 0.5, 0.0], [0.2, f64::INFINITY, 0.0]]).unwrap_err();
        assert_eq!(e, InterfaceError::NonFinite { spline: spline.name(), set: PointSet::Aerodynamic, index: 1 });
        assert!(e.to_string().contains("aerodynamic point 1"), "{e}");
    }
}

#[test]
fn coincident_and_too_few_points() {
    for spline in all() {
        let e = spline.operator(&[[1.0, 2.0, 3.0]; 5], &[[0.0; 3]]).unwrap_err();
        assert_eq!(e, InterfaceError::Coincident { spline: spline.name(), count: 5 });
        assert_eq!(e.to_string(), format!("{}: all 5 structural points coincide", spline.name()));
    }
    let e = BeamSpline::linear().operator(&[[0.0; 3]], &[]).unwrap_err();
    assert_eq!(e, InterfaceError::TooFewPoints { spline: "beam spline", needed: 2, got: 1 });
    let e = MovingLeastSquares::nearest(4, 1.5).operator(&[[0.0; 3], [1.0, 0.0, 0.0]], &[]).unwrap_err();
    assert!(matches!(e, InterfaceError::TooFewPoints { needed: 4, got: 2, .. }), "{e}");
    let e = RadialBasis::thin_plate().operator(&[[0.0; 3]], &[]).unwrap_err();
    assert!(matches!(e, InterfaceError::TooFewPoints { needed: 2, got: 1, .. }), "{e}");
    let e = NearestNeighbour.operator(&[], &[[0.0; 3]]).unwrap_err();
    assert!(matches!(e, InterfaceError::TooFewPoints { needed: 1, got: 0, .. }), "{e}");
}

#[test]
fn duplicates_segments_supports_and_parameters() {
    let s = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]];
    let e = RadialBasis::thin_plate().operator(&s, &[[0.5; 3]]).unwrap_err();
    assert_eq!(e, InterfaceError::Duplicate { spline: "thin-plate RBF", first: 1, second: 3 });
    // Smoothing makes duplicates harmless.
    assert!(RadialBasis::thin_plate().with_smoothing(1e-6).operator(&s, &[[0.5; 3]]).is_ok());
    let e = BeamSpline::cubic().operator(&[[0.0; 3], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]], &[]).unwrap_err();
    assert_eq!(e, InterfaceError::ZeroSegment { spline: "beam spline", segment: 1, first: 1, second: 2 });
    let far = [[0.5, 0.5, 0.0], [9.0, 0.0, 0.0]];
    for spline in [&RadialBasis::wendland_c2(2.0) as &dyn Spline, &MovingLeastSquares::radius(2.0)] {
        let e = spline.operator(&s[..3], &far).unwrap_err();
        assert!(matches!(e, InterfaceError::OutsideSupport { index: 1, radius: 2.0, .. }), "{e}");
        assert!(e.to_string().contains("aerodynamic point 1 lies outside every support"), "{e}");
    }
    for spline in [
        &RadialBasis::wendland_c2(-1.0) as &dyn Spline,
        &RadialBasis::thin_plate().with_smoothing(f64::NAN),
        &MovingLeastSquares::nearest(0, 1.5),
        &MovingLeastSquares::nearest(4, 0.5),
        &MovingLeastSquares::radius(0.0),
    ] {
        let e = spline.operator(&s[..3], &far).unwrap_err();
        assert!(matches!(e, InterfaceError::Parameter { .. }), "{e}");
    }
}
