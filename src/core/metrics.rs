//! The paper's error indices, eqs. (37)–(38), and convergence times.

use serde::{Deserialize, Serialize};

/// The running sums of eqs. (37)–(38) over the samples of one error, in sample order (the
/// slice functions below and a run's summary, sample by sample, share them: the same figures
/// to the bit).
#[derive(Debug, Clone, Copy)]
pub struct ErrorSums {
    squares: f64,
    abs: f64,
    n: usize,
}

impl Default for ErrorSums {
    /// No samples. The sums start at −0.0, as `Iterator::sum` of `f64` does, so that an empty
    /// window's IAE is the −0.0 it always was.
    fn default() -> Self {
        Self {
            squares: -0.0,
            abs: -0.0,
            n: 0,
        }
    }
}

impl ErrorSums {
    pub fn push(&mut self, e: f64) {
        self.squares += e * e;
        self.abs += e.abs();
        self.n += 1;
    }
    /// RMSE of eq. (37); 0 without samples.
    pub fn rmse(&self) -> f64 {
        if self.n == 0 {
            return 0.0;
        }
        (self.squares / self.n as f64).sqrt()
    }
    /// IAE of eq. (38), `∫|e| dt`, as the rectangle sum over samples spaced `dt` apart.
    pub fn iae(&self, dt: f64) -> f64 {
        self.abs * dt
    }
}

fn sums(e: &[f64]) -> ErrorSums {
    let mut s = ErrorSums::default();
    e.iter().for_each(|&v| s.push(v));
    s
}

/// RMSE of eq. (37) over the samples `e_k = y_k − y_d,k`.
pub fn rmse(e: &[f64]) -> f64 {
    sums(e).rmse()
}

/// IAE of eq. (38), `∫|e| dt`, as the rectangle sum over samples spaced `dt` apart (the same
/// samples as the RMSE).
pub fn iae(e: &[f64], dt: f64) -> f64 {
    sums(e).iae(dt)
}

/// The last exit of an error from a band, sample by sample: the convergence time is the first
/// sample time after which |e| stays within the band to the end.
#[derive(Debug, Clone, Copy, Default)]
pub struct BandExit {
    /// The last sample pushed was outside the band.
    outside: bool,
    /// Some sample was outside the band.
    ever_outside: bool,
    /// The time of the sample after the last one outside.
    back_at: Option<f64>,
}

impl BandExit {
    pub fn push(&mut self, t: f64, e: f64, band: f64) {
        if self.outside {
            self.back_at = Some(t);
        }
        self.outside = e.abs() > band;
        self.ever_outside |= self.outside;
    }
    /// The convergence time, given the first sample's time; `None` if the last sample is
    /// outside the band (or there was none).
    pub fn time(&self, first: Option<f64>) -> Option<f64> {
        match (self.outside, self.ever_outside) {
            (true, _) => None,
            (false, false) => first,
            (false, true) => self.back_at,
        }
    }
}

/// The axes of Tables 1–2.
pub const TABLE_AXES: [&str; 4] = ["x", "y", "z", "psi"];

/// RMSE and IAE per axis of Tables 1–2 (x, y, z, ψ) and their averages, as the paper reports.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TableMetrics {
    /// RMSE of x, y, z (m) and ψ (rad).
    pub rmse: [f64; 4],
    /// IAE of x, y, z (m·s) and ψ (rad·s).
    pub iae: [f64; 4],
    pub rmse_avg: f64,
    pub iae_avg: f64,
}

impl TableMetrics {
    /// From the error series of x, y, z, ψ sampled every `dt`.
    pub fn from_errors(errors: [&[f64]; 4], dt: f64) -> Self {
        Self::from_sums(errors.map(sums), dt)
    }

    /// From the running sums of x, y, z and ψ over samples `dt` apart.
    pub fn from_sums(sums: [ErrorSums; 4], dt: f64) -> Self {
        let rmse = sums.map(|s| s.rmse());
        let iae = sums.map(|s| s.iae(dt));
        Self {
            rmse,
            iae,
            rmse_avg: rmse.iter().sum::<f64>() / 4.0,
            iae_avg: iae.iter().sum::<f64>() / 4.0,
        }
    }
}

/// Tables 1–2 of the paper, for comparison.
pub mod paper {
    use super::TableMetrics;
    use crate::core::ControllerKind;

    /// The paper's figures for a controller (Table 1: RMSE, Table 2: IAE).
    #[allow(clippy::approx_constant)] // 0.4343 is APID's average IAE, not log10(e)
    pub fn table(kind: ControllerKind) -> TableMetrics {
        let (rmse, rmse_avg, iae, iae_avg) = match kind {
            ControllerKind::Ppasmc => (
                [0.1507, 0.0957, 0.1284, 0.0729],
                0.1119,
                [0.4772, 0.2874, 0.3977, 0.1707],
                0.3332,
            ),
            ControllerKind::Asmc => (
                [0.1885, 0.1082, 0.1508, 0.1017],
                0.1373,
                [0.7394, 0.4002, 0.5697, 0.3206],
                0.5075,
            ),
            ControllerKind::Apid => (
                [0.1799, 0.1002, 0.1449, 0.0887],
                0.1284,
                [0.6599, 0.3295, 0.5095, 0.2381],
                0.4343,
            ),
        };
        TableMetrics {
            rmse,
            iae,
            rmse_avg,
            iae_avg,
        }
    }

    /// Convergence times stated in section 4: (position, attitude), s.
    pub fn convergence(kind: ControllerKind) -> (f64, f64) {
        match kind {
            ControllerKind::Ppasmc => (1.5, 1.0),
            ControllerKind::Asmc => (2.5, 3.0),
            ControllerKind::Apid => (2.0, 2.5),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rmse_and_iae_of_known_series() {
        assert_eq!(rmse(&[3.0, -4.0]), (12.5f64).sqrt());
        assert_eq!(iae(&[1.0, -2.0, 3.0], 0.5), 3.0);
        assert_eq!(rmse(&[]), 0.0);
        // the empty sum of `Iterator::sum`, to the bit
        let empty: [f64; 0] = [];
        assert_eq!(
            iae(&empty, 0.5).to_bits(),
            (empty.iter().sum::<f64>() * 0.5).to_bits()
        );
    }

    /// The first sample time after which |e| stays within `band` to the end.
    fn convergence_time(t: &[f64], e: &[f64], band: f64) -> Option<f64> {
        let mut exit = BandExit::default();
        t.iter().zip(e).for_each(|(&t, &e)| exit.push(t, e, band));
        exit.time(t.first().copied())
    }

    #[test]
    fn convergence_time_is_the_last_exit_from_the_band() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        assert_eq!(
            convergence_time(&t, &[1.0, 0.0, 1.0, 0.0, 0.0], 0.5),
            Some(3.0)
        );
        assert_eq!(convergence_time(&t, &[0.0; 5], 0.5), Some(0.0));
        assert_eq!(convergence_time(&t, &[0.0, 0.0, 0.0, 0.0, 1.0], 0.5), None);
        assert_eq!(convergence_time(&[], &[], 0.5), None);
    }

    #[test]
    fn paper_averages_are_the_means_of_the_tables() {
        for k in crate::core::ControllerKind::ALL {
            let m = paper::table(k);
            assert!((m.rmse.iter().sum::<f64>() / 4.0 - m.rmse_avg).abs() < 1e-4);
            assert!((m.iae.iter().sum::<f64>() / 4.0 - m.iae_avg).abs() < 1e-4);
        }
    }
}
