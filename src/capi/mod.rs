//! C API for direct linking (`include/quadfmu.h`): the models of the FMUs, without FMI.
//!
//! The second C interface beside [`crate::fmi`], and as thin: every rule is the
//! [`Session`]'s (fixed parameters only before [`qf_initialize`], tunable parameters and
//! inputs at any time, Reals finite, Integers in range, all-or-nothing sets, a step from the
//! handle's current time with bounded work). This module checks pointers, maps
//! [`ErrorKind`] to [`QfStatus`] and keeps the last message. See `docs/c-api.md`.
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
//! [`qf_free`]); after a step whose model asks to stop ([`QfStatus::Stopped`]) *stopped*
//! (read, reset, free). [`qf_reset`] returns any handle that is not broken to a fresh
//! instantiated one with the start values.
//!
//! # Safety
//!
//! The contract of every `unsafe extern "C"` function here: a handle is NULL or a live value
//! of [`qf_model_new`] not yet freed, used by one thread at a time; strings are NULL or
//! NUL-terminated; arrays are NULL or valid for the stated length. NULL is always detected.
#![allow(clippy::missing_safety_doc)]

use std::cell::RefCell;
use std::ffi::{c_char, c_int, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::OnceLock;

use crate::ffi::{cstring, panic_message, slice, slice_mut, str_arg};
use crate::model::models::PRODUCTS;
use crate::model::session::Scalar;
use crate::model::{
    Causality, ErrorKind, Phase, Session, SessionError, ValueReference, VarType, Variability,
};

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
    /// A bad value: not finite, an Integer outside its range, a step size that is not > 0, a
    /// time that is not the handle's time, a variable of another type, a name that is not
    /// UTF-8.
    InvalidArgument = 3,
    /// The variable may not be set in this phase (an output; a fixed parameter after
    /// `qf_initialize`).
    NotSettable = 4,
    /// The call is not allowed in the handle's phase (a step before `qf_initialize`, a second
    /// `qf_initialize`, a set on a failed handle, any call but `qf_free` on a broken one).
    IllegalCall = 5,
    /// The model refused: invalid parameters at `qf_initialize` or at a tunable update (the
    /// update is rolled back), a step that would need unbounded work (refused, nothing
    /// changes), or a failed step. After a failed initialize or step the handle is failed:
    /// read it, `qf_reset` or `qf_free` it.
    ModelError = 6,
    /// A panic inside the library was caught. The handle is broken: only `qf_free`.
    Panic = 7,
    /// The step was taken and the model asks to stop (e.g. the plant's loss of control with
    /// `on_loss_of_control = stop`): read the handle, `qf_reset` or `qf_free` it.
    Stopped = 8,
    /// An output is not finite; nothing was returned.
    NonFinite = 9,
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

/// An opaque model instance: one of the FMUs' models, without FMI.
pub struct QfModel {
    session: Session,
    strings: &'static ModelStrings,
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

fn strings() -> &'static [ModelStrings] {
    static STRINGS: OnceLock<Vec<ModelStrings>> = OnceLock::new();
    STRINGS.get_or_init(|| {
        PRODUCTS
            .iter()
            .map(|m| ModelStrings {
                identifier: cstring(m.identifier),
                variables: m
                    .variables()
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

impl From<SessionError> for Fail {
    fn from(e: SessionError) -> Fail {
        let status = match e.kind {
            ErrorKind::UnknownVariable => QfStatus::NotFound,
            ErrorKind::WrongType | ErrorKind::InvalidArgument | ErrorKind::BadState => {
                QfStatus::InvalidArgument
            }
            ErrorKind::NotSettable => QfStatus::NotSettable,
            ErrorKind::IllegalCall => QfStatus::IllegalCall,
            ErrorKind::ModelError => QfStatus::ModelError,
            ErrorKind::Terminate => QfStatus::Stopped,
            ErrorKind::NonFiniteOutput => QfStatus::NonFinite,
        };
        Fail(status, e.message)
    }
}

fn finish(func: &str, result: std::thread::Result<R>) -> QfStatus {
    match result {
        Ok(Ok(())) => QfStatus::Ok,
        Ok(Err(Fail(s, msg))) => {
            set_last_error(&format!("{func}: {msg}"));
            s
        }
        Err(p) => {
            set_last_error(&format!("{func}: panic: {}", panic_message(p.as_ref())));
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
///
/// # Safety
/// `h` is NULL or a live handle used by this thread only.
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
    if m.session.phase() == Phase::Fatal {
        let msg = format!(
            "the {} handle is broken by an earlier panic; only qf_free is accepted",
            m.session.entry().identifier
        );
        return finish(func, Ok(err(QfStatus::IllegalCall, msg)));
    }
    let result = catch_unwind(AssertUnwindSafe(|| body(&mut *m)));
    if result.is_err() {
        m.session.set_fatal();
    }
    finish(func, result)
}

/// `*p` for writing, or `NullArgument`.
///
/// # Safety
/// A non-NULL `p` is valid for writing one `T`.
unsafe fn out_ref<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, Fail> {
    if p.is_null() {
        return err(QfStatus::NullArgument, format!("{what} is NULL"));
    }
    // SAFETY: non-NULL and, per the contract, valid for writing one T.
    Ok(unsafe { &mut *p })
}

/// A C string argument: NULL is `NullArgument`, bad UTF-8 `InvalidArgument`.
///
/// # Safety
/// A non-NULL `p` is NUL-terminated.
unsafe fn name_arg<'a>(p: *const c_char, what: &str) -> Result<&'a str, Fail> {
    if p.is_null() {
        return err(QfStatus::NullArgument, format!("{what} is NULL"));
    }
    // SAFETY: non-NULL and NUL-terminated per the contract.
    unsafe { str_arg(p, what) }.or_else(|m| err(QfStatus::InvalidArgument, m))
}

/// # Safety
/// A non-NULL `p` is valid for `n` reads.
unsafe fn array<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Fail> {
    // SAFETY: forwarded contract.
    unsafe { slice(p, n, what) }.or_else(|m| err(QfStatus::NullArgument, m))
}

/// # Safety
/// A non-NULL `p` is valid for `n` writes and not aliased.
unsafe fn array_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Fail> {
    // SAFETY: forwarded contract.
    unsafe { slice_mut(p, n, what) }.or_else(|m| err(QfStatus::NullArgument, m))
}

/// The value reference of the variable called `name`.
///
/// # Safety
/// A non-NULL `name` is NUL-terminated.
unsafe fn vr_of(m: &QfModel, name: *const c_char) -> Result<ValueReference, Fail> {
    // SAFETY: forwarded contract.
    let name = unsafe { name_arg(name, "name") }?;
    Ok(m.session.find(name)?.vr)
}

/// `qf_set_<type>` by name.
///
/// # Safety
/// The contract of the module on `h` and `name`.
unsafe fn set_one<T: Scalar>(h: *mut QfModel, func: &str, name: *const c_char, v: T) -> QfStatus {
    let body = |m: &mut QfModel| -> R {
        // SAFETY: forwarded contract on `name`.
        let vr = unsafe { vr_of(m, name) }?;
        Ok(m.session.set(&[vr], &[v])?)
    };
    // SAFETY: forwarded contract on `h`.
    unsafe { with_model(h, func, body) }
}

/// `qf_get_<type>` by name.
///
/// # Safety
/// The contract of the module on `h`, `name` and `out`.
unsafe fn get_one<T: Scalar + Default, C>(
    h: *mut QfModel,
    func: &str,
    name: *const c_char,
    out: *mut C,
    to_c: fn(T) -> C,
) -> QfStatus {
    let body = |m: &mut QfModel| -> R {
        // SAFETY: forwarded contract on `out`.
        let out = unsafe { out_ref(out, "out") }?;
        // SAFETY: forwarded contract on `name`.
        let vr = unsafe { vr_of(m, name) }?;
        let mut v = [T::default()];
        m.session.get(&[vr], &mut v)?;
        *out = to_c(v[0]);
        Ok(())
    };
    // SAFETY: forwarded contract on `h`.
    unsafe { with_model(h, func, body) }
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
        *unsafe { out_ref(out, "out") }? = PRODUCTS.len();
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
                format!("model index {index} out of range (0..{})", PRODUCTS.len()),
            ),
        }
    })
}

// ----------------------------------------------------------------------------------------
// Handles
// ----------------------------------------------------------------------------------------

/// Creates a model by identifier (`"QuadrotorPlant"`, `"PPASMC"`, `"ASMC"`, `"APID"`,
/// `"HelixReference"`) holding its start values; `*out` receives the handle (NULL on
/// failure). Release it with `qf_free`.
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
        let id = unsafe { name_arg(identifier, "identifier") }?;
        let Some(i) = PRODUCTS.iter().position(|m| m.identifier == id) else {
            let known: Vec<&str> = PRODUCTS.iter().map(|m| m.identifier).collect();
            return err(
                QfStatus::NotFound,
                format!("unknown model '{id}' (known: {})", known.join(", ")),
            );
        };
        let model = QfModel {
            session: Session::new(PRODUCTS[i]),
            strings: &strings()[i],
        };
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
    unsafe { with_model(h, "qf_reset", |m| Ok(m.session.reset()?)) }
}

/// Validates the parameters and builds the model (FMI: enter + exit initialization mode).
/// On `QF_STATUS_MODEL_ERROR` the handle is failed.
#[no_mangle]
pub unsafe extern "C" fn qf_initialize(h: *mut QfModel) -> QfStatus {
    let body = |m: &mut QfModel| -> R {
        if m.session.phase() != Phase::Instantiated {
            return err(
                QfStatus::IllegalCall,
                format!(
                    "the {} handle is {}, not instantiated (qf_reset first)",
                    m.session.entry().identifier,
                    m.session.phase().name()
                ),
            );
        }
        m.session.enter_initialization()?;
        Ok(m.session.exit_initialization()?)
    };
    // SAFETY: forwarded contract.
    unsafe { with_model(h, "qf_initialize", body) }
}

/// Advances the model from `t` (which must be the handle's current time, see `qf_time`) to
/// `t + dt` (`dt > 0`, `t + dt` finite) with the inputs held. A step the model refuses in
/// advance (`QF_STATUS_MODEL_ERROR`, e.g. too many plant substeps) changes nothing; a failed
/// step leaves the handle failed and its time unchanged; `QF_STATUS_STOPPED`: the step was
/// taken and the model asks to stop.
#[no_mangle]
pub unsafe extern "C" fn qf_step(h: *mut QfModel, t: f64, dt: f64) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_step", |m| {
            m.session.do_step(t, dt)?;
            Ok(())
        })
    }
}

/// The handle's current time, s (`*out`).
#[no_mangle]
pub unsafe extern "C" fn qf_time(h: *mut QfModel, out: *mut f64) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        with_model(h, "qf_time", |m| {
            *out_ref(out, "out")? = m.session.time();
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
            *out_ref(out, "out")? = m.session.entry().variables().len();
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
    let body = |m: &mut QfModel| -> R {
        // SAFETY: forwarded contract on `out`.
        let out = unsafe { out_ref(out, "out") }?;
        let vars = m.session.entry().variables();
        let (Some(v), Some(s)) = (vars.get(index), m.strings.variables.get(index)) else {
            return err(
                QfStatus::NotFound,
                format!("variable index {index} out of range (0..{})", vars.len()),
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
    };
    // SAFETY: forwarded contract.
    unsafe { with_model(h, "qf_variable_info", body) }
}

/// The value reference of the variable called `name` (`*out`), for `qf_get_reals` and
/// `qf_set_reals`.
#[no_mangle]
pub unsafe extern "C" fn qf_value_reference(
    h: *mut QfModel,
    name: *const c_char,
    out: *mut u32,
) -> QfStatus {
    let body = |m: &mut QfModel| -> R {
        // SAFETY: forwarded contract on `out` and `name`.
        unsafe { *out_ref(out, "out")? = vr_of(m, name)? };
        Ok(())
    };
    // SAFETY: forwarded contract.
    unsafe { with_model(h, "qf_value_reference", body) }
}

// ----------------------------------------------------------------------------------------
// Values by name
// ----------------------------------------------------------------------------------------

/// Sets the Real variable `name` (a parameter or an input; finite).
#[no_mangle]
pub unsafe extern "C" fn qf_set_real(h: *mut QfModel, name: *const c_char, value: f64) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe { set_one(h, "qf_set_real", name, value) }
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
    unsafe { get_one::<f64, f64>(h, "qf_get_real", name, out, |v| v) }
}

/// Sets the Integer variable `name` (a parameter, e.g. an option index, within its range).
#[no_mangle]
pub unsafe extern "C" fn qf_set_integer(
    h: *mut QfModel,
    name: *const c_char,
    value: i32,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe { set_one(h, "qf_set_integer", name, value) }
}

/// Reads the Integer variable `name` (`*out`).
#[no_mangle]
pub unsafe extern "C" fn qf_get_integer(
    h: *mut QfModel,
    name: *const c_char,
    out: *mut i32,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe { get_one::<i32, i32>(h, "qf_get_integer", name, out, |v| v) }
}

/// Sets the Boolean variable `name` (0 is false, anything else true).
#[no_mangle]
pub unsafe extern "C" fn qf_set_boolean(
    h: *mut QfModel,
    name: *const c_char,
    value: c_int,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe { set_one(h, "qf_set_boolean", name, value != 0) }
}

/// Reads the Boolean variable `name` (`*out` = 0 or 1).
#[no_mangle]
pub unsafe extern "C" fn qf_get_boolean(
    h: *mut QfModel,
    name: *const c_char,
    out: *mut c_int,
) -> QfStatus {
    // SAFETY: forwarded contract.
    unsafe { get_one::<bool, c_int>(h, "qf_get_boolean", name, out, c_int::from) }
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
    let body = |m: &mut QfModel| -> R {
        // SAFETY: forwarded contract on the arrays.
        let (vrs, vals) = unsafe { (array(vrs, n, "vrs")?, array(values, n, "values")?) };
        Ok(m.session.set(vrs, vals)?)
    };
    // SAFETY: forwarded contract.
    unsafe { with_model(h, "qf_set_reals", body) }
}

/// Reads `n` Real variables by value reference into `values`.
#[no_mangle]
pub unsafe extern "C" fn qf_get_reals(
    h: *mut QfModel,
    vrs: *const u32,
    n: usize,
    values: *mut f64,
) -> QfStatus {
    let body = |m: &mut QfModel| -> R {
        // SAFETY: forwarded contract on the arrays.
        let (vrs, out) = unsafe { (array(vrs, n, "vrs")?, array_mut(values, n, "values")?) };
        Ok(m.session.get(vrs, out)?)
    };
    // SAFETY: forwarded contract.
    unsafe { with_model(h, "qf_get_reals", body) }
}

// ----------------------------------------------------------------------------------------
// Runs and summaries (JSON in and out)
// ----------------------------------------------------------------------------------------

thread_local! {
    static LAST_TEXT: RefCell<CString> = RefCell::new(CString::default());
}

/// Stores `text` as this thread's last result and points `*out` at it.
fn give_text(out: &mut *const c_char, text: &str) {
    LAST_TEXT.with(|t| {
        *t.borrow_mut() = cstring(text);
        *out = t.borrow().as_ptr();
    });
}

fn to_json<T: serde::Serialize>(v: &T) -> Result<String, Fail> {
    serde_json::to_string(v).or_else(|e| err(QfStatus::ModelError, e.to_string()))
}

/// Runs one closed-loop case natively (the three models wired by name, as an FMI master
/// wires the FMUs) and gives its summary as JSON in `*out` (valid until the next run, summary
/// or report call on this thread). `spec` is a JSON object with the fields of `CaseSpec`
/// (docs/c-api.md): `controller`, `plant`, `controller_parameters` and `reference` (parameters
/// by FMU variable name), `duration`, `step`, `metrics_until`, `order` (`gauss_seidel` or
/// `jacobi`), `connectors` (`propagated`, `start_values` or `zero`), `command_delay`,
/// `measurement_delay`. An unknown field, parameter or value is `QF_STATUS_INVALID_ARGUMENT`.
#[no_mangle]
pub unsafe extern "C" fn qf_run_case(spec: *const c_char, out: *mut *const c_char) -> QfStatus {
    guarded("qf_run_case", || {
        // SAFETY: checked for NULL; valid per the contract.
        let out = unsafe { out_ref(out, "out") }?;
        // SAFETY: checked for NULL; NUL-terminated per the contract.
        let text = unsafe { name_arg(spec, "spec") }?;
        let spec: crate::model::master::CaseSpec = serde_json::from_str(text)
            .or_else(|e| err(QfStatus::InvalidArgument, format!("spec: {e}")))?;
        let summary = crate::model::master::summarize_case(&spec)
            .or_else(|m| err(QfStatus::InvalidArgument, m))?;
        give_text(out, &to_json(&summary)?);
        Ok(())
    })
}

/// The summary (JSON in `*out`, as `qf_run_case` gives) of a recorded closed-loop run:
/// `nrows` rows of `ncols` values, row-major, column `j` named `names[j]` with the FMUs'
/// variable names (`t`, the plant states `x` ... `dpsi`, the reference `x_d` ..., the
/// controller's outputs `U1` ... `e_x` ..., the plant's `U1_applied` ... `disturbance`).
/// `step` is the sample interval (s), `u1_min`/`u1_max` the thrust limits of the run (N),
/// `metrics_until` the end of the Tables 1–2 window (s), `stopped_at` the time an FMU refused
/// a step (NaN if the run reached its end) and `reason` why (may be NULL).
#[no_mangle]
pub unsafe extern "C" fn qf_summarize(
    names: *const *const c_char,
    ncols: usize,
    data: *const f64,
    nrows: usize,
    step: f64,
    u1_min: f64,
    u1_max: f64,
    metrics_until: f64,
    stopped_at: f64,
    reason: *const c_char,
    out: *mut *const c_char,
) -> QfStatus {
    use crate::core::scenario::{Outcome, Run, Scenario};
    guarded("qf_summarize", || {
        // SAFETY: checked for NULL; valid per the contract.
        let out = unsafe { out_ref(out, "out") }?;
        if !(step > 0.0 && step.is_finite() && metrics_until.is_finite()) {
            return err(
                QfStatus::InvalidArgument,
                "step must be > 0 and finite, metrics_until finite",
            );
        }
        // SAFETY: the contract of this function on the arrays.
        let trace = unsafe { recorded_trace(names, ncols, data, nrows) }?;
        let outcome = if stopped_at.is_nan() {
            Outcome::Completed
        } else {
            let why = if reason.is_null() {
                String::new()
            } else {
                // SAFETY: non-NULL and NUL-terminated (contract).
                unsafe { name_arg(reason, "reason") }?.to_string()
            };
            Outcome::Stopped {
                t: stopped_at,
                reason: why,
            }
        };
        let mut scn = Scenario::comparison();
        scn.control_step = step;
        scn.plant.saturation.u1 = [u1_min, u1_max];
        let summary = Run { trace, outcome }.summary(&scn, metrics_until);
        give_text(out, &to_json(&summary)?);
        Ok(())
    })
}

/// The text of the paper's comparison (Tables 1–2 beside the paper's, the ranking, the
/// convergence times and outcomes) in `*out`, for `summaries`: a JSON object mapping
/// `PPASMC`, `ASMC` and `APID` to their summaries (as `qf_summarize` gives them).
#[no_mangle]
pub unsafe extern "C" fn qf_report(summaries: *const c_char, out: *mut *const c_char) -> QfStatus {
    use crate::core::scenario::Summary;
    use std::collections::BTreeMap;
    guarded("qf_report", || {
        // SAFETY: checked for NULL; valid per the contract.
        let out = unsafe { out_ref(out, "out") }?;
        // SAFETY: checked for NULL; NUL-terminated per the contract.
        let text = unsafe { name_arg(summaries, "summaries") }?;
        let per: BTreeMap<String, Summary> = serde_json::from_str(text)
            .or_else(|e| err(QfStatus::InvalidArgument, format!("summaries: {e}")))?;
        for k in crate::core::ControllerKind::ALL {
            if !per.contains_key(k.name()) {
                return err(
                    QfStatus::InvalidArgument,
                    format!("summaries: no {}", k.name()),
                );
            }
        }
        let report = format!(
            "{}{}",
            crate::core::report::tables(&per),
            crate::core::report::outcomes(&per)
        );
        give_text(out, &report);
        Ok(())
    })
}

/// The recording of `qf_summarize`'s arguments as a core trace.
///
/// # Safety
/// The contract of `qf_summarize` on `names`, `data` and their lengths.
unsafe fn recorded_trace(
    names: *const *const c_char,
    ncols: usize,
    data: *const f64,
    nrows: usize,
) -> Result<crate::core::scenario::Trace, Fail> {
    use crate::model::trace::{trace_from_columns, Columns};
    // SAFETY: NULL or valid for ncols reads (contract).
    let ptrs = unsafe { array(names, ncols, "names") }?;
    let mut cols = Vec::with_capacity(ncols);
    for &p in ptrs {
        // SAFETY: NULL or NUL-terminated (contract).
        cols.push(unsafe { name_arg(p, "a column name") }?);
    }
    let n = nrows
        .checked_mul(ncols)
        .ok_or_else(|| Fail(QfStatus::InvalidArgument, "nrows * ncols overflows".into()))?;
    // SAFETY: NULL or valid for nrows * ncols reads (contract).
    let data = unsafe { array(data, n, "data") }?;
    trace_from_columns(&Columns { names: &cols, data })
        .or_else(|m| err(QfStatus::InvalidArgument, m))
}

/// The metrics window that best matches the paper's Tables 1–2 for a recorded run of
/// `controller` (`PPASMC`, `ASMC` or `APID`; the columns as for `qf_summarize`): the window
/// T in [3, 20] s, on a 0.5 s grid, whose x, y, z RMSE and IAE are closest to the paper's
/// (mean |ln(ours/paper)|). `*out` receives the JSON array `[T, mean]` (valid until the next
/// run, summary or report call on this thread), the `duration_fit` entry of the native run's
/// `metrics.json`.
#[no_mangle]
pub unsafe extern "C" fn qf_fit_duration(
    names: *const *const c_char,
    ncols: usize,
    data: *const f64,
    nrows: usize,
    step: f64,
    controller: *const c_char,
    out: *mut *const c_char,
) -> QfStatus {
    use crate::core::ControllerKind;
    guarded("qf_fit_duration", || {
        // SAFETY: checked for NULL; valid per the contract.
        let out = unsafe { out_ref(out, "out") }?;
        // SAFETY: checked for NULL; NUL-terminated per the contract.
        let name = unsafe { name_arg(controller, "controller") }?;
        let Some(kind) = ControllerKind::ALL.into_iter().find(|k| k.name() == name) else {
            return err(
                QfStatus::NotFound,
                format!("unknown controller '{name}' (known: PPASMC, ASMC, APID)"),
            );
        };
        if !(step > 0.0 && step.is_finite()) {
            return err(QfStatus::InvalidArgument, "step must be > 0 and finite");
        }
        // SAFETY: forwarded contract.
        let trace = unsafe { recorded_trace(names, ncols, data, nrows) }?;
        let fit = crate::core::report::fit_duration(&trace, step, kind);
        give_text(out, &to_json(&fit)?);
        Ok(())
    })
}

/// The paper's own figures as JSON in `*out` (valid until the next run, summary or report
/// call on this thread): for `PPASMC`, `ASMC` and `APID`, the `table` of Tables 1–2 (`rmse`,
/// `iae` per axis x, y, z, ψ and their averages) and the convergence times of section 4
/// (`convergence_position_s`, `convergence_attitude_s`): the `paper` object of the native
/// run's `metrics.json`.
#[no_mangle]
pub unsafe extern "C" fn qf_paper(out: *mut *const c_char) -> QfStatus {
    use crate::core::metrics::paper;
    use crate::core::ControllerKind;
    guarded("qf_paper", || {
        // SAFETY: checked for NULL; valid per the contract.
        let out = unsafe { out_ref(out, "out") }?;
        let doc: std::collections::BTreeMap<&str, serde_json::Value> = ControllerKind::ALL
            .iter()
            .map(|&k| {
                let (position, attitude) = paper::convergence(k);
                let entry = serde_json::json!({
                    "table": paper::table(k),
                    "convergence_position_s": position,
                    "convergence_attitude_s": attitude,
                });
                (k.name(), entry)
            })
            .collect();
        give_text(out, &to_json(&doc)?);
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::table::Field;
    use crate::model::{DefaultExperiment, Model, ModelEntry, StepFailure, Warnings};
    use serde::{Deserialize, Serialize};

    /// A model whose step panics when `boom` is set: no shipped model has such a hook.
    #[derive(Clone, Serialize, Deserialize)]
    struct Boom {
        boom: bool,
    }

    impl Model for Boom {
        const IDENTIFIER: &'static str = "Boom";
        const DESCRIPTION: &'static str = "panics in do_step when boom is set";
        const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
            start: 0.0,
            stop: 1.0,
            step: 0.1,
        };
        const FIELDS: &'static [Field<Self>] = &[Field::bool_input(
            "boom",
            "panic in the next step",
            |m| m.boom,
            |m, v| m.boom = v,
        )];
        const STATE_VERSION: u32 = 1;
        fn new() -> Self {
            Boom { boom: false }
        }
        fn exit_initialization(&mut self) -> Result<(), String> {
            Ok(())
        }
        fn do_step(&mut self, _: f64, _: f64) -> Result<Warnings, StepFailure> {
            assert!(!self.boom, "injected panic");
            Ok(Warnings::new())
        }
        fn validate_restored(&self, _: bool) -> Result<(), String> {
            Ok(())
        }
    }

    static BOOM: ModelEntry = ModelEntry::of::<Boom>();

    fn handle() -> *mut QfModel {
        let strings = Box::leak(Box::new(ModelStrings {
            identifier: cstring("Boom"),
            variables: vec![VarStrings {
                name: cstring("boom"),
                unit: cstring(""),
                description: cstring(""),
            }],
        }));
        Box::into_raw(Box::new(QfModel {
            session: Session::new(&BOOM),
            strings,
        }))
    }

    fn last() -> String {
        LAST_ERROR.with(|e| e.borrow().to_string_lossy().into_owned())
    }

    #[test]
    fn a_panic_breaks_only_its_handle() {
        let (bad, good) = (handle(), handle());
        let boom = c"boom".as_ptr();
        // SAFETY: live handles of this test, one thread.
        unsafe {
            assert_eq!(qf_initialize(bad), QfStatus::Ok);
            assert_eq!(qf_initialize(good), QfStatus::Ok);
            assert_eq!(qf_set_boolean(bad, boom, 1), QfStatus::Ok);
            assert_eq!(qf_step(bad, 0.0, 0.1), QfStatus::Panic);
            assert!(
                last().contains("qf_step: panic: injected panic"),
                "{}",
                last()
            );
            assert_eq!(qf_reset(bad), QfStatus::IllegalCall);
            assert!(last().contains("broken by an earlier panic; only qf_free"));
            let mut v = 0;
            assert_eq!(qf_get_boolean(bad, boom, &mut v), QfStatus::IllegalCall);
            assert_eq!(qf_step(good, 0.0, 0.1), QfStatus::Ok, "{}", last());
            assert_eq!(qf_free(bad), QfStatus::Ok);
            assert_eq!(qf_free(good), QfStatus::Ok);
        }
    }
}
