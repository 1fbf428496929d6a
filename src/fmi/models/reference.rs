//! `HelixReference`: the section-4 trajectory and its first two derivatives, as outputs at
//! the current communication point (no inputs).

use super::table::{self, real_output, real_param, table_accessors};
use crate::core::reference::Helix;
use crate::core::ReferenceSample;
use crate::fmi::model::{DefaultExperiment, FmuModel};
use crate::fmi::variable::{ValueReference, VarType, Variability, Variable};
use serde::{Deserialize, Serialize};

/// The adapter: the helix parameters and the current time.
#[derive(Clone, Serialize, Deserialize)]
pub struct HelixFmu {
    params: Helix,
    /// Current communication point, s.
    time: f64,
}

impl HelixFmu {
    fn at(&self) -> ReferenceSample {
        self.params.at(self.time)
    }
    fn invalidate(&mut self) {}
}

const NONE: &[ValueReference] = &[];
const H: Helix = Helix::DEFAULT;

macro_rules! out {
    ($name:literal, $unit:literal, $desc:literal, |$r:ident| $e:expr) => {
        real_output!($name, $unit, $desc, NONE, |m: &HelixFmu| {
            let $r = m.at();
            $e
        })
    };
}

const FIELDS: &[table::Field<HelixFmu>] = &[
    out!("x_d", "m", "x_d = amp_x sin(omega t) + x_offset", |r| r
        .pos
        .x),
    out!("y_d", "m", "y_d = amp_y cos(omega t) + y_offset", |r| r
        .pos
        .y),
    out!("z_d", "m", "z_d = climb_rate t + z_offset", |r| r.pos.z),
    out!("psi_d", "rad", "Constant desired yaw", |r| r.psi[0]),
    out!("dx_d", "m/s", "dx_d/dt", |r| r.vel.x),
    out!("dy_d", "m/s", "dy_d/dt", |r| r.vel.y),
    out!("dz_d", "m/s", "dz_d/dt", |r| r.vel.z),
    out!("dpsi_d", "rad/s", "dpsi_d/dt", |r| r.psi[1]),
    out!("ddx_d", "m/s2", "d2x_d/dt2", |r| r.acc.x),
    out!("ddy_d", "m/s2", "d2y_d/dt2", |r| r.acc.y),
    out!("ddz_d", "m/s2", "d2z_d/dt2", |r| r.acc.z),
    out!("ddpsi_d", "rad/s2", "d2psi_d/dt2", |r| r.psi[2]),
    real_param!(H, "amp_x", "m", "Amplitude of x_d", params.amp_x),
    real_param!(H, "amp_y", "m", "Amplitude of y_d", params.amp_y),
    real_param!(
        H,
        "omega",
        "rad/s",
        "Angular rate of the circle",
        params.omega
    ),
    real_param!(
        H,
        "climb_rate",
        "m/s",
        "Climb rate of z_d",
        params.climb_rate
    ),
    real_param!(H, "x_offset", "m", "Offset of x_d", params.offset[0]),
    real_param!(H, "y_offset", "m", "Offset of y_d", params.offset[1]),
    real_param!(H, "z_offset", "m", "Offset of z_d", params.offset[2]),
    real_param!(
        H,
        "psi_d_value",
        "rad",
        "Constant desired yaw psi_d",
        params.psi
    ),
];
static VARIABLES: [Variable; FIELDS.len()] = table::variables(FIELDS);

impl FmuModel for HelixFmu {
    const IDENTIFIER: &'static str = "HelixReference";
    const DESCRIPTION: &'static str =
        "Reference trajectory of section 4 (helix, constant yaw) with first and second derivatives";
    const VARIABLES: &'static [Variable] = &VARIABLES;
    const DEFAULT_EXPERIMENT: DefaultExperiment = super::PAPER_EXPERIMENT;

    fn new() -> Self {
        Self {
            params: Helix::DEFAULT,
            time: 0.0,
        }
    }

    table_accessors!(FIELDS);

    fn set_start_time(&mut self, start: f64) {
        self.time = start;
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        self.params.validate().map_err(|e| e.to_string())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        self.time = t + h;
        Ok(())
    }
}
