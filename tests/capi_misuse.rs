//! The C API (`src/capi`) called through its `extern "C"` functions as a C program would:
//! every misuse returns an error status with a message and never crashes; the rules are the
//! FMU layer's (fixed parameters only before initialization, finite Reals, steps from the
//! handle's time); a panic inside a model is caught and breaks only that handle.

use quadfmu::capi::*;
use quadfmu::model::models::PRODUCTS as MODELS;
use std::ffi::{c_char, CStr, CString};
use std::ptr::{null, null_mut};

fn last_error() -> String {
    // SAFETY: qf_last_error returns a valid NUL-terminated string until the next call.
    unsafe { CStr::from_ptr(qf_last_error()) }
        .to_string_lossy()
        .into_owned()
}

fn c(s: &str) -> CString {
    CString::new(s).unwrap()
}

/// A new handle of model `id`.
fn new(id: &str) -> *mut QfModel {
    let mut h = null_mut();
    let st = unsafe { qf_model_new(c(id).as_ptr(), &mut h) };
    assert_eq!(st, QfStatus::Ok, "{}", last_error());
    assert!(!h.is_null());
    h
}

/// Asserts status `want` and that the message contains `needle`.
#[track_caller]
fn expect(st: QfStatus, want: QfStatus, needle: &str) {
    let msg = last_error();
    assert_eq!(st, want, "message: {}", msg);
    assert!(msg.contains(needle), "message {:?} lacks {:?}", msg, needle);
}

fn set_real(h: *mut QfModel, name: &str, v: f64) -> QfStatus {
    unsafe { qf_set_real(h, c(name).as_ptr(), v) }
}

fn get_real(h: *mut QfModel, name: &str) -> f64 {
    let mut v = f64::NAN;
    let st = unsafe { qf_get_real(h, c(name).as_ptr(), &mut v) };
    assert_eq!(st, QfStatus::Ok, "{}", last_error());
    v
}

#[test]
fn null_arguments_are_refused() {
    let x = c("x");
    let mut v = 0.0;
    let mut n = 0usize;
    unsafe {
        expect(
            qf_get_real(null_mut(), x.as_ptr(), &mut v),
            QfStatus::NullArgument,
            "qf_get_real: handle is NULL",
        );
        expect(
            qf_set_real(null_mut(), x.as_ptr(), 1.0),
            QfStatus::NullArgument,
            "handle is NULL",
        );
        expect(
            qf_step(null_mut(), 0.0, 1e-3),
            QfStatus::NullArgument,
            "qf_step: handle is NULL",
        );
        expect(
            qf_initialize(null_mut()),
            QfStatus::NullArgument,
            "handle is NULL",
        );
        expect(
            qf_reset(null_mut()),
            QfStatus::NullArgument,
            "handle is NULL",
        );
        expect(
            qf_variable_count(null_mut(), &mut n),
            QfStatus::NullArgument,
            "handle is NULL",
        );
        expect(
            qf_model_new(null(), &mut null_mut()),
            QfStatus::NullArgument,
            "identifier is NULL",
        );
        expect(
            qf_model_new(c("PPASMC").as_ptr(), null_mut()),
            QfStatus::NullArgument,
            "out is NULL",
        );
        expect(
            qf_model_count(null_mut()),
            QfStatus::NullArgument,
            "out is NULL",
        );
        assert_eq!(qf_free(null_mut()), QfStatus::Ok);
        let h = new("QuadrotorPlant");
        expect(
            qf_get_real(h, null(), &mut v),
            QfStatus::NullArgument,
            "name is NULL",
        );
        expect(
            qf_get_real(h, x.as_ptr(), null_mut()),
            QfStatus::NullArgument,
            "out is NULL",
        );
        let vr = [0u32; 2];
        expect(
            qf_get_reals(h, vr.as_ptr(), 2, null_mut()),
            QfStatus::NullArgument,
            "values is NULL with n = 2",
        );
        expect(
            qf_set_reals(h, null(), 2, [1.0, 2.0].as_ptr()),
            QfStatus::NullArgument,
            "vrs is NULL with n = 2",
        );
        assert_eq!(
            qf_get_reals(h, null(), 0, null_mut()),
            QfStatus::Ok,
            "n = 0 needs no arrays"
        );
        qf_free(h);
    }
}

#[test]
fn unknown_names_and_types() {
    unsafe {
        let mut h = std::ptr::dangling_mut::<QfModel>();
        expect(
            qf_model_new(c("Quadrotor").as_ptr(), &mut h),
            QfStatus::NotFound,
            "unknown model 'Quadrotor' (known: QuadrotorPlant, PPASMC",
        );
        assert!(h.is_null(), "out is NULL after a failure");
        let bad_utf8 = [0xffu8 as c_char, 0];
        expect(
            qf_model_new(bad_utf8.as_ptr(), &mut h),
            QfStatus::InvalidArgument,
            "not UTF-8",
        );

        let p = new("QuadrotorPlant");
        expect(
            set_real(p, "mass", 2.0),
            QfStatus::NotFound,
            "QuadrotorPlant has no variable named 'mass'",
        );
        let mut vr = 0u32;
        expect(
            qf_value_reference(p, c("nope").as_ptr(), &mut vr),
            QfStatus::NotFound,
            "no variable named 'nope'",
        );
        expect(
            qf_get_reals(p, [9999u32].as_ptr(), 1, [0.0].as_mut_ptr()),
            QfStatus::NotFound,
            "unknown value reference 9999",
        );
        // A Boolean variable through the Real setter: the FMU layer's lookup message.
        expect(
            set_real(p, "disturbance_enabled", 1.0),
            QfStatus::InvalidArgument,
            "is of type Boolean, not Real",
        );
        let mut b = 0;
        assert_eq!(
            qf_get_boolean(p, c("disturbance_enabled").as_ptr(), &mut b),
            QfStatus::Ok
        );
        assert_eq!(b, 1);
        expect(
            qf_set_boolean(p, c("m").as_ptr(), 0),
            QfStatus::InvalidArgument,
            "is of type Real, not Boolean",
        );
        qf_free(p);
    }
}

#[test]
fn values_and_phases_follow_the_fmu_rules() {
    unsafe {
        let p = new("QuadrotorPlant");
        // Non-finite values are refused and nothing is set.
        expect(
            set_real(p, "U1", f64::NAN),
            QfStatus::InvalidArgument,
            "): value NaN is not finite; nothing was set",
        );
        assert!(last_error().contains("U1 (vr "), "{}", last_error());
        expect(
            set_real(p, "m", f64::INFINITY),
            QfStatus::InvalidArgument,
            "not finite",
        );
        let u1_start = get_real(p, "U1");
        let mut vr_u = [0u32; 2];
        qf_value_reference(p, c("U1").as_ptr(), &mut vr_u[0]);
        qf_value_reference(p, c("U_phi").as_ptr(), &mut vr_u[1]);
        expect(
            qf_set_reals(p, vr_u.as_ptr(), 2, [5.0, f64::NAN].as_ptr()),
            QfStatus::InvalidArgument,
            "U_phi",
        );
        assert_eq!(
            get_real(p, "U1"),
            u1_start,
            "all or nothing: U1 not set either"
        );
        // Outputs cannot be set.
        expect(
            set_real(p, "x", 1.0),
            QfStatus::NotSettable,
            "is an output and cannot be set",
        );
        // A step before initialization.
        expect(
            qf_step(p, 0.0, 1e-3),
            QfStatus::IllegalCall,
            "qf_step: a step is not allowed: the QuadrotorPlant instance is in phase instantiated",
        );
        // Parameters before initialization, then not after (fixed); inputs any time.
        assert_eq!(set_real(p, "m", 2.5), QfStatus::Ok);
        assert_eq!(qf_initialize(p), QfStatus::Ok, "{}", last_error());
        expect(qf_initialize(p), QfStatus::IllegalCall, "not instantiated");
        expect(
            set_real(p, "m", 3.0),
            QfStatus::NotSettable,
            "is a fixed parameter and cannot be set after initialization",
        );
        assert_eq!(get_real(p, "m"), 2.5);
        assert_eq!(set_real(p, "U1", 24.5), QfStatus::Ok);
        // Steps: from the handle's time, dt > 0.
        expect(
            qf_step(p, 0.5, 1e-3),
            QfStatus::InvalidArgument,
            "currentCommunicationPoint 0.5 does not match the instance time 0",
        );
        expect(
            qf_step(p, 0.0, 0.0),
            QfStatus::InvalidArgument,
            "communicationStepSize 0 must be > 0",
        );
        expect(
            qf_step(p, 0.0, f64::NAN),
            QfStatus::InvalidArgument,
            "communicationStepSize NaN must be > 0",
        );
        assert_eq!(qf_step(p, 0.0, 1e-3), QfStatus::Ok);
        let mut t = 0.0;
        assert_eq!(qf_time(p, &mut t), QfStatus::Ok);
        assert_eq!(t, 1e-3);
        assert!(get_real(p, "dz") > 0.0, "24.5 N lifts 2.5 kg");
        qf_free(p);
    }
}

#[test]
fn bad_parameters_fail_initialization_and_reset_recovers() {
    unsafe {
        let p = new("QuadrotorPlant");
        assert_eq!(
            set_real(p, "m", -1.0),
            QfStatus::Ok,
            "validated at initialization, as in FMI"
        );
        expect(
            qf_initialize(p),
            QfStatus::ModelError,
            "qf_initialize: QuadrotorPlant:",
        );
        assert!(last_error().contains('m'), "{}", last_error());
        // Failed: readable, nothing settable, no steps; reset gives a fresh handle.
        assert_eq!(get_real(p, "m"), -1.0);
        expect(
            set_real(p, "U1", 1.0),
            QfStatus::IllegalCall,
            "instance is in phase error",
        );
        expect(
            qf_step(p, 0.0, 1e-3),
            QfStatus::IllegalCall,
            "in phase error",
        );
        assert_eq!(qf_reset(p), QfStatus::Ok);
        assert_eq!(get_real(p, "m"), 2.0);
        assert_eq!(qf_initialize(p), QfStatus::Ok, "{}", last_error());
        qf_free(p);

        let ctl = new("PPASMC");
        let mut n = 0;
        qf_variable_count(ctl, &mut n);
        // An Integer parameter out of its range is refused when set, and nothing changes.
        let mut set_int = None;
        for i in 0..n {
            let mut info = std::mem::zeroed::<QfVariableInfo>();
            assert_eq!(qf_variable_info(ctl, i, &mut info), QfStatus::Ok);
            if info.var_type == QfType::Integer && info.causality == QfCausality::Parameter {
                set_int = Some(CStr::from_ptr(info.name).to_owned());
                break;
            }
        }
        if let Some(name) = set_int {
            expect(
                qf_set_integer(ctl, name.as_ptr(), 99),
                QfStatus::InvalidArgument,
                "got 99; nothing was set",
            );
            assert_eq!(qf_initialize(ctl), QfStatus::Ok, "{}", last_error());
        }
        qf_free(ctl);
    }
}

/// Issue 9: a command filter the forward-Euler discretisation cannot take (ω·h ≥ 2) is refused
/// through the C API as through the FMUs: at `qf_initialize` against `control_step`, and by a
/// `qf_step` whose step the filter cannot take, which changes nothing.
#[test]
fn a_filter_beyond_its_discretisation_limit_is_refused() {
    unsafe {
        for id in quadfmu::model::models::controllers().map(|m| m.identifier) {
            let ctl = new(id);
            assert_eq!(set_real(ctl, "filter_omega", 2500.0), QfStatus::Ok);
            expect(qf_initialize(ctl), QfStatus::ModelError, "omega*h = 2.5");
            assert!(last_error().contains("filter_omega"), "{}", last_error());
            qf_free(ctl);

            let ctl = new(id);
            assert_eq!(set_real(ctl, "filter_omega", 1500.0), QfStatus::Ok);
            assert_eq!(qf_initialize(ctl), QfStatus::Ok, "{}", last_error());
            let st = qf_step(ctl, 0.0, 1.5e-3);
            assert_ne!(st, QfStatus::Ok, "{id}: a 1.5-ms step at 1500 rad/s");
            assert!(
                last_error().contains("omega*h = 2.25"),
                "{id}: {}",
                last_error()
            );
            let mut t = -1.0;
            assert_eq!(qf_time(ctl, &mut t), QfStatus::Ok);
            assert_eq!(t, 0.0, "{id}: time unchanged by a refused step");
            assert_eq!(
                qf_step(ctl, 0.0, 1e-3),
                QfStatus::Ok,
                "{id}: {}",
                last_error()
            );
            qf_free(ctl);
        }
    }
}

/// A failed step leaves the handle failed with its time unchanged; `qf_reset` recovers it.
/// (The panic barrier is tested in the unit tests of src/capi with a panicking model: no
/// shipped model has a hook that panics.)
#[test]
fn a_failed_step_fails_only_its_handle() {
    unsafe {
        let bad = new("QuadrotorPlant");
        let good = new("QuadrotorPlant");
        // A vehicle about to leave the sane region (|x| > 1e6 m) in the first step.
        assert_eq!(set_real(bad, "x_0", 0.99e6), QfStatus::Ok);
        assert_eq!(set_real(bad, "dx_0", 1e5), QfStatus::Ok);
        assert_eq!(qf_initialize(bad), QfStatus::Ok);
        assert_eq!(qf_initialize(good), QfStatus::Ok);
        expect(
            qf_step(bad, 0.0, 0.1),
            QfStatus::ModelError,
            "QuadrotorPlant at t = 0: vehicle state left the sane region",
        );
        let mut t = -1.0;
        assert_eq!(qf_time(bad, &mut t), QfStatus::Ok);
        assert_eq!(t, 0.0, "time unchanged by a failed step");
        expect(
            qf_step(bad, 0.0, 0.1),
            QfStatus::IllegalCall,
            "instance is in phase error",
        );
        assert_eq!(
            get_real(bad, "x"),
            0.99e6,
            "the state before the step is kept"
        );
        assert_eq!(qf_step(good, 0.0, 0.1), QfStatus::Ok, "{}", last_error());
        assert_eq!(qf_reset(bad), QfStatus::Ok);
        assert_eq!(get_real(bad, "x_0"), 0.0, "reset restores the start values");
        qf_free(bad);
        qf_free(good);
    }
}

#[test]
fn last_error_is_per_thread() {
    unsafe {
        expect(
            qf_initialize(null_mut()),
            QfStatus::NullArgument,
            "qf_initialize: handle is NULL",
        );
        std::thread::spawn(|| {
            assert_eq!(last_error(), "", "a new thread starts without an error");
            expect(
                qf_step(null_mut(), 0.0, 1.0),
                QfStatus::NullArgument,
                "qf_step",
            );
        })
        .join()
        .unwrap();
        assert!(
            last_error().starts_with("qf_initialize"),
            "{}",
            last_error()
        );
    }
}

#[test]
fn introspection_matches_the_registry() {
    unsafe {
        let mut n = 0;
        assert_eq!(qf_model_count(&mut n), QfStatus::Ok);
        assert_eq!(n, MODELS.len());
        for (i, m) in MODELS.iter().enumerate() {
            let mut id: *const c_char = null();
            assert_eq!(qf_model_identifier(i, &mut id), QfStatus::Ok);
            assert_eq!(CStr::from_ptr(id).to_str().unwrap(), m.identifier);
            let h = new(m.identifier);
            let mut nv = 0;
            assert_eq!(qf_variable_count(h, &mut nv), QfStatus::Ok);
            assert_eq!(nv, m.variables().len());
            for (j, v) in m.variables().iter().enumerate() {
                let mut info = std::mem::zeroed::<QfVariableInfo>();
                assert_eq!(qf_variable_info(h, j, &mut info), QfStatus::Ok);
                assert_eq!(CStr::from_ptr(info.name).to_str().unwrap(), v.name);
                assert_eq!(
                    CStr::from_ptr(info.unit).to_str().unwrap(),
                    v.unit.unwrap_or("")
                );
                assert_eq!(info.value_reference, v.vr);
                let mut vr = u32::MAX;
                assert_eq!(qf_value_reference(h, info.name, &mut vr), QfStatus::Ok);
                assert_eq!(vr, v.vr);
            }
            let mut info = std::mem::zeroed::<QfVariableInfo>();
            expect(
                qf_variable_info(h, nv, &mut info),
                QfStatus::NotFound,
                "out of range",
            );
            qf_free(h);
        }
        let mut id: *const c_char = null();
        expect(
            qf_model_identifier(n, &mut id),
            QfStatus::NotFound,
            "model index",
        );
        assert!(!CStr::from_ptr(qf_version()).to_bytes().is_empty());
    }
}

/// A reset handle reproduces a run to the bit, with the same sequence as the closed loop.
#[test]
fn reset_reproduces_a_run() {
    unsafe {
        let p = new("QuadrotorPlant");
        let names = ["x", "z", "phi", "dz"];
        let vrs: Vec<u32> = names
            .iter()
            .map(|n| {
                let mut vr = 0;
                qf_value_reference(p, c(n).as_ptr(), &mut vr);
                vr
            })
            .collect();
        let run = |p: *mut QfModel| {
            assert_eq!(qf_initialize(p), QfStatus::Ok);
            assert_eq!(set_real(p, "U1", 21.0), QfStatus::Ok);
            assert_eq!(set_real(p, "U_phi", 0.01), QfStatus::Ok);
            for k in 0..200 {
                assert_eq!(
                    qf_step(p, k as f64 * 1e-3, 1e-3),
                    QfStatus::Ok,
                    "{}",
                    last_error()
                );
            }
            let mut out = [0.0; 4];
            assert_eq!(
                qf_get_reals(p, vrs.as_ptr(), 4, out.as_mut_ptr()),
                QfStatus::Ok
            );
            out.map(f64::to_bits)
        };
        let first = run(p);
        assert_eq!(qf_reset(p), QfStatus::Ok);
        assert_eq!(get_real(p, "z"), 0.0);
        assert_eq!(run(p), first);
        qf_free(p);
    }
}
