//! The 6-DOF quadrotor of section 2, eqs. (1)–(3), with `sat()` on every input (eq. (2)) and the
//! section-4 disturbance. Fixed-step RK4 with internal substeps; inputs held over a step.

use super::disturbance::Disturbance;
use super::error::{Check, ParamError};
use super::fastmath::{self, Float, Lanes, Mask, Simd, M, V};
use super::types::{Command, QuadState, Saturation};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Physical parameters of section 4 and the plant's numerical settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// Mass m, kg.
    pub m: f64,
    /// Gravitational acceleration g, m/s².
    pub g: f64,
    /// Moments of inertia `[I_x, I_y, I_z]`, kg·m².
    pub inertia: [f64; 3],
    /// Input limits of eq. (2).
    pub saturation: Saturation,
    /// The section-4 disturbance.
    pub disturbance: Disturbance,
    /// Largest internal RK4 step, s; a step of length h is split into ⌈h / max_substep⌉ equal
    /// substeps.
    pub max_substep: f64,
    /// Most substeps one step may take: a longer step is refused, so that one step does
    /// bounded work (at most about 0.1 µs per substep here).
    pub max_substeps: u32,
}

/// Bounds of [`PlantParams::max_substep`] (s) and [`PlantParams::max_substeps`]: with both at
/// their extremes a step takes at most 10⁷ substeps (about one second here).
pub const MAX_SUBSTEP_RANGE: [f64; 2] = [1e-9, 1.0];
pub const MAX_SUBSTEPS_LIMIT: u32 = 10_000_000;

impl PlantParams {
    /// Section 4: m = 2 kg, g = 9.8 m/s², I_x = I_y = 0.002, I_z = 0.004 kg·m², the physical
    /// saturation limits (see [`Saturation::PHYSICAL`]), disturbance on, RK4 at 0.1 ms.
    pub const DEFAULT: Self = Self {
        m: 2.0,
        g: 9.8,
        inertia: [0.002, 0.002, 0.004],
        saturation: Saturation::PHYSICAL,
        disturbance: Disturbance::DEFAULT,
        max_substep: 1e-4,
        max_substeps: 100_000,
    };
}

impl Default for PlantParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl PlantParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        Check::rigid_body(self.m, self.g, self.inertia)?;
        self.saturation.validate()?;
        Check::finite("disturbance_scale", self.disturbance.scale)?;
        Check::positive("max_substep", self.max_substep)?;
        let [lo, hi] = MAX_SUBSTEP_RANGE;
        if !(lo..=hi).contains(&self.max_substep) {
            return Err(ParamError::new(
                "max_substep",
                format!("must be in [{lo:e}, {hi}] s, got {:e}", self.max_substep),
            ));
        }
        if !(1..=MAX_SUBSTEPS_LIMIT).contains(&self.max_substeps) {
            return Err(ParamError::new(
                "max_substeps",
                format!(
                    "must be in 1..={MAX_SUBSTEPS_LIMIT}, got {}",
                    self.max_substeps
                ),
            ));
        }
        Ok(())
    }

    /// The number of substeps of a step of length `h` (> 0, finite), or an error if it exceeds
    /// [`PlantParams::max_substeps`]. ⌈h / max_substep⌉, without the extra substep that
    /// rounding of e.g. 1.2e-3 / 1e-4 (= 12.000000000000002) would add.
    pub fn substeps(&self, h: f64) -> Result<usize, PlantError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::BadStep(h));
        }
        let n = ((h / self.max_substep) * (1.0 - 1e-12)).ceil().max(1.0);
        if n > self.max_substeps as f64 {
            return Err(PlantError::TooManySubsteps {
                h,
                substeps: n,
                limit: self.max_substeps,
            });
        }
        Ok(n as usize)
    }
}

/// Why a plant step was refused or stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum PlantError {
    /// A command was NaN or infinite.
    NonFiniteInput(&'static str, f64),
    /// The step length was not a positive finite number.
    BadStep(f64),
    /// The step would need more substeps than [`PlantParams::max_substeps`].
    TooManySubsteps { h: f64, substeps: f64, limit: u32 },
    /// The state left the region where the model means anything (non-finite or beyond
    /// [`Plant::SANE_LIMIT`]); the state before the step is kept.
    LeftSaneRegion { t: f64, state: Box<QuadState> },
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantError::NonFiniteInput(n, v) => write!(f, "input {n} is not finite ({v})"),
            PlantError::BadStep(h) => write!(f, "step size must be positive and finite, got {h}"),
            PlantError::TooManySubsteps { h, substeps, limit } => write!(
                f,
                "a step of {h} s needs {substeps:e} RK4 substeps of at most max_substep, above \
                 max_substeps = {limit}: take shorter communication steps or raise max_substep \
                 or max_substeps"
            ),
            PlantError::LeftSaneRegion { t, state } => write!(
                f,
                "vehicle state left the sane region at t = {t:.4} s (position {:?} m, attitude {:?} rad, velocity {:?} m/s, rates {:?} rad/s)",
                state.pos.as_slice(),
                state.att.as_slice(),
                state.vel.as_slice(),
                state.rate.as_slice()
            ),
        }
    }
}

impl std::error::Error for PlantError {}

/// The quadrotor: its parameters, state and what it applied during the last step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    params: PlantParams,
    state: QuadState,
    /// `sat(U)` applied over the last step (eq. (2)).
    applied: Command,
    /// The disturbance at the start of the last step (m/s² or rad/s²).
    disturbance: f64,
}

impl Plant {
    /// Beyond this magnitude (m, m/s, rad, rad/s) a state component is not a flight any more.
    pub const SANE_LIMIT: f64 = 1e6;

    pub fn new(params: PlantParams, initial: QuadState) -> Result<Self, ParamError> {
        params.validate()?;
        if !initial.is_finite() {
            return Err(ParamError::new("initial state", "must be finite"));
        }
        Ok(Self {
            params,
            state: initial,
            applied: Command::default(),
            disturbance: params.disturbance.at(0.0),
        })
    }

    /// Checks a plant that was not built by [`Plant::new`] (restored from a saved state): its
    /// parameters as `new` does, its state finite and within [`Plant::SANE_LIMIT`], the
    /// applied inputs within the limits.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.params.validate()?;
        let s = self.state.to_array();
        Check::finite_state("state", &s)?;
        if let Some(i) = s.iter().position(|v| v.abs() > Self::SANE_LIMIT) {
            return Err(ParamError::new(
                format!("state[{i}]"),
                format!("must be within ±{:e}, got {}", Self::SANE_LIMIT, s[i]),
            ));
        }
        let applied = self.applied.to_array();
        Check::finite_state("applied", &applied)?;
        let before_first_step = self.applied == Command::default();
        if !before_first_step && self.params.saturation.apply(&self.applied) != self.applied {
            return Err(ParamError::new("applied", "outside the saturation limits"));
        }
        Check::finite_state("disturbance", &[self.disturbance])
    }

    pub fn params(&self) -> &PlantParams {
        &self.params
    }
    pub fn state(&self) -> &QuadState {
        &self.state
    }
    /// The saturated inputs `sat(U)` applied over the last step.
    pub fn applied(&self) -> &Command {
        &self.applied
    }
    /// The disturbance applied at the start of the last step (same on every axis).
    pub fn disturbance(&self) -> f64 {
        self.disturbance
    }

    /// Advances from `t` to `t + h` with `cmd` held (and saturated by eq. (2)).
    ///
    /// The fast path (issue 13): the sines and cosines of the RK4 stage attitudes come from
    /// those of the attitude at the start of the step by the addition theorem
    /// ([`fastmath::sin_cos_near`]), and the disturbance's from those of t and 2t, so a step
    /// calls `sin_cos` five times instead of 159 times. Equal to [`Plant::step_reference`] to
    /// rounding (the test `fast_step_is_the_reference_to_rounding`).
    pub fn step(&mut self, t: f64, h: f64, cmd: &Command) -> Result<(), PlantError> {
        let (n, u) = self.checked_inputs(h, cmd)?;
        let held = HeldLanes::<1>::new(
            &[self.params.m],
            &[self.params.g],
            &[self.params.inertia],
            &[u],
        );
        let dist = DisturbanceLanes::<1>::new(&[self.params.disturbance]);
        let (s, d0) = advance_one(&held, &dist, t, h, n, &self.state);
        self.finish(t, h, u, s, d0)
    }

    /// The number of substeps and the saturated inputs, or why the step is refused.
    pub(crate) fn checked_inputs(
        &self,
        h: f64,
        cmd: &Command,
    ) -> Result<(usize, Command), PlantError> {
        let n = self.params.substeps(h)?;
        for (name, v) in ["U1", "U_phi", "U_theta", "U_psi"]
            .iter()
            .zip(cmd.to_array())
        {
            if !v.is_finite() {
                return Err(PlantError::NonFiniteInput(name, v));
            }
        }
        Ok((n, self.params.saturation.apply(cmd)))
    }

    /// Takes the state `s` at `t + h` if it is sane; `d` is the disturbance at `t`.
    pub(crate) fn finish(
        &mut self,
        t: f64,
        h: f64,
        u: Command,
        s: QuadState,
        d: f64,
    ) -> Result<(), PlantError> {
        let sane = s
            .to_array()
            .iter()
            .all(|v| v.is_finite() && v.abs() <= Self::SANE_LIMIT);
        if !sane {
            return Err(PlantError::LeftSaneRegion {
                t: t + h,
                state: Box::new(s),
            });
        }
        self.applied = u;
        self.disturbance = d;
        self.state = s;
        Ok(())
    }

    /// The scalar reference of [`Plant::step`]: `sin_cos` of every stage attitude and the
    /// disturbance at every stage time, as before issue 13.
    #[cfg(any(test, feature = "scalar-reference"))]
    pub fn step_reference(&mut self, t: f64, h: f64, cmd: &Command) -> Result<(), PlantError> {
        let (n, u) = self.checked_inputs(h, cmd)?;
        let held = Held::new(&self.params, &u);
        let dt = h / n as f64;
        let mut s = self.state;
        let dist = &self.params.disturbance;
        // The disturbance at the end of a substep is the one at the start of the next.
        let mut d_start = dist.at(t);
        for k in 0..n {
            let tk = t + k as f64 * dt;
            let d = [d_start, dist.at(tk + 0.5 * dt), dist.at(tk + dt)];
            s = held.rk4(dt, d, &s);
            d_start = d[2];
        }
        let d0 = self.params.disturbance.at(t);
        self.finish(t, h, u, s, d0)
    }
}

/// The 12 states of `N` plants, lane by lane (structure of arrays).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes12<const N: usize> {
    pub pos: [V<N>; 3],
    pub att: [V<N>; 3],
    pub vel: [V<N>; 3],
    pub rate: [V<N>; 3],
}

impl<const N: usize> Lanes12<N> {
    #[inline(always)]
    pub fn from_states(s: &[QuadState; N]) -> Self {
        let mut l = Lanes12 {
            pos: [V::splat(0.0); 3],
            att: [V::splat(0.0); 3],
            vel: [V::splat(0.0); 3],
            rate: [V::splat(0.0); 3],
        };
        for (k, q) in s.iter().enumerate() {
            for j in 0..3 {
                l.pos[j].0[k] = q.pos[j];
                l.att[j].0[k] = q.att[j];
                l.vel[j].0[k] = q.vel[j];
                l.rate[j].0[k] = q.rate[j];
            }
        }
        l
    }

    /// The state of lane `i`.
    #[inline(always)]
    pub fn state(&self, i: usize) -> QuadState {
        let v = |a: &[V<N>; 3]| Vector3::new(a[0].0[i], a[1].0[i], a[2].0[i]);
        QuadState {
            pos: v(&self.pos),
            att: v(&self.att),
            vel: v(&self.vel),
            rate: v(&self.rate),
        }
    }
}

/// [`Held`] for `N` plants.
#[derive(Debug, Clone, Copy)]
pub struct HeldLanes<const N: usize> {
    thrust_accel: V<N>,
    g: V<N>,
    gyro: [V<N>; 3],
    torque_accel: [V<N>; 3],
}

impl<const N: usize> HeldLanes<N> {
    /// From the masses, gravities, inertias and saturated inputs of the `N` plants.
    #[inline(always)]
    pub fn new(m: &[f64; N], g: &[f64; N], inertia: &[[f64; 3]; N], u: &[Command; N]) -> Self {
        let z = V::splat(0.0);
        let mut h = HeldLanes {
            thrust_accel: z,
            g: V(*g),
            gyro: [z; 3],
            torque_accel: [z; 3],
        };
        for k in 0..N {
            let [ix, iy, iz] = inertia[k];
            h.thrust_accel.0[k] = u[k].u1 / m[k];
            h.gyro[0].0[k] = (iy - iz) / ix;
            h.gyro[1].0[k] = (iz - ix) / iy;
            h.gyro[2].0[k] = (ix - iy) / iz;
            h.torque_accel[0].0[k] = u[k].u_phi / ix;
            h.torque_accel[1].0[k] = u[k].u_theta / iy;
            h.torque_accel[2].0[k] = u[k].u_psi / iz;
        }
        h
    }
}

/// The disturbance switches and scales of `N` plants (the profile is a function of the
/// shared time).
#[derive(Debug, Clone, Copy)]
pub struct DisturbanceLanes<const N: usize> {
    enabled: M<N>,
    scale: V<N>,
}

impl<const N: usize> DisturbanceLanes<N> {
    pub fn new(d: &[Disturbance; N]) -> Self {
        DisturbanceLanes {
            enabled: M::from_bools(d.map(|d| d.enabled)),
            scale: V(d.map(|d| d.scale)),
        }
    }
    /// [`Disturbance::at`] for the profile value `p` at that time.
    #[inline(always)]
    fn at(&self, p: f64) -> V<N> {
        V::select(self.enabled, self.scale * p, V::splat(0.0))
    }
}

/// sin and cos of the attitude at the start of a step: the stage attitudes' come from them.
struct AttitudeAnchor<T> {
    att: [T; 3],
    sin: [T; 3],
    cos: [T; 3],
}

impl<T: Float> AttitudeAnchor<T> {
    #[inline(always)]
    fn new<const N: usize>(att: [T; 3]) -> Self
    where
        T: Lanes<N>,
    {
        AttitudeAnchor {
            att,
            sin: [
                map::<N, T>(att[0], f64::sin),
                map::<N, T>(att[1], f64::sin),
                map::<N, T>(att[2], f64::sin),
            ],
            cos: [
                map::<N, T>(att[0], f64::cos),
                map::<N, T>(att[1], f64::cos),
                map::<N, T>(att[2], f64::cos),
            ],
        }
    }
    /// `(sin, cos)` of the three angles `x` at a stage, chosen lane by lane as the single
    /// plant chooses ([`rhs_rows`]): from the step's anchor where all three angles of that
    /// lane are near it (by [`fastmath::sin_cos_tight`] where they are within
    /// [`fastmath::TIGHT`]), by libm otherwise. A case's bits never depend on the other lanes.
    #[inline(always)]
    fn sin_cos<const N: usize>(&self, x: [T; 3]) -> ([T; 3], [T; 3])
    where
        T: Lanes<N>,
    {
        // loops and functions, not `std::array::from_fn` or closures: LLVM left those out of
        // line, compiled without the caller's AVX2 and FMA, and `mul_add` became a call of
        // `fma` (the batched run 2.2× slower)
        #[inline(always)]
        fn within<T: Float>(d: &[T; 3], lim: f64) -> T::Mask {
            let lim = T::splat(lim);
            d[0].abs().le(lim) & d[1].abs().le(lim) & d[2].abs().le(lim)
        }
        let mut d = x;
        for j in 0..3 {
            d[j] = x[j] - self.att[j];
        }
        let mut sn = d;
        let mut cs = d;
        let tight = within(&d, fastmath::TIGHT);
        if tight.all() {
            for j in 0..3 {
                (sn[j], cs[j]) = fastmath::sin_cos_tight(self.sin[j], self.cos[j], d[j]);
            }
            return (sn, cs);
        }
        for j in 0..3 {
            let (s, c) = fastmath::sin_cos_near(self.sin[j], self.cos[j], d[j]);
            let (st, ct) = fastmath::sin_cos_tight(self.sin[j], self.cos[j], d[j]);
            sn[j] = T::select(tight, st, s);
            cs[j] = T::select(tight, ct, c);
        }
        let near = within(&d, fastmath::NEAR);
        if near.all() {
            return (sn, cs);
        }
        for j in 0..3 {
            sn[j] = T::select(near, sn[j], map::<N, T>(x[j], f64::sin));
            cs[j] = T::select(near, cs[j], map::<N, T>(x[j], f64::cos));
        }
        (sn, cs)
    }
}

/// `f` on each lane of `x`.
#[inline(always)]
fn map<const N: usize, T: Lanes<N>>(x: T, f: fn(f64) -> f64) -> T {
    T::load(x.store().map(f))
}

/// Most substeps per step for which [`advance_rows`] evaluates the stage disturbances
/// together.
const MAX_VECTOR_SUBSTEPS: usize = 32;

impl DisturbanceLanes<1> {
    /// [`Disturbance::at`] of one plant at four times, from the profile values `p`.
    #[inline(always)]
    fn at_lanes<T: Float>(&self, p: T) -> T {
        if self.enabled.get(0) {
            p * self.scale.0[0]
        } else {
            T::splat(0.0)
        }
    }
}

/// The section-4 profile at the stage times of one step from sin and cos of t and 2t.
struct TimeAnchor {
    t: f64,
    near: bool,
    /// Stage times within [`fastmath::TIGHT`] (2τ too): [`fastmath::sin_cos_tight`].
    tight: bool,
    sin_cos_t: (f64, f64),
    sin_cos_2t: (f64, f64),
}

impl TimeAnchor {
    fn new(t: f64, h: f64) -> Self {
        TimeAnchor {
            t,
            // Stage times lie within h of t; 2τ within 2h of 2t.
            near: 2.0 * h <= fastmath::NEAR,
            tight: 2.0 * h <= fastmath::TIGHT,
            sin_cos_t: t.sin_cos(),
            sin_cos_2t: (2.0 * t).sin_cos(),
        }
    }
    /// `(sin, cos)` at `anchor + d` from `(sin, cos)` of the anchor (`near` must hold).
    #[inline(always)]
    fn anchored<T: Simd>(&self, (s, c): (f64, f64), d: T) -> (T, T) {
        if self.tight {
            fastmath::sin_cos_tight(T::splat(s), T::splat(c), d)
        } else {
            fastmath::sin_cos_near(T::splat(s), T::splat(c), d)
        }
    }

    /// [`TimeAnchor::profile`] at four times within the step (`near` must hold); the same
    /// operations on each lane.
    #[inline(always)]
    fn profile_lanes<T: Float>(&self, tau: T) -> T {
        let d = tau - self.t;
        let cos = self.anchored(self.sin_cos_t, d).1;
        let sin2 = self.anchored(self.sin_cos_2t, d * 2.0).0;
        T::select(
            tau.lt(T::splat(super::disturbance::SWITCH_TIME)),
            cos * 0.2,
            (cos + sin2) * 0.5,
        )
    }

    /// The profile of [`Disturbance::at`] (scale 1) at τ.
    #[inline(always)]
    fn profile(&self, tau: f64) -> f64 {
        let d = tau - self.t;
        let near = |sc: (f64, f64), d: f64| self.anchored(sc, V([d]));
        if tau < super::disturbance::SWITCH_TIME {
            let c = if self.near {
                near(self.sin_cos_t, d).1 .0[0]
            } else {
                tau.cos()
            };
            0.2 * c
        } else {
            let (c, s2) = if self.near {
                (
                    near(self.sin_cos_t, d).1 .0[0],
                    near(self.sin_cos_2t, 2.0 * d).0 .0[0],
                )
            } else {
                (tau.cos(), (2.0 * tau).sin())
            };
            0.5 * (c + s2)
        }
    }
}

/// `n` RK4 substeps of `N` plants over `[t, t + h]` with their inputs held: the fast path of
/// [`Plant::step`], computed on `T` (`V<N>`, or one AVX register a state in the batched
/// runner's AVX2 version: the same operations, the same results). Returns the states at
/// `t + h` and the disturbances at `t`.
#[inline(always)]
pub fn advance_lanes<const N: usize, T: Lanes<N>>(
    held: &HeldLanes<N>,
    dist: &DisturbanceLanes<N>,
    t: f64,
    h: f64,
    n: usize,
    s: Lanes12<N>,
) -> (Lanes12<N>, V<N>) {
    #[inline(always)]
    fn ld3<const N: usize, T: Lanes<N>>(a: &[V<N>; 3]) -> [T; 3] {
        [T::load(a[0]), T::load(a[1]), T::load(a[2])]
    }
    #[inline(always)]
    fn st3<const N: usize, T: Lanes<N>>(a: &[T; 3]) -> [V<N>; 3] {
        [a[0].store(), a[1].store(), a[2].store()]
    }
    let p = HeldOn {
        thrust_accel: T::load(held.thrust_accel),
        g: T::load(held.g),
        gyro: ld3(&held.gyro),
        torque_accel: ld3(&held.torque_accel),
    };
    let mut x = State12 {
        pos: ld3(&s.pos),
        att: ld3(&s.att),
        vel: ld3(&s.vel),
        rate: ld3(&s.rate),
    };
    let dt = h / n as f64;
    let anchor = AttitudeAnchor::new::<N>(x.att);
    let time = TimeAnchor::new(t, h);
    let d_t = dist.at(time.profile(t));
    let mut d_start = d_t;
    for k in 0..n {
        let tk = t + k as f64 * dt;
        let d = [
            T::load(d_start),
            T::load(dist.at(time.profile(tk + 0.5 * dt))),
            T::load(dist.at(time.profile(tk + dt))),
        ];
        x = rk4_lanes::<N, T>(&p, &anchor, dt, d, &x);
        d_start = d[2].store();
    }
    let out = Lanes12 {
        pos: st3(&x.pos),
        att: st3(&x.att),
        vel: st3(&x.vel),
        rate: st3(&x.rate),
    };
    (out, d_t)
}

/// [`HeldLanes`] on `T`.
struct HeldOn<T> {
    thrust_accel: T,
    g: T,
    gyro: [T; 3],
    torque_accel: [T; 3],
}

/// [`Lanes12`] on `T`.
#[derive(Clone, Copy)]
struct State12<T> {
    pos: [T; 3],
    att: [T; 3],
    vel: [T; 3],
    rate: [T; 3],
}

/// One plant over one step, its state in 4-wide rows (x, y, z, ·), (φ, θ, ψ, ·), ...: the
/// three angles' sines and cosines on one register, the RK4 updates on rows. The same
/// operations on each element as [`advance_lanes`] (with AVX2 where the CPU has it, on
/// [`fastmath::avx::F64x4`] registers: the same results). Returns the state at `t + h` and the
/// disturbance at `t`.
fn advance_one(
    held: &HeldLanes<1>,
    dist: &DisturbanceLanes<1>,
    t: f64,
    h: f64,
    n: usize,
    s: &QuadState,
) -> (QuadState, f64) {
    #[cfg(target_arch = "x86_64")]
    if crate::core::fastmath::avx2() {
        // SAFETY: the CPU has AVX2 and FMA (`fastmath::avx2` checked both), the only features the
        // function is compiled for.
        return unsafe { advance_one_avx2(held, dist, t, h, n, s) };
    }
    advance_rows::<V<4>>(held, dist, t, h, n, s)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn advance_one_avx2(
    held: &HeldLanes<1>,
    dist: &DisturbanceLanes<1>,
    t: f64,
    h: f64,
    n: usize,
    s: &QuadState,
) -> (QuadState, f64) {
    advance_rows::<fastmath::avx::F64x4>(held, dist, t, h, n, s)
}

/// A row of four doubles for [`advance_rows`]: [`V<4>`], or one AVX register
/// ([`fastmath::avx::F64x4`]) in the AVX2 version. LLVM packs `V<4>`'s lanes as it sees fit
/// (for these rows, mostly two to an `xmm` register and one alone); the register type keeps
/// them four to a `ymm`.
trait Row: Lanes<4> {
    /// Whether |lane| ≤ `lim` on all four lanes (false on NaN).
    #[inline(always)]
    fn abs_le_all(self, lim: f64) -> bool {
        Float::abs(self).le(Self::splat(lim)).all()
    }
    /// The factors of the gyroscopic terms of eq. (1) from the rates (φ̇, θ̇, ψ̇, ·):
    /// (θ̇, φ̇, φ̇, 0) and (ψ̇, ψ̇, θ̇, 0).
    fn gyro_factors(self) -> (Self, Self);
    #[inline(always)]
    fn load_array(a: [f64; 4]) -> Self {
        Self::load(V(a))
    }
}

impl Row for V<4> {
    #[inline(always)]
    fn gyro_factors(self) -> (Self, Self) {
        let [dphi, dth, dpsi, _] = self.0;
        (V([dth, dphi, dphi, 0.0]), V([dpsi, dpsi, dth, 0.0]))
    }
}

#[cfg(target_arch = "x86_64")]
impl Row for fastmath::avx::F64x4 {
    #[inline(always)]
    fn gyro_factors(self) -> (Self, Self) {
        // lanes (1, 0, 0, ·) and (2, 2, 1, ·)
        (
            self.permute_zero3::<0b11_00_00_01>(),
            self.permute_zero3::<0b11_01_10_10>(),
        )
    }
}

/// A plant state as four rows of four lanes (the last lane unused).
#[derive(Clone, Copy)]
struct Rows<R> {
    pos: R,
    att: R,
    vel: R,
    rate: R,
}

#[inline(always)]
fn advance_rows<R: Row>(
    held: &HeldLanes<1>,
    dist: &DisturbanceLanes<1>,
    t: f64,
    h: f64,
    n: usize,
    s: &QuadState,
) -> (QuadState, f64) {
    // functions, not closures (see `rk4_rows`)
    #[inline(always)]
    fn row<R: Row>(v: &Vector3<f64>) -> R {
        R::load_array([v.x, v.y, v.z, 0.0])
    }
    #[inline(always)]
    fn vector<R: Row>(r: R) -> Vector3<f64> {
        let [x, y, z, _] = r.store().0;
        Vector3::new(x, y, z)
    }
    let mut x = Rows {
        pos: row::<R>(&s.pos),
        att: row(&s.att),
        vel: row(&s.vel),
        rate: row(&s.rate),
    };
    let dt = h / n as f64;
    let a0 = x.att;
    let (sin0, cos0) = (map::<4, R>(a0, f64::sin), map::<4, R>(a0, f64::cos));
    let time = TimeAnchor::new(t, h);
    let d_t = dist.at(time.profile(t)).0[0];
    let p = RowParams {
        a: held.thrust_accel.0[0],
        g: held.g.0[0],
        gyro: R::load_array([held.gyro[0].0[0], held.gyro[1].0[0], held.gyro[2].0[0], 0.0]),
        torque: R::load_array([
            held.torque_accel[0].0[0],
            held.torque_accel[1].0[0],
            held.torque_accel[2].0[0],
            0.0,
        ]),
        a0,
        sin0,
        cos0,
    };
    let mut d_start = d_t;
    if n <= MAX_VECTOR_SUBSTEPS && time.near {
        // The disturbance at the 2n stage times, four at a time.
        let mut stage_d = [0.0; 2 * MAX_VECTOR_SUBSTEPS];
        for (c, chunk) in stage_d[..2 * n].chunks_mut(4).enumerate() {
            let tau = R::load(V(std::array::from_fn(|j| {
                let m = 4 * c + j;
                let tk = t + (m / 2) as f64 * dt;
                if m % 2 == 0 {
                    tk + 0.5 * dt
                } else {
                    tk + dt
                }
            })));
            let d = dist.at_lanes(time.profile_lanes(tau)).store();
            chunk.copy_from_slice(&d.0[..chunk.len()]);
        }
        for k in 0..n {
            let d = [d_start, stage_d[2 * k], stage_d[2 * k + 1]];
            x = rk4_rows(&p, dt, d, &x);
            d_start = d[2];
        }
    } else {
        for k in 0..n {
            let tk = t + k as f64 * dt;
            let d = [
                d_start,
                dist.at(time.profile(tk + 0.5 * dt)).0[0],
                dist.at(time.profile(tk + dt)).0[0],
            ];
            x = rk4_rows(&p, dt, d, &x);
            d_start = d[2];
        }
    }
    let out = QuadState {
        pos: vector(x.pos),
        att: vector(x.att),
        vel: vector(x.vel),
        rate: vector(x.rate),
    };
    (out, d_t)
}

struct RowParams<R> {
    a: f64,
    g: f64,
    gyro: R,
    torque: R,
    a0: R,
    sin0: R,
    cos0: R,
}

/// Eq. (1) on rows (the order of operations of [`Held::rhs`] on each element).
#[inline(always)]
fn rhs_rows<R: Row>(p: &RowParams<R>, d: f64, s: &Rows<R>) -> Rows<R> {
    let delta = s.att - p.a0;
    let (sn, cs) = if delta.abs_le_all(fastmath::TIGHT) {
        fastmath::sin_cos_tight(p.sin0, p.cos0, delta)
    } else if delta.abs_le_all(fastmath::NEAR) {
        fastmath::sin_cos_near(p.sin0, p.cos0, delta)
    } else {
        (map::<4, R>(s.att, f64::sin), map::<4, R>(s.att, f64::cos))
    };
    let [sf, st, sp, _] = sn.store().0;
    let [cf, ct, cp, _] = cs.store().0;
    let a = p.a;
    let (r1, r2) = s.rate.gyro_factors();
    Rows {
        pos: s.vel,
        att: s.rate,
        vel: R::load_array([
            a * (cf * st * cp + sf * sp) + d,
            a * (cf * st * sp - sf * cp) + d,
            a * cf * ct - p.g + d,
            0.0,
        ]),
        rate: p.gyro * r1 * r2 + p.torque + R::splat(d),
    }
}

/// One RK4 substep on rows (the order of operations of [`Held::rk4`] on each element).
#[inline(always)]
fn rk4_rows<R: Row>(p: &RowParams<R>, dt: f64, d: [f64; 3], s: &Rows<R>) -> Rows<R> {
    // `#[inline(always)]` functions, not closures: a closure is compiled without the AVX2
    // version's features, and the intrinsics in it are then calls
    #[inline(always)]
    fn add<R: Row>(a: &Rows<R>, k: &Rows<R>, c: f64) -> Rows<R> {
        let c = R::splat(c);
        Rows {
            pos: a.pos + k.pos * c,
            att: a.att + k.att * c,
            vel: a.vel + k.vel * c,
            rate: a.rate + k.rate * c,
        }
    }
    #[inline(always)]
    fn comb<R: Row>(dt: f64, x: R, a: R, b: R, c: R, e: R) -> R {
        let two = R::splat(2.0);
        x + (a + two * b + two * c + e) * R::splat(dt / 6.0)
    }
    let k1 = rhs_rows(p, d[0], s);
    let k2 = rhs_rows(p, d[1], &add(s, &k1, 0.5 * dt));
    let k3 = rhs_rows(p, d[1], &add(s, &k2, 0.5 * dt));
    let k4 = rhs_rows(p, d[2], &add(s, &k3, dt));
    Rows {
        pos: comb(dt, s.pos, k1.pos, k2.pos, k3.pos, k4.pos),
        att: comb(dt, s.att, k1.att, k2.att, k3.att, k4.att),
        vel: comb(dt, s.vel, k1.vel, k2.vel, k3.vel, k4.vel),
        rate: comb(dt, s.rate, k1.rate, k2.rate, k3.rate, k4.rate),
    }
}

/// Eq. (1) for `N` plants (the order of operations of [`Held::rhs`]).
#[inline(always)]
fn rhs_lanes<const N: usize, T: Lanes<N>>(
    p: &HeldOn<T>,
    anchor: &AttitudeAnchor<T>,
    d: T,
    s: &State12<T>,
) -> State12<T> {
    let ([sf, st, sp], [cf, ct, cp]) = anchor.sin_cos::<N>(s.att);
    let [dphi, dth, dpsi] = s.rate;
    let a = p.thrust_accel;
    State12 {
        pos: s.vel,
        att: s.rate,
        vel: [
            a * (cf * st * cp + sf * sp) + d,
            a * (cf * st * sp - sf * cp) + d,
            a * cf * ct - p.g + d,
        ],
        rate: [
            p.gyro[0] * dth * dpsi + p.torque_accel[0] + d,
            p.gyro[1] * dphi * dpsi + p.torque_accel[1] + d,
            p.gyro[2] * dphi * dth + p.torque_accel[2] + d,
        ],
    }
}

/// One RK4 substep for `N` plants (the order of operations of [`Held::rk4`]).
#[inline(always)]
fn rk4_lanes<const N: usize, T: Lanes<N>>(
    p: &HeldOn<T>,
    anchor: &AttitudeAnchor<T>,
    dt: f64,
    d: [T; 3],
    s: &State12<T>,
) -> State12<T> {
    // functions, not closures (see `AttitudeAnchor::sin_cos`)
    #[inline(always)]
    fn add3<T: Float>(a: &[T; 3], k: &[T; 3], c: f64) -> [T; 3] {
        [a[0] + k[0] * c, a[1] + k[1] * c, a[2] + k[2] * c]
    }
    #[inline(always)]
    fn add<T: Float>(a: &State12<T>, k: &State12<T>, c: f64) -> State12<T> {
        State12 {
            pos: add3(&a.pos, &k.pos, c),
            att: add3(&a.att, &k.att, c),
            vel: add3(&a.vel, &k.vel, c),
            rate: add3(&a.rate, &k.rate, c),
        }
    }
    #[inline(always)]
    fn comb<T: Float>(
        dt: f64,
        x: &[T; 3],
        a: &[T; 3],
        b: &[T; 3],
        c: &[T; 3],
        e: &[T; 3],
    ) -> [T; 3] {
        let mut r = *x;
        for j in 0..3 {
            r[j] = x[j] + (a[j] + b[j] * 2.0 + c[j] * 2.0 + e[j]) * (dt / 6.0);
        }
        r
    }
    let k1 = rhs_lanes::<N, T>(p, anchor, d[0], s);
    let k2 = rhs_lanes::<N, T>(p, anchor, d[1], &add(s, &k1, 0.5 * dt));
    let k3 = rhs_lanes::<N, T>(p, anchor, d[1], &add(s, &k2, 0.5 * dt));
    let k4 = rhs_lanes::<N, T>(p, anchor, d[2], &add(s, &k3, dt));
    State12 {
        pos: comb(dt, &s.pos, &k1.pos, &k2.pos, &k3.pos, &k4.pos),
        att: comb(dt, &s.att, &k1.att, &k2.att, &k3.att, &k4.att),
        vel: comb(dt, &s.vel, &k1.vel, &k2.vel, &k3.vel, &k4.vel),
        rate: comb(dt, &s.rate, &k1.rate, &k2.rate, &k3.rate, &k4.rate),
    }
}

/// What stays constant over one plant step (the scalar reference path): the saturated inputs and the coefficients of
/// eq. (1) computed from them and the parameters.
#[cfg(any(test, feature = "scalar-reference"))]
struct Held {
    /// `sat(U1)/m`, m/s².
    thrust_accel: f64,
    g: f64,
    /// `(I_y − I_z)/I_x`, `(I_z − I_x)/I_y`, `(I_x − I_y)/I_z`.
    gyro: [f64; 3],
    /// `sat(U_φ)/I_x`, `sat(U_θ)/I_y`, `sat(U_ψ)/I_z`, rad/s².
    torque_accel: [f64; 3],
}

#[cfg(any(test, feature = "scalar-reference"))]
impl Held {
    fn new(p: &PlantParams, u: &Command) -> Self {
        let [ix, iy, iz] = p.inertia;
        Held {
            thrust_accel: u.u1 / p.m,
            g: p.g,
            gyro: [(iy - iz) / ix, (iz - ix) / iy, (ix - iy) / iz],
            torque_accel: [u.u_phi / ix, u.u_theta / iy, u.u_psi / iz],
        }
    }

    /// Right-hand side of eq. (1) with the disturbance value `d` already evaluated.
    fn rhs(&self, d: f64, s: &QuadState) -> QuadState {
        let (sf, cf) = s.att.x.sin_cos();
        let (st, ct) = s.att.y.sin_cos();
        let (sp, cp) = s.att.z.sin_cos();
        let (dphi, dth, dpsi) = (s.rate.x, s.rate.y, s.rate.z);
        let a = self.thrust_accel;
        QuadState {
            pos: s.vel,
            att: s.rate,
            vel: Vector3::new(
                a * (cf * st * cp + sf * sp) + d,
                a * (cf * st * sp - sf * cp) + d,
                a * cf * ct - self.g + d,
            ),
            rate: Vector3::new(
                self.gyro[0] * dth * dpsi + self.torque_accel[0] + d,
                self.gyro[1] * dphi * dpsi + self.torque_accel[1] + d,
                self.gyro[2] * dphi * dth + self.torque_accel[2] + d,
            ),
        }
    }

    /// One RK4 substep of length `dt`; `d` is the disturbance at its start, middle and end.
    fn rk4(&self, dt: f64, d: [f64; 3], s: &QuadState) -> QuadState {
        let add = |a: &QuadState, k: &QuadState, c: f64| QuadState {
            pos: a.pos + k.pos * c,
            att: a.att + k.att * c,
            vel: a.vel + k.vel * c,
            rate: a.rate + k.rate * c,
        };
        let k1 = self.rhs(d[0], s);
        let k2 = self.rhs(d[1], &add(s, &k1, 0.5 * dt));
        let k3 = self.rhs(d[1], &add(s, &k2, 0.5 * dt));
        let k4 = self.rhs(d[2], &add(s, &k3, dt));
        QuadState {
            pos: s.pos + (k1.pos + 2.0 * k2.pos + 2.0 * k3.pos + k4.pos) * (dt / 6.0),
            att: s.att + (k1.att + 2.0 * k2.att + 2.0 * k3.att + k4.att) * (dt / 6.0),
            vel: s.vel + (k1.vel + 2.0 * k2.vel + 2.0 * k3.vel + k4.vel) * (dt / 6.0),
            rate: s.rate + (k1.rate + 2.0 * k2.rate + 2.0 * k3.rate + k4.rate) * (dt / 6.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_disturbance() -> PlantParams {
        PlantParams {
            disturbance: Disturbance {
                enabled: false,
                scale: 1.0,
            },
            ..PlantParams::DEFAULT
        }
    }

    #[test]
    fn hover_equilibrium_at_mg() {
        let p = no_disturbance();
        let mut plant = Plant::new(p, QuadState::default()).unwrap();
        let hover = Command {
            u1: p.m * p.g,
            ..Command::default()
        };
        for k in 0..1000 {
            plant.step(k as f64 * 1e-3, 1e-3, &hover).unwrap();
        }
        assert!(plant.state().to_array().iter().all(|v| v.abs() < 1e-12));
    }

    #[test]
    fn free_fall_at_zero_thrust() {
        let p = no_disturbance();
        let mut plant = Plant::new(p, QuadState::default()).unwrap();
        let t_end = 1.0;
        for k in 0..100 {
            plant
                .step(k as f64 * 0.01, 0.01, &Command::default())
                .unwrap();
        }
        let s = plant.state();
        assert!((s.pos.z + 0.5 * p.g * t_end * t_end).abs() < 1e-10);
        assert!((s.vel.z + p.g * t_end).abs() < 1e-10);
    }

    #[test]
    fn inputs_are_saturated_and_reported() {
        let mut plant = Plant::new(no_disturbance(), QuadState::default()).unwrap();
        let cmd = Command {
            u1: 100.0,
            u_phi: -5.0,
            u_theta: 0.5,
            u_psi: 3.0,
        };
        plant.step(0.0, 1e-3, &cmd).unwrap();
        assert_eq!(plant.applied().to_array(), [40.0, -2.0, 0.5, 2.0]);
    }

    #[test]
    fn invalid_parameters_are_rejected() {
        let bad = |f: fn(&mut PlantParams)| {
            let mut p = PlantParams::DEFAULT;
            f(&mut p);
            Plant::new(p, QuadState::default()).unwrap_err()
        };
        assert_eq!(bad(|p| p.m = 0.0).name, "m");
        assert_eq!(bad(|p| p.m = f64::NAN).name, "m");
        assert_eq!(bad(|p| p.inertia[1] = -1.0).name, "I_y");
        assert_eq!(bad(|p| p.saturation.u1 = [5.0, 1.0]).name, "U1");
        assert_eq!(bad(|p| p.saturation.u_psi = [0.0, 0.0]).name, "U_psi");
        assert_eq!(bad(|p| p.max_substep = 0.0).name, "max_substep");
        assert_eq!(bad(|p| p.max_substep = 1e-300).name, "max_substep");
        assert_eq!(bad(|p| p.max_substep = 5e-324).name, "max_substep");
        assert_eq!(bad(|p| p.max_substeps = 0).name, "max_substeps");
        assert_eq!(
            bad(|p| p.disturbance.scale = f64::INFINITY).name,
            "disturbance_scale"
        );
    }

    #[test]
    fn non_finite_input_and_bad_step_are_refused() {
        let mut plant = Plant::new(no_disturbance(), QuadState::default()).unwrap();
        let before = plant.clone();
        let nan = Command {
            u1: f64::NAN,
            ..Command::default()
        };
        assert!(matches!(
            plant.step(0.0, 1e-3, &nan),
            Err(PlantError::NonFiniteInput("U1", _))
        ));
        assert!(matches!(
            plant.step(0.0, 0.0, &Command::default()),
            Err(PlantError::BadStep(_))
        ));
        assert_eq!(plant, before);
    }

    /// A step needing more than `max_substeps` substeps is refused before any work, whatever
    /// its length: the defect was a step of 1e9 s taking ceil(1e13) substeps.
    #[test]
    fn a_step_too_long_for_the_substep_limit_is_refused_without_work() {
        let mut plant = Plant::new(no_disturbance(), QuadState::default()).unwrap();
        let before = plant.clone();
        for h in [1e9, 1e308, 10.000001, f64::MAX] {
            let r = plant.step(0.0, h, &Command::default());
            assert!(
                matches!(r, Err(PlantError::TooManySubsteps { .. })),
                "{h}: {r:?}"
            );
            assert_eq!(plant, before);
        }
        // Exactly the limit is allowed: 100 000 substeps of 0.1 ms.
        assert!(plant.step(0.0, 10.0, &Command::default()).is_ok());
    }

    /// The fast step against the scalar reference over many steps of a tumbling vehicle
    /// (rates up to 40 rad/s, so that stages also take the glibc fallback), after the
    /// disturbance switch too: equal to rounding.
    #[test]
    fn fast_step_is_the_reference_to_rounding() {
        let s = QuadState {
            rate: Vector3::new(3.0, -2.0, 40.0),
            att: Vector3::new(0.3, -0.2, 1.0),
            ..QuadState::default()
        };
        for h in [1e-3, 5e-4, 2e-3, 0.2] {
            let mut fast = Plant::new(PlantParams::DEFAULT, s).unwrap();
            let mut reference = fast.clone();
            let cmd = Command {
                u1: 21.0,
                u_phi: 0.01,
                u_theta: -0.02,
                u_psi: 0.003,
            };
            let mut t = 4.5;
            for _ in 0..(0.5 / h) as usize {
                fast.step(t, h, &cmd).unwrap();
                reference.step_reference(t, h, &cmd).unwrap();
                t += h;
            }
            let (a, b) = (fast.state().to_array(), reference.state().to_array());
            for i in 0..12 {
                let scale = b[i].abs().max(1.0);
                assert!(
                    (a[i] - b[i]).abs() <= 1e-13 * scale,
                    "h {h}, state {i}: {} {}",
                    a[i],
                    b[i]
                );
            }
            assert_eq!(fast.disturbance(), reference.disturbance());
            assert_eq!(fast.applied(), reference.applied());
        }
    }

    #[test]
    fn leaving_the_sane_region_is_an_error_not_nan() {
        let mut s = QuadState::default();
        s.pos.x = 0.99 * Plant::SANE_LIMIT;
        s.vel.x = 0.1 * Plant::SANE_LIMIT;
        let mut plant = Plant::new(no_disturbance(), s).unwrap();
        let r = plant.step(0.0, 1.0, &Command::default());
        assert!(matches!(r, Err(PlantError::LeftSaneRegion { .. })));
        assert_eq!(plant.state(), &s);
    }
}
