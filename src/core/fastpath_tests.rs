//! The fast path (issue 13) against the scalar reference path, closed loop: the paper's two
//! scenarios and perturbed cases, every metric of the summary within 1e-9 relative, and the
//! trajectories. `cargo test --release --lib fastpath -- --nocapture` prints the table.

use super::cascade::LoopParams;
use super::ppasmc::{Ppasmc, PpasmcParams};
use super::scenario::{self, Outcome, Run, Scenario, Summary, PAPER_DURATION};

/// Simulated time of the cases: the paper's 10 s in an optimised build (`cargo test
/// --release`); 1 s in a debug one (`make test`), which leaves the runaways out.
fn duration() -> f64 {
    if cfg!(debug_assertions) {
        1.0
    } else {
        PAPER_DURATION
    }
}

/// The cases: name, scenario, controller parameters (their loop's saturation set from the
/// scenario, as the native runner does).
pub(crate) fn cases() -> Vec<(String, Scenario, PpasmcParams)> {
    let d = duration();
    let base = Scenario {
        duration: d,
        ..Scenario::comparison()
    };
    let printed = Scenario {
        duration: if cfg!(debug_assertions) {
            d
        } else {
            d.max(6.0)
        },
        ..Scenario::printed_limits()
    };
    let paper = PpasmcParams::PAPER;
    let robust = PpasmcParams::ROBUST;
    let mut v: Vec<(String, Scenario, PpasmcParams)> = vec![
        ("comparison PAPER".into(), base, paper),
        ("printed_limits PAPER (to its stop)".into(), printed, paper),
        ("comparison ROBUST".into(), base, robust),
        // Chaotic beyond ~1.5 s (a 1-ulp change of the mass moves the reference trajectory by
        // 1e-7 at 1.5 s, 8e-3 at 2 s, 15 at 6 s): compared over its well-conditioned first
        // second, where the ρ_c guard and the anti-windup variant already act.
        (
            "printed_limits ROBUST (first 1 s)".into(),
            Scenario {
                duration: d.min(1.0),
                ..printed
            },
            robust,
        ),
    ];
    for f in [0.7, 1.3] {
        let mut s = base;
        s.plant.m *= f;
        v.push((format!("mass x{f}"), s, paper));
        let mut s = base;
        s.plant.inertia = s.plant.inertia.map(|i| i * f);
        v.push((format!("inertia x{f}"), s, paper));
    }
    for k in [0.0, 2.0, 3.0] {
        let mut s = base;
        s.plant.disturbance.scale = k;
        v.push((format!("disturbance x{k}"), s, paper));
    }
    for u in [25.0, 30.0] {
        let mut s = base;
        s.plant.saturation.u1[1] = u;
        v.push((format!("U1_max {u} N"), s, paper));
    }
    for h in [5e-4, 2e-3] {
        let s = Scenario {
            control_step: h,
            ..base
        };
        v.push((format!("control step {} ms", h * 1e3), s, paper));
    }
    // |s|^γ of eq. (20): the general `exp(γ ln|s|)` and an even half-integer (the default 1.5
    // takes `|s|√|s|`).
    for gamma in [1.25, 2.0] {
        let mut p = paper;
        p.reaching_law.gamma = gamma;
        v.push((format!("reaching law gamma {gamma}"), base, p));
    }
    v.into_iter()
        .map(|(n, s, p)| {
            let p = PpasmcParams {
                loop_params: LoopParams {
                    saturation: s.plant.saturation,
                    ..p.loop_params
                },
                ..p
            };
            (n, s, p)
        })
        .collect()
}

/// Relative difference, 0 for equal values (∞ and NaN included).
fn rel(a: f64, b: f64) -> f64 {
    if a == b || (a.is_nan() && b.is_nan()) {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// The largest relative difference over every figure of two summaries, and the names of
/// the figures that differ discretely (a sample time, an outcome).
pub(crate) fn compare(a: &Summary, b: &Summary) -> (f64, Vec<&'static str>) {
    let mut w = 0.0f64;
    let mut discrete = Vec::new();
    let mut num = |x: &[f64], y: &[f64]| {
        for (x, y) in x.iter().zip(y) {
            w = w.max(rel(*x, *y));
        }
    };
    num(&a.table.rmse, &b.table.rmse);
    num(&a.table.iae, &b.table.iae);
    num(
        &[a.table.rmse_avg, a.table.iae_avg],
        &[b.table.rmse_avg, b.table.iae_avg],
    );
    num(&a.max_abs_error, &b.max_abs_error);
    num(&a.max_abs_xi, &b.max_abs_xi);
    num(&[a.max_tilt], &[b.max_tilt]);
    num(&a.time_saturated, &b.time_saturated);
    num(&[a.time_envelope_violated], &[b.time_envelope_violated]);
    num(&[a.duration], &[b.duration]);
    let opt = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => rel(x, y),
        (None, None) => 0.0,
        _ => f64::INFINITY,
    };
    for (name, x, y) in [
        (
            "convergence_position",
            a.convergence_position,
            b.convergence_position,
        ),
        (
            "convergence_attitude",
            a.convergence_attitude,
            b.convergence_attitude,
        ),
        (
            "loss_of_control_at",
            a.loss_of_control_at,
            b.loss_of_control_at,
        ),
    ] {
        let d = opt(x, y);
        if d > 0.0 {
            discrete.push(name);
        }
        w = w.max(d);
    }
    let stop = |o: &Outcome| match o {
        Outcome::Completed => None,
        Outcome::Stopped { t, .. } => Some(*t),
    };
    if stop(&a.outcome) != stop(&b.outcome) {
        discrete.push("outcome");
        w = f64::INFINITY;
    }
    if a.non_finite != b.non_finite {
        discrete.push("non_finite");
        w = f64::INFINITY;
    }
    (w, discrete)
}

/// The largest difference of the trajectories (plant states), relative to max(|x|, 1), over
/// the samples both runs have.
pub(crate) fn trajectory_difference(a: &Run, b: &Run) -> f64 {
    a.trace
        .state
        .iter()
        .zip(&b.trace.state)
        .flat_map(|(x, y)| {
            let (x, y) = (x.to_array(), y.to_array());
            (0..12).map(move |i| (x[i] - y[i]).abs() / x[i].abs().max(1.0))
        })
        .fold(0.0, f64::max)
}

/// How much the reference's own metrics move when the plant mass changes by one ulp: the
/// conditioning of a case.
fn one_ulp_sensitivity(scn: &Scenario, p: PpasmcParams, reference: &Summary) -> f64 {
    let mut s = *scn;
    s.plant.m *= 1.0 + f64::EPSILON;
    let r = scenario::run_reference(&s, Ppasmc::new(p).unwrap()).unwrap();
    let until = PAPER_DURATION.min(s.duration);
    compare(&r.summary(&s, until), reference).0
}

/// Every metric within 1e-9 relative, no sample time or outcome different. One exception,
/// stated: a case whose reference itself moves by more than 1e-9 when the mass changes by one
/// ulp (the printed limits with the paper's preset: after the loss of control at 2.007 s
/// rounding differences grow a millionfold before the stop at 2.994 s) may differ by as much
/// as that.
#[test]
fn fast_path_is_the_scalar_reference_to_1e_9_on_every_metric() {
    let mut worst = 0.0f64;
    eprintln!(
        "{:<36} {:>9} {:>11} {:>11} {:>11}",
        "case", "stop", "metrics", "trajectory", "1-ulp ref."
    );
    for (name, scn, p) in cases() {
        let fast = scenario::run(&scn, Ppasmc::new(p).unwrap()).unwrap();
        let reference = scenario::run_reference(&scn, Ppasmc::new(p).unwrap()).unwrap();
        let until = PAPER_DURATION.min(scn.duration);
        let (a, b) = (fast.summary(&scn, until), reference.summary(&scn, until));
        let (m, discrete) = compare(&a, &b);
        let tr = trajectory_difference(&fast, &reference);
        let stop = match &b.outcome {
            Outcome::Completed => "-".to_string(),
            Outcome::Stopped { t, .. } => format!("{t:.3} s"),
        };
        let sens = one_ulp_sensitivity(&scn, p, &b);
        eprintln!("{name:<36} {stop:>9} {m:>11.2e} {tr:>11.2e} {sens:>11.2e}");
        assert!(discrete.is_empty(), "{name}: {discrete:?} differ");
        if sens > 1e-9 {
            assert!(
                m <= sens,
                "{name}: metrics differ by {m:e}, beyond the case's own {sens:e}"
            );
        } else {
            assert!(m <= 1e-9, "{name}: metrics differ by {m:e}");
            worst = worst.max(m);
        }
    }
    eprintln!("largest relative difference of the metrics (well-conditioned cases): {worst:.2e}");
}

/// The AVX2 versions and the baseline (SSE2) versions of the fast path give the same bits.
#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_and_baseline_give_the_same_bits() {
    if !super::fastmath::cpu_has_avx2_and_fma() {
        eprintln!("no AVX2 and FMA on this CPU: the two versions cannot be compared here");
        return;
    }
    let before = super::fastmath::avx2();
    let (_, scn, p) = cases().into_iter().nth(1).expect("printed limits");
    let run = |avx2: bool| {
        super::fastmath::force_avx2(avx2);
        let r = scenario::run(&scn, Ppasmc::new(p).unwrap()).unwrap();
        let b = super::batch::run_batch(
            &[super::batch::BatchCase::of(&scn, p)],
            scn.duration,
            scn.control_step,
        );
        (r, b.into_iter().next().unwrap().unwrap())
    };
    let (a, ab) = run(false);
    let (b, bb) = run(true);
    super::fastmath::force_avx2(before); // QUADFMU_NO_AVX2 holds again for the other tests
    assert_eq!(a.trace.state, b.trace.state);
    assert_eq!(a.trace.output, b.trace.output);
    assert_eq!(ab.trace.state, bb.trace.state);
    assert_eq!(ab.trace.state, a.trace.state);
}
