//! Lane-wise arithmetic and the transcendental functions of the fast path (issue 13).
//!
//! [`V<N>`] is `N` doubles handled lane by lane: every operation is the same IEEE operation on
//! each lane (the polynomials' fused multiply-add, [`V::mul_add`], rounded once on every
//! path), with nothing across lanes, so lane `k` of a result is bit for bit what the same code
//! computes on that lane alone (`V<1>`). LLVM packs the lanes into SSE2 registers (two per
//! `xmm`) on the baseline x86-64 target, where `mul_add` is a call of the platform's `fma`.
//! In the versions chosen at run time ([`avx2`]) the four-wide kernels (the plant's rows,
//! the batched plants, the single run's x, y, z, ψ pass and the batched channels) compute on
//! [`avx::F64x4`], one `ymm` register, with FMA instructions: for `V<4>` LLVM's vectoriser
//! had packed most lanes two to an `xmm` (and, in the plant's rows, one alone), so that the
//! AVX2 build issued about twice the instructions the width allows. The functions below are
//! generic over [`Float`] (and [`Lanes`]), which both types implement with the same IEEE
//! operation on every lane; the FMUs, the C API and the native runner compute the same
//! numbers whatever the type, the width or the CPU.
//!
//! The functions are plain polynomials (no tables, no branches: special values by selects):
//!
//! | function | method | largest difference from glibc, measured (the tests) |
//! |---|---|---|
//! | [`exp`] | `x = n ln2 + r`, `|r| ≤ ln2/2` (Cody–Waite, two-part ln 2), Taylor to r¹³ by Estrin (truncation < 5e-18), `2ⁿ` in two factors (subnormal results, overflow) | 1 ulp (8·10⁵ arguments in [−708, 709] and [−2, 2]; subnormal results too) |
//! | [`expm1`] | the same reduction, `2ⁿ p + (2ⁿ − 1)` | 2 ulp (1 ulp near 0) |
//! | [`ln`], [`ln_normal`] | `x = 2ᵏ m`, `m ∈ [√½, √2)`, `s = f/(2 + f)`, fdlibm's `f − (hfsq − s(hfsq + R))` with R Taylor to z¹⁰ (truncation < 1e-18) | 1 ulp (from subnormal to 1e300) |
//! | [`ln_1p_unit`] | `ln u + (e − (u − 1))/u`, `u = 1 + e`, for `e ∈ [0, 1]` | 1 ulp |
//! | [`tanh`] | `−t/(2 + t)`, `t = expm1(−2|x|)` | 3 ulp |
//! | [`pow_pos`] | `exp(y ln a)` | (2 + 2|y ln a|) ulp: the rounding of `ln a` is amplified by `y ln a` |
//! | [`sin_cos_near`] | `sin(a + δ)`, `cos(a + δ)` from glibc's `sin a`, `cos a` by the addition theorem with Taylor polynomials of `sin δ` (to δ⁹) and `cos δ − 1` (to δ¹⁰), `|δ| ≤` [`NEAR`] (truncation < 3e-18 relative) | 0.5 ulp of 1 (absolute 1.1e-16) |
//! | [`sin_cos_tight`] | the same with `sin δ` to δ⁷ and `cos δ − 1` to δ⁶, `|δ| ≤` [`TIGHT`] (truncation < 1e-19 absolute) | 0.5 ulp of 1 |
//!
//! glibc's `exp`, `log`, `sin`, `cos` are themselves within 1 ulp of the exact values.
//! The tests in this module measure these differences over random arguments.

// Index loops over the lanes are what LLVM packs most reliably.
#![allow(clippy::needless_range_loop)]

use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// Whether the AVX2 versions of the fast path run: the CPU has AVX2 and FMA and the
/// environment does not set `QUADFMU_NO_AVX2` (read once; e.g. for valgrind, which does not
/// decode every AVX instruction). The results are the same bits either way (the polynomials'
/// [`V::mul_add`] is one FMA instruction in these versions, a call of the `fma` function in
/// the others: the test `avx2_and_baseline_give_the_same_bits` compares them on Linux, and
/// `make test-wine` runs the win64 DLLs both ways); only the speed differs.
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn avx2() -> bool {
    use std::sync::atomic::Ordering::Relaxed;
    match AVX2.load(Relaxed) {
        1 => false,
        2 => true,
        _ => {
            let on = cpu_has_avx2_and_fma() && std::env::var_os("QUADFMU_NO_AVX2").is_none();
            AVX2.store(if on { 2 } else { 1 }, Relaxed);
            on
        }
    }
}

/// Whether the CPU has the two features the AVX2 versions are compiled for.
#[cfg(target_arch = "x86_64")]
pub(crate) fn cpu_has_avx2_and_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(target_arch = "x86_64")]
static AVX2: std::sync::atomic::AtomicU8 = std::sync::atomic::AtomicU8::new(0);

/// Switches the AVX2 versions off or (where the CPU has AVX2) on, for the test that both give
/// the same bits.
#[cfg(all(test, target_arch = "x86_64"))]
pub(crate) fn force_avx2(on: bool) {
    let on = on && cpu_has_avx2_and_fma();
    AVX2.store(if on { 2 } else { 1 }, std::sync::atomic::Ordering::Relaxed);
}

/// `N` doubles, operated on lane by lane.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(transparent)]
pub struct V<const N: usize>(pub [f64; N]);

/// The arithmetic of the polynomials (all that [`sin_cos_near`] and [`sin_cos_tight`] need):
/// [`V<N>`] and [`avx::F64x4`], each operation the same IEEE operation on every lane.
pub trait Simd: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// `x` on every lane.
    fn splat(x: f64) -> Self;
    /// `self·b + c` rounded once, lane by lane.
    fn mul_add(self, b: Self, c: Self) -> Self;
}

impl<const N: usize> Simd for V<N> {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        V::splat(x)
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        V::mul_add(self, b, c)
    }
}

/// The lane-wise operations of the transcendental functions and the PPASMC lanes: [`V<N>`],
/// and [`avx::F64x4`] in the AVX2 versions (the same IEEE operation on every lane).
pub trait Float:
    Simd
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The result of a comparison.
    type Mask: Mask;
    fn abs(self) -> Self;
    /// `|self|` with the sign of `s`.
    fn copysign(self, s: Self) -> Self;
    fn sqrt(self) -> Self;
    /// Lane by lane `if m { a } else { b }`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// `if x < lo { lo } else { x }` lane by lane (NaN stays NaN).
    fn at_least(self, lo: f64) -> Self;
    /// `if x > hi { hi } else { x }` lane by lane (NaN stays NaN).
    fn at_most(self, hi: f64) -> Self;
    fn lt(self, o: Self) -> Self::Mask;
    fn le(self, o: Self) -> Self::Mask;
    fn gt(self, o: Self) -> Self::Mask;
    fn ge(self, o: Self) -> Self::Mask;
    fn eq(self, o: Self) -> Self::Mask;
    fn ne(self, o: Self) -> Self::Mask;
    /// The bits `b << 52` (the exponent field of `2ᵐ` from `bits(m + 1023 + 2⁵²)`).
    fn shl52(self) -> Self;
    /// The bits `((b >> 52) & 0x7ff) | bits(2⁵²)`: 2⁵² plus the biased exponent.
    fn exponent_field(self) -> Self;
    /// The bits `(b & 0x000f_ffff_ffff_ffff) | bits(1.0)`: the mantissa in [1, 2).
    fn mantissa_field(self) -> Self;
    /// `f64::clamp` lane by lane (NaN stays NaN).
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        self.at_least(lo).at_most(hi)
    }
    /// `f64::signum` lane by lane (±1 for ±0, NaN for NaN).
    #[inline(always)]
    fn signum(self) -> Self {
        Self::splat(1.0).copysign(self).nan_from(self)
    }
    /// NaN wherever `x` is NaN.
    #[inline(always)]
    fn nan_from(self, x: Self) -> Self {
        Self::select(x.ne(x), x, self)
    }
}

/// Lane masks.
pub trait Mask: Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self> {
    fn all(self) -> bool;
    fn any(self) -> bool;
}

/// A [`Float`] of `N` lanes, to and from [`V<N>`].
pub trait Lanes<const N: usize>: Float {
    fn load(v: V<N>) -> Self;
    fn store(self) -> V<N>;
    fn load_mask(m: M<N>) -> Self::Mask;
    fn store_mask(m: Self::Mask) -> M<N>;
}

impl<const N: usize> Float for V<N> {
    type Mask = M<N>;
    #[inline(always)]
    fn abs(self) -> Self {
        V::abs(self)
    }
    #[inline(always)]
    fn copysign(self, s: Self) -> Self {
        V::copysign(self, s)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        V::sqrt(self)
    }
    #[inline(always)]
    fn select(m: M<N>, a: Self, b: Self) -> Self {
        V::select(m, a, b)
    }
    #[inline(always)]
    fn at_least(self, lo: f64) -> Self {
        V::at_least(self, lo)
    }
    #[inline(always)]
    fn at_most(self, hi: f64) -> Self {
        V::at_most(self, hi)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M<N> {
        V::lt(self, o)
    }
    #[inline(always)]
    fn le(self, o: Self) -> M<N> {
        V::le(self, o)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M<N> {
        V::gt(self, o)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M<N> {
        V::ge(self, o)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M<N> {
        V::eq(self, o)
    }
    #[inline(always)]
    fn ne(self, o: Self) -> M<N> {
        V::ne(self, o)
    }
    #[inline(always)]
    fn shl52(self) -> Self {
        V::from_bits(self.bits().map(|b| b << 52))
    }
    #[inline(always)]
    fn exponent_field(self) -> Self {
        V::from_bits(self.bits().map(|b| ((b >> 52) & 0x7ff) | TWO52.to_bits()))
    }
    #[inline(always)]
    fn mantissa_field(self) -> Self {
        V::from_bits(
            self.bits()
                .map(|b| (b & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000),
        )
    }
}

impl<const N: usize> Mask for M<N> {
    #[inline(always)]
    fn all(self) -> bool {
        M::all(self)
    }
    #[inline(always)]
    fn any(self) -> bool {
        M::any(self)
    }
}

impl<const N: usize> Lanes<N> for V<N> {
    #[inline(always)]
    fn load(v: V<N>) -> Self {
        v
    }
    #[inline(always)]
    fn store(self) -> V<N> {
        self
    }
    #[inline(always)]
    fn load_mask(m: M<N>) -> M<N> {
        m
    }
    #[inline(always)]
    fn store_mask(m: M<N>) -> M<N> {
        m
    }
}

/// `N` lane masks (all bits set: true), the result of a lane-wise comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(transparent)]
pub struct M<const N: usize>(pub [u64; N]);

macro_rules! lanewise {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $tr for V<N> {
            type Output = V<N>;
            #[inline(always)]
            fn $f(self, o: V<N>) -> V<N> {
                let mut r = [0.0; N];
                for i in 0..N {
                    r[i] = self.0[i] $op o.0[i];
                }
                V(r)
            }
        }
        impl<const N: usize> $tr<f64> for V<N> {
            type Output = V<N>;
            #[inline(always)]
            fn $f(self, o: f64) -> V<N> {
                self $op V::splat(o)
            }
        }
        impl<const N: usize> $tr<V<N>> for f64 {
            type Output = V<N>;
            #[inline(always)]
            fn $f(self, o: V<N>) -> V<N> {
                V::splat(self) $op o
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl<const N: usize> AddAssign for V<N> {
    #[inline(always)]
    fn add_assign(&mut self, o: V<N>) {
        *self = *self + o;
    }
}

impl<const N: usize> Neg for V<N> {
    type Output = V<N>;
    #[inline(always)]
    fn neg(self) -> V<N> {
        self.map(|x| -x)
    }
}

impl<const N: usize> BitAnd for M<N> {
    type Output = M<N>;
    #[inline(always)]
    fn bitand(self, o: M<N>) -> M<N> {
        let mut r = [0u64; N];
        for i in 0..N {
            r[i] = self.0[i] & o.0[i];
        }
        M(r)
    }
}
impl<const N: usize> BitOr for M<N> {
    type Output = M<N>;
    #[inline(always)]
    fn bitor(self, o: M<N>) -> M<N> {
        let mut r = [0u64; N];
        for i in 0..N {
            r[i] = self.0[i] | o.0[i];
        }
        M(r)
    }
}
impl<const N: usize> Not for M<N> {
    type Output = M<N>;
    #[inline(always)]
    fn not(self) -> M<N> {
        let mut r = [0u64; N];
        for i in 0..N {
            r[i] = !self.0[i];
        }
        M(r)
    }
}

impl<const N: usize> M<N> {
    #[inline(always)]
    pub fn splat(b: bool) -> Self {
        M([if b { !0 } else { 0 }; N])
    }
    /// From one boolean per lane.
    #[inline(always)]
    pub fn from_bools(b: [bool; N]) -> Self {
        M(b.map(|b| if b { !0 } else { 0 }))
    }
    /// Lane `i`.
    #[inline(always)]
    pub fn get(self, i: usize) -> bool {
        self.0[i] != 0
    }
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(0, |a, &b| a | b) != 0
    }
    #[inline(always)]
    pub fn all(self) -> bool {
        self.0.iter().fold(!0, |a, &b| a & b) != 0
    }
}

macro_rules! compare {
    ($name:ident, $op:tt) => {
        #[inline(always)]
        pub fn $name(self, o: V<N>) -> M<N> {
            let mut r = [0u64; N];
            for i in 0..N {
                r[i] = if self.0[i] $op o.0[i] { !0 } else { 0 };
            }
            M(r)
        }
    };
}

const SIGN: u64 = 0x8000_0000_0000_0000;

impl<const N: usize> V<N> {
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        V([x; N])
    }
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let mut r = [0.0; N];
        for i in 0..N {
            r[i] = f(self.0[i]);
        }
        V(r)
    }
    #[inline(always)]
    fn bits(self) -> [u64; N] {
        let mut r = [0u64; N];
        for i in 0..N {
            r[i] = self.0[i].to_bits();
        }
        r
    }
    #[inline(always)]
    fn from_bits(b: [u64; N]) -> Self {
        let mut r = [0.0; N];
        for i in 0..N {
            r[i] = f64::from_bits(b[i]);
        }
        V(r)
    }
    #[inline(always)]
    pub fn abs(self) -> Self {
        V::from_bits(self.bits().map(|b| b & !SIGN))
    }
    /// `|self|` with the sign of `s` (`f64::copysign` lane by lane).
    #[inline(always)]
    pub fn copysign(self, s: V<N>) -> Self {
        let (a, b) = (self.bits(), s.bits());
        V::from_bits(std::array::from_fn(|i| (a[i] & !SIGN) | (b[i] & SIGN)))
    }
    /// `self·b + c` rounded once (`f64::mul_add` lane by lane: one FMA instruction where the
    /// caller is compiled with FMA, a call of the correctly rounded `fma` otherwise).
    #[inline(always)]
    pub fn mul_add(self, b: V<N>, c: V<N>) -> Self {
        let mut r = [0.0; N];
        for i in 0..N {
            r[i] = self.0[i].mul_add(b.0[i], c.0[i]);
        }
        V(r)
    }
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }
    /// Lane by lane `if m { a } else { b }`.
    #[inline(always)]
    pub fn select(m: M<N>, a: V<N>, b: V<N>) -> Self {
        let (a, b) = (a.bits(), b.bits());
        let mut r = [0u64; N];
        for i in 0..N {
            r[i] = (a[i] & m.0[i]) | (b[i] & !m.0[i]);
        }
        V::from_bits(r)
    }
    /// `if x < lo { lo } else { x }` lane by lane (NaN stays NaN; one `maxpd`).
    #[inline(always)]
    pub fn at_least(self, lo: f64) -> Self {
        let mut r = [0.0; N];
        for i in 0..N {
            let x = self.0[i];
            r[i] = if x < lo { lo } else { x };
        }
        V(r)
    }
    /// `if x > hi { hi } else { x }` lane by lane (NaN stays NaN; one `minpd`).
    #[inline(always)]
    pub fn at_most(self, hi: f64) -> Self {
        let mut r = [0.0; N];
        for i in 0..N {
            let x = self.0[i];
            r[i] = if x > hi { hi } else { x };
        }
        V(r)
    }
    compare!(lt, <);
    compare!(le, <=);
    compare!(gt, >);
    compare!(ge, >=);
    compare!(eq, ==);
    compare!(ne, !=);
}

/// 1.5·2⁵²: adding and subtracting it rounds a double of magnitude < 2⁵¹ to an integer.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// 2⁵²: `bits(v + 2⁵²)` holds the integer 0 ≤ v < 2⁵² in its low bits.
const TWO52: f64 = 4_503_599_627_370_496.0;
const INV_LN2: f64 = std::f64::consts::LOG2_E;
/// ln 2 in two parts (fdlibm): `n·LN2_HI` is exact for |n| < 2²¹.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// Round to the nearest integer (ties to even), |x| < 2⁵¹.
#[inline(always)]
fn round<T: Float>(x: T) -> T {
    (x + ROUND) - ROUND
}

/// `2ᵐ` for integer-valued `m` in [−1022, 1023].
#[inline(always)]
fn pow2<T: Float>(m: T) -> T {
    (m + (1023.0 + TWO52)).shl52()
}

/// `Σ c[k] x^k` by Estrin's scheme (shorter dependency chains than Horner's; for the
/// polynomials here, whose terms fall off fast, the same error to within an ulp). Written out
/// for K = 3, 4, 5, 10, 12 so that every term stays in registers.
#[inline(always)]
fn estrin<T: Simd, const K: usize>(x: T, c: &[f64; K]) -> T {
    // a function, not a closure: a closure is compiled without the AVX2 versions' features
    #[inline(always)]
    fn pair<T: Simd, const K: usize>(x: T, c: &[f64; K], i: usize) -> T {
        x.mul_add(T::splat(c[i + 1]), T::splat(c[i]))
    }
    let x2 = x * x;
    match K {
        3 => x2.mul_add(T::splat(c[2]), pair(x, c, 0)),
        4 => pair(x, c, 2).mul_add(x2, pair(x, c, 0)),
        5 => {
            let x4 = x2 * x2;
            x4.mul_add(T::splat(c[4]), pair(x, c, 2).mul_add(x2, pair(x, c, 0)))
        }
        10 => {
            let (x4, x8) = (x2 * x2, (x2 * x2) * (x2 * x2));
            let q0 = pair(x, c, 2).mul_add(x2, pair(x, c, 0));
            let q1 = pair(x, c, 6).mul_add(x2, pair(x, c, 4));
            pair(x, c, 8).mul_add(x8, q1.mul_add(x4, q0))
        }
        12 => {
            let (x4, x8) = (x2 * x2, (x2 * x2) * (x2 * x2));
            let q0 = pair(x, c, 2).mul_add(x2, pair(x, c, 0));
            let q1 = pair(x, c, 6).mul_add(x2, pair(x, c, 4));
            let q2 = pair(x, c, 10).mul_add(x2, pair(x, c, 8));
            q2.mul_add(x8, q1.mul_add(x4, q0))
        }
        _ => unreachable!("no Estrin scheme written for {K} terms"),
    }
}

/// 1/k! for k = 2..=13.
const EXP_C: [f64; 12] = [
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// `n` and `e^r − 1` (`|r| ≤ ln2/2`) with `x = n ln 2 + r`.
#[inline(always)]
fn exp_reduced<T: Float>(x: T) -> (T, T) {
    let n = round(x * INV_LN2);
    let r = (x - n * LN2_HI) - n * LN2_LO;
    // Truncation r¹⁴/14! < 5e-18 relative.
    (n, r + (r * r) * estrin(r, &EXP_C))
}

/// `eˣ` lane by lane (≤ 1 ulp; 0 below −745.2, ∞ above 709.8, NaN for NaN).
#[inline(always)]
pub fn exp<T: Float>(x: T) -> T {
    let x = x.clamp(-746.0, 710.0);
    let (n, p) = exp_reduced(x);
    let y = p + 1.0;
    // 2ⁿ = 2^n1 · 2^n2 with both factors normal for n in [−1077, 1025]: subnormal results
    // round once, large ones overflow to ∞.
    let n1 = round(n * 0.5 - 0.25);
    let n2 = n - n1;
    y * pow2(n1) * pow2(n2)
}

/// `eˣ − 1` lane by lane (≤ 2 ulp, accurate near 0; −1 below −45, NaN for NaN).
#[inline(always)]
pub fn expm1<T: Float>(x: T) -> T {
    let x = x.clamp(-45.0, 709.0);
    let (n, p) = exp_reduced(x);
    let s = pow2(n);
    s * p + (s - 1.0)
}

/// `tanh x` lane by lane (≤ 3 ulp).
#[inline(always)]
pub fn tanh<T: Float>(x: T) -> T {
    tanh_and_exp2(x).0
}

/// `tanh x` and `e^{−2|x|}` from one [`expm1`] (|x| beyond 40 is taken as 40: tanh is ±1 to
/// double precision there, and `e^{−80}` is below an ulp of anything it is added to here).
#[inline(always)]
pub fn tanh_and_exp2<T: Float>(x: T) -> (T, T) {
    let a = x.abs().at_most(40.0);
    let t = expm1(a * -2.0);
    ((-t / (t + 2.0)).copysign(x), t + 1.0)
}

/// 2/(2k + 1) for k = 1..=10.
const LN_C: [f64; 10] = [
    2.0 / 3.0,
    2.0 / 5.0,
    2.0 / 7.0,
    2.0 / 9.0,
    2.0 / 11.0,
    2.0 / 13.0,
    2.0 / 15.0,
    2.0 / 17.0,
    2.0 / 19.0,
    2.0 / 21.0,
];

/// `ln x` lane by lane (≤ 1 ulp; −∞ at 0, NaN below 0 and for NaN, ∞ at ∞).
#[inline(always)]
pub fn ln<T: Float>(x: T) -> T {
    let tiny = x.lt(T::splat(f64::MIN_POSITIVE));
    // Subnormals: scale by 2⁵⁴ first.
    let xs = T::select(tiny, x * 18_014_398_509_481_984.0, x);
    let ks = T::select(tiny, T::splat(-54.0), T::splat(0.0));
    let y = ln_core(xs, ks);
    let y = T::select(x.eq(T::splat(f64::INFINITY)), x, y);
    let y = T::select(x.eq(T::splat(0.0)), T::splat(f64::NEG_INFINITY), y);
    T::select(x.ge(T::splat(0.0)), y, T::splat(f64::NAN))
}

/// [`ln`] for positive normal finite `x` (NaN for NaN; anything else for other values).
#[inline(always)]
pub fn ln_normal<T: Float>(x: T) -> T {
    ln_core(x, T::splat(0.0)).nan_from(x)
}

/// `ln x` of a positive normal `x`, plus `ks` ln 2.
#[inline(always)]
fn ln_core<T: Float>(xs: T, ks: T) -> T {
    let e = xs.exponent_field() - TWO52;
    let m = xs.mantissa_field();
    let big = m.gt(T::splat(std::f64::consts::SQRT_2));
    let m = T::select(big, m * 0.5, m);
    let k = (e - 1023.0 + ks) + T::select(big, T::splat(1.0), T::splat(0.0));
    let f = m - 1.0;
    let s = f / (f + 2.0);
    let z = s * s;
    // Truncation z¹¹·2/23 over 2s: < 1e-18 relative (|s| ≤ 0.1716).
    let r = z * estrin(z, &LN_C);
    let hfsq = f * 0.5 * f;
    k * LN2_HI - ((hfsq - (s * (hfsq + r) + k * LN2_LO)) - f)
}

/// `ln(1 + e)` for `e ∈ [0, 1]` (≤ 2 ulp): `ln u` of the rounded `u = 1 + e`, corrected by
/// the rounding error `(e − (u − 1))/u`.
#[inline(always)]
pub fn ln_1p_unit<T: Float>(e: T) -> T {
    let u = e + 1.0;
    ln_normal(u) + (e - (u - 1.0)) / u
}

/// `aʸ` for `a ≥ 0`, `y > 0` as `exp(y ln a)` (0 at a = 0). Relative error
/// ≤ (2 + 2|y ln a|) ulp: the rounding of `ln a` is amplified by `y ln a`.
#[inline(always)]
pub fn pow_pos<T: Float>(a: T, y: T) -> T {
    exp(y * ln(a))
}

/// Largest |δ| for which [`sin_cos_near`] uses its polynomials.
pub const NEAR: f64 = 0.1;

/// `(sin δ, cos δ − 1)` for |δ| ≤ [`NEAR`]: Taylor polynomials to δ⁹ and δ¹⁰ (truncation
/// δ¹¹/11! < 3e-18 relative and δ¹²/12! < 5e-19 relative).
#[inline(always)]
pub fn sin_cosm1_small<T: Simd>(d: T) -> (T, T) {
    let z = d * d;
    let s = d + d
        * z
        * estrin(
            z,
            &[-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0],
        );
    let c = z * estrin(
        z,
        &[
            -0.5,
            1.0 / 24.0,
            -1.0 / 720.0,
            1.0 / 40320.0,
            -1.0 / 3_628_800.0,
        ],
    );
    (s, c)
}

/// `(sin(a + δ), cos(a + δ))` from `(sin a, cos a)` for |δ| ≤ [`NEAR`] (addition theorem):
/// `sin a + (sin a (cos δ − 1) + cos a sin δ)`, `cos a + (cos a (cos δ − 1) − sin a sin δ)`.
#[inline(always)]
pub fn sin_cos_near<T: Simd>(sa: T, ca: T, d: T) -> (T, T) {
    addition(sa, ca, sin_cosm1_small(d))
}

/// Largest |δ| for which [`sin_cos_tight`] uses its shorter polynomials.
pub const TIGHT: f64 = 1.0 / 64.0;

/// `(sin δ, cos δ − 1)` for |δ| ≤ [`TIGHT`]: Taylor polynomials to δ⁷ and δ⁶ (truncation
/// δ⁹/9! < 2e-22 and δ⁸/8! < 9e-20, absolute).
#[inline(always)]
pub fn sin_cosm1_tight<T: Simd>(d: T) -> (T, T) {
    let z = d * d;
    let s = d + d * z * estrin(z, &[-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0]);
    let c = z * estrin(z, &[-0.5, 1.0 / 24.0, -1.0 / 720.0]);
    (s, c)
}

/// [`sin_cos_near`] for |δ| ≤ [`TIGHT`], with [`sin_cosm1_tight`].
#[inline(always)]
pub fn sin_cos_tight<T: Simd>(sa: T, ca: T, d: T) -> (T, T) {
    addition(sa, ca, sin_cosm1_tight(d))
}

#[inline(always)]
fn addition<T: Simd>(sa: T, ca: T, (sd, cm1): (T, T)) -> (T, T) {
    (sa + (sa * cm1 + ca * sd), ca + (ca * cm1 - sa * sd))
}

/// One AVX register of four doubles: the type the AVX2 versions of the plant's rows and the
/// single run's four-channel PPASMC pass compute on. LLVM packs [`V<4>`]'s lanes as its
/// vectoriser sees fit (for these kernels mostly two to an `xmm` register and one alone);
/// this type keeps them four to a `ymm`. The same IEEE operation on each lane as `V<4>`.
#[cfg(target_arch = "x86_64")]
pub mod avx {
    use super::{Float, Lanes, Mask, Simd, M, TWO52, V};
    use std::arch::x86_64::*;
    use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

    /// Four doubles in one `ymm` register. Only the AVX2 versions compute on them
    /// (`plant::advance_one_avx2`, `Ppasmc::front_avx2`), which run only where
    /// [`super::avx2`] found AVX2 and FMA.
    #[derive(Clone, Copy)]
    pub struct F64x4(__m256d);

    /// Four lane masks in one `ymm` register (all bits set: true).
    #[derive(Clone, Copy)]
    pub struct M64x4(__m256d);

    /// An AVX2/FMA intrinsic. SAFETY (every use): these intrinsics take no pointers, and an
    /// [`F64x4`] or [`M64x4`] is computed on only in the AVX2 versions, which run only where
    /// [`super::avx2`] found AVX2 and FMA.
    macro_rules! avx {
        ($e:expr) => {
            unsafe { $e }
        };
    }

    #[inline(always)]
    fn splat(x: f64) -> __m256d {
        avx!(_mm256_set1_pd(x))
    }

    macro_rules! binary {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for F64x4 {
                type Output = F64x4;
                #[inline(always)]
                fn $f(self, o: F64x4) -> F64x4 {
                    F64x4(avx!($intr(self.0, o.0)))
                }
            }
            impl $tr<f64> for F64x4 {
                type Output = F64x4;
                #[inline(always)]
                fn $f(self, o: f64) -> F64x4 {
                    F64x4(avx!($intr(self.0, splat(o))))
                }
            }
        };
    }
    binary!(Add, add, _mm256_add_pd);
    binary!(Sub, sub, _mm256_sub_pd);
    binary!(Mul, mul, _mm256_mul_pd);
    binary!(Div, div, _mm256_div_pd);

    impl AddAssign for F64x4 {
        #[inline(always)]
        fn add_assign(&mut self, o: F64x4) {
            *self = *self + o;
        }
    }
    impl Neg for F64x4 {
        type Output = F64x4;
        #[inline(always)]
        fn neg(self) -> F64x4 {
            F64x4(avx!(_mm256_xor_pd(self.0, splat(-0.0))))
        }
    }

    macro_rules! mask_op {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for M64x4 {
                type Output = M64x4;
                #[inline(always)]
                fn $f(self, o: M64x4) -> M64x4 {
                    M64x4(avx!($intr(self.0, o.0)))
                }
            }
        };
    }
    mask_op!(BitAnd, bitand, _mm256_and_pd);
    mask_op!(BitOr, bitor, _mm256_or_pd);
    impl Not for M64x4 {
        type Output = M64x4;
        #[inline(always)]
        fn not(self) -> M64x4 {
            M64x4(avx!(_mm256_xor_pd(
                self.0,
                _mm256_castsi256_pd(_mm256_set1_epi64x(-1))
            )))
        }
    }
    impl Mask for M64x4 {
        #[inline(always)]
        fn all(self) -> bool {
            avx!(_mm256_movemask_pd(self.0)) == 0b1111
        }
        #[inline(always)]
        fn any(self) -> bool {
            avx!(_mm256_movemask_pd(self.0)) != 0
        }
    }

    impl Simd for F64x4 {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            F64x4(splat(x))
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            F64x4(avx!(_mm256_fmadd_pd(self.0, b.0, c.0)))
        }
    }

    macro_rules! compare {
        ($name:ident, $pred:ident) => {
            #[inline(always)]
            fn $name(self, o: Self) -> M64x4 {
                M64x4(avx!(_mm256_cmp_pd::<$pred>(self.0, o.0)))
            }
        };
    }

    impl Float for F64x4 {
        type Mask = M64x4;
        #[inline(always)]
        fn abs(self) -> Self {
            F64x4(avx!(_mm256_andnot_pd(splat(-0.0), self.0)))
        }
        #[inline(always)]
        fn copysign(self, s: Self) -> Self {
            let sign = splat(-0.0);
            F64x4(avx!(_mm256_or_pd(
                _mm256_andnot_pd(sign, self.0),
                _mm256_and_pd(sign, s.0)
            )))
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            F64x4(avx!(_mm256_sqrt_pd(self.0)))
        }
        #[inline(always)]
        fn select(m: M64x4, a: Self, b: Self) -> Self {
            F64x4(avx!(_mm256_blendv_pd(b.0, a.0, m.0)))
        }
        #[inline(always)]
        fn at_least(self, lo: f64) -> Self {
            // maxpd(lo, x) = lo > x ? lo : x (x where NaN)
            F64x4(avx!(_mm256_max_pd(splat(lo), self.0)))
        }
        #[inline(always)]
        fn at_most(self, hi: f64) -> Self {
            // minpd(hi, x) = hi < x ? hi : x (x where NaN)
            F64x4(avx!(_mm256_min_pd(splat(hi), self.0)))
        }
        compare!(lt, _CMP_LT_OQ);
        compare!(le, _CMP_LE_OQ);
        compare!(gt, _CMP_GT_OQ);
        compare!(ge, _CMP_GE_OQ);
        compare!(eq, _CMP_EQ_OQ);
        compare!(ne, _CMP_NEQ_UQ);
        #[inline(always)]
        fn shl52(self) -> Self {
            F64x4(avx!(_mm256_castsi256_pd(_mm256_slli_epi64::<52>(
                _mm256_castpd_si256(self.0)
            ))))
        }
        #[inline(always)]
        fn exponent_field(self) -> Self {
            F64x4(avx!(_mm256_castsi256_pd(_mm256_or_si256(
                _mm256_and_si256(
                    _mm256_srli_epi64::<52>(_mm256_castpd_si256(self.0)),
                    _mm256_set1_epi64x(0x7ff)
                ),
                _mm256_set1_epi64x(TWO52.to_bits() as i64)
            ))))
        }
        #[inline(always)]
        fn mantissa_field(self) -> Self {
            F64x4(avx!(_mm256_castsi256_pd(_mm256_or_si256(
                _mm256_and_si256(
                    _mm256_castpd_si256(self.0),
                    _mm256_set1_epi64x(0x000f_ffff_ffff_ffff)
                ),
                _mm256_set1_epi64x(0x3ff0_0000_0000_0000)
            ))))
        }
    }

    impl Lanes<4> for F64x4 {
        #[inline(always)]
        fn load(v: V<4>) -> Self {
            // SAFETY: [f64; 4] and __m256d have the same size, and every bit pattern is valid
            // for both.
            F64x4(unsafe { std::mem::transmute::<[f64; 4], __m256d>(v.0) })
        }
        #[inline(always)]
        fn store(self) -> V<4> {
            // SAFETY: as in `load`.
            V(unsafe { std::mem::transmute::<__m256d, [f64; 4]>(self.0) })
        }
        #[inline(always)]
        fn load_mask(m: M<4>) -> M64x4 {
            // SAFETY: as in `load`.
            M64x4(unsafe { std::mem::transmute::<[u64; 4], __m256d>(m.0) })
        }
        #[inline(always)]
        fn store_mask(m: M64x4) -> M<4> {
            // SAFETY: as in `load`.
            M(unsafe { std::mem::transmute::<__m256d, [u64; 4]>(m.0) })
        }
    }

    impl F64x4 {
        /// Lanes `(i0, i1, i2, 0.0)` of `self`, `IMM` the `vpermpd` selector of i0..i2.
        #[inline(always)]
        pub fn permute_zero3<const IMM: i32>(self) -> Self {
            F64x4(avx!(_mm256_blend_pd::<0b1000>(
                _mm256_permute4x64_pd::<IMM>(self.0),
                _mm256_setzero_pd()
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift64*).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }
    }

    /// Distance in ulps of `got` from `want` (a double-precision reference).
    fn ulps(got: f64, want: f64) -> f64 {
        if got == want {
            return 0.0;
        }
        let ulp = if want == 0.0 {
            f64::MIN_POSITIVE * f64::EPSILON
        } else {
            let e = want.abs().log2().floor();
            2f64.powf(e - 52.0).max(f64::MIN_POSITIVE * f64::EPSILON)
        };
        (got - want).abs() / ulp
    }

    fn worst(
        n: usize,
        gen: impl Fn(&mut Rng) -> f64,
        f: impl Fn(V<4>) -> V<4>,
        g: impl Fn(f64) -> f64,
    ) -> f64 {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut w = 0.0f64;
        for _ in 0..n / 4 {
            let x = V(std::array::from_fn(|_| gen(&mut rng)));
            let y = f(x);
            for i in 0..4 {
                w = w.max(ulps(y.0[i], g(x.0[i])));
            }
        }
        w
    }

    #[test]
    fn exp_within_one_ulp_of_glibc() {
        let w = worst(400_000, |r| r.range(-708.0, 709.0), exp, f64::exp);
        eprintln!("exp on [-708, 709]: {w} ulp from glibc");
        assert!(w <= 1.0, "exp: {w} ulp");
        let w = worst(400_000, |r| r.range(-2.0, 2.0), exp, f64::exp);
        eprintln!("exp on [-2, 2]: {w} ulp from glibc");
        assert!(w <= 1.0, "exp near 0: {w} ulp");
    }

    #[test]
    fn exp_special_values() {
        let x = V([f64::NEG_INFINITY, -800.0, 800.0, f64::INFINITY]);
        assert_eq!(exp(x).0, [0.0, 0.0, f64::INFINITY, f64::INFINITY]);
        assert!(exp(V([f64::NAN])).0[0].is_nan());
        assert_eq!(exp(V([0.0, -0.0])).0, [1.0, 1.0]);
        // Subnormal results.
        let w = worst(40_000, |r| r.range(-745.0, -708.5), exp, f64::exp);
        assert!(w <= 1.0, "subnormal exp: {w} ulp");
    }

    #[test]
    fn expm1_within_two_ulp_of_glibc() {
        for (lo, hi) in [(-1e-5, 1e-5), (-1.0, 1.0), (-40.0, 40.0), (-50.0, 700.0)] {
            let w = worst(200_000, |r| r.range(lo, hi), expm1, f64::exp_m1);
            eprintln!("expm1 on [{lo}, {hi}]: {w} ulp from glibc");
            assert!(w <= 2.0, "expm1 on [{lo}, {hi}]: {w} ulp");
        }
        assert_eq!(expm1(V([0.0])).0, [0.0]);
        assert!(expm1(V([f64::NAN])).0[0].is_nan());
    }

    #[test]
    fn tanh_within_three_ulp_of_glibc() {
        for (lo, hi) in [(-1e-6, 1e-6), (-1.0, 1.0), (-30.0, 30.0), (-1e3, 1e3)] {
            let w = worst(200_000, |r| r.range(lo, hi), tanh, f64::tanh);
            eprintln!("tanh on [{lo}, {hi}]: {w} ulp from glibc");
            assert!(w <= 3.0, "tanh on [{lo}, {hi}]: {w} ulp");
        }
        assert_eq!(
            tanh(V([0.0, -0.0])).0.map(f64::to_bits),
            [0.0f64.to_bits(), (-0.0f64).to_bits()]
        );
        assert!(tanh(V([f64::NAN])).0[0].is_nan());
    }

    #[test]
    fn ln_within_one_ulp_of_glibc() {
        for (lo, hi) in [(1e-300, 1e-290), (1e-3, 10.0), (0.5, 2.0), (1.0, 1e300)] {
            let w = worst(200_000, |r| r.range(lo, hi), ln, f64::ln);
            eprintln!("ln on [{lo:e}, {hi:e}]: {w} ulp from glibc");
            assert!(w <= 1.0, "ln on [{lo}, {hi}]: {w} ulp");
        }
        // Subnormal arguments.
        let w = worst(40_000, |r| r.range(1e-320, 2e-308), ln, f64::ln);
        assert!(w <= 1.0, "subnormal ln: {w} ulp");
        let s = ln(V([0.0, -1.0, f64::INFINITY, 1.0]));
        assert_eq!(s.0[0], f64::NEG_INFINITY);
        assert!(s.0[1].is_nan());
        assert_eq!(s.0[2], f64::INFINITY);
        assert_eq!(s.0[3], 0.0);
        assert!(ln(V([f64::NAN])).0[0].is_nan());
    }

    #[test]
    fn ln_1p_unit_within_two_ulp_of_glibc() {
        for (lo, hi) in [(0.0, 1e-10), (0.0, 1.0)] {
            let w = worst(200_000, |r| r.range(lo, hi), ln_1p_unit, f64::ln_1p);
            eprintln!("ln_1p on [{lo:e}, {hi:e}]: {w} ulp from glibc");
            assert!(w <= 2.0, "ln_1p on [{lo}, {hi}]: {w} ulp");
        }
    }

    #[test]
    fn pow_pos_within_its_bound() {
        let mut rng = Rng(7);
        for _ in 0..100_000 {
            let a = rng.range(1e-8, 50.0);
            let y = rng.range(0.5, 1.6);
            let got = pow_pos(V([a]), V([y])).0[0];
            let bound = 2.0 + 2.0 * (y * a.ln()).abs();
            assert!(ulps(got, a.powf(y)) <= bound + 1.0, "{a}^{y}");
        }
        assert_eq!(pow_pos(V([0.0]), V([0.5])).0[0], 0.0);
    }

    #[test]
    fn sin_cos_near_and_tight_within_two_ulp_of_glibc() {
        type F = fn(V<1>, V<1>, V<1>) -> (V<1>, V<1>);
        let cases: [(&str, F, f64); 2] = [
            ("sin_cos_near", sin_cos_near, NEAR),
            ("sin_cos_tight", sin_cos_tight, TIGHT),
        ];
        for (name, f, lim) in cases {
            let mut rng = Rng(11);
            let mut w = 0.0f64;
            for _ in 0..200_000 {
                let a = rng.range(-4.0, 4.0);
                let d = rng.range(-lim, lim);
                let (sa, ca) = a.sin_cos();
                let x = a + d;
                let (s, c) = f(V([sa]), V([ca]), V([x - a]));
                // Against the absolute scale 1 (sin, cos near 0 have tiny ulps): the error is
                // an ulp of the larger of the two.
                let scale = 2f64.powi(-52);
                w = w.max((s.0[0] - x.sin()).abs() / scale);
                w = w.max((c.0[0] - x.cos()).abs() / scale);
            }
            eprintln!("{name}: {w} ulp of 1 from glibc");
            assert!(w <= 2.0, "{name}: {w} ulp of 1");
        }
    }

    /// The shorter polynomials of `sin_cos_tight` against the longer ones of `sin_cos_near`
    /// where both apply: within the truncation bound of the shorter (< 1e-19), so at most one
    /// rounding apart.
    #[test]
    fn tight_and_near_polynomials_agree() {
        let mut rng = Rng(13);
        for _ in 0..200_000 {
            let d = V([rng.range(-TIGHT, TIGHT)]);
            let (s1, c1) = sin_cosm1_tight(d);
            let (s2, c2) = sin_cosm1_small(d);
            assert!(ulps(s1.0[0], s2.0[0]) <= 1.0, "sin {d:?}");
            assert!(
                (c1.0[0] - c2.0[0]).abs() <= 1e-19 + f64::EPSILON * c2.0[0].abs(),
                "cos {d:?}"
            );
        }
    }

    /// Every operation and function on [`avx::F64x4`] gives `V<4>`'s bits (NaN for NaN),
    /// over special values (±0, ±∞, NaN, subnormals, the largest doubles, the functions'
    /// clamps) and random arguments of several magnitudes.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn f64x4_is_v4_bit_for_bit() {
        use avx::F64x4;
        if !cpu_has_avx2_and_fma() {
            eprintln!("no AVX2 and FMA on this CPU: F64x4 is never used");
            return;
        }
        let mut x = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            2.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            f64::MIN_POSITIVE,
            5e-324,
            -1e-310,
            f64::MAX,
            f64::MIN,
            700.0,
            -745.5,
            709.9,
            -46.0,
            40.5,
            1e300,
            std::f64::consts::SQRT_2,
            0.015,
            -0.09,
        ];
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for (lo, hi) in [(-1.0, 1.0), (-20.0, 20.0), (-800.0, 800.0), (0.0, 1e-300)] {
            for _ in 0..400 {
                x.push(rng.range(lo, hi));
            }
        }
        let same = |got: V<4>, want: V<4>, what: &str, a: V<4>| {
            for k in 0..4 {
                let (g, w) = (got.0[k], want.0[k]);
                assert!(
                    g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                    "{what}({:e}): F64x4 {g:e}, V<4> {w:e}",
                    a.0[k]
                );
            }
        };
        let mask = |got: M<4>, want: M<4>, what: &str| assert_eq!(got.0, want.0, "{what}");
        let n = x.len();
        for i in 0..n {
            let v = |o: usize| V(std::array::from_fn(|k| x[(i + o + 7 * k) % n]));
            let (a, b, c) = (v(0), v(1), v(2));
            let (fa, fb, fc) = (F64x4::load(a), F64x4::load(b), F64x4::load(c));
            same((fa + fb).store(), a + b, "add", a);
            same((fa - fb).store(), a - b, "sub", a);
            same((fa * fb).store(), a * b, "mul", a);
            same((fa / fb).store(), a / b, "div", a);
            same((fa * 0.3).store(), a * 0.3, "mul f64", a);
            same((-fa).store(), -a, "neg", a);
            same(fa.mul_add(fb, fc).store(), a.mul_add(b, c), "mul_add", a);
            same(Float::abs(fa).store(), a.abs(), "abs", a);
            same(
                Float::copysign(fa, fb).store(),
                a.copysign(b),
                "copysign",
                a,
            );
            same(Float::sqrt(fa).store(), a.sqrt(), "sqrt", a);
            same(
                Float::at_least(fa, 0.3).store(),
                a.at_least(0.3),
                "at_least",
                a,
            );
            same(
                Float::at_most(fa, -0.2).store(),
                a.at_most(-0.2),
                "at_most",
                a,
            );
            same(Float::signum(fa).store(), a.signum(), "signum", a);
            mask(F64x4::store_mask(Float::lt(fa, fb)), a.lt(b), "lt");
            mask(F64x4::store_mask(Float::le(fa, fb)), a.le(b), "le");
            mask(F64x4::store_mask(Float::gt(fa, fb)), a.gt(b), "gt");
            mask(F64x4::store_mask(Float::ge(fa, fb)), a.ge(b), "ge");
            mask(F64x4::store_mask(Float::eq(fa, fa)), a.eq(a), "eq");
            mask(F64x4::store_mask(Float::ne(fa, fa)), a.ne(a), "ne");
            let (m, fm) = (a.lt(b) | !b.ge(c), Float::lt(fa, fb) | !Float::ge(fb, fc));
            mask(F64x4::store_mask(fm), m, "or, not");
            mask(
                F64x4::store_mask(fm & Float::le(fa, fc)),
                m & a.le(c),
                "and",
            );
            assert_eq!(Mask::all(fm), m.all(), "all");
            assert_eq!(Mask::any(fm), m.any(), "any");
            same(
                F64x4::select(fm, fa, fb).store(),
                V::select(m, a, b),
                "select",
                a,
            );
            same(fa.shl52().store(), a.shl52(), "shl52", a);
            same(
                fa.exponent_field().store(),
                a.exponent_field(),
                "exponent_field",
                a,
            );
            same(
                fa.mantissa_field().store(),
                a.mantissa_field(),
                "mantissa_field",
                a,
            );
            same(exp(fa).store(), exp(a), "exp", a);
            same(expm1(fa).store(), expm1(a), "expm1", a);
            same(ln(fa).store(), ln(a), "ln", a);
            same(ln_normal(fa).store(), ln_normal(a), "ln_normal", a);
            same(tanh(fa).store(), tanh(a), "tanh", a);
            let ((t, e), (wt, we)) = (tanh_and_exp2(fa), tanh_and_exp2(a));
            same(t.store(), wt, "tanh_and_exp2 (tanh)", a);
            same(e.store(), we, "tanh_and_exp2 (e^-2|x|)", a);
            let u = a.abs().at_most(1.0);
            same(
                ln_1p_unit(F64x4::load(u)).store(),
                ln_1p_unit(u),
                "ln_1p_unit",
                u,
            );
            let y = b.clamp(-3.0, 3.0);
            same(
                pow_pos(Float::abs(fa), F64x4::load(y)).store(),
                pow_pos(a.abs(), y),
                "pow_pos",
                a,
            );
            let d = a.clamp(-0.1, 0.1);
            let (sa, ca) = (b.map(f64::sin), b.map(f64::cos));
            let fd = F64x4::load(d);
            let (fs, fcs) = (F64x4::load(sa), F64x4::load(ca));
            let (s1, c1) = sin_cos_near(fs, fcs, fd);
            let (s2, c2) = sin_cos_near(sa, ca, d);
            same(s1.store(), s2, "sin_cos_near (sin)", d);
            same(c1.store(), c2, "sin_cos_near (cos)", d);
            let (s1, c1) = sin_cos_tight(fs, fcs, fd);
            let (s2, c2) = sin_cos_tight(sa, ca, d);
            same(s1.store(), s2, "sin_cos_tight (sin)", d);
            same(c1.store(), c2, "sin_cos_tight (cos)", d);
        }
    }
}
