//! The reference trajectory of section 4: a helix with constant yaw.

use super::error::{Check, ParamError};
use super::types::ReferenceSample;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// `x_d = A_x sin(ω t) + x_0`, `y_d = A_y cos(ω t) + y_0`, `z_d = v_z t + z_0`, `ψ_d = ψ_0`.
/// Defaults are section 4: `[sin t + 0.5, cos t − 0.5, t + 0.5, 0]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Helix {
    /// Amplitude of x_d, m.
    pub amp_x: f64,
    /// Amplitude of y_d, m.
    pub amp_y: f64,
    /// Angular rate ω of the circle, rad/s.
    pub omega: f64,
    /// Climb rate v_z, m/s.
    pub climb_rate: f64,
    /// Offsets `[x_0, y_0, z_0]`, m.
    pub offset: [f64; 3],
    /// Constant desired yaw ψ_0, rad.
    pub psi: f64,
}

impl Helix {
    pub const DEFAULT: Self = Self {
        amp_x: 1.0,
        amp_y: 1.0,
        omega: 1.0,
        climb_rate: 1.0,
        offset: [0.5, -0.5, 0.5],
        psi: 0.0,
    };
}

impl Default for Helix {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Helix {
    pub fn validate(&self) -> Result<(), ParamError> {
        Check::finite("amp_x", self.amp_x)?;
        Check::finite("amp_y", self.amp_y)?;
        Check::finite("omega", self.omega)?;
        Check::finite("climb_rate", self.climb_rate)?;
        for (i, o) in self.offset.iter().enumerate() {
            Check::finite(&format!("offset[{i}]"), *o)?;
        }
        Check::finite("psi", self.psi)
    }

    /// The reference and its first two derivatives at time `t` (s).
    pub fn at(&self, t: f64) -> ReferenceSample {
        let (s, c) = (self.omega * t).sin_cos();
        let w = self.omega;
        ReferenceSample {
            pos: Vector3::new(
                self.amp_x * s + self.offset[0],
                self.amp_y * c + self.offset[1],
                self.climb_rate * t + self.offset[2],
            ),
            vel: Vector3::new(self.amp_x * w * c, -self.amp_y * w * s, self.climb_rate),
            acc: Vector3::new(-self.amp_x * w * w * s, -self.amp_y * w * w * c, 0.0),
            psi: [self.psi, 0.0, 0.0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn section_4_values_at_zero() {
        let r = Helix::DEFAULT.at(0.0);
        assert_eq!(r.pos, Vector3::new(0.5, 0.5, 0.5));
        assert_eq!(r.vel, Vector3::new(1.0, 0.0, 1.0));
        assert_eq!(r.acc, Vector3::new(0.0, -1.0, 0.0));
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let h = Helix::DEFAULT;
        let (t, dt) = (1.3, 1e-6);
        let (a, b) = (h.at(t - dt), h.at(t + dt));
        let v = (b.pos - a.pos) / (2.0 * dt);
        let acc = (b.vel - a.vel) / (2.0 * dt);
        assert!((v - h.at(t).vel).norm() < 1e-8);
        assert!((acc - h.at(t).acc).norm() < 1e-8);
    }
}
