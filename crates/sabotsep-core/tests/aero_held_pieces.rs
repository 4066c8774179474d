//! A held piece's formula continued past its switch (model.md §3.9): the
//! pulse's lines past a breakpoint and the outer surface's Prandtl–Meyer
//! level below α = 0, against closed forms.

use sabotsep_core::aero::flow::{FlowState, Freestream};
use sabotsep_core::aero::leeward::{leeward_levels_on, LeewardPiece};
use sabotsep_core::aero::pitch::Pitch;
use sabotsep_core::aero::underside::UndersidePressure;

fn pulse(start: f64) -> UndersidePressure {
    UndersidePressure::Triangular {
        base: 1.0e4,
        peak: 3.0e4,
        start,
        end: start + 0.02,
    }
}

#[test]
fn on_the_pieces_its_ends_are_on_the_pulse_integral_is_the_clipped_triangle() {
    // Against the midpoint rule on a fine grid, the triangle cut by either end.
    for start in [-0.015, -0.005, 0.0, 0.004, 0.017, 0.025] {
        let p = pulse(start);
        let (s0, s1) = (0.0, 0.03);
        let n = 200_000;
        let ds = (s1 - s0) / n as f64;
        let (mut a, mut b) = (0.0, 0.0);
        for i in 0..n {
            let s = s0 + (i as f64 + 0.5) * ds;
            a += p.pressure_at(s) * ds;
            b += p.pressure_at(s) * s * ds;
        }
        let (ea, eb) = p.moments(s0, s1);
        assert!((ea - a).abs() < 1e-8 * a, "start {start}: {ea} vs {a}");
        assert!(
            (eb - b).abs() < 1e-7 * b.abs(),
            "start {start}: {eb} vs {b}"
        );
    }
}

#[test]
fn a_held_pulse_continues_its_rising_line_past_the_start() {
    // The pulse's start has moved past s0 = 0 by d while s0 is held on the
    // rising line: the whole triangle less the line's (negative) stretch
    // from s0 to the start, area h − d²/(2h) of the unit triangle (h its
    // half-width), times the peak's height above the base.
    let (half, height) = (0.01, 2.0e4);
    for d in [1e-9, 1e-5, 2e-3] {
        let p = pulse(d);
        let (s0, s1) = (0.0, 0.05);
        let whole = p.moments_on(s0, s1, Some((0, 3))).0;
        let held = p.moments_on(s0, s1, Some((1, 3))).0;
        let expected = -height * d * d / (2.0 * half);
        assert!(
            (held - whole - expected).abs() <= 1e-12 * whole.abs() + 1e-9 * expected.abs(),
            "d {d}: {} vs {expected}",
            held - whole
        );
        // The held line read at s0: below the base by the line's slope × d.
        let below = p.pressure_on(s0, Some(1)) - 1.0e4;
        assert!((below + height * d / half).abs() < 1e-9 * height);
    }
}

#[test]
fn a_held_expansion_continues_below_zero_pitch_as_a_compression() {
    // M∞ = 7.6 in air. Held on the Prandtl–Meyer formula at α = −ε, the
    // outer level rises by Ackeret's γ M² ε / √(M² − 1) of p∞ (NACA
    // Report 1135, the small-deflection limit of eqs. 171 and 44), the
    // slope the expansion has at α = +ε; the piece reported stays the
    // pitch's own.
    let free = Freestream {
        pressure: 101_325.0,
        density: 1.225,
        gamma: 1.4,
        speed_of_sound: 340.3,
    };
    let flow = FlowState::new(free, 7.6 * 340.3).unwrap();
    let m2 = flow.mach * flow.mach;
    let slope = free.gamma * m2 / (m2 - 1.0).sqrt();
    for eps in [1e-6, 1e-5] {
        let held =
            leeward_levels_on(&flow, &Pitch::new(-eps), Some(LeewardPiece::Expanding)).unwrap();
        assert_eq!(held.piece, LeewardPiece::Unpitched);
        let rise = (held.outer - free.pressure) / (free.pressure * eps);
        assert!(
            (rise - slope).abs() < 1e-3 * slope,
            "ε {eps}: {rise} vs {slope}"
        );
        let actual = leeward_levels_on(&flow, &Pitch::new(eps), None).unwrap();
        assert_eq!(actual.piece, LeewardPiece::Expanding);
        let fall = (free.pressure - actual.outer) / (free.pressure * eps);
        assert!(
            (fall - slope).abs() < 1e-3 * slope,
            "ε {eps}: {fall} vs {slope}"
        );
        // Held unpitched past α = 0: the level stays p∞.
        let flat =
            leeward_levels_on(&flow, &Pitch::new(eps), Some(LeewardPiece::Unpitched)).unwrap();
        assert_eq!(flat.outer, free.pressure);
    }
}
