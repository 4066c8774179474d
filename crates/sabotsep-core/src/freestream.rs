//! The range air as a thermally and calorically perfect gas at rest
//! (model.md §8.2–8.3): the state derived from what a case gives.

use thiserror::Error;

/// A freestream quantity that cannot be derived from the values given.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum FreestreamError {
    #[error("freestream.{field} must be finite and positive, got {value}")]
    NotPositive { field: &'static str, value: f64 },
    #[error("freestream.gamma must be finite and greater than 1, got {0}")]
    Gamma(f64),
}

fn positive(field: &'static str, value: f64) -> Result<f64, FreestreamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(FreestreamError::NotPositive { field, value })
    }
}

/// ρ = p / (R T), kg/m³ (model.md §8.2).
pub fn density(pressure: f64, gas_constant: f64, temperature: f64) -> Result<f64, FreestreamError> {
    let p = positive("pressure", pressure)?;
    let r = positive("gas_constant", gas_constant)?;
    let t = positive("temperature", temperature)?;
    Ok(p / (r * t))
}

/// T = p / (ρ R), K (model.md §8.2).
pub fn temperature(pressure: f64, gas_constant: f64, density: f64) -> Result<f64, FreestreamError> {
    let p = positive("pressure", pressure)?;
    let r = positive("gas_constant", gas_constant)?;
    let rho = positive("density", density)?;
    Ok(p / (rho * r))
}

/// a = √(γ p / ρ), m/s (model.md §8.3).
pub fn speed_of_sound(gamma: f64, pressure: f64, density: f64) -> Result<f64, FreestreamError> {
    if !(gamma.is_finite() && gamma > 1.0) {
        return Err(FreestreamError::Gamma(gamma));
    }
    let p = positive("pressure", pressure)?;
    let rho = positive("density", density)?;
    Ok((gamma * p / rho).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sea_level_air() {
        // ISA sea level (ICAO Doc 7488): p = 101 325 Pa, T = 288.15 K,
        // ρ = 1.2250 kg/m³, a = 340.29 m/s with R = 287.05287 J/(kg K).
        let rho = density(101_325.0, 287.052_87, 288.15).unwrap();
        assert!((rho - 1.2250).abs() < 5e-5, "{rho}");
        let a = speed_of_sound(1.4, 101_325.0, rho).unwrap();
        assert!((a - 340.294).abs() < 1e-2, "{a}");
        let t = temperature(101_325.0, 287.052_87, rho).unwrap();
        assert!((t - 288.15).abs() < 1e-9);
    }

    #[test]
    fn bad_values_are_named() {
        assert_eq!(
            density(-1.0, 287.0, 300.0),
            Err(FreestreamError::NotPositive {
                field: "pressure",
                value: -1.0
            })
        );
        assert_eq!(
            speed_of_sound(1.0, 1e5, 1.2),
            Err(FreestreamError::Gamma(1.0))
        );
    }
}
