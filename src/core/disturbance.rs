//! The time-varying disturbance of section 4, the same on all six axes.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// `d_i(t) = 0.2 cos t` for `t < 3π/2`, `0.5 (cos t + sin 2t)` after (section 4), for
/// `i = x, y, z, φ, θ, ψ`; m/s² on the translational axes, rad/s² on the rotational ones
/// (it is added to the accelerations in eq. (1)). The switch at 3π/2 is continuous: both
/// branches are 0 there.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Disturbance {
    /// Off switch: `false` gives `d = 0`.
    pub enabled: bool,
    /// Multiplies the profile (1 = section 4).
    pub scale: f64,
}

impl Disturbance {
    pub const DEFAULT: Self = Self {
        enabled: true,
        scale: 1.0,
    };
}

impl Default for Disturbance {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The switching time of the section-4 profile, s.
pub const SWITCH_TIME: f64 = 1.5 * PI;

impl Disturbance {
    /// The disturbance acting on every axis at time `t` (s).
    pub fn at(&self, t: f64) -> f64 {
        if !self.enabled {
            return 0.0;
        }
        let d = if t < SWITCH_TIME {
            0.2 * t.cos()
        } else {
            0.5 * (t.cos() + (2.0 * t).sin())
        };
        self.scale * d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_is_continuous_at_the_switch() {
        let d = Disturbance::DEFAULT;
        let eps = 1e-9;
        assert!((d.at(SWITCH_TIME - eps) - d.at(SWITCH_TIME + eps)).abs() < 1e-8);
        assert!((d.at(0.0) - 0.2).abs() < 1e-15);
        let off = Disturbance {
            enabled: false,
            scale: 1.0,
        };
        assert_eq!(off.at(1.0), 0.0);
    }
}
