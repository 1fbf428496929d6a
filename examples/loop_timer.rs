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
//! - `--batch L` (with any mode): each run is `core::batch::run_batch` of L cases in
//!   lock-step instead of one `scenario::run`: case 0 is the comparison scenario, the others
//!   the same with the plant mass changed by up to ±10 % (so that the lanes differ); the
//!   greeting says `"cases": L`, and `--metrics` / `metrics` report case 0.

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

/// One run: `scenario::run` as the native runner makes it, or a batch of `lanes` cases;
/// returns its wall time, s.
fn timed_run(scn: &Scenario, lanes: usize) -> f64 {
    let start = Instant::now();
    if lanes > 0 {
        let cases = batch_cases(black_box(scn), lanes);
        let runs = batch::run_batch(&cases, scn.duration, scn.control_step);
        black_box(&runs);
        let dt = start.elapsed().as_secs_f64();
        for r in &runs {
            let r = r.as_ref().expect("valid cases");
            assert!(matches!(r.outcome, Outcome::Completed), "{:?}", r.outcome);
        }
        return dt;
    }
    let ctrl = Ppasmc::new(black_box(PpasmcParams::default())).expect("default parameters");
    let run = scenario::run(black_box(scn), ctrl).expect("valid scenario");
    black_box(&run);
    let dt = start.elapsed().as_secs_f64();
    assert!(
        matches!(run.outcome, Outcome::Completed),
        "{:?}",
        run.outcome
    );
    dt
}

fn metrics_json(scn: &Scenario, lanes: usize) -> serde_json::Value {
    let run = if lanes > 0 {
        let cases = batch_cases(scn, lanes);
        batch::run_batch(&cases, scn.duration, scn.control_step)
            .swap_remove(0)
            .expect("valid cases")
    } else {
        let ctrl = Ppasmc::new(PpasmcParams::default()).expect("default parameters");
        scenario::run(scn, ctrl).expect("valid scenario")
    };
    let until = PAPER_DURATION.min(scn.duration);
    let m = run.trace.table_metrics(until, scn.control_step);
    let last = run.trace.state.last().map(|s| s.to_array().to_vec());
    serde_json::json!({
        "name": if lanes > 0 { "rust-batched" } else { "rust" },
        "duration": scn.duration,
        "until": until,
        "steps": run.trace.t.len(),
        "rmse": m.rmse,
        "iae": m.iae,
        "last_state": last,
        "outcome": format!("{:?}", run.outcome),
    })
}

fn times_json(scn: &Scenario, n: usize, lanes: usize) -> serde_json::Value {
    let times: Vec<f64> = (0..n).map(|_| timed_run(scn, lanes)).collect();
    serde_json::json!({ "times_s": times })
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut duration = 20.0;
    let mut mode = None;
    let mut reps = 0usize;
    let mut lanes = 0usize;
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
    match mode.as_deref() {
        Some("--metrics") => println!("{}", metrics_json(&scn, lanes)),
        Some("--time") => {
            timed_run(&scn, lanes);
            println!("{}", times_json(&scn, reps, lanes));
        }
        Some("--serve") => serve(&scn, lanes),
        _ => {
            eprintln!(
                "usage: loop_timer [--duration S] [--batch L] (--metrics | --serve | --time N)"
            );
            std::process::exit(2);
        }
    }
}

fn serve(scn: &Scenario, lanes: usize) {
    let setup = timed_run(scn, lanes);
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
            "name": if lanes > 0 { "rust-batched" } else { "rust" },
            "version": env!("CARGO_PKG_VERSION"),
            "setup_s": setup,
            "steps": scn.steps(),
            "cases": lanes.max(1),
        }),
    );
    for line in std::io::stdin().lock().lines() {
        let line = line.expect("stdin");
        let cmd: Vec<&str> = line.split_whitespace().collect();
        match cmd.as_slice() {
            [] => continue,
            ["time", n] => match n.parse() {
                Ok(n) => say(&mut out, times_json(scn, n, lanes)),
                Err(_) => say(&mut out, serde_json::json!({ "error": "time N" })),
            },
            ["metrics"] => say(&mut out, metrics_json(scn, lanes)),
            ["quit"] => return,
            _ => say(
                &mut out,
                serde_json::json!({ "error": format!("unknown command {line:?}") }),
            ),
        }
    }
}
