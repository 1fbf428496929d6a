//! The piecewise variable-rate reaching law, eqs. (20)–(21).

use crate::core::error::{Check, ParamError};
use serde::{Deserialize, Serialize};

/// Which χ(s) of eq. (21) to use. As printed it jumps at |s| = n.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ChiForm {
    /// `χ = |s|^{n/Δ}/n` inside |s| < n, as printed (a jump at |s| = n).
    Printed,
    /// `χ = (|s|/n)^{n/Δ}` inside |s| < n: the same shape, continuous at |s| = n.
    Continuous,
}

/// Gains of the reaching law (section 4 defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReachingLaw {
    /// l > 0.
    pub l: f64,
    /// 0 < Δ < n < 1.
    pub n: f64,
    /// Δ of eqs. (20)–(21).
    pub delta_exp: f64,
    /// v > 0, switching gain.
    pub v: f64,
    /// 0 < δ < 1.
    pub delta: f64,
    /// ε > 0.
    pub epsilon: f64,
    /// γ > 0.
    pub gamma: f64,
    pub chi: ChiForm,
}

impl ReachingLaw {
    pub const DEFAULT: Self = Self {
        l: 2.0,
        n: 0.4,
        delta_exp: 0.01,
        v: 0.1,
        delta: 0.5,
        epsilon: 10.0,
        gamma: 1.5,
        chi: ChiForm::Continuous,
    };
}

impl Default for ReachingLaw {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl ReachingLaw {
    pub fn validate(&self) -> Result<(), ParamError> {
        Check::positive("l", self.l)?;
        Check::positive("v", self.v)?;
        Check::positive("epsilon", self.epsilon)?;
        Check::positive("gamma", self.gamma)?;
        Check::open_interval("delta", self.delta, 0.0, 1.0)?;
        Check::open_interval("n", self.n, 0.0, 1.0)?;
        Check::open_interval("Delta", self.delta_exp, 0.0, self.n)
    }

    /// `r = δ + (1 − δ) e^{−ε|s|^γ}` (eq. (20)): 1 on the surface, δ far from it.
    pub fn r(&self, s: f64) -> f64 {
        self.delta + (1.0 - self.delta) * (-self.epsilon * s.abs().powf(self.gamma)).exp()
    }

    /// χ(s) of eq. (21).
    pub fn chi(&self, s: f64) -> f64 {
        let a = s.abs();
        if a >= self.n {
            return 1.0;
        }
        let k = self.n / self.delta_exp;
        match self.chi {
            ChiForm::Printed => a.powf(k) / self.n,
            ChiForm::Continuous => (a / self.n).powf(k),
        }
    }

    /// The linear gain `l r/n^{1−Δ}` (A in eq. (33)).
    pub fn linear_gain(&self, s: f64) -> f64 {
        self.l * self.r(s) / self.n.powf(1.0 - self.delta_exp)
    }

    /// The switching gain `v/r` (eq. (20)).
    pub fn switching_gain(&self, s: f64) -> f64 {
        self.v / self.r(s)
    }

    /// `ṡ1 = −(l r/n^{1−Δ}) s − (v/r) χ(s) sgn(s)` (eq. (20)).
    pub fn s1_dot(&self, s: f64) -> f64 {
        self.s1_dot_with(s, self.n.powf(1.0 - self.delta_exp))
    }

    /// [`ReachingLaw::s1_dot`] with `n^{1−Δ}` computed once by the caller.
    pub fn s1_dot_with(&self, s: f64, n_pow: f64) -> f64 {
        let sgn = if s > 0.0 {
            1.0
        } else if s < 0.0 {
            -1.0
        } else {
            0.0
        };
        let r = self.r(s);
        let linear = self.l * r / n_pow;
        -linear * s - self.v / r * self.chi(s) * sgn
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switching_gain_falls_near_the_surface_and_rises_away_from_it() {
        // Section 3.4: near the surface |s| small → r → 1 → switching gain v/r → v (small);
        // far away r → δ → v/r → v/δ (large). Monotone in |s| in between.
        let law = ReachingLaw::DEFAULT;
        assert!((law.r(0.0) - 1.0).abs() < 1e-15);
        assert!((law.r(10.0) - law.delta).abs() < 1e-12);
        assert!((law.switching_gain(0.0) - law.v).abs() < 1e-15);
        assert!((law.switching_gain(10.0) - law.v / law.delta).abs() < 1e-12);
        let mut prev = 0.0;
        for k in 0..200 {
            let g = law.switching_gain(k as f64 * 0.01);
            assert!(g >= prev);
            prev = g;
        }
    }

    #[test]
    fn chi_continuous_form_has_no_jump_and_printed_form_does() {
        let mut law = ReachingLaw::DEFAULT;
        let n = law.n;
        assert!((law.chi(n * (1.0 - 1e-9)) - 1.0).abs() < 1e-6);
        law.chi = ChiForm::Printed;
        assert!(law.chi(n * (1.0 - 1e-9)) < 1e-10);
        assert_eq!(law.chi(n), 1.0);
    }

    #[test]
    fn reaching_law_opposes_s_and_vanishes_at_zero() {
        let law = ReachingLaw::DEFAULT;
        assert_eq!(law.s1_dot(0.0), 0.0);
        for &s in &[1e-3, 0.1, 0.5, 3.0] {
            assert!(law.s1_dot(s) < 0.0 && law.s1_dot(-s) > 0.0);
            assert!((law.s1_dot(s) + law.s1_dot(-s)).abs() < 1e-15);
        }
    }

    #[test]
    fn rejects_delta_outside_its_interval() {
        let law = ReachingLaw {
            delta_exp: 0.5,
            ..ReachingLaw::DEFAULT
        };
        assert_eq!(law.validate().unwrap_err().name, "Delta");
    }
}
