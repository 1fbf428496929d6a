//! Named quantities shared by the plant and the controllers.

use nalgebra::{Vector3, Vector6};
use serde::{Deserialize, Serialize};

/// The plant's 12 states, eq. (3): `x1 = [x, y, z, φ, θ, ψ]`, `x2 = ẋ1`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct QuadState {
    /// Position `[x, y, z]` in the inertial frame, m (z up).
    pub pos: Vector3<f64>,
    /// Euler angles `[φ, θ, ψ]` (roll, pitch, yaw), rad.
    pub att: Vector3<f64>,
    /// Velocity `[ẋ, ẏ, ż]`, m/s.
    pub vel: Vector3<f64>,
    /// Euler-angle rates `[φ̇, θ̇, ψ̇]`, rad/s (eq. (1) is written in these).
    pub rate: Vector3<f64>,
}

impl QuadState {
    /// `x1 = [x, y, z, φ, θ, ψ]` of eq. (3).
    pub fn x1(&self) -> Vector6<f64> {
        Vector6::new(
            self.pos.x, self.pos.y, self.pos.z, self.att.x, self.att.y, self.att.z,
        )
    }
    /// `x2 = [ẋ, ẏ, ż, φ̇, θ̇, ψ̇]` of eq. (3).
    pub fn x2(&self) -> Vector6<f64> {
        Vector6::new(
            self.vel.x,
            self.vel.y,
            self.vel.z,
            self.rate.x,
            self.rate.y,
            self.rate.z,
        )
    }
    pub fn from_x(x1: &Vector6<f64>, x2: &Vector6<f64>) -> Self {
        Self {
            pos: Vector3::new(x1[0], x1[1], x1[2]),
            att: Vector3::new(x1[3], x1[4], x1[5]),
            vel: Vector3::new(x2[0], x2[1], x2[2]),
            rate: Vector3::new(x2[3], x2[4], x2[5]),
        }
    }
    /// The 12 states in FMU order `x, y, z, φ, θ, ψ, ẋ, ẏ, ż, φ̇, θ̇, ψ̇`.
    pub fn to_array(&self) -> [f64; 12] {
        let (a, b) = (self.x1(), self.x2());
        [
            a[0], a[1], a[2], a[3], a[4], a[5], b[0], b[1], b[2], b[3], b[4], b[5],
        ]
    }
    pub fn from_array(v: &[f64; 12]) -> Self {
        Self::from_x(
            &Vector6::from_column_slice(&v[..6]),
            &Vector6::from_column_slice(&v[6..]),
        )
    }
    pub fn is_finite(&self) -> bool {
        self.to_array().iter().all(|v| v.is_finite())
    }
}

/// The four control inputs of eq. (1): total thrust and body torques.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Command {
    /// Total thrust U1, N.
    pub u1: f64,
    /// Roll torque U_φ, N·m.
    pub u_phi: f64,
    /// Pitch torque U_θ, N·m.
    pub u_theta: f64,
    /// Yaw torque U_ψ, N·m.
    pub u_psi: f64,
}

impl Command {
    pub fn to_array(&self) -> [f64; 4] {
        [self.u1, self.u_phi, self.u_theta, self.u_psi]
    }
    pub fn from_array(a: [f64; 4]) -> Self {
        Self {
            u1: a[0],
            u_phi: a[1],
            u_theta: a[2],
            u_psi: a[3],
        }
    }
}

/// Saturation limits of eq. (2), one `[min, max]` pair per input channel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Saturation {
    /// `[U̲1, Ū1]`, N.
    pub u1: [f64; 2],
    /// `[U̲φ, Ūφ]`, N·m.
    pub u_phi: [f64; 2],
    /// `[U̲θ, Ūθ]`, N·m.
    pub u_theta: [f64; 2],
    /// `[U̲ψ, Ūψ]`, N·m.
    pub u_psi: [f64; 2],
}

impl Saturation {
    /// Section 4 as printed: U1 ∈ [−20, 20] N, torques ∈ [−2, 2] N·m. With m·g = 19.6 N this
    /// leaves 0.2 m/s² of climb: see docs/paper-notes.md, "Thrust limit".
    pub const PAPER_PRINTED: Saturation = Saturation {
        u1: [-20.0, 20.0],
        u_phi: [-2.0, 2.0],
        u_theta: [-2.0, 2.0],
        u_psi: [-2.0, 2.0],
    };
    /// The comparison scenario's physical limits: rotors only push (U1 ≥ 0) and the thrust to
    /// weight ratio is 2 (U1 ≤ 2·m·g ≈ 39.2 N, rounded to 40 N); torques as printed.
    pub const PHYSICAL: Saturation = Saturation {
        u1: [0.0, 40.0],
        u_phi: [-2.0, 2.0],
        u_theta: [-2.0, 2.0],
        u_psi: [-2.0, 2.0],
    };

    pub fn validate(&self) -> Result<(), crate::core::ParamError> {
        use crate::core::error::Check;
        Check::ordered("U1", self.u1[0], self.u1[1])?;
        Check::ordered("U_phi", self.u_phi[0], self.u_phi[1])?;
        Check::ordered("U_theta", self.u_theta[0], self.u_theta[1])?;
        Check::ordered("U_psi", self.u_psi[0], self.u_psi[1])
    }

    /// `sat(·)` of eq. (2) on every channel.
    pub fn apply(&self, u: &Command) -> Command {
        Command {
            u1: sat(u.u1, self.u1),
            u_phi: sat(u.u_phi, self.u_phi),
            u_theta: sat(u.u_theta, self.u_theta),
            u_psi: sat(u.u_psi, self.u_psi),
        }
    }
}

impl Saturation {
    pub const DEFAULT: Self = Self::PHYSICAL;
}

impl Default for Saturation {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// `sat(U)` of eq. (2) with limits `[U̲, Ū]`.
pub fn sat(u: f64, [lo, hi]: [f64; 2]) -> f64 {
    u.clamp(lo, hi)
}

/// One sample of the reference trajectory (section 4) and its first two derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ReferenceSample {
    /// `[x_d, y_d, z_d]`, m.
    pub pos: Vector3<f64>,
    /// `[ẋ_d, ẏ_d, ż_d]`, m/s.
    pub vel: Vector3<f64>,
    /// `[ẍ_d, ÿ_d, z̈_d]`, m/s².
    pub acc: Vector3<f64>,
    /// `[ψ_d, ψ̇_d, ψ̈_d]`: rad, rad/s, rad/s².
    pub psi: [f64; 3],
}
