//! The bad-input suite of issue 12, in process, on every product model (the plant, the three
//! controllers in both variants, the reference): each defect the independent battery found,
//! as a named case, and the classes of bad input around each (every parameter at its
//! extremes, every step-size extreme, every mutation of a serialized state, every illegal
//! call sequence).
//!
//! Each case checks
//! - the status the FMI 2.0 standard requires: `fmi2Error` for refused input;
//! - the message logged through the host's logger, which names the problem;
//! - the instance afterwards: a refused call changes nothing (the serialized state is the
//!   same to the byte) and the next legal call gives the same outputs, to the bit, as an
//!   untouched twin;
//! - that no value is returned with `fmi2OK` that is NaN or infinite ([`sane`]).
//!
//! Every FMI call runs under a watchdog (`tests/common/watchdog.rs`) that aborts the process,
//! naming the call, if one does not return within 2 s; no call is timed for speed.
//! docs/reliability.md states the promises. The Passthrough test model is not a product
//! (`tests/fmi_abi.rs` tests it). Each test prints its case counts (`--nocapture`).
#![cfg(target_arch = "x86_64")]
// The FMI status constants (`fmi2OK`, ...) keep the standard's names, in patterns too.
#![allow(non_upper_case_globals)]

mod common;
#[path = "common/watchdog.rs"]
mod watchdog;

use std::ffi::c_char;
use std::ptr::null_mut;

use common::*;
use quadfmu::fmi::types::*;
use quadfmu::model::guid::fnv1a128;
use quadfmu::model::{Causality, Value, VarType, Variable};
use serde_json::Value as Json;

const PLANT: &str = "QuadrotorPlant";
const HELIX: &str = "HelixReference";
/// The control step of every model's default experiment, s.
const H: f64 = 1e-3;
/// The values every Real parameter and input is tried at.
const REAL_EXTREMES: [f64; 7] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    5e-324,
    -1.0,
    1e308,
];

/// The identifiers of the product models.
fn models() -> Vec<&'static str> {
    products().iter().map(|m| m.identifier).collect()
}

fn controllers() -> Vec<&'static str> {
    quadfmu::model::models::controllers()
        .map(|m| m.identifier)
        .collect()
}

/// Prints one count of cases of a class.
fn tally(class: &str, n: usize) {
    println!("bad-input: {class}: {n} cases");
}

// ------------------------------------------------------------------ calls under the watchdog

fn w<T>(what: &'static str, f: impl FnOnce() -> T) -> T {
    watchdog::call(what, 0, f)
}

/// A fresh instance of `model`.
fn new(model: &str) -> Fmu {
    w("fmi2Instantiate", || Fmu::of(model, "subject"))
}

/// An instance set up from 0 (no stop time) and initialized.
fn ready(model: &str) -> Fmu {
    let f = new(model);
    assert_eq!(f.setup(0.0, None), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK, "{model}: {:?}", f.msgs());
    f
}

/// An instance after `n` steps of `H` from 0, and its time.
fn advanced(model: &str, n: usize) -> (Fmu, f64) {
    let f = ready(model);
    let mut t = 0.0;
    for _ in 0..n {
        let s = f.do_step(t, H);
        assert!(s == fmi2OK || s == fmi2Warning, "{model}: {:?}", f.msgs());
        t += H;
    }
    f.clear();
    (f, t)
}

/// The FMI calls of the suite, each under the watchdog.
trait Calls {
    fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status;
    fn enter(&self) -> fmi2Status;
    fn exit(&self) -> fmi2Status;
    fn terminate(&self) -> fmi2Status;
    fn reset(&self) -> fmi2Status;
    fn do_step(&self, t: f64, h: f64) -> fmi2Status;
    fn set_r(&self, vr: u32, v: f64) -> fmi2Status;
    fn set_i(&self, vr: u32, v: i32) -> fmi2Status;
    fn set_b(&self, vr: u32, v: bool) -> fmi2Status;
    fn get_r(&self, vr: u32) -> (fmi2Status, f64);
    fn get_i(&self, vr: u32) -> (fmi2Status, i32);
    fn get_b(&self, vr: u32) -> (fmi2Status, fmi2Boolean);
    fn last_successful_time(&self) -> (fmi2Status, f64);
    /// `fmi2GetFMUstate` into a new state (must succeed).
    fn save(&self) -> fmi2FMUstate;
    fn restore(&self, s: fmi2FMUstate) -> fmi2Status;
    fn free_state(&self, s: fmi2FMUstate);
    /// The serialized current state (must succeed).
    fn blob(&self) -> Blob;
    /// The serialized current state, or None if a value cannot be serialized (NaN).
    fn blob_or_none(&self) -> Option<Blob>;
    /// `fmi2DeSerializeFMUstate` of `bytes` into a new state.
    fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate);
    /// Deserialize, restore and free: the status of the first call that is not OK.
    fn load(&self, b: &Blob) -> fmi2Status;
}

impl Calls for Fmu {
    fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        let (defined, stop) = (stop.is_some() as fmi2Boolean, stop.unwrap_or(0.0));
        w("fmi2SetupExperiment", || unsafe {
            fmi2SetupExperiment(self.c, 0, 0.0, start, defined, stop)
        })
    }
    fn enter(&self) -> fmi2Status {
        w("fmi2EnterInitializationMode", || unsafe {
            fmi2EnterInitializationMode(self.c)
        })
    }
    fn exit(&self) -> fmi2Status {
        w("fmi2ExitInitializationMode", || unsafe {
            fmi2ExitInitializationMode(self.c)
        })
    }
    fn terminate(&self) -> fmi2Status {
        w("fmi2Terminate", || unsafe { fmi2Terminate(self.c) })
    }
    fn reset(&self) -> fmi2Status {
        w("fmi2Reset", || unsafe { fmi2Reset(self.c) })
    }
    fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        w("fmi2DoStep", || self.step(t, h))
    }
    fn set_r(&self, vr: u32, v: f64) -> fmi2Status {
        w("fmi2SetReal", || self.set_real(vr, v))
    }
    fn set_i(&self, vr: u32, v: i32) -> fmi2Status {
        w("fmi2SetInteger", || self.set_int(vr, v))
    }
    fn set_b(&self, vr: u32, v: bool) -> fmi2Status {
        let v = v as fmi2Boolean;
        w("fmi2SetBoolean", || unsafe {
            fmi2SetBoolean(self.c, &vr, 1, &v)
        })
    }
    fn get_r(&self, vr: u32) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let s = w("fmi2GetReal", || unsafe {
            fmi2GetReal(self.c, &vr, 1, &mut v)
        });
        (s, v)
    }
    fn get_i(&self, vr: u32) -> (fmi2Status, i32) {
        let mut v = 0;
        let s = w("fmi2GetInteger", || unsafe {
            fmi2GetInteger(self.c, &vr, 1, &mut v)
        });
        (s, v)
    }
    fn get_b(&self, vr: u32) -> (fmi2Status, fmi2Boolean) {
        let mut v = 0;
        let s = w("fmi2GetBoolean", || unsafe {
            fmi2GetBoolean(self.c, &vr, 1, &mut v)
        });
        (s, v)
    }
    fn last_successful_time(&self) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        let s = w("fmi2GetRealStatus", || unsafe {
            fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut v)
        });
        (s, v)
    }
    fn save(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = null_mut();
        let status = w("fmi2GetFMUstate", || unsafe {
            fmi2GetFMUstate(self.c, &mut s)
        });
        assert_eq!(status, fmi2OK, "{:?}", self.msgs());
        s
    }
    fn restore(&self, s: fmi2FMUstate) -> fmi2Status {
        w("fmi2SetFMUstate", || unsafe { fmi2SetFMUstate(self.c, s) })
    }
    fn free_state(&self, mut s: fmi2FMUstate) {
        let status = w("fmi2FreeFMUstate", || unsafe {
            fmi2FreeFMUstate(self.c, &mut s)
        });
        assert_eq!(status, fmi2OK);
    }
    fn blob(&self) -> Blob {
        self.blob_or_none()
            .unwrap_or_else(|| panic!("cannot serialize: {:?}", self.msgs()))
    }
    fn blob_or_none(&self) -> Option<Blob> {
        let s = self.save();
        let mut n = 0usize;
        let status = w("fmi2SerializedFMUstateSize", || unsafe {
            fmi2SerializedFMUstateSize(self.c, s, &mut n)
        });
        if status != fmi2OK {
            assert!(
                self.last().text.contains("cannot be serialized exactly"),
                "{:?}",
                self.msgs()
            );
            self.free_state(s);
            return None;
        }
        let mut buf = vec![0 as c_char; n];
        let status = w("fmi2SerializeFMUstate", || unsafe {
            fmi2SerializeFMUstate(self.c, s, buf.as_mut_ptr(), n)
        });
        assert_eq!(status, fmi2OK, "{:?}", self.msgs());
        self.free_state(s);
        Some(Blob(buf.iter().map(|&b| b as u8).collect()))
    }
    fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = null_mut();
        let status = w("fmi2DeSerializeFMUstate", || unsafe {
            fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s)
        });
        (status, s)
    }
    fn load(&self, b: &Blob) -> fmi2Status {
        let (status, s) = self.deserialize(&b.0);
        if status != fmi2OK {
            assert!(s.is_null(), "a refused state must not be stored");
            return status;
        }
        let status = self.restore(s);
        self.free_state(s);
        status
    }
}

// ------------------------------------------------------------------ checks

/// Asserts that `status` is `fmi2Error` and that the messages logged since the last
/// `clear` end with an error of `func` containing every one of `texts`; returns the message.
#[track_caller]
fn check_error(f: &Fmu, status: fmi2Status, func: &str, texts: &[&str]) -> String {
    let id = f.entry.identifier;
    let msgs = f.msgs();
    let m = msgs
        .last()
        .unwrap_or_else(|| panic!("{id}: {func} returned {status} without a message"));
    assert_eq!(
        status, fmi2Error,
        "{id}: {func} returned {status}: {:?}",
        m.text
    );
    assert_eq!(m.status, fmi2Error, "{id}: {m:?}");
    assert_eq!(m.category, "logStatusError", "{id}: {m:?}");
    assert!(
        m.text.starts_with(&format!("{func}: ")),
        "{id}: the message does not name {func}: {:?}",
        m.text
    );
    for t in texts {
        assert!(
            m.text.contains(t),
            "{id}: expected {t:?} in the message {:?}",
            m.text
        );
    }
    m.text.clone()
}

/// A call that must be refused: `fmi2Error`, an error message of `func` containing every one
/// of `texts`, and the instance exactly as it was (its serialized state the same to the
/// byte). Returns the message.
#[track_caller]
fn refuse(f: &Fmu, func: &str, texts: &[&str], call: impl FnOnce(&Fmu) -> fmi2Status) -> String {
    let before = f.blob();
    f.clear();
    let status = call(f);
    let text = check_error(f, status, func, texts);
    assert!(
        f.blob() == before,
        "{}: {func} was refused ({text}) but changed the instance",
        f.entry.identifier
    );
    text
}

/// The next legal step of `f` and of its untouched twin, from `t`: the same status and the
/// same state and outputs, to the bit.
#[track_caller]
fn same_as_twin(f: &Fmu, twin: &Fmu, t: f64) {
    let id = f.entry.identifier;
    let (a, b) = (f.do_step(t, H), twin.do_step(t, H));
    assert_eq!(a, b, "{id}: {:?} / {:?}", f.msgs(), twin.msgs());
    assert!(a == fmi2OK || a == fmi2Warning, "{id}: {:?}", f.msgs());
    assert_eq!(
        f.real_output_bits(),
        twin.real_output_bits(),
        "{id}: outputs differ from the twin's"
    );
    assert!(
        f.blob() == twin.blob(),
        "{id}: state differs from the twin's"
    );
}

/// Every variable read one by one, and the last successful time: a Real comes back with
/// `fmi2OK` only if finite; a refused read is an error that says why (a value that is not
/// finite, or a read the current state does not allow).
#[track_caller]
fn sane(f: &Fmu, ctx: &str) {
    let id = f.entry.identifier;
    let why = |f: &Fmu, s: fmi2Status, what: &str| {
        let m = f.last();
        assert_eq!(s, fmi2Error, "{id} {ctx}: {what} returned {s}");
        assert!(
            m.text.contains("no value was returned") || m.text.contains("illegal call sequence"),
            "{id} {ctx}: {what} refused without saying why: {m:?}"
        );
    };
    for v in f.entry.variables() {
        f.clear();
        let (s, finite) = match v.ty {
            VarType::Real => {
                let (s, x) = f.get_r(v.vr);
                (s, x.is_finite())
            }
            VarType::Integer => (f.get_i(v.vr).0, true),
            VarType::Boolean => (f.get_b(v.vr).0, true),
        };
        match s {
            fmi2OK => assert!(finite, "{id} {ctx}: {} returned with fmi2OK", v.label()),
            _ => why(f, s, &v.label()),
        }
    }
    f.clear();
    match f.last_successful_time() {
        (fmi2OK, t) => assert!(t.is_finite(), "{id} {ctx}: last successful time {t}"),
        (s, _) => why(f, s, "fmi2GetRealStatus"),
    }
}

/// How a run of steps ended.
#[derive(Debug, PartialEq)]
enum Run {
    Completed,
    /// `fmi2Discard`: the model asked to stop.
    Stopped,
    /// `fmi2Error`, with its message.
    Failed(String),
}

/// `n` steps of `h` from `t0`, each status checked (a warning and an error each come with
/// their message), [`sane`] after the first and the last.
#[track_caller]
fn drive(f: &Fmu, t0: f64, n: usize, h: f64, ctx: &str) -> Run {
    let id = f.entry.identifier;
    let mut t = t0;
    for k in 0..n {
        f.clear();
        let s = f.do_step(t, h);
        match s {
            fmi2OK => {}
            fmi2Warning => {
                let m = f.last();
                assert!(
                    m.status == fmi2Warning && m.text.starts_with("fmi2DoStep: "),
                    "{id} {ctx}: {m:?}"
                );
            }
            fmi2Discard => {
                sane(f, ctx);
                return Run::Stopped;
            }
            fmi2Error => {
                let m = check_error(f, s, "fmi2DoStep", &[]);
                sane(f, ctx);
                return Run::Failed(m);
            }
            _ => panic!("{id} {ctx}: fmi2DoStep returned {s}: {:?}", f.msgs()),
        }
        t += h;
        if k == 0 || k + 1 == n {
            sane(f, ctx);
        }
    }
    Run::Completed
}

/// Whether a refusal at `fmi2ExitInitializationMode` names the parameter `v` set to `x`: its
/// name (underscores aside, or the pair `U1` of `U1_min`), or, for a coupled limit that
/// another parameter's name heads, the offending value itself.
fn names(msg: &str, v: &Variable, x: f64) -> bool {
    let plain = |s: &str| s.replace('_', "");
    let pair = v.name.trim_end_matches("_min").trim_end_matches("_max");
    let named = |n: &str| {
        msg.split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .any(|word| plain(word) == plain(n))
    };
    named(v.name)
        || (pair != v.name && named(pair))
        || (x.abs() > 1e300 || (x != 0.0 && x.abs() < 1e-300)) && msg.contains(&format!("{x}"))
}

/// After a refused initialization: the error state (no step, values readable, and every
/// read sane), then `fmi2Reset` and a default initialization recover the instance.
#[track_caller]
fn error_state_recovers(f: &Fmu) {
    let id = f.entry.identifier;
    f.clear();
    let s = f.do_step(0.0, H);
    check_error(
        f,
        s,
        "fmi2DoStep",
        &["illegal call sequence in state error"],
    );
    sane(f, "in the error state");
    assert_eq!(f.reset(), fmi2OK, "{id}");
    assert_eq!(f.setup(0.0, None), fmi2OK);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.exit(), fmi2OK, "{id}: {:?}", f.msgs());
    assert_eq!(f.do_step(0.0, H), fmi2OK, "{id}: {:?}", f.msgs());
}

// ------------------------------------------------------------------ serialized states

/// A serialized state and the offsets of its fields (`src/model/snapshot.rs`): magic 8,
/// version 4, GUID length 4, GUID, phase 1, stop flag 1, time 8, stop-time flag 1, stop
/// time 8, model length 8, model JSON, FNV-1a 128 hash 16.
#[derive(Clone, PartialEq)]
struct Blob(Vec<u8>);

impl Blob {
    fn guid_len(&self) -> usize {
        u32::from_le_bytes(self.0[12..16].try_into().unwrap()) as usize
    }
    fn phase_at(&self) -> usize {
        16 + self.guid_len()
    }
    fn time_at(&self) -> usize {
        self.phase_at() + 2
    }
    fn stop_at(&self) -> usize {
        self.time_at() + 8
    }
    fn len_at(&self) -> usize {
        self.stop_at() + 9
    }
    fn body_at(&self) -> usize {
        self.len_at() + 8
    }
    fn hash_at(&self) -> usize {
        self.0.len() - 16
    }
    fn body(&self) -> &str {
        std::str::from_utf8(&self.0[self.body_at()..self.hash_at()]).unwrap()
    }
    /// The field boundaries, for the truncation and bit-flip classes.
    fn boundaries(&self) -> Vec<usize> {
        vec![
            0,
            8,
            12,
            16,
            self.phase_at(),
            self.phase_at() + 1,
            self.time_at(),
            self.stop_at(),
            self.stop_at() + 1,
            self.len_at(),
            self.body_at(),
            self.hash_at(),
        ]
    }
    /// The integrity hash recomputed, so that an edit reaches the validation behind it.
    fn rehashed(mut self) -> Blob {
        let n = self.hash_at();
        let h = fnv1a128(&self.0[..n]).to_le_bytes();
        self.0[n..].copy_from_slice(&h);
        self
    }
    /// The same state with the model JSON replaced (length and hash fixed).
    fn with_body(&self, body: &str) -> Blob {
        let mut b = self.0[..self.len_at()].to_vec();
        b.extend_from_slice(&(body.len() as u64).to_le_bytes());
        b.extend_from_slice(body.as_bytes());
        b.extend_from_slice(&[0; 16]);
        Blob(b).rehashed()
    }
    /// The JSON edited through `serde_json::Value`.
    fn edit(&self, f: impl FnOnce(&mut Json)) -> Blob {
        let mut v: Json = serde_json::from_str(self.body()).unwrap();
        f(&mut v);
        self.with_body(&serde_json::to_string(&v).unwrap())
    }
    /// The time field set to `t` (hash fixed).
    fn with_time(&self, t: f64) -> Blob {
        let mut b = self.clone();
        let at = b.time_at();
        b.0[at..at + 8].copy_from_slice(&t.to_bits().to_le_bytes());
        b.rehashed()
    }
    /// The GUID replaced by one of the same length (hash fixed).
    fn with_guid(&self, guid: &str) -> Blob {
        assert_eq!(guid.len(), self.guid_len());
        let mut b = self.clone();
        b.0[16..16 + guid.len()].copy_from_slice(guid.as_bytes());
        b.rehashed()
    }
}

/// The value at a dotted path of a JSON body (`ctrl.channels.1.xi`).
fn at<'a>(v: &'a mut Json, path: &str) -> &'a mut Json {
    path.split('.').fold(v, |v, k| match k.parse::<usize>() {
        Ok(i) => &mut v[i],
        Err(_) => {
            assert!(v.get(k).is_some(), "no field {k} in the path {path}");
            &mut v[k]
        }
    })
}

/// A field of every model's JSON body that must not be null.
fn core_or_params(model: &str) -> &'static str {
    match model {
        PLANT | HELIX => "params",
        _ => "params.loop_params",
    }
}

/// A blob that must be refused by `fmi2DeSerializeFMUstate`, leaving the instance as it was.
#[track_caller]
fn refuse_blob(f: &Fmu, b: &Blob, texts: &[&str]) -> String {
    refuse(f, "fmi2DeSerializeFMUstate", texts, |f| {
        let (s, st) = f.deserialize(&b.0);
        if s == fmi2OK {
            f.free_state(st);
            panic!(
                "{}: a state that must be refused ({texts:?}) was accepted: {}",
                f.entry.identifier,
                b.body()
            );
        }
        assert!(st.is_null(), "a refused state must not be stored");
        s
    })
}

// ================================================================== the defects

/// Defect 1: a step of 1e9 s, 1e308 s (or f64::MAX, or 100 s, which took 0.5 s) needed an
/// unbounded number of RK4 substeps. It is refused at once, with the substep count and the
/// limit, and changes nothing.
#[test]
fn plant_step_beyond_the_substep_limit_is_refused_at_once() {
    let (f, t) = advanced(PLANT, 3);
    let (twin, _) = advanced(PLANT, 3);
    for (h, needs) in [
        (
            1e9,
            "a step of 1000000000 s needs 9.99999999999e12 RK4 substeps",
        ),
        (1e308, "needs inf RK4 substeps"),
        (f64::MAX, "needs inf RK4 substeps"),
        (100.0, "1e6 RK4 substeps"),
        (10.001, "1.0001e5 RK4 substeps"),
    ] {
        refuse(
            &f,
            "fmi2DoStep",
            &[
                "QuadrotorPlant: a step of",
                needs,
                "above max_substeps = 100000",
                "the step was not taken",
            ],
            |f| f.do_step(t, h),
        );
    }
    same_as_twin(&f, &twin, t);
    tally("issue 1: plant steps beyond the substep limit", 5);
}

/// Defect 1 and 4: start at 1.5e308, then `DoStep(1.5e308, 1.5e308)` returned OK and the last
/// successful time inf. On every model the step is refused (t + h is not finite) and the time
/// stays finite; a step the time can take afterwards is sane.
#[test]
fn step_to_a_non_finite_end_time_is_refused_on_every_model() {
    for model in models() {
        let f = new(model);
        assert_eq!(f.setup(1.5e308, None), fmi2OK);
        assert_eq!(f.enter(), fmi2OK);
        assert_eq!(f.exit(), fmi2OK, "{model}: {:?}", f.msgs());
        for h in [1.5e308, f64::MAX, 1e308] {
            refuse(
                &f,
                "fmi2DoStep",
                &[&format!(
                    "communicationStepSize {h} must be > 0 with t + h finite"
                )],
                |f| f.do_step(1.5e308, h),
            );
            assert_eq!(f.last_successful_time(), (fmi2OK, 1.5e308), "{model}");
        }
        sane(&f, "at t = 1.5e308");
        drive(&f, 1.5e308, 2, H, "at t = 1.5e308");
    }
    tally("issue 1, 4: end time not finite", 3 * models().len());
}

/// Defect 2: max_substep = 1e-300 or 5e-324 passed the validation and the first step hung.
/// Outside [1e-9, 1] s it is refused at initialization; at 1e-9 s a step of 1 ms would need
/// 10^6 substeps and is refused by the default limit instead of taking them.
#[test]
fn plant_max_substep_outside_its_range_fails_initialization() {
    let mut n = 0;
    for x in [1e-300, 5e-324, 1e-10, 0.0, -1e-4, 1.000001, 1e308] {
        let f = new(PLANT);
        assert_eq!(f.setup(0.0, None), fmi2OK);
        assert_eq!(f.enter(), fmi2OK);
        assert_eq!(f.set_r(f.vr("max_substep"), x), fmi2OK);
        f.clear();
        let s = f.exit();
        check_error(
            &f,
            s,
            "fmi2ExitInitializationMode",
            &["QuadrotorPlant: invalid parameter max_substep: must be"],
        );
        error_state_recovers(&f);
        n += 1;
    }
    let f = new(PLANT);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.set_r(f.vr("max_substep"), 1e-9), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    refuse(
        &f,
        "fmi2DoStep",
        &["a step of 0.001 s needs 1e6 RK4 substeps", "max_substeps"],
        |f| f.do_step(0.0, H),
    );
    assert_eq!(f.do_step(0.0, 1e-5), fmi2OK, "10^4 substeps are allowed");
    tally("issue 2: max_substep outside its range", n + 1);
}

/// Issue 9: a filter frequency and step with ω·h ≥ 2 (the forward-Euler command filter's
/// limit) are refused on every controller FMU: at `fmi2ExitInitializationMode` against the
/// parameter `control_step` (2500 rad/s at 1 ms), and before a `fmi2DoStep` whose
/// communication step the filter cannot take (1500 rad/s, initialized at 1 ms, a step of
/// 1.5 ms), which changes nothing; a step the filter can take then goes through.
#[test]
fn controller_filter_beyond_its_discretisation_limit_is_refused() {
    for model in controllers() {
        let f = new(model);
        assert_eq!(f.setup(0.0, None), fmi2OK);
        assert_eq!(f.enter(), fmi2OK);
        assert_eq!(f.set_r(f.vr("filter_omega"), 2500.0), fmi2OK);
        f.clear();
        let s = f.exit();
        check_error(
            &f,
            s,
            "fmi2ExitInitializationMode",
            &["invalid parameter filter_omega", "omega*h = 2.5"],
        );

        let f = new(model);
        assert_eq!(f.setup(0.0, None), fmi2OK);
        assert_eq!(f.enter(), fmi2OK);
        assert_eq!(f.set_r(f.vr("filter_omega"), 1500.0), fmi2OK);
        assert_eq!(f.exit(), fmi2OK, "{model}: {:?}", f.msgs());
        refuse(
            &f,
            "fmi2DoStep",
            &[
                "communication step 0.0015 s",
                "filter_omega",
                "omega*h = 2.25",
            ],
            |f| f.do_step(0.0, 1.5e-3),
        );
        let s = f.do_step(0.0, H);
        assert!(s == fmi2OK || s == fmi2Warning, "{model}: {:?}", f.msgs());
    }
    tally(
        "issue 9: filter beyond omega*h < 2",
        2 * controllers().len(),
    );
}

/// The bound itself: max_substeps = 10 and max_substep = 1 ms allow a step of 10 ms and refuse
/// one a hair longer.
#[test]
fn plant_substep_limit_is_exact() {
    let f = new(PLANT);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.set_i(f.vr("max_substeps"), 10), fmi2OK);
    assert_eq!(f.set_r(f.vr("max_substep"), 1e-3), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    assert_eq!(f.do_step(0.0, 0.01), fmi2OK, "exactly 10 substeps");
    refuse(
        &f,
        "fmi2DoStep",
        &["needs 1.1e1 RK4 substeps", "above max_substeps = 10"],
        |f| f.do_step(0.01, 0.0100001),
    );
    assert_eq!(f.do_step(0.01, 0.0012), fmi2OK, "1.2 ms: 2 substeps");
    tally("substep limit boundary", 3);
}

/// The worst case the limits allow: max_substep = 1e-9 s and max_substeps = 10^7, a step of
/// 10 ms: 10^7 RK4 substeps, about 1 s optimized on an idle core (far longer unoptimized, so
/// it runs in release builds only). The one call with a watchdog limit of its own, 5 s: the
/// bound that holds on a loaded machine too.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "10^7 RK4 substeps: about a second optimized, a minute unoptimized; run with --release"
)]
fn plant_worst_case_step_returns_within_the_watchdog() {
    let f = new(PLANT);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.set_i(f.vr("max_substeps"), 10_000_000), fmi2OK);
    assert_eq!(f.set_r(f.vr("max_substep"), 1e-9), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    let t0 = std::time::Instant::now();
    let s = watchdog::call_within(
        std::time::Duration::from_secs(5),
        "fmi2DoStep (10^7 substeps)",
        0,
        || f.step(0.0, 0.01),
    );
    assert_eq!(s, fmi2OK, "{:?}", f.msgs());
    println!(
        "bad-input: the worst-case step (10^7 RK4 substeps) took {:.3} s",
        t0.elapsed().as_secs_f64()
    );
    refuse(&f, "fmi2DoStep", &["above max_substeps = 10000000"], |f| {
        f.do_step(0.01, 0.0100001)
    });
}

/// Defect 3: `"max_substep":0.0001` edited to `0.0000` in the body (the length kept), then
/// DeSerialize and SetFMUstate were OK and the next step hung. Without a fixed hash the
/// integrity check refuses it; with one, the validation does.
#[test]
fn plant_state_with_max_substep_edited_to_zero_is_refused() {
    let (f, t) = advanced(PLANT, 3);
    let (twin, _) = advanced(PLANT, 3);
    let b = f.blob();
    assert_eq!(b.body().matches("\"max_substep\":0.0001,").count(), 2);
    let body = b
        .body()
        .replace("\"max_substep\":0.0001,", "\"max_substep\":0.0000,");
    let mut edited = b.clone();
    let start = edited.body_at();
    edited.0[start..start + body.len()].copy_from_slice(body.as_bytes());
    refuse_blob(&f, &edited, &["the integrity hash does not match"]);
    refuse_blob(
        &f,
        &edited.clone().rehashed(),
        &["QuadrotorPlant: invalid parameter max_substep: must be > 0, got 0"],
    );
    // Only the FMU's copy, or only the plant's.
    let one = b.edit(|v| *at(v, "params.max_substep") = 0.0.into());
    refuse_blob(&f, &one, &["invalid parameter max_substep"]);
    let inner = b.edit(|v| *at(v, "plant.params.max_substep") = 1e-300.into());
    refuse_blob(
        &f,
        &inner,
        &["the plant's parameters differ from the FMU's"],
    );
    same_as_twin(&f, &twin, t);
    tally("issue 3: max_substep edited in a saved state", 4);
}

/// Defect 5: the time of a saved state set to NaN was restored, the last successful time was
/// NaN with fmi2OK and every later communication point was accepted. On every model a
/// non-finite time is refused, the instance keeps its time and still checks the
/// communication point.
#[test]
fn state_with_a_non_finite_time_is_refused_on_every_model() {
    let mut n = 0;
    for model in models() {
        let (f, t) = advanced(model, 3);
        let b = f.blob();
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
            refuse_blob(&f, &b.with_time(x), &[&format!("time {x} is not finite")]);
            n += 1;
        }
        assert_eq!(f.last_successful_time(), (fmi2OK, t), "{model}");
        refuse(
            &f,
            "fmi2DoStep",
            &["currentCommunicationPoint 5 does not match the instance time"],
            |f| f.do_step(5.0, H),
        );
        // A finite time is a valid state: restored, and the next step is from it.
        assert_eq!(f.load(&b.with_time(7.0)), fmi2OK, "{model}: {:?}", f.msgs());
        assert_eq!(f.last_successful_time(), (fmi2OK, 7.0));
        drive(&f, 7.0, 2, H, "restored at t = 7");
    }
    tally("issue 5: non-finite time in a saved state", n);
}

/// Defect 6: m = -2 (or 0) in the plant's saved body was restored, and 200 steps at U1 = 30 N
/// accelerated the vehicle downwards with fmi2OK. Refused as initialization refuses it.
#[test]
fn plant_state_with_a_non_physical_mass_is_refused() {
    let (f, t) = advanced(PLANT, 3);
    let (twin, _) = advanced(PLANT, 3);
    assert_eq!(f.set_r(f.vr("U1"), 30.0), fmi2OK);
    assert_eq!(twin.set_r(twin.vr("U1"), 30.0), fmi2OK);
    let b = f.blob();
    for m in [-2.0, 0.0, -0.0, 5e-324] {
        let both = b.edit(|v| {
            *at(v, "params.m") = m.into();
            *at(v, "plant.params.m") = m.into();
        });
        if m == 5e-324 {
            // Positive, as initialization accepts it: restored, and the first step with it
            // leaves the sane region and says so.
            assert_eq!(f.load(&both), fmi2OK, "{:?}", f.msgs());
            let run = drive(&f, t, 1, H, "m = 5e-324");
            assert!(
                matches!(&run, Run::Failed(m) if m.contains("left the sane region")),
                "{run:?}"
            );
            continue;
        }
        refuse_blob(
            &f,
            &both,
            &[&format!(
                "QuadrotorPlant: invalid parameter m: must be > 0, got {m}"
            )],
        );
    }
    let f = {
        drop(f);
        let (f, _) = advanced(PLANT, 3);
        assert_eq!(f.set_r(f.vr("U1"), 30.0), fmi2OK);
        f
    };
    same_as_twin(&f, &twin, t);
    let z = f.get_real(f.vr("dz"));
    assert!(z > 0.0, "U1 = 30 N > m g accelerates upwards: dz = {z}");
    tally("issue 6: non-physical mass in a saved state", 4);
}

/// Defect 8: the controllers' internal states have a sane bound (1e6); a saved state beyond
/// it is refused by name, as a running controller stops there (tests/fmi_models.rs).
#[test]
fn controller_state_beyond_its_sane_bound_is_refused() {
    let mut n = 0;
    for model in controllers() {
        let (f, t) = advanced(model, 3);
        let (twin, _) = advanced(model, 3);
        let b = f.blob();
        let states: &[(&str, &str)] = if model.starts_with("PPASMC") {
            &[
                ("ctrl.channels.1.xi", "xi_y"),
                ("ctrl.channels.0.rho_c", "rho_c_x"),
                ("ctrl.channels.2.rbf.w_hat.0", "w_hat_z"),
                ("ctrl.channels.3.rbf.lambda_hat", "lambda_hat_phi"),
                ("ctrl.filters.filters.0.q", "command filter state"),
                ("ctrl.filters.filters.1.dq", "command filter state"),
            ]
        } else if model.starts_with("ASMC") {
            &[
                ("ctrl.k_hat.0", "K_hat"),
                ("ctrl.filters.filters.0.q", "command filter state"),
            ]
        } else {
            &[
                ("ctrl.integral.2", "integral of e"),
                ("ctrl.kappa.4", "kappa"),
                ("ctrl.filters.filters.1.q", "command filter state"),
            ]
        };
        for (path, name) in states {
            for x in [2e6, -1e300] {
                let e = b.edit(|v| *at(v, path) = x.into());
                refuse_blob(
                    &f,
                    &e,
                    &[
                        &format!("invalid internal state {name}"),
                        "beyond its sane bound 1e6",
                    ],
                );
                n += 1;
            }
            // Within the bound, a valid (if odd) state: restored, and sane when stepped.
            let e = b.edit(|v| *at(v, path) = 0.9e6.into());
            let g = new(model);
            assert_eq!(g.load(&e), fmi2OK, "{model} {path}: {:?}", g.msgs());
            drive(&g, t, 3, H, path);
            n += 1;
        }
        same_as_twin(&f, &twin, t);
    }
    tally(
        "issue 8: internal states beyond the sane bound in a saved state",
        n,
    );
}

// ================================================================== parameters

/// Every Real parameter of every model at NaN, ±inf, 0, 5e-324, -1 and 1e308. A non-finite
/// value is refused by `fmi2SetReal` (named, nothing set); a finite one is accepted and then
/// either refused at `fmi2ExitInitializationMode`, naming the parameter, with the error state
/// after, or legal: then the model initializes and steps, and never returns a non-finite
/// value with fmi2OK (a step that cannot go on is an error with a message).
#[test]
fn every_real_parameter_at_its_extremes() {
    let (mut at_set, mut at_exit, mut legal, mut failed_step) = (0, 0, 0, 0);
    for model in models() {
        let params: Vec<&Variable> = entry(model)
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Parameter && v.ty == VarType::Real)
            .collect();
        for v in params {
            let Some(Value::Real(start)) = v.start else {
                panic!("{model}.{}: no start", v.name)
            };
            for x in REAL_EXTREMES {
                let ctx = format!("{model}.{} = {x:e}", v.name);
                let f = new(model);
                assert_eq!(f.setup(0.0, None), fmi2OK);
                assert_eq!(f.enter(), fmi2OK);
                if !x.is_finite() {
                    refuse(
                        &f,
                        "fmi2SetReal",
                        &[&format!(
                            "{}: value {x} is not finite; nothing was set",
                            v.label()
                        )],
                        |f| f.set_r(v.vr, x),
                    );
                    assert_eq!(f.get_r(v.vr), (fmi2OK, start), "{ctx}");
                    assert_eq!(f.exit(), fmi2OK, "{ctx}: {:?}", f.msgs());
                    at_set += 1;
                    continue;
                }
                assert_eq!(f.set_r(v.vr, x), fmi2OK, "{ctx}: {:?}", f.msgs());
                f.clear();
                let s = f.exit();
                if s == fmi2OK {
                    legal += 1;
                    if let Run::Failed(_) = drive(&f, 0.0, 10, H, &ctx) {
                        failed_step += 1;
                    }
                    continue;
                }
                let m = check_error(
                    &f,
                    s,
                    "fmi2ExitInitializationMode",
                    &[&format!("{model}: invalid parameter ")],
                );
                assert!(names(&m, v, x), "{ctx}: the message does not name it: {m}");
                error_state_recovers(&f);
                at_exit += 1;
            }
        }
    }
    tally("Real parameters: non-finite refused at set", at_set);
    tally("Real parameters: refused at initialization", at_exit);
    tally(
        &format!("Real parameters: legal ({failed_step} of them stop at a step with fmi2Error)"),
        legal,
    );
}

/// Every Integer parameter at the ends of its range, one beyond each, i32::MIN and
/// i32::MAX: out of range refused by `fmi2SetInteger` (the range or the choices named,
/// nothing set); in range accepted, then refused at initialization by name or legal and sane.
#[test]
fn every_integer_parameter_at_its_range_ends() {
    let (mut at_set, mut at_exit, mut legal) = (0, 0, 0);
    for model in models() {
        let params: Vec<&Variable> = entry(model)
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Parameter && v.ty == VarType::Integer)
            .collect();
        for v in params {
            let (lo, hi) = v.range.expect("every Integer parameter has a range");
            let Some(Value::Integer(start)) = v.start else {
                panic!("{model}.{}", v.name)
            };
            let mut values = vec![lo, hi, i32::MIN, i32::MAX];
            values.extend(lo.checked_sub(1));
            values.extend(hi.checked_add(1));
            values.sort();
            values.dedup();
            for x in values {
                let ctx = format!("{model}.{} = {x}", v.name);
                let f = new(model);
                assert_eq!(f.enter(), fmi2OK);
                if !(lo..=hi).contains(&x) {
                    let text = if v.choices.is_empty() {
                        format!("must be in {lo}..={hi}, got {x}; nothing was set")
                    } else {
                        format!("must be one of 0 {}", v.choices[0])
                    };
                    refuse(&f, "fmi2SetInteger", &[&v.label(), &text], |f| {
                        f.set_i(v.vr, x)
                    });
                    assert_eq!(f.get_i(v.vr), (fmi2OK, start), "{ctx}");
                    at_set += 1;
                    continue;
                }
                assert_eq!(f.set_i(v.vr, x), fmi2OK, "{ctx}");
                f.clear();
                let s = f.exit();
                if s == fmi2OK {
                    drive(&f, 0.0, 10, H, &ctx);
                    legal += 1;
                    continue;
                }
                let m = check_error(
                    &f,
                    s,
                    "fmi2ExitInitializationMode",
                    &[&format!("{model}: invalid parameter ")],
                );
                assert!(
                    names(&m, v, 0.0),
                    "{ctx}: the message does not name it: {m}"
                );
                error_state_recovers(&f);
                at_exit += 1;
            }
        }
    }
    tally("Integer parameters: out of range refused at set", at_set);
    tally("Integer parameters: refused at initialization", at_exit);
    tally("Integer parameters: legal", legal);
}

/// Every Boolean parameter at both values: legal, and sane.
#[test]
fn every_boolean_parameter_at_both_values() {
    let mut n = 0;
    for model in models() {
        for v in entry(model)
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Parameter && v.ty == VarType::Boolean)
        {
            for x in [false, true] {
                let f = new(model);
                assert_eq!(f.enter(), fmi2OK);
                assert_eq!(f.set_b(v.vr, x), fmi2OK);
                assert_eq!(f.exit(), fmi2OK, "{model}.{} = {x}", v.name);
                drive(&f, 0.0, 10, H, v.name);
                n += 1;
            }
        }
    }
    tally("Boolean parameters", n);
}

/// Every Real input of every model at the same extremes, while stepping: a non-finite value
/// is refused and changes nothing (the next step equals an untouched twin's); a finite one is
/// accepted, and whatever the model makes of it is sane.
#[test]
fn every_real_input_at_its_extremes() {
    let (mut refused, mut accepted) = (0, 0);
    for model in models() {
        let inputs: Vec<&Variable> = entry(model)
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Input && v.ty == VarType::Real)
            .collect();
        for v in inputs {
            let (twin, _) = advanced(model, 2);
            for x in REAL_EXTREMES {
                let ctx = format!("{model}.{} = {x:e}", v.name);
                let (f, t) = advanced(model, 2);
                if !x.is_finite() {
                    refuse(&f, "fmi2SetReal", &[&v.label(), "is not finite"], |f| {
                        f.set_r(v.vr, x)
                    });
                    if x.is_nan() {
                        same_as_twin(&f, &twin, t);
                    }
                    refused += 1;
                    continue;
                }
                assert_eq!(f.set_r(v.vr, x), fmi2OK, "{ctx}");
                sane(&f, &ctx);
                drive(&f, t, 3, H, &ctx);
                accepted += 1;
            }
        }
    }
    tally("Real inputs: non-finite refused", refused);
    tally("Real inputs: finite extremes accepted and sane", accepted);
}

// ================================================================== steps and times

/// Every step-size extreme and every wrong communication point, on every model: refused with
/// a message naming the argument, nothing changed, and the next legal step equal to an
/// untouched twin's. A subnormal or enormous step that the model may take is sane.
#[test]
fn every_step_size_extreme_on_every_model() {
    let (mut refused, mut taken) = (0, 0);
    for model in models() {
        let (f, t) = advanced(model, 2);
        let (twin, _) = advanced(model, 2);
        for h in [
            0.0,
            -0.0,
            -H,
            -5e-324,
            -1e308,
            f64::NEG_INFINITY,
            f64::NAN,
            f64::INFINITY,
        ] {
            refuse(
                &f,
                "fmi2DoStep",
                &[&format!("communicationStepSize {h} must be > 0")],
                |f| f.do_step(t, h),
            );
            refused += 1;
        }
        for c in [
            t + 1.0,
            t - H,
            t + 1e-6,
            -t,
            0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            refuse(
                &f,
                "fmi2DoStep",
                &[&format!(
                    "currentCommunicationPoint {c} does not match the instance time {t}"
                )],
                |f| f.do_step(c, H),
            );
            refused += 1;
        }
        same_as_twin(&f, &twin, t);
        // Steps the model may take or refuse (its own limits): either way, sane.
        for h in [5e-324, 1e-300, 1e-9, 0.1, 1.0, 1e9, 1e308, f64::MAX] {
            let (g, t) = advanced(model, 2);
            let before = g.blob();
            g.clear();
            match g.do_step(t, h) {
                fmi2OK | fmi2Warning => {
                    taken += 1;
                    sane(&g, &format!("after a step of {h:e}"));
                }
                s => {
                    // Refused in advance by the model's own limits (nothing changed), or
                    // taken and failed (the error state, with its message).
                    let m = check_error(&g, s, "fmi2DoStep", &[]);
                    if m.contains("the step was not taken") {
                        assert!(g.blob() == before, "{model}: {m}");
                    }
                    sane(&g, &format!("after a refused step of {h:e}"));
                    refused += 1;
                }
            }
        }
    }
    tally("step sizes and communication points refused", refused);
    tally("extreme step sizes taken, and sane", taken);
}

/// The stop time, on every model: a step that passes it is refused and changes nothing; one
/// that ends on it is taken; after it, every step is refused. `fmi2SetupExperiment` refuses
/// times that are not finite and a stop before the start.
#[test]
fn stop_time_and_experiment_times_on_every_model() {
    let mut n = 0;
    for model in models() {
        let f = new(model);
        for (start, stop, text) in [
            (f64::NAN, None, "startTime NaN is not finite"),
            (f64::INFINITY, None, "startTime inf is not finite"),
            (f64::NEG_INFINITY, Some(0.0), "startTime -inf is not finite"),
            (0.0, Some(f64::NAN), "stopTime NaN must be finite"),
            (0.0, Some(f64::INFINITY), "stopTime inf must be finite"),
            (
                1.0,
                Some(0.5),
                "stopTime 0.5 must be finite and >= startTime 1",
            ),
        ] {
            refuse(&f, "fmi2SetupExperiment", &[text], |f| f.setup(start, stop));
            n += 1;
        }
        assert_eq!(f.setup(0.0, Some(0.003)), fmi2OK);
        assert_eq!(f.enter(), fmi2OK);
        assert_eq!(f.exit(), fmi2OK, "{model}");
        assert_eq!(drive(&f, 0.0, 2, H, "before the stop time"), Run::Completed);
        let t = H + H;
        refuse(&f, "fmi2DoStep", &["passes the stop time 0.003"], |f| {
            f.do_step(t, 0.01)
        });
        let s = f.do_step(t, H);
        assert!(s == fmi2OK || s == fmi2Warning, "{model}: {:?}", f.msgs());
        refuse(&f, "fmi2DoStep", &["passes the stop time 0.003"], |f| {
            f.do_step(t + H, H)
        });
        assert_eq!(f.last_successful_time(), (fmi2OK, t + H));
        n += 3;
    }
    tally("stop time and experiment times", n);
}

// ================================================================== serialized states

/// The states each class starts from: every model after three steps.
fn saved(model: &str) -> (Fmu, f64, Blob) {
    let (f, t) = advanced(model, 3);
    let b = f.blob();
    (f, t, b)
}

/// Truncation at every length of the header and at lengths through the body, as saved and
/// with the hash recomputed over what is left: always refused, nothing stored, nothing changed.
#[test]
fn truncated_states_are_refused() {
    let mut n = 0;
    for model in models() {
        let (f, t, b) = saved(model);
        let (twin, _) = advanced(model, 3);
        let mut lengths: Vec<usize> = (0..b.body_at() + 4).collect();
        lengths.extend((b.body_at()..b.hash_at()).step_by(b.body().len() / 23 + 1));
        lengths.extend(b.hash_at() - 2..b.0.len());
        for n_keep in lengths {
            let cut = Blob(b.0[..n_keep].to_vec());
            let m = refuse_blob(&f, &cut, &[]);
            assert!(
                [
                    "too short",
                    "truncated",
                    "wrong magic",
                    "integrity hash does not match"
                ]
                .iter()
                .any(|s| m.contains(s)),
                "{model}, {n_keep} bytes: {m}"
            );
            if n_keep == b.hash_at() {
                continue; // with its hash recomputed, that is the state itself
            }
            // The hash made to match what is left: the parser finds the state incomplete.
            let mut forged = b.0[..n_keep].to_vec();
            forged.extend_from_slice(&fnv1a128(&b.0[..n_keep]).to_le_bytes());
            refuse_blob(&f, &Blob(forged), &[]);
            n += 2;
        }
        same_as_twin(&f, &twin, t);
    }
    tally("truncated states", n);
}

/// Single-bit flips in every field, as saved (the hash refuses them) and with the hash fixed
/// (the parser and the validation refuse each with its own message, or, for a flip that
/// makes another valid state, restore it and stay sane).
#[test]
fn bit_flips_in_a_state_are_refused_or_valid() {
    let (mut refused, mut valid) = (0, 0);
    for model in models() {
        let (f, t, b) = saved(model);
        let (twin, _) = advanced(model, 3);
        let mut positions = b.boundaries();
        positions.extend([7, 13, 20, b.time_at() + 6, b.time_at() + 7, b.len_at() + 1]);
        positions.extend((b.body_at()..b.hash_at()).step_by(b.body().len() / 7 + 1));
        positions.extend([b.hash_at() - 1, b.0.len() - 1]);
        positions.sort();
        positions.dedup();
        let body_said = [model, "model: "];
        for pos in positions {
            for bit in [0, 3, 7] {
                let mut flipped = b.clone();
                flipped.0[pos] ^= 1 << bit;
                let m = refuse_blob(&f, &flipped, &[]);
                let expected = if pos < 8 {
                    "wrong magic"
                } else {
                    "integrity hash does not match"
                };
                assert!(m.contains(expected), "{model} byte {pos} bit {bit}: {m}");
                refused += 1;
                if pos >= b.hash_at() {
                    continue;
                }
                let fixed = flipped.rehashed();
                let g = new(model);
                g.clear();
                let (s, st) = g.deserialize(&fixed.0);
                if s == fmi2OK {
                    // Another valid state (a time, a digit of the body): it restores, sanely.
                    assert_eq!(g.restore(st), fmi2OK, "{model}: {:?}", g.msgs());
                    g.free_state(st);
                    sane(&g, &format!("byte {pos} bit {bit} flipped"));
                    if let (fmi2OK, now) = g.last_successful_time() {
                        drive(&g, now, 2, H, "a flipped state");
                    }
                    valid += 1;
                    continue;
                }
                let m = check_error(&g, s, "fmi2DeSerializeFMUstate", &[]);
                // What each field's refusal says (a flip in the body may break the JSON or
                // any value the validation checks).
                let said: &[&str] = [
                    (8, &["wrong magic"][..]),
                    (12, &["state version"]),
                    (b.phase_at(), &["GUID", "truncated"]),
                    (b.phase_at() + 1, &["phase", "initialization", "broken"]),
                    (b.time_at(), &["flag", "stop request"]),
                    (b.stop_at(), &["time"]),
                    (b.stop_at() + 1, &["flag", "stop time"]),
                    (b.len_at(), &["stop time"]),
                    (
                        b.body_at(),
                        &["model length", "model: ", "trailing bytes", "truncated"],
                    ),
                    (b.hash_at(), &body_said),
                ]
                .into_iter()
                .find(|(end, _)| pos < *end)
                .map_or(&[][..], |(_, said)| said);
                assert!(
                    said.iter().any(|s| m.contains(s)),
                    "{model} byte {pos} bit {bit}: expected one of {said:?}: {m}"
                );
                refused += 1;
            }
        }
        same_as_twin(&f, &twin, t);
    }
    tally("bit flips refused", refused);
    tally(
        "bit flips giving another valid state, restored and sane",
        valid,
    );
}

/// Edited fields of the JSON body, the hash fixed: every edit that initialization would
/// refuse, or that no instance could have saved, is refused with a message naming it; an
/// unedited body re-encoded restores (the editing itself changes nothing).
#[test]
fn edited_state_bodies_are_refused_by_name() {
    let mut n = 0;
    for model in models() {
        let (f, t, b) = saved(model);
        let (twin, _) = advanced(model, 3);
        let g = new(model);
        assert_eq!(g.load(&b.edit(|_| {})), fmi2OK, "{model}: {:?}", g.msgs());
        assert!(g.blob() == b, "{model}: an unedited body round-trips");
        let body = b.body().to_string();
        let text = |body: String| b.with_body(&body);
        let mut cases: Vec<(Blob, String)> = vec![
            (
                text(format!("{body}x")),
                "model: trailing characters".into(),
            ),
            (text(body[..body.len() / 2].to_string()), "model: ".into()),
            (text(String::new()), "model: ".into()),
            (text("null".into()), "model: ".into()),
            (text("[".repeat(100_000)), "model: ".into()),
            (text("{}".into()), "model: missing field".into()),
            (
                text(body.replacen("\"params\":", "\"params\":7,\"x\":", 1)),
                "model: ".into(),
            ),
            (
                text(body.replacen(":1.0", ":1e999", 1)),
                "model: number out of range".into(),
            ),
            (
                text(body.replacen(":1.0", ":NaN", 1)),
                "model: expected value".into(),
            ),
        ];
        let (core, params) = match model {
            PLANT => ("plant", "params"),
            HELIX => ("", "params"),
            _ => ("ctrl", "params.loop_params"),
        };
        if !core.is_empty() {
            cases.push((
                b.edit(|v| *at(v, core) = Json::Null),
                "after initialization".into(),
            ));
            cases.push((
                b.edit(|v| *at(v, &format!("{core}.params")) = Json::Null),
                "model: ".into(),
            ));
            let m = if model == PLANT {
                "params.m".to_string()
            } else {
                format!("{params}.m")
            };
            cases.push((
                b.edit(|v| *at(v, &format!("{core}.{m}")) = 2.5.into()),
                "parameters differ".into(),
            ));
            cases.push((
                b.edit(|v| {
                    *at(v, &m) = (-1.0).into();
                    *at(v, &format!("{core}.{m}")) = (-1.0).into();
                }),
                "invalid parameter m: must be > 0, got -1".into(),
            ));
            // The same blob, claiming to be saved before initialization.
            let mut before = b.clone();
            let at_phase = before.phase_at();
            before.0[at_phase] = 0;
            cases.push((before.rehashed(), "exists before initialization".into()));
        } else {
            cases.push((
                b.edit(|v| *at(v, "params.omega") = Json::Null),
                "model: invalid type: null".into(),
            ));
        }
        match model {
            PLANT => {
                for (path, x, text) in [
                    ("plant.state.pos.0", 2e6, "must be within ±1e6, got 2000000"),
                    ("plant.state.rate.2", -1e300, "must be within ±1e6"),
                    ("plant.applied.u1", 100.0, "outside the saturation limits"),
                    ("loss.max_tilt", 0.0, "invalid parameter max_tilt"),
                    ("loss.max_tilt", 4.0, "invalid parameter max_tilt"),
                ] {
                    cases.push((b.edit(|v| *at(v, path) = x.into()), text.into()));
                }
                for x in [0, 10_000_001] {
                    cases.push((
                        b.edit(|v| {
                            *at(v, "params.max_substeps") = x.into();
                            *at(v, "plant.params.max_substeps") = x.into();
                        }),
                        format!("max_substeps (vr 49) = {x} is outside 1..=10000000"),
                    ));
                }
                cases.push((
                    b.edit(|v| *at(v, "params.max_substeps") = (-1).into()),
                    "model: invalid value".into(),
                ));
                cases.push((
                    b.edit(|v| *at(v, "loss.on_loss") = "Explode".into()),
                    "model: unknown variant".into(),
                ));
            }
            HELIX => {}
            _ => {
                for (path, x, text) in [
                    ("saturation_warning_time", 0.0, "saturation_warning_time"),
                    ("saturation_warning_time", -1.0, "saturation_warning_time"),
                    ("control_step", -1.0, "control_step"),
                    ("control_step", 0.0, "control_step"),
                    ("control_step", 1e308, "control_step"),
                ] {
                    cases.push((b.edit(|v| *at(v, path) = x.into()), text.into()));
                }
                cases.push((
                    b.edit(|v| *at(v, "params.loop_params.filter_discretisation") = 7.into()),
                    "model: ".into(),
                ));
            }
        }
        for (e, text) in &cases {
            refuse_blob(&f, e, &[text]);
        }
        n += cases.len() + 1;
        // Before initialization, what the setters accept restores and waits for
        // initialization; what they refuse is refused.
        let pre = new(model).blob();
        let (var, bad) = match model {
            PLANT => ("params.m", -1.0),
            HELIX => ("params.omega", -1.0),
            _ => ("params.loop_params.m", -1.0),
        };
        let g = new(model);
        assert_eq!(g.load(&pre.edit(|v| *at(v, var) = bad.into())), fmi2OK);
        assert_eq!(g.enter(), fmi2OK);
        g.clear();
        let s = g.exit();
        if model != HELIX {
            check_error(
                &g,
                s,
                "fmi2ExitInitializationMode",
                &["invalid parameter m"],
            );
        }
        let out_of_range: Option<(&str, Json, &str)> = match model {
            PLANT => Some(("params.max_substeps", 0.into(), "max_substeps")),
            m if m.starts_with("PPASMC") => Some(("params.rbf.nodes", 100.into(), "rbf_nodes")),
            m if m.starts_with("ASMC") => None,
            _ => None,
        };
        if let Some((path, x, name)) = out_of_range {
            refuse_blob(
                &f,
                &pre.edit(|v| *at(v, path) = x),
                &[&format!("{name} (vr"), "is outside"],
            );
            n += 1;
        }
        refuse_blob(
            &f,
            &pre.edit(|v| *at(v, core_or_params(model)) = Json::Null),
            &["model: "],
        );
        n += 2;
        same_as_twin(&f, &twin, t);
    }
    tally("edited state bodies", n);
}

/// A state of another model is refused, as bytes (its GUID) and as a state pointer (its
/// model); a blob of one model under another's GUID is refused by the model's parser unless
/// it is a valid state of that model too; a made-up GUID is refused.
#[test]
fn states_of_other_models_and_guids_are_refused() {
    let mut n = 0;
    let all = models();
    let saved: Vec<(Fmu, f64, Blob)> = all.iter().map(|m| saved(m)).collect();
    for (i, (f, _, _)) in saved.iter().enumerate() {
        let me = all[i];
        for (j, (g, _, b)) in saved.iter().enumerate() {
            if i == j {
                continue;
            }
            refuse_blob(
                f,
                b,
                &[&format!(
                    "the state belongs to GUID {}, not {} ({me})",
                    entry(all[j]).guid(),
                    entry(me).guid()
                )],
            );
            let s = g.save();
            refuse(
                f,
                "fmi2SetFMUstate",
                &[&format!("FMUstate belongs to model {}, not {me}", all[j])],
                |f| f.restore(s),
            );
            g.free_state(s);
            // The other model's body under this model's GUID.
            let forged = b.with_guid(entry(me).guid());
            let h = new(me);
            h.clear();
            match h.load(&forged) {
                fmi2OK => {
                    // The same type of adapter (a controller and its _paper variant): a
                    // valid state of this model too.
                    assert_eq!(
                        me.trim_end_matches("_paper"),
                        all[j].trim_end_matches("_paper")
                    );
                    drive(&h, h.last_successful_time().1, 3, H, "a forged GUID");
                }
                s => {
                    check_error(&h, s, "fmi2DeSerializeFMUstate", &["model: "]);
                }
            }
            n += 3;
        }
        let (_, _, b) = &saved[i];
        let fake = "{01234567-89ab-cdef-0123-456789abcdef}";
        refuse_blob(f, &b.with_guid(fake), &[&format!("belongs to GUID {fake}")]);
        n += 1;
    }
    tally("states of other models and GUIDs", n);
}

/// A state of another instance of the same model is legitimate: it restores, by pointer and
/// as bytes, into an instance in any phase, and both then run identically to the bit.
#[test]
fn states_of_another_instance_restore_and_run_identically() {
    let mut n = 0;
    for model in models() {
        let (a, t) = advanced(model, 5);
        let b = a.blob();
        let s = a.save();
        // Into fresh, initializing, running and terminated instances.
        for phase in 0..4 {
            for by_pointer in [false, true] {
                let g = new(model);
                if phase >= 1 {
                    assert_eq!(g.enter(), fmi2OK);
                }
                if phase >= 2 {
                    assert_eq!(g.exit(), fmi2OK);
                    assert_eq!(g.do_step(0.0, H), fmi2OK);
                }
                if phase == 3 {
                    assert_eq!(g.terminate(), fmi2OK);
                }
                let status = if by_pointer { g.restore(s) } else { g.load(&b) };
                assert_eq!(status, fmi2OK, "{model}: {:?}", g.msgs());
                assert!(g.blob() == b, "{model}: restored to the byte");
                assert_eq!(g.last_successful_time(), (fmi2OK, t));
                n += 1;
            }
        }
        let twin = new(model);
        assert_eq!(twin.load(&b), fmi2OK);
        let mut tt = t;
        for _ in 0..5 {
            same_as_twin(&a, &twin, tt);
            tt += H;
        }
        a.free_state(s);
    }
    tally("states of another instance of the same model", n);
}

/// A state saved in each phase restores to that phase, including the error state (after a
/// refused initialization, and after a step the model failed).
#[test]
fn states_saved_in_every_phase_restore() {
    let mut n = 0;
    for model in models() {
        let f = new(model);
        let mut blobs = vec![(f.blob(), "instantiated")];
        assert_eq!(f.enter(), fmi2OK);
        blobs.push((f.blob(), "initializationMode"));
        assert_eq!(f.exit(), fmi2OK);
        assert_eq!(f.do_step(0.0, H), fmi2OK);
        blobs.push((f.blob(), "stepComplete"));
        assert_eq!(f.terminate(), fmi2OK);
        blobs.push((f.blob(), "terminated"));
        if model != HELIX {
            // The error state after a refused initialization.
            let g = new(model);
            assert_eq!(g.enter(), fmi2OK);
            assert_eq!(g.set_r(g.vr("g"), 0.0), fmi2OK);
            assert_ne!(g.exit(), fmi2OK);
            blobs.push((g.blob(), "error (initialization)"));
            // Saved before initialization with a parameter initialization will refuse: the
            // state is restored as saved, and initialization refuses it by name, as without
            // the save.
            let g = new(model);
            assert_eq!(g.enter(), fmi2OK);
            assert_eq!(g.set_r(g.vr("g"), 0.0), fmi2OK);
            let b = g.blob();
            let h = new(model);
            assert_eq!(h.load(&b), fmi2OK, "{model}: {:?}", h.msgs());
            assert!(h.blob() == b);
            h.clear();
            let s = h.exit();
            check_error(
                &h,
                s,
                "fmi2ExitInitializationMode",
                &[&format!("{model}: invalid parameter g: must be > 0, got 0")],
            );
            n += 1;
        }
        if model == PLANT {
            // Terminated after a step that asked to stop: the request is kept.
            let g = new(PLANT);
            assert_eq!(g.enter(), fmi2OK);
            assert_eq!(g.set_r(g.vr("max_tilt"), 1e-9), fmi2OK);
            assert_eq!(g.set_i(g.vr("on_loss_of_control"), 1), fmi2OK);
            assert_eq!(g.exit(), fmi2OK);
            assert_eq!(g.do_step(0.0, H), fmi2Discard, "{:?}", g.msgs());
            blobs.push((g.blob(), "stepFailed"));
            assert_eq!(g.terminate(), fmi2OK);
            blobs.push((g.blob(), "terminated after a stop request"));
            // The error state after a failed step: the state before it is kept.
            let g = new(PLANT);
            assert_eq!(g.enter(), fmi2OK);
            assert_eq!(g.set_r(g.vr("dx_0"), 9.9e5), fmi2OK);
            assert_eq!(g.exit(), fmi2OK);
            assert_eq!(g.do_step(0.0, 2.0), fmi2Error);
            blobs.push((g.blob(), "error (step)"));
        }
        for (b, phase) in blobs {
            let g = new(model);
            assert_eq!(
                g.load(&b),
                fmi2OK,
                "{model} saved in {phase}: {:?}",
                g.msgs()
            );
            assert!(g.blob() == b, "{model} {phase}");
            sane(&g, phase);
            if phase.contains("stop request") || phase == "stepFailed" {
                let mut stop = 0;
                let s = w("fmi2GetBooleanStatus", || unsafe {
                    fmi2GetBooleanStatus(g.c, fmi2Terminated, &mut stop)
                });
                assert_eq!((s, stop), (fmi2OK, fmi2True), "{phase}");
            }
            n += 1;
        }
    }
    tally("states saved in every phase", n);
}

// ================================================================== call sequences

/// The phases of the FMI 2.0 Co-Simulation state machine this suite reaches on every model.
#[derive(Debug, Clone, Copy, PartialEq)]
enum P {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
}

/// An instance of `model` in phase `p` (None: the model cannot reach it by its inputs).
fn in_phase(model: &str, p: P) -> Option<Fmu> {
    let f = new(model);
    match p {
        P::Instantiated => {}
        P::InitializationMode => assert_eq!(f.enter(), fmi2OK),
        P::StepComplete | P::Terminated => {
            assert_eq!(f.enter(), fmi2OK);
            assert_eq!(f.exit(), fmi2OK);
            assert_eq!(f.do_step(0.0, H), fmi2OK);
            if p == P::Terminated {
                assert_eq!(f.terminate(), fmi2OK);
            }
        }
        P::Error if model == HELIX => return None,
        P::Error => {
            assert_eq!(f.enter(), fmi2OK);
            assert_eq!(f.set_r(f.vr("g"), -1.0), fmi2OK);
            assert_eq!(f.exit(), fmi2Error);
        }
    }
    f.clear();
    Some(f)
}

/// Each function the standard does not allow in a phase (FMI 2.0, section 4.2.4), called in
/// it: `fmi2Error`, "illegal call sequence in state <phase>", nothing changed.
#[test]
fn illegal_call_sequences_on_every_model() {
    use P::*;
    type Call = fn(&Fmu) -> fmi2Status;
    let calls: [(&str, &[P], Call); 9] = [
        ("fmi2SetupExperiment", &[Instantiated], |f| {
            f.setup(0.0, None)
        }),
        ("fmi2EnterInitializationMode", &[Instantiated], |f| {
            f.enter()
        }),
        ("fmi2ExitInitializationMode", &[InitializationMode], |f| {
            f.exit()
        }),
        ("fmi2DoStep", &[StepComplete], |f| f.do_step(H, H)),
        ("fmi2Terminate", &[StepComplete], |f| f.terminate()),
        (
            "fmi2GetReal",
            &[InitializationMode, StepComplete, Terminated, Error],
            |f| f.get_r(0).0,
        ),
        (
            "fmi2SetReal",
            &[Instantiated, InitializationMode, StepComplete],
            |f| f.set_r(0, 0.0),
        ),
        ("fmi2GetRealStatus", &[StepComplete, Terminated], |f| {
            f.last_successful_time().0
        }),
        ("fmi2CancelStep", &[], |f| {
            w("fmi2CancelStep", || unsafe { fmi2CancelStep(f.c) })
        }),
    ];
    let mut n = 0;
    for model in models() {
        for p in [
            Instantiated,
            InitializationMode,
            StepComplete,
            Terminated,
            Error,
        ] {
            for (name, allowed, call) in &calls {
                if allowed.contains(&p) {
                    continue;
                }
                let Some(f) = in_phase(model, p) else {
                    continue;
                };
                let state = match p {
                    Instantiated => "instantiated",
                    InitializationMode => "initializationMode",
                    StepComplete => "stepComplete",
                    Terminated => "terminated",
                    Error => "error",
                };
                refuse(
                    &f,
                    name,
                    &[&format!("illegal call sequence in state {state}")],
                    call,
                );
                n += 1;
            }
        }
    }
    tally("illegal call sequences", n);
}

// ================================================================== rollback

/// `canGetAndSetFMUstate`: every state an instance can be in, through legal calls, restores
/// to the bit, even those the next step will refuse: a plant initialized outside its sane
/// region, a sampled controller holding the NaN outputs of parameters that compute NaN, a
/// state before initialization holding a parameter initialization will refuse.
#[test]
fn every_state_an_instance_reaches_can_be_rolled_back() {
    let mut n = 0;
    let roll_back = |f: &Fmu, what: &str| {
        let s = f.save();
        let before = f.blob_or_none();
        assert_eq!(f.restore(s), fmi2OK, "{what}: {:?}", f.msgs());
        assert!(f.blob_or_none() == before, "{what}: restored to the bit");
        f.free_state(s);
    };
    // A plant initialized 2e6 m away: accepted, restorable; its first step says why not.
    let f = new(PLANT);
    assert_eq!(f.enter(), fmi2OK);
    assert_eq!(f.set_r(f.vr("x_0"), 2e6), fmi2OK);
    assert_eq!(f.exit(), fmi2OK);
    roll_back(&f, "plant at x = 2e6 m");
    let run = drive(&f, 0.0, 1, H, "x_0 = 2e6");
    assert!(
        matches!(&run, Run::Failed(m) if m.contains("left the sane region")),
        "{run:?}"
    );
    n += 1;
    // Sampled controllers whose mass of 5e-324 kg makes the first outputs NaN.
    for model in ["PPASMC", "ASMC", "APID"] {
        let f = new(model);
        assert_eq!(f.enter(), fmi2OK);
        assert_eq!(f.set_r(f.vr("m"), 5e-324), fmi2OK);
        assert_eq!(f.exit(), fmi2OK);
        sane(&f, "m = 5e-324");
        roll_back(&f, model);
        n += 1;
    }
    // Before initialization, with a parameter initialization refuses, in every model.
    for model in models() {
        let f = new(model);
        let name = if model == HELIX { "omega" } else { "m" };
        assert_eq!(f.set_r(f.vr(name), -1.0), fmi2OK);
        roll_back(&f, model);
        assert_eq!(f.enter(), fmi2OK);
        roll_back(&f, model);
        n += 2;
    }
    tally("rollback of states the next call refuses", n);
}

/// A controller's captured initial error e1(0) is an internal state with the sane bound of
/// all the others: a first sample 2e6 m from the reference stops the controller at once,
/// by name, instead of running on with a state its own restore refuses.
#[test]
fn ppasmc_initial_error_beyond_its_sane_bound_stops_the_controller() {
    for model in ["PPASMC", "PPASMC_paper"] {
        let f = ready(model);
        assert_eq!(f.set_r(f.vr("x"), 2e6), fmi2OK);
        let run = drive(&f, 0.0, 1, H, "x = 2e6");
        assert!(
            matches!(&run, Run::Failed(m) if m.contains("e1(0)") && m.contains("beyond its sane bound 1e6")),
            "{model}: {run:?}"
        );
    }
    tally("PPASMC initial error beyond the sane bound", 2);
}

/// The time of a deserialized state is the header's, also for a model keeping its own copy
/// in the body: serializing it again gives the state a restore gives.
#[test]
fn a_deserialized_state_takes_the_time_of_its_header() {
    let mut n = 0;
    for model in models() {
        let (f, t, b) = saved(model);
        let edited = b.edit(|v| {
            let time = v.get_mut("time");
            *time.unwrap_or_else(|| panic!("{model}: the body has no time")) = 123.0.into();
        });
        let (s, st) = f.deserialize(&edited.0);
        assert_eq!(s, fmi2OK, "{model}: {:?}", f.msgs());
        let mut size = 0;
        assert_eq!(
            unsafe { fmi2SerializedFMUstateSize(f.c, st, &mut size) },
            fmi2OK
        );
        let mut buf = vec![0 as c_char; size];
        assert_eq!(
            unsafe { fmi2SerializeFMUstate(f.c, st, buf.as_mut_ptr(), size) },
            fmi2OK
        );
        let again = Blob(buf.iter().map(|&c| c as u8).collect());
        assert!(again == b, "{model}: the body's time {} is the header's", t);
        f.free_state(st);
        n += 1;
    }
    tally("deserialized states take the header's time", n);
}
