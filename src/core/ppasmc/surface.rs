//! The non-singular fast terminal sliding surface, eqs. (25)–(27).

use crate::core::error::{Check, ParamError};
use serde::{Deserialize, Serialize};

/// Gains of eq. (25) (section 4 defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Surface {
    /// k_s1 > 0.
    pub k_s1: f64,
    /// k_s2 > 1.
    pub k_s2: f64,
    /// k_s3 > 0.
    pub k_s3: f64,
    /// k_s4 > 0, weight of ξ in s.
    pub k_s4: f64,
    /// p, q: coprime positive odd integers with 1/2 < p/q < 1.
    pub p: u32,
    pub q: u32,
}

impl Surface {
    pub const DEFAULT: Self = Self {
        k_s1: 0.1,
        k_s2: 3.0,
        k_s3: 5.0,
        k_s4: 1.0,
        p: 5,
        q: 9,
    };
}

impl Default for Surface {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Surface {
    pub fn validate(&self) -> Result<(), ParamError> {
        Check::positive("k_s1", self.k_s1)?;
        Check::positive("k_s3", self.k_s3)?;
        Check::positive("k_s4", self.k_s4)?;
        Check::finite("k_s2", self.k_s2)?;
        if self.k_s2 <= 1.0 {
            return Err(ParamError::new(
                "k_s2",
                format!("must be > 1, got {}", self.k_s2),
            ));
        }
        let (p, q) = (self.p, self.q);
        let odd = p % 2 == 1 && q % 2 == 1;
        let ratio = p as f64 / q as f64;
        if !odd || gcd(p, q) != 1 || !(0.5 < ratio && ratio < 1.0) {
            return Err(ParamError::new(
                "p/q",
                format!("p, q must be coprime odd integers with 1/2 < p/q < 1, got {p}/{q}"),
            ));
        }
        Ok(())
    }

    fn ratio(&self) -> f64 {
        self.p as f64 / self.q as f64
    }

    /// Γ of eq. (25): `k_s1 ln[k_s2 cosh(e_ρ^{p/q})] tanh(k_s3 e_ρ)`, with the real odd root
    /// `e^{p/q} = sgn(e)|e|^{p/q}`.
    pub fn gamma(&self, e: f64) -> f64 {
        self.gamma_and_slope(e).0
    }

    /// dΓ/de_ρ (see [`Surface::gamma_and_slope`]).
    pub fn gamma_slope(&self, e: f64) -> f64 {
        self.gamma_and_slope(e).1
    }

    /// Γ and dΓ/de_ρ, the latter by the chain rule of eq. (25) (eq. (26) prints the exponent
    /// (p − 1)/q, which is not the chain rule; see docs/paper-notes.md). The first term of
    /// the slope contains `|e|^{p/q − 1}`, singular alone, but multiplied by
    /// `tanh(e^{p/q}) tanh(k_s3 e)` it behaves like `|e|^{2p/q}` and is 0 at e = 0 (eq. (27)).
    pub fn gamma_and_slope(&self, e: f64) -> (f64, f64) {
        self.gamma_and_slope_with(e, self.k_s2.ln())
    }

    /// [`Surface::gamma_and_slope`] with `ln k_s2` computed once by the caller.
    pub fn gamma_and_slope_with(&self, e: f64, ln_k_s2: f64) -> (f64, f64) {
        let k = self.ratio();
        let a = e.abs();
        let w_abs = a.powf(k);
        let w = e.signum() * w_abs;
        let th3 = (self.k_s3 * e).tanh();
        let ln_cosh = ln_k_cosh(ln_k_s2, w);
        // |e|^{p/q − 1} = |e|^{p/q}/|e| for e ≠ 0.
        let terminal = if e == 0.0 {
            0.0
        } else {
            w.tanh() * k * (w_abs / a) * th3
        };
        let gamma = self.k_s1 * ln_cosh * th3;
        let slope = self.k_s1 * (terminal + ln_cosh * self.k_s3 * (1.0 - th3 * th3));
        (gamma, slope)
    }
}

/// `ln(k cosh w)` from `ln k`, without overflow for large |w|.
fn ln_k_cosh(ln_k: f64, w: f64) -> f64 {
    let a = w.abs();
    ln_k + a + (-2.0 * a).exp().ln_1p() - std::f64::consts::LN_2
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_is_odd_continuous_and_zero_at_zero() {
        let s = Surface::DEFAULT;
        assert_eq!(s.gamma(0.0), 0.0);
        for &e in &[1e-12, 1e-6, 0.1, 1.0, 3.0] {
            assert!((s.gamma(e) + s.gamma(-e)).abs() < 1e-15);
        }
        assert!(s.gamma(1e-12).abs() < 1e-11);
    }

    #[test]
    fn slope_is_continuous_at_zero_and_matches_finite_differences() {
        let s = Surface::DEFAULT;
        let at0 = s.gamma_slope(0.0);
        // Linear part k_s1 ln(k_s2) k_s3 at the origin; the terminal part vanishes (eq. (27)).
        assert!((at0 - 0.1 * 3f64.ln() * 5.0).abs() < 1e-12);
        assert!((s.gamma_slope(1e-9) - at0).abs() < 1e-6);
        assert!((s.gamma_slope(-1e-9) - at0).abs() < 1e-6);
        for &e in &[-2.0, -0.3, 0.05, 0.7, 2.5] {
            let h = 1e-6;
            let num = (s.gamma(e + h) - s.gamma(e - h)) / (2.0 * h);
            assert!((num - s.gamma_slope(e)).abs() < 1e-7, "e = {e}");
        }
    }

    #[test]
    fn rejects_even_or_out_of_range_exponents() {
        for (p, q) in [(4, 9), (3, 9), (1, 3), (9, 5)] {
            let s = Surface {
                p,
                q,
                ..Surface::DEFAULT
            };
            assert_eq!(s.validate().unwrap_err().name, "p/q", "{p}/{q}");
        }
        let s = Surface {
            k_s2: 1.0,
            ..Surface::DEFAULT
        };
        assert_eq!(s.validate().unwrap_err().name, "k_s2");
    }
}
