//! The frictionless unilateral contact (model.md §4.4): the normal force keeps
//! the contact point on the surface and does no work.

use nalgebra::{UnitQuaternion, Vector3};
use sabotsep_core::dynamics::contact::normal_force;
use sabotsep_core::dynamics::rigid_body::derivative;
use sabotsep_core::dynamics::state::{AttitudeForm, BodyState};
use sabotsep_core::dynamics::MassProperties;
use sabotsep_core::integrate::{self, OdeSystem, Options, RhsError};

fn petal_mass() -> MassProperties {
    // HVP_009's petal (Table 2) in SI.
    let k = 1.355_817_948_331_4;
    MassProperties::new(
        0.045_608,
        3.877387e-5 * k,
        3.928597e-5 * k,
        1.417677e-6 * k,
        8.879214e-7 * k,
    )
    .unwrap()
}

#[test]
fn static_push_balances_the_applied_force() {
    let mp = petal_mass();
    let rest = BodyState {
        position: Vector3::new(0.0, 0.01, 0.0),
        velocity: Vector3::zeros(),
        attitude: UnitQuaternion::identity(),
        h_body: Vector3::zeros(),
    };
    // C straight below the cg: a force toward the surface is carried whole.
    let n = normal_force(
        &mp,
        &rest.h_body,
        &Vector3::new(0.0, -5.0, 0.0),
        &Vector3::zeros(),
        &Vector3::new(0.0, -0.01, 0.0),
        &Vector3::y(),
    );
    assert!((n - 5.0).abs() < 1e-12, "N = {n}");
    // Pulled away from the surface, the contact would have to pull: N < 0.
    let n = normal_force(
        &mp,
        &rest.h_body,
        &Vector3::new(0.0, 5.0, 0.0),
        &Vector3::zeros(),
        &Vector3::new(0.0, -0.01, 0.0),
        &Vector3::y(),
    );
    assert!(n < 0.0);
}

/// A petal pressed onto the plane y = 0 at its aft point by a force, turned
/// by a moment about x, sliding freely; the state carries the work done by
/// the applied loads as a 14th component.
struct Sliding {
    mp: MassProperties,
    c: Vector3<f64>,
    force: Vector3<f64>,
    moment: Vector3<f64>,
}

impl OdeSystem for Sliding {
    fn dim(&self) -> usize {
        14
    }

    fn rhs(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        let f = AttitudeForm::Quaternion;
        let s = BodyState::unpack(f, &y[..13]).map_err(|e| RhsError::new(e.to_string()))?;
        let n_hat = Vector3::y();
        let n = normal_force(
            &self.mp,
            &s.h_body,
            &s.to_body(&self.force),
            &self.moment,
            &self.c,
            &s.to_body(&n_hat),
        );
        assert!(n > 0.0, "the contact must hold in this test, N = {n}");
        let total_f = self.force + n * n_hat;
        let total_m = self.moment + self.c.cross(&s.to_body(&(n * n_hat)));
        derivative(f, &self.mp, &y[..13], &total_f, &total_m, &mut dydt[..13])
            .map_err(|e| RhsError::new(e.to_string()))?;
        let omega = s.omega_body(&self.mp);
        dydt[13] = self.force.dot(&s.velocity) + self.moment.dot(&omega);
        Ok(())
    }
}

#[test]
fn contact_point_stays_on_the_surface_and_does_no_work() {
    let mp = petal_mass();
    let c = Vector3::new(0.0, -0.0077, -0.037);
    let state = BodyState {
        position: -c,
        velocity: Vector3::zeros(),
        attitude: UnitQuaternion::identity(),
        h_body: Vector3::zeros(),
    };
    let mut y = vec![0.0; 14];
    state.pack(AttitudeForm::Quaternion, &mut y[..13]).unwrap();
    let mut sys = Sliding {
        mp,
        c,
        force: Vector3::new(0.0, -20.0, -50.0),
        moment: Vector3::new(-2.0, 0.0, 0.0),
    };
    let tab = integrate::builtin("rkf78").unwrap();
    let opts = Options {
        rtol: 1e-11,
        atol: integrate::Atol::Scalar(1e-13),
        ..Options::default()
    };
    let sol = integrate::solve(&mut sys, &tab, (0.0, 2e-3), &y, &opts).unwrap();
    let end = sol.y_last().unwrap();
    let s = BodyState::unpack(AttitudeForm::Quaternion, &end[..13]).unwrap();
    let contact = s.position + s.to_inertial(&c);
    let pitch = s.pitch();
    assert!(
        pitch > 0.01,
        "the moment must have turned the body: {pitch} rad"
    );
    assert!(
        contact.y.abs() < 1e-9,
        "C left the surface by {} m",
        contact.y
    );
    assert!(contact.z.abs() > 1e-4, "C must have slid: {} m", contact.z);
    let ke = s.kinetic_energy(&mp);
    let work = end[13];
    assert!(
        (ke - work).abs() < 1e-8 * work.abs(),
        "kinetic energy {ke} J against applied work {work} J"
    );
}
