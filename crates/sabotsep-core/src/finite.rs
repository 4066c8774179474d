//! Finiteness of whole vectors, checked at every stage of every trajectory.

/// Index of the first non-finite entry.
pub(crate) fn first_non_finite(v: &[f64]) -> Option<usize> {
    v.iter().position(|x| !x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_first_non_finite_entry() {
        assert_eq!(first_non_finite(&[1.0, -2.0, 1e308, 0.0, -0.0]), None);
        assert_eq!(first_non_finite(&[]), None);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(first_non_finite(&[1.0, 1e308, bad, f64::NAN]), Some(2));
        }
    }
}
