//! In-process tests of the C entry points on the real models (QuadrotorPlant, PPASMC, ASMC,
//! APID, HelixReference): non-physical parameters, non-finite inputs, a plant leaving its sane
//! region, wrong GUIDs, and, for the closed loop plant + controller + helix wired here through
//! the C functions, interleaved instances, `fmi2Reset`, FMU state rollback and serialization,
//! all compared to the bit. The harness is `tests/common/mod.rs`.
#![cfg(target_arch = "x86_64")]

mod common;

use std::ffi::{c_char, CString};
use std::ptr::null_mut;

use common::*;
use quadfmu::core::ppasmc::observer::MAX_NODES;
use quadfmu::core::scenario::{run_default, Outcome, Scenario};
use quadfmu::core::ControllerKind;
use quadfmu::fmi::types::*;
use quadfmu::model::models::PRODUCTS as MODELS;
use quadfmu::model::{Causality, VarType};

const PLANT: &str = "QuadrotorPlant";
const HELIX: &str = "HelixReference";
/// Every controller FMU: the sampled defaults and the direct-feedthrough `_paper` variants.
fn controllers() -> impl Iterator<Item = &'static str> {
    quadfmu::model::models::controllers().map(|m| m.identifier)
}
/// Every product model.
fn real_models() -> impl Iterator<Item = &'static str> {
    MODELS.iter().map(|m| m.identifier)
}

const STATES: [&str; 12] = [
    "x", "y", "z", "phi", "theta", "psi", "dx", "dy", "dz", "dphi", "dtheta", "dpsi",
];
const REFERENCE: [&str; 12] = [
    "x_d", "y_d", "z_d", "psi_d", "dx_d", "dy_d", "dz_d", "dpsi_d", "ddx_d", "ddy_d", "ddz_d",
    "ddpsi_d",
];
const COMMANDS: [&str; 4] = ["U1", "U_phi", "U_theta", "U_psi"];
const H: f64 = 1e-3;

// ------------------------------------------------------------------ helpers

/// Instantiates `model`, sets `params` in initialization mode and exits it, returning the
/// status of `fmi2ExitInitializationMode`.
fn init_with(model: &str, params: &[(&str, f64)]) -> (Fmu, fmi2Status) {
    let f = Fmu::of(model, "a");
    f.enter_init();
    for (n, v) in params {
        assert_eq!(
            f.set_named(n, *v),
            fmi2OK,
            "{model}.{n} = {v}: {:?}",
            f.msgs()
        );
    }
    let s = f.exit_init();
    (f, s)
}

/// Asserts that exiting initialization with `params` fails with `text` logged, and that the
/// instance is then in the error state.
fn expect_init_error(model: &str, params: &[(&str, f64)], text: &str) {
    let (f, s) = init_with(model, params);
    assert_eq!(s, fmi2Error, "{model} {params:?}");
    f.expect(
        fmi2Error,
        &format!("fmi2ExitInitializationMode: {model}: {text}"),
    );
    assert_eq!(f.step(0.0, H), fmi2Error);
    f.expect(
        fmi2Error,
        "fmi2DoStep: illegal call sequence in state error",
    );
}

/// The same with Integer parameters.
fn expect_init_error_int(model: &str, params: &[(&str, i32)], text: &str) {
    let f = Fmu::of(model, "a");
    f.enter_init();
    for (n, v) in params {
        assert_eq!(f.set_named_int(n, *v), fmi2OK, "{model}.{n} = {v}");
    }
    assert_eq!(f.exit_init(), fmi2Error, "{model} {params:?}");
    f.expect(
        fmi2Error,
        &format!("fmi2ExitInitializationMode: {model}: {text}"),
    );
}

/// The closed loop of src/core/scenario.rs wired through the C functions: at each t_k read
/// the plant state and the reference, set them on the controller, read its commands, set
/// them on the plant, then step plant, controller and reference over h.
struct Loop {
    plant: Fmu,
    ctl: Fmu,
    reference: Fmu,
    vr_state: Vec<u32>,
    vr_ref: Vec<u32>,
    vr_ctl_in: Vec<u32>,
    vr_ctl_out: Vec<u32>,
    vr_plant_in: Vec<u32>,
    /// Steps taken.
    k: usize,
}

/// What one closed-loop step saw, as bits: plant state, reference, every controller output.
type Sample = Vec<u64>;

impl Loop {
    fn new(controller: &str, tag: &str) -> Loop {
        Loop::with(controller, tag, &[], &[])
    }

    /// A loop whose plant and controller get the Real parameters `plant` and `ctl` (by name).
    fn with(controller: &str, tag: &str, plant: &[(&str, f64)], ctl: &[(&str, f64)]) -> Loop {
        let l = Loop::instantiate(controller, tag);
        l.initialize(plant, ctl);
        l
    }

    fn instantiate(controller: &str, tag: &str) -> Loop {
        let plant = Fmu::of(PLANT, &format!("plant-{tag}"));
        let ctl = Fmu::of(controller, &format!("ctl-{tag}"));
        let reference = Fmu::of(HELIX, &format!("ref-{tag}"));
        let mut inputs = STATES.to_vec();
        inputs.extend(REFERENCE);
        Loop {
            vr_state: plant.vrs(&STATES),
            vr_ref: reference.vrs(&REFERENCE),
            vr_ctl_in: ctl.vrs(&inputs),
            vr_ctl_out: ctl.vrs(&COMMANDS),
            vr_plant_in: plant.vrs(&COMMANDS),
            plant,
            ctl,
            reference,
            k: 0,
        }
    }

    fn fmus(&self) -> [&Fmu; 3] {
        [&self.plant, &self.ctl, &self.reference]
    }

    fn initialize(&self, plant: &[(&str, f64)], ctl: &[(&str, f64)]) {
        for f in self.fmus() {
            f.enter_init();
        }
        for (n, v) in plant {
            assert_eq!(self.plant.set_named(n, *v), fmi2OK);
        }
        for (n, v) in ctl {
            assert_eq!(self.ctl.set_named(n, *v), fmi2OK);
        }
        for f in self.fmus() {
            assert_eq!(f.exit_init(), fmi2OK, "{:?}", f.msgs());
        }
    }

    /// t_k, accumulated as `t_{k-1} + H` like the FMUs' own time and the native run.
    fn t(&self) -> f64 {
        (0..self.k).fold(0.0, |t, _| t + H)
    }

    /// One communication step; the sample seen at t_k. Every call must return fmi2OK, or
    /// fmi2Warning with its message logged.
    fn step(&mut self) -> Sample {
        let (sample, status) = self.step_status();
        for (f, s) in self.fmus().into_iter().zip(status) {
            assert!(s == fmi2OK || s == fmi2Warning, "{s}: {:?}", f.msgs());
            if s == fmi2Warning {
                assert_eq!(f.last().status, fmi2Warning, "a warning is logged");
            }
        }
        sample
    }

    /// One communication step: the sample seen at t_k and the statuses of the plant's,
    /// the controller's and the reference's fmi2DoStep.
    fn step_status(&mut self) -> (Sample, [fmi2Status; 3]) {
        let t = self.t();
        let (s, x) = self.plant.get_reals(&self.vr_state);
        assert_eq!(s, fmi2OK);
        let (s, r) = self.reference.get_reals(&self.vr_ref);
        assert_eq!(s, fmi2OK);
        let mut xr = x.clone();
        xr.extend(&r);
        assert_eq!(self.ctl.set_reals(&self.vr_ctl_in, &xr), fmi2OK);
        let (s, u) = self.ctl.get_reals(&self.vr_ctl_out);
        assert_eq!(s, fmi2OK);
        assert_eq!(self.plant.set_reals(&self.vr_plant_in, &u), fmi2OK);
        let mut sample: Sample = xr.iter().map(|v| v.to_bits()).collect();
        sample.extend(self.ctl.real_output_bits());
        let status = self.fmus().map(|f| f.step(t, H));
        self.k += 1;
        (sample, status)
    }

    /// Steps until t = `until` (in steps of H), returning every sample.
    fn run_to(&mut self, until: f64) -> Vec<Sample> {
        let n = (until / H).round() as usize;
        (self.k..n).map(|_| self.step()).collect()
    }

    fn reset(&mut self) {
        for f in self.fmus() {
            assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
        }
        self.k = 0;
    }

    /// Every FMU's state, saved.
    fn save(&self) -> [fmi2FMUstate; 3] {
        self.fmus().map(|f| {
            let mut s: fmi2FMUstate = null_mut();
            assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut s) }, fmi2OK);
            s
        })
    }

    fn restore(&mut self, states: &[fmi2FMUstate; 3], k: usize) {
        for (f, s) in self.fmus().iter().zip(states) {
            assert_eq!(unsafe { fmi2SetFMUstate(f.c, *s) }, fmi2OK);
        }
        self.k = k;
    }

    fn free(&self, mut states: [fmi2FMUstate; 3]) {
        for (f, s) in self.fmus().iter().zip(states.iter_mut()) {
            assert_eq!(unsafe { fmi2FreeFMUstate(f.c, s) }, fmi2OK);
        }
    }

    /// Every FMU's state, serialized.
    fn serialize(&self) -> [Vec<c_char>; 3] {
        self.fmus().map(serialize)
    }

    /// Deserializes `blobs` into this (just instantiated) loop and resumes at step `k`.
    fn deserialize(&mut self, blobs: &[Vec<c_char>; 3], k: usize) {
        for (f, b) in self.fmus().iter().zip(blobs) {
            unsafe {
                let mut s: fmi2FMUstate = null_mut();
                assert_eq!(
                    fmi2DeSerializeFMUstate(f.c, b.as_ptr(), b.len(), &mut s),
                    fmi2OK,
                    "{:?}",
                    f.msgs()
                );
                assert_eq!(fmi2SetFMUstate(f.c, s), fmi2OK);
                assert_eq!(fmi2FreeFMUstate(f.c, &mut s), fmi2OK);
            }
        }
        self.k = k;
    }
}

/// The current state of `f`, serialized.
fn serialize(f: &Fmu) -> Vec<c_char> {
    unsafe {
        let mut s: fmi2FMUstate = null_mut();
        let mut size = 0usize;
        assert_eq!(fmi2GetFMUstate(f.c, &mut s), fmi2OK);
        assert_eq!(fmi2SerializedFMUstateSize(f.c, s, &mut size), fmi2OK);
        let mut buf = vec![0 as c_char; size];
        assert_eq!(
            fmi2SerializeFMUstate(f.c, s, buf.as_mut_ptr(), size),
            fmi2OK
        );
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), fmi2OK);
        buf
    }
}

/// The first sample index at which two traces differ (None: identical to the bit).
fn first_difference(a: &[Sample], b: &[Sample]) -> Option<usize> {
    assert_eq!(a.len(), b.len(), "trace lengths");
    a.iter().zip(b).position(|(x, y)| x != y)
}

fn assert_identical(a: &[Sample], b: &[Sample], what: &str) {
    if let Some(k) = first_difference(a, b) {
        panic!(
            "{what}: traces differ first at sample {k} (t = {} s)",
            k as f64 * H
        );
    }
}

// ------------------------------------------------------------------ plant parameters

#[test]
fn plant_zero_mass_fails_exit_initialization() {
    expect_init_error(
        PLANT,
        &[("m", 0.0)],
        "invalid parameter m: must be > 0, got 0",
    );
}

#[test]
fn plant_negative_mass_fails_exit_initialization() {
    expect_init_error(
        PLANT,
        &[("m", -2.0)],
        "invalid parameter m: must be > 0, got -2",
    );
}

#[test]
fn plant_zero_inertia_fails_exit_initialization() {
    expect_init_error(
        PLANT,
        &[("I_x", 0.0)],
        "invalid parameter I_x: must be > 0, got 0",
    );
}

#[test]
fn plant_negative_inertia_fails_exit_initialization() {
    expect_init_error(
        PLANT,
        &[("I_z", -0.004)],
        "invalid parameter I_z: must be > 0, got -0.004",
    );
}

#[test]
fn plant_thrust_limits_inverted_fail_exit_initialization() {
    expect_init_error(
        PLANT,
        &[("U1_min", 30.0), ("U1_max", 20.0)],
        "invalid parameter U1: lower limit 30 must be below upper limit 20",
    );
}

#[test]
fn plant_equal_torque_limits_fail_exit_initialization() {
    expect_init_error(
        PLANT,
        &[("U_psi_min", 1.0), ("U_psi_max", 1.0)],
        "invalid parameter U_psi: lower limit 1 must be below upper limit 1",
    );
}

#[test]
fn plant_zero_max_substep_fails_exit_initialization() {
    expect_init_error(
        PLANT,
        &[("max_substep", 0.0)],
        "invalid parameter max_substep: must be > 0, got 0",
    );
}

#[test]
fn plant_nan_initial_state_is_refused_at_set() {
    let f = Fmu::of(PLANT, "a");
    f.enter_init();
    assert_eq!(f.set_named("dz_0", f64::NAN), fmi2Error);
    f.expect(
        fmi2Error,
        &format!(
            "fmi2SetReal: dz_0 (vr {}): value NaN is not finite; nothing was set",
            f.vr("dz_0")
        ),
    );
    assert_eq!(f.get_real(f.vr("dz_0")), 0.0);
    assert_eq!(f.exit_init(), fmi2OK, "the refused set changed nothing");
}

// ------------------------------------------------------------------ controller parameters

#[test]
fn ppasmc_rho_0_equal_to_rho_inf_fails_exit_initialization() {
    expect_init_error(
        "PPASMC",
        &[("rho_inf_z", 0.05), ("rho_0_z", 0.05)],
        "invalid parameter rho_0_z: must exceed rho_inf_z = 0.05 (eq. (8)), got 0.05",
    );
}

#[test]
fn ppasmc_rho_0_below_rho_inf_fails_exit_initialization() {
    expect_init_error(
        "PPASMC",
        &[("rho_0_psi", 0.01), ("rho_inf_psi", 0.02)],
        "invalid parameter rho_0_psi: must exceed rho_inf_psi = 0.02 (eq. (8)), got 0.01",
    );
}

#[test]
fn ppasmc_zero_rho_inf_fails_exit_initialization() {
    expect_init_error(
        "PPASMC",
        &[("rho_inf_x", 0.0)],
        "invalid parameter rho_inf_x: must be > 0, got 0",
    );
}

#[test]
fn ppasmc_even_p_fails_exit_initialization() {
    expect_init_error_int(
        "PPASMC",
        &[("p", 6), ("q", 7)],
        "invalid parameter p/q: p, q must be coprime odd integers with 1/2 < p/q < 1, got 6/7",
    );
}

/// Asserts that setting the Integer parameter `name` to `v` is refused with `text`, leaves the
/// value unchanged, and that initialization then succeeds.
fn expect_set_int_refused(model: &str, name: &str, v: i32, text: &str) {
    let f = Fmu::of(model, "a");
    f.enter_init();
    let before = f.get_int(f.vr(name));
    assert_eq!(f.set_named_int(name, v), fmi2Error, "{model}.{name} = {v}");
    f.expect(
        fmi2Error,
        &format!(
            "fmi2SetInteger: {name} (vr {}): {text}; nothing was set",
            f.vr(name)
        ),
    );
    assert_eq!(
        f.get_int(f.vr(name)),
        before,
        "{name}: the bad value is not stored"
    );
    assert_eq!(f.exit_init(), fmi2OK, "{:?}", f.msgs());
}

#[test]
fn ppasmc_negative_p_is_refused_naming_the_value() {
    expect_set_int_refused("PPASMC", "p", -5, "must be in 1..=2147483647, got -5");
}

#[test]
fn ppasmc_negative_rbf_nodes_is_refused_naming_the_value() {
    let range = format!("must be in 1..={MAX_NODES}, got -1");
    expect_set_int_refused("PPASMC", "rbf_nodes", -1, &range);
}

#[test]
fn ppasmc_even_q_fails_exit_initialization() {
    expect_init_error_int(
        "PPASMC",
        &[("p", 5), ("q", 8)],
        "invalid parameter p/q: p, q must be coprime odd integers with 1/2 < p/q < 1, got 5/8",
    );
}

#[test]
fn ppasmc_p_over_q_not_below_one_fails_exit_initialization() {
    expect_init_error_int(
        "PPASMC",
        &[("p", 9), ("q", 7)],
        "invalid parameter p/q: p, q must be coprime odd integers with 1/2 < p/q < 1, got 9/7",
    );
}

#[test]
fn ppasmc_rbf_nodes_outside_the_range_are_refused() {
    for n in [0, MAX_NODES as i32 + 1] {
        let range = format!("must be in 1..={MAX_NODES}, got {n}");
        expect_set_int_refused("PPASMC", "rbf_nodes", n, &range);
    }
}

#[test]
fn ppasmc_option_out_of_range_is_refused_with_its_choices() {
    for (name, v, choices) in [
        ("chi_form", 2, "0 printed, 1 continuous"),
        ("rbf_input", -1, "0 tracking_error, 1 transformed_error"),
        ("compensation_denominator", 5, "0 printed, 1 symmetric"),
        (
            "anti_windup_input",
            2,
            "0 eq3_measured_attitude, 1 thrust_saturation_only",
        ),
        ("attitude_derivatives", 7, "0 command_filter, 1 zero"),
    ] {
        let text = format!("must be one of {choices}, got {v}");
        expect_set_int_refused("PPASMC", name, v, &text);
    }
}

#[test]
fn baseline_option_out_of_range_is_refused() {
    for model in ["ASMC", "APID"] {
        let text = "must be one of 0 command_filter, 1 zero, got 2";
        expect_set_int_refused(model, "attitude_derivatives", 2, text);
    }
}

#[test]
fn option_out_of_range_then_corrected_is_accepted() {
    let f = Fmu::of("PPASMC", "a");
    f.enter_init();
    assert_eq!(f.set_named_int("chi_form", 9), fmi2Error);
    assert_eq!(f.set_named_int("chi_form", 0), fmi2OK);
    assert_eq!(f.exit_init(), fmi2OK, "{:?}", f.msgs());
    assert_eq!(f.get_int(f.vr("chi_form")), 0);
}

#[test]
fn controller_zero_mass_fails_exit_initialization() {
    for model in controllers() {
        expect_init_error(
            model,
            &[("m", 0.0)],
            "invalid parameter m: must be > 0, got 0",
        );
    }
}

#[test]
fn controller_thrust_limits_inverted_fail_exit_initialization() {
    for model in controllers() {
        expect_init_error(
            model,
            &[("U1_min", 20.0), ("U1_max", -20.0)],
            "invalid parameter U1: lower limit 20 must be below upper limit -20",
        );
    }
}

#[test]
fn controller_uz_min_fraction_outside_unit_interval_fails() {
    for model in controllers() {
        expect_init_error(
            model,
            &[("uz_min_fraction", 1.0)],
            "invalid parameter uz_min_fraction: must lie in (0, 1), got 1",
        );
    }
}

#[test]
fn baseline_nonpositive_pole_fails_exit_initialization() {
    for model in ["ASMC", "APID"] {
        expect_init_error(
            model,
            &[("omega_position", 0.0)],
            "invalid parameter omega_position: must be > 0, got 0",
        );
    }
}

#[test]
fn outputs_before_initialization_with_bad_parameters_are_zero_not_nan() {
    let f = Fmu::of("PPASMC", "a");
    f.enter_init();
    assert_eq!(f.set_named("m", -1.0), fmi2OK);
    let (s, u) = f.get_reals(&f.vrs(&COMMANDS));
    assert_eq!(s, fmi2OK);
    assert_eq!(u, vec![0.0; 4]);
    assert!(f.msgs().is_empty());
}

// ------------------------------------------------------------------ reference parameters

#[test]
fn helix_nan_parameter_is_refused_at_set() {
    let f = Fmu::of(HELIX, "a");
    f.enter_init();
    for name in ["amp_x", "omega", "climb_rate", "z_offset", "psi_d_value"] {
        assert_eq!(f.set_named(name, f64::NAN), fmi2Error);
        f.expect(fmi2Error, &format!("fmi2SetReal: {name} (vr "));
        f.expect(fmi2Error, "value NaN is not finite; nothing was set");
    }
    assert_eq!(f.set_named("omega", f64::INFINITY), fmi2Error);
    f.expect(fmi2Error, "value inf is not finite");
    assert_eq!(f.exit_init(), fmi2OK);
    assert_eq!(f.get_real(f.vr("omega")), 1.0, "unchanged");
}

// ------------------------------------------------------------------ fixed parameters, inputs

#[test]
fn fixed_parameter_after_init_is_refused_on_every_real_model() {
    for (model, name) in [
        (PLANT, "m"),
        (PLANT, "U1_max"),
        ("PPASMC", "k_xi"),
        ("ASMC", "gamma"),
        ("APID", "sigma"),
        (HELIX, "omega"),
    ] {
        let (f, s) = init_with(model, &[]);
        assert_eq!(s, fmi2OK);
        let vr = f.vr(name);
        let old = f.get_real(vr);
        assert_eq!(f.set_real(vr, old * 2.0 + 1.0), fmi2Error, "{model}.{name}");
        f.expect(
            fmi2Error,
            &format!(
                "fmi2SetReal: {name} (vr {vr}) is a fixed parameter and cannot be set after \
                 initialization"
            ),
        );
        assert_eq!(f.get_real(vr).to_bits(), old.to_bits());
        assert_eq!(f.step(0.0, H), fmi2OK, "the instance goes on");
    }
}

#[test]
fn fixed_integer_parameter_after_init_is_refused() {
    let (f, s) = init_with("PPASMC", &[]);
    assert_eq!(s, fmi2OK);
    assert_eq!(f.set_named_int("rbf_nodes", 3), fmi2Error);
    f.expect(fmi2Error, "rbf_nodes (vr");
    f.expect(fmi2Error, "is a fixed parameter and cannot be set");
    assert_eq!(f.get_int(f.vr("rbf_nodes")), 5);
}

#[test]
fn non_finite_plant_input_is_refused_at_set() {
    let (f, _) = init_with(PLANT, &[]);
    let vrs = f.vrs(&COMMANDS);
    assert_eq!(f.set_reals(&vrs, &[19.6, 0.0, 0.0, 0.0]), fmi2OK);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(f.set_reals(&vrs, &[1.0, 0.0, bad, 0.0]), fmi2Error);
        f.expect(
            fmi2Error,
            &format!(
                "fmi2SetReal: U_theta (vr {}): value {bad} is not finite; nothing was set",
                f.vr("U_theta")
            ),
        );
    }
    let (_, u) = f.get_reals(&vrs);
    assert_eq!(u, vec![19.6, 0.0, 0.0, 0.0], "all or nothing: U1 kept too");
    assert_eq!(f.step(0.0, H), fmi2OK);
}

#[test]
fn non_finite_controller_input_is_refused_at_set() {
    for model in controllers() {
        let (f, _) = init_with(model, &[]);
        let before = f.real_output_bits();
        assert_eq!(f.set_named("dpsi", f64::NAN), fmi2Error);
        f.expect(
            fmi2Error,
            &format!(
                "fmi2SetReal: dpsi (vr {}): value NaN is not finite",
                f.vr("dpsi")
            ),
        );
        assert_eq!(f.set_named("ddz_d", f64::NEG_INFINITY), fmi2Error);
        f.expect(
            fmi2Error,
            &format!("ddz_d (vr {}): value -inf is not finite", f.vr("ddz_d")),
        );
        assert_eq!(f.real_output_bits(), before, "{model}: outputs unchanged");
        assert_eq!(f.step(0.0, H), fmi2OK);
    }
}

// ------------------------------------------------------------------ plant leaving the sane region

/// The value references of every Real output of `f`'s model.
fn real_outputs(f: &Fmu) -> Vec<u32> {
    f.entry
        .variables()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect()
}

/// After the plant refused a step: fmi2Error was returned, the instance is in the error
/// state, every output read still returns fmi2OK only with finite values, and stepping is
/// refused.
fn assert_stopped_cleanly(f: &Fmu, t: f64) {
    let (s, v) = f.get_reals(&real_outputs(f));
    assert!(
        s != fmi2OK || v.iter().all(|x| x.is_finite()),
        "fmi2OK with a non-finite output: {v:?}"
    );
    assert_eq!(s, fmi2OK, "outputs stay readable in the error state");
    assert_eq!(f.step(t, H), fmi2Error);
    f.expect(
        fmi2Error,
        "fmi2DoStep: illegal call sequence in state error",
    );
    assert_eq!(f.set_named("U1", 0.0), fmi2Error);
    f.expect(
        fmi2Error,
        "fmi2SetReal: illegal call sequence in state error",
    );
}

#[test]
fn plant_leaving_sane_region_by_velocity_stops_with_error() {
    let f = Fmu::of(PLANT, "a");
    f.enter_init();
    assert_eq!(f.set_named("dx_0", 9.9e5), fmi2OK);
    let off = f.vr("disturbance_enabled");
    assert_eq!(unsafe { fmi2SetBoolean(f.c, &off, 1, &fmi2False) }, fmi2OK);
    assert_eq!(f.exit_init(), fmi2OK);
    assert_eq!(f.step(0.0, 0.5), fmi2OK, "x = 4.95e5 m is still sane");
    assert_eq!(f.step(0.5, 2.0), fmi2Error);
    f.expect(
        fmi2Error,
        "fmi2DoStep: QuadrotorPlant at t = 0.5: vehicle state left the sane region at t = 2.5000 s",
    );
    let x = f.get_real(f.vr("x"));
    assert!(
        (x - 0.5 * 9.9e5).abs() < 1e-3,
        "state before the step kept: x = {x}"
    );
    assert_stopped_cleanly(&f, 0.5);
}

#[test]
fn plant_with_huge_thrust_limit_stops_with_error() {
    let (f, s) = init_with(PLANT, &[("U1_max", 1e12)]);
    assert_eq!(s, fmi2OK);
    assert_eq!(f.set_named("U1", 1e12), fmi2OK);
    let mut t = 0.0;
    let mut status = fmi2OK;
    for _ in 0..100 {
        status = f.step(t, H);
        if status != fmi2OK {
            break;
        }
        let (s, v) = f.get_reals(&real_outputs(&f));
        assert_eq!(s, fmi2OK);
        assert!(v.iter().all(|x| x.is_finite()), "t = {t}: {v:?}");
        t += H;
    }
    assert_eq!(
        status, fmi2Error,
        "5e11 m/s2 leaves the sane region within 0.1 s"
    );
    f.expect(fmi2Error, "vehicle state left the sane region");
    assert_stopped_cleanly(&f, t);
}

#[test]
fn plant_stopped_by_sane_region_can_be_reset() {
    let (f, _) = init_with(PLANT, &[("dz_0", 2e6)]);
    assert_eq!(f.step(0.0, H), fmi2Error);
    f.expect(fmi2Error, "vehicle state left the sane region");
    assert_eq!(unsafe { fmi2Reset(f.c) }, fmi2OK);
    f.init();
    assert_eq!(f.get_real(f.vr("dz")), 0.0, "back at the start values");
    assert_eq!(f.step(0.0, H), fmi2OK);
}

#[test]
fn fmu_state_saved_before_plant_error_resumes_stepping() {
    let (f, _) = init_with(PLANT, &[("U1_max", 1e12)]);
    assert_eq!(f.set_named("U1", 1e12), fmi2OK);
    let mut s: fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut s), fmi2OK);
        assert_eq!(f.step(0.0, 1.0), fmi2Error);
        assert_eq!(fmi2SetFMUstate(f.c, s), fmi2OK);
        assert_eq!(f.set_named("U1", 19.6), fmi2OK);
        assert_eq!(f.step(0.0, H), fmi2OK, "rolled back out of the error state");
        assert_eq!(fmi2FreeFMUstate(f.c, &mut s), fmi2OK);
    }
}

// ------------------------------------------------------------------ life cycle

#[test]
fn do_step_after_terminate_is_illegal_on_every_real_model() {
    for model in real_models() {
        let (f, _) = init_with(model, &[]);
        assert_eq!(f.step(0.0, H), fmi2OK, "{model}");
        assert_eq!(unsafe { fmi2Terminate(f.c) }, fmi2OK);
        assert_eq!(f.step(H, H), fmi2Error);
        f.expect(
            fmi2Error,
            "fmi2DoStep: illegal call sequence in state terminated",
        );
        let vr = f.entry.variables()[0].vr;
        let mut v = 0.0;
        assert_eq!(unsafe { fmi2GetReal(f.c, &vr, 1, &mut v) }, fmi2OK);
    }
}

#[test]
fn do_step_before_exit_initialization_is_illegal_on_every_real_model() {
    for model in real_models() {
        let f = Fmu::of(model, "a");
        f.enter_init();
        assert_eq!(f.step(0.0, H), fmi2Error);
        f.expect(
            fmi2Error,
            "fmi2DoStep: illegal call sequence in state initializationMode",
        );
    }
}

// ------------------------------------------------------------------ GUIDs

#[test]
fn guid_selects_the_model_not_the_instance_name() {
    // PPASMC's GUID under the plant's name: a PPASMC instance named "QuadrotorPlant".
    let f = Fmu::of("PPASMC", PLANT);
    f.enter_init();
    assert_eq!(f.exit_init(), fmi2OK);
    let last = entry("PPASMC").variables().len() as u32 - 1;
    assert!(
        last >= entry(PLANT).variables().len() as u32,
        "a vr the plant does not have"
    );
    let mut v = 0i32;
    assert_eq!(unsafe { fmi2GetInteger(f.c, &last, 1, &mut v) }, fmi2OK);
    let rho = f.get_real(f.vr("rho_0_x"));
    assert!(rho > 0.0, "PPASMC's table applies: rho_0_x = {rho}");
    assert_eq!(f.step(0.0, H), fmi2OK);
    assert!(f.msgs().is_empty());
}

#[test]
fn guid_of_nothing_is_refused_with_null() {
    for g in [
        "{ffffffff-ffff-ffff-ffff-ffffffffffff}".to_string(),
        String::new(),
        "QuadrotorPlant".to_string(),
        entry(PLANT)
            .guid()
            .trim_matches(|c| c == '{' || c == '}')
            .to_string(),
        entry(PLANT).guid().to_uppercase().replace('{', "{ "),
    ] {
        let cg = CString::new(g.clone()).unwrap();
        let (log, _funcs, c) = try_instantiate(PLANT, fmi2CoSimulation, &cg, false);
        assert!(c.is_null(), "GUID {g:?} accepted");
        let m = log.0.lock().unwrap()[0].clone();
        assert_eq!(m.status, fmi2Error);
        assert!(
            m.text
                .contains(&format!("fmi2Instantiate: unknown GUID {g}:")),
            "{}",
            m.text
        );
        for model in MODELS {
            assert!(m.text.contains(model.guid()), "lists {}", model.identifier);
        }
    }
}

#[test]
fn guid_with_one_character_changed_is_refused() {
    for model in real_models() {
        let mut g = entry(model).guid().as_bytes().to_vec();
        let i = g.len() / 2;
        g[i] = if g[i] == b'0' { b'1' } else { b'0' };
        let cg = CString::new(g).unwrap();
        let (_log, _funcs, c) = try_instantiate("a", fmi2CoSimulation, &cg, false);
        assert!(c.is_null(), "{model}");
    }
}

// ------------------------------------------------------------------ closed loop

/// The FMU loop with the direct-feedthrough `_paper` controllers against the native run of
/// src/core/scenario.rs: both accumulate time as t_(k-1) + h and run the same code in the same
/// order, so they agree to the bit.
#[test]
fn closed_loop_through_c_functions_matches_native_run() {
    for (name, kind) in [
        ("PPASMC_paper", ControllerKind::Ppasmc),
        ("ASMC_paper", ControllerKind::Asmc),
        ("APID_paper", ControllerKind::Apid),
    ] {
        let mut scn = Scenario::comparison();
        scn.duration = 1.0;
        let native = run_default(&scn, kind).unwrap();
        assert_eq!(native.outcome, Outcome::Completed);
        let mut l = Loop::new(name, "a");
        let fmu = l.run_to(1.0);
        assert_eq!(fmu.len(), native.trace.t.len());
        for (k, smp) in fmu.iter().enumerate() {
            let (x, r) = (&native.trace.state[k], &native.trace.reference[k]);
            let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            let t = native.trace.t[k];
            assert_eq!(
                smp[..12],
                bits(&x.to_array()),
                "{name}: states at t = {t} s"
            );
            let r = [
                r.pos.x, r.pos.y, r.pos.z, r.psi[0], r.vel.x, r.vel.y, r.vel.z, r.psi[1], r.acc.x,
                r.acc.y, r.acc.z, r.psi[2],
            ];
            assert_eq!(smp[12..24], bits(&r), "{name}: reference at t = {t} s");
        }
    }
}

/// Two loops with different initial states; sequentially, then interleaved step by step.
fn interleaved_equals_sequential(controller: &str) {
    let plant_b = [("x_0", 0.3), ("psi_0", 0.1)];
    let until = 1.0;
    let seq_a = Loop::new(controller, "a").run_to(until);
    let seq_b = Loop::with(controller, "b", &plant_b, &[]).run_to(until);
    let mut a = Loop::new(controller, "a");
    let mut b = Loop::with(controller, "b", &plant_b, &[]);
    let (mut int_a, mut int_b) = (vec![], vec![]);
    while a.t() < until - H / 2.0 {
        int_a.push(a.step());
        int_b.push(b.step());
    }
    assert_ne!(seq_a, seq_b, "the two loops really differ");
    assert_identical(&int_a, &seq_a, &format!("{controller} loop a"));
    assert_identical(&int_b, &seq_b, &format!("{controller} loop b"));
}

#[test]
fn two_ppasmc_loops_interleaved_equal_sequential() {
    interleaved_equals_sequential("PPASMC");
}

#[test]
fn two_asmc_loops_interleaved_equal_sequential() {
    interleaved_equals_sequential("ASMC");
}

#[test]
fn two_apid_loops_interleaved_equal_sequential() {
    interleaved_equals_sequential("APID");
}

#[test]
fn two_instances_of_each_real_model_interleaved_equal_sequential() {
    // Each model alone, driven by the same open-loop input sequence in two instances with
    // different inputs; outputs compared at every step.
    for model in real_models() {
        let f = Fmu::of(model, "probe");
        let inputs: Vec<u32> = f
            .entry
            .variables()
            .iter()
            .filter(|v| v.causality == Causality::Input)
            .map(|v| v.vr)
            .collect();
        drop(f);
        let drive = |f: &Fmu, k: usize, scale: f64| {
            let v: Vec<f64> = (0..inputs.len())
                .map(|i| scale * ((k as f64 * 0.01 + i as f64).sin() * 0.1 + 0.05 * i as f64))
                .collect();
            assert_eq!(f.set_reals(&inputs, &v), fmi2OK);
        };
        let n = 300;
        let run = |scale: f64| -> Vec<Vec<u64>> {
            let (f, _) = init_with(model, &[]);
            (0..n)
                .map(|k| {
                    drive(&f, k, scale);
                    let out = f.real_output_bits();
                    let s = f.step(k as f64 * H, H);
                    assert!(s == fmi2OK || s == fmi2Warning, "{:?}", f.msgs());
                    out
                })
                .collect()
        };
        let (seq_a, seq_b) = (run(1.0), run(-0.5));
        let (a, _) = init_with(model, &[]);
        let (b, _) = init_with(model, &[]);
        for k in 0..n {
            drive(&a, k, 1.0);
            drive(&b, k, -0.5);
            assert_eq!(a.real_output_bits(), seq_a[k], "{model} a at step {k}");
            assert_eq!(b.real_output_bits(), seq_b[k], "{model} b at step {k}");
            for f in [&a, &b] {
                let s = f.step(k as f64 * H, H);
                assert!(s == fmi2OK || s == fmi2Warning, "{:?}", f.msgs());
            }
        }
    }
}

#[test]
fn reset_reproduces_the_first_closed_loop_run_bit_exactly() {
    for controller in controllers() {
        let mut l = Loop::new(controller, "a");
        let first = l.run_to(1.0);
        l.reset();
        l.initialize(&[], &[]);
        let second = l.run_to(1.0);
        assert_identical(&second, &first, &format!("{controller} after fmi2Reset"));
    }
}

#[test]
fn reset_after_other_parameters_restores_the_start_values() {
    let first = Loop::new("PPASMC", "a").run_to(0.5);
    let mut l = Loop::with(
        "PPASMC",
        "b",
        &[("x_0", 0.4), ("m", 2.5)],
        &[("k_xi", 3.0), ("rho_0_x", 2.0)],
    );
    let other = l.run_to(0.5);
    assert_ne!(other, first);
    l.reset();
    l.initialize(&[], &[]);
    assert_identical(&l.run_to(0.5), &first, "PPASMC after fmi2Reset");
}

#[test]
fn closed_loop_rollback_at_3_s_reproduces_3_to_6_s_bit_exactly() {
    let mut l = Loop::new("PPASMC", "a");
    l.run_to(3.0);
    let k3 = l.k;
    let saved = l.save();
    let first = l.run_to(6.0);
    l.restore(&saved, k3);
    let again = l.run_to(6.0);
    assert_identical(&again, &first, "PPASMC loop after fmi2SetFMUstate at 3 s");
    // A second rollback from the same saved state.
    l.restore(&saved, k3);
    let third = l.run_to(4.0);
    assert_identical(&third, &first[..third.len()], "second rollback");
    l.free(saved);
}

#[test]
fn baseline_loops_rollback_bit_exactly() {
    for controller in ["ASMC", "APID"] {
        let mut l = Loop::new(controller, "a");
        l.run_to(0.7);
        let k = l.k;
        let saved = l.save();
        let first = l.run_to(1.4);
        l.restore(&saved, k);
        assert_identical(&l.run_to(1.4), &first, controller);
        l.free(saved);
    }
}

#[test]
fn closed_loop_serialized_at_3_s_continues_identically_in_fresh_instances() {
    let mut a = Loop::new("PPASMC", "a");
    a.run_to(3.0);
    let k3 = a.k;
    let blobs = a.serialize();
    let reference = a.run_to(6.0);
    let mut b = Loop::instantiate("PPASMC", "fresh");
    b.deserialize(&blobs, k3);
    let cont = b.run_to(6.0);
    assert_identical(
        &cont,
        &reference,
        "PPASMC loop deserialized into fresh instances",
    );
    // The deserialized state serializes to the same bytes.
    let mut c = Loop::instantiate("PPASMC", "again");
    c.deserialize(&blobs, k3);
    assert_eq!(c.serialize(), blobs);
}

#[test]
fn baseline_loops_serialized_continue_identically() {
    for controller in ["ASMC", "APID"] {
        let mut a = Loop::new(controller, "a");
        a.run_to(0.7);
        let k = a.k;
        let blobs = a.serialize();
        let reference = a.run_to(1.4);
        let mut b = Loop::instantiate(controller, "fresh");
        b.deserialize(&blobs, k);
        assert_identical(&b.run_to(1.4), &reference, controller);
    }
}

#[test]
fn serialized_plant_state_is_refused_by_a_controller() {
    let (p, _) = init_with(PLANT, &[]);
    let (c, _) = init_with("PPASMC", &[]);
    let blob = serialize(&p);
    let mut s: fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe { fmi2DeSerializeFMUstate(c.c, blob.as_ptr(), blob.len(), &mut s) },
        fmi2Error
    );
    c.expect(
        fmi2Error,
        &format!(
            "fmi2DeSerializeFMUstate: the state belongs to GUID {}, not {} (PPASMC)",
            entry(PLANT).guid(),
            entry("PPASMC").guid()
        ),
    );
    assert!(s.is_null());
    let mut ps: fmi2FMUstate = null_mut();
    unsafe {
        assert_eq!(fmi2GetFMUstate(p.c, &mut ps), fmi2OK);
        assert_eq!(fmi2SetFMUstate(c.c, ps), fmi2Error);
        c.expect(
            fmi2Error,
            "fmi2SetFMUstate: FMUstate belongs to model QuadrotorPlant, not PPASMC",
        );
        assert_eq!(fmi2FreeFMUstate(p.c, &mut ps), fmi2OK);
    }
}

#[test]
fn printed_limits_ppasmc_loop_is_never_silent() {
    // U1 in [-20, 20] N on plant and controller: PPASMC tumbles (docs/paper-notes.md). Every
    // value returned is finite; the saturation, the loss of control and the runaway are each
    // reported by status and message, and the run cannot go on to the end with fmi2OK.
    let lim = [("U1_min", -20.0), ("U1_max", 20.0)];
    let mut l = Loop::with("PPASMC_paper", "a", &lim, &lim);
    let mut seen = Vec::new();
    let stopped_at = loop {
        let t = l.t();
        assert!(t < 20.0, "the runaway was never stopped");
        let (smp, status) = l.step_status();
        assert!(smp.iter().all(|b| f64::from_bits(*b).is_finite()));
        if status.contains(&fmi2Error) {
            break t;
        }
        for (f, s) in l.fmus().into_iter().zip(status) {
            if s == fmi2Warning {
                seen.push(f.last().text);
            }
        }
    };
    let said = |what: &str| seen.iter().filter(|m| m.contains(what)).count();
    assert_eq!(said("U1 has been saturated for 0.500 s"), 1, "{seen:?}");
    assert_eq!(
        said("left the prescribed envelope of eq. (12) on y"),
        1,
        "{seen:?}"
    );
    assert_eq!(said("loss of control at t = 2.0070 s"), 1, "{seen:?}");
    assert!((2.9..3.0).contains(&stopped_at), "stopped at {stopped_at}");
    l.ctl.expect(fmi2Error, "xi_y: -1003051.9");
    l.ctl.expect(fmi2Error, "beyond its sane bound");
}

// ------------------------------------------------------------------ start time

/// An experiment that starts at t0 = 2 s: the reference and the plant's disturbance output
/// are those of t0 before the first step, and of t0 + h after it.
#[test]
fn outputs_follow_the_start_time_of_fmi2setupexperiment() {
    use quadfmu::core::disturbance::Disturbance;
    use quadfmu::core::reference::Helix;
    let t0 = 2.0;
    for (model, name, want) in [
        (HELIX, "x_d", Helix::DEFAULT.at(t0).pos.x),
        (PLANT, "disturbance", Disturbance::default().at(t0)),
    ] {
        let f = Fmu::of(model, "a");
        assert_eq!(
            unsafe { fmi2SetupExperiment(f.c, 0, 0.0, t0, 0, 0.0) },
            fmi2OK
        );
        assert_eq!(unsafe { fmi2EnterInitializationMode(f.c) }, fmi2OK);
        assert_eq!(f.exit_init(), fmi2OK);
        assert_eq!(f.get_real(f.vr(name)), want, "{model}.{name} at t0");
        assert_eq!(f.step(t0, H), fmi2OK);
        let after = match model {
            HELIX => Helix::DEFAULT.at(t0 + H).pos.x,
            _ => Disturbance::default().at(t0 + H),
        };
        assert_eq!(f.get_real(f.vr(name)), after, "{model}.{name} at t0 + h");
    }
}
