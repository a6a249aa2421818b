//! The engine on the box it shares with the packing crate: open and periodic axes run, a
//! walled axis (the packing's meaning of a non-periodic axis) is refused with a message,
//! since the engine's box has no walls of its own (planar walls are separate objects).

use caking_engine::{
    Boundary, Composed, Domain, EngineError, LinearSpringDashpot, NoCapillary, Off, Particles, Settings,
    Simulation, Sphere, Vec3,
};

const R: f64 = 1e-3;

fn simulation(boundary: [Boundary; 3]) -> Result<(), EngineError> {
    let domain = Domain::with_boundary(Vec3::ZERO, Vec3::new(20.0 * R, 20.0 * R, 20.0 * R), boundary)?;
    let sphere = Sphere::at_rest(Vec3::new(10.0 * R, 10.0 * R, 10.0 * R), R, 1000.0);
    let law = Composed {
        normal: LinearSpringDashpot::new(1000.0, 1.0)?,
        tangential: Off,
    };
    let settings = Settings {
        dt: 1e-7,
        skin: None,
        gravity: None,
        damping: None,
        walls: Vec::new(),
        threads: 1,
        energy: false,
    };
    Simulation::new(Particles::new(&[sphere])?, domain, law, NoCapillary, settings).map(|_| ())
}

#[test]
fn walled_axes_are_refused_and_open_or_periodic_ones_run() {
    assert!(simulation([Boundary::Periodic, Boundary::Periodic, Boundary::Open]).is_ok());
    let err = simulation([Boundary::Periodic, Boundary::Periodic, Boundary::Walled]).unwrap_err();
    assert!(err.to_string().contains("domain axis 2 is walled"), "{err}");
}
