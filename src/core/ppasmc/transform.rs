//! The error transformation of eq. (11) and the derivatives of eqs. (13)–(14).

/// Largest |b| used in eq. (11). Inside the envelope |b| < 1; a sampled loop can leave it, and
/// eq. (11) is undefined there, so b is clamped and the violation reported.
pub const B_MAX: f64 = 0.999;

/// The transformed error and what eqs. (13)–(14) need of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transformed {
    /// `b = e_n/ρ` after clamping to ±[`B_MAX`].
    pub b: f64,
    /// `e_ρ = ½ ln((1 + b)/(1 − b))` (eq. (11)).
    pub e_rho: f64,
    /// `a = (1/(2ρ)) (1/(1 + b) + 1/(1 − b))` (eq. (13)), 1/unit of e_n.
    pub a: f64,
    /// `c = e_n ρ̇/ρ` (eq. (13)).
    pub c: f64,
    /// `ė_ρ = a (ė_n − c)` (eq. (13)).
    pub de_rho: f64,
    /// `ċ = (ė_n ρ̇ + e_n ρ̈)/ρ − e_n ρ̇²/ρ²` (eq. (14)).
    pub dc: f64,
    /// True when |e_n/ρ| ≥ 1 (the error is outside the envelope) and b was clamped.
    pub violated: bool,
}

/// Eqs. (11), (13), (14) for the offset error `e_n`, its rate, and `[ρ, ρ̇, ρ̈]`.
pub fn transform(e_n: f64, de_n: f64, rho: [f64; 3]) -> Transformed {
    let [r, dr, ddr] = rho;
    let raw = e_n / r;
    let violated = raw.abs() >= 1.0;
    let b = raw.clamp(-B_MAX, B_MAX);
    let e_rho = 0.5 * ((1.0 + b) / (1.0 - b)).ln();
    let a = 1.0 / (2.0 * r) * (1.0 / (1.0 + b) + 1.0 / (1.0 - b));
    let c = e_n * dr / r;
    let de_rho = a * (de_n - c);
    let dc = (de_n * dr + e_n * ddr) / r - e_n * dr * dr / (r * r);
    Transformed {
        b,
        e_rho,
        a,
        c,
        de_rho,
        dc,
        violated,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn odd_and_finite_inside_the_envelope() {
        let rho = [0.5, -0.2, 0.1];
        for k in -99..=99 {
            let e = 0.5 * k as f64 / 100.0;
            let p = transform(e, 0.3, rho);
            let n = transform(-e, -0.3, rho);
            assert!(p.e_rho.is_finite() && p.a.is_finite() && !p.violated);
            assert!((p.e_rho + n.e_rho).abs() < 1e-12);
            assert!((p.de_rho + n.de_rho).abs() < 1e-9);
        }
        assert_eq!(transform(0.0, 0.0, rho).e_rho, 0.0);
    }

    #[test]
    fn de_rho_is_the_time_derivative_of_e_rho() {
        // e_n(t) = 0.2 sin t, ρ(t) = 1 + 0.5 cos t.
        let at = |t: f64| {
            let rho = [1.0 + 0.5 * t.cos(), -0.5 * t.sin(), -0.5 * t.cos()];
            transform(0.2 * t.sin(), 0.2 * t.cos(), rho)
        };
        let (t, h) = (0.7, 1e-6);
        let num = (at(t + h).e_rho - at(t - h).e_rho) / (2.0 * h);
        assert!((num - at(t).de_rho).abs() < 1e-8);
        let num_c = (at(t + h).c - at(t - h).c) / (2.0 * h);
        assert!((num_c - at(t).dc).abs() < 1e-8);
    }

    #[test]
    fn outside_the_envelope_is_clamped_and_flagged() {
        let t = transform(2.0, 0.0, [1.0, 0.0, 0.0]);
        assert!(t.violated && t.b == B_MAX && t.e_rho.is_finite());
    }
}
