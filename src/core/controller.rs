//! What every flight controller of this crate offers: outputs from the held inputs, and an
//! advance of its internal states over a sample interval. The FMU adapters and the native
//! closed loop both drive controllers through this trait, so both compute the same numbers.

use super::types::{Command, QuadState, ReferenceSample};
use serde::{Deserialize, Serialize};

/// The three controllers of section 4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ControllerKind {
    /// The paper's adaptive prescribed-performance sliding-mode controller (section 3).
    Ppasmc,
    /// Baseline: adaptive sliding-mode control (see docs/baselines.md).
    Asmc,
    /// Baseline: adaptive PID (see docs/baselines.md).
    Apid,
}

impl ControllerKind {
    pub const ALL: [ControllerKind; 3] = [Self::Ppasmc, Self::Asmc, Self::Apid];
    /// The paper's name of the controller.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ppasmc => "PPASMC",
            Self::Asmc => "ASMC",
            Self::Apid => "APID",
        }
    }
}

/// What a controller computes at one sample. Axis order everywhere: x, y, z, φ, θ, ψ.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ControlOutput {
    /// The commanded inputs `U1, U_φ, U_θ, U_ψ` before saturation (the plant saturates).
    pub command: Command,
    /// Roll command φ_d of eq. (4) before the command filter, rad.
    pub phi_d: f64,
    /// Pitch command θ_d of eq. (4) before the command filter, rad.
    pub theta_d: f64,
    /// Tracking errors `e1 = x1 − x1d` (eq. (5)); the attitude errors are taken against the
    /// filtered attitude commands the inner loop tracks. m and rad.
    pub error: [f64; 6],
    /// Sliding variables s (eq. (25) for PPASMC, the baseline's own surface otherwise).
    pub s: [f64; 6],
    /// Disturbance estimate d̂ (eq. (17)); zero for controllers without an observer.
    pub d_hat: [f64; 6],
    /// Anti-windup auxiliary state ξ (eq. (19)); zero for controllers without one.
    pub xi: [f64; 6],
    /// Lower bound of the prescribed envelope on e1, `e1(0)β − ρ` (eq. (12)); m and rad.
    pub envelope_lower: [f64; 6],
    /// Upper bound of the prescribed envelope on e1, `e1(0)β + ρ` (eq. (12)); m and rad.
    pub envelope_upper: [f64; 6],
    /// First-order compensation ρ_c of eq. (9); m and rad.
    pub rho_c: [f64; 6],
    /// Which commanded inputs lie outside their saturation limits (U1, U_φ, U_θ, U_ψ).
    pub saturated: [bool; 4],
    /// True when some |e_n| ≥ ρ, i.e. the error left the envelope and eq. (11) had to clamp b.
    pub envelope_violation: bool,
    /// True when U_z fell below the floor of eq. (4) (see docs/paper-notes.md).
    pub uz_floored: bool,
}

impl ControlOutput {
    /// Whether every Real of the output is finite.
    pub fn is_finite(&self) -> bool {
        let c = self.command.to_array();
        let scalars = [c[0], c[1], c[2], c[3], self.phi_d, self.theta_d];
        // six at a time, without early exits: loops the compiler unrolls
        [
            &scalars,
            &self.error,
            &self.s,
            &self.d_hat,
            &self.xi,
            &self.envelope_lower,
            &self.envelope_upper,
            &self.rho_c,
        ]
        .iter()
        .fold(true, |f, a| a.iter().fold(f, |f, v| f & v.is_finite()))
    }
}

/// A sampled flight controller: its outputs depend on the current inputs and its internal
/// states (direct feedthrough); its internal states advance over one interval with the inputs
/// held. One sample is computed once ([`Controller::evaluate`]) and then both read
/// ([`Controller::output_of`]) and committed ([`Controller::commit`]).
pub trait Controller: Clone {
    /// Everything one sample computes: the outputs and the internal states' derivatives.
    type Sample: Clone + Send;
    /// The sample at time `t` (s) for the plant state `x` and the reference `r`. No state
    /// changes.
    fn evaluate(&self, t: f64, x: &QuadState, r: &ReferenceSample) -> Self::Sample;
    /// The outputs of a sample.
    fn output_of(sample: &Self::Sample) -> &ControlOutput;
    /// Advances the internal states from `t` to `t + h` (forward Euler) using `sample`, which
    /// must come from [`Controller::evaluate`] on the current states.
    fn commit(&mut self, t: f64, h: f64, sample: &Self::Sample);
    /// Which controller this is.
    fn kind(&self) -> ControllerKind;
    /// Every internal state finite and within [`super::error::STATE_BOUND`] (checked after
    /// every commit: a controller that runs away stops instead of computing on).
    fn check_state(&self) -> Result<(), super::ParamError>;
    /// Rejects a control step `h` (s) that the controller's discretisation of its internal
    /// states cannot take (e.g. a forward-Euler recursion beyond its stability limit). Every
    /// runner calls it before the first step.
    fn validate_step(&self, h: f64) -> Result<(), super::ParamError> {
        super::error::Check::positive("control_step", h)
    }

    /// [`Controller::evaluate`] by the scalar reference path (issue 13), where a controller
    /// has a fast path; the same as `evaluate` otherwise.
    #[cfg(any(test, feature = "scalar-reference"))]
    fn evaluate_reference(&self, t: f64, x: &QuadState, r: &ReferenceSample) -> Self::Sample {
        self.evaluate(t, x, r)
    }

    /// The outputs at `t` (evaluates a sample).
    fn output(&self, t: f64, x: &QuadState, r: &ReferenceSample) -> ControlOutput {
        *Self::output_of(&self.evaluate(t, x, r))
    }
    /// Evaluates and commits in one call.
    fn advance(&mut self, t: f64, h: f64, x: &QuadState, r: &ReferenceSample) {
        let s = self.evaluate(t, x, r);
        self.commit(t, h, &s);
    }
}
