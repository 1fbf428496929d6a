//! A closed-loop trace as named columns, the names being the FMUs' variable names: what an FMU
//! master records. [`trace_from_columns`] turns such a recording into the core's
//! [`Trace`](crate::core::scenario::Trace), so that every run, native or through the FMUs in any
//! master, is summarised by the one implementation of [`crate::core::scenario::Run::summary`].

use crate::core::controller::ControlOutput;
use crate::core::scenario::Trace;
use crate::core::types::{Command, QuadState, ReferenceSample};
use nalgebra::Vector3;

/// The plant's 12 states, in FMU order (outputs of the plant, inputs of a controller).
pub const STATES: [&str; 12] = [
    "x", "y", "z", "phi", "theta", "psi", "dx", "dy", "dz", "dphi", "dtheta", "dpsi",
];
/// The reference (outputs of HelixReference, inputs of a controller).
pub const REFERENCE: [&str; 12] = [
    "x_d", "y_d", "z_d", "psi_d", "dx_d", "dy_d", "dz_d", "dpsi_d", "ddx_d", "ddy_d", "ddz_d",
    "ddpsi_d",
];
/// The commands (outputs of a controller, inputs of the plant).
pub const COMMANDS: [&str; 4] = ["U1", "U_phi", "U_theta", "U_psi"];
/// What the plant applied over the step from a sample, and the disturbance (plant outputs).
pub const APPLIED: [&str; 5] = [
    "U1_applied",
    "U_phi_applied",
    "U_theta_applied",
    "U_psi_applied",
    "disturbance",
];

/// Outputs of the controller FMUs that report on a run rather than belong to a sample
/// (see `super::models::monitor`): accepted as columns, not part of the core trace.
pub const REPORTING_OUTPUTS: [&str; 1] = ["saturation_lasting"];

const AXES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];

/// Where a controller output goes in [`ControlOutput`], resolved from its FMU variable name
/// once (a master stores every output of every sample).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputSlot {
    /// `U1, U_phi, U_theta, U_psi`.
    Command(usize),
    PhiD,
    ThetaD,
    EnvelopeViolation,
    UzFloored,
    /// `sat_U1` ... `sat_U_psi`.
    Saturated(usize),
    /// A per-axis output (`e_x`, `s_phi`, `d_hat_z`, `xi_y`, `lower_*`, `upper_*`, `rho_c_*`)
    /// and its axis.
    Axis(AxisField, usize),
}

/// The per-axis outputs of [`ControlOutput`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisField {
    Error,
    S,
    DHat,
    Xi,
    Lower,
    Upper,
    RhoC,
}

impl OutputSlot {
    /// The slot of the output `name`; None if `name` is not one of the outputs a controller
    /// FMU declares (the unit test below checks the two lists agree).
    pub fn of(name: &str) -> Option<OutputSlot> {
        if let Some(i) = COMMANDS.iter().position(|c| *c == name) {
            return Some(OutputSlot::Command(i));
        }
        Some(match name {
            "phi_d" => OutputSlot::PhiD,
            "theta_d" => OutputSlot::ThetaD,
            "envelope_violation" => OutputSlot::EnvelopeViolation,
            "uz_floored" => OutputSlot::UzFloored,
            "sat_U1" => OutputSlot::Saturated(0),
            "sat_U_phi" => OutputSlot::Saturated(1),
            "sat_U_theta" => OutputSlot::Saturated(2),
            "sat_U_psi" => OutputSlot::Saturated(3),
            _ => {
                let (prefix, axis) = name.rsplit_once('_')?;
                let i = AXES.iter().position(|a| *a == axis)?;
                let field = match prefix {
                    "e" => AxisField::Error,
                    "s" => AxisField::S,
                    "d_hat" => AxisField::DHat,
                    "xi" => AxisField::Xi,
                    "lower" => AxisField::Lower,
                    "upper" => AxisField::Upper,
                    "rho_c" => AxisField::RhoC,
                    _ => return None,
                };
                OutputSlot::Axis(field, i)
            }
        })
    }

    /// Stores `v` into this slot of `o` (a flag is `v != 0`).
    pub fn store(self, o: &mut ControlOutput, v: f64) {
        let flag = v != 0.0;
        match self {
            OutputSlot::Command(i) => {
                let mut c = o.command.to_array();
                c[i] = v;
                o.command = Command::from_array(c);
            }
            OutputSlot::PhiD => o.phi_d = v,
            OutputSlot::ThetaD => o.theta_d = v,
            OutputSlot::EnvelopeViolation => o.envelope_violation = flag,
            OutputSlot::UzFloored => o.uz_floored = flag,
            OutputSlot::Saturated(i) => o.saturated[i] = flag,
            OutputSlot::Axis(field, i) => {
                let f = match field {
                    AxisField::Error => &mut o.error,
                    AxisField::S => &mut o.s,
                    AxisField::DHat => &mut o.d_hat,
                    AxisField::Xi => &mut o.xi,
                    AxisField::Lower => &mut o.envelope_lower,
                    AxisField::Upper => &mut o.envelope_upper,
                    AxisField::RhoC => &mut o.rho_c,
                };
                f[i] = v;
            }
        }
    }
}

/// A recording as columns: `names[j]` is the name of column `j` of every row.
pub struct Columns<'a> {
    pub names: &'a [&'a str],
    /// Row-major, `rows × names.len()` values.
    pub data: &'a [f64],
}

/// The core trace of a recording. Required columns: `t`, the 12 [`STATES`], `x_d`, `y_d`,
/// `z_d`, `psi_d` and the four [`COMMANDS`]; every other column is optional (absent: 0) and is
/// a reference derivative, a controller output or one of [`APPLIED`]. An unknown name, a
/// missing required column or a length that is not a multiple of the columns is an error.
pub fn trace_from_columns(c: &Columns) -> Result<Trace, String> {
    let n = c.names.len();
    if n == 0 || !c.data.len().is_multiple_of(n) {
        return Err(format!(
            "{} values do not fill rows of {n} columns",
            c.data.len()
        ));
    }
    let col = |name: &str| c.names.iter().position(|m| *m == name);
    let required = ["t"]
        .iter()
        .chain(&STATES)
        .chain(&REFERENCE[..4])
        .chain(&COMMANDS);
    for name in required {
        if col(name).is_none() {
            return Err(format!("the column {name} is missing"));
        }
    }
    let state_cols: Vec<usize> = STATES.iter().filter_map(|s| col(s)).collect();
    let ref_cols: Vec<Option<usize>> = REFERENCE.iter().map(|r| col(r)).collect();
    let applied_cols: Vec<Option<usize>> = APPLIED.iter().map(|a| col(a)).collect();
    let t_col = col("t").unwrap_or(0);
    // Every other column must be a controller output.
    let mut outputs = Vec::new();
    for (j, name) in c.names.iter().enumerate() {
        let known = *name == "t"
            || STATES.contains(name)
            || REFERENCE.contains(name)
            || APPLIED.contains(name)
            || REPORTING_OUTPUTS.contains(name);
        if !known {
            let slot = OutputSlot::of(name).ok_or_else(|| format!("unknown column {name}"))?;
            outputs.push((j, slot));
        }
    }
    let rows = c.data.len() / n;
    let mut tr = Trace::with_capacity(rows);
    for row in c.data.chunks_exact(n) {
        let get = |j: Option<usize>| j.map_or(0.0, |j| row[j]);
        let x: [f64; 12] = std::array::from_fn(|i| row[state_cols[i]]);
        let r: [f64; 12] = std::array::from_fn(|i| get(ref_cols[i]));
        let mut o = ControlOutput::default();
        for &(j, slot) in &outputs {
            slot.store(&mut o, row[j]);
        }
        let reference = ReferenceSample {
            pos: Vector3::new(r[0], r[1], r[2]),
            vel: Vector3::new(r[4], r[5], r[6]),
            acc: Vector3::new(r[8], r[9], r[10]),
            psi: [r[3], r[7], r[11]],
        };
        let applied = Command::from_array(std::array::from_fn(|i| get(applied_cols[i])));
        tr.push(
            row[t_col],
            &QuadState::from_array(&x),
            &reference,
            &o,
            &applied,
            get(applied_cols[4]),
        );
    }
    Ok(tr)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::models::{APID, ASMC, PPASMC};
    use crate::model::{Causality, Session, VarType};

    /// Every output a controller FMU declares, read through its table and stored back by
    /// [`OutputSlot`], gives exactly the core controller's output for the same inputs.
    #[test]
    fn controller_outputs_round_trip_through_the_columns() {
        use crate::core::apid::Apid;
        use crate::core::asmc::Asmc;
        use crate::core::ppasmc::Ppasmc;
        use crate::core::Controller;
        let x = [
            0.1, -0.2, 0.3, 0.01, -0.02, 0.03, 0.5, -0.5, 0.2, 0.1, 0.0, -0.1,
        ];
        let r = [0.5, -0.5, 0.5, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0];
        let (xs, rs) = (
            QuadState::from_array(&x),
            ReferenceSample {
                pos: Vector3::new(r[0], r[1], r[2]),
                vel: Vector3::new(r[4], r[5], r[6]),
                acc: Vector3::new(r[8], r[9], r[10]),
                psi: [r[3], r[7], r[11]],
            },
        );
        let expected = [
            Ppasmc::new(Default::default())
                .unwrap()
                .output(0.0, &xs, &rs),
            Asmc::new(Default::default()).unwrap().output(0.0, &xs, &rs),
            Apid::new(Default::default()).unwrap().output(0.0, &xs, &rs),
        ];
        for (entry, want) in [&PPASMC, &ASMC, &APID].into_iter().zip(expected) {
            let mut s = Session::new(entry);
            let mut names = vec!["t"];
            let mut row = vec![0.0];
            for (n, v) in STATES.iter().chain(&REFERENCE).zip(x.iter().chain(&r)) {
                s.set(&[s.find(n).unwrap().vr], &[*v]).unwrap();
                names.push(n);
                row.push(*v);
            }
            for v in entry
                .variables()
                .iter()
                .filter(|v| v.causality == Causality::Output)
            {
                names.push(v.name);
                row.push(match v.ty {
                    VarType::Real => {
                        let mut o = [0.0];
                        s.get(&[v.vr], &mut o).unwrap();
                        o[0]
                    }
                    _ => {
                        let mut o = [false];
                        s.get(&[v.vr], &mut o).unwrap();
                        o[0] as u8 as f64
                    }
                });
            }
            let tr = trace_from_columns(&Columns {
                names: &names,
                data: &row,
            })
            .unwrap_or_else(|e| panic!("{}: {e}", entry.identifier));
            assert_eq!(tr.output[0], want, "{}", entry.identifier);
            assert_eq!(tr.state[0].to_array(), x);
        }
    }

    #[test]
    fn bad_recordings_are_refused() {
        let e = |names: &[&str], data: &[f64]| trace_from_columns(&Columns { names, data });
        assert!(e(&["t"], &[0.0])
            .unwrap_err()
            .contains("column x is missing"));
        assert!(e(&["t", "x"], &[0.0])
            .unwrap_err()
            .contains("do not fill rows"));
        let mut names: Vec<&str> = vec!["t"];
        names.extend(STATES.iter().chain(&REFERENCE[..4]).chain(&COMMANDS));
        names.push("nonsense");
        let data = vec![0.0; names.len()];
        assert!(e(&names, &data)
            .unwrap_err()
            .contains("unknown column nonsense"));
    }
}
