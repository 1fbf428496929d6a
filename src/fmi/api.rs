//! The exported FMI 2.0 common + Co-Simulation functions.
//!
//! Every function with an instance goes through [`guarded`]: NULL instance → `fmi2Error`;
//! a call not allowed in the current state (see [`super::state::RULES`]) → logged
//! `"<fn>: illegal call sequence in state <state>"` and `fmi2Error`; then the body runs in
//! `catch_unwind`. A panic is logged as `"<fn>: panic: ..."`, the instance becomes fatal and
//! the call returns `fmi2Fatal`; after that only `fmi2FreeInstance` is accepted.
//!
//! Argument errors (NULL arrays, unknown or mistyped value references, non-finite Reals,
//! variables not settable in this state, bad step) return a logged `fmi2Error` and change
//! nothing: the instance stays in its state and may continue. Model errors (validation at
//! `fmi2ExitInitializationMode`, a failed `do_step`) put the instance in the error state, from
//! which `fmi2Reset`, `fmi2SetFMUstate` or `fmi2FreeInstance` lead on.
//!
//! # Safety
//!
//! The contract of every `unsafe extern "C"` function here is the FMI 2.0 standard's: pointers
//! are NULL or valid for the stated lengths, `c` is NULL or a live value of `fmi2Instantiate`,
//! and an FMU state pointer was returned by this instance's model and not freed.
#![allow(non_snake_case, clippy::missing_safety_doc)]

use std::ffi::{c_char, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::model::{DynModel, ModelEntry};
use super::models::{by_guid, MODELS};
use super::state::{allowed, State};
use super::types::*;
use super::variable::{lookup, Causality, ValueReference, VarType, Variability};
use super::xml::LOG_CATEGORIES;

/// `fmi2Status` as an ordered Rust enum (the worst status of a call wins).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Status {
    fn category(self) -> &'static str {
        match self {
            Status::Ok => "logCalls",
            Status::Warning => "logStatusWarning",
            Status::Discard => "logStatusDiscard",
            Status::Error => "logStatusError",
            Status::Fatal => "logStatusFatal",
        }
    }
}

/// A failed call: status and message (the function name is prefixed when logged).
struct Fail(Status, String);

fn fail<T>(msg: impl Into<String>) -> Result<T, Fail> {
    Err(Fail(Status::Error, msg.into()))
}

type R = Result<Status, Fail>;

/// What an FMU state snapshot holds: everything of an instance but the host's settings.
struct Core {
    model: Box<dyn DynModel>,
    state: State,
    time: f64,
    stop_time: Option<f64>,
}

impl Core {
    fn new(entry: &ModelEntry) -> Core {
        Core {
            model: (entry.create)(),
            state: State::Instantiated,
            time: entry.default_experiment.start,
            stop_time: None,
        }
    }
}

impl Clone for Core {
    fn clone(&self) -> Core {
        Core {
            model: self.model.clone_box(),
            state: self.state,
            time: self.time,
            stop_time: self.stop_time,
        }
    }
}

/// The object behind an `fmi2FMUstate`.
struct Snapshot {
    identifier: &'static str,
    core: Core,
}

const MAGIC: &[u8; 8] = b"QFMUST01";

impl Snapshot {
    /// Binary format: magic, GUID (u32 length + UTF-8), state code (u8), time (f64 bits LE),
    /// stop time (u8 flag + f64 bits LE), model (u64 length + serde_json bytes).
    fn to_bytes(&self, guid: &str) -> Result<Vec<u8>, String> {
        let model = self.core.model.to_bytes()?;
        let mut b = Vec::with_capacity(64 + guid.len() + model.len());
        b.extend_from_slice(MAGIC);
        b.extend_from_slice(&(guid.len() as u32).to_le_bytes());
        b.extend_from_slice(guid.as_bytes());
        b.push(self.core.state.code());
        b.extend_from_slice(&self.core.time.to_bits().to_le_bytes());
        b.push(self.core.stop_time.is_some() as u8);
        b.extend_from_slice(&self.core.stop_time.unwrap_or(0.0).to_bits().to_le_bytes());
        b.extend_from_slice(&(model.len() as u64).to_le_bytes());
        b.extend_from_slice(&model);
        Ok(b)
    }

    fn from_bytes(inst: &Instance, bytes: &[u8]) -> Result<Snapshot, String> {
        let mut r = Reader(bytes);
        if r.take(8)? != MAGIC {
            return Err("not a serialized quadfmu FMU state".into());
        }
        let n = u32::from_le_bytes(r.array()?) as usize;
        let guid = r.take(n)?;
        if guid != inst.guid.as_bytes() {
            return Err(format!(
                "serialized state belongs to GUID {}, not {} ({})",
                String::from_utf8_lossy(guid),
                inst.guid,
                inst.entry.identifier
            ));
        }
        let code = r.take(1)?[0];
        let state = match State::from_code(code) {
            Some(State::Fatal | State::StepInProgress) | None => {
                return Err(format!("invalid state code {}", code))
            }
            Some(s) => s,
        };
        let time = f64::from_bits(u64::from_le_bytes(r.array()?));
        let has_stop = r.take(1)?[0] != 0;
        let stop = f64::from_bits(u64::from_le_bytes(r.array()?));
        let n = u64::from_le_bytes(r.array()?) as usize;
        let model = inst.core.model.load_bytes(r.take(n)?)?;
        if !r.0.is_empty() {
            return Err(format!("{} trailing bytes", r.0.len()));
        }
        Ok(Snapshot {
            identifier: inst.entry.identifier,
            core: Core {
                model,
                state,
                time,
                stop_time: has_stop.then_some(stop),
            },
        })
    }
}

struct Reader<'a>(&'a [u8]);

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.0.len() < n {
            return Err("serialized state is truncated".into());
        }
        let (a, b) = self.0.split_at(n);
        self.0 = b;
        Ok(a)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
}

/// One FMU instance (the object behind `fmi2Component`).
pub struct Instance {
    name: CString,
    logger: Option<fmi2CallbackLogger>,
    env: fmi2ComponentEnvironment,
    logging_on: bool,
    /// Enabled log categories, one bit per entry of [`LOG_CATEGORIES`].
    categories: u32,
    entry: &'static ModelEntry,
    guid: String,
    core: Core,
    /// Worst status logged during the current call.
    worst: Status,
}

const ALL_CATEGORIES: u32 = (1 << LOG_CATEGORIES.len()) - 1;

fn category_bit(name: &str) -> Option<u32> {
    if name == "logAll" {
        return Some(ALL_CATEGORIES);
    }
    LOG_CATEGORIES
        .iter()
        .position(|(c, _)| *c == name)
        .map(|i| 1 << i)
}

fn to_cstring(s: &str) -> CString {
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

/// Calls the host logger, if any, with `"%s"` and the formatted message.
fn log_to(
    logger: Option<fmi2CallbackLogger>,
    env: fmi2ComponentEnvironment,
    name: &CStr,
    status: Status,
    msg: &str,
) {
    if let Some(f) = logger {
        let cat = to_cstring(status.category());
        let msg = to_cstring(msg);
        // SAFETY: the host gave this logger; every pointer is a valid NUL-terminated string
        // that outlives the call, and "%s" consumes exactly the one argument passed.
        unsafe {
            f(
                env,
                name.as_ptr(),
                status as fmi2Status,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            )
        };
    }
}

impl Instance {
    fn log(&mut self, status: Status, msg: &str) {
        self.worst = self.worst.max(status);
        log_to(self.logger, self.env, &self.name, status, msg);
    }

    /// Debug message in category logCalls, formatted only when enabled.
    fn trace(&mut self, msg: impl FnOnce() -> String) {
        if self.logging_on && self.categories & 1 != 0 {
            let m = msg();
            log_to(self.logger, self.env, &self.name, Status::Ok, &m);
        }
    }
}

fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into())
}

/// The guard around every entry point that has an instance.
unsafe fn guarded(
    c: fmi2Component,
    func: &'static str,
    body: impl FnOnce(&mut Instance) -> R,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Error;
    }
    let p = c as *mut Instance;
    // SAFETY: per the FMI contract, a non-NULL `c` is a live instance from fmi2Instantiate.
    let inst = unsafe { &mut *p };
    if !allowed(func, inst.core.state) {
        let msg = format!(
            "{}: illegal call sequence in state {}",
            func,
            inst.core.state.name()
        );
        inst.log(Status::Error, &msg);
        return fmi2Error;
    }
    inst.worst = Status::Ok;
    inst.trace(|| func.to_string());
    // SAFETY: the same instance, used only inside the closure for its duration.
    let result = catch_unwind(AssertUnwindSafe(|| body(unsafe { &mut *p })));
    // SAFETY: the closure is done; no other reference is alive.
    let inst = unsafe { &mut *p };
    match result {
        Ok(Ok(s)) => s.max(inst.worst) as fmi2Status,
        Ok(Err(Fail(s, msg))) => {
            inst.log(s, &format!("{}: {}", func, msg));
            s.max(inst.worst) as fmi2Status
        }
        Err(payload) => {
            inst.core.state = State::Fatal;
            let msg = format!("{}: panic: {}", func, panic_message(payload.as_ref()));
            inst.log(Status::Fatal, &msg);
            fmi2Fatal
        }
    }
}

/// A slice from a C array, or an error if it is NULL with `n > 0`.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Fail> {
    unsafe { super::cslice::slice(p, n, what) }.or_else(fail)
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Fail> {
    unsafe { super::cslice::slice_mut(p, n, what) }.or_else(fail)
}

// ----------------------------------------------------------------------------------------
// Inquire, instantiate, free
// ----------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return std::ptr::null_mut();
    }
    // SAFETY: non-NULL, points to the host's callback struct; copied, not stored.
    let f = unsafe { *functions };
    let name = if instanceName.is_null() {
        CString::default()
    } else {
        // SAFETY: a NUL-terminated string, per the FMI contract; copied.
        unsafe { CStr::from_ptr(instanceName) }.to_owned()
    };
    let refuse = |msg: String| {
        log_to(
            f.logger,
            f.componentEnvironment,
            &name,
            Status::Error,
            &format!("fmi2Instantiate: {}", msg),
        );
        std::ptr::null_mut()
    };
    let result = catch_unwind(AssertUnwindSafe(|| {
        if name.as_bytes().is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        if fmuType != fmi2CoSimulation {
            return refuse(format!(
                "fmuType {} is not supported: this FMU implements only fmi2CoSimulation ({})",
                fmuType, fmi2CoSimulation
            ));
        }
        if fmuGUID.is_null() {
            return refuse("fmuGUID is NULL".into());
        }
        // SAFETY: non-NULL NUL-terminated string.
        let guid = unsafe { CStr::from_ptr(fmuGUID) }.to_string_lossy();
        let Some(entry) = by_guid(&guid) else {
            let known: Vec<String> = MODELS
                .iter()
                .map(|m| format!("{} {}", m.identifier, m.guid()))
                .collect();
            return refuse(format!(
                "unknown GUID {}: this binary serves {}",
                guid,
                known.join(", ")
            ));
        };
        let inst = Box::new(Instance {
            name: name.clone(),
            logger: f.logger,
            env: f.componentEnvironment,
            logging_on: loggingOn != fmi2False,
            categories: ALL_CATEGORIES,
            entry,
            guid: guid.into_owned(),
            core: Core::new(entry),
            worst: Status::Ok,
        });
        Box::into_raw(inst) as fmi2Component
    }));
    result.unwrap_or_else(|p| {
        refuse(format!("panic: {}", panic_message(p.as_ref())));
        std::ptr::null_mut()
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: a live instance from fmi2Instantiate, never used again by the host.
    let inst = unsafe { Box::from_raw(c as *mut Instance) };
    // A panic in a model's Drop must not unwind into the host.
    let _ = catch_unwind(AssertUnwindSafe(move || drop(inst)));
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2SetDebugLogging", |inst| {
            let cats = slice(categories, nCategories, "categories")?;
            let mut mask = if cats.is_empty() { ALL_CATEGORIES } else { 0 };
            for &p in cats {
                if p.is_null() {
                    return fail("a category is NULL");
                }
                // SAFETY: non-NULL NUL-terminated string.
                let name = CStr::from_ptr(p).to_string_lossy();
                match category_bit(&name) {
                    Some(b) => mask |= b,
                    None => {
                        let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.0).collect();
                        return fail(format!(
                            "unknown log category '{}' (known: {})",
                            name,
                            known.join(", ")
                        ));
                    }
                }
            }
            inst.logging_on = loggingOn != fmi2False;
            inst.categories = mask;
            Ok(Status::Ok)
        })
    }
}

// ----------------------------------------------------------------------------------------
// Life cycle
// ----------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2SetupExperiment", |inst| {
            inst.trace(|| {
                format!(
                    "fmi2SetupExperiment(toleranceDefined={}, tolerance={}, startTime={}, \
                     stopTimeDefined={}, stopTime={}); the tolerance is not used",
                    toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime
                )
            });
            if !startTime.is_finite() {
                return fail(format!("startTime {} is not finite", startTime));
            }
            let stop = (stopTimeDefined != fmi2False).then_some(stopTime);
            if let Some(s) = stop {
                if !s.is_finite() || s < startTime {
                    return fail(format!(
                        "stopTime {} must be finite and >= startTime {}",
                        s, startTime
                    ));
                }
            }
            inst.core.time = startTime;
            inst.core.stop_time = stop;
            inst.core.model.set_start_time(startTime);
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2EnterInitializationMode", |inst| {
            inst.core.state = State::InitializationMode;
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2ExitInitializationMode", |inst| {
            match inst.core.model.exit_initialization() {
                Ok(()) => {
                    inst.core.state = State::StepComplete;
                    Ok(Status::Ok)
                }
                Err(m) => {
                    inst.core.state = State::Error;
                    fail(format!("{}: {}", inst.entry.identifier, m))
                }
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2Terminate", |inst| {
            inst.core.state = State::Terminated;
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2Reset", |inst| {
            inst.core = Core::new(inst.entry);
            Ok(Status::Ok)
        })
    }
}

// ----------------------------------------------------------------------------------------
// Get / set
// ----------------------------------------------------------------------------------------

// The arguments are the C function's plus the per-type behaviour.
#[allow(clippy::too_many_arguments)]
unsafe fn get_values<T>(
    c: fmi2Component,
    func: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    ty: VarType,
    read: impl Fn(&dyn DynModel, ValueReference) -> Option<T>,
    suspicious: impl Fn(&T) -> bool,
) -> fmi2Status {
    unsafe {
        guarded(c, func, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let out = slice_mut(value, nvr, "value")?;
            let table = inst.entry.variables;
            for &r in vrs {
                lookup(table, r, ty).or_else(fail)?;
            }
            for (o, &r) in out.iter_mut().zip(vrs) {
                match read(inst.core.model.as_ref(), r) {
                    Some(v) if suspicious(&v) => {
                        let name = lookup(table, r, ty).map_or("?", |v| v.name);
                        inst.log(
                            Status::Warning,
                            &format!("{}: vr {} ({}) is not finite", func, r, name),
                        );
                        *o = v
                    }
                    Some(v) => *o = v,
                    None => {
                        return fail(format!(
                            "the {} adapter does not provide vr {}",
                            inst.entry.identifier, r
                        ))
                    }
                }
            }
            Ok(Status::Ok)
        })
    }
}

/// Validates every (vr, value) pair, then writes them all; if the adapter refuses the new
/// tunable parameters, the model is rolled back. Either all values are set or none.
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<T: Copy>(
    c: fmi2Component,
    func: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    ty: VarType,
    check: impl Fn(T) -> Result<(), String>,
    write: impl Fn(&mut dyn DynModel, ValueReference, T) -> bool,
) -> fmi2Status {
    unsafe {
        guarded(c, func, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            let vals = slice(value, nvr, "value")?;
            let table = inst.entry.variables;
            let initialized = inst.core.state == State::StepComplete;
            let mut tunable = false;
            for (&r, &v) in vrs.iter().zip(vals) {
                let var = lookup(table, r, ty).or_else(fail)?;
                var.settable(initialized).or_else(fail)?;
                check(v)
                    .map_err(|m| Fail(Status::Error, format!("{} (vr {}): {}", var.name, r, m)))?;
                tunable |= var.causality == Causality::Parameter
                    && var.variability == Variability::Tunable;
            }
            let rollback = (initialized && tunable).then(|| inst.core.model.clone_box());
            let mut result = Ok(Status::Ok);
            for (&r, &v) in vrs.iter().zip(vals) {
                if !write(inst.core.model.as_mut(), r, v) {
                    result = fail(format!(
                        "the {} adapter does not accept vr {}",
                        inst.entry.identifier, r
                    ));
                    break;
                }
            }
            if result.is_ok() && rollback.is_some() {
                if let Err(m) = inst.core.model.update_parameters() {
                    result = fail(format!("{}: {}", inst.entry.identifier, m));
                }
            }
            if let (Err(_), Some(old)) = (&result, rollback) {
                inst.core.model = old;
            }
            result
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        get_values(
            c,
            "fmi2GetReal",
            vr,
            nvr,
            value,
            VarType::Real,
            |m, r| m.get_real(r),
            |x| !x.is_finite(),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        get_values(
            c,
            "fmi2GetInteger",
            vr,
            nvr,
            value,
            VarType::Integer,
            |m, r| m.get_integer(r),
            |_| false,
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        get_values(
            c,
            "fmi2GetBoolean",
            vr,
            nvr,
            value,
            VarType::Boolean,
            |m, r| {
                m.get_boolean(r)
                    .map(|b| if b { fmi2True } else { fmi2False })
            },
            |_| false,
        )
    }
}

/// No model has String variables: every vr is unknown or of another type.
unsafe fn no_strings(
    c: fmi2Component,
    func: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value_is_null: bool,
) -> fmi2Status {
    unsafe {
        guarded(c, func, |inst| {
            let vrs = slice(vr, nvr, "vr")?;
            if nvr > 0 && value_is_null {
                return fail(format!("value is NULL with n = {}", nvr));
            }
            if let Some(&r) = vrs.first() {
                return match inst.entry.variables.iter().find(|v| v.vr == r) {
                    Some(v) => fail(format!(
                        "vr {} ({}) is of type {}, not String",
                        r,
                        v.name,
                        v.ty.xml_name()
                    )),
                    None => fail(format!("unknown value reference {}", r)),
                };
            }
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe { no_strings(c, "fmi2GetString", vr, nvr, value.is_null()) }
}

fn finite(x: f64) -> Result<(), String> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(format!("value {} is not finite; nothing was set", x))
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        set_values(
            c,
            "fmi2SetReal",
            vr,
            nvr,
            value,
            VarType::Real,
            finite,
            |m, r, v| m.set_real(r, v),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        set_values(
            c,
            "fmi2SetInteger",
            vr,
            nvr,
            value,
            VarType::Integer,
            |_| Ok(()),
            |m, r, v| m.set_integer(r, v),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        set_values(
            c,
            "fmi2SetBoolean",
            vr,
            nvr,
            value,
            VarType::Boolean,
            |_| Ok(()),
            |m, r, v| m.set_boolean(r, v != fmi2False),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe { no_strings(c, "fmi2SetString", vr, nvr, value.is_null()) }
}

// ----------------------------------------------------------------------------------------
// FMU state
// ----------------------------------------------------------------------------------------

/// The snapshot behind a state pointer, checked against the instance.
unsafe fn snapshot<'a>(inst: &Instance, s: fmi2FMUstate) -> Result<&'a Snapshot, Fail> {
    if s.is_null() {
        return fail("FMUstate is NULL");
    }
    // SAFETY: per the FMI contract, a state returned by this library and not freed.
    let snap = unsafe { &*(s as *const Snapshot) };
    if snap.identifier != inst.entry.identifier {
        return fail(format!(
            "FMUstate belongs to model {}, not {}",
            snap.identifier, inst.entry.identifier
        ));
    }
    Ok(snap)
}

/// Stores `snap` in `*out`, reusing the allocation of a previous state if there is one.
unsafe fn store(out: *mut fmi2FMUstate, snap: Snapshot) {
    // SAFETY: `out` is non-NULL (checked by the callers) and `*out` is NULL or ours.
    unsafe {
        if (*out).is_null() {
            *out = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
        } else {
            *(*out as *mut Snapshot) = snap;
        }
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2GetFMUstate", |inst| {
            if FMUstate.is_null() {
                return fail("FMUstate pointer is NULL");
            }
            if !(*FMUstate).is_null() {
                snapshot(inst, *FMUstate)?;
            }
            let snap = Snapshot {
                identifier: inst.entry.identifier,
                core: inst.core.clone(),
            };
            store(FMUstate, snap);
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2SetFMUstate", |inst| {
            let snap = snapshot(inst, FMUstate)?;
            inst.core = snap.core.clone();
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2FreeFMUstate", |inst| {
            if FMUstate.is_null() {
                return fail("FMUstate pointer is NULL");
            }
            if (*FMUstate).is_null() {
                return Ok(Status::Ok);
            }
            snapshot(inst, *FMUstate)?;
            drop(Box::from_raw(*FMUstate as *mut Snapshot));
            *FMUstate = std::ptr::null_mut();
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2SerializedFMUstateSize", |inst| {
            let snap = snapshot(inst, FMUstate)?;
            if size.is_null() {
                return fail("size is NULL");
            }
            *size = snap.to_bytes(&inst.guid).or_else(fail)?.len();
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2SerializeFMUstate", |inst| {
            let snap = snapshot(inst, FMUstate)?;
            let bytes = snap.to_bytes(&inst.guid).or_else(fail)?;
            if size < bytes.len() {
                return fail(format!(
                    "buffer of {} bytes is too small: the state needs {} (see \
                     fmi2SerializedFMUstateSize)",
                    size,
                    bytes.len()
                ));
            }
            let out = slice_mut(serializedState as *mut u8, bytes.len(), "serializedState")?;
            out.copy_from_slice(&bytes);
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2DeSerializeFMUstate", |inst| {
            if FMUstate.is_null() {
                return fail("FMUstate pointer is NULL");
            }
            if !(*FMUstate).is_null() {
                snapshot(inst, *FMUstate)?;
            }
            let bytes = slice(serializedState as *const u8, size, "serializedState")?;
            let snap = Snapshot::from_bytes(inst, bytes).or_else(fail)?;
            store(FMUstate, snap);
            Ok(Status::Ok)
        })
    }
}

// ----------------------------------------------------------------------------------------
// Derivatives (not provided: the XML says so)
// ----------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2GetDirectionalDerivative", |_| {
            fail("not supported (providesDirectionalDerivative = false)")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2SetRealInputDerivatives", |_| {
            fail("not supported (canInterpolateInputs = false)")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2GetRealOutputDerivatives", |_| {
            fail("not supported (maxOutputDerivativeOrder = 0)")
        })
    }
}

// ----------------------------------------------------------------------------------------
// Stepping and status
// ----------------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let (t, h) = (currentCommunicationPoint, communicationStepSize);
    unsafe {
        guarded(c, "fmi2DoStep", |inst| {
            inst.trace(|| format!("fmi2DoStep(t={}, h={})", t, h));
            let now = inst.core.time;
            if !t.is_finite() || (t - now).abs() > 1e-9 * now.abs().max(1.0) {
                return fail(format!(
                    "currentCommunicationPoint {} does not match the instance time {}",
                    t, now
                ));
            }
            if !(h > 0.0 && h.is_finite()) {
                return fail(format!(
                    "communicationStepSize {} must be finite and > 0",
                    h
                ));
            }
            if let Some(stop) = inst.core.stop_time {
                if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                    return fail(format!(
                        "a step from {} by {} passes the stop time {}",
                        t, h, stop
                    ));
                }
            }
            match inst.core.model.do_step(t, h) {
                Ok(()) => {
                    inst.core.time = t + h;
                    Ok(Status::Ok)
                }
                Err(m) => {
                    inst.core.state = State::Error;
                    fail(format!("{} at t = {}: {}", inst.entry.identifier, t, m))
                }
            }
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // Only allowed in stepInProgress, which is never entered: the guard refuses every call.
    unsafe { guarded(c, "fmi2CancelStep", |_| Ok(Status::Ok)) }
}

fn discard<T>(msg: &str) -> Result<T, Fail> {
    Err(Fail(Status::Discard, msg.into()))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2GetStatus", |_| {
            if value.is_null() {
                return fail("value is NULL");
            }
            discard("no asynchronous step: fmi2DoStep never returns fmi2Pending")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2GetRealStatus", |inst| {
            if value.is_null() {
                return fail("value is NULL");
            }
            if s != fmi2LastSuccessfulTime {
                return discard("only fmi2LastSuccessfulTime is defined for Real");
            }
            *value = inst.core.time;
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2GetIntegerStatus", |_| {
            if value.is_null() {
                return fail("value is NULL");
            }
            discard("FMI 2.0 defines no Integer status")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2GetBooleanStatus", |_| {
            if value.is_null() {
                return fail("value is NULL");
            }
            if s != fmi2Terminated {
                return discard("only fmi2Terminated is defined for Boolean");
            }
            // The model never asks the master to end the simulation.
            *value = fmi2False;
            Ok(Status::Ok)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        guarded(c, "fmi2GetStringStatus", |_| {
            if value.is_null() {
                return fail("value is NULL");
            }
            discard("no asynchronous step is pending")
        })
    }
}
