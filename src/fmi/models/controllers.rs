//! `PPASMC`, `ASMC`, `APID`: the three controllers as FMUs. They share one adapter type and
//! one interface: the 12 plant states and the reference as inputs, the four commands, the
//! attitude commands and diagnostics as outputs (direct feedthrough), the controller's gains
//! as fixed parameters. Internal states advance in `fmi2DoStep` with the inputs held.

use super::table::{
    self, bool_output, int_param, real_input, real_output, real_param, table_accessors,
};
use crate::core::apid::{Apid, ApidParams};
use crate::core::asmc::{Asmc, AsmcParams};
use crate::core::cascade::AttitudeDerivatives;
use crate::core::ppasmc::envelope::CompensationDenominator;
use crate::core::ppasmc::observer::RbfInput;
use crate::core::ppasmc::reaching_law::ChiForm;
use crate::core::ppasmc::{AntiWindupInput, Ppasmc, PpasmcParams};
use crate::core::{ControlOutput, Controller, ParamError, QuadState, ReferenceSample};
use crate::fmi::model::{DefaultExperiment, FmuModel};
use crate::fmi::variable::{ValueReference, VarType, Variability, Variable};
use nalgebra::Vector3;
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::cell::RefCell;
use std::collections::BTreeMap;

/// A core controller the adapter can build from its parameters.
pub trait TunedController: Controller + Serialize + DeserializeOwned + Send + 'static {
    type Params: Copy + Serialize + DeserializeOwned + Send + 'static;
    const DEFAULT: Self::Params;
    fn build(p: &Self::Params) -> Result<Self, ParamError>;
}

impl TunedController for Ppasmc {
    type Params = PpasmcParams;
    const DEFAULT: PpasmcParams = PpasmcParams::DEFAULT;
    fn build(p: &PpasmcParams) -> Result<Self, ParamError> {
        Ppasmc::new(*p)
    }
}

impl TunedController for Asmc {
    type Params = AsmcParams;
    const DEFAULT: AsmcParams = AsmcParams::DEFAULT;
    fn build(p: &AsmcParams) -> Result<Self, ParamError> {
        Asmc::new(*p)
    }
}

impl TunedController for Apid {
    type Params = ApidParams;
    const DEFAULT: ApidParams = ApidParams::DEFAULT;
    fn build(p: &ApidParams) -> Result<Self, ParamError> {
        Apid::new(*p)
    }
}

/// The adapter: parameters, held inputs, the core controller once initialized.
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct ControllerFmu<C: TunedController> {
    params: C::Params,
    /// The plant state input, FMU order x..ψ, ẋ..ψ̇.
    x: [f64; 12],
    /// The reference input: x_d, y_d, z_d, ψ_d, their rates, their accelerations.
    r: [f64; 12],
    /// Built at fmi2ExitInitializationMode.
    ctrl: Option<C>,
    /// Time of the inputs, s (the last communication point).
    time: f64,
    /// Option parameters last set to a value outside their range: name → message. A later
    /// valid value of the same option removes its entry.
    bad_options: BTreeMap<String, String>,
    /// The sample for the current inputs and states, computed on first use.
    #[serde(skip)]
    cache: RefCell<Option<C::Sample>>,
}

impl<C: TunedController> ControllerFmu<C> {
    fn fresh() -> Self {
        Self {
            params: C::DEFAULT,
            x: [0.0; 12],
            r: [0.0; 12],
            ctrl: None,
            time: 0.0,
            bad_options: BTreeMap::new(),
            cache: RefCell::new(None),
        }
    }

    fn inputs(&self) -> (QuadState, ReferenceSample) {
        let r = &self.r;
        (
            QuadState::from_array(&self.x),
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
        let (x, r) = self.inputs();
        let smp = match &self.ctrl {
            Some(c) => c.evaluate(self.time, &x, &r),
            None => C::build(&self.params).ok()?.evaluate(self.time, &x, &r),
        };
        *self.cache.borrow_mut() = Some(smp.clone());
        Some(smp)
    }

    /// The outputs for the current inputs (0 before initialization with invalid parameters).
    fn out(&self) -> ControlOutput {
        if let Some(smp) = self.cache.borrow().as_ref() {
            return *C::output_of(smp);
        }
        self.sample()
            .map_or(ControlOutput::default(), |smp| *C::output_of(&smp))
    }

    fn invalidate(&mut self) {
        *self.cache.get_mut() = None;
    }

    fn init(&mut self) -> Result<(), String> {
        if let Some(e) = self.bad_options.values().next() {
            return Err(e.clone());
        }
        self.ctrl = Some(C::build(&self.params).map_err(|e| e.to_string())?);
        self.invalidate();
        Ok(())
    }

    fn step(&mut self, t: f64, h: f64) -> Result<(), String> {
        if self.ctrl.is_none() {
            return Err("controller not initialized".into());
        }
        let smp = self.sample().ok_or("controller not initialized")?;
        let o = C::output_of(&smp);
        if let Some(bad) = o.command.to_array().iter().find(|v| !v.is_finite()) {
            return Err(format!(
                "controller command is not finite ({bad}) at t = {t}"
            ));
        }
        if let Some(c) = self.ctrl.as_mut() {
            c.commit(t, h, &smp);
        }
        self.time = t + h;
        self.invalidate();
        Ok(())
    }

    fn set_option<T>(
        &mut self,
        name: &str,
        v: i32,
        choices: &[T],
        set: impl FnOnce(&mut C::Params, T),
    ) where
        T: Copy,
    {
        match usize::try_from(v).ok().and_then(|i| choices.get(i)) {
            Some(&c) => {
                set(&mut self.params, c);
                self.bad_options.remove(name);
            }
            None => {
                self.bad_options.insert(
                    name.to_string(),
                    format!("{name} must be in 0..={}, got {v}", choices.len() - 1),
                );
            }
        }
    }
}

impl<C: TunedController> ControllerFmu<C> {
    /// An Integer count or exponent: a negative value is kept as an error for
    /// fmi2ExitInitializationMode (naming the value given), others go to the core parameters,
    /// which validate the rest.
    fn set_count(&mut self, name: &str, v: i32, set: impl FnOnce(&mut C::Params, u32)) {
        match u32::try_from(v) {
            Ok(n) => {
                set(&mut self.params, n);
                self.bad_options.remove(name);
            }
            Err(_) => {
                self.bad_options
                    .insert(name.to_string(), format!("{name} must be >= 0, got {v}"));
            }
        }
    }
}

/// Value references of the 24 inputs (every output depends on all of them).
const INPUTS: [ValueReference; 24] = table::first_n::<24>();

/// The part of the table every controller shares (inputs, outputs, loop parameters), followed
/// by the controller's own fields.
macro_rules! controller_fields {
    ($model:ty, $default:expr, [$($extra:expr),* $(,)?]) => {
        [
            real_input!("x", "m", "Plant state: position x", x[0]),
            real_input!("y", "m", "Plant state: position y", x[1]),
            real_input!("z", "m", "Plant state: altitude z (up)", x[2]),
            real_input!("phi", "rad", "Plant state: roll angle", x[3]),
            real_input!("theta", "rad", "Plant state: pitch angle", x[4]),
            real_input!("psi", "rad", "Plant state: yaw angle", x[5]),
            real_input!("dx", "m/s", "Plant state: velocity dx/dt", x[6]),
            real_input!("dy", "m/s", "Plant state: velocity dy/dt", x[7]),
            real_input!("dz", "m/s", "Plant state: velocity dz/dt", x[8]),
            real_input!("dphi", "rad/s", "Plant state: roll rate dphi/dt", x[9]),
            real_input!("dtheta", "rad/s", "Plant state: pitch rate dtheta/dt", x[10]),
            real_input!("dpsi", "rad/s", "Plant state: yaw rate dpsi/dt", x[11]),
            real_input!("x_d", "m", "Reference x_d", r[0]),
            real_input!("y_d", "m", "Reference y_d", r[1]),
            real_input!("z_d", "m", "Reference z_d", r[2]),
            real_input!("psi_d", "rad", "Reference yaw psi_d", r[3]),
            real_input!("dx_d", "m/s", "Reference rate dx_d/dt", r[4]),
            real_input!("dy_d", "m/s", "Reference rate dy_d/dt", r[5]),
            real_input!("dz_d", "m/s", "Reference rate dz_d/dt", r[6]),
            real_input!("dpsi_d", "rad/s", "Reference rate dpsi_d/dt", r[7]),
            real_input!("ddx_d", "m/s2", "Reference acceleration d2x_d/dt2", r[8]),
            real_input!("ddy_d", "m/s2", "Reference acceleration d2y_d/dt2", r[9]),
            real_input!("ddz_d", "m/s2", "Reference acceleration d2z_d/dt2", r[10]),
            real_input!("ddpsi_d", "rad/s2", "Reference acceleration d2psi_d/dt2", r[11]),
            real_output!("U1", "N", "Commanded total thrust U1 (before saturation; the plant saturates)", &INPUTS, |m: &$model| m.out().command.u1),
            real_output!("U_phi", "N.m", "Commanded roll torque U_phi (before saturation)", &INPUTS, |m: &$model| m.out().command.u_phi),
            real_output!("U_theta", "N.m", "Commanded pitch torque U_theta (before saturation)", &INPUTS, |m: &$model| m.out().command.u_theta),
            real_output!("U_psi", "N.m", "Commanded yaw torque U_psi (before saturation)", &INPUTS, |m: &$model| m.out().command.u_psi),
            real_output!("phi_d", "rad", "Roll command of eq. (4)", &INPUTS, |m: &$model| m.out().phi_d),
            real_output!("theta_d", "rad", "Pitch command of eq. (4)", &INPUTS, |m: &$model| m.out().theta_d),
            real_output!("e_x", "m", "Tracking error x - x_d", &INPUTS, |m: &$model| m.out().error[0]),
            real_output!("e_y", "m", "Tracking error y - y_d", &INPUTS, |m: &$model| m.out().error[1]),
            real_output!("e_z", "m", "Tracking error z - z_d", &INPUTS, |m: &$model| m.out().error[2]),
            real_output!("e_phi", "rad", "Tracking error phi - phi_d (filtered command)", &INPUTS, |m: &$model| m.out().error[3]),
            real_output!("e_theta", "rad", "Tracking error theta - theta_d (filtered command)", &INPUTS, |m: &$model| m.out().error[4]),
            real_output!("e_psi", "rad", "Tracking error psi - psi_d", &INPUTS, |m: &$model| m.out().error[5]),
            real_output!("s_x", "", "Sliding variable / feedback signal of the x channel", &INPUTS, |m: &$model| m.out().s[0]),
            real_output!("s_y", "", "Sliding variable / feedback signal of the y channel", &INPUTS, |m: &$model| m.out().s[1]),
            real_output!("s_z", "", "Sliding variable / feedback signal of the z channel", &INPUTS, |m: &$model| m.out().s[2]),
            real_output!("s_phi", "", "Sliding variable / feedback signal of the phi channel", &INPUTS, |m: &$model| m.out().s[3]),
            real_output!("s_theta", "", "Sliding variable / feedback signal of the theta channel", &INPUTS, |m: &$model| m.out().s[4]),
            real_output!("s_psi", "", "Sliding variable / feedback signal of the psi channel", &INPUTS, |m: &$model| m.out().s[5]),
            bool_output!("sat_U1", "U1 command outside its saturation limits", &INPUTS, |m: &$model| m.out().saturated[0]),
            bool_output!("sat_U_phi", "U_phi command outside its saturation limits", &INPUTS, |m: &$model| m.out().saturated[1]),
            bool_output!("sat_U_theta", "U_theta command outside its saturation limits", &INPUTS, |m: &$model| m.out().saturated[2]),
            bool_output!("sat_U_psi", "U_psi command outside its saturation limits", &INPUTS, |m: &$model| m.out().saturated[3]),
            bool_output!("uz_floored", "U_z fell below the floor of eq. (4)", &INPUTS, |m: &$model| m.out().uz_floored),
            real_param!($default, "m", "kg", "Vehicle mass assumed by the controller", params.loop_params.m),
            real_param!($default, "g", "m/s2", "Gravitational acceleration", params.loop_params.g),
            real_param!($default, "I_x", "kg.m2", "Moment of inertia about x", params.loop_params.inertia[0]),
            real_param!($default, "I_y", "kg.m2", "Moment of inertia about y", params.loop_params.inertia[1]),
            real_param!($default, "I_z", "kg.m2", "Moment of inertia about z", params.loop_params.inertia[2]),
            real_param!($default, "U1_min", "N", "Lower thrust limit known to the controller (eq. (2))", params.loop_params.saturation.u1[0]),
            real_param!($default, "U1_max", "N", "Upper thrust limit known to the controller (eq. (2))", params.loop_params.saturation.u1[1]),
            real_param!($default, "U_phi_min", "N.m", "Lower roll torque limit (eq. (2))", params.loop_params.saturation.u_phi[0]),
            real_param!($default, "U_phi_max", "N.m", "Upper roll torque limit (eq. (2))", params.loop_params.saturation.u_phi[1]),
            real_param!($default, "U_theta_min", "N.m", "Lower pitch torque limit (eq. (2))", params.loop_params.saturation.u_theta[0]),
            real_param!($default, "U_theta_max", "N.m", "Upper pitch torque limit (eq. (2))", params.loop_params.saturation.u_theta[1]),
            real_param!($default, "U_psi_min", "N.m", "Lower yaw torque limit (eq. (2))", params.loop_params.saturation.u_psi[0]),
            real_param!($default, "U_psi_max", "N.m", "Upper yaw torque limit (eq. (2))", params.loop_params.saturation.u_psi[1]),
            real_param!($default, "uz_min_fraction", "", "Floor of U_z in eq. (4), fraction of m*g, in (0, 1)", params.loop_params.uz_min_fraction),
            real_param!($default, "filter_omega", "1/s", "Natural frequency of the attitude command filter", params.loop_params.filter_omega),
            real_param!($default, "filter_zeta", "", "Damping ratio of the attitude command filter", params.loop_params.filter_zeta),
            int_param!("attitude_derivatives", "Derivatives of phi_d, theta_d: 0 command filter, 1 zero", 0,
                |m: &$model| match m.params.loop_params.attitude_derivatives { AttitudeDerivatives::CommandFilter => 0, AttitudeDerivatives::Zero => 1 },
                |m: &mut $model, v| m.set_option("attitude_derivatives", v, &[AttitudeDerivatives::CommandFilter, AttitudeDerivatives::Zero], |p, c| p.loop_params.attitude_derivatives = c)),
            $($extra),*
        ]
    };
}

const DEFAULT_EXPERIMENT: DefaultExperiment = super::PAPER_EXPERIMENT;

/// Implements [`FmuModel`] for one controller adapter from its table.
macro_rules! controller_fmu {
    ($model:ty, $id:literal, $desc:literal, $fields:ident, $vars:ident) => {
        static $vars: [Variable; $fields.len()] =
            table::outputs_initially_depend_on_all(table::variables($fields));
        impl FmuModel for $model {
            const IDENTIFIER: &'static str = $id;
            const DESCRIPTION: &'static str = $desc;
            const VARIABLES: &'static [Variable] = &$vars;
            const DEFAULT_EXPERIMENT: DefaultExperiment = DEFAULT_EXPERIMENT;
            fn new() -> Self {
                Self::fresh()
            }
            table_accessors!($fields);
            fn set_start_time(&mut self, start: f64) {
                self.time = start;
                self.invalidate();
            }
            fn exit_initialization(&mut self) -> Result<(), String> {
                self.init()
            }
            fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
                self.step(t, h)
            }
        }
    };
}

pub type PpasmcFmu = ControllerFmu<Ppasmc>;
pub type AsmcFmu = ControllerFmu<Asmc>;
pub type ApidFmu = ControllerFmu<Apid>;

const PP: PpasmcParams = PpasmcParams::DEFAULT;

const PPASMC_FIELDS: &[table::Field<PpasmcFmu>] = &controller_fields!(PpasmcFmu, PP, [
    real_output!("d_hat_x", "m/s2", "RBF disturbance estimate, x channel (eq. (17))", &INPUTS, |m: &PpasmcFmu| m.out().d_hat[0]),
    real_output!("d_hat_y", "m/s2", "RBF disturbance estimate, y channel (eq. (17))", &INPUTS, |m: &PpasmcFmu| m.out().d_hat[1]),
    real_output!("d_hat_z", "m/s2", "RBF disturbance estimate, z channel (eq. (17))", &INPUTS, |m: &PpasmcFmu| m.out().d_hat[2]),
    real_output!("d_hat_phi", "rad/s2", "RBF disturbance estimate, phi channel (eq. (17))", &INPUTS, |m: &PpasmcFmu| m.out().d_hat[3]),
    real_output!("d_hat_theta", "rad/s2", "RBF disturbance estimate, theta channel (eq. (17))", &INPUTS, |m: &PpasmcFmu| m.out().d_hat[4]),
    real_output!("d_hat_psi", "rad/s2", "RBF disturbance estimate, psi channel (eq. (17))", &INPUTS, |m: &PpasmcFmu| m.out().d_hat[5]),
    real_output!("xi_x", "N.s", "Anti-windup auxiliary state, x channel (eq. (19))", &INPUTS, |m: &PpasmcFmu| m.out().xi[0]),
    real_output!("xi_y", "N.s", "Anti-windup auxiliary state, y channel (eq. (19))", &INPUTS, |m: &PpasmcFmu| m.out().xi[1]),
    real_output!("xi_z", "N.s", "Anti-windup auxiliary state, z channel (eq. (19))", &INPUTS, |m: &PpasmcFmu| m.out().xi[2]),
    real_output!("xi_phi", "N.m.s", "Anti-windup auxiliary state, phi channel (eq. (19))", &INPUTS, |m: &PpasmcFmu| m.out().xi[3]),
    real_output!("xi_theta", "N.m.s", "Anti-windup auxiliary state, theta channel (eq. (19))", &INPUTS, |m: &PpasmcFmu| m.out().xi[4]),
    real_output!("xi_psi", "N.m.s", "Anti-windup auxiliary state, psi channel (eq. (19))", &INPUTS, |m: &PpasmcFmu| m.out().xi[5]),
    real_output!("lower_x", "m", "Lower envelope bound on e_x, e1(0)beta - rho (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_lower[0]),
    real_output!("lower_y", "m", "Lower envelope bound on e_y (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_lower[1]),
    real_output!("lower_z", "m", "Lower envelope bound on e_z (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_lower[2]),
    real_output!("lower_phi", "rad", "Lower envelope bound on e_phi (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_lower[3]),
    real_output!("lower_theta", "rad", "Lower envelope bound on e_theta (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_lower[4]),
    real_output!("lower_psi", "rad", "Lower envelope bound on e_psi (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_lower[5]),
    real_output!("upper_x", "m", "Upper envelope bound on e_x, e1(0)beta + rho (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_upper[0]),
    real_output!("upper_y", "m", "Upper envelope bound on e_y (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_upper[1]),
    real_output!("upper_z", "m", "Upper envelope bound on e_z (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_upper[2]),
    real_output!("upper_phi", "rad", "Upper envelope bound on e_phi (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_upper[3]),
    real_output!("upper_theta", "rad", "Upper envelope bound on e_theta (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_upper[4]),
    real_output!("upper_psi", "rad", "Upper envelope bound on e_psi (eq. (12))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_upper[5]),
    real_output!("rho_c_x", "m", "First-order compensation rho_c, x channel (eq. (9))", &INPUTS, |m: &PpasmcFmu| m.out().rho_c[0]),
    real_output!("rho_c_y", "m", "First-order compensation rho_c, y channel (eq. (9))", &INPUTS, |m: &PpasmcFmu| m.out().rho_c[1]),
    real_output!("rho_c_z", "m", "First-order compensation rho_c, z channel (eq. (9))", &INPUTS, |m: &PpasmcFmu| m.out().rho_c[2]),
    real_output!("rho_c_phi", "rad", "First-order compensation rho_c, phi channel (eq. (9))", &INPUTS, |m: &PpasmcFmu| m.out().rho_c[3]),
    real_output!("rho_c_theta", "rad", "First-order compensation rho_c, theta channel (eq. (9))", &INPUTS, |m: &PpasmcFmu| m.out().rho_c[4]),
    real_output!("rho_c_psi", "rad", "First-order compensation rho_c, psi channel (eq. (9))", &INPUTS, |m: &PpasmcFmu| m.out().rho_c[5]),
    bool_output!("envelope_violation", "Some |e_n| reached the envelope rho and b was clamped (eq. (11))", &INPUTS, |m: &PpasmcFmu| m.out().envelope_violation),
    real_param!(PP, "rho_0_x", "m", "Envelope half-width at t = 0, x (eq. (8))", params.rho_0[0]),
    real_param!(PP, "rho_0_y", "m", "Envelope half-width at t = 0, y (eq. (8))", params.rho_0[1]),
    real_param!(PP, "rho_0_z", "m", "Envelope half-width at t = 0, z (eq. (8))", params.rho_0[2]),
    real_param!(PP, "rho_0_phi", "rad", "Envelope half-width at t = 0, phi (eq. (8))", params.rho_0[3]),
    real_param!(PP, "rho_0_theta", "rad", "Envelope half-width at t = 0, theta (eq. (8))", params.rho_0[4]),
    real_param!(PP, "rho_0_psi", "rad", "Envelope half-width at t = 0, psi (eq. (8))", params.rho_0[5]),
    real_param!(PP, "rho_inf_x", "m", "Steady envelope half-width, x (eq. (8))", params.rho_inf[0]),
    real_param!(PP, "rho_inf_y", "m", "Steady envelope half-width, y (eq. (8))", params.rho_inf[1]),
    real_param!(PP, "rho_inf_z", "m", "Steady envelope half-width, z (eq. (8))", params.rho_inf[2]),
    real_param!(PP, "rho_inf_phi", "rad", "Steady envelope half-width, phi (eq. (8))", params.rho_inf[3]),
    real_param!(PP, "rho_inf_theta", "rad", "Steady envelope half-width, theta (eq. (8))", params.rho_inf[4]),
    real_param!(PP, "rho_inf_psi", "rad", "Steady envelope half-width, psi (eq. (8))", params.rho_inf[5]),
    real_param!(PP, "eta_x", "1/s", "Virtual-control gain eta, x (eq. (24))", params.eta[0]),
    real_param!(PP, "eta_y", "1/s", "Virtual-control gain eta, y (eq. (24))", params.eta[1]),
    real_param!(PP, "eta_z", "1/s", "Virtual-control gain eta, z (eq. (24))", params.eta[2]),
    real_param!(PP, "eta_phi", "1/s", "Virtual-control gain eta, phi (eq. (24))", params.eta[3]),
    real_param!(PP, "eta_theta", "1/s", "Virtual-control gain eta, theta (eq. (24))", params.eta[4]),
    real_param!(PP, "eta_psi", "1/s", "Virtual-control gain eta, psi (eq. (24))", params.eta[5]),
    real_param!(PP, "T_s_position", "s", "Offset-function time T_s on x, y, z (eq. (7); not in the paper)", params.t_s_position),
    real_param!(PP, "T_s_attitude", "s", "Offset-function time T_s on phi, theta, psi (eq. (7); not in the paper)", params.t_s_attitude),
    real_param!(PP, "k_xi", "1/s", "Auxiliary-system gain k_xi (eq. (19))", params.k_xi),
    real_param!(PP, "C_1", "1/s", "Compensation gain C1 (eq. (9))", params.c_1),
    real_param!(PP, "C_2", "", "Compensation gain C2 (eq. (10); not in the paper)", params.c_2),
    real_param!(PP, "mu", "", "Gain mu of tanh(mu s) (eq. (18))", params.rbf.mu),
    real_param!(PP, "sigma_1", "1/s", "RBF weight adaptation rate sigma1 (eq. (32))", params.rbf.sigma1),
    real_param!(PP, "sigma_2", "1/s", "lambda adaptation rate sigma2 (eq. (32))", params.rbf.sigma2),
    real_param!(PP, "rbf_centre_span", "", "RBF centres evenly on [-span, span] in both inputs (not in the paper)", params.rbf.centre_span),
    real_param!(PP, "rbf_width", "", "RBF width b_rj (eq. (15); not in the paper)", params.rbf.width),
    int_param!("rbf_nodes", "Number of RBF hidden nodes (1..9; not in the paper)", PP.rbf.nodes as i32,
        |m: &PpasmcFmu| m.params.rbf.nodes as i32, |m: &mut PpasmcFmu, v| m.set_count("rbf_nodes", v, |p, n| p.rbf.nodes = n as usize)),
    int_param!("rbf_input", "RBF inputs: 0 [e1, de1], 1 [e_rho, de_rho]", 0,
        |m: &PpasmcFmu| match m.params.rbf.input { RbfInput::TrackingError => 0, RbfInput::TransformedError => 1 },
        |m: &mut PpasmcFmu, v| m.set_option("rbf_input", v, &[RbfInput::TrackingError, RbfInput::TransformedError], |p, c| p.rbf.input = c)),
    real_param!(PP, "l", "", "Reaching-law gain l (eq. (20))", params.reaching_law.l),
    real_param!(PP, "n", "", "Reaching-law n, 0 < Delta < n < 1 (eqs. (20)-(21))", params.reaching_law.n),
    real_param!(PP, "Delta", "", "Reaching-law exponent Delta (eqs. (20)-(21))", params.reaching_law.delta_exp),
    real_param!(PP, "v", "", "Switching gain v (eq. (20))", params.reaching_law.v),
    real_param!(PP, "delta", "", "Reaching-law delta, 0 < delta < 1 (eq. (20))", params.reaching_law.delta),
    real_param!(PP, "epsilon", "", "Reaching-law epsilon (eq. (20))", params.reaching_law.epsilon),
    real_param!(PP, "gamma", "", "Reaching-law exponent gamma (eq. (20))", params.reaching_law.gamma),
    int_param!("chi_form", "chi(s) of eq. (21): 0 as printed, 1 continuous at |s| = n", 1,
        |m: &PpasmcFmu| match m.params.reaching_law.chi { ChiForm::Printed => 0, ChiForm::Continuous => 1 },
        |m: &mut PpasmcFmu, v| m.set_option("chi_form", v, &[ChiForm::Printed, ChiForm::Continuous], |p, c| p.reaching_law.chi = c)),
    real_param!(PP, "k_s1", "", "Surface gain k_s1 (eq. (25))", params.surface.k_s1),
    real_param!(PP, "k_s2", "", "Surface gain k_s2 > 1 (eq. (25))", params.surface.k_s2),
    real_param!(PP, "k_s3", "", "Surface gain k_s3 (eq. (25))", params.surface.k_s3),
    real_param!(PP, "k_s4", "", "Weight of xi in the surface, k_s4 (eq. (25))", params.surface.k_s4),
    int_param!("p", "Surface exponent numerator p (odd, 1/2 < p/q < 1)", PP.surface.p as i32,
        |m: &PpasmcFmu| m.params.surface.p as i32, |m: &mut PpasmcFmu, v| m.set_count("p", v, |p, n| p.surface.p = n)),
    int_param!("q", "Surface exponent denominator q (odd, coprime with p)", PP.surface.q as i32,
        |m: &PpasmcFmu| m.params.surface.q as i32, |m: &mut PpasmcFmu, v| m.set_count("q", v, |p, n| p.surface.q = n)),
    int_param!("compensation_denominator", "Denominator of eqs. (9)-(10): 0 printed 1 - b, 1 symmetric 1 - |b|", 1,
        |m: &PpasmcFmu| match m.params.compensation { CompensationDenominator::Printed => 0, CompensationDenominator::Symmetric => 1 },
        |m: &mut PpasmcFmu, v| m.set_option("compensation_denominator", v, &[CompensationDenominator::Printed, CompensationDenominator::Symmetric], |p, c| p.compensation = c)),
    int_param!("anti_windup_input", "Delta u of eq. (19) on x, y, z: 0 eq. (3) with measured attitude, 1 thrust saturation only", 0,
        |m: &PpasmcFmu| match m.params.anti_windup_input { AntiWindupInput::Eq3MeasuredAttitude => 0, AntiWindupInput::ThrustSaturationOnly => 1 },
        |m: &mut PpasmcFmu, v| m.set_option("anti_windup_input", v, &[AntiWindupInput::Eq3MeasuredAttitude, AntiWindupInput::ThrustSaturationOnly], |p, c| p.anti_windup_input = c)),
]);
controller_fmu!(
    PpasmcFmu,
    "PPASMC",
    "Adaptive prescribed-performance non-singular fast terminal backstepping sliding-mode quadrotor controller (Li et al. 2026)",
    PPASMC_FIELDS,
    PPASMC_VARIABLES
);

const AS: AsmcParams = AsmcParams::DEFAULT;
const ASMC_FIELDS: &[table::Field<AsmcFmu>] = &controller_fields!(
    AsmcFmu,
    AS,
    [
        real_param!(
            AS,
            "omega_position",
            "1/s",
            "Double pole lambda = k of the position loops (docs/baselines.md)",
            params.omega_position
        ),
        real_param!(
            AS,
            "omega_attitude",
            "1/s",
            "Double pole lambda = k of the attitude loops",
            params.omega_attitude
        ),
        real_param!(
            AS,
            "gamma",
            "",
            "Adaptation rate of the switching gain K",
            params.gamma
        ),
        real_param!(
            AS,
            "phi_boundary",
            "",
            "Boundary-layer width of sat(s/phi)",
            params.phi
        ),
        real_param!(
            AS,
            "k_min",
            "",
            "Floor of the switching gain K",
            params.k_min
        ),
    ]
);
controller_fmu!(
    AsmcFmu,
    "ASMC",
    "Baseline: adaptive-gain sliding-mode quadrotor controller (Plestan et al. 2010), same cascade as PPASMC",
    ASMC_FIELDS,
    ASMC_VARIABLES
);

const AP: ApidParams = ApidParams::DEFAULT;
const APID_FIELDS: &[table::Field<ApidFmu>] = &controller_fields!(
    ApidFmu,
    AP,
    [
        real_param!(
            AP,
            "omega_position",
            "1/s",
            "Triple pole of the position PID loops (docs/baselines.md)",
            params.omega_position
        ),
        real_param!(
            AP,
            "omega_attitude",
            "1/s",
            "Triple pole of the attitude PID loops",
            params.omega_attitude
        ),
        real_param!(
            AP,
            "gamma_kappa",
            "",
            "Adaptation rate of the gain factor kappa",
            params.gamma_kappa
        ),
        real_param!(
            AP,
            "sigma",
            "1/s",
            "sigma-modification rate of kappa",
            params.sigma
        ),
    ]
);
controller_fmu!(
    ApidFmu,
    "APID",
    "Baseline: adaptive-gain PID quadrotor controller (lambda-tracking with sigma-modification), same cascade as PPASMC",
    APID_FIELDS,
    APID_VARIABLES
);
