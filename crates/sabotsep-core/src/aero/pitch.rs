//! The petal's aerodynamic pitch α (front out positive), carried as its sine
//! and cosine: every per-stage use (the scoop's deflections, eq. 10's pulse
//! location, the underside's |α| < π/2 check) needs only those, so the angle
//! itself is computed only when asked for (model.md §6.4.1).

use nalgebra::Vector3;

/// An aerodynamic pitch α by its sine and cosine (sin² + cos² = 1), with
/// the wind components they were normalised from and 1/|w|²: squared sines
/// of deflections follow from those without the normalising square root
/// (model.md §6.4.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pitch {
    pub sin: f64,
    pub cos: f64,
    /// |w| sin α and |w| cos α.
    scaled: (f64, f64),
    /// 1/|w|².
    inv_norm2: f64,
}

impl Pitch {
    pub fn new(angle: f64) -> Self {
        let (sin, cos) = angle.sin_cos();
        Self {
            sin,
            cos,
            scaled: (sin, cos),
            inv_norm2: 1.0,
        }
    }

    /// The pitch of a wind of body components (·, w_y, w_z):
    /// α = atan2(w_y, −w_z), its sine and cosine by normalising (model.md §6.4.1).
    pub fn of_wind(wind: &Vector3<f64>) -> Self {
        // Wind speeds are far from overflow: no need for hypot's care.
        let norm2 = wind.y * wind.y + wind.z * wind.z;
        let norm = norm2.sqrt();
        if norm > 0.0 {
            Self {
                sin: wind.y / norm,
                cos: -wind.z / norm,
                scaled: (wind.y, -wind.z),
                inv_norm2: 1.0 / norm2,
            }
        } else {
            Self::new(0.0)
        }
    }

    /// α in (−π, π], rad.
    pub fn angle(&self) -> f64 {
        self.sin.atan2(self.cos)
    }

    /// sin²(θ − α) for a surface of angle θ given by (sin θ, cos θ):
    /// (sin θ w_cos − cos θ w_sin)² / |w|², no square root.
    pub fn sin2_turn(&self, (sin_t, cos_t): (f64, f64)) -> f64 {
        let (ws, wc) = self.scaled;
        let d = sin_t * wc - cos_t * ws;
        d * d * self.inv_norm2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pitch_of_a_wind_is_its_angle_with_that_angle_s_sine_and_cosine() {
        for (wy, wz) in [(0.0, -2600.0), (150.0, -2590.0), (-40.0, -1.0), (3.0, 2.0)] {
            let p = Pitch::of_wind(&Vector3::new(7.0, wy, wz));
            let r = Pitch::new(f64::atan2(wy, -wz));
            assert!((p.angle() - f64::atan2(wy, -wz)).abs() < 1e-15);
            assert!((p.sin - r.sin).abs() < 1e-15 && (p.cos - r.cos).abs() < 1e-15);
        }
        assert_eq!(
            Pitch::of_wind(&Vector3::new(1.0, 0.0, 0.0)),
            Pitch::new(0.0)
        );
    }

    #[test]
    fn squared_turn_from_the_raw_wind_is_the_squared_sine() {
        for (wy, wz) in [(0.0, -2600.0), (150.0, -2590.0), (-40.0, -1.0)] {
            let p = Pitch::of_wind(&Vector3::new(0.0, wy, wz));
            for theta in [0.3, 1.57, 2.79] {
                let want = (theta - p.angle()).sin().powi(2);
                let got = p.sin2_turn((f64::sin(theta), f64::cos(theta)));
                assert!((got - want).abs() < 1e-14, "{got} {want}");
            }
        }
    }

    #[test]
    fn angle_round_trips() {
        for i in -30..=30 {
            let a = 0.1 * f64::from(i);
            assert!((Pitch::new(a).angle() - a).abs() < 1e-15);
        }
    }
}
