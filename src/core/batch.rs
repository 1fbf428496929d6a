//! Batched lanes (issue 13): `N` PPASMC closed loops advanced in lock-step, one case per lane,
//! each with its own plant (mass, inertia, disturbance, limits, initial state), reference and
//! controller gains; the control step and the duration are shared. The plant (eq. (1), RK4)
//! and the six channels run on lanes across the cases ([`crate::core::plant::advance_lanes`],
//! [`crate::core::ppasmc::lanes`]); eq. (4), the command filters, the anti-windup system, the
//! commit and the checks run per case with the single run's code. Lane k computes what
//! [`scenario::run`] computes for case k, operation for operation (the tests compare them).

use super::cascade::LoopParams;
use super::controller::{ControlOutput, Controller};
use super::fastmath::{Lanes, V};
use super::plant::{advance_lanes, DisturbanceLanes, HeldLanes, Lanes12, Plant, PlantParams};
use super::ppasmc::{lanes::LaneParams, BatchFront, Ppasmc, PpasmcParams, Sample};
use super::reference::Helix;
use super::scenario::{self, sane_command, Outcome, Run, Scenario, Summary, SummaryBuilder, Trace};
use super::types::{Command, QuadState, ReferenceSample};
use super::ParamError;

/// Cases per batch.
pub const LANES: usize = 4;

/// One case of a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchCase {
    pub plant: PlantParams,
    pub initial: QuadState,
    pub reference: Helix,
    /// The controller's parameters (its loop's saturation as the caller wants it; the native
    /// runner sets it to the plant's).
    pub controller: PpasmcParams,
}

impl BatchCase {
    /// The scenario of this case with the batch's duration and control step.
    pub fn scenario(&self, duration: f64, control_step: f64) -> Scenario {
        Scenario {
            name: "batch",
            plant: self.plant,
            reference: self.reference,
            initial: self.initial,
            duration,
            control_step,
        }
    }

    /// The case of a scenario with PPASMC parameters `p`, the controller's saturation set
    /// from the plant's (as [`scenario::run_default`] does).
    pub fn of(scn: &Scenario, p: PpasmcParams) -> Self {
        BatchCase {
            plant: scn.plant,
            initial: scn.initial,
            reference: scn.reference,
            controller: PpasmcParams {
                loop_params: LoopParams {
                    saturation: scn.plant.saturation,
                    ..p.loop_params
                },
                ..p
            },
        }
    }
}

/// Runs every case as [`scenario::run`] would, [`LANES`] at a time; a last, incomplete group
/// is filled with copies of its last case (computed and dropped), and a group whose cases
/// cannot share lanes (different RBF node counts or inputs, χ forms, compensation
/// denominators, ρ_c guards, γ forms (half-integer or not), RBF hidden-layer forms (recurrence
/// or, for very narrow widths, direct: [`LaneParams`]), or substep lengths) runs one case at a
/// time. One result per case.
pub fn run_batch(
    cases: &[BatchCase],
    duration: f64,
    control_step: f64,
) -> Vec<Result<Run, ParamError>> {
    // A trace keeps every sample: it has no metrics window.
    batched::<Trace>(cases, duration, control_step, duration)
        .into_iter()
        .map(|r| r.map(|(trace, outcome)| Run { trace, outcome }))
        .collect()
}

/// A case of [`run_batch_summaries`]: what its run gives without its trace.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseSummary {
    /// [`Run::summary`] of the case's run, bit for bit.
    pub summary: Summary,
    /// The plant state at the last sample (the trace's last state); None if none was taken.
    pub last_state: Option<QuadState>,
}

/// [`run_batch`] keeping of each case only what a campaign reads: its [`Summary`] with the
/// table metrics over the samples before `metrics_until` (s), and its last sampled state. No
/// trace is stored, so a batch allocates nothing per sample (four 20-s traces are 50 MB).
pub fn run_batch_summaries(
    cases: &[BatchCase],
    duration: f64,
    control_step: f64,
    metrics_until: f64,
) -> Vec<Result<CaseSummary, ParamError>> {
    batched::<Summarized>(cases, duration, control_step, metrics_until)
        .into_iter()
        .zip(cases)
        .map(|(r, c)| {
            r.map(|(s, outcome)| CaseSummary {
                summary: s
                    .builder
                    .finish(&c.scenario(duration, control_step), &outcome),
                last_state: s.last_state,
            })
        })
        .collect()
}

/// What a batch keeps of each case's samples.
trait Record {
    /// An empty record for a run of `steps` samples `h` apart (s).
    fn new(steps: usize, h: f64, metrics_until: f64) -> Self
    where
        Self: Sized;
    /// The sample at `t`, as [`Trace::push`] takes it.
    fn record(
        &mut self,
        t: f64,
        x: &QuadState,
        r: &ReferenceSample,
        o: &ControlOutput,
        applied: &Command,
        disturbance: f64,
    );
    /// The record of a single run's trace (a group that cannot share lanes).
    fn of_trace(trace: Trace, h: f64, metrics_until: f64) -> Self
    where
        Self: Sized;
}

impl Record for Trace {
    fn new(steps: usize, _: f64, _: f64) -> Self {
        Trace::with_capacity(steps)
    }
    #[inline(always)]
    fn record(
        &mut self,
        t: f64,
        x: &QuadState,
        r: &ReferenceSample,
        o: &ControlOutput,
        applied: &Command,
        disturbance: f64,
    ) {
        self.push(t, x, r, o, applied, disturbance);
    }
    fn of_trace(trace: Trace, _: f64, _: f64) -> Self {
        trace
    }
}

/// The summary of the samples so far and the last sampled state.
struct Summarized {
    builder: SummaryBuilder,
    last_state: Option<QuadState>,
}

impl Record for Summarized {
    fn new(_: usize, h: f64, metrics_until: f64) -> Self {
        Summarized {
            builder: SummaryBuilder::new(h, metrics_until),
            last_state: None,
        }
    }
    #[inline(always)]
    fn record(
        &mut self,
        t: f64,
        x: &QuadState,
        r: &ReferenceSample,
        o: &ControlOutput,
        _: &Command,
        _: f64,
    ) {
        self.builder.push(t, x, r, o);
        self.last_state = Some(*x);
    }
    fn of_trace(trace: Trace, h: f64, metrics_until: f64) -> Self {
        Summarized {
            builder: trace.builder(h, metrics_until),
            last_state: trace.state.last().copied(),
        }
    }
}

/// Every case's record and outcome, [`LANES`] at a time (as [`run_batch`] describes).
fn batched<R: Record>(
    cases: &[BatchCase],
    duration: f64,
    h: f64,
    metrics_until: f64,
) -> Vec<Result<(R, Outcome), ParamError>> {
    let mut out = Vec::with_capacity(cases.len());
    for chunk in cases.chunks(LANES) {
        let steps = chunk[0].scenario(duration, h).steps();
        let group: [BatchCase; LANES] = std::array::from_fn(|k| chunk[k.min(chunk.len() - 1)]);
        let mut records: [R; LANES] = std::array::from_fn(|_| R::new(steps, h, metrics_until));
        let sinks = records.each_mut().map(|r| r as &mut dyn Record);
        match run_lanes(&group, duration, h, sinks) {
            Some(outcomes) => out.extend(
                records
                    .into_iter()
                    .zip(outcomes)
                    .map(|(r, o)| o.map(|o| (r, o)))
                    .take(chunk.len()),
            ),
            None => out.extend(chunk.iter().map(|c| {
                let scn = c.scenario(duration, h);
                let run = scenario::run(&scn, Ppasmc::new(c.controller)?)?;
                Ok((R::of_trace(run.trace, h, metrics_until), run.outcome))
            })),
        }
    }
    out
}

/// `N` cases in lock-step, each recording its samples in its record, or `None` if they cannot
/// share lanes.
fn run_lanes(
    cases: &[BatchCase; LANES],
    duration: f64,
    h: f64,
    records: [&mut dyn Record; LANES],
) -> Option<[Result<Outcome, ParamError>; LANES]> {
    #[cfg(target_arch = "x86_64")]
    if crate::core::fastmath::avx2() {
        // SAFETY: the CPU has AVX2 and FMA (`fastmath::avx2` checked both), the only features the
        // function is compiled for.
        return unsafe { run_lanes_avx2(cases, duration, h, records) };
    }
    run_lanes_generic::<LANES, V<LANES>>(cases, duration, h, records)
}

/// [`run_lanes`] with AVX2: the channels and the plants on AVX registers, one a quantity
/// across the cases ([`crate::core::fastmath::avx::F64x4`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn run_lanes_avx2(
    cases: &[BatchCase; LANES],
    duration: f64,
    h: f64,
    records: [&mut dyn Record; LANES],
) -> Option<[Result<Outcome, ParamError>; LANES]> {
    run_lanes_generic::<LANES, crate::core::fastmath::avx::F64x4>(cases, duration, h, records)
}

/// Why a lane stopped being advanced: a setup error, or its run ended.
enum Lane {
    Running,
    Failed(ParamError),
    Ended,
}

#[inline(always)]
fn run_lanes_generic<const N: usize, T: Lanes<N>>(
    cases: &[BatchCase; N],
    duration: f64,
    h: f64,
    records: [&mut dyn Record; N],
) -> Option<[Result<Outcome, ParamError>; N]> {
    let scns: [Scenario; N] = std::array::from_fn(|k| cases[k].scenario(duration, h));
    // Setup as scenario::run does it, per case.
    let mut lane: [Lane; N] = std::array::from_fn(|_| Lane::Running);
    let mut ctrls: [Option<Ppasmc>; N] = std::array::from_fn(|_| None);
    let mut plants: [Option<Plant>; N] = std::array::from_fn(|_| None);
    for k in 0..N {
        let setup = || -> Result<(Ppasmc, Plant), ParamError> {
            let c = Ppasmc::new(cases[k].controller)?;
            c.validate_step(h)?;
            scns[k].reference.validate()?;
            Ok((c, Plant::new(scns[k].plant, scns[k].initial)?))
        };
        match setup() {
            Ok((c, p)) => {
                ctrls[k] = Some(c);
                plants[k] = Some(p);
            }
            Err(e) => lane[k] = Lane::Failed(e),
        }
    }
    // Lanes that failed at setup compute a copy of a valid one.
    let valid = (0..N).find(|&k| ctrls[k].is_some())?;
    let ctrl_of = |k: usize| if ctrls[k].is_some() { k } else { valid };
    let params: [&PpasmcParams; N] =
        std::array::from_fn(|k| ctrls[ctrl_of(k)].as_ref().expect("valid").params());
    let lanes: [LaneParams<N>; 6] = {
        let p: [Option<LaneParams<N>>; 6] =
            std::array::from_fn(|i| LaneParams::new(params, [i; N]));
        if p.iter().any(Option::is_none) {
            return None;
        }
        p.map(|p| p.expect("checked"))
    };
    let substeps: Vec<usize> = (0..N)
        .filter_map(|k| plants[k].as_ref())
        .map(|p| p.params().substeps(h).unwrap_or(0))
        .collect();
    if substeps.iter().any(|&n| n != substeps[0] || n == 0) {
        return None;
    }
    let n_sub = substeps[0];
    for k in 0..N {
        if ctrls[k].is_none() {
            ctrls[k] = ctrls[valid].clone();
            plants[k] = plants[valid].clone();
        }
    }
    let mut ctrls: [Ppasmc; N] = ctrls.map(|c| c.expect("filled"));
    let mut plants: [Plant; N] = plants.map(|p| p.expect("filled"));
    let pp: [PlantParams; N] = std::array::from_fn(|k| *plants[k].params());
    let dist = DisturbanceLanes::new(&pp.map(|p| p.disturbance));
    let (mass, gravity, inertia) = (pp.map(|p| p.m), pp.map(|p| p.g), pp.map(|p| p.inertia));

    let steps = scns[0].steps();
    let mut outcomes: [Outcome; N] = std::array::from_fn(|_| Outcome::Completed);
    let mut t = 0.0;
    let mut fronts = BatchFront::unset();
    let mut samples: [Sample; N] = std::array::from_fn(|_| Sample::unset());
    for _ in 0..steps {
        if !lane.iter().any(|l| matches!(l, Lane::Running)) {
            break;
        }
        let xs: [QuadState; N] = std::array::from_fn(|k| *plants[k].state());
        let rs = std::array::from_fn(|k| scns[k].reference.at(t));
        Ppasmc::front_batch::<N, T>(
            std::array::from_fn(|k| &ctrls[k]),
            &lanes,
            t,
            &xs,
            &rs,
            &mut fronts,
        );
        for k in 0..N {
            // Assigned in place: a sample is 1.7 kB, and moving it into a Vec copied it again.
            let c = &ctrls[k];
            samples[k] = c.sample_from_front(&xs[k], t, &rs[k], fronts.front(k));
            if c.wants_reseed(&samples[k]) {
                samples[k] = c.evaluate(t, &xs[k], &rs[k]);
            }
        }
        // The plant step: inputs checked per case, RK4 on lanes.
        let mut u = [Command::default(); N];
        let mut stepping = [false; N];
        for k in 0..N {
            if !matches!(lane[k], Lane::Running) {
                continue;
            }
            let y = Ppasmc::output_of(&samples[k]);
            if let Err(reason) = sane_command(&y.command) {
                outcomes[k] = Outcome::Stopped { t, reason };
                lane[k] = Lane::Ended;
                continue;
            }
            match plants[k].checked_inputs(h, &y.command) {
                Ok((_, sat)) => {
                    u[k] = sat;
                    stepping[k] = true;
                }
                Err(e) => {
                    outcomes[k] = Outcome::Stopped {
                        t,
                        reason: e.to_string(),
                    };
                    lane[k] = Lane::Ended;
                }
            }
        }
        let held = HeldLanes::new(&mass, &gravity, &inertia, &u);
        let (next, d0): (Lanes12<N>, V<N>) =
            advance_lanes::<N, T>(&held, &dist, t, h, n_sub, Lanes12::from_states(&xs));
        for k in 0..N {
            if !stepping[k] {
                continue;
            }
            if let Err(e) = plants[k].finish(t, h, u[k], next.state(k), d0.0[k]) {
                outcomes[k] = Outcome::Stopped {
                    t,
                    reason: e.to_string(),
                };
                lane[k] = Lane::Ended;
                continue;
            }
            records[k].record(
                t,
                &xs[k],
                &rs[k],
                Ppasmc::output_of(&samples[k]),
                plants[k].applied(),
                plants[k].disturbance(),
            );
            ctrls[k].commit(t, h, &samples[k]);
            if let Err(e) = ctrls[k].check_state() {
                outcomes[k] = Outcome::Stopped {
                    t,
                    reason: format!("controller stopped: {e}"),
                };
                lane[k] = Lane::Ended;
            }
        }
        t += h;
    }
    let mut outcomes = outcomes.into_iter();
    Some(lane.map(|l| {
        let outcome = outcomes.next().expect("N");
        match l {
            Lane::Failed(e) => Err(e),
            _ => Ok(outcome),
        }
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::fastpath_tests::{cases, compare, trajectory_difference};
    use crate::core::scenario::PAPER_DURATION;

    /// Every case of the fast-path test, batched by control step, against its single run.
    #[test]
    fn batched_cases_are_their_single_runs() {
        let all = cases();
        let mut steps: Vec<f64> = all.iter().map(|(_, s, _)| s.control_step).collect();
        steps.sort_by(f64::total_cmp);
        steps.dedup();
        for h in steps {
            let group: Vec<_> = all.iter().filter(|(_, s, _)| s.control_step == h).collect();
            let duration = group.iter().map(|(_, s, _)| s.duration).fold(0.0, f64::max);
            let batch: Vec<BatchCase> = group
                .iter()
                .map(|(_, s, p)| BatchCase::of(&Scenario { duration, ..*s }, *p))
                .collect();
            let runs = run_batch(&batch, duration, h);
            for ((name, scn, p), run) in group.iter().zip(runs) {
                let scn = Scenario { duration, ..*scn };
                let run = run.unwrap();
                let single = scenario::run(&scn, Ppasmc::new(*p).unwrap()).unwrap();
                let until = PAPER_DURATION.min(duration);
                let (m, d) = compare(&run.summary(&scn, until), &single.summary(&scn, until));
                let tr = trajectory_difference(&run, &single);
                assert!(d.is_empty() && m <= 1e-9, "{name}: {m:e} {d:?}");
                assert_eq!(run.trace.t.len(), single.trace.t.len(), "{name}");
                // The module's promise: the single run's bits, not only its metrics.
                assert_eq!(
                    tr, 0.0,
                    "{name}: the trajectory differs from the single run"
                );
                assert_eq!(
                    format!("{:?}", run.outcome),
                    format!("{:?}", single.outcome),
                    "{name}"
                );
                eprintln!("{name:<36} batched vs single: metrics {m:.1e}, trajectory {tr:.1e}");
            }
        }
    }

    /// A case's bits do not depend on the cases beside it: next to a vehicle spinning at
    /// 300 rad/s (its angles move 0.3 rad a step, beyond the anchor's reach, so its stages
    /// take libm's sines and cosines), a case is what it is alone.
    #[test]
    fn a_case_does_not_depend_on_its_neighbours() {
        let (duration, h) = (0.5, 1e-3);
        let scn = Scenario {
            duration,
            ..Scenario::comparison()
        };
        let calm = BatchCase::of(&scn, PpasmcParams::PAPER);
        let mut wild = calm;
        wild.initial.rate = nalgebra::Vector3::new(300.0, -300.0, 300.0);
        let alone = run_batch(&[calm], duration, h).remove(0).unwrap();
        let mut beside = run_batch(&[wild, calm, wild, wild], duration, h);
        assert!(beside[0].is_ok(), "the spinning neighbour runs");
        let beside = beside.remove(1).unwrap();
        assert_eq!(alone.trace.state, beside.trace.state);
        assert_eq!(alone.trace.output, beside.trace.output);
    }

    /// Lanes whose γ is not a half-integer (the general `exp(γ ln|s|)`), each with its own
    /// mass: every case its single run, bit for bit; a batch mixing γ forms runs them one at a
    /// time, with the same results.
    #[test]
    fn general_gamma_lanes_are_their_single_runs() {
        let (duration, h) = (1.0, 1e-3);
        let scn = Scenario {
            duration,
            ..Scenario::comparison()
        };
        let mut p = PpasmcParams::PAPER;
        p.reaching_law.gamma = 1.25;
        let cases: Vec<BatchCase> = [1.0, 0.95, 1.05, 1.1]
            .iter()
            .map(|f| {
                let mut s = scn;
                s.plant.m *= f;
                BatchCase::of(&s, p)
            })
            .collect();
        let mut mixed = cases.clone();
        mixed[2].controller.reaching_law.gamma = 1.5;
        for batch in [&cases, &mixed] {
            for (c, run) in batch.iter().zip(run_batch(batch, duration, h)) {
                let run = run.unwrap();
                let single =
                    scenario::run(&c.scenario(duration, h), Ppasmc::new(c.controller).unwrap())
                        .unwrap();
                assert_eq!(run.trace.state, single.trace.state);
                assert_eq!(run.trace.output, single.trace.output);
            }
        }
    }

    /// Without traces, each case's summary and last state are those of its traced run, bit for
    /// bit: in lanes, in a group that runs one case at a time (mixed γ forms), for a case that
    /// fails at setup and for one whose run stops; the metrics window is shorter than the run.
    #[test]
    fn summaries_are_the_traces_summaries() {
        let (duration, h, until) = (1.0, 1e-3, 0.6);
        let scn = Scenario {
            duration,
            ..Scenario::comparison()
        };
        let mut cases: Vec<BatchCase> = [1.0, 0.95, 1.05, 1.1, 0.9, 1.02, 1.0]
            .iter()
            .map(|f| {
                let mut s = scn;
                s.plant.m *= f;
                BatchCase::of(&s, PpasmcParams::PAPER)
            })
            .collect();
        cases[1].initial.rate = nalgebra::Vector3::new(300.0, -300.0, 300.0);
        cases[5].controller.reaching_law.gamma = 1.25;
        cases[6].plant.m = -1.0;
        let traced = run_batch(&cases, duration, h);
        let summarized = run_batch_summaries(&cases, duration, h, until);
        assert!(
            traced[1].as_ref().unwrap().trace.t.len() < scn.steps(),
            "case 1 stops"
        );
        for (k, (run, sum)) in traced.iter().zip(&summarized).enumerate() {
            match (run, sum) {
                (Ok(run), Ok(sum)) => {
                    let scn = cases[k].scenario(duration, h);
                    assert_eq!(sum.summary, run.summary(&scn, until), "case {k}");
                    assert_eq!(sum.last_state, run.trace.state.last().copied(), "case {k}");
                }
                (Err(a), Err(b)) => assert_eq!(a.name, b.name),
                _ => panic!("case {k}: {run:?} / {sum:?}"),
            }
        }
        assert!(summarized[6].is_err());
    }

    #[test]
    fn a_bad_case_fails_alone() {
        let scn = Scenario {
            duration: 0.2,
            ..Scenario::comparison()
        };
        let good = BatchCase::of(&scn, PpasmcParams::DEFAULT);
        let mut bad = good;
        bad.plant.m = -1.0;
        let runs = run_batch(&[good, bad, good], 0.2, 1e-3);
        assert!(runs[0].is_ok() && runs[2].is_ok());
        assert_eq!(runs[1].as_ref().unwrap_err().name, "m");
        let single = scenario::run(&scn, Ppasmc::new(good.controller).unwrap()).unwrap();
        assert_eq!(runs[0].as_ref().unwrap().trace.state, single.trace.state);
    }
}
