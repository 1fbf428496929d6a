//! C API for direct linking (`include/quadfmu.h`): the models of the FMUs, without FMI.
//!
//! The second and last FFI module of the crate besides [`crate::fmi`]. It is a thin layer on
//! the same adapters ([`crate::fmi::models::MODELS`], [`DynModel`]) and the same rules as the
//! FMU layer, reusing its checks ([`lookup`], [`Variable::settable`]): fixed parameters only
//! before [`qf_initialize`], tunable parameters and inputs at any time, Reals finite, a step
//! from the handle's current time with `dt > 0`. See `docs/c-api.md`.
//!
//! - Opaque handles ([`QfModel`]), created by [`qf_model_new`], released by [`qf_free`].
//! - Every function but [`qf_last_error`] and [`qf_version`] returns a [`QfStatus`]; on
//!   failure [`qf_last_error`] gives the message (thread-local).
//! - Every body runs inside `catch_unwind`: a panic returns [`QfStatus::Panic`] and leaves the
//!   handle broken (only [`qf_free`] is accepted on it), never unwinding into C.
//!
//! Handle life cycle: *instantiated* (set parameters and inputs, read anything) →
//! [`qf_initialize`] → *initialized* (set inputs and tunable parameters, [`qf_step`], read) →
//! on a model error (rejected parameters, failed step) *failed* (read, [`qf_reset`],
//! [`qf_free`]). [`qf_reset`] returns any handle that is not broken to a fresh instantiated
//! one with the start values.
//!
//! # Safety
//!
//! The contract of every `unsafe extern "C"` function here: a handle is NULL or a live value
//! of [`qf_model_new`] not yet freed, used by one thread at a time; strings are NULL or
//! NUL-terminated; arrays are NULL or valid for the stated length. NULL is always detected.
#![allow(clippy::missing_safety_doc)]

use std::cell::RefCell;
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::OnceLock;

use crate::fmi::model::{DynModel, ModelEntry};
use crate::fmi::models::MODELS;
use crate::fmi::variable::{lookup, Causality, ValueReference, VarType, Variability, Variable};

/// The result of every call. `QF_STATUS_OK` is 0; on anything else `qf_last_error()` gives
/// the message.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QfStatus {
    Ok = 0,
    /// A required pointer argument (handle, name, output pointer, array) is NULL.
    NullArgument = 1,
    /// No model, variable or value reference of that name, number or index.
    NotFound = 2,
    /// A bad value: not finite, a step size that is not > 0, a time that is not the handle's
    /// time, a variable of another type, a name that is not UTF-8.
    InvalidArgument = 3,
    /// The variable may not be set in this phase (an output; a fixed parameter after
    /// `qf_initialize`).
    NotSettable = 4,
    /// The call is not allowed in the handle's phase (a step before `qf_initialize`, a second
    /// `qf_initialize`, a set on a failed handle, any call but `qf_free` on a broken one).
    IllegalCall = 5,
    /// The model refused: invalid parameters at `qf_initialize` or at a tunable update (the
    /// update is rolled back), or a failed step. After a failed initialize or step the handle
    /// is failed: read it, `qf_reset` or `qf_free` it.
    ModelError = 6,
    /// A panic inside the library was caught. The handle is broken: only `qf_free`.
    Panic = 7,
}

/// Base type of a variable.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QfType {
    Real = 0,
    Integer = 1,
    Boolean = 2,
}

/// FMI 2.0 causality of a variable.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QfCausality {
    Parameter = 0,
    CalculatedParameter = 1,
    Input = 2,
    Output = 3,
    Local = 4,
    Independent = 5,
}

/// FMI 2.0 variability: fixed parameters are set only before `qf_initialize`, tunable ones
/// at any time.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QfVariability {
    Fixed = 0,
    Tunable = 1,
    Discrete = 2,
    Continuous = 3,
}

/// Description of one variable; the strings are static (valid for the life of the program).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct QfVariableInfo {
    pub name: *const c_char,
    /// The value reference, as in the FMU's `modelDescription.xml`.
    pub value_reference: u32,
    pub var_type: QfType,
    pub causality: QfCausality,
    pub variability: QfVariability,
    /// Unit (e.g. `"m/s"`), `""` if dimensionless or not Real.
    pub unit: *const c_char,
    pub description: *const c_char,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Instantiated,
    Initialized,
    Failed,
    Broken,
}

impl Phase {
    const fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "instantiated",
            Phase::Initialized => "initialized",
            Phase::Failed => "failed",
            Phase::Broken => "broken",
        }
    }
}

/// An opaque model instance: one of the FMUs' models, without FMI.
pub struct QfModel {
    entry: &'static ModelEntry,
    strings: &'static [VarStrings],
    model: Box<dyn DynModel>,
    phase: Phase,
    /// Current time, s (starts at the model's default experiment start).
    time: f64,
}

impl QfModel {
    fn fresh(entry: &'static ModelEntry, strings: &'static [VarStrings]) -> QfModel {
        QfModel {
            entry,
            strings,
            model: (entry.create)(),
            phase: Phase::Instantiated,
            time: entry.default_experiment.start,
        }
    }
}

/// NUL-terminated copies of one variable's strings, built once per program.
struct VarStrings {
    name: CString,
    unit: CString,
    description: CString,
}

struct ModelStrings {
    identifier: CString,
    variables: Vec<VarStrings>,
}

fn cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

fn strings() -> &'static [ModelStrings] {
    static STRINGS: OnceLock<Vec<ModelStrings>> = OnceLock::new();
    STRINGS.get_or_init(|| {
        MODELS
            .iter()
            .map(|m| ModelStrings {
                identifier: cstring(m.identifier),
                variables: m
                    .variables
                    .iter()
                    .map(|v| VarStrings {
                        name: cstring(v.name),
                        unit: cstring(v.unit.unwrap_or("")),
                        description: cstring(v.description),
                    })
                    .collect(),
            })
            .collect()
    })
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_last_error(msg: &str) {
    LAST_ERROR.with(|e| *e.borrow_mut() = cstring(msg));
}

/// A failed call: status and message (the function name is prefixed when stored).
struct Fail(QfStatus, String);

type R = Result<(), Fail>;

fn err<T>(status: QfStatus, msg: impl Into<String>) -> Result<T, Fail> {
    Err(Fail(status, msg.into()))
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into())
}

fn finish(func: &str, result: std::thread::Result<R>) -> QfStatus {
    match result {
        Ok(Ok(())) => QfStatus::Ok,
        Ok(Err(Fail(s, msg))) => {
            set_last_error(&format!("{}: {}", func, msg));
            s
        }
        Err(p) => {
            set_last_error(&format!("{}: panic: {}", func, panic_message(p.as_ref())));
            QfStatus::Panic
        }
    }
}

/// The guard of the functions without a handle.
fn guarded(func: &str, body: impl FnOnce() -> R) -> QfStatus {
    finish(func, catch_unwind(AssertUnwindSafe(body)))
}

/// The guard of the functions with a handle: NULL and broken handles are refused; a panic
/// breaks the handle.
unsafe fn with_model(
    h: *mut QfModel,
    func: &str,
    body: impl FnOnce(&mut QfModel) -> R,
) -> QfStatus {
    if h.is_null() {
        return finish(func, Ok(err(QfStatus::NullArgument, "handle is NULL")));
    }
    // SAFETY: per the contract, a non-NULL handle is live and used by this thread only.
    let m = unsafe { &mut *h };
    if m.phase == Phase::Broken {
        return finish(
            func,
            Ok(err(
                QfStatus::IllegalCall,
                format!(
                    "the {} handle is broken by an earlier panic; only qf_free is accepted",
                    m.entry.identifier
                ),
            )),
        );
    }
    let result = catch_unwind(AssertUnwindSafe(|| body(&mut *m)));
    if result.is_err() {
        m.phase = Phase::Broken;
    }
    finish(func, result)
}

unsafe fn out_ref<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, Fail> {
    if p.is_null() {
        return err(QfStatus::NullArgument, format!("{} is NULL", what));
    }
    // SAFETY: non-NULL and, per the contract, valid for writing one T.
    Ok(unsafe { &mut *p })
}

unsafe fn str_arg<'a>(p: *const c_char, what: &str) -> Result<&'a str, Fail> {
    if p.is_null() {
        return err(QfStatus::NullArgument, format!("{} is NULL", what));
    }
    // SAFETY: non-NULL and, per the contract, NUL-terminated.
    let s = unsafe { CStr::from_ptr(p) };
    s.to_str().map_err(|_| {
        Fail(
            QfStatus::InvalidArgument,
            format!("{} is not UTF-8: {:?}", what, s),
        )
    })
}

unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Fail> {
    unsafe { crate::fmi::cslice::slice(p, n, what) }.or_else(|m| err(QfStatus::NullArgument, m))
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Fail> {
    unsafe { crate::fmi::cslice::slice_mut(p, n, what) }.or_else(|m| err(QfStatus::NullArgument, m))
}

/// The variable called `name` of the handle's model.
fn by_name(m: &QfModel, name: &str) -> Result<&'static Variable, Fail> {
    m.entry
        .variables
        .iter()
        .find(|v| v.name == name)
        .ok_or_else(|| {
            Fail(
                QfStatus::NotFound,
                format!("{} has no variable named '{}'", m.entry.identifier, name),
            )
        })
}

/// [`lookup`] with the FMU layer's messages, mapped to status codes.
fn typed(m: &QfModel, vr: ValueReference, ty: VarType) -> Result<&'static Variable, Fail> {
    lookup(m.entry.variables, vr, ty).map_err(|msg| {
        let status = if m.entry.variables.iter().any(|v| v.vr == vr) {
            QfStatus::InvalidArgument
        } else {
            QfStatus::NotFound
        };
        Fail(status, format!("{}: {}", m.entry.identifier, msg))
    })
}

fn finite(x: f64) -> Result<(), String> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(format!("value {} is not finite; nothing was set", x))
    }
}

/// Reads the values of `vrs` (every vr checked first).
fn get_values<T>(
    m: &QfModel,
    vrs: &[ValueReference],
    out: &mut [T],
    ty: VarType,
    read: impl Fn(&dyn DynModel, ValueReference) -> Option<T>,
) -> R {
    for &r in vrs {
        typed(m, r, ty)?;
    }
    for (o, &r) in out.iter_mut().zip(vrs) {
        match read(m.model.as_ref(), r) {
            Some(v) => *o = v,
            None => {
                return err(
                    QfStatus::ModelError,
                    format!(
                        "the {} adapter does not provide vr {}",
                        m.entry.identifier, r
                    ),
                )
            }
        }
    }
    Ok(())
}

/// Validates every (vr, value) pair, then writes them all; if the model refuses new tunable
/// parameters it is rolled back. Either all values are set or none (as `fmi2Set*`).
fn set_values<T: Copy>(
    m: &mut QfModel,
    vrs: &[ValueReference],
    vals: &[T],
    ty: VarType,
    check: impl Fn(T) -> Result<(), String>,
    write: impl Fn(&mut dyn DynModel, ValueReference, T) -> bool,
) -> R {
    let initialized = match m.phase {
        Phase::Instantiated => false,
        Phase::Initialized => true,
        p => {
            return err(
                QfStatus::IllegalCall,
                format!(
                    "the {} handle is {}: nothing can be set (qf_reset or qf_free it)",
                    m.entry.identifier,
                    p.name()
                ),
            )
        }
    };
    let mut tunable = false;
    for (&r, &v) in vrs.iter().zip(vals) {
        let var = typed(m, r, ty)?;
        var.settable(initialized).map_err(|msg| {
            Fail(
                QfStatus::NotSettable,
                msg.replace("fmi2ExitInitializationMode", "qf_initialize"),
            )
        })?;
        check(v).map_err(|msg| {
            Fail(
                QfStatus::InvalidArgument,
                format!("{} (vr {}): {}", var.name, r, msg),
            )
        })?;
        tunable |= var.causality == Causality::Parameter && var.variability == Variability::Tunable;
    }
    let rollback = (initialized && tunable).then(|| m.model.clone_box());
    let mut result = Ok(());
    for (&r, &v) in vrs.iter().zip(vals) {
        if !write(m.model.as_mut(), r, v) {
            result = err(
                QfStatus::ModelError,
                format!(
                    "the {} adapter does not accept vr {}",
                    m.entry.identifier, r
                ),
            );
            break;
        }
    }
    if result.is_ok() && rollback.is_some() {
        if let Err(msg) = m.model.update_parameters() {
            result = err(
                QfStatus::ModelError,
                format!("{}: {}; the values were not set", m.entry.identifier, msg),
            );
        }
    }
    if let (Err(_), Some(old)) = (&result, rollback) {
        m.model = old;
    }
    result
}

// ----------------------------------------------------------------------------------------
// Library
// ----------------------------------------------------------------------------------------

/// The library version (static string, e.g. `"0.1.0"`).
#[no_mangle]
pub extern "C" fn qf_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
}

/// The message of the last failed call on this thread (`""` if none). The pointer is valid
/// until the next `qf_*` call on the same thread; copy the text to keep it.
#[no_mangle]
pub extern "C" fn qf_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// The number of models the library serves (`*out`).
#[no_mangle]
pub unsafe extern "C" fn qf_model_count(out: *mut usize) -> QfStatus {
    guarded("qf_model_count", || {
        // SAFETY: checked for NULL; valid per the contract.
        *unsafe { out_ref(out, "out") }? = MODELS.len();
        Ok(())
    })
}

/// The identifier of model `index` (`0 <= index < qf_model_count`), a static string, e.g.
/// `"PPASMC"`.
#[no_mangle]
pub unsafe extern "C" fn qf_model_identifier(index: usize, out: *mut *const c_char) -> QfStatus {
    guarded("qf_model_identifier", || {
        // SAFETY: checked for NULL; valid per the contract.
        let out = unsafe { out_ref(out, "out") }?;
        match strings().get(index) {
            Some(s) => {
                *out = s.identifier.as_ptr();
                Ok(())
            }
            None => err(
                QfStatus::NotFound,
                format!("model index {} out of range (0..{})", index, MODELS.len()),
            ),
        }
    })
}

// ----------------------------------------------------------------------------------------
// Handles
// ----------------------------------------------------------------------------------------

/// Creates a model by identifier (`"QuadrotorPlant"`, `"PPASMC"`, `"ASMC"`, `"APID"`,
/// `"HelixReference"`, `"Passthrough"`) holding its start values; `*out` receives the handle
/// (NULL on failure). Release it with `qf_free`.
#[no_mangle]
pub unsafe extern "C" fn qf_model_new(
    identifier: *const c_char,
    out: *mut *mut QfModel,
) -> QfStatus {
    guarded("qf_model_new", || {
        // SAFETY: checked for NULL; valid per the contract.
        let out = unsafe { out_ref(out, "out") }?;
        *out = std::ptr::null_mut();
        // SAFETY: checked for NULL; NUL-terminated per the contract.
        let id = unsafe { str_arg(identifier, "identifier") }?;
        let Some(i) = MODELS.iter().position(|m| m.identifier == id) else {
            let known: Vec<&str> = MODELS.iter().map(|m| m.identifier).collect();
            return err(
                QfStatus::NotFound,
                format!("unknown model '{}' (known: {})", id, known.join(", ")),
            );
        };
        let model = QfModel::fresh(&MODELS[i], &strings()[i].variables);
        *out = Box::into_raw(Box::new(model));
        Ok(())
    })
}

/// Releases a handle (NULL is accepted and ignored). The handle must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn qf_free(h: *mut QfModel) -> QfStatus {
    if h.is_null() {
        return QfStatus::Ok;
    }
    // SAFETY: a live handle from qf_model_new, never used again by the caller.
    let m = unsafe { Box::from_raw(h) };
    guarded("qf_free", move || {
        drop(m);
        Ok(())
    })
}

/// Returns the handle to the state right after `qf_model_new` (start values, time 0). Allowed
/// in every phase but broken.
#[no_mangle]
pub unsafe extern "C" fn qf_reset(h: *mut QfModel) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_reset", |m| {
            *m = QfModel::fresh(m.entry, m.strings);
            Ok(())
        })
    }
}

/// Validates the parameters and builds the model (FMI: enter + exit initialization mode).
/// On `QF_STATUS_MODEL_ERROR` the handle is failed.
#[no_mangle]
pub unsafe extern "C" fn qf_initialize(h: *mut QfModel) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_initialize", |m| {
            if m.phase != Phase::Instantiated {
                return err(
                    QfStatus::IllegalCall,
                    format!(
                        "the {} handle is {}, not instantiated (qf_reset first)",
                        m.entry.identifier,
                        m.phase.name()
                    ),
                );
            }
            match m.model.exit_initialization() {
                Ok(()) => {
                    m.phase = Phase::Initialized;
                    Ok(())
                }
                Err(msg) => {
                    m.phase = Phase::Failed;
                    err(
                        QfStatus::ModelError,
                        format!("{}: {}", m.entry.identifier, msg),
                    )
                }
            }
        })
    }
}

/// Advances the model from `t` (which must be the handle's current time, see `qf_time`) to
/// `t + dt` (`dt > 0`, finite) with the inputs held. On `QF_STATUS_MODEL_ERROR` the handle is
/// failed and its time unchanged.
#[no_mangle]
pub unsafe extern "C" fn qf_step(h: *mut QfModel, t: f64, dt: f64) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_step", |m| {
            if m.phase != Phase::Initialized {
                return err(
                    QfStatus::IllegalCall,
                    format!(
                        "the {} handle is {}: qf_step needs an initialized handle",
                        m.entry.identifier,
                        m.phase.name()
                    ),
                );
            }
            let now = m.time;
            // The tolerance of fmi2DoStep's check of the communication point.
            if !t.is_finite() || (t - now).abs() > 1e-9 * now.abs().max(1.0) {
                return err(
                    QfStatus::InvalidArgument,
                    format!("t = {} is not the handle's time {}", t, now),
                );
            }
            if !(dt > 0.0 && dt.is_finite()) {
                return err(
                    QfStatus::InvalidArgument,
                    format!("dt = {} must be finite and > 0", dt),
                );
            }
            match m.model.do_step(t, dt) {
                Ok(()) => {
                    m.time = t + dt;
                    Ok(())
                }
                Err(msg) => {
                    m.phase = Phase::Failed;
                    err(
                        QfStatus::ModelError,
                        format!("{} at t = {}: {}", m.entry.identifier, t, msg),
                    )
                }
            }
        })
    }
}

/// The handle's current time, s (`*out`).
#[no_mangle]
pub unsafe extern "C" fn qf_time(h: *mut QfModel, out: *mut f64) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_time", |m| {
            *out_ref(out, "out")? = m.time;
            Ok(())
        })
    }
}

// ----------------------------------------------------------------------------------------
// Introspection
// ----------------------------------------------------------------------------------------

/// The number of variables of the handle's model (`*out`).
#[no_mangle]
pub unsafe extern "C" fn qf_variable_count(h: *mut QfModel, out: *mut usize) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_variable_count", |m| {
            *out_ref(out, "out")? = m.entry.variables.len();
            Ok(())
        })
    }
}

/// Description of variable `index` (`0 <= index < qf_variable_count`).
#[no_mangle]
pub unsafe extern "C" fn qf_variable_info(
    h: *mut QfModel,
    index: usize,
    out: *mut QfVariableInfo,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_variable_info", |m| {
            let out = out_ref(out, "out")?;
            let (Some(v), Some(s)) = (m.entry.variables.get(index), m.strings.get(index)) else {
                return err(
                    QfStatus::NotFound,
                    format!(
                        "variable index {} out of range (0..{})",
                        index,
                        m.entry.variables.len()
                    ),
                );
            };
            *out = QfVariableInfo {
                name: s.name.as_ptr(),
                value_reference: v.vr,
                var_type: match v.ty {
                    VarType::Real => QfType::Real,
                    VarType::Integer => QfType::Integer,
                    VarType::Boolean => QfType::Boolean,
                },
                causality: match v.causality {
                    Causality::Parameter => QfCausality::Parameter,
                    Causality::CalculatedParameter => QfCausality::CalculatedParameter,
                    Causality::Input => QfCausality::Input,
                    Causality::Output => QfCausality::Output,
                    Causality::Local => QfCausality::Local,
                    Causality::Independent => QfCausality::Independent,
                },
                variability: match v.variability {
                    Variability::Fixed => QfVariability::Fixed,
                    Variability::Tunable => QfVariability::Tunable,
                    Variability::Discrete => QfVariability::Discrete,
                    Variability::Continuous => QfVariability::Continuous,
                },
                unit: s.unit.as_ptr(),
                description: s.description.as_ptr(),
            };
            Ok(())
        })
    }
}

/// The value reference of the variable called `name` (`*out`), for `qf_get_reals` and
/// `qf_set_reals`.
#[no_mangle]
pub unsafe extern "C" fn qf_value_reference(
    h: *mut QfModel,
    name: *const c_char,
    out: *mut u32,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_value_reference", |m| {
            let out = out_ref(out, "out")?;
            *out = by_name(m, str_arg(name, "name")?)?.vr;
            Ok(())
        })
    }
}

// ----------------------------------------------------------------------------------------
// Values by name
// ----------------------------------------------------------------------------------------

/// Sets the Real variable `name` (a parameter or an input; finite).
#[no_mangle]
pub unsafe extern "C" fn qf_set_real(h: *mut QfModel, name: *const c_char, value: f64) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_set_real", |m| {
            let vr = by_name(m, str_arg(name, "name")?)?.vr;
            set_values(m, &[vr], &[value], VarType::Real, finite, |d, r, v| {
                d.set_real(r, v)
            })
        })
    }
}

/// Reads the Real variable `name` (`*out`). Allowed in every phase but broken; before
/// `qf_initialize` a controller's outputs come from its current parameters and inputs.
#[no_mangle]
pub unsafe extern "C" fn qf_get_real(
    h: *mut QfModel,
    name: *const c_char,
    out: *mut f64,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_get_real", |m| {
            let out = out_ref(out, "out")?;
            let vr = by_name(m, str_arg(name, "name")?)?.vr;
            get_values(
                m,
                &[vr],
                std::slice::from_mut(out),
                VarType::Real,
                |d, r| d.get_real(r),
            )
        })
    }
}

/// Sets the Integer variable `name` (a parameter, e.g. an option index).
#[no_mangle]
pub unsafe extern "C" fn qf_set_integer(
    h: *mut QfModel,
    name: *const c_char,
    value: i32,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_set_integer", |m| {
            let vr = by_name(m, str_arg(name, "name")?)?.vr;
            set_values(
                m,
                &[vr],
                &[value],
                VarType::Integer,
                |_| Ok(()),
                |d, r, v| d.set_integer(r, v),
            )
        })
    }
}

/// Reads the Integer variable `name` (`*out`).
#[no_mangle]
pub unsafe extern "C" fn qf_get_integer(
    h: *mut QfModel,
    name: *const c_char,
    out: *mut i32,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_get_integer", |m| {
            let out = out_ref(out, "out")?;
            let vr = by_name(m, str_arg(name, "name")?)?.vr;
            get_values(
                m,
                &[vr],
                std::slice::from_mut(out),
                VarType::Integer,
                |d, r| d.get_integer(r),
            )
        })
    }
}

/// Sets the Boolean variable `name` (0 is false, anything else true).
#[no_mangle]
pub unsafe extern "C" fn qf_set_boolean(
    h: *mut QfModel,
    name: *const c_char,
    value: c_int,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_set_boolean", |m| {
            let vr = by_name(m, str_arg(name, "name")?)?.vr;
            set_values(
                m,
                &[vr],
                &[value != 0],
                VarType::Boolean,
                |_| Ok(()),
                |d, r, v| d.set_boolean(r, v),
            )
        })
    }
}

/// Reads the Boolean variable `name` (`*out` = 0 or 1).
#[no_mangle]
pub unsafe extern "C" fn qf_get_boolean(
    h: *mut QfModel,
    name: *const c_char,
    out: *mut c_int,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_get_boolean", |m| {
            let out = out_ref(out, "out")?;
            let vr = by_name(m, str_arg(name, "name")?)?.vr;
            get_values(
                m,
                &[vr],
                std::slice::from_mut(out),
                VarType::Boolean,
                |d, r| d.get_boolean(r).map(c_int::from),
            )
        })
    }
}

// ----------------------------------------------------------------------------------------
// Real values by value reference (the fast path)
// ----------------------------------------------------------------------------------------

/// Sets `n` Real variables by value reference (see `qf_value_reference`). All are checked
/// first: either every value is set or none.
#[no_mangle]
pub unsafe extern "C" fn qf_set_reals(
    h: *mut QfModel,
    vrs: *const u32,
    n: usize,
    values: *const f64,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_set_reals", |m| {
            let vrs = slice(vrs, n, "vrs")?;
            let vals = slice(values, n, "values")?;
            set_values(m, vrs, vals, VarType::Real, finite, |d, r, v| {
                d.set_real(r, v)
            })
        })
    }
}

/// Reads `n` Real variables by value reference into `values`.
#[no_mangle]
pub unsafe extern "C" fn qf_get_reals(
    h: *mut QfModel,
    vrs: *const u32,
    n: usize,
    values: *mut f64,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_get_reals", |m| {
            let vrs = slice(vrs, n, "vrs")?;
            let out = slice_mut(values, n, "values")?;
            get_values(m, vrs, out, VarType::Real, |d, r| d.get_real(r))
        })
    }
}
