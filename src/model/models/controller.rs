//! The adapter the controller FMUs share: the 12 plant states and the reference as inputs, the
//! four commands, the attitude commands and diagnostics as outputs, the controller's gains as
//! fixed parameters. Each controller's own fields are in its file.
//!
//! Every controller ships in two variants ([`Variant`]):
//! - `<C>` (e.g. `PPASMC`), **sampled**: `fmi2DoStep` samples the inputs at t_k, advances the
//!   internal states and holds the outputs computed from that sample until the next step. The
//!   outputs do not depend on the inputs within a step (no direct feedthrough, declared so in
//!   `ModelStructure`), so every order of calls within a step gives the same closed loop, at
//!   the price of a one-sample computational delay, as on flight hardware. Before the first
//!   step the outputs are those of the inputs present at `fmi2ExitInitializationMode`.
//! - `<C>_paper`, **direct feedthrough** and the parameters of the paper's reading: the outputs
//!   are evaluated from the current inputs when read, and `fmi2DoStep` commits the sample the
//!   host read last (the one it can have passed on), or a fresh one if it read none. In a
//!   Gauss–Seidel master this is the paper's loop, to the bit.

use super::monitor::Monitor;
use crate::core::cascade::{AttitudeDerivatives, FilterDiscretisation, FilterInput, LoopParams};
use crate::core::scenario::sane_command;
use crate::core::{ControlOutput, Controller, ParamError, QuadState, ReferenceSample};
use crate::model::adapter::{StepFailure, Warnings};
use crate::model::table::{Deps, Field};
use crate::{choices, real_input};
use nalgebra::Vector3;
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::cell::RefCell;

/// A core controller the adapter can build from its parameters.
pub trait TunedController: Controller + Serialize + DeserializeOwned + Send + 'static {
    type Params: Copy + PartialEq + Serialize + DeserializeOwned + Send + 'static;
    fn build(p: &Self::Params) -> Result<Self, ParamError>;
    fn params(&self) -> &Self::Params;
    fn loop_params(p: &Self::Params) -> &LoopParams;
    fn loop_params_mut(p: &mut Self::Params) -> &mut LoopParams;
    /// Parameters and every internal state valid (a restored controller is untrusted).
    fn validate(&self) -> Result<(), String>;
}

/// Implements [`TunedController`] for a core controller whose parameters hold a
/// `loop_params: LoopParams` and which has `new`, `params` and `validate`.
macro_rules! tuned_controller {
    ($core:ty, $params:ty) => {
        impl TunedController for $core {
            type Params = $params;
            fn build(p: &$params) -> Result<Self, ParamError> {
                <$core>::new(*p)
            }
            fn params(&self) -> &$params {
                <$core>::params(self)
            }
            fn loop_params(p: &$params) -> &LoopParams {
                &p.loop_params
            }
            fn loop_params_mut(p: &mut $params) -> &mut LoopParams {
                &mut p.loop_params
            }
            fn validate(&self) -> Result<(), String> {
                <$core>::validate(self).map_err(|e| e.to_string())
            }
        }
    };
}
pub(super) use tuned_controller;

/// One of the two shipped variants of a controller FMU: its identifier, its default parameters
/// and whether its outputs are sampled or direct feedthrough.
pub trait Variant<C: TunedController>: Clone + Send + 'static {
    const IDENTIFIER: &'static str;
    const DESCRIPTION: &'static str;
    /// The parameters a fresh instance holds (the start values of the table).
    const DEFAULTS: C::Params;
    /// Direct feedthrough (true) or sampled outputs (false).
    const DIRECT: bool;
}

/// The adapter: parameters, held inputs, the core controller once initialized.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct ControllerFmu<C: TunedController, V: Variant<C>> {
    pub(super) params: C::Params,
    /// The plant state input, FMU order x..ψ, ẋ..ψ̇.
    x: [f64; 12],
    /// The reference input: x_d, y_d, z_d, ψ_d, their rates, their accelerations.
    r: [f64; 12],
    /// Built at fmi2ExitInitializationMode.
    ctrl: Option<C>,
    /// Time of the inputs, s (the current communication point).
    time: f64,
    /// A command saturated longer than this is reported, s.
    saturation_warning_time: f64,
    /// The control step the controller is designed for, s: the discretisation limits are
    /// checked against it at initialization (and against every communication step).
    control_step: f64,
    monitor: Monitor,
    /// Sampled variant: the outputs held since the last step (or since initialization).
    held: Option<ControlOutput>,
    /// Direct variant: the inputs of the sample the host read last since the last step, if
    /// they differ from the current ones (that sample is the one to commit).
    #[allow(clippy::type_complexity)]
    read_with: Option<([f64; 12], [f64; 12])>,
    /// The sample for the current inputs and states, computed on first use.
    #[serde(skip)]
    cache: RefCell<Option<C::Sample>>,
    #[serde(skip)]
    variant: std::marker::PhantomData<V>,
}

impl<C: TunedController, V: Variant<C>> ControllerFmu<C, V> {
    pub(super) fn fresh() -> Self {
        Self {
            params: V::DEFAULTS,
            x: [0.0; 12],
            r: REFERENCE_START,
            ctrl: None,
            time: 0.0,
            saturation_warning_time: SATURATION_WARNING_TIME,
            control_step: crate::core::scenario::CONTROL_STEP,
            monitor: Monitor::default(),
            held: None,
            read_with: None,
            cache: RefCell::new(None),
            variant: std::marker::PhantomData,
        }
    }

    fn inputs(&self) -> (QuadState, ReferenceSample) {
        Self::as_inputs(&self.x, &self.r)
    }

    fn as_inputs(x: &[f64; 12], r: &[f64; 12]) -> (QuadState, ReferenceSample) {
        (
            QuadState::from_array(x),
            ReferenceSample {
                pos: Vector3::new(r[0], r[1], r[2]),
                vel: Vector3::new(r[4], r[5], r[6]),
                acc: Vector3::new(r[8], r[9], r[10]),
                psi: [r[3], r[7], r[11]],
            },
        )
    }

    /// The sample for the current inputs (computed once per input or state change). Before
    /// initialization it comes from a controller built on the current parameters; `None` if
    /// those are invalid.
    fn sample(&self) -> Option<C::Sample> {
        if let Some(smp) = self.cache.borrow().as_ref() {
            return Some(smp.clone());
        }
        let smp = self.evaluate()?;
        *self.cache.borrow_mut() = Some(smp.clone());
        Some(smp)
    }

    /// The sample of the current inputs, evaluated (not cached).
    fn evaluate(&self) -> Option<C::Sample> {
        let (x, r) = self.inputs();
        Some(match &self.ctrl {
            Some(c) => c.evaluate(self.time, &x, &r),
            None => C::build(&self.params).ok()?.evaluate(self.time, &x, &r),
        })
    }

    /// `f` of the outputs for the current inputs (0 before initialization with invalid
    /// parameters).
    fn with_evaluated<R>(&self, f: impl FnOnce(&ControlOutput) -> R) -> R {
        if let Some(smp) = self.cache.borrow().as_ref() {
            return f(C::output_of(smp));
        }
        match self.sample() {
            Some(smp) => f(C::output_of(&smp)),
            None => f(&ControlOutput::default()),
        }
    }

    /// `f` of the outputs the host reads: the held ones (sampled variant, once initialized) or
    /// those of the current inputs (direct variant, and both before initialization). Each
    /// output variable reads one field through it (no copy of the whole output).
    pub(super) fn with_out<R>(&self, f: impl FnOnce(&ControlOutput) -> R) -> R {
        match &self.held {
            Some(o) if !V::DIRECT => f(o),
            _ => self.with_evaluated(f),
        }
    }

    /// What a read of an output does besides returning it: the direct variant remembers
    /// the inputs of the sample read, to commit that one.
    pub(super) fn note_read(&mut self) {
        if V::DIRECT && self.ctrl.is_some() {
            self.read_with = Some((self.x, self.r));
        }
    }

    pub(super) fn invalidate(&mut self) {
        *self.cache.get_mut() = None;
    }

    /// Every parameter as initialization checks it (a restored state is checked the same
    /// way): the adapter's own and the controller's, at the control step. The controller they
    /// build.
    fn validated(&self) -> Result<C, String> {
        let w = self.saturation_warning_time;
        if !(w > 0.0 && w.is_finite()) {
            return Err(format!(
                "invalid parameter saturation_warning_time: must be finite and > 0, got {w}"
            ));
        }
        let ctrl = C::build(&self.params).map_err(|e| e.to_string())?;
        ctrl.validate_step(self.control_step)
            .map_err(|e| format!("{e} (control_step = {} s)", self.control_step))?;
        Ok(ctrl)
    }

    pub(super) fn init(&mut self) -> Result<(), String> {
        let ctrl = self.validated()?;
        self.ctrl = Some(ctrl);
        self.invalidate();
        self.held = (!V::DIRECT).then(|| self.with_evaluated(|o| *o));
        Ok(())
    }

    pub(super) fn step(&mut self, t: f64, h: f64) -> Result<Warnings, StepFailure> {
        let fail = |m: String| StepFailure::Error(m);
        let Some(ctrl) = &self.ctrl else {
            return Err(fail("controller not initialized".into()));
        };
        // The direct variant commits the sample the host read (and could pass on), if the
        // inputs changed after that read; otherwise, and in the sampled variant, the sample
        // of the current inputs.
        let smp = match self.read_with.take() {
            Some((x, r)) if V::DIRECT && (x, r) != (self.x, self.r) => {
                let (xs, rs) = Self::as_inputs(&x, &r);
                ctrl.evaluate(self.time, &xs, &rs)
            }
            // the cached sample is dropped right after the commit: taken, not cloned
            _ => match self.cache.get_mut().take() {
                Some(smp) => smp,
                None => self
                    .evaluate()
                    .ok_or_else(|| fail("controller not initialized".into()))?,
            },
        };
        let o = C::output_of(&smp);
        sane_command(&o.command).map_err(fail)?;
        let warnings = self.monitor.observe(o, t, h, self.saturation_warning_time);
        if let Some(c) = self.ctrl.as_mut() {
            c.commit(t, h, &smp);
            c.check_state()
                .map_err(|e| fail(format!("controller stopped: {e}")))?;
        }
        self.invalidate();
        if !V::DIRECT {
            self.held = Some(*C::output_of(&smp));
        }
        Ok(warnings)
    }

    /// A communication step the discretisation cannot take is refused before the step.
    pub(super) fn check_step(&self, h: f64) -> Result<(), String> {
        match &self.ctrl {
            Some(c) => c
                .validate_step(h)
                .map_err(|e| format!("communication step {h} s: {e}")),
            None => Ok(()),
        }
    }

    pub(super) fn set_time(&mut self, t: f64) {
        self.time = t;
        self.invalidate();
    }

    pub(super) fn validate_restored(&self, initialized: bool) -> Result<(), String> {
        self.monitor.validate()?;
        super::finite("plant state input", &self.x)?;
        super::finite("reference input", &self.r)?;
        if let Some((x, r)) = &self.read_with {
            super::finite("inputs read", &[&x[..], &r[..]].concat())?;
        }
        if !initialized {
            // The parameters of a state saved before initialization are as the host set them
            // (the session checks them as fmi2SetReal does); fmi2ExitInitializationMode
            // validates them, as it would have without the save.
            return match (&self.ctrl, &self.held, &self.read_with) {
                (None, None, None) => Ok(()),
                (Some(_), _, _) => Err("a controller exists before initialization".into()),
                _ => Err("held outputs or a read sample before initialization".into()),
            };
        }
        // The held outputs need not be finite: those of parameters that compute NaN are held
        // as computed, and refused when read.
        self.validated()?;
        match &self.ctrl {
            Some(c) if c.params() != &self.params => {
                Err("the controller's parameters differ from the FMU's".into())
            }
            Some(c) => TunedController::validate(c),
            None => Err("no controller after initialization".into()),
        }
    }
}

choices!(AttitudeDerivatives {
    CommandFilter => "command_filter",
    Zero => "zero",
});
choices!(FilterInput {
    Current => "current",
    Previous => "previous",
});
choices!(FilterDiscretisation {
    ForwardEuler => "forward_euler",
    ExactZoh => "exact_zoh",
    ExactZohMeanAcceleration => "exact_zoh_mean_acceleration",
});

pub(super) type Cf<C, V> = Field<ControllerFmu<C, V>>;

/// The number of fields every controller shares ([`common_fields`]).
pub(super) const COMMON: usize = 69;

const LP: LoopParams = LoopParams::DEFAULT;

/// Start values of the reference inputs: the section-4 helix at t = 0 (x_d, y_d, z_d, psi_d,
/// their rates, their accelerations), so that a master that starts its connectors at the
/// start values gives the controller a consistent first sample (a unit test checks them
/// against `Helix::DEFAULT.at(0)`).
pub(super) const REFERENCE_START: [f64; 12] =
    [0.5, 0.5, 0.5, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0];
/// Default of `saturation_warning_time`, s.
const SATURATION_WARNING_TIME: f64 = 0.5;

/// A loop parameter of [`LoopParams`] at `$($path)+`, starting at `LoopParams::DEFAULT`.
macro_rules! loop_param {
    ($name:literal, $unit:literal, $desc:literal, $($path:tt)+) => {
        Cf::<C, V>::real_param(
            $name,
            $unit,
            $desc,
            LP.$($path)+,
            |m| C::loop_params(&m.params).$($path)+,
            |m, v| C::loop_params_mut(&mut m.params).$($path)+ = v,
        )
    };
}

/// What an output depends on: every input (direct variant) or none (sampled); initially,
/// on every known either way (the first outputs come from the inputs at initialization and
/// every gain).
pub(super) const fn output_deps(direct: bool) -> Deps {
    if direct {
        Deps::AllInputs
    } else {
        Deps::None
    }
}

/// A Real output of the shared [`ControlOutput`].
macro_rules! out {
    ($name:literal, $unit:literal, $desc:literal, $($path:tt)+) => {
        Cf::<C, V>::real_output($name, $unit, $desc, |m| m.with_out(|o| o.$($path)+))
            .depends($crate::model::models::controller::output_deps(V::DIRECT))
            .initially_depends_on_all()
    };
}

/// A Boolean output of the shared [`ControlOutput`].
macro_rules! flag {
    ($name:literal, $desc:literal, $($path:tt)+) => {
        Cf::<C, V>::bool_output($name, $desc, |m| m.with_out(|o| o.$($path)+))
            .depends($crate::model::models::controller::output_deps(V::DIRECT))
            .initially_depends_on_all()
    };
}
pub(super) use {flag, out};

/// The fields every controller has, in this order: inputs, outputs, loop parameters.
pub(super) const fn common_fields<C: TunedController, V: Variant<C>>() -> [Cf<C, V>; COMMON] {
    [
        real_input!(ControllerFmu<C, V>, "x", "m", "Plant state: position x", x[0]),
        real_input!(ControllerFmu<C, V>, "y", "m", "Plant state: position y", x[1]),
        real_input!(
            ControllerFmu<C, V>,
            "z",
            "m",
            "Plant state: altitude z (up)",
            x[2]
        ),
        real_input!(
            ControllerFmu<C, V>,
            "phi",
            "rad",
            "Plant state: roll angle",
            x[3]
        ),
        real_input!(
            ControllerFmu<C, V>,
            "theta",
            "rad",
            "Plant state: pitch angle",
            x[4]
        ),
        real_input!(
            ControllerFmu<C, V>,
            "psi",
            "rad",
            "Plant state: yaw angle",
            x[5]
        ),
        real_input!(
            ControllerFmu<C, V>,
            "dx",
            "m/s",
            "Plant state: velocity dx/dt",
            x[6]
        ),
        real_input!(
            ControllerFmu<C, V>,
            "dy",
            "m/s",
            "Plant state: velocity dy/dt",
            x[7]
        ),
        real_input!(
            ControllerFmu<C, V>,
            "dz",
            "m/s",
            "Plant state: velocity dz/dt",
            x[8]
        ),
        real_input!(
            ControllerFmu<C, V>,
            "dphi",
            "rad/s",
            "Plant state: roll rate dphi/dt",
            x[9]
        ),
        real_input!(
            ControllerFmu<C, V>,
            "dtheta",
            "rad/s",
            "Plant state: pitch rate dtheta/dt",
            x[10]
        ),
        real_input!(
            ControllerFmu<C, V>,
            "dpsi",
            "rad/s",
            "Plant state: yaw rate dpsi/dt",
            x[11]
        ),
        real_input!(ControllerFmu<C, V>, "x_d", "m", "Reference x_d", r[0])
        .start_real(REFERENCE_START[0]),
        real_input!(ControllerFmu<C, V>, "y_d", "m", "Reference y_d", r[1])
        .start_real(REFERENCE_START[1]),
        real_input!(ControllerFmu<C, V>, "z_d", "m", "Reference z_d", r[2])
        .start_real(REFERENCE_START[2]),
        real_input!(
            ControllerFmu<C, V>,
            "psi_d",
            "rad",
            "Reference yaw psi_d",
            r[3]
        )
        .start_real(REFERENCE_START[3]),
        real_input!(
            ControllerFmu<C, V>,
            "dx_d",
            "m/s",
            "Reference rate dx_d/dt",
            r[4]
        )
        .start_real(REFERENCE_START[4]),
        real_input!(
            ControllerFmu<C, V>,
            "dy_d",
            "m/s",
            "Reference rate dy_d/dt",
            r[5]
        )
        .start_real(REFERENCE_START[5]),
        real_input!(
            ControllerFmu<C, V>,
            "dz_d",
            "m/s",
            "Reference rate dz_d/dt",
            r[6]
        )
        .start_real(REFERENCE_START[6]),
        real_input!(
            ControllerFmu<C, V>,
            "dpsi_d",
            "rad/s",
            "Reference rate dpsi_d/dt",
            r[7]
        )
        .start_real(REFERENCE_START[7]),
        real_input!(
            ControllerFmu<C, V>,
            "ddx_d",
            "m/s2",
            "Reference acceleration d2x_d/dt2",
            r[8]
        )
        .start_real(REFERENCE_START[8]),
        real_input!(
            ControllerFmu<C, V>,
            "ddy_d",
            "m/s2",
            "Reference acceleration d2y_d/dt2",
            r[9]
        )
        .start_real(REFERENCE_START[9]),
        real_input!(
            ControllerFmu<C, V>,
            "ddz_d",
            "m/s2",
            "Reference acceleration d2z_d/dt2",
            r[10]
        )
        .start_real(REFERENCE_START[10]),
        real_input!(
            ControllerFmu<C, V>,
            "ddpsi_d",
            "rad/s2",
            "Reference acceleration d2psi_d/dt2",
            r[11]
        )
        .start_real(REFERENCE_START[11]),
        out!(
            "U1",
            "N",
            "Commanded total thrust U1 (before saturation; the plant saturates)",
            command.u1
        ),
        out!(
            "U_phi",
            "N.m",
            "Commanded roll torque U_phi (before saturation)",
            command.u_phi
        ),
        out!(
            "U_theta",
            "N.m",
            "Commanded pitch torque U_theta (before saturation)",
            command.u_theta
        ),
        out!(
            "U_psi",
            "N.m",
            "Commanded yaw torque U_psi (before saturation)",
            command.u_psi
        ),
        out!("phi_d", "rad", "Roll command of eq. (4)", phi_d),
        out!("theta_d", "rad", "Pitch command of eq. (4)", theta_d),
        out!("e_x", "m", "Tracking error x - x_d", error[0]),
        out!("e_y", "m", "Tracking error y - y_d", error[1]),
        out!("e_z", "m", "Tracking error z - z_d", error[2]),
        out!(
            "e_phi",
            "rad",
            "Tracking error phi - phi_d (filtered command)",
            error[3]
        ),
        out!(
            "e_theta",
            "rad",
            "Tracking error theta - theta_d (filtered command)",
            error[4]
        ),
        out!("e_psi", "rad", "Tracking error psi - psi_d", error[5]),
        out!(
            "s_x",
            "",
            "Sliding variable / feedback signal of the x channel",
            s[0]
        ),
        out!(
            "s_y",
            "",
            "Sliding variable / feedback signal of the y channel",
            s[1]
        ),
        out!(
            "s_z",
            "",
            "Sliding variable / feedback signal of the z channel",
            s[2]
        ),
        out!(
            "s_phi",
            "",
            "Sliding variable / feedback signal of the phi channel",
            s[3]
        ),
        out!(
            "s_theta",
            "",
            "Sliding variable / feedback signal of the theta channel",
            s[4]
        ),
        out!(
            "s_psi",
            "",
            "Sliding variable / feedback signal of the psi channel",
            s[5]
        ),
        flag!(
            "sat_U1",
            "U1 command outside its saturation limits",
            saturated[0]
        ),
        flag!(
            "sat_U_phi",
            "U_phi command outside its saturation limits",
            saturated[1]
        ),
        flag!(
            "sat_U_theta",
            "U_theta command outside its saturation limits",
            saturated[2]
        ),
        flag!(
            "sat_U_psi",
            "U_psi command outside its saturation limits",
            saturated[3]
        ),
        flag!(
            "uz_floored",
            "U_z fell below the floor of eq. (4)",
            uz_floored
        ),
        Cf::<C, V>::bool_output(
            "saturation_lasting",
            "Some command has been saturated for longer than saturation_warning_time (a warning is logged when it begins)",
            |m| m.monitor.saturation_lasting(),
        )
        .depends(output_deps(V::DIRECT))
        .initially_depends_on_all(),
        Cf::<C, V>::real_param(
            "control_step",
            "s",
            "The control step the controller is designed for: its discretisation limits are checked against it at initialization, and against every communication step",
            crate::core::scenario::CONTROL_STEP,
            |m| m.control_step,
            |m, v| m.control_step = v,
        ),
        Cf::<C, V>::choice_param(
            "filter_discretisation",
            "How the attitude command filter is advanced over a step (docs/paper-notes.md)",
            LP.filter_discretisation.choice_names(),
            LP.filter_discretisation.choice_index(),
            |m| C::loop_params(&m.params).filter_discretisation.choice_index(),
            |m, v| {
                let lp = C::loop_params_mut(&mut m.params);
                lp.filter_discretisation = lp.filter_discretisation.choice_from_index(v)
            },
        ),
        Cf::<C, V>::choice_param(
            "filter_input",
            "Which raw attitude command drives the command filter: the current sample's, or the previous one's (a strictly proper filter)",
            LP.filter_input.choice_names(),
            LP.filter_input.choice_index(),
            |m| C::loop_params(&m.params).filter_input.choice_index(),
            |m, v| {
                let lp = C::loop_params_mut(&mut m.params);
                lp.filter_input = lp.filter_input.choice_from_index(v)
            },
        ),
        Cf::<C, V>::real_param(
            "saturation_warning_time",
            "s",
            "A command saturated for this long is reported (one fmi2Warning per episode)",
            SATURATION_WARNING_TIME,
            |m| m.saturation_warning_time,
            |m, v| m.saturation_warning_time = v,
        ),
        loop_param!("m", "kg", "Vehicle mass assumed by the controller", m),
        loop_param!("g", "m/s2", "Gravitational acceleration", g),
        loop_param!("I_x", "kg.m2", "Moment of inertia about x", inertia[0]),
        loop_param!("I_y", "kg.m2", "Moment of inertia about y", inertia[1]),
        loop_param!("I_z", "kg.m2", "Moment of inertia about z", inertia[2]),
        loop_param!(
            "U1_min",
            "N",
            "Lower thrust limit known to the controller (eq. (2))",
            saturation.u1[0]
        ),
        loop_param!(
            "U1_max",
            "N",
            "Upper thrust limit known to the controller (eq. (2))",
            saturation.u1[1]
        ),
        loop_param!(
            "U_phi_min",
            "N.m",
            "Lower roll torque limit (eq. (2))",
            saturation.u_phi[0]
        ),
        loop_param!(
            "U_phi_max",
            "N.m",
            "Upper roll torque limit (eq. (2))",
            saturation.u_phi[1]
        ),
        loop_param!(
            "U_theta_min",
            "N.m",
            "Lower pitch torque limit (eq. (2))",
            saturation.u_theta[0]
        ),
        loop_param!(
            "U_theta_max",
            "N.m",
            "Upper pitch torque limit (eq. (2))",
            saturation.u_theta[1]
        ),
        loop_param!(
            "U_psi_min",
            "N.m",
            "Lower yaw torque limit (eq. (2))",
            saturation.u_psi[0]
        ),
        loop_param!(
            "U_psi_max",
            "N.m",
            "Upper yaw torque limit (eq. (2))",
            saturation.u_psi[1]
        ),
        loop_param!(
            "uz_min_fraction",
            "",
            "Floor of U_z in eq. (4), fraction of m*g, in (0, 1)",
            uz_min_fraction
        ),
        loop_param!(
            "filter_omega",
            "1/s",
            "Natural frequency of the attitude command filter",
            filter_omega
        ),
        loop_param!(
            "filter_zeta",
            "",
            "Damping ratio of the attitude command filter",
            filter_zeta
        ),
        Cf::<C, V>::choice_param(
            "attitude_derivatives",
            "Derivatives of phi_d, theta_d",
            LP.attitude_derivatives.choice_names(),
            LP.attitude_derivatives.choice_index(),
            |m| {
                C::loop_params(&m.params)
                    .attitude_derivatives
                    .choice_index()
            },
            |m, v| {
                let lp = C::loop_params_mut(&mut m.params);
                lp.attitude_derivatives = lp.attitude_derivatives.choice_from_index(v)
            },
        ),
    ]
}

/// Implements [`Model`] for one variant of a controller adapter: the marker type `$v` with its
/// identifier, description, defaults and structure, and its table (`$own`: a const fn giving
/// the controller's own fields for a variant).
macro_rules! controller_model {
    ($core:ty, $v:ident, $id:literal, $desc:literal, $defaults:expr, $direct:expr, $own:ident) => {
        #[derive(Clone)]
        pub struct $v;

        impl Variant<$core> for $v {
            const IDENTIFIER: &'static str = $id;
            const DESCRIPTION: &'static str = $desc;
            const DEFAULTS: <$core as TunedController>::Params = $defaults;
            const DIRECT: bool = $direct;
        }

        impl Model for ControllerFmu<$core, $v> {
            const IDENTIFIER: &'static str = $id;
            const DESCRIPTION: &'static str = $desc;
            const DEFAULT_EXPERIMENT: DefaultExperiment = super::PAPER_EXPERIMENT;
            const FIELDS: &'static [Field<Self>] = &{
                const OWN: &[Field<ControllerFmu<$core, $v>>] = &$own::<$v>();
                $crate::model::table::concat::<_, { COMMON + OWN.len() }>(
                    &common_fields::<$core, $v>(),
                    OWN,
                )
            };
            const STATE_VERSION: u32 = 1;
            fn new() -> Self {
                Self::fresh()
            }
            fn set_time(&mut self, t: f64) {
                ControllerFmu::set_time(self, t)
            }
            fn inputs_changed(&mut self) {
                self.invalidate()
            }
            fn outputs_read(&mut self) {
                self.note_read()
            }
            fn control_output(&self, out: &mut $crate::core::ControlOutput) -> bool {
                self.with_out(|o| *out = *o);
                true
            }
            fn exit_initialization(&mut self) -> Result<(), String> {
                self.init()
            }
            fn check_step(&self, _t: f64, h: f64) -> Result<(), String> {
                ControllerFmu::check_step(self, h)
            }
            fn do_step(&mut self, t: f64, h: f64) -> Result<Warnings, StepFailure> {
                self.step(t, h)
            }
            fn validate_restored(&self, initialized: bool) -> Result<(), String> {
                ControllerFmu::validate_restored(self, initialized)
            }
        }
    };
}
pub(super) use controller_model;

#[cfg(test)]
mod tests {
    use super::REFERENCE_START;
    use crate::core::reference::Helix;

    #[test]
    fn reference_start_values_are_the_helix_at_t0() {
        let r = Helix::DEFAULT.at(0.0);
        let want = [
            r.pos.x, r.pos.y, r.pos.z, r.psi[0], r.vel.x, r.vel.y, r.vel.z, r.psi[1], r.acc.x,
            r.acc.y, r.acc.z, r.psi[2],
        ];
        assert_eq!(REFERENCE_START, want);
    }
}
