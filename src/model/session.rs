//! A safe instance of one model: the phase, the time, all-or-nothing sets, the step check,
//! reset and snapshots, with typed errors. The FMI 2.0 functions ([`crate::fmi`]) and the C
//! API ([`crate::capi`]) are thin shims over it: they check pointers, map [`ErrorKind`] to
//! their status codes and log; the rules live here, once.

use std::fmt;

use std::marker::PhantomData;

use super::adapter::{DynModel, ModelEntry, Refused, StepFailure, Warnings};
use super::variable::{Causality, ValueReference, VarType, Variability, Variable};
use crate::core::ControlOutput;

/// Where an instance is in its life. Codes are explicit: they are stored in serialized states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Phase {
    /// Created (or reset): parameters and inputs may be set.
    Instantiated = 0,
    /// Between enter and exit initialization.
    InitializationMode = 1,
    /// Initialized, ready for the next step.
    StepComplete = 2,
    /// A step ended with the model asking to stop ([`StepFailure::Terminate`]).
    StepFailed = 3,
    Terminated = 4,
    /// The model refused its parameters or a step failed: read, reset or free.
    Error = 5,
    /// A panic was caught: nothing but free.
    Fatal = 6,
}

impl Phase {
    pub const ALL: [Phase; 7] = [
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::StepFailed,
        Phase::Terminated,
        Phase::Error,
        Phase::Fatal,
    ];

    pub const fn code(self) -> u8 {
        self as u8
    }

    pub fn from_code(code: u8) -> Option<Phase> {
        Phase::ALL.into_iter().find(|p| p.code() == code)
    }

    pub const fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "instantiated",
            Phase::InitializationMode => "initializationMode",
            Phase::StepComplete => "stepComplete",
            Phase::StepFailed => "stepFailed",
            Phase::Terminated => "terminated",
            Phase::Error => "error",
            Phase::Fatal => "fatal",
        }
    }

    /// After `fmi2ExitInitializationMode` succeeded (the core objects exist).
    pub const fn initialized(self) -> bool {
        matches!(
            self,
            Phase::StepComplete | Phase::StepFailed | Phase::Terminated
        )
    }
}

/// What went wrong, for the shims' status codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// No variable with that value reference or name.
    UnknownVariable,
    /// A variable of another base type.
    WrongType,
    /// The variable may not be set (an output; a fixed parameter after initialization).
    NotSettable,
    /// A value that is not accepted: not finite, an Integer outside its range, a time or step
    /// that is not finite or not > 0, a communication point that is not the instance's time.
    InvalidArgument,
    /// The call is not allowed in this phase.
    IllegalCall,
    /// The model refused (parameters at initialization or at a tunable update, a step that
    /// would need unbounded work, a failed step). After a failed initialization or step the
    /// phase is [`Phase::Error`]; a refused set or step check changes nothing.
    ModelError,
    /// The step was taken and the model asks to stop ([`Phase::StepFailed`]).
    Terminate,
    /// A saved state that is corrupt, of another model or version, or not valid.
    BadState,
    /// An output is not finite: a bug or a state outside its bounds; nothing is returned.
    NonFiniteOutput,
}

/// A failed call of the session: its kind and a message (without the function name: each
/// shim prefixes its own).
#[derive(Debug, Clone, PartialEq)]
pub struct SessionError {
    pub kind: ErrorKind,
    pub message: String,
}

impl fmt::Display for SessionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

pub type Result<T> = std::result::Result<T, SessionError>;

pub(crate) fn err<T>(kind: ErrorKind, message: impl Into<String>) -> Result<T> {
    Err(SessionError {
        kind,
        message: message.into(),
    })
}

/// A model's answer to a slice get ([`DynModel`]).
pub type Read<T> = std::result::Result<(), Refused<T>>;
/// A model's answer to a slice set: `Err` names the first value reference it does not accept.
pub type Write = std::result::Result<(), ValueReference>;

/// The three base types the sessions exchange, with their table accessors and checks.
pub trait Scalar: Copy + fmt::Display {
    const TYPE: VarType;
    /// The model's values of `vrs` (see [`DynModel`]).
    fn read(model: &dyn DynModel, vrs: &[ValueReference], out: &mut [Self]) -> Read<Self>;
    fn write(model: &mut dyn DynModel, vrs: &[ValueReference], values: &[Self]) -> Write;
    /// Whether `value` may be stored in `var`.
    fn check(var: &Variable, value: Self) -> std::result::Result<(), String>;
}

impl Scalar for f64 {
    const TYPE: VarType = VarType::Real;
    fn read(model: &dyn DynModel, vrs: &[ValueReference], out: &mut [f64]) -> Read<f64> {
        model.get_reals(vrs, out)
    }
    fn write(model: &mut dyn DynModel, vrs: &[ValueReference], values: &[f64]) -> Write {
        model.set_reals(vrs, values)
    }
    fn check(_: &Variable, value: f64) -> std::result::Result<(), String> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(format!("value {value} is not finite"))
        }
    }
}

impl Scalar for i32 {
    const TYPE: VarType = VarType::Integer;
    fn read(model: &dyn DynModel, vrs: &[ValueReference], out: &mut [i32]) -> Read<i32> {
        model.get_integers(vrs, out)
    }
    fn write(model: &mut dyn DynModel, vrs: &[ValueReference], values: &[i32]) -> Write {
        model.set_integers(vrs, values)
    }
    fn check(var: &Variable, value: i32) -> std::result::Result<(), String> {
        match var.range {
            Some((lo, hi)) if !(lo..=hi).contains(&value) => Err(if var.choices.is_empty() {
                format!("must be in {lo}..={hi}, got {value}")
            } else {
                let named: Vec<String> = var
                    .choices
                    .iter()
                    .enumerate()
                    .map(|(i, c)| format!("{i} {c}"))
                    .collect();
                format!("must be one of {}, got {value}", named.join(", "))
            }),
            _ => Ok(()),
        }
    }
}

impl Scalar for bool {
    const TYPE: VarType = VarType::Boolean;
    fn read(model: &dyn DynModel, vrs: &[ValueReference], out: &mut [bool]) -> Read<bool> {
        model.get_booleans(vrs, out)
    }
    fn write(model: &mut dyn DynModel, vrs: &[ValueReference], values: &[bool]) -> Write {
        model.set_booleans(vrs, values)
    }
    fn check(_: &Variable, _: bool) -> std::result::Result<(), String> {
        Ok(())
    }
}

/// The variable of value reference `vr` in `entry`, checked to be of type `T`.
fn variable_of<T: Scalar>(
    entry: &'static ModelEntry,
    vr: ValueReference,
) -> Result<&'static Variable> {
    entry.lookup(vr, T::TYPE).map_err(|m| SessionError {
        kind: if (vr as usize) < entry.variables().len() {
            ErrorKind::WrongType
        } else {
            ErrorKind::UnknownVariable
        },
        message: m,
    })
}

/// Whether `var` is a tunable parameter.
fn tunable(var: &Variable) -> bool {
    var.causality == Causality::Parameter && var.variability == Variability::Tunable
}

/// Value references of one model checked once (each exists and is of type `T`), for a master
/// that exchanges the same ones every sample: [`Session::get_checked`] and
/// [`Session::set_checked`] skip the table lookups of every call, and whether each may be set
/// in each phase is known once; the phase and the values are still checked at every call.
#[derive(Clone)]
pub struct Checked<T> {
    entry: &'static ModelEntry,
    vrs: Vec<ValueReference>,
    vars: Vec<&'static Variable>,
    /// Whether one of them is an output (reading it tells the model, see [`Session::get`]).
    outputs: bool,
    /// Whether every one may be set before initialization, and after it.
    settable: [bool; 2],
    /// Whether one is a tunable parameter (a set after initialization may roll back).
    tunable: bool,
    _type: PhantomData<T>,
}

impl<T> Checked<T> {
    pub fn vrs(&self) -> &[ValueReference] {
        &self.vrs
    }
    pub fn len(&self) -> usize {
        self.vrs.len()
    }
    pub fn is_empty(&self) -> bool {
        self.vrs.is_empty()
    }
}

/// Everything of an instance a snapshot holds (`fmi2GetFMUstate`).
pub struct Snapshot {
    pub(crate) entry: &'static ModelEntry,
    pub(crate) model: Box<dyn DynModel>,
    pub(crate) phase: Phase,
    pub(crate) time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) terminate_requested: bool,
}

impl Snapshot {
    /// The identifier of the model the snapshot belongs to.
    pub fn identifier(&self) -> &'static str {
        self.entry.identifier
    }
}

impl Clone for Snapshot {
    fn clone(&self) -> Snapshot {
        Snapshot {
            entry: self.entry,
            model: self.model.clone_box(),
            phase: self.phase,
            time: self.time,
            stop_time: self.stop_time,
            terminate_requested: self.terminate_requested,
        }
    }
}

/// The relative tolerance on `currentCommunicationPoint` against the instance's time.
const TIME_TOLERANCE: f64 = 1e-9;

/// One instance of one model.
pub struct Session {
    state: Snapshot,
}

impl Session {
    /// A fresh instance: start values, phase instantiated, time at the default start.
    pub fn new(entry: &'static ModelEntry) -> Session {
        let mut model = (entry.create)();
        model.set_time(entry.default_experiment.start);
        Session {
            state: Snapshot {
                entry,
                model,
                phase: Phase::Instantiated,
                time: entry.default_experiment.start,
                stop_time: None,
                terminate_requested: false,
            },
        }
    }

    pub fn entry(&self) -> &'static ModelEntry {
        self.state.entry
    }
    pub fn phase(&self) -> Phase {
        self.state.phase
    }
    /// The time of the current communication point, s (always finite).
    pub fn time(&self) -> f64 {
        self.state.time
    }
    /// Whether the last step asked the master to stop.
    pub fn terminate_requested(&self) -> bool {
        self.state.terminate_requested
    }

    /// Marks the instance broken after a caught panic (only freeing it is allowed then).
    pub fn set_fatal(&mut self) {
        self.state.phase = Phase::Fatal;
    }

    fn expect(&self, phases: &[Phase], what: &str) -> Result<()> {
        if phases.contains(&self.state.phase) {
            Ok(())
        } else {
            err(
                ErrorKind::IllegalCall,
                format!(
                    "{what} is not allowed: the {} instance is in phase {}",
                    self.state.entry.identifier,
                    self.state.phase.name()
                ),
            )
        }
    }

    /// Back to the state right after creation, every internal state included.
    pub fn reset(&mut self) -> Result<()> {
        self.expect_not_fatal()?;
        *self = Session::new(self.state.entry);
        Ok(())
    }

    fn expect_not_fatal(&self) -> Result<()> {
        if self.state.phase == Phase::Fatal {
            return err(
                ErrorKind::IllegalCall,
                "the instance is broken by an earlier internal error: only free it",
            );
        }
        Ok(())
    }

    /// `fmi2SetupExperiment`: the start time and, optionally, a stop time (both finite).
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<()> {
        self.expect(&[Phase::Instantiated], "setting up the experiment")?;
        if !start.is_finite() {
            return err(
                ErrorKind::InvalidArgument,
                format!("startTime {start} is not finite"),
            );
        }
        if let Some(s) = stop {
            if !s.is_finite() || s < start {
                return err(
                    ErrorKind::InvalidArgument,
                    format!("stopTime {s} must be finite and >= startTime {start}"),
                );
            }
        }
        self.state.time = start;
        self.state.stop_time = stop;
        self.state.model.set_time(start);
        Ok(())
    }

    pub fn enter_initialization(&mut self) -> Result<()> {
        self.expect(&[Phase::Instantiated], "entering initialization")?;
        self.state.phase = Phase::InitializationMode;
        Ok(())
    }

    /// Validates the parameters and builds the core objects; on refusal the phase is
    /// [`Phase::Error`].
    pub fn exit_initialization(&mut self) -> Result<()> {
        self.expect(&[Phase::InitializationMode], "exiting initialization")?;
        match self.state.model.exit_initialization() {
            Ok(()) => {
                self.state.phase = Phase::StepComplete;
                Ok(())
            }
            Err(m) => {
                self.state.phase = Phase::Error;
                err(
                    ErrorKind::ModelError,
                    format!("{}: {m}", self.state.entry.identifier),
                )
            }
        }
    }

    pub fn terminate(&mut self) -> Result<()> {
        self.expect(&[Phase::StepComplete, Phase::StepFailed], "terminating")?;
        self.state.phase = Phase::Terminated;
        Ok(())
    }

    /// The variable of value reference `vr`, checked to be of type `T`.
    fn variable<T: Scalar>(&self, vr: ValueReference) -> Result<&'static Variable> {
        variable_of::<T>(self.state.entry, vr)
    }

    /// `vrs`, checked once to exist and be of type `T`, for [`Session::get_checked`] and
    /// [`Session::set_checked`].
    pub fn checked<T: Scalar>(&self, vrs: &[ValueReference]) -> Result<Checked<T>> {
        let vars = vrs
            .iter()
            .map(|&vr| self.variable::<T>(vr))
            .collect::<Result<Vec<_>>>()?;
        Ok(Checked {
            entry: self.state.entry,
            vrs: vrs.to_vec(),
            outputs: vars.iter().any(|v| v.causality == Causality::Output),
            settable: [false, true].map(|init| vars.iter().all(|v| v.settable(init).is_ok())),
            tunable: vars.iter().any(|v| tunable(v)),
            vars,
            _type: PhantomData,
        })
    }

    fn expect_own<T>(&self, c: &Checked<T>) -> Result<()> {
        if std::ptr::eq(c.entry, self.state.entry) {
            Ok(())
        } else {
            err(
                ErrorKind::UnknownVariable,
                format!(
                    "value references checked for {}, used on {}",
                    c.entry.identifier, self.state.entry.identifier
                ),
            )
        }
    }

    /// The variable named `name`.
    pub fn find(&self, name: &str) -> Result<&'static Variable> {
        self.state.entry.find(name).ok_or_else(|| SessionError {
            kind: ErrorKind::UnknownVariable,
            message: format!(
                "{} has no variable named '{name}'",
                self.state.entry.identifier
            ),
        })
    }

    /// Reads `vrs` into `out` (same length). Every value reference is checked first; a
    /// non-finite value is an error, never returned as a value. The model learns that outputs
    /// were read (a direct-feedthrough controller commits the sample it was read at).
    pub fn get<T: Scalar>(&mut self, vrs: &[ValueReference], out: &mut [T]) -> Result<()> {
        self.expect_not_fatal()?;
        let mut outputs = false;
        for &vr in vrs {
            outputs |= self.variable::<T>(vr)?.causality == Causality::Output;
        }
        self.read(vrs, outputs, out)
    }

    /// [`Session::get`] of value references checked once.
    pub fn get_checked<T: Scalar>(&mut self, c: &Checked<T>, out: &mut [T]) -> Result<()> {
        self.expect_not_fatal()?;
        self.expect_own(c)?;
        self.read(&c.vrs, c.outputs, out)
    }

    /// Every output of a controller at once, into `out`
    /// ([`super::adapter::Model::control_output`]), checked as [`Session::get`] checks a read
    /// of all its output variables: a Real that is not finite is refused, naming it, and the
    /// model learns that outputs were read.
    pub fn control_output(&mut self, out: &mut ControlOutput) -> Result<()> {
        self.expect_not_fatal()?;
        let id = self.state.entry.identifier;
        if !self.state.model.control_output(out) {
            return err(
                ErrorKind::UnknownVariable,
                format!("{id} is not a controller: it has no controller outputs"),
            );
        }
        if !out.is_finite() {
            // the reads of the variables name the first output that is not finite
            let vrs: Vec<ValueReference> = (self.state.entry.variables().iter())
                .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
                .map(|v| v.vr)
                .collect();
            self.read(&vrs, false, &mut vec![0.0; vrs.len()])?;
            return err(
                ErrorKind::NonFiniteOutput,
                format!("{id}: an output is not finite"),
            );
        }
        self.state.model.outputs_read();
        Ok(())
    }

    /// Reads checked `vrs`; a Real that is not finite is refused and not written.
    fn read<T: Scalar>(
        &mut self,
        vrs: &[ValueReference],
        outputs: bool,
        out: &mut [T],
    ) -> Result<()> {
        match T::read(self.state.model.as_ref(), vrs, out) {
            Err((vr, None)) => err(
                ErrorKind::ModelError,
                format!(
                    "the {} adapter does not provide vr {vr}",
                    self.state.entry.identifier
                ),
            ),
            Err((vr, Some(v))) => err(
                ErrorKind::NonFiniteOutput,
                format!(
                    "{} is {v}: no value was returned",
                    self.variable::<T>(vr)?.label()
                ),
            ),
            Ok(()) => {
                if outputs {
                    self.state.model.outputs_read();
                }
                Ok(())
            }
        }
    }

    /// Sets every `(vrs[i], values[i])` or none: all are checked (type, settable in this
    /// phase, value) before any is written, and a tunable parameter the model then refuses
    /// rolls the whole set back.
    pub fn set<T: Scalar>(&mut self, vrs: &[ValueReference], values: &[T]) -> Result<()> {
        let entry = self.state.entry;
        self.write(vrs, values, |i| variable_of::<T>(entry, vrs[i]), None)
    }

    /// [`Session::set`] of value references checked once (the phase and the values are
    /// checked at every call).
    pub fn set_checked<T: Scalar>(&mut self, c: &Checked<T>, values: &[T]) -> Result<()> {
        self.expect_own(c)?;
        let known = c.settable[self.state.phase.initialized() as usize].then_some(c.tunable);
        self.write(&c.vrs, values, |i| Ok(c.vars[i]), known)
    }

    /// [`Session::set`], with `var(i)` the variable of `vrs[i]`; `known`: every variable is
    /// known to be settable in this phase, and whether one is a tunable parameter.
    fn write<T: Scalar>(
        &mut self,
        vrs: &[ValueReference],
        values: &[T],
        var: impl Fn(usize) -> Result<&'static Variable>,
        known: Option<bool>,
    ) -> Result<()> {
        self.expect(
            &[
                Phase::Instantiated,
                Phase::InitializationMode,
                Phase::StepComplete,
            ],
            "setting a variable",
        )?;
        if values.len() != vrs.len() {
            return err(
                ErrorKind::InvalidArgument,
                format!(
                    "{} values for {} value references; nothing was set",
                    values.len(),
                    vrs.len()
                ),
            );
        }
        let initialized = self.state.phase.initialized();
        let mut any_tunable = known.unwrap_or(false);
        for (i, &v) in values.iter().enumerate() {
            let var = var(i)?;
            if known.is_none() {
                var.settable(initialized).map_err(|m| SessionError {
                    kind: ErrorKind::NotSettable,
                    message: m,
                })?;
                any_tunable |= tunable(var);
            }
            T::check(var, v).map_err(|m| SessionError {
                kind: ErrorKind::InvalidArgument,
                message: format!("{}: {m}; nothing was set", var.label()),
            })?;
        }
        let rollback = (initialized && any_tunable).then(|| self.state.model.clone_box());
        let mut result = T::write(self.state.model.as_mut(), vrs, values).or_else(|vr| {
            err(
                ErrorKind::ModelError,
                format!(
                    "the {} adapter does not accept vr {vr}",
                    self.state.entry.identifier
                ),
            )
        });
        if result.is_ok() && rollback.is_some() {
            if let Err(m) = self.state.model.update_parameters() {
                let id = self.state.entry.identifier;
                result = err(ErrorKind::ModelError, format!("{id}: {m}; nothing was set"));
            }
        }
        if let (Err(_), Some(old)) = (&result, rollback) {
            self.state.model = old;
        }
        result
    }

    /// One communication step from `t` (the instance's time) by `h`. A bad argument or a step
    /// the model refuses in advance changes nothing; a failed step puts the instance in the
    /// error phase; a step after which the model asks to stop leaves it in
    /// [`Phase::StepFailed`] with the time advanced.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Warnings> {
        self.expect(&[Phase::StepComplete], "a step")?;
        let now = self.state.time;
        if !t.is_finite() || (t - now).abs() > TIME_TOLERANCE * now.abs().max(1.0) {
            return err(
                ErrorKind::InvalidArgument,
                format!("currentCommunicationPoint {t} does not match the instance time {now}"),
            );
        }
        if !(h > 0.0 && h.is_finite() && (t + h).is_finite()) {
            return err(
                ErrorKind::InvalidArgument,
                format!("communicationStepSize {h} must be > 0 with t + h finite (t = {t})"),
            );
        }
        if let Some(stop) = self.state.stop_time {
            if t + h > stop + TIME_TOLERANCE * stop.abs().max(1.0) {
                return err(
                    ErrorKind::InvalidArgument,
                    format!("a step from {t} by {h} passes the stop time {stop}"),
                );
            }
        }
        let id = self.state.entry.identifier;
        self.state
            .model
            .check_step(t, h)
            .map_err(|m| SessionError {
                kind: ErrorKind::ModelError,
                message: format!("{id}: {m}; the step was not taken"),
            })?;
        let result = self.state.model.do_step(t, h);
        match result {
            Ok(warnings) => {
                self.advance(t + h);
                Ok(warnings)
            }
            Err(StepFailure::Terminate(m)) => {
                self.advance(t + h);
                self.state.phase = Phase::StepFailed;
                self.state.terminate_requested = true;
                err(ErrorKind::Terminate, format!("{id} at t = {}: {m}", t + h))
            }
            Err(StepFailure::Error(m)) => {
                self.state.phase = Phase::Error;
                err(ErrorKind::ModelError, format!("{id} at t = {t}: {m}"))
            }
        }
    }

    fn advance(&mut self, time: f64) {
        self.state.time = time;
        self.state.model.set_time(time);
    }

    /// A copy of everything but the host's settings.
    pub fn snapshot(&self) -> Snapshot {
        self.state.clone()
    }

    /// Restores a snapshot of this model (checked: the model and its validity).
    pub fn restore(&mut self, snap: &Snapshot) -> Result<()> {
        self.expect_not_fatal()?;
        if !std::ptr::eq(snap.entry, self.state.entry) {
            return err(
                ErrorKind::BadState,
                format!(
                    "the state belongs to model {}, not {}",
                    snap.entry.identifier, self.state.entry.identifier
                ),
            );
        }
        super::snapshot::validate(snap)?;
        self.state = snap.clone();
        self.state.model.set_time(self.state.time);
        Ok(())
    }

    /// The serialized form of `snap` (see [`super::snapshot`]).
    pub fn serialize(&self, snap: &Snapshot) -> Result<Vec<u8>> {
        super::snapshot::to_bytes(snap)
    }

    /// A snapshot from bytes, validated as strictly as initialization validates.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot> {
        super::snapshot::from_bytes(self.state.entry, bytes)
    }
}
