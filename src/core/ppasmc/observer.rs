//! The RBF neural-network disturbance observer, eqs. (15)–(18), adapted by eq. (32).

use crate::core::error::{Check, ParamError};
use serde::{Deserialize, Serialize};

/// What the network sees. The paper does not say (docs/paper-notes.md, "RBF network").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RbfInput {
    /// `x_r = [e1, ė1]`: the channel's tracking error and its rate.
    TrackingError,
    /// `x_r = [e_ρ, ė_ρ]`: the transformed error of eq. (11) and its rate.
    TransformedError,
}

/// The network's shape: `nodes` Gaussian units (eq. (15)) with centres evenly spaced on
/// `[−centre_span, centre_span]` along both inputs, and a common width.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RbfParams {
    /// Number of hidden nodes m.
    pub nodes: usize,
    /// Centres `c_rj` run from −centre_span to +centre_span (same in both input dimensions).
    pub centre_span: f64,
    /// Width `b_rj` (all nodes), in units of the inputs.
    pub width: f64,
    /// The input vector x_r.
    pub input: RbfInput,
    /// μ of eq. (18).
    pub mu: f64,
    /// σ1 of eq. (32) (weights).
    pub sigma1: f64,
    /// σ2 of eq. (32) (λ̂).
    pub sigma2: f64,
}

impl RbfParams {
    pub const DEFAULT: Self = Self {
        nodes: 5,
        centre_span: 1.0,
        width: 1.0,
        input: RbfInput::TrackingError,
        mu: 10.0,
        sigma1: 1.0,
        sigma2: 1.0,
    };
}

impl Default for RbfParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Most hidden nodes a network may have.
pub const MAX_NODES: usize = 9;

impl RbfParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        if !(1..=MAX_NODES).contains(&self.nodes) {
            return Err(ParamError::new(
                "rbf_nodes",
                format!("must be in 1..={MAX_NODES}, got {}", self.nodes),
            ));
        }
        Check::non_negative("rbf_centre_span", self.centre_span)?;
        Check::positive("rbf_width", self.width)?;
        Check::positive("mu", self.mu)?;
        Check::positive("sigma1", self.sigma1)?;
        Check::positive("sigma2", self.sigma2)
    }

    /// Centre of node j (both input dimensions).
    pub(crate) fn centre(&self, j: usize) -> f64 {
        if self.nodes == 1 {
            0.0
        } else {
            -self.centre_span + 2.0 * self.centre_span * j as f64 / (self.nodes - 1) as f64
        }
    }

    /// Δ, the distance between neighbouring centres (0 for one node).
    pub(crate) fn spacing(&self) -> f64 {
        if self.nodes == 1 {
            0.0
        } else {
            2.0 * self.centre_span / (self.nodes - 1) as f64
        }
    }

    /// `h_r` of eq. (15).
    pub fn hidden(&self, xr: [f64; 2]) -> [f64; MAX_NODES] {
        let mut h = [0.0; MAX_NODES];
        let w2 = 2.0 * self.width * self.width;
        for (j, hj) in h.iter_mut().enumerate().take(self.nodes) {
            let c = self.centre(j);
            let d2 = (xr[0] - c).powi(2) + (xr[1] - c).powi(2);
            *hj = (-d2 / w2).exp();
        }
        h
    }
}

/// The observer's adapted parameters: ŵ_r and λ̂.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RbfState {
    /// Weight estimates ŵ_r (only the first `nodes` are used).
    pub w_hat: [f64; MAX_NODES],
    /// λ̂ of eq. (18).
    pub lambda_hat: f64,
}

impl RbfState {
    /// `d̂ = ŵ_rᵀ h_r + λ̂ tanh(μ s)` (eqs. (17)–(18)).
    pub fn estimate(&self, p: &RbfParams, h: &[f64; MAX_NODES], s: f64) -> f64 {
        self.estimate_and_derivative(p, h, s).0
    }

    /// Eq. (32): `ŵ̇ = σ1 (s h_r − ŵ)`, `λ̂̇ = σ2 (s tanh(μ s) − λ̂)`.
    pub fn derivative(&self, p: &RbfParams, h: &[f64; MAX_NODES], s: f64) -> RbfState {
        self.estimate_and_derivative(p, h, s).1
    }

    /// d̂ of eqs. (17)–(18) and the adaptation (32) together (they share `tanh(μ s)`).
    pub fn estimate_and_derivative(
        &self,
        p: &RbfParams,
        h: &[f64; MAX_NODES],
        s: f64,
    ) -> (f64, RbfState) {
        let th = (p.mu * s).tanh();
        let mut d = RbfState::default();
        let mut wh = 0.0;
        for ((dw, w), h) in d.w_hat.iter_mut().zip(&self.w_hat).zip(h).take(p.nodes) {
            wh += w * h;
            *dw = p.sigma1 * (s * h - w);
        }
        d.lambda_hat = p.sigma2 * (s * th - self.lambda_hat);
        (wh + self.lambda_hat * th, d)
    }

    pub fn add_scaled(&mut self, d: &RbfState, h: f64) {
        for (w, dw) in self.w_hat.iter_mut().zip(&d.w_hat) {
            *w += h * dw;
        }
        self.lambda_hat += h * d.lambda_hat;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hidden_layer_peaks_at_its_centres() {
        let p = RbfParams::DEFAULT;
        let h = p.hidden([0.0, 0.0]);
        assert_eq!(h[2], 1.0);
        assert!(h[1] < 1.0 && (h[1] - h[3]).abs() < 1e-15);
        assert!(h[5..].iter().all(|&v| v == 0.0));
    }

    #[test]
    fn adaptation_converges_to_its_fixed_point_for_constant_s() {
        let p = RbfParams::DEFAULT;
        let h = p.hidden([0.1, -0.2]);
        let mut st = RbfState::default();
        for _ in 0..20000 {
            let d = st.derivative(&p, &h, 0.3);
            st.add_scaled(&d, 1e-3);
        }
        for (w, h) in st.w_hat.iter().zip(h).take(p.nodes) {
            assert!((w - 0.3 * h).abs() < 1e-6);
        }
        assert!((st.lambda_hat - 0.3 * (3.0f64).tanh()).abs() < 1e-6);
    }
}
