//! The native PPASMC closed loop (`scenario::run` of the comparison scenario with the default
//! PPASMC) for the Python benchmark driver and the port tests.
//!
//! `cargo run --release --example loop_timer -- [--duration S] MODE`
//!
//! - `--metrics`: one run of S simulated seconds (default 20); prints one JSON line with the
//!   RMSE/IAE of x, y, z, ψ over the samples with t < min(10, S) (Trace::table_metrics), the
//!   state at the last sample and the outcome. Used by tests/python/test_ports.py.
//! - `--serve`: a line protocol on stdin/stdout, used by bench/compare.py. On start (after
//!   one warm-up run) it prints `{"ready": true, ...}`; then `time N` runs `scenario::run` N
//!   times and prints `{"times_s": [...]}` (wall time of each run), `metrics` prints the JSON
//!   of `--metrics`, `quit` ends it. Each run builds its controller from the parameters and
//!   keeps its full trace, as `scenario::run` does (the campaigns' native runner,
//!   `qf_run_case`, runs the master of `model::master` and keeps no trace).
//! - `--time N`: N timed runs after a warm-up, one `{"times_s": [...]}` line.
//! - `--batch L` (with any mode): each run is `core::batch::run_batch_summaries` of L cases
//!   in lock-step instead of one `scenario::run`: case 0 is the comparison scenario, the others
//!   the same with the plant mass changed by up to ±10 % (so that the lanes differ); the
//!   greeting says `"cases": L`, and `--metrics` / `metrics` report case 0. The batch keeps
//!   each case's summary and last state, not its trace: what a campaign reads, and what the
//!   numba port keeps (its tracking errors). `--traces` with `--batch`: `run_batch` instead,
//!   every case's full trace recorded.

use quadfmu::core::batch::{self, BatchCase};
use quadfmu::core::ppasmc::{Ppasmc, PpasmcParams};
use quadfmu::core::scenario::{self, Outcome, Scenario, PAPER_DURATION};
use std::hint::black_box;
use std::io::{BufRead, Write};
use std::time::Instant;

fn scenario_of(duration: f64) -> Scenario {
    Scenario {
        duration,
        ..Scenario::comparison()
    }
}

/// The cases of a batch of `lanes` (see the module docs).
fn batch_cases(scn: &Scenario, lanes: usize) -> Vec<BatchCase> {
    (0..lanes)
        .map(|k| {
            let mut s = *scn;
            if k > 0 {
                // Distinct masses within ±10 %, none the nominal one: +3.3 %, −6.7 %, +10 % for 4.
                let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
                s.plant.m *= 1.0 + sign * 0.1 * k as f64 / (lanes - 1).max(1) as f64;
            }
            BatchCase::of(&s, PpasmcParams::default())
        })
        .collect()
}

/// What a run is: one `scenario::run`, or a batch of `lanes` cases keeping their traces or
/// only their summaries.
#[derive(Debug, Clone, Copy)]
enum Loop {
    Single,
    Batch { lanes: usize, traces: bool },
}

impl Loop {
    fn name(self) -> &'static str {
        match self {
            Loop::Single => "rust",
            Loop::Batch { .. } => "rust-batched",
        }
    }

    fn cases(self) -> usize {
        match self {
            Loop::Single => 1,
            Loop::Batch { lanes, .. } => lanes,
        }
    }
}

/// The metrics window of a run of `scn`: the samples with t < min(10 s, duration).
fn until(scn: &Scenario) -> f64 {
    PAPER_DURATION.min(scn.duration)
}

/// One run: `scenario::run` as the native runner makes it, or a batch; returns its wall time,
/// s.
fn timed_run(scn: &Scenario, how: Loop) -> f64 {
    let start = Instant::now();
    let completed = |o: &Outcome| assert!(matches!(o, Outcome::Completed), "{o:?}");
    match how {
        Loop::Batch { lanes, traces } => {
            let cases = batch_cases(black_box(scn), lanes);
            let (h, d) = (scn.control_step, scn.duration);
            if traces {
                let runs = batch::run_batch(&cases, d, h);
                black_box(&runs);
                let dt = start.elapsed().as_secs_f64();
                runs.iter()
                    .for_each(|r| completed(&r.as_ref().expect("valid cases").outcome));
                dt
            } else {
                let runs = batch::run_batch_summaries(&cases, d, h, until(scn));
                black_box(&runs);
                let dt = start.elapsed().as_secs_f64();
                runs.iter()
                    .for_each(|r| completed(&r.as_ref().expect("valid cases").summary.outcome));
                dt
            }
        }
        Loop::Single => {
            let ctrl = Ppasmc::new(black_box(PpasmcParams::default())).expect("default parameters");
            let run = scenario::run(black_box(scn), ctrl).expect("valid scenario");
            black_box(&run);
            let dt = start.elapsed().as_secs_f64();
            completed(&run.outcome);
            dt
        }
    }
}

fn metrics_json(scn: &Scenario, how: Loop) -> serde_json::Value {
    let (h, d) = (scn.control_step, scn.duration);
    let (m, last, steps, outcome) = match how {
        Loop::Batch {
            lanes,
            traces: false,
        } => {
            let c = batch::run_batch_summaries(&batch_cases(scn, lanes), d, h, until(scn))
                .swap_remove(0)
                .expect("valid cases");
            let s = c.summary;
            let steps = (s.duration / h).round() as usize;
            (s.table, c.last_state, steps, s.outcome)
        }
        _ => {
            let run = if let Loop::Batch { lanes, .. } = how {
                batch::run_batch(&batch_cases(scn, lanes), d, h)
                    .swap_remove(0)
                    .expect("valid cases")
            } else {
                let ctrl = Ppasmc::new(PpasmcParams::default()).expect("default parameters");
                scenario::run(scn, ctrl).expect("valid scenario")
            };
            let m = run.trace.table_metrics(until(scn), h);
            (
                m,
                run.trace.state.last().copied(),
                run.trace.t.len(),
                run.outcome,
            )
        }
    };
    serde_json::json!({
        "name": how.name(),
        "duration": scn.duration,
        "until": until(scn),
        "steps": steps,
        "rmse": m.rmse,
        "iae": m.iae,
        "last_state": last.map(|s| s.to_array().to_vec()),
        "outcome": format!("{outcome:?}"),
    })
}

fn times_json(scn: &Scenario, n: usize, how: Loop) -> serde_json::Value {
    let times: Vec<f64> = (0..n).map(|_| timed_run(scn, how)).collect();
    serde_json::json!({ "times_s": times })
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut duration = 20.0;
    let mut mode = None;
    let mut reps = 0usize;
    let mut lanes = 0usize;
    let mut traces = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--duration" => {
                duration = it
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--duration needs a number of seconds")
            }
            "--metrics" | "--serve" => mode = Some(a.clone()),
            "--traces" => traces = true,
            "--batch" => {
                lanes = it
                    .next()
                    .and_then(|v| v.parse().ok())
                    .filter(|&l| l > 0)
                    .expect("--batch needs a number of cases")
            }
            "--time" => {
                mode = Some(a.clone());
                reps = it
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--time needs a count");
            }
            other => {
                eprintln!("loop_timer: unknown argument {other:?}");
                std::process::exit(2);
            }
        }
    }
    let scn = scenario_of(duration);
    let how = match (lanes, traces) {
        (0, false) => Loop::Single,
        (0, true) => usage(),
        (lanes, traces) => Loop::Batch { lanes, traces },
    };
    match mode.as_deref() {
        Some("--metrics") => println!("{}", metrics_json(&scn, how)),
        Some("--time") => {
            timed_run(&scn, how);
            println!("{}", times_json(&scn, reps, how));
        }
        Some("--serve") => serve(&scn, how),
        _ => usage(),
    }
}

fn usage() -> ! {
    eprintln!(
        "usage: loop_timer [--duration S] [--batch L [--traces]] (--metrics | --serve | --time N)"
    );
    std::process::exit(2);
}

fn serve(scn: &Scenario, how: Loop) {
    let setup = timed_run(scn, how);
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let say = |out: &mut std::io::StdoutLock, v: serde_json::Value| {
        writeln!(out, "{v}")
            .and_then(|_| out.flush())
            .expect("stdout");
    };
    say(
        &mut out,
        serde_json::json!({
            "ready": true,
            "name": how.name(),
            "version": env!("CARGO_PKG_VERSION"),
            "setup_s": setup,
            "steps": scn.steps(),
            "cases": how.cases(),
        }),
    );
    for line in std::io::stdin().lock().lines() {
        let line = line.expect("stdin");
        let cmd: Vec<&str> = line.split_whitespace().collect();
        match cmd.as_slice() {
            [] => continue,
            ["time", n] => match n.parse() {
                Ok(n) => say(&mut out, times_json(scn, n, how)),
                Err(_) => say(&mut out, serde_json::json!({ "error": "time N" })),
            },
            ["metrics"] => say(&mut out, metrics_json(scn, how)),
            ["quit"] => return,
            _ => say(
                &mut out,
                serde_json::json!({ "error": format!("unknown command {line:?}") }),
            ),
        }
    }
}
