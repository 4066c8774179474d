//! The Newtonian load of free flight on held shadowing pieces (model.md
//! §3.9): on its own pieces the held load is the load, for winds over the
//! whole sphere. Past a switch (the held arcs against quadrature, and the
//! pieces `holds_across` refuses) is the unit test
//! `a_held_arc_is_its_pieces_integral_continued_past_the_switch` in
//! `aero/newtonian.rs`, which reaches the arcs' private pieces.

use nalgebra::Vector3;
use sabotsep_core::sim::problem::Problem;
use std::f64::consts::PI;

fn problem() -> Problem {
    Problem::from_json(include_str!("data/hvp_015_asymmetric_sample.json")).expect("problem")
}

/// Winds over the whole sphere of directions, at the flight's speeds.
fn winds(count: usize) -> impl Iterator<Item = Vector3<f64>> {
    (0..count).map(move |i| {
        // A Fibonacci sphere: directions spread evenly.
        let golden = PI * (3.0 - 5f64.sqrt());
        let z = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
        let rho = (1.0 - z * z).sqrt();
        let phi = golden * i as f64;
        (1200.0 + 400.0 * (i % 7) as f64) * Vector3::new(rho * phi.cos(), rho * phi.sin(), z)
    })
}

#[test]
fn on_its_own_pieces_the_held_load_is_the_load() {
    let p = problem();
    let (s, rho) = (&p.free_surfaces, p.flow.free.density);
    for wind in winds(20_000) {
        let token = s.branch(p.newtonian, rho, &wind).unwrap();
        let actual = s.load(p.newtonian, rho, &wind, None).unwrap();
        let held = s.load(p.newtonian, rho, &wind, Some(token)).unwrap();
        let scale = actual.force.norm() + 1e-300;
        assert!(
            (held.force - actual.force).norm() <= 1e-12 * scale,
            "wind {wind:?} token {token:x}: {:?} vs {:?}",
            held.force,
            actual.force
        );
        let mscale = actual.moment.norm() + 1e-300;
        assert!((held.moment - actual.moment).norm() <= 1e-12 * mscale);
    }
}
