//! Gas relations against published tables (γ = 1.4 unless stated).
//!
//! Sources:
//! - [1135] NACA Report 1135, "Equations, tables, and charts for compressible
//!   flow" (Ames Research Staff, 1953).
//! - [AEDB] Aeronautical Engineer Data Book, Appendix 4, Tables A4.1
//!   (subsonic) and A4.2 (supersonic isentropic flow, γ = 7/5).
//! - [CFT] Compressible flow tables for an ideal gas with k = 1.4, Table A.1
//!   (textbook appendix N).
//! - [SYD] "Aerodynamics for students" compressible flow tables, Part 4:
//!   oblique shock waves, γ = 7/5 (University of Sydney).

use sabotsep_core::gas::*;

const G: f64 = 1.4;

fn close(got: f64, want: f64, rel: f64, what: &str) {
    assert!(
        ((got - want) / want).abs() <= rel,
        "{what}: got {got}, table {want} (rel tol {rel})"
    );
}

#[test]
fn normal_shock_rows_nacar1135() {
    // [1135] Table II rows: M1, M2, p2/p1, ρ2/ρ1, T2/T1, p02/p01.
    let rows = [
        (1.5, 0.70109, 2.4583, 1.8621, 1.3202, 0.92978),
        (2.0, 0.57735, 4.5000, 2.6667, 1.6875, 0.72087),
        (3.0, 0.47519, 10.333, 3.8571, 2.6790, 0.32834),
    ];
    for (m, m2, p, r, t, p0) in rows {
        let s = normal_shock(m, G).unwrap();
        close(s.mach2, m2, 2e-5, "M2");
        close(s.p2_p1, p, 5e-5, "p2/p1");
        close(s.rho2_rho1, r, 5e-5, "rho2/rho1");
        close(s.t2_t1, t, 5e-5, "T2/T1");
        close(s.p02_p01, p0, 2e-5, "p02/p01");
    }
}

#[test]
fn pitot_rows() {
    // [1135]: p02/p1 at M = 5 is 32.653; at M = 2, 5.6404.
    close(
        pitot_pressure_ratio(5.0, G).unwrap(),
        32.653,
        2e-5,
        "pitot M=5",
    );
    close(
        pitot_pressure_ratio(2.0, G).unwrap(),
        5.6404,
        2e-5,
        "pitot M=2",
    );
}

#[test]
fn prandtl_meyer_rows() {
    // [1135] Table II, ν in degrees.
    for (m, nu_deg) in [(1.5, 11.905), (2.0, 26.380), (3.0, 49.757), (5.0, 76.920)] {
        close(
            prandtl_meyer(m, G).unwrap().to_degrees(),
            nu_deg,
            5e-5,
            "nu",
        );
    }
    close(
        prandtl_meyer_max(G).unwrap().to_degrees(),
        130.454,
        5e-6,
        "nu_max",
    );
}

#[test]
fn oblique_shock_rows() {
    // [1135] Chart/tables: M = 3, θ = 20°: β = 37.764°, p2/p1 = 3.7713.
    let s = oblique_shock(3.0, 20f64.to_radians(), G, ShockBranch::Weak).unwrap();
    close(s.beta.to_degrees(), 37.764, 2e-5, "beta M=3 th=20");
    close(s.jump.p2_p1, 3.7713, 5e-5, "p2/p1 M=3 th=20");
    // [SYD] weak solutions: (M1, θ°, β°, M2, p2/p1). Its row M = 1.25,
    // θ = 5° (β = 66.59°) is left out: 0.3° from θ_max, β is ill-conditioned
    // there and the printed β maps back to θ = 5.012°.
    for (m, th, beta, m2, p) in [
        (1.20, 3.0_f64, 64.34, 1.056, 1.198),
        (1.30, 3.0, 55.32, 1.184, 1.167),
        (1.30, 5.0, 59.96, 1.090, 1.311),
        (1.35, 4.0, 53.97, 1.199, 1.224),
    ] {
        let s = oblique_shock(m, th.to_radians(), G, ShockBranch::Weak).unwrap();
        close(s.beta.to_degrees(), beta, 1e-4, "beta");
        close(s.jump.mach2, m2, 1e-3, "M2");
        close(s.jump.p2_p1, p, 1e-3, "p2/p1");
    }
}

#[test]
fn max_deflection_rows() {
    // [1135] Chart 2: θ_max(2) = 22.97°, θ_max(3) = 34.07°, β at θ_max 64.67° and 65.24°.
    for (m, th, beta) in [(2.0, 22.974, 64.67), (3.0, 34.073, 65.24)] {
        let d = max_deflection(m, G).unwrap();
        close(d.deflection.to_degrees(), th, 1e-4, "theta_max");
        close(d.beta.to_degrees(), beta, 2e-4, "beta at theta_max");
    }
}

#[test]
fn isentropic_rows() {
    // (M, p/p0, ρ/ρ0, T/T0, A/A*): [CFT] M = 0.5; [AEDB] M = 0.88, 0.90, 1.00, 1.02;
    // [1135] M = 2.
    let rows = [
        (0.50, 0.8430, 0.8852, 0.9524, 1.3398),
        (0.88, 0.6041, 0.6977, 0.8659, 1.0129),
        (0.90, 0.5913, 0.6870, 0.8606, 1.0089),
        (1.00, 0.5283, 0.6339, 0.8333, 1.0000),
        (1.02, 0.5160, 0.6234, 0.8278, 1.0003),
        (2.00, 0.12780, 0.23005, 0.55556, 1.6875),
    ];
    for (m, p, r, t, a) in rows {
        close(
            1.0 / stagnation_pressure_ratio(m, G).unwrap(),
            p,
            1e-4,
            "p/p0",
        );
        close(
            1.0 / stagnation_density_ratio(m, G).unwrap(),
            r,
            1e-4,
            "rho/rho0",
        );
        close(
            1.0 / stagnation_temperature_ratio(m, G).unwrap(),
            t,
            1e-4,
            "T/T0",
        );
        close(area_ratio(m, G).unwrap(), a, 1e-4, "A/A*");
        // The table's p/p0 inverted in closed form gives the row's Mach
        // number back (to the table's four digits: dM/M = dp/p / (γ M² ...)).
        close(
            mach_from_stagnation_pressure_ratio(1.0 / p, G).unwrap(),
            m,
            1e-4,
            "M from p/p0",
        );
    }
    assert!(matches!(
        mach_from_stagnation_pressure_ratio(0.9, G),
        Err(GasError::InvalidStagnationRatio { ratio }) if ratio == 0.9
    ));
    // [CFT] A/A* = 5.8218 at M = 0.10, inverted on the subsonic branch.
    close(
        mach_from_area_ratio(5.8218, G, FlowBranch::Subsonic).unwrap(),
        0.10,
        1e-4,
        "M from A/A*",
    );
    close(
        mach_from_area_ratio(1.6875, G, FlowBranch::Supersonic).unwrap(),
        2.0,
        1e-5,
        "M from A/A* sup",
    );
}

#[test]
fn sonic_rows() {
    // [AEDB] M = 1 row: p*/p0 = 0.5283, ρ*/ρ0 = 0.6339, T*/T0 = 0.8333.
    let s = sonic_ratios(G).unwrap();
    close(s.pressure, 0.5283, 1e-4, "p*/p0");
    close(s.density, 0.6339, 1e-4, "rho*/rho0");
    close(s.temperature, 0.8333, 1e-4, "T*/T0");
}

#[test]
fn newtonian_cp_max_hypersonic_limit() {
    // Closed-form limit M → ∞ of (p02/p∞ − 1)/(γM²/2) for γ = 1.4 is 1.8394
    // (the classic modified-Newtonian value, Anderson, Hypersonic and
    // High-Temperature Gas Dynamics, §3.2).
    close(newtonian_cp_max(1e4, G).unwrap(), 1.8394, 1e-4, "Cp_max");
}
