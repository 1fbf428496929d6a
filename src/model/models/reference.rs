//! `HelixReference`: the section-4 trajectory and its first two derivatives, as outputs at
//! the current communication point (no inputs).

use std::cell::RefCell;

use crate::core::reference::Helix;
use crate::core::ReferenceSample;
use crate::model::adapter::{DefaultExperiment, Model, StepFailure, Warnings};
use crate::model::table::Field;
use crate::real_param;
use serde::{Deserialize, Serialize};

/// The adapter: the helix parameters and the current time.
#[derive(Clone, Serialize, Deserialize)]
pub struct HelixFmu {
    params: Helix,
    /// Current communication point, s.
    time: f64,
    /// The sample at `time` for `params`, computed once for the twelve outputs (dropped when
    /// the time or a parameter changes; not part of the saved state).
    #[serde(skip)]
    sample: RefCell<Option<ReferenceSample>>,
}

impl HelixFmu {
    fn at(&self) -> ReferenceSample {
        if let Some(s) = *self.sample.borrow() {
            return s;
        }
        let s = self.params.at(self.time);
        *self.sample.borrow_mut() = Some(s);
        s
    }
}

type F = Field<HelixFmu>;
const H: Helix = Helix::DEFAULT;

const FIELDS: &[F] = &[
    F::real_output("x_d", "m", "x_d = amp_x sin(omega t) + x_offset", |m| {
        m.at().pos.x
    }),
    F::real_output("y_d", "m", "y_d = amp_y cos(omega t) + y_offset", |m| {
        m.at().pos.y
    }),
    F::real_output("z_d", "m", "z_d = climb_rate t + z_offset", |m| {
        m.at().pos.z
    }),
    F::real_output("psi_d", "rad", "Constant desired yaw", |m| m.at().psi[0]),
    F::real_output("dx_d", "m/s", "dx_d/dt", |m| m.at().vel.x),
    F::real_output("dy_d", "m/s", "dy_d/dt", |m| m.at().vel.y),
    F::real_output("dz_d", "m/s", "dz_d/dt", |m| m.at().vel.z),
    F::real_output("dpsi_d", "rad/s", "dpsi_d/dt", |m| m.at().psi[1]),
    F::real_output("ddx_d", "m/s2", "d2x_d/dt2", |m| m.at().acc.x),
    F::real_output("ddy_d", "m/s2", "d2y_d/dt2", |m| m.at().acc.y),
    F::real_output("ddz_d", "m/s2", "d2z_d/dt2", |m| m.at().acc.z),
    F::real_output("ddpsi_d", "rad/s2", "d2psi_d/dt2", |m| m.at().psi[2]),
    real_param!(HelixFmu, H, "amp_x", "m", "Amplitude of x_d", params.amp_x),
    real_param!(HelixFmu, H, "amp_y", "m", "Amplitude of y_d", params.amp_y),
    real_param!(
        HelixFmu,
        H,
        "omega",
        "rad/s",
        "Angular rate of the circle",
        params.omega
    ),
    real_param!(
        HelixFmu,
        H,
        "climb_rate",
        "m/s",
        "Climb rate of z_d",
        params.climb_rate
    ),
    real_param!(
        HelixFmu,
        H,
        "x_offset",
        "m",
        "Offset of x_d",
        params.offset[0]
    ),
    real_param!(
        HelixFmu,
        H,
        "y_offset",
        "m",
        "Offset of y_d",
        params.offset[1]
    ),
    real_param!(
        HelixFmu,
        H,
        "z_offset",
        "m",
        "Offset of z_d",
        params.offset[2]
    ),
    real_param!(
        HelixFmu,
        H,
        "psi_d_value",
        "rad",
        "Constant desired yaw psi_d",
        params.psi
    ),
];

impl Model for HelixFmu {
    const IDENTIFIER: &'static str = "HelixReference";
    const DESCRIPTION: &'static str =
        "Reference trajectory of section 4 (helix, constant yaw) with first and second derivatives";
    const DEFAULT_EXPERIMENT: DefaultExperiment = super::PAPER_EXPERIMENT;
    const FIELDS: &'static [Field<Self>] = FIELDS;
    const STATE_VERSION: u32 = 1;

    fn new() -> Self {
        Self {
            params: Helix::DEFAULT,
            time: 0.0,
            sample: RefCell::new(None),
        }
    }

    fn set_time(&mut self, t: f64) {
        self.time = t;
        *self.sample.get_mut() = None;
    }

    fn inputs_changed(&mut self) {
        *self.sample.get_mut() = None;
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.params.validate().map_err(|e| e.to_string())
    }

    fn do_step(&mut self, _t: f64, _h: f64) -> Result<Warnings, StepFailure> {
        Ok(Warnings::new())
    }

    fn validate_restored(&self, _initialized: bool) -> Result<(), String> {
        self.params.validate().map_err(|e| e.to_string())
    }
}
