//! A co-simulation master over three [`Session`]s (reference → controller ← plant,
//! controller → plant), wired by variable name as any FMI master wires the FMUs: the orders of
//! calls users meet (Gauss–Seidel, Jacobi), connectors that start propagated, at start values
//! or at zero, and command and measurement delays in samples. It is the native runner of the
//! campaigns (`qf_run_case`), and the reference the FMU masters of the Python tests are checked
//! against: through the same model layer, a case gives the same numbers here as through the
//! FMUs.

use std::collections::BTreeMap;
use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::models::{controllers, HELIX, PLANT};
use super::session::{Checked, Session};
use super::trace::{APPLIED, COMMANDS, REFERENCE, STATES};
use super::variable::{Causality, VarType};
use crate::core::controller::ControlOutput;
use crate::core::scenario::{sane_command, Outcome, Scenario, Summary, SummaryBuilder, Trace};
use crate::core::types::{Command, QuadState, ReferenceSample};
use nalgebra::Vector3;

/// The order of the calls within one communication step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MasterOrder {
    /// Set the controller's inputs from the plant and the reference, read its outputs, set
    /// the plant's inputs, then step every FMU (what `scenario::run` does).
    #[default]
    GaussSeidel,
    /// Read every output first (the controller's still from its previous inputs), then set
    /// every input, then step every FMU: SSP runners and most co-simulation platforms.
    Jacobi,
}

/// What the connectors hold before the first exchange.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Connectors {
    /// The master propagates the initial outputs (plant, reference, then the controller's
    /// commands) to the inputs before the first step.
    #[default]
    Propagated,
    /// Each input starts at its declared start value.
    StartValues,
    /// Every connector starts at 0 (fmpy's `simulate_ssp`).
    Zero,
}

/// A parameter value by FMU variable name: a number (Real or Integer) or a Boolean.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ParamValue {
    Bool(bool),
    Number(f64),
}

/// One closed-loop case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CaseSpec {
    /// `PPASMC`, `ASMC` or `APID`.
    pub controller: String,
    /// Parameters by FMU variable name (a name of another FMU is an error).
    pub plant: BTreeMap<String, ParamValue>,
    pub controller_parameters: BTreeMap<String, ParamValue>,
    pub reference: BTreeMap<String, ParamValue>,
    /// Simulated time, s.
    pub duration: f64,
    /// Communication (control) step, s.
    pub step: f64,
    /// Tables 1–2 over `t < metrics_until`, s.
    pub metrics_until: f64,
    pub order: MasterOrder,
    pub connectors: Connectors,
    /// The plant receives the command of `command_delay` samples before.
    pub command_delay: usize,
    /// The controller receives the plant state of `measurement_delay` samples before.
    pub measurement_delay: usize,
}

impl Default for CaseSpec {
    fn default() -> Self {
        CaseSpec {
            controller: "PPASMC".into(),
            plant: BTreeMap::new(),
            controller_parameters: BTreeMap::new(),
            reference: BTreeMap::new(),
            duration: 20.0,
            step: crate::core::scenario::CONTROL_STEP,
            metrics_until: crate::core::scenario::PAPER_DURATION,
            order: MasterOrder::default(),
            connectors: Connectors::default(),
            command_delay: 0,
            measurement_delay: 0,
        }
    }
}

/// Largest delay accepted, samples (a delay buffer is bounded work too).
pub const MAX_DELAY: usize = 10_000;
/// Most steps of one case.
pub const MAX_STEPS: usize = 100_000_000;

/// The result of a case: its summary (the one of `Run::summary`) and, if asked, the trace.
#[derive(Debug, Clone)]
pub struct CaseResult {
    pub summary: Summary,
    pub trace: Trace,
}

fn set_params(s: &mut Session, params: &BTreeMap<String, ParamValue>) -> Result<(), String> {
    let id = s.entry().identifier;
    for (name, v) in params {
        let var = s.find(name).map_err(|e| format!("{id}: {}", e.message))?;
        let (vr, ty, causality) = (var.vr, var.ty, var.causality);
        if causality != Causality::Parameter {
            return Err(format!("{id}.{name} is not a parameter"));
        }
        let result = match (ty, v) {
            (VarType::Real, ParamValue::Number(x)) => s.set(&[vr], &[*x]),
            (VarType::Integer, ParamValue::Number(x)) if x.fract() == 0.0 && x.abs() < 2e9 => {
                s.set(&[vr], &[*x as i32])
            }
            (VarType::Boolean, ParamValue::Bool(b)) => s.set(&[vr], &[*b]),
            _ => {
                return Err(format!(
                    "{id}.{name}: a {} value is needed, got {v:?}",
                    ty.xml_name()
                ))
            }
        };
        result.map_err(|e| format!("{id}.{name}: {}", e.message))?;
    }
    Ok(())
}

/// The Real variables `names` of `s`, checked once for the loop.
fn reals(s: &Session, names: &[&str]) -> Result<Checked<f64>, String> {
    let vrs = names
        .iter()
        .map(|n| s.find(n).map(|v| v.vr))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.message)?;
    s.checked(&vrs).map_err(|e| e.message)
}

/// Reads `N` Real values (no allocation: the loop reads every sample).
fn read_array<const N: usize>(s: &mut Session, vrs: &Checked<f64>) -> Result<[f64; N], String> {
    debug_assert_eq!(vrs.len(), N);
    let mut out = [0.0; N];
    s.get_checked(vrs, &mut out).map_err(|e| e.message)?;
    Ok(out)
}

/// The controller's outputs of this sample into `out` (one read of all its output
/// variables).
fn read_outputs(s: &mut Session, out: &mut ControlOutput) -> Result<(), String> {
    s.control_output(out).map_err(|e| e.message)
}

/// The 24 controller inputs: the plant states, then the reference.
fn controller_inputs(x: &[f64; 12], r: &[f64; 12]) -> [f64; 24] {
    std::array::from_fn(|i| if i < 12 { x[i] } else { r[i - 12] })
}

fn reference_sample(r: &[f64]) -> ReferenceSample {
    ReferenceSample {
        pos: Vector3::new(r[0], r[1], r[2]),
        vel: Vector3::new(r[4], r[5], r[6]),
        acc: Vector3::new(r[8], r[9], r[10]),
        psi: [r[3], r[7], r[11]],
    }
}

/// The declared start values of `vrs` (the inputs a master copies to its connectors).
fn start_values(s: &Session, vrs: &Checked<f64>) -> Vec<f64> {
    vrs.vrs()
        .iter()
        .map(|&vr| match s.entry().variables()[vr as usize].start {
            Some(super::variable::Value::Real(x)) => x,
            _ => 0.0,
        })
        .collect()
}

/// A delay line of `d` samples, primed with `initial`.
struct Delay<const N: usize> {
    line: VecDeque<[f64; N]>,
}

impl<const N: usize> Delay<N> {
    fn new(d: usize, initial: [f64; N]) -> Delay<N> {
        let mut line = VecDeque::with_capacity(d + 1);
        line.extend(std::iter::repeat_n(initial, d));
        Delay { line }
    }
    /// Pushes the newest value and returns the one `d` samples old.
    fn push(&mut self, v: [f64; N]) -> [f64; N] {
        self.line.push_back(v);
        self.line.pop_front().unwrap_or(v)
    }
}

/// Runs one case and keeps its trace. The parameters that name a thrust limit of the plant
/// (`U1_min` ...) are not copied to the controller: give both, as the scenarios do.
pub fn run_case(spec: &CaseSpec) -> Result<CaseResult, String> {
    let mut trace = Trace::default();
    let summary = run(spec, Some(&mut trace))?;
    Ok(CaseResult { summary, trace })
}

/// Runs one case for its summary alone (`qf_run_case`, the campaigns): no trace is kept, the
/// summary is [`run_case`]'s.
pub fn summarize_case(spec: &CaseSpec) -> Result<Summary, String> {
    run(spec, None)
}

/// Runs one case, recording its samples in `trace` if given.
fn run(spec: &CaseSpec, mut trace: Option<&mut Trace>) -> Result<Summary, String> {
    let entry = controllers()
        .find(|e| e.identifier == spec.controller)
        .ok_or_else(|| format!("unknown controller '{}'", spec.controller))?;
    if !(spec.step > 0.0 && spec.step.is_finite()) {
        return Err(format!("step must be finite and > 0, got {}", spec.step));
    }
    if !(spec.duration >= 0.0 && spec.duration.is_finite()) {
        return Err(format!(
            "duration must be finite and >= 0, got {}",
            spec.duration
        ));
    }
    let steps = (spec.duration / spec.step).round();
    if steps > MAX_STEPS as f64 {
        return Err(format!("{steps} steps exceed the limit of {MAX_STEPS}"));
    }
    if spec.command_delay > MAX_DELAY || spec.measurement_delay > MAX_DELAY {
        return Err(format!("a delay above {MAX_DELAY} samples"));
    }
    let mut plant = Session::new(&PLANT);
    let mut ctl = Session::new(entry);
    let mut reference = Session::new(&HELIX);
    set_params(&mut plant, &spec.plant)?;
    set_params(&mut ctl, &spec.controller_parameters)?;
    set_params(&mut reference, &spec.reference)?;
    for s in [&mut reference, &mut ctl, &mut plant] {
        s.setup_experiment(0.0, None).map_err(|e| e.message)?;
        s.enter_initialization().map_err(|e| e.message)?;
        s.exit_initialization().map_err(|e| e.message)?;
    }
    let (vr_ref, vr_state) = (reals(&reference, &REFERENCE)?, reals(&plant, &STATES)?);
    let vr_ctl_in = reals(&ctl, &[&STATES[..], &REFERENCE[..]].concat())?;
    let vr_ctl_cmd = reals(&ctl, &COMMANDS)?;
    let vr_plant_in = reals(&plant, &COMMANDS)?;
    let (vr_applied, vr_disturbance) =
        (reals(&plant, &APPLIED[..4])?, reals(&plant, &APPLIED[4..])?);

    // The connectors before the first exchange.
    let x0: [f64; 12] = read_array(&mut plant, &vr_state)?;
    let r0: [f64; 12] = read_array(&mut reference, &vr_ref)?;
    let (x_conn, r_conn, u_conn): ([f64; 12], [f64; 12], [f64; 4]) = match spec.connectors {
        Connectors::Propagated => {
            ctl.set_checked(&vr_ctl_in, &controller_inputs(&x0, &r0))
                .map_err(|e| e.message)?;
            (x0, r0, read_array(&mut ctl, &vr_ctl_cmd)?)
        }
        Connectors::StartValues => {
            let cin = start_values(&ctl, &vr_ctl_in);
            let u = start_values(&plant, &vr_plant_in);
            (
                std::array::from_fn(|i| cin[i]),
                std::array::from_fn(|i| cin[12 + i]),
                std::array::from_fn(|i| u[i]),
            )
        }
        Connectors::Zero => ([0.0; 12], [0.0; 12], [0.0; 4]),
    };
    if spec.connectors != Connectors::Propagated {
        ctl.set_checked(&vr_ctl_in, &controller_inputs(&x_conn, &r_conn))
            .map_err(|e| e.message)?;
        plant
            .set_checked(&vr_plant_in, &u_conn)
            .map_err(|e| e.message)?;
    }
    let mut measured = Delay::new(spec.measurement_delay, x_conn);
    let mut commanded = Delay::new(spec.command_delay, u_conn);

    let h = spec.step;
    let n = steps as usize;
    if let Some(tr) = trace.as_deref_mut() {
        *tr = Trace::with_capacity(n);
    }
    let mut summary = SummaryBuilder::new(h, spec.metrics_until);
    let mut outcome = Outcome::Completed;
    let mut out = ControlOutput::default();
    let mut t = 0.0;
    for _ in 0..n {
        let r: [f64; 12] = read_array(&mut reference, &vr_ref)?;
        let x: [f64; 12] = read_array(&mut plant, &vr_state)?;
        // The disturbance at t_k (the plant outputs it at its current time), for the trace
        // (reading the plant's outputs changes nothing in it).
        let d = match trace {
            Some(_) => read_array::<1>(&mut plant, &vr_disturbance)?[0],
            None => 0.0,
        };
        let u: [f64; 4] = match spec.order {
            MasterOrder::GaussSeidel => {
                let xm = measured.push(x);
                ctl.set_checked(&vr_ctl_in, &controller_inputs(&xm, &r))
                    .map_err(|e| e.message)?;
                read_outputs(&mut ctl, &mut out)?;
                // the commands through their variables: the connector to the plant, wired
                // by name as any master wires it (`out.command` holds the same values)
                read_array(&mut ctl, &vr_ctl_cmd)?
            }
            MasterOrder::Jacobi => {
                read_outputs(&mut ctl, &mut out)?;
                let u = read_array(&mut ctl, &vr_ctl_cmd)?;
                let xm = measured.push(x);
                ctl.set_checked(&vr_ctl_in, &controller_inputs(&xm, &r))
                    .map_err(|e| e.message)?;
                u
            }
        };
        let applied_cmd = commanded.push(u);
        if let Err(reason) = sane_command(&Command::from_array(u)) {
            outcome = Outcome::Stopped { t, reason };
            break;
        }
        plant
            .set_checked(&vr_plant_in, &applied_cmd)
            .map_err(|e| e.message)?;
        // The plant first: a failed plant step ends the run before the sample is recorded,
        // a failed controller step after it (as the native loop does).
        if let Err(e) = plant.do_step(t, h) {
            outcome = Outcome::Stopped {
                t,
                reason: e.message,
            };
            break;
        }
        let (state, r) = (QuadState::from_array(&x), reference_sample(&r));
        summary.push(t, &state, &r, &out);
        if let Some(tr) = trace.as_deref_mut() {
            let a: [f64; 4] = read_array(&mut plant, &vr_applied)?;
            tr.push(t, &state, &r, &out, &Command::from_array(a), d);
        }
        if let Some(e) = [&mut ctl, &mut reference]
            .into_iter()
            .find_map(|s| s.do_step(t, h).err())
        {
            outcome = Outcome::Stopped {
                t,
                reason: e.message,
            };
            break;
        }
        t += h;
    }
    Ok(summary.finish(&summary_scenario(spec), &outcome))
}

/// The scenario a case's summary reports against (its step, duration and thrust limits).
fn summary_scenario(spec: &CaseSpec) -> Scenario {
    let mut scn = Scenario {
        control_step: spec.step,
        duration: spec.duration,
        ..Scenario::comparison()
    };
    scn.plant.saturation.u1 = [
        param_or(&spec.plant, "U1_min", scn.plant.saturation.u1[0]),
        param_or(&spec.plant, "U1_max", scn.plant.saturation.u1[1]),
    ];
    scn
}

fn param_or(p: &BTreeMap<String, ParamValue>, name: &str, default: f64) -> f64 {
    match p.get(name) {
        Some(ParamValue::Number(x)) => *x,
        _ => default,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::scenario::{run_default, Run};
    use crate::core::ControllerKind;
    use crate::model::session::ErrorKind;

    /// The summary as JSON text: equal texts are equal bits (−0.0 included).
    fn json(s: &Summary) -> String {
        serde_json::to_string(s).unwrap()
    }

    /// `qf_run_case`'s path, which keeps no trace, gives `traced`'s summary to the bit, with
    /// and without a command and a measurement delay.
    fn assert_summary_of_no_trace(spec: &CaseSpec, traced: &Summary) {
        assert_eq!(json(&summarize_case(spec).unwrap()), json(traced));
        let delayed = CaseSpec {
            command_delay: 2,
            measurement_delay: 1,
            ..spec.clone()
        };
        assert_eq!(
            json(&summarize_case(&delayed).unwrap()),
            json(&run_case(&delayed).unwrap().summary)
        );
    }

    /// The direct Gauss–Seidel master through the `_paper` (direct feedthrough) sessions
    /// gives the native run to the bit.
    #[test]
    fn gauss_seidel_through_the_sessions_is_the_native_run() {
        for kind in ControllerKind::ALL {
            let spec = CaseSpec {
                controller: format!("{}_paper", kind.name()),
                duration: 2.0,
                ..CaseSpec::default()
            };
            let got = run_case(&spec).unwrap();
            let mut scn = Scenario::comparison();
            scn.duration = 2.0;
            let native = run_default(&scn, kind).unwrap();
            let want = native.summary(&scn, spec.metrics_until);
            assert_eq!(got.summary, want, "{}", kind.name());
            assert_summary_of_no_trace(&spec, &got.summary);
            assert_eq!(got.trace.state, native.trace.state);
            assert_eq!(got.trace.output, native.trace.output);
            assert_eq!(got.trace.disturbance, native.trace.disturbance);
            assert_eq!(got.trace.applied, native.trace.applied);
        }
    }

    /// The printed limits: PPASMC loses control and its anti-windup state runs away; the run
    /// stops at the same sample here and natively, with the same figures.
    #[test]
    fn a_runaway_stops_at_the_same_sample_as_natively() {
        let limits: BTreeMap<String, ParamValue> = [("U1_min", -20.0), ("U1_max", 20.0)]
            .into_iter()
            .map(|(k, v)| (k.to_string(), ParamValue::Number(v)))
            .collect();
        let spec = CaseSpec {
            controller: "PPASMC_paper".into(),
            plant: limits.clone(),
            controller_parameters: limits,
            duration: 4.0,
            ..CaseSpec::default()
        };
        let got = run_case(&spec).unwrap().summary;
        assert_summary_of_no_trace(&spec, &got);
        let mut scn = Scenario::printed_limits();
        scn.duration = 4.0;
        let want = run_default(&scn, ControllerKind::Ppasmc)
            .unwrap()
            .summary(&scn, spec.metrics_until);
        assert_eq!(got.table, want.table);
        assert_eq!(got.loss_of_control_at, want.loss_of_control_at);
        match (&got.outcome, &want.outcome) {
            (Outcome::Stopped { t: a, reason }, Outcome::Stopped { t: b, .. }) => {
                assert_eq!(a, b);
                assert!(reason.contains("beyond its sane bound"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
    }

    /// The sampled controllers give the same closed loop whatever the order of calls: every
    /// master order and connector start (a first sample against zero connectors re-seeds).
    #[test]
    fn sampled_controllers_give_one_closed_loop_in_every_master() {
        for kind in ControllerKind::ALL {
            let run = |order, connectors| {
                let spec = CaseSpec {
                    controller: kind.name().into(),
                    duration: 2.0,
                    order,
                    connectors,
                    ..CaseSpec::default()
                };
                let traced = run_case(&spec).unwrap();
                assert_summary_of_no_trace(&spec, &traced.summary);
                // and the summary of the recorded trace
                let recorded = Run {
                    trace: traced.trace.clone(),
                    outcome: traced.summary.outcome.clone(),
                };
                assert_eq!(
                    json(&recorded.summary(&summary_scenario(&spec), spec.metrics_until)),
                    json(&traced.summary)
                );
                traced
            };
            let gs = run(MasterOrder::GaussSeidel, Connectors::Propagated);
            let jacobi = run(MasterOrder::Jacobi, Connectors::Propagated);
            assert_eq!(gs.trace.state, jacobi.trace.state, "{}", kind.name());
            assert_eq!(gs.summary, jacobi.summary);
            for connectors in [Connectors::StartValues, Connectors::Zero] {
                let other = run(MasterOrder::Jacobi, connectors);
                assert!(
                    other.summary.loss_of_control_at.is_none(),
                    "{}",
                    kind.name()
                );
                for i in 0..3 {
                    let (a, b) = (gs.summary.table.rmse[i], other.summary.table.rmse[i]);
                    assert!(
                        (a - b).abs() <= 0.02 * a,
                        "{} {connectors:?}: {a} {b}",
                        kind.name()
                    );
                }
            }
        }
    }

    /// `Session::control_output`, the master's one read of a sample, gives what the output
    /// variables give one by one, in every controller FMU: before initialization, after it,
    /// after an input changed and after steps; and an output that is not finite is refused
    /// as the read of its variable refuses it.
    #[test]
    fn the_bulk_read_of_a_sample_is_its_output_variables() {
        use super::super::session::SessionError;
        use super::super::trace::{OutputSlot, REPORTING_OUTPUTS};
        let one_by_one = |s: &mut Session| -> Result<ControlOutput, SessionError> {
            let mut o = ControlOutput::default();
            for v in s.entry().variables() {
                if v.causality != Causality::Output || REPORTING_OUTPUTS.contains(&v.name) {
                    continue;
                }
                let slot = OutputSlot::of(v.name).unwrap();
                if v.ty == VarType::Real {
                    let mut x = [0.0];
                    s.get(&[v.vr], &mut x)?;
                    slot.store(&mut o, x[0]);
                } else {
                    let mut b = [false];
                    s.get(&[v.vr], &mut b)?;
                    slot.store(&mut o, b[0] as u8 as f64);
                }
            }
            Ok(o)
        };
        let bulk = |s: &mut Session| {
            let mut o = ControlOutput::default();
            s.control_output(&mut o).map(|()| o)
        };
        for entry in controllers() {
            let id = entry.identifier;
            let mut s = Session::new(entry);
            let inputs = reals(&s, &[&STATES[..], &REFERENCE[..]].concat()).unwrap();
            let mut u: [f64; 24] = std::array::from_fn(|i| 0.05 * (i as f64 - 11.5));
            s.set_checked(&inputs, &u).unwrap();
            assert_eq!(bulk(&mut s).unwrap(), one_by_one(&mut s).unwrap(), "{id}");
            s.setup_experiment(0.0, None).unwrap();
            s.enter_initialization().unwrap();
            s.exit_initialization().unwrap();
            let mut t = 0.0;
            for _ in 0..5 {
                assert_eq!(bulk(&mut s).unwrap(), one_by_one(&mut s).unwrap(), "{id}");
                u[0] += 0.01;
                s.set_checked(&inputs, &u).unwrap();
                assert_eq!(bulk(&mut s).unwrap(), one_by_one(&mut s).unwrap(), "{id}");
                s.do_step(t, 1e-3).unwrap();
                t += 1e-3;
            }
            if id.ends_with("_paper") {
                // the direct variant commits the sample the host read: the bulk read counts
                // as a read, as the reads one by one do
                let started = |u: &[f64; 24]| {
                    let mut s = Session::new(entry);
                    s.set_checked(&inputs, u).unwrap();
                    s.setup_experiment(0.0, None).unwrap();
                    s.enter_initialization().unwrap();
                    s.exit_initialization().unwrap();
                    s
                };
                let (mut by_bulk, mut by_variables) = (started(&u), started(&u));
                bulk(&mut by_bulk).unwrap();
                one_by_one(&mut by_variables).unwrap();
                let moved: [f64; 24] = std::array::from_fn(|i| u[i] + 0.1);
                for s in [&mut by_bulk, &mut by_variables] {
                    s.set_checked(&inputs, &moved).unwrap();
                    s.do_step(0.0, 1e-3).unwrap();
                }
                assert_eq!(bulk(&mut by_bulk), bulk(&mut by_variables), "{id}");
                // x − x_d overflows
                (u[0], u[12]) = (1e308, -1e308);
                s.set_checked(&inputs, &u).unwrap();
                let (a, b) = (bulk(&mut s).unwrap_err(), one_by_one(&mut s).unwrap_err());
                assert_eq!(a.kind, ErrorKind::NonFiniteOutput, "{id}: {a}");
                assert_eq!(a, b, "{id}");
                assert!(a.message.contains("no value was returned"), "{id}: {a}");
            }
        }
        let mut plant = Session::new(&PLANT);
        let e = bulk(&mut plant).unwrap_err();
        assert_eq!(e.kind, ErrorKind::UnknownVariable, "{e}");
    }

    #[test]
    fn bad_cases_are_refused_naming_what() {
        let e = |f: fn(&mut CaseSpec)| {
            let mut s = CaseSpec::default();
            f(&mut s);
            run_case(&s).unwrap_err()
        };
        assert!(e(|s| s.controller = "PID".into()).contains("unknown controller 'PID'"));
        assert!(e(|s| s.controller = "QuadrotorPlant".into()).contains("unknown controller"));
        assert!(e(|s| s.step = 0.0).contains("step must be"));
        assert!(e(|s| {
            s.plant.insert("mass".into(), ParamValue::Number(1.0));
        })
        .contains("QuadrotorPlant has no variable named 'mass'"));
        assert!(e(|s| {
            s.plant.insert("m".into(), ParamValue::Number(-1.0));
        })
        .contains("invalid parameter m"));
        assert!(e(|s| {
            s.plant.insert("x".into(), ParamValue::Number(1.0));
        })
        .contains("not a parameter"));
        assert!(e(|s| s.command_delay = MAX_DELAY + 1).contains("delay"));
    }
}
