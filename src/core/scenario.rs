//! The paper's closed loop, run natively: reference → controller ← plant, sampled at the
//! control step. The FMU runs follow exactly this sequence (see docs/fmus.md), so both give
//! the same numbers.

use super::controller::{ControlOutput, Controller};
use super::metrics::{BandExit, ErrorSums, TableMetrics};
use super::plant::{Plant, PlantParams};
use super::reference::Helix;
use super::types::{Command, QuadState, ReferenceSample, Saturation};
use serde::{Deserialize, Serialize};

/// One closed-loop experiment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    pub name: &'static str,
    pub plant: PlantParams,
    pub reference: Helix,
    pub initial: QuadState,
    /// Simulated time, s.
    pub duration: f64,
    /// Control (and communication) step, s.
    pub control_step: f64,
}

/// The duration over which the paper's Tables 1–2 are reproduced (docs/paper-notes.md,
/// "Duration"), s.
pub const PAPER_DURATION: f64 = 10.0;
/// Control step, s (the paper does not give one).
pub const CONTROL_STEP: f64 = 1e-3;

impl Scenario {
    /// Section 4 with physical thrust limits U1 ∈ [0, 40] N: the comparison scenario.
    pub fn comparison() -> Self {
        Self {
            name: "comparison",
            plant: PlantParams::DEFAULT,
            reference: Helix::DEFAULT,
            initial: QuadState::default(),
            duration: PAPER_DURATION,
            control_step: CONTROL_STEP,
        }
    }

    /// Section 4 with the printed limits U1 ∈ [−20, 20] N.
    pub fn printed_limits() -> Self {
        Self {
            name: "printed_limits",
            plant: PlantParams {
                saturation: Saturation::PAPER_PRINTED,
                ..PlantParams::DEFAULT
            },
            ..Self::comparison()
        }
    }

    pub fn steps(&self) -> usize {
        (self.duration / self.control_step).round() as usize
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Outcome {
    /// Reached the end of the scenario.
    Completed,
    /// Stopped early: the controller produced a non-finite command or the plant left its sane
    /// region.
    Stopped { t: f64, reason: String },
}

/// Every sample of a run (sample k is taken at `t_k = k·h`, before the step from t_k).
#[derive(Debug, Clone, Default)]
pub struct Trace {
    pub t: Vec<f64>,
    pub state: Vec<QuadState>,
    pub reference: Vec<ReferenceSample>,
    pub output: Vec<ControlOutput>,
    /// `sat(U)` applied over the step from t_k.
    pub applied: Vec<Command>,
    /// True disturbance at t_k (same on every axis).
    pub disturbance: Vec<f64>,
}

impl Trace {
    pub fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            state: Vec::with_capacity(n),
            reference: Vec::with_capacity(n),
            output: Vec::with_capacity(n),
            applied: Vec::with_capacity(n),
            disturbance: Vec::with_capacity(n),
        }
    }

    /// Appends the sample at `t`: the plant state, the reference, the controller's output, the
    /// applied input `sat(U)` over the step from `t` and the true disturbance at `t`.
    pub fn push(
        &mut self,
        t: f64,
        x: &QuadState,
        r: &ReferenceSample,
        o: &ControlOutput,
        applied: &Command,
        disturbance: f64,
    ) {
        self.t.push(t);
        self.state.push(*x);
        self.reference.push(*r);
        self.output.push(*o);
        self.applied.push(*applied);
        self.disturbance.push(disturbance);
    }

    /// Tracking error of axis `i` (x, y, z, φ, θ, ψ) at every sample ([`tracking_errors`]).
    pub fn error(&self, i: usize) -> Vec<f64> {
        (0..self.t.len())
            .map(|k| tracking_errors(&self.state[k], &self.reference[k], &self.output[k])[i])
            .collect()
    }

    /// Tables 1–2 metrics over the samples with t < `until`.
    pub fn table_metrics(&self, until: f64, dt: f64) -> TableMetrics {
        self.builder(dt, until).table()
    }

    /// A [`SummaryBuilder`] fed every sample of the trace.
    pub(crate) fn builder(&self, h: f64, metrics_until: f64) -> SummaryBuilder {
        let mut b = SummaryBuilder::new(h, metrics_until);
        for k in 0..self.t.len() {
            b.push(
                self.t[k],
                &self.state[k],
                &self.reference[k],
                &self.output[k],
            );
        }
        b
    }
}

/// Tracking errors of x, y, z, φ, θ, ψ against the *reference*: position against x_d, y_d,
/// z_d; φ, θ against the raw eq. (4) commands; ψ against ψ_d. m and rad.
pub fn tracking_errors(x: &QuadState, r: &ReferenceSample, o: &ControlOutput) -> [f64; 6] {
    [
        x.pos.x - r.pos.x,
        x.pos.y - r.pos.y,
        x.pos.z - r.pos.z,
        x.att.x - o.phi_d,
        x.att.y - o.theta_d,
        x.att.z - r.psi[0],
    ]
}

/// Result of a run.
#[derive(Debug, Clone)]
pub struct Run {
    pub trace: Trace,
    pub outcome: Outcome,
}

/// Runs `ctrl` against the plant of `scn` with the sequence every FMI master of this project
/// uses: at each t_k read the plant state and the reference, evaluate the controller, step
/// the plant over h with the command held, then advance the controller over h. Time is
/// accumulated, `t_{k+1} = t_k + h`, as an FMU computes its own time after `fmi2DoStep`
/// (`t_k = k·h` would differ from it in the last bit at some samples).
///
/// The control step is first checked against the controller's discretisation
/// ([`Controller::validate_step`]).
pub fn run<C: Controller>(scn: &Scenario, ctrl: C) -> Result<Run, super::ParamError> {
    run_observed(scn, ctrl, |_, _| {})
}

/// [`run`], calling `observe(t, &ctrl)` after every committed step from t (the controller's
/// internal states at t + h).
pub fn run_observed<C: Controller>(
    scn: &Scenario,
    ctrl: C,
    observe: impl FnMut(f64, &C),
) -> Result<Run, super::ParamError> {
    ctrl.validate_step(scn.control_step)?;
    run_unchecked(scn, ctrl, observe)
}

/// [`run_observed`] without [`Controller::validate_step`]: for studying what a step the
/// discretisation cannot take does (the run then goes on with diverging internal states).
pub fn run_unchecked<C: Controller>(
    scn: &Scenario,
    ctrl: C,
    observe: impl FnMut(f64, &C),
) -> Result<Run, super::ParamError> {
    run_loop(scn, ctrl, observe, false)
}

/// [`run`] by the scalar reference path of the plant and the controller
/// ([`Plant::step_reference`], [`Controller::evaluate_reference`]): what the fast path is
/// compared with (issue 13).
#[cfg(any(test, feature = "scalar-reference"))]
pub fn run_reference<C: Controller>(scn: &Scenario, ctrl: C) -> Result<Run, super::ParamError> {
    ctrl.validate_step(scn.control_step)?;
    run_loop(scn, ctrl, |_, _| {}, true)
}

#[inline(always)]
fn evaluate<C: Controller>(
    c: &C,
    t: f64,
    x: &QuadState,
    r: &ReferenceSample,
    reference: bool,
) -> C::Sample {
    #[cfg(any(test, feature = "scalar-reference"))]
    if reference {
        return c.evaluate_reference(t, x, r);
    }
    let _ = reference;
    c.evaluate(t, x, r)
}

#[inline(always)]
fn step(
    p: &mut Plant,
    t: f64,
    h: f64,
    u: &Command,
    reference: bool,
) -> Result<(), super::plant::PlantError> {
    #[cfg(any(test, feature = "scalar-reference"))]
    if reference {
        return p.step_reference(t, h, u);
    }
    let _ = reference;
    p.step(t, h, u)
}

fn run_loop<C: Controller>(
    scn: &Scenario,
    mut ctrl: C,
    mut observe: impl FnMut(f64, &C),
    reference: bool,
) -> Result<Run, super::ParamError> {
    scn.reference.validate()?;
    let mut plant = Plant::new(scn.plant, scn.initial)?;
    let h = scn.control_step;
    let n = scn.steps();
    let mut tr = Trace::with_capacity(n);
    let mut outcome = Outcome::Completed;
    let mut t = 0.0;
    for _ in 0..n {
        let x = *plant.state();
        let r = scn.reference.at(t);
        let sample = evaluate(&ctrl, t, &x, &r, reference);
        let y = C::output_of(&sample);
        if let Err(reason) = sane_command(&y.command) {
            outcome = Outcome::Stopped { t, reason };
            break;
        }
        if let Err(e) = step(&mut plant, t, h, &y.command, reference) {
            outcome = Outcome::Stopped {
                t,
                reason: e.to_string(),
            };
            break;
        }
        tr.push(t, &x, &r, y, plant.applied(), plant.disturbance());
        ctrl.commit(t, h, &sample);
        observe(t, &ctrl);
        if let Err(e) = ctrl.check_state() {
            outcome = Outcome::Stopped {
                t,
                reason: format!("controller stopped: {e}"),
            };
            break;
        }
        t += h;
    }
    Ok(Run { trace: tr, outcome })
}

/// A command the plant may receive: finite (the native loops and the masters refuse to send
/// it otherwise). Its size is not bounded: the plant saturates it, and a command far beyond
/// the limits is what a saturated controller produces before its internal states, which are
/// bounded ([`Controller::check_state`]), run away.
pub fn sane_command(c: &Command) -> Result<(), String> {
    match c.to_array().iter().find(|v| !v.is_finite()) {
        None => Ok(()),
        Some(v) => Err(format!("controller command not finite ({v}): {c:?}")),
    }
}

/// What a run shows besides the table metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub table: TableMetrics,
    /// Time after which every position error stays within `band_position`, s (None: never).
    pub convergence_position: Option<f64>,
    /// Same for the attitude errors within `band_attitude`, s.
    pub convergence_attitude: Option<f64>,
    pub band_position: f64,
    pub band_attitude: f64,
    /// Time each commanded input spent outside its limits (U1, U_φ, U_θ, U_ψ), s.
    pub time_saturated: [f64; 4],
    /// Largest |error| per axis x, y, z, φ, θ, ψ over the run; m and rad.
    pub max_abs_error: [f64; 6],
    /// Time the PPASMC envelope was violated, s.
    pub time_envelope_violated: f64,
    /// Largest |ξ| over the run per axis.
    pub max_abs_xi: [f64; 6],
    /// Largest tilt max(|φ|, |θ|) over the run, rad.
    pub max_tilt: f64,
    /// First time |φ| or |θ| exceeded π/2 (the thrust no longer points up: loss of control), s.
    pub loss_of_control_at: Option<f64>,
    /// True if any sample had a non-finite value.
    pub non_finite: bool,
    /// Simulated time actually run, s.
    pub duration: f64,
    pub thrust_limits: [f64; 2],
    pub outcome: Outcome,
}

/// Convergence bands: the steady envelope widths ρ∞ of section 4 (0.05 m, 0.02 rad).
pub const BAND_POSITION: f64 = 0.05;
pub const BAND_ATTITUDE: f64 = 0.02;

impl Run {
    pub fn summary(&self, scn: &Scenario, metrics_until: f64) -> Summary {
        self.trace
            .builder(scn.control_step, metrics_until)
            .finish(scn, &self.outcome)
    }
}

/// A run's [`Summary`], built sample by sample: [`Run::summary`] feeds it a trace, and a
/// master that keeps no trace feeds it each sample as it goes (the same figures to the bit).
#[derive(Debug, Clone)]
pub struct SummaryBuilder {
    h: f64,
    metrics_until: f64,
    /// The samples so far are all before `metrics_until`.
    in_window: bool,
    /// x, y, z, ψ over the metrics window (Tables 1–2).
    table: [ErrorSums; 4],
    /// x, y, z, φ, θ, ψ against their bands.
    exits: [BandExit; 6],
    max_abs_error: [f64; 6],
    max_abs_xi: [f64; 6],
    saturated: [usize; 4],
    envelope_violated: usize,
    max_tilt: f64,
    loss_of_control_at: Option<f64>,
    non_finite: bool,
    first_t: Option<f64>,
    last_t: Option<f64>,
}

impl SummaryBuilder {
    /// For samples `h` apart (s), the table metrics over those with t < `metrics_until`.
    pub fn new(h: f64, metrics_until: f64) -> Self {
        Self {
            h,
            metrics_until,
            in_window: true,
            table: Default::default(),
            exits: Default::default(),
            max_abs_error: [0.0; 6],
            max_abs_xi: [0.0; 6],
            saturated: [0; 4],
            envelope_violated: 0,
            max_tilt: 0.0,
            loss_of_control_at: None,
            non_finite: false,
            first_t: None,
            last_t: None,
        }
    }

    /// The sample at `t`: the plant state, the reference and the controller's output.
    pub fn push(&mut self, t: f64, x: &QuadState, r: &ReferenceSample, o: &ControlOutput) {
        let e = tracking_errors(x, r, o);
        self.in_window &= t < self.metrics_until - 1e-12;
        if self.in_window {
            for (sums, &i) in self.table.iter_mut().zip(&[0, 1, 2, 5]) {
                sums.push(e[i]);
            }
        }
        for (i, &e) in e.iter().enumerate() {
            let band = if i < 3 { BAND_POSITION } else { BAND_ATTITUDE };
            self.exits[i].push(t, e, band);
            self.max_abs_error[i] = self.max_abs_error[i].max(e.abs());
            self.max_abs_xi[i] = self.max_abs_xi[i].max(o.xi[i].abs());
        }
        for (n, &sat) in self.saturated.iter_mut().zip(&o.saturated) {
            *n += sat as usize;
        }
        self.envelope_violated += o.envelope_violation as usize;
        self.max_tilt = self.max_tilt.max(x.att.x.abs()).max(x.att.y.abs());
        if self.loss_of_control_at.is_none()
            && x.att.x.abs().max(x.att.y.abs()) > std::f64::consts::FRAC_PI_2
        {
            self.loss_of_control_at = Some(t);
        }
        self.non_finite |= !x.is_finite()
            || o.error
                .iter()
                .chain(&o.s)
                .chain(&o.d_hat)
                .chain(&o.xi)
                .chain(&o.envelope_lower)
                .chain(&o.envelope_upper)
                .any(|v| !v.is_finite());
        self.first_t.get_or_insert(t);
        self.last_t = Some(t);
    }

    /// Tables 1–2 metrics of the samples pushed.
    pub fn table(&self) -> TableMetrics {
        TableMetrics::from_sums(self.table, self.h)
    }

    /// The summary of the samples pushed, for a run of `scn` that ended with `outcome`.
    pub fn finish(&self, scn: &Scenario, outcome: &Outcome) -> Summary {
        let h = self.h;
        let complete = matches!(outcome, Outcome::Completed);
        // every axis of `axes` converged: the latest of their times
        let conv = |axes: std::ops::Range<usize>| -> Option<f64> {
            if !complete {
                return None;
            }
            axes.map(|i| self.exits[i].time(self.first_t))
                .try_fold(0.0f64, |acc, c| c.map(|c| acc.max(c)))
        };
        Summary {
            table: self.table(),
            convergence_position: conv(0..3),
            convergence_attitude: conv(3..6),
            band_position: BAND_POSITION,
            band_attitude: BAND_ATTITUDE,
            time_saturated: self.saturated.map(|n| n as f64 * h),
            max_abs_error: self.max_abs_error,
            time_envelope_violated: self.envelope_violated as f64 * h,
            max_abs_xi: self.max_abs_xi,
            max_tilt: self.max_tilt,
            loss_of_control_at: self.loss_of_control_at,
            non_finite: self.non_finite,
            duration: self.last_t.map_or(0.0, |t| t + h),
            thrust_limits: scn.plant.saturation.u1,
            outcome: outcome.clone(),
        }
    }
}

/// Runs the controller `kind` with its default parameters (plant and controller share the
/// saturation limits of the scenario).
pub fn run_default(scn: &Scenario, kind: super::ControllerKind) -> Result<Run, super::ParamError> {
    use super::{apid, asmc, ppasmc, ControllerKind};
    let lp = super::cascade::LoopParams {
        saturation: scn.plant.saturation,
        ..Default::default()
    };
    match kind {
        ControllerKind::Ppasmc => run(
            scn,
            ppasmc::Ppasmc::new(ppasmc::PpasmcParams {
                loop_params: lp,
                ..Default::default()
            })?,
        ),
        ControllerKind::Asmc => run(
            scn,
            asmc::Asmc::new(asmc::AsmcParams {
                loop_params: lp,
                ..Default::default()
            })?,
        ),
        ControllerKind::Apid => run(
            scn,
            apid::Apid::new(apid::ApidParams {
                loop_params: lp,
                ..Default::default()
            })?,
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::apid::{Apid, ApidParams, IntegratorGuard};
    use crate::core::asmc::{Asmc, AsmcParams, GainGuard};
    use crate::core::cascade::LoopParams;
    use crate::core::ppasmc::{Ppasmc, PpasmcParams};

    fn printed_20s() -> (Scenario, LoopParams) {
        let scn = Scenario {
            duration: 20.0,
            ..Scenario::printed_limits()
        };
        let lp = LoopParams {
            saturation: scn.plant.saturation,
            ..LoopParams::DEFAULT
        };
        (scn, lp)
    }

    /// Largest tilt, largest |e_z| and whether the run stayed in control.
    fn upright_and_bounded(scn: &Scenario, r: &Run) -> (f64, f64, bool) {
        let s = r.summary(scn, PAPER_DURATION);
        assert!(!s.non_finite && matches!(s.outcome, Outcome::Completed));
        (
            s.max_tilt,
            s.max_abs_error[2],
            s.loss_of_control_at.is_none(),
        )
    }

    #[test]
    fn the_runner_rejects_a_step_the_discretisation_cannot_take() {
        // ω h = 200 · 10 ms = 2: the forward-Euler command filter is unstable.
        let scn = Scenario {
            control_step: 1e-2,
            duration: 0.1,
            ..Scenario::comparison()
        };
        let asmc = Asmc::new(AsmcParams::DEFAULT).unwrap();
        assert_eq!(run(&scn, asmc).unwrap_err().name, "filter_omega");
        let apid = Apid::new(ApidParams::DEFAULT).unwrap();
        assert_eq!(run(&scn, apid).unwrap_err().name, "filter_omega");
        // PPASMC's forward-Euler ρ_c update already refuses 5 ms.
        let scn5 = Scenario {
            control_step: 5e-3,
            ..scn
        };
        let pp = Ppasmc::new(PpasmcParams::DEFAULT).unwrap();
        assert_eq!(run(&scn5, pp.clone()).unwrap_err().name, "C_1");
        // run_unchecked lets a study go ahead anyway.
        assert!(run_unchecked(&scn5, pp, |_, _| {}).is_ok());
    }

    #[test]
    fn guarded_asmc_stays_upright_and_bounded_under_the_printed_limits() {
        let (scn, lp) = printed_20s();
        let mut k_max_seen = 0.0f64;
        let base = AsmcParams {
            loop_params: lp,
            gain_guard: GainGuard::None,
            ..AsmcParams::DEFAULT
        };
        let guarded = AsmcParams {
            gain_guard: GainGuard::Projection,
            k_max: 2.0,
            ..base
        };
        let r = run_observed(&scn, Asmc::new(guarded).unwrap(), |_, c: &Asmc| {
            k_max_seen = c.k_hat().iter().fold(k_max_seen, |m, v| m.max(*v));
        })
        .unwrap();
        let (tilt, ez, ok) = upright_and_bounded(&scn, &r);
        assert!(ok && tilt < 0.5 && ez < 12.0, "tilt {tilt}, |e_z| {ez}");
        assert!(k_max_seen <= 2.0);
        // Without the guard K̂ winds up (to ~700) and the z error grows past 12 m.
        let mut k_unguarded = 0.0f64;
        let r = run_observed(&scn, Asmc::new(base).unwrap(), |_, c: &Asmc| {
            k_unguarded = c.k_hat().iter().fold(k_unguarded, |m, v| m.max(*v));
        })
        .unwrap();
        let (_, ez, _) = upright_and_bounded(&scn, &r);
        assert!(
            ez > 12.0 && k_unguarded > 100.0,
            "|e_z| {ez}, K̂ {k_unguarded}"
        );
    }

    #[test]
    fn guarded_apid_stays_upright_and_bounded_under_the_printed_limits() {
        let (scn, lp) = printed_20s();
        let base = ApidParams {
            loop_params: lp,
            anti_windup: IntegratorGuard::None,
            ..ApidParams::DEFAULT
        };
        for guard in [
            IntegratorGuard::BackCalculation,
            IntegratorGuard::ConditionalIntegration,
        ] {
            let p = ApidParams {
                anti_windup: guard,
                ..base
            };
            let mut integ = 0.0f64;
            let r = run_observed(&scn, Apid::new(p).unwrap(), |_, c: &Apid| {
                integ = c.integral().iter().fold(integ, |m, v| m.max(v.abs()));
            })
            .unwrap();
            let (tilt, ez, ok) = upright_and_bounded(&scn, &r);
            assert!(
                ok && tilt < 0.8 && ez < 12.0,
                "{guard:?}: tilt {tilt}, |e_z| {ez}"
            );
            assert!(integ < 5.0, "{guard:?}: |∫e| {integ}");
        }
        // Without anti-windup ∫e winds up (to ~430 m·s) and the z error passes 60 m.
        let mut integ = 0.0f64;
        let r = run_observed(&scn, Apid::new(base).unwrap(), |_, c: &Apid| {
            integ = c.integral().iter().fold(integ, |m, v| m.max(v.abs()));
        })
        .unwrap();
        let (_, ez, _) = upright_and_bounded(&scn, &r);
        assert!(ez > 60.0 && integ > 100.0, "|e_z| {ez}, |∫e| {integ}");
    }
}
