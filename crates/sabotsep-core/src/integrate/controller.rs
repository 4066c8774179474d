//! Step-size controllers (model.md §3.4, paper eq. 28).

/// Which rule chooses the next step from the scaled error estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Controller {
    /// h_new = h·safety·(1/err)^(1/k), k = q+1 (or the paper's q).
    #[default]
    Standard,
    /// Gustafsson-type PI: h_new = h·safety·err_n^(−0.7/k)·err_{n−1}^(0.4/k).
    Pi,
    /// The original AVCO code: halve on rejection, double on acceptance.
    Halving,
}

/// The exponent of the error-based rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ExponentRule {
    /// 1/(q+1), q the lower order of the pair: the estimate is O(h^(q+1)).
    #[default]
    LowerOrderPlusOne,
    /// 1/q, as eq. 28 prints it (1/5 for the fifth-order scheme).
    Paper,
}

/// Controller state across steps.
#[derive(Debug, Clone)]
pub(crate) struct StepControl {
    controller: Controller,
    safety: f64,
    fac_min: f64,
    fac_max: f64,
    k: f64,
    prev_err: f64,
    rejected_last: bool,
}

/// Shrink factor after a non-finite stage or estimate.
const NONFINITE_SHRINK: f64 = 0.25;
/// Floor of the previous error in the PI rule, so one tiny error does not
/// inflate the next step (Hairer-Wanner II, §IV.2).
const PI_ERR_FLOOR: f64 = 1e-4;

impl StepControl {
    /// `estimate_order` k: the scaled error is O(h^k) (q + 1 for a pair of
    /// lower order q).
    pub(crate) fn new(
        controller: Controller,
        rule: ExponentRule,
        estimate_order: u32,
        safety: f64,
        fac_min: f64,
        fac_max: f64,
    ) -> Self {
        let k = match rule {
            ExponentRule::LowerOrderPlusOne => estimate_order as f64,
            ExponentRule::Paper => estimate_order as f64 - 1.0,
        };
        Self {
            controller,
            safety,
            fac_min,
            fac_max,
            k,
            prev_err: 1.0,
            rejected_last: false,
        }
    }

    /// Decide on an attempted step of size h with scaled error `err`
    /// (non-finite: stage or estimate blew up). Returns (accepted, next h).
    pub(crate) fn decide(&mut self, h: f64, err: f64) -> (bool, f64) {
        if !err.is_finite() {
            self.rejected_last = true;
            return (false, h * NONFINITE_SHRINK);
        }
        let accepted = err <= 1.0;
        let fac = match self.controller {
            Controller::Halving => {
                if accepted && !self.rejected_last {
                    2.0
                } else if accepted {
                    1.0
                } else {
                    0.5
                }
            }
            Controller::Standard => self.standard_factor(err, accepted),
            Controller::Pi => {
                if accepted {
                    let alpha = 0.7 / self.k;
                    let beta = 0.4 / self.k;
                    let raw = self.safety * err.max(1e-300).powf(-alpha) * self.prev_err.powf(beta);
                    let fac = raw.clamp(self.fac_min, self.fac_max);
                    if self.rejected_last {
                        fac.min(1.0)
                    } else {
                        fac
                    }
                } else {
                    self.standard_factor(err, false)
                }
            }
        };
        if accepted {
            self.prev_err = err.max(PI_ERR_FLOOR);
        }
        self.rejected_last = !accepted;
        (accepted, h * fac)
    }

    fn standard_factor(&self, err: f64, accepted: bool) -> f64 {
        let raw = if err == 0.0 {
            self.fac_max
        } else {
            self.safety * err.powf(-1.0 / self.k)
        };
        let fac = raw.clamp(self.fac_min, self.fac_max);
        if accepted && self.rejected_last {
            fac.min(1.0) // no growth right after a rejection
        } else if accepted {
            fac
        } else {
            fac.min(self.safety)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standard_rule_matches_formula_and_limits() {
        let mut c = StepControl::new(
            Controller::Standard,
            ExponentRule::LowerOrderPlusOne,
            5,
            0.9,
            0.2,
            5.0,
        );
        let (ok, h) = c.decide(1.0, 0.5);
        assert!(ok);
        assert!((h - 0.9 * 2f64.powf(0.2)).abs() < 1e-15);
        let (ok, h) = c.decide(1.0, 1e-12);
        assert!(ok && h == 5.0);
        let (ok, h) = c.decide(1.0, 1e12);
        assert!(!ok && h == 0.2);
        // right after a rejection the step may not grow
        let (ok, h) = c.decide(1.0, 1e-6);
        assert!(ok && h == 1.0);
    }

    #[test]
    fn paper_rule_uses_one_over_q() {
        let mut c = StepControl::new(
            Controller::Standard,
            ExponentRule::Paper,
            3,
            0.9,
            0.01,
            50.0,
        );
        let (_, h) = c.decide(1.0, 0.25);
        assert!((h - 0.9 * 2.0).abs() < 1e-15);
    }

    #[test]
    fn halving_doubles_and_halves() {
        let mut c = StepControl::new(
            Controller::Halving,
            ExponentRule::LowerOrderPlusOne,
            5,
            0.9,
            0.2,
            5.0,
        );
        assert_eq!(c.decide(1.0, 0.99), (true, 2.0));
        assert_eq!(c.decide(2.0, 1.01), (false, 1.0));
        assert_eq!(c.decide(1.0, 0.1), (true, 1.0));
        assert_eq!(c.decide(1.0, f64::NAN), (false, 0.25));
    }
}
