//! PPASMC channels evaluated `N` at a time (issue 13): eqs. (6)–(18), (20)–(21), (24)–(26)
//! and (30) of one channel on each lane, with the transcendental functions of
//! [`crate::core::fastmath`]. A lane is a channel of one controller (the single run packs
//! x, y, z, ψ, then φ, θ) or the same channel of `N` controllers (the batched runner): every
//! lane computes exactly what it would alone, so both give the same bits.
//!
//! The order of operations is that of the scalar reference ([`super::Ppasmc::channel`])
//! except where noted: `a` of eq. (13) as `1/(ρ(1 + b)(1 − b))` (one division instead of
//! three); `1/ρ`, `1/(1 − |b|)`, `−1/(2 width²)`, `l/n^{1−Δ}` and `1/g` (m or I) once and
//! multiplied by; `tanh(w)` and `e^{−2|w|}` of `ln cosh w` from one `expm1`; `|e|^{p/q}` and
//! χ(s) as `exp(y ln x)`; `|s|^γ` as `|s|^k √|s|` where γ is a half-integer
//! ([`half_integer_pow`]), as `exp(γ ln|s|)` with χ's `ln|s|` otherwise; the RBF nodes by
//! [`rbf_hidden`]'s recurrence.

use super::envelope::{CompensationDenominator, RhoCGuard};
use super::observer::{RbfInput, MAX_NODES};
use super::reaching_law::ChiForm;
use super::transform::B_MAX;
use super::PpasmcParams;
use crate::core::fastmath::{self as fm, Float, Lanes, Mask, M, V};

/// The parameters of `N` channels, lane by lane. The options (denominator, RBF input and
/// node count, χ form) are shared.
#[derive(Debug, Clone, Copy)]
pub struct LaneParams<const N: usize> {
    rho_0: V<N>,
    rho_inf: V<N>,
    eta: V<N>,
    floor_on: M<N>,
    floor: V<N>,
    c_1: V<N>,
    c_2: V<N>,
    compensation: CompensationDenominator,
    k_s1: V<N>,
    k_s3: V<N>,
    k_s4: V<N>,
    ratio: V<N>,
    ln_k_s2: V<N>,
    nodes: usize,
    centre: [V<N>; MAX_NODES],
    /// −1/(2 width²).
    neg_inv_w2: V<N>,
    /// [`recurrence`] of the lanes' parameters.
    recurrence: bool,
    /// Δ/width², Δ the spacing of the centres.
    rbf_slope: V<N>,
    /// `e^{−Δ²(2j − 1)/width²}`, j ≥ 1.
    rbf_q: [V<N>; MAX_NODES],
    input: RbfInput,
    mu: V<N>,
    sigma1: V<N>,
    sigma2: V<N>,
    n: V<N>,
    ln_n: V<N>,
    /// `l/n^{1−Δ}` of eq. (20).
    l_over_n_pow: V<N>,
    /// `1/g` of eq. (3): m for x, y, z; I_x, I_y, I_z for φ, θ, ψ (eq. (30) multiplies by it).
    inv_g: V<N>,
    v: V<N>,
    delta: V<N>,
    epsilon: V<N>,
    gamma: V<N>,
    /// `Some(k)` if γ = k/2 (k ≤ [`MAX_HALVES`]): `|s|^γ` by [`half_integer_pow`].
    gamma_halves: Option<u32>,
    k_chi: V<N>,
    chi: ChiForm,
    k_xi: V<N>,
    rho_c_guard: RhoCGuard,
    rho_c_max: V<N>,
    rho_c_sigma: V<N>,
}

impl<const N: usize> LaneParams<N> {
    /// Channel `channel[k]` of controller `params[k]` on lane `k`. `None` if the lanes'
    /// options differ (the batched runner groups cases by them).
    pub fn new(params: [&PpasmcParams; N], channel: [usize; N]) -> Option<Self> {
        let p0 = params[0];
        let same = params.iter().all(|p| {
            p.compensation == p0.compensation
                && p.rbf.input == p0.rbf.input
                && p.rbf.nodes == p0.rbf.nodes
                && p.reaching_law.chi == p0.reaching_law.chi
                && p.rho_c_guard == p0.rho_c_guard
                && halves(p.reaching_law.gamma) == halves(p0.reaching_law.gamma)
                && recurrence(p) == recurrence(p0)
        });
        if !same {
            return None;
        }
        let lane = |f: &dyn Fn(&PpasmcParams, usize) -> f64| {
            V(std::array::from_fn(|k| f(params[k], channel[k])))
        };
        let nodes = p0.rbf.nodes;
        Some(LaneParams {
            rho_0: lane(&|p, i| p.rho_0[i]),
            rho_inf: lane(&|p, i| p.rho_inf[i]),
            eta: lane(&|p, i| p.eta[i]),
            floor_on: M::from_bools(std::array::from_fn(|k| params[k].rho_floor_fraction > 0.0)),
            floor: lane(&|p, i| p.rho_floor_fraction * p.rho_inf[i]),
            c_1: lane(&|p, _| p.c_1),
            c_2: lane(&|p, _| p.c_2),
            compensation: p0.compensation,
            k_s1: lane(&|p, _| p.surface.k_s1),
            k_s3: lane(&|p, _| p.surface.k_s3),
            k_s4: lane(&|p, _| p.surface.k_s4),
            ratio: lane(&|p, _| p.surface.p as f64 / p.surface.q as f64),
            ln_k_s2: lane(&|p, _| p.surface.k_s2.ln()),
            nodes,
            centre: std::array::from_fn(|j| {
                lane(&|p, _| {
                    if j < p.rbf.nodes {
                        p.rbf.centre(j)
                    } else {
                        0.0
                    }
                })
            }),
            neg_inv_w2: lane(&|p, _| -1.0 / (2.0 * p.rbf.width * p.rbf.width)),
            recurrence: recurrence(p0),
            rbf_slope: lane(&|p, _| p.rbf.spacing() / (p.rbf.width * p.rbf.width)),
            rbf_q: std::array::from_fn(|j| {
                lane(&|p, _| {
                    let (d, w) = (p.rbf.spacing(), p.rbf.width);
                    if j == 0 {
                        1.0 // unused
                    } else {
                        (-d * d * (2.0 * j as f64 - 1.0) / (w * w)).exp()
                    }
                })
            }),
            input: p0.rbf.input,
            mu: lane(&|p, _| p.rbf.mu),
            sigma1: lane(&|p, _| p.rbf.sigma1),
            sigma2: lane(&|p, _| p.rbf.sigma2),
            n: lane(&|p, _| p.reaching_law.n),
            ln_n: lane(&|p, _| p.reaching_law.n.ln()),
            l_over_n_pow: lane(&|p, _| {
                let r = &p.reaching_law;
                r.l / r.n.powf(1.0 - r.delta_exp)
            }),
            inv_g: lane(&|p, i| {
                let lp = &p.loop_params;
                if i < 3 {
                    lp.m
                } else {
                    lp.inertia[i - 3]
                }
            }),
            v: lane(&|p, _| p.reaching_law.v),
            delta: lane(&|p, _| p.reaching_law.delta),
            epsilon: lane(&|p, _| p.reaching_law.epsilon),
            gamma: lane(&|p, _| p.reaching_law.gamma),
            gamma_halves: halves(p0.reaching_law.gamma),
            k_chi: lane(&|p, _| p.reaching_law.n / p.reaching_law.delta_exp),
            chi: p0.reaching_law.chi,
            k_xi: lane(&|p, _| p.k_xi),
            rho_c_guard: p0.rho_c_guard,
            rho_c_max: lane(&|p, i| p.rho_c_max[i]),
            rho_c_sigma: lane(&|p, _| p.rho_c_sigma),
        })
    }
}

/// What `N` channels see at a sample.
#[derive(Debug, Clone, Copy)]
pub struct LaneInputs<const N: usize> {
    pub x1: V<N>,
    pub x2: V<N>,
    /// `[x1d, ẋ1d, ẍ1d]`.
    pub desired: [V<N>; 3],
    pub e1_0: V<N>,
    /// f of eq. (3).
    pub f: V<N>,
    /// β, β̇, β̈ of eq. (7).
    pub beta: [V<N>; 3],
    pub rho_c: V<N>,
    pub xi: V<N>,
    pub w_hat: [V<N>; MAX_NODES],
    pub lambda_hat: V<N>,
    /// Whether the input that the ρ_c guard watches saturated at the last committed sample
    /// ([`super::Ppasmc::guard_saturated`]).
    pub saturated: [bool; N],
}

/// What `N` channels compute at a sample (the fields of `ChannelEval`, lane by lane).
#[derive(Debug, Clone, Copy)]
pub struct LaneEval<const N: usize> {
    pub u: V<N>,
    pub e1: V<N>,
    pub s: V<N>,
    pub d_hat: V<N>,
    pub lower: V<N>,
    pub upper: V<N>,
    pub violated: M<N>,
    pub d_rho_c: V<N>,
    pub rho_c1: V<N>,
    pub kappa: V<N>,
    pub d_w_hat: [V<N>; MAX_NODES],
    pub d_lambda_hat: V<N>,
}

impl<const N: usize> LaneEval<N> {
    /// Every field 0 (a slot written before it is read).
    pub(crate) const ZERO: Self = {
        let z = V([0.0; N]);
        LaneEval {
            u: z,
            e1: z,
            s: z,
            d_hat: z,
            lower: z,
            upper: z,
            violated: M([0; N]),
            d_rho_c: z,
            rho_c1: z,
            kappa: z,
            d_w_hat: [z; MAX_NODES],
            d_lambda_hat: z,
        }
    };

    /// Lane `k` as one channel's evaluation.
    #[inline(always)]
    pub(crate) fn lane(&self, k: usize) -> super::ChannelEval {
        let mut w_hat = [0.0; MAX_NODES];
        for (w, d) in w_hat.iter_mut().zip(&self.d_w_hat) {
            *w = d.0[k];
        }
        super::ChannelEval {
            u: self.u.0[k],
            e1: self.e1.0[k],
            s: self.s.0[k],
            d_hat: self.d_hat.0[k],
            lower: self.lower.0[k],
            upper: self.upper.0[k],
            violated: self.violated.get(k),
            d_rho_c: self.d_rho_c.0[k],
            rho_c1: self.rho_c1.0[k],
            kappa: self.kappa.0[k],
            d_rbf: super::RbfState {
                w_hat,
                lambda_hat: self.d_lambda_hat.0[k],
            },
        }
    }
}

/// `N` channels at one sample.
#[inline(always)]
pub fn channels<const N: usize>(p: &LaneParams<N>, x: &LaneInputs<N>) -> LaneEval<N> {
    channels_on::<N, V<N>>(p, x)
}

/// [`channels`] computed on `T` (`V<N>`, or one AVX register in the AVX2 version of the
/// single run): the same operations, the same results.
#[inline(always)]
pub fn channels_on<const N: usize, T: Lanes<N>>(
    p: &LaneParams<N>,
    x: &LaneInputs<N>,
) -> LaneEval<N> {
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let [b0, b1, b2] = [T::load(x.beta[0]), T::load(x.beta[1]), T::load(x.beta[2])];
    let (x1, x2, e1_0) = (T::load(x.x1), T::load(x.x2), T::load(x.e1_0));
    let desired = [
        T::load(x.desired[0]),
        T::load(x.desired[1]),
        T::load(x.desired[2]),
    ];
    let rho_c = T::load(x.rho_c);
    let xi = T::load(x.xi);
    let e1 = x1 - desired[0];
    let de1 = x2 - desired[1];
    // Eq. (6).
    let e_n = e1 - e1_0 * b0;
    let de_n = de1 - e1_0 * b1;
    // Eq. (8) with the floor.
    let span = T::load(p.rho_0) - T::load(p.rho_inf);
    let rho = span * b0 + T::load(p.rho_inf) + rho_c;
    let d_rho_nom = span * b1;
    let dd_rho_nom = span * b2;
    let floor = T::load(p.floor);
    let floored = T::load_mask(p.floor_on) & rho.lt(floor);
    let rho = T::select(floored, floor, rho);
    let raw = e_n / rho;
    let violated = raw.abs().ge(one);
    let b = raw.clamp(-B_MAX, B_MAX);
    // Eqs. (9)–(10).
    let den = match p.compensation {
        CompensationDenominator::Printed => one - b,
        CompensationDenominator::Symmetric => one - b.abs(),
    };
    let excess = (b.clamp(-super::envelope::B_SAT, super::envelope::B_SAT) - b).abs();
    let inv_den = one / den;
    let k = T::load(p.c_2) * inv_den * excess;
    let up = e_n.gt(zero) & de_n.gt(d_rho_nom);
    let down = e_n.lt(zero) & de_n.lt(-d_rho_nom);
    let rc1 = T::select(
        up,
        k * (de_n - d_rho_nom),
        T::select(down, k * (-d_rho_nom - de_n), zero),
    );
    let kappa = T::load(p.c_1) * inv_den;
    // The guard of ρ_c (a branchy rule, per lane with the scalar function).
    let (kappa, rc1) = match p.rho_c_guard {
        RhoCGuard::Unguarded => (kappa, rc1),
        guard => {
            let (kv, rv) = (kappa.store(), rc1.store());
            let g: [(f64, f64); N] = std::array::from_fn(|k| {
                super::envelope::guarded_rate(
                    guard,
                    kv.0[k],
                    x.rho_c.0[k],
                    rv.0[k],
                    p.rho_c_max.0[k],
                    p.rho_c_sigma.0[k],
                    x.saturated[k],
                )
            });
            (T::load(V(g.map(|g| g.0))), T::load(V(g.map(|g| g.1))))
        }
    };
    let d_rho_c = kappa * (-rho_c + rc1);
    // Eqs. (11), (13), (14); a floored ρ is constant.
    let dr = T::select(floored, zero, d_rho_nom + d_rho_c);
    let ddr = T::select(floored, zero, dd_rho_nom);
    let (bp, bm) = (b + 1.0, one - b);
    let e_rho = fm::ln_normal(bp / bm) * 0.5;
    let a = one / (rho * (bp * bm));
    let inv_rho = one / rho;
    let c = e_n * dr * inv_rho;
    let de_rho = a * (de_n - c);
    let dc = (de_n * dr + e_n * ddr) * inv_rho - e_n * dr * dr * (inv_rho * inv_rho);
    // Eq. (24) and the surface (25).
    let eta = T::load(p.eta);
    let ratio = T::load(p.ratio);
    let k_s1 = T::load(p.k_s1);
    let k_s3 = T::load(p.k_s3);
    let k_s4 = T::load(p.k_s4);
    let e2 = de_n - c + eta * e_rho;
    let ae = e_rho.abs();
    let w_abs = fm::pow_pos(ae, ratio);
    let w = e_rho.signum() * w_abs;
    let th3 = fm::tanh(k_s3 * e_rho);
    let (tanh_w, e2w) = fm::tanh_and_exp2(w);
    let ln_cosh = T::load(p.ln_k_s2) + w.abs() + fm::ln_1p_unit(e2w) - std::f64::consts::LN_2;
    let terminal = T::select(e_rho.eq(zero), zero, tanh_w * ratio * (w_abs / ae) * th3);
    let gamma = k_s1 * ln_cosh * th3;
    let slope = k_s1 * (terminal + ln_cosh * k_s3 * (one - th3 * th3));
    let d_gamma = slope * de_rho;
    let s = gamma + e2 + k_s4 * xi;
    // Observer (15)–(18) and its adaptation (32).
    let xr = match p.input {
        RbfInput::TrackingError => [e1, de1],
        RbfInput::TransformedError => [e_rho, de_rho],
    };
    let th = fm::tanh(T::load(p.mu) * s);
    let hidden = rbf_hidden(p, xr);
    let sigma1 = T::load(p.sigma1);
    let mut wh = zero;
    let mut d_w_hat = [V::splat(0.0); MAX_NODES];
    #[allow(clippy::needless_range_loop)]
    for j in 0..p.nodes {
        let h = hidden[j];
        let w_hat = T::load(x.w_hat[j]);
        wh += w_hat * h;
        d_w_hat[j] = (sigma1 * (s * h - w_hat)).store();
    }
    let lambda_hat = T::load(x.lambda_hat);
    let d_lambda_hat = T::load(p.sigma2) * (s * th - lambda_hat);
    let d_hat = wh + lambda_hat * th;
    // Reaching law (20)–(21).
    let sgn = T::select(s.gt(zero), one, T::select(s.lt(zero), T::splat(-1.0), zero));
    let abs_s = s.abs();
    let ln_s = fm::ln(abs_s);
    let s_gamma = match p.gamma_halves {
        Some(k) => half_integer_pow(abs_s, k),
        None => fm::exp(T::load(p.gamma) * ln_s),
    };
    let delta = T::load(p.delta);
    let r = delta + (one - delta) * fm::exp(-T::load(p.epsilon) * s_gamma);
    let linear = T::load(p.l_over_n_pow) * r;
    let n = T::load(p.n);
    let chi_in = match p.chi {
        ChiForm::Printed => fm::exp(T::load(p.k_chi) * ln_s) / n,
        ChiForm::Continuous => fm::exp(T::load(p.k_chi) * (ln_s - T::load(p.ln_n))),
    };
    let chi = T::select(abs_s.ge(n), one, chi_in);
    let s1_dot = -linear * s - T::load(p.v) / r * chi * sgn;
    // Control law (30).
    let u = (-a * e_rho - d_gamma - T::load(x.f) - d_hat + desired[2] + e1_0 * b2 + dc
        - eta * de_rho
        + k_s4 * T::load(p.k_xi) * xi
        + s1_dot)
        * T::load(p.inv_g);
    LaneEval {
        u: u.store(),
        e1: e1.store(),
        s: s.store(),
        d_hat: d_hat.store(),
        lower: (e1_0 * b0 - rho).store(),
        upper: (e1_0 * b0 + rho).store(),
        violated: T::store_mask(violated),
        d_rho_c: d_rho_c.store(),
        rho_c1: rc1.store(),
        kappa: kappa.store(),
        d_w_hat,
        d_lambda_hat: d_lambda_hat.store(),
    }
}

/// The hidden layer of eq. (15), `h_j = exp(−|x − c_j|²/(2 width²))` with `c_j = c_0 + jΔ` on
/// both inputs. Where [`recurrence`] holds, from two exponentials: the exponents differ by
/// `E_j − E_{j−1} = Δ(a + b)/width² − Δ²(2j − 1)/width²` (a, b: the inputs less `c_0`), so
/// `h_j = h_{j−1} · R · q_j` with `R = e^{Δ(a + b)/width²}`. A lane whose exponents leave
/// [−700, 0] at the end nodes (where `h_j` could be subnormal) or whose `R` could overflow
/// takes the direct exponentials instead (per lane: a channel's bits never depend on the
/// other lanes). Each `h_j` is within about (2 + 3j + 3jY) ulp of the exact Gaussian,
/// `Y = Δ(|a| + |b|)/width²`: the rounding of R's exponent amplified, as the direct `e^{E_j}`
/// amplifies that of `E_j` (about (1 + 3|E_j|) ulp).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // index loops are what LLVM packs most reliably
fn rbf_hidden<const N: usize, T: Lanes<N>>(p: &LaneParams<N>, xr: [T; 2]) -> [T; MAX_NODES] {
    // a function, not a closure: a closure is compiled without the AVX2 version's features,
    // and the intrinsics in it stay calls
    #[inline(always)]
    fn exponent<const N: usize, T: Lanes<N>>(p: &LaneParams<N>, xr: [T; 2], j: usize) -> T {
        let c = T::load(p.centre[j]);
        let (u, v) = (xr[0] - c, xr[1] - c);
        (u * u + v * v) * T::load(p.neg_inv_w2)
    }
    let mut h = [T::splat(0.0); MAX_NODES];
    if !p.recurrence {
        for j in 0..p.nodes {
            h[j] = fm::exp(exponent(p, xr, j));
        }
        return h;
    }
    let e0 = exponent(p, xr, 0);
    let last = exponent(p, xr, p.nodes - 1);
    let c0 = T::load(p.centre[0]);
    let y = T::load(p.rbf_slope) * ((xr[0] - c0) + (xr[1] - c0));
    let lo = T::splat(-700.0);
    let ok = e0.ge(lo) & last.ge(lo) & y.abs().le(T::splat(600.0));
    h[0] = fm::exp(e0);
    let r = fm::exp(y);
    for j in 1..p.nodes {
        h[j] = h[j - 1] * (r * T::load(p.rbf_q[j]));
    }
    if !ok.all() {
        for j in 1..p.nodes {
            h[j] = T::select(ok, h[j], fm::exp(exponent(p, xr, j)));
        }
    }
    h
}

/// Whether [`rbf_hidden`] takes its recurrence for these parameters: 3 or more nodes, and
/// every `q_j` normal (Δ²(2j − 1)/width² ≤ 600 at the last node; a narrower width takes the
/// direct exponentials). Lanes must agree on it, so that a case's bits are its own.
fn recurrence(p: &PpasmcParams) -> bool {
    let (n, d, w) = (p.rbf.nodes, p.rbf.spacing(), p.rbf.width);
    n >= 3 && d * d * (2.0 * n as f64 - 3.0) / (w * w) <= 600.0
}

/// Largest `k` for which γ = k/2 takes [`half_integer_pow`].
const MAX_HALVES: u32 = 8;

/// `Some(k)` if `gamma = k/2` for an integer `1 ≤ k ≤` [`MAX_HALVES`].
fn halves(gamma: f64) -> Option<u32> {
    let k = 2.0 * gamma;
    (k == k.round() && (1.0..=MAX_HALVES as f64).contains(&k)).then_some(k as u32)
}

/// `a^{k/2}` for `a ≥ 0` as `√a` (k odd) times `a` ⌊k/2⌋ times, left to right: ≤ (1 + k/2)
/// ulp, against (2 + 2|γ ln a|) ulp for `exp(γ ln a)` (eq. (20) with the default γ = 1.5:
/// `a √a`, one square root instead of an exponential).
#[inline(always)]
fn half_integer_pow<T: Float>(a: T, k: u32) -> T {
    let mut r = if k % 2 == 1 { a.sqrt() } else { a };
    for _ in 0..(k - 1) / 2 {
        r = r * a;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lane_params<const N: usize>(p: &PpasmcParams) -> LaneParams<N> {
        LaneParams::new([p; N], [0; N]).expect("one controller")
    }

    /// Relative distance in units of 2⁻⁵² (0 for equal values, NaN included).
    fn rel_ulps(got: f64, want: f64) -> f64 {
        if got == want || (got.is_nan() && want.is_nan()) {
            return 0.0;
        }
        (got - want).abs() / (want.abs() * f64::EPSILON)
    }

    /// The recurrence against the direct exponentials, lane by lane, over inputs near the
    /// centres, far from them (subnormal and zero Gaussians: the direct path), NaN, and lanes
    /// of both kinds in one register; each lane's bits are those it has alone.
    #[test]
    fn rbf_recurrence_is_the_direct_exponentials() {
        let mut p = PpasmcParams::default();
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = 0.0f64;
        // (5, 1.0, 0.02): q_j would underflow, the direct exponentials.
        for (nodes, span, width) in [
            (5, 1.0, 1.0),
            (3, 2.0, 0.5),
            (4, 0.3, 2.0),
            (2, 1.0, 1.0),
            (5, 1.0, 0.02),
        ] {
            p.rbf.nodes = nodes;
            p.rbf.centre_span = span;
            p.rbf.width = width;
            let l4 = lane_params::<4>(&p);
            let l1 = lane_params::<1>(&p);
            for round in 0..20_000 {
                let scale = [3.0, 30.0, 1e3][round % 3];
                let mut xr = [V([0.0; 4]); 2];
                for x in &mut xr {
                    for v in &mut x.0 {
                        *v = scale * (2.0 * next() - 1.0);
                    }
                }
                if round % 101 == 0 {
                    xr[1].0[2] = f64::NAN;
                }
                let h = rbf_hidden(&l4, xr);
                for k in 0..4 {
                    let alone = rbf_hidden(&l1, [V([xr[0].0[k]]), V([xr[1].0[k]])]);
                    for j in 0..nodes {
                        assert_eq!(h[j].0[k].to_bits(), alone[j].0[0].to_bits());
                        let c = l1.centre[j].0[0];
                        let (u, v) = (xr[0].0[k] - c, xr[1].0[k] - c);
                        let exponent = -(u * u + v * v) / (2.0 * width * width);
                        let direct = exponent.exp();
                        let e = rel_ulps(h[j].0[k], direct);
                        let c0 = l1.centre[0].0[0];
                        let big_y =
                            l1.rbf_slope.0[0] * ((xr[0].0[k] - c0).abs() + (xr[1].0[k] - c0).abs());
                        // Both sides' error bounds (see `rbf_hidden`).
                        let j = j as f64;
                        let bound =
                            (2.0 + 3.0 * j + 3.0 * j * big_y) + (1.0 + 3.0 * exponent.abs());
                        let j = j as usize;
                        if direct.is_nan() {
                            assert!(h[j].0[k].is_nan());
                        } else if direct >= f64::MIN_POSITIVE {
                            assert!(e <= bound, "node {j}: {e} ulp, bound {bound}");
                            worst = worst.max(e / bound);
                        } else {
                            assert!(
                                (h[j].0[k] - direct).abs() <= f64::MIN_POSITIVE * 1e-3,
                                "node {j}: {} against {direct} at {:?}",
                                h[j].0[k],
                                (xr[0].0[k], xr[1].0[k])
                            );
                        }
                    }
                }
            }
        }
        eprintln!("rbf_hidden: at most {worst} of its error bound from the direct exponentials");
        // Where q_2 = e^{−900} underflows although every exponent is within [−700, 0]: three
        // nodes Δ = √300 apart, width 1, both inputs 12 beyond the first centre (E = −144,
        // −28.3, −512.6). Without the check of `recurrence`, h_2 = 0; the direct value is 2.4e-223.
        p.rbf.nodes = 3;
        p.rbf.centre_span = 300f64.sqrt();
        p.rbf.width = 1.0;
        let x = -p.rbf.centre_span + 12.0;
        let h = rbf_hidden(&lane_params::<1>(&p), [V([x]), V([x])]);
        let c = p.rbf.centre(2);
        let direct = (-((x - c) * (x - c) * 2.0) / 2.0).exp();
        assert!(
            rel_ulps(h[2].0[0], direct) <= 2000.0,
            "{} against {direct}",
            h[2].0[0]
        );
    }

    #[test]
    fn half_integer_powers() {
        assert_eq!(halves(1.5), Some(3));
        assert_eq!(halves(4.0), Some(8));
        assert_eq!(halves(1.25), None);
        assert_eq!(halves(4.5), None);
        for k in 1..=MAX_HALVES {
            for a in [0.0, 1e-300, 1e-8, 0.3, 1.0, 2.5, 7e3, 1e60] {
                let got = half_integer_pow(V([a]), k).0[0];
                let want = a.powf(k as f64 / 2.0);
                let e = rel_ulps(got, want);
                assert!(
                    e <= 1.0 + k as f64 / 2.0 || want == 0.0 && got == 0.0,
                    "{a}^{k}/2: {e}"
                );
            }
        }
        assert!(half_integer_pow(V([f64::NAN]), 3).0[0].is_nan());
    }
}
