//! `Passthrough`: a trivial FMU for the overhead benchmark and the ABI tests.
//!
//! - 16 Real inputs `u_1..u_16`; 4 outputs `y_k = gain * (u_k + u_{k+4} + u_{k+8} + u_{k+12})`
//!   with direct feedthrough (evaluated when read).
//! - One state `x`, advanced at each step by explicit Euler, `x' = u_1 - leak * x`, frozen
//!   while the Boolean input `hold` is true; `steps` counts the steps taken. Together they
//!   give FMU state save/restore something to restore.
//! - `leak` is a fixed parameter validated at `fmi2ExitInitializationMode` (must be finite
//!   and >= 0); `gain` is tunable.
//! - **Test hook** `fault_injection` (tunable Integer parameter, default 0 = none):
//!   1 = `do_step` panics (to test the panic barrier → `fmi2Fatal`), 2 = `do_step` returns an
//!   error (→ `fmi2Error`, error state), 3 = `exit_initialization` returns an error. Not for use
//!   in simulations.

use serde::{Deserialize, Serialize};

use crate::fmi::model::{DefaultExperiment, FmuModel};
use crate::fmi::variable::{ValueReference, VarType, Variability, Variable};

const N_IN: usize = 16;
const VR_GAIN: ValueReference = 16;
const VR_LEAK: ValueReference = 17;
const VR_FAULT: ValueReference = 18;
const VR_HOLD: ValueReference = 19;
const VR_INPUT_COUNT: ValueReference = 20;
const VR_Y1: ValueReference = 21;
const VR_X: ValueReference = 25;
const VR_STEPS: ValueReference = 26;

const fn u(vr: ValueReference, name: &'static str) -> Variable {
    Variable::input_real(vr, name, 0.0).desc("Input summed into an output (see y_k)")
}

const fn y(vr: ValueReference, name: &'static str, deps: &'static [ValueReference]) -> Variable {
    Variable::output(vr, name, VarType::Real, Variability::Continuous)
        .desc("gain * (u_k + u_{k+4} + u_{k+8} + u_{k+12}), direct feedthrough")
        .depends_on(deps)
}

static VARIABLES: [Variable; 27] = [
    u(0, "u_1").desc("Input summed into y_1; also drives the state x"),
    u(1, "u_2"),
    u(2, "u_3"),
    u(3, "u_4"),
    u(4, "u_5"),
    u(5, "u_6"),
    u(6, "u_7"),
    u(7, "u_8"),
    u(8, "u_9"),
    u(9, "u_10"),
    u(10, "u_11"),
    u(11, "u_12"),
    u(12, "u_13"),
    u(13, "u_14"),
    u(14, "u_15"),
    u(15, "u_16"),
    Variable::param_real(VR_GAIN, "gain", Variability::Tunable, 1.0)
        .desc("Gain applied to every output y_k"),
    Variable::param_real(VR_LEAK, "leak", Variability::Fixed, 0.0)
        .unit("1/s")
        .desc("Leak rate of the state x (x' = u_1 - leak*x); must be >= 0"),
    Variable::param_int(VR_FAULT, "fault_injection", Variability::Tunable, 0).desc(
        "Test hook: 0 none, 1 panic in do_step, 2 error in do_step, 3 error at \
         ExitInitializationMode",
    ),
    Variable::input_bool(VR_HOLD, "hold", false).desc("When true, the state x is frozen"),
    Variable::calculated_param(
        VR_INPUT_COUNT,
        "input_count",
        VarType::Integer,
        Variability::Fixed,
    )
    .desc("Number of Real inputs (informative)"),
    y(21, "y_1", &[0, 4, 8, 12, VR_GAIN]),
    y(22, "y_2", &[1, 5, 9, 13, VR_GAIN]),
    y(23, "y_3", &[2, 6, 10, 14, VR_GAIN]),
    y(24, "y_4", &[3, 7, 11, 15, VR_GAIN]),
    Variable::output(VR_X, "x", VarType::Real, Variability::Continuous)
        .desc("State: explicit-Euler integral of u_1 with leak"),
    Variable::output(VR_STEPS, "steps", VarType::Integer, Variability::Discrete)
        .desc("Number of steps taken since initialization"),
];

/// The Passthrough model.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Passthrough {
    u: [f64; N_IN],
    gain: f64,
    leak: f64,
    fault_injection: i32,
    hold: bool,
    /// Integrator state.
    x: f64,
    steps: i32,
}

impl Passthrough {
    fn y(&self, k: usize) -> f64 {
        self.gain * (self.u[k] + self.u[k + 4] + self.u[k + 8] + self.u[k + 12])
    }
}

impl FmuModel for Passthrough {
    const IDENTIFIER: &'static str = "Passthrough";
    const DESCRIPTION: &'static str =
        "Trivial FMU: 16 inputs, 4 direct-feedthrough outputs, one state (benchmark, tests)";
    const VARIABLES: &'static [Variable] = &VARIABLES;
    const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
        start: 0.0,
        stop: 1.0,
        step: 0.01,
    };

    fn new() -> Self {
        Passthrough {
            u: [0.0; N_IN],
            gain: 1.0,
            leak: 0.0,
            fault_injection: 0,
            hold: false,
            x: 0.0,
            steps: 0,
        }
    }

    fn get_real(&self, vr: ValueReference) -> Option<f64> {
        match vr {
            0..=15 => Some(self.u[vr as usize]),
            VR_GAIN => Some(self.gain),
            VR_LEAK => Some(self.leak),
            21..=24 => Some(self.y((vr - VR_Y1) as usize)),
            VR_X => Some(self.x),
            _ => None,
        }
    }

    fn set_real(&mut self, vr: ValueReference, value: f64) -> bool {
        match vr {
            0..=15 => self.u[vr as usize] = value,
            VR_GAIN => self.gain = value,
            VR_LEAK => self.leak = value,
            _ => return false,
        }
        true
    }

    fn get_integer(&self, vr: ValueReference) -> Option<i32> {
        match vr {
            VR_FAULT => Some(self.fault_injection),
            VR_INPUT_COUNT => Some(N_IN as i32),
            VR_STEPS => Some(self.steps),
            _ => None,
        }
    }

    fn set_integer(&mut self, vr: ValueReference, value: i32) -> bool {
        match vr {
            VR_FAULT => self.fault_injection = value,
            _ => return false,
        }
        true
    }

    fn get_boolean(&self, vr: ValueReference) -> Option<bool> {
        (vr == VR_HOLD).then_some(self.hold)
    }

    fn set_boolean(&mut self, vr: ValueReference, value: bool) -> bool {
        if vr == VR_HOLD {
            self.hold = value;
        }
        vr == VR_HOLD
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        if !(self.leak.is_finite() && self.leak >= 0.0) {
            return Err(format!("leak must be finite and >= 0, got {}", self.leak));
        }
        if self.fault_injection == 3 {
            return Err("fault_injection = 3: injected initialization error".into());
        }
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> Result<(), String> {
        match self.fault_injection {
            1 => panic!("fault_injection = 1: injected panic in do_step"),
            2 => return Err("fault_injection = 2: injected error in do_step".into()),
            _ => {}
        }
        if !self.hold {
            self.x += h * (self.u[0] - self.leak * self.x);
        }
        self.steps = self.steps.saturating_add(1);
        Ok(())
    }
}
