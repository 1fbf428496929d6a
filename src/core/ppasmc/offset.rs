//! The offset function β(t) of eq. (7) and its first two derivatives.

/// `β(t) = [1 − tanh(t/(T_s − t))] e^{t/T_s}` for `0 ≤ t < T_s`, 0 after (eq. (7)).
/// Returns `[β, β̇, β̈]` (1, 1/s, 1/s²). β(0) = 1, β̇(0) = 0, and β, β̇, β̈ all tend to 0 at
/// T_s, so the function is C² across T_s. `t_s` in s.
pub fn beta(t: f64, t_s: f64) -> [f64; 3] {
    if t >= t_s {
        return [0.0; 3];
    }
    let t = t.max(0.0);
    let gap = t_s - t;
    let u = t / gap;
    if u > 350.0 {
        // 1 − tanh(u) < 1e-304: β and its derivatives are 0 to double precision.
        return [0.0; 3];
    }
    let du = t_s / (gap * gap);
    let ddu = 2.0 * t_s / (gap * gap * gap);
    // 1 − tanh u = 2/(e^{2u} + 1) without cancellation; sech² u = (1 − tanh u)(1 + tanh u).
    let omt = 2.0 / ((2.0 * u).exp() + 1.0);
    let tanh = 1.0 - omt;
    let sech2 = omt * (2.0 - omt);
    let e = (t / t_s).exp();
    let b = omt * e;
    let db = e * (-sech2 * du + omt / t_s);
    let ddb = e
        * (2.0 * sech2 * tanh * du * du - sech2 * ddu - 2.0 * sech2 * du / t_s + omt / (t_s * t_s));
    [b, db, ddb]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_at_one_with_zero_slope() {
        let [b, db, _] = beta(0.0, 1.5);
        assert_eq!(b, 1.0);
        assert!(db.abs() < 1e-15);
    }

    #[test]
    fn continuous_at_t_s() {
        let t_s = 1.5;
        let before = beta(t_s - 1e-3, t_s);
        let after = beta(t_s, t_s);
        for k in 0..3 {
            assert!((before[k] - after[k]).abs() < 1e-12, "{k}: {before:?}");
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let t_s = 1.5;
        for &t in &[0.1, 0.5, 0.9, 1.2] {
            let h = 1e-6;
            let (m, p) = (beta(t - h, t_s), beta(t + h, t_s));
            let [_, db, ddb] = beta(t, t_s);
            assert!(((p[0] - m[0]) / (2.0 * h) - db).abs() < 1e-6, "t = {t}");
            assert!(((p[1] - m[1]) / (2.0 * h) - ddb).abs() < 1e-5, "t = {t}");
        }
    }

    #[test]
    fn decreases_monotonically_to_zero() {
        let mut prev = 1.0;
        for k in 1..=150 {
            let b = beta(k as f64 * 0.01, 1.5)[0];
            assert!(b <= prev && b >= 0.0);
            prev = b;
        }
        assert_eq!(prev, 0.0);
    }
}
