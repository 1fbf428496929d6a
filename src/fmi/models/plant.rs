//! `QuadrotorPlant`: the 6-DOF quadrotor of eqs. (1)–(3) with input saturation and the
//! section-4 disturbance. Its outputs are states (no direct feedthrough); it integrates with
//! RK4 at its own internal step, independent of the communication step.

use super::table::{self, real_input, real_output, real_param, table_accessors};
use crate::core::{Command, Plant, PlantParams, QuadState};
use crate::fmi::model::{DefaultExperiment, FmuModel};
use crate::fmi::variable::{ValueReference, VarType, Variability, Variable};
use serde::{Deserialize, Serialize};

/// The adapter: parameters, initial state, inputs, and the plant once initialized.
#[derive(Clone, Serialize, Deserialize)]
pub struct PlantFmu {
    params: PlantParams,
    /// Initial state, FMU order x..ψ, ẋ..ψ̇.
    x0: [f64; 12],
    /// Commanded inputs U1, U_phi, U_theta, U_psi.
    u: [f64; 4],
    plant: Option<Plant>,
    /// Time of the last communication point, s.
    time: f64,
}

impl PlantFmu {
    fn state(&self) -> [f64; 12] {
        self.plant
            .as_ref()
            .map_or(self.x0, |p| p.state().to_array())
    }
    fn applied(&self, i: usize) -> f64 {
        self.plant
            .as_ref()
            .map_or(0.0, |p| p.applied().to_array()[i])
    }
    fn disturbance(&self) -> f64 {
        self.params.disturbance.at(self.time)
    }
    fn invalidate(&mut self) {}
}

const NONE: &[ValueReference] = &[];
const D: PlantParams = PlantParams::DEFAULT;
/// Start values of the initial state (section 4: all zero).
const X0: [f64; 12] = [0.0; 12];

/// Value references of the initial-state parameters x_0 ... dpsi_0 (the first 12 fields).
const X0_VRS: [ValueReference; 12] = table::first_n::<12>();
/// Value references of disturbance_enabled and disturbance_scale.
const DISTURBANCE_PARAMS: &[ValueReference] = &[12, 13];

/// State output `i`: no direct feedthrough; initially it is the parameter `X0_VRS[i]`.
macro_rules! state_out {
    ($name:literal, $unit:literal, $desc:literal, $i:expr) => {
        real_output!(
            $name,
            $unit,
            $desc,
            std::slice::from_ref(&X0_VRS[$i]),
            |m: &PlantFmu| m.state()[$i]
        )
    };
}

const FIELDS: &[table::Field<PlantFmu>] = &[
    // vr 0..11: the initial state; the state outputs depend on it at initialization.
    real_param!(X0, "x_0", "m", "Initial x", x0[0]),
    real_param!(X0, "y_0", "m", "Initial y", x0[1]),
    real_param!(X0, "z_0", "m", "Initial z", x0[2]),
    real_param!(X0, "phi_0", "rad", "Initial roll", x0[3]),
    real_param!(X0, "theta_0", "rad", "Initial pitch", x0[4]),
    real_param!(X0, "psi_0", "rad", "Initial yaw", x0[5]),
    real_param!(X0, "dx_0", "m/s", "Initial dx/dt", x0[6]),
    real_param!(X0, "dy_0", "m/s", "Initial dy/dt", x0[7]),
    real_param!(X0, "dz_0", "m/s", "Initial dz/dt", x0[8]),
    real_param!(X0, "dphi_0", "rad/s", "Initial roll rate", x0[9]),
    real_param!(X0, "dtheta_0", "rad/s", "Initial pitch rate", x0[10]),
    real_param!(X0, "dpsi_0", "rad/s", "Initial yaw rate", x0[11]),
    // vr 12, 13: the disturbance switch and scale.
    table::Field {
        var: Variable::param_bool(0, "disturbance_enabled", Variability::Fixed, true)
            .desc("Apply the section-4 disturbance"),
        access: table::Access::Boolean(
            |m: &PlantFmu| m.params.disturbance.enabled,
            Some(|m: &mut PlantFmu, v| m.params.disturbance.enabled = v),
        ),
    },
    real_param!(D, "disturbance_scale", "", "Scale of the section-4 disturbance (1 = paper)", params.disturbance.scale),
    real_input!("U1", "N", "Commanded total thrust (saturated by the plant, eq. (2))", u[0]),
    real_input!("U_phi", "N.m", "Commanded roll torque (saturated by the plant)", u[1]),
    real_input!("U_theta", "N.m", "Commanded pitch torque (saturated by the plant)", u[2]),
    real_input!("U_psi", "N.m", "Commanded yaw torque (saturated by the plant)", u[3]),
    state_out!("x", "m", "Position x", 0),
    state_out!("y", "m", "Position y", 1),
    state_out!("z", "m", "Altitude z (up)", 2),
    state_out!("phi", "rad", "Roll angle", 3),
    state_out!("theta", "rad", "Pitch angle", 4),
    state_out!("psi", "rad", "Yaw angle", 5),
    state_out!("dx", "m/s", "Velocity dx/dt", 6),
    state_out!("dy", "m/s", "Velocity dy/dt", 7),
    state_out!("dz", "m/s", "Velocity dz/dt", 8),
    state_out!("dphi", "rad/s", "Roll rate dphi/dt", 9),
    state_out!("dtheta", "rad/s", "Pitch rate dtheta/dt", 10),
    state_out!("dpsi", "rad/s", "Yaw rate dpsi/dt", 11),
    real_output!("U1_applied", "N", "sat(U1) applied over the last step (0 before the first)", NONE, |m: &PlantFmu| m.applied(0)),
    real_output!("U_phi_applied", "N.m", "sat(U_phi) applied over the last step", NONE, |m: &PlantFmu| m.applied(1)),
    real_output!("U_theta_applied", "N.m", "sat(U_theta) applied over the last step", NONE, |m: &PlantFmu| m.applied(2)),
    real_output!("U_psi_applied", "N.m", "sat(U_psi) applied over the last step", NONE, |m: &PlantFmu| m.applied(3)),
    real_output!("disturbance", "", "Section-4 disturbance at the current time, the same on all six axes (m/s2 on x, y, z; rad/s2 on phi, theta, psi)", DISTURBANCE_PARAMS, |m: &PlantFmu| m.disturbance()),
    real_param!(D, "m", "kg", "Mass (section 4: 2 kg)", params.m),
    real_param!(D, "g", "m/s2", "Gravitational acceleration", params.g),
    real_param!(D, "I_x", "kg.m2", "Moment of inertia about x", params.inertia[0]),
    real_param!(D, "I_y", "kg.m2", "Moment of inertia about y", params.inertia[1]),
    real_param!(D, "I_z", "kg.m2", "Moment of inertia about z", params.inertia[2]),
    real_param!(D, "U1_min", "N", "Lower thrust limit (eq. (2); paper prints -20, see docs/paper-notes.md)", params.saturation.u1[0]),
    real_param!(D, "U1_max", "N", "Upper thrust limit (eq. (2); paper prints 20)", params.saturation.u1[1]),
    real_param!(D, "U_phi_min", "N.m", "Lower roll torque limit", params.saturation.u_phi[0]),
    real_param!(D, "U_phi_max", "N.m", "Upper roll torque limit", params.saturation.u_phi[1]),
    real_param!(D, "U_theta_min", "N.m", "Lower pitch torque limit", params.saturation.u_theta[0]),
    real_param!(D, "U_theta_max", "N.m", "Upper pitch torque limit", params.saturation.u_theta[1]),
    real_param!(D, "U_psi_min", "N.m", "Lower yaw torque limit", params.saturation.u_psi[0]),
    real_param!(D, "U_psi_max", "N.m", "Upper yaw torque limit", params.saturation.u_psi[1]),
    real_param!(D, "max_substep", "s", "Largest internal RK4 step; each communication step is split into equal substeps", params.max_substep),
];
static VARIABLES: [Variable; FIELDS.len()] = table::variables(FIELDS);

impl FmuModel for PlantFmu {
    const IDENTIFIER: &'static str = "QuadrotorPlant";
    const DESCRIPTION: &'static str =
        "6-DOF quadrotor of Li et al. (2026), eqs. (1)-(3), with input saturation and the section-4 disturbance";
    const VARIABLES: &'static [Variable] = &VARIABLES;
    const DEFAULT_EXPERIMENT: DefaultExperiment = super::PAPER_EXPERIMENT;

    fn new() -> Self {
        Self {
            params: PlantParams::DEFAULT,
            x0: X0,
            u: [0.0; 4],
            plant: None,
            time: 0.0,
        }
    }

    table_accessors!(FIELDS);

    fn set_start_time(&mut self, start: f64) {
        self.time = start;
    }

    fn exit_initialization(&mut self) -> Result<(), String> {
        let plant =
            Plant::new(self.params, QuadState::from_array(&self.x0)).map_err(|e| e.to_string())?;
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let p = self.plant.as_mut().ok_or("plant not initialized")?;
        p.step(t, h, &Command::from_array(self.u))
            .map_err(|e| e.to_string())?;
        self.time = t + h;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dependency constants name the variables they mean.
    #[test]
    fn dependency_value_references_point_at_the_right_parameters() {
        for (i, vr) in X0_VRS.iter().enumerate() {
            let state = VARIABLES[4 + 14 + i].name;
            assert_eq!(VARIABLES[*vr as usize].name, format!("{state}_0"));
            assert_eq!(VARIABLES[4 + 14 + i].depends_on, &[*vr]);
        }
        assert_eq!(VARIABLES[12].name, "disturbance_enabled");
        assert_eq!(VARIABLES[13].name, "disturbance_scale");
    }
}
