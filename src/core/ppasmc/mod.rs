//! PPASMC: the adaptive prescribed-performance non-singular fast terminal backstepping
//! sliding-mode controller of section 3, one scalar channel per axis (x, y, z, φ, θ, ψ), with
//! the outer position loop feeding the inner attitude loop through eq. (4).

pub mod envelope;
pub mod lanes;
pub mod observer;
pub mod offset;
pub mod reaching_law;
pub mod surface;
pub mod transform;

use crate::core::cascade::{self, AttitudeFilters, LoopParams};
use crate::core::controller::{ControlOutput, Controller, ControllerKind};
use crate::core::error::{Check, ParamError};
use crate::core::types::{QuadState, ReferenceSample};
use envelope::{CompensationDenominator, RhoCGuard, RhoCUpdate};
use nalgebra::{Vector3, Vector6};
#[cfg(any(test, feature = "scalar-reference"))]
use observer::{RbfInput, MAX_NODES};
use observer::{RbfParams, RbfState};
use reaching_law::ReachingLaw;
use serde::{Deserialize, Serialize};
use surface::Surface;

/// What Δu of eq. (19) means on the position channels (see docs/paper-notes.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum AntiWindupInput {
    /// As printed, eq. (3): `sat(U_x) = sat(U1)(cφ sθ cψ + sφ sψ)` with the *measured*
    /// attitude, minus U_xd. Attitude lag counts as saturation.
    Eq3MeasuredAttitude,
    /// Only the thrust saturation: `(sat(U1)/U1 − 1) U_xd`.
    ThrustSaturationOnly,
}

/// The auxiliary system that integrates Δu (section 3.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum AntiWindupForm {
    /// Eq. (19) as printed: `ξ̇ = −k_ξ ξ + Δu`. While a position channel saturates, ξ feeds on
    /// itself through s (eq. (25)) and u_d (eq. (30)) and grows as e^{2.5 t}
    /// (docs/paper-notes.md).
    Eq19,
    /// The auxiliary design system of M. Chen, S. S. Ge and B. Ren, "Adaptive tracking control
    /// of uncertain MIMO nonlinear systems with input constraints", Automatica 47(3),
    /// 452–465 (2011), on each channel with s of eq. (25) in place of their last error z_n:
    /// `ξ̇ = −k_ξ ξ − (|s Δu| + ½Δu²)/ξ² · ξ + Δu` for |ξ| ≥ μ, `ξ̇ = 0` for |ξ| < μ. Along it
    /// `d(ξ²/2)/dt ≤ −(k_ξ − ½) ξ² − |s Δu|` outside μ, so ξ stays bounded for k_ξ > ½.
    /// μ is [`PpasmcParams::mu_xi`]. Started at ξ = 0 (inside μ), ξ never moves: the form as
    /// published switches the auxiliary system off. The correction term is integrated
    /// implicitly (see [`AntiWindupForm::xi_rates`]).
    ChenGeRen,
    /// The same outside |ξ| ≥ μ, eq. (19) inside: ξ follows the paper while |ξ| < μ and is
    /// held near μ while a channel stays saturated (our variant: the published form is inert
    /// from ξ(0) = 0).
    ChenGeRenEq19Inside,
}

impl AntiWindupForm {
    /// ξ̇ on a channel whose μ is `mu`, for `ξ`, `Δu` and the sliding variable `s`, split as
    /// `ξ̇ = r − g ξ`: `(r, g)`. Chen, Ge & Ren's correction `(|sΔu| + ½Δu²)/ξ²` goes into
    /// `g ≥ 0`, which [`Controller::commit`] integrates implicitly (`ξ ← (ξ + h r)/(1 + h g)`):
    /// it reaches Δu²/μ², far beyond the 2/h that forward Euler tolerates, while a channel
    /// saturates by hundreds of newtons.
    pub fn xi_rates(&self, k_xi: f64, xi: f64, du: f64, s: f64, mu: f64) -> (f64, f64) {
        let eq19 = -k_xi * xi + du;
        let chen = || (eq19, ((s * du).abs() + 0.5 * du * du) / (xi * xi));
        match self {
            Self::Eq19 => (eq19, 0.0),
            Self::ChenGeRen | Self::ChenGeRenEq19Inside if xi.abs() >= mu => chen(),
            Self::ChenGeRen => (0.0, 0.0),
            Self::ChenGeRenEq19Inside => (eq19, 0.0),
        }
    }
}

/// When e1(0) of eq. (6), the time origin of β in eq. (7), the envelope's ρ_c of eq. (9) and
/// the command filters are (re)captured. The paper captures them at t = 0; a co-simulation
/// master may give the first sample against a zero reference (docs/paper-notes.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FirstSample {
    /// At the first sample the controller commits, and never again (the paper's reading).
    Capture,
    /// Also whenever an input jumps between two committed samples: a measured x1_i or a
    /// reference value y (x_d, y_d, z_d, ψ_d) with
    /// `|y_k − y_{k−1} − (t_k − t_{k−1})(ẏ_k + ẏ_{k−1})/2| > fraction · ρ∞` of its channel.
    /// For the plant (inputs held over a step) and the smooth reference the trapezoid rule
    /// predicts y_k to O(h³), so nothing continuous triggers it; a reference that starts at 0,
    /// or steps, or a state sample that is not the plant's, does. `fraction` is
    /// [`PpasmcParams::reseed_fraction`].
    ReseedOnJump,
    /// Also whenever the error leaves the envelope (|e_n| ≥ ρ, eq. (11) clamped).
    ReseedOnEnvelopeExit,
}

/// Every gain of section 4 and the choices the paper leaves open. Axis order x, y, z, φ, θ, ψ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PpasmcParams {
    pub loop_params: LoopParams,
    /// ρ0 of eq. (8): envelope half-width at t = 0; m and rad.
    pub rho_0: [f64; 6],
    /// ρ∞ of eq. (8): steady envelope half-width; m and rad.
    pub rho_inf: [f64; 6],
    /// η of eq. (24), 1/s.
    pub eta: [f64; 6],
    /// T_s of eq. (7) on the position channels, s (not given by the paper).
    pub t_s_position: f64,
    /// T_s of eq. (7) on the attitude channels, s (not given by the paper).
    pub t_s_attitude: f64,
    /// k_ξ of eq. (19), 1/s.
    pub k_xi: f64,
    /// C1 of eq. (9), 1/s.
    pub c_1: f64,
    /// C2 of eq. (10) (not given by the paper); 0 switches the compensation ρ_c off.
    pub c_2: f64,
    /// Denominator of eqs. (9)–(10).
    pub compensation: CompensationDenominator,
    pub surface: Surface,
    pub reaching_law: ReachingLaw,
    pub rbf: RbfParams,
    pub anti_windup_input: AntiWindupInput,
    /// How ρ_c of eq. (9) is advanced over a step.
    #[serde(default)]
    pub rho_c_update: RhoCUpdate,
    /// Floor on ρ of eq. (8), which eqs. (11), (13), (14) divide by, as a fraction of ρ∞:
    /// ρ is replaced by `max(ρ, f ρ∞)` (with ρ̇ = ρ̈ = 0 while the floor holds). 0 (default)
    /// disables it. With ρ_c ≥ 0, as in the continuous system, ρ ≥ ρ∞ and a floor f ≤ 1 is
    /// never active.
    #[serde(default)]
    pub rho_floor_fraction: f64,
    /// The auxiliary system of section 3.3.
    #[serde(default = "default_anti_windup")]
    pub anti_windup: AntiWindupForm,
    /// When e1(0), t0, ρ_c and the command filters are (re)captured.
    #[serde(default = "default_first_sample")]
    pub first_sample: FirstSample,
    /// μ of the Chen–Ge–Ren auxiliary system: `[on x, y, z (N·s), on φ, θ, ψ (N·m·s)]`.
    #[serde(default = "default_mu_xi")]
    pub mu_xi: [f64; 2],
    /// The jump that re-seeds ([`FirstSample::ReseedOnJump`]), as a fraction of ρ∞.
    #[serde(default = "default_reseed_fraction")]
    pub reseed_fraction: f64,
    /// Guard on ρ_c of eq. (9) against sustained saturation ([`RhoCGuard`]); `Unguarded`
    /// (default) is the paper's.
    #[serde(default)]
    pub rho_c_guard: RhoCGuard,
    /// ρ̄_c of [`RhoCGuard::Cap`] and [`RhoCGuard::Leakage`], per channel; m and rad. The
    /// default is ρ0 − ρ∞ of the paper's gains: the envelope is never wider than at t = 0.
    #[serde(default = "default_rho_c_max")]
    pub rho_c_max: [f64; 6],
    /// σ of [`RhoCGuard::Leakage`], 1/s.
    #[serde(default = "default_rho_c_sigma")]
    pub rho_c_sigma: f64,
}

fn default_rho_c_max() -> [f64; 6] {
    PpasmcParams::DEFAULT.rho_c_max
}

fn default_rho_c_sigma() -> f64 {
    PpasmcParams::DEFAULT.rho_c_sigma
}

fn default_mu_xi() -> [f64; 2] {
    PpasmcParams::DEFAULT.mu_xi
}

fn default_reseed_fraction() -> f64 {
    PpasmcParams::DEFAULT.reseed_fraction
}

fn default_anti_windup() -> AntiWindupForm {
    AntiWindupForm::Eq19
}

fn default_first_sample() -> FirstSample {
    FirstSample::Capture
}

impl PpasmcParams {
    /// The paper's controller as this project reads it (docs/paper-notes.md): section 4's
    /// gains and the choices the paper leaves open. The core's default.
    pub const DEFAULT: Self = Self::PAPER;

    /// The configuration of the default FMU (docs/paper-notes.md, "Defaults"): the paper's
    /// gains, with a first sample that may come before the reference is valid re-seeded, ξ of
    /// eq. (19) bounded while saturated, and ρ_c advanced by its exact step with the floor,
    /// held at 0 while its input saturates and capped at ρ0 − ρ∞ otherwise.
    pub const ROBUST: Self = Self {
        first_sample: FirstSample::ReseedOnJump,
        anti_windup: AntiWindupForm::ChenGeRenEq19Inside,
        rho_c_update: RhoCUpdate::ExactExponential,
        rho_floor_fraction: 1.0,
        rho_c_guard: RhoCGuard::CapConditionalCascade,
        ..Self::PAPER
    };

    pub const PAPER: Self = Self {
        loop_params: LoopParams::DEFAULT,
        rho_0: [1.0, 0.6, 0.6, 0.2, 0.6, 0.6],
        rho_inf: [0.05, 0.05, 0.05, 0.02, 0.02, 0.02],
        eta: [2.0, 2.0, 2.0, 1.0, 1.0, 10.0],
        t_s_position: 1.5,
        t_s_attitude: 1.0,
        k_xi: 1.0,
        c_1: 0.5,
        c_2: 1.0,
        compensation: CompensationDenominator::Symmetric,
        surface: Surface::DEFAULT,
        reaching_law: ReachingLaw::DEFAULT,
        rbf: RbfParams::DEFAULT,
        anti_windup_input: AntiWindupInput::Eq3MeasuredAttitude,
        rho_c_update: RhoCUpdate::ForwardEuler,
        rho_floor_fraction: 0.0,
        anti_windup: AntiWindupForm::Eq19,
        first_sample: FirstSample::Capture,
        mu_xi: [2.5, 0.01],
        reseed_fraction: 0.5,
        rho_c_guard: RhoCGuard::Unguarded,
        rho_c_max: [0.95, 0.55, 0.55, 0.18, 0.58, 0.58],
        rho_c_sigma: 100.0,
    };
}

impl Default for PpasmcParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

const AXES: [&str; 6] = ["x", "y", "z", "phi", "theta", "psi"];

impl PpasmcParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        self.loop_params.validate()?;
        for (i, a) in AXES.iter().enumerate() {
            Check::positive(&format!("rho_inf_{a}"), self.rho_inf[i])?;
            Check::finite(&format!("rho_0_{a}"), self.rho_0[i])?;
            if self.rho_0[i] <= self.rho_inf[i] {
                return Err(ParamError::new(
                    format!("rho_0_{a}"),
                    format!(
                        "must exceed rho_inf_{a} = {} (eq. (8)), got {}",
                        self.rho_inf[i], self.rho_0[i]
                    ),
                ));
            }
            Check::positive(&format!("eta_{a}"), self.eta[i])?;
        }
        Check::positive("T_s_position", self.t_s_position)?;
        Check::positive("T_s_attitude", self.t_s_attitude)?;
        Check::positive("k_xi", self.k_xi)?;
        Check::positive("C_1", self.c_1)?;
        // C2 = 0 switches the compensation ρ_c of eqs. (9)–(10) off (ρ_c1 = 0, ρ_c stays 0).
        Check::non_negative("C_2", self.c_2)?;
        if !(0.0..=1.0).contains(&self.rho_floor_fraction) {
            return Err(ParamError::new(
                "rho_floor_fraction",
                format!("must lie in [0, 1], got {}", self.rho_floor_fraction),
            ));
        }
        Check::positive("mu_xi_position", self.mu_xi[0])?;
        Check::positive("mu_xi_attitude", self.mu_xi[1])?;
        Check::positive("reseed_fraction", self.reseed_fraction)?;
        for (i, a) in AXES.iter().enumerate() {
            Check::positive(&format!("rho_c_max_{a}"), self.rho_c_max[i])?;
        }
        Check::non_negative("rho_c_sigma", self.rho_c_sigma)?;
        self.surface.validate()?;
        self.reaching_law.validate()?;
        self.rbf.validate()
    }

    /// Rejects a control step h (s) one of the controller's forward-Euler recursions cannot
    /// take: the command filter ([`LoopParams::validate_step`]); ρ_c of eq. (9), unless it is
    /// advanced exactly (rate κ up to `C1/(1 − B_MAX)` at the clamp of b; forward Euler is
    /// stable for κh < 2 but keeps ρ_c ≥ 0 only for `κh ≤ 1`, i.e. `h ≤ (1 − B_MAX)/C1`,
    /// 2 ms with C1 = 0.5); ξ of eq. (19) (`k_ξ h < 2`); ŵ and λ̂ of eq. (32) (`σ1 h < 2`,
    /// `σ2 h < 2`).
    pub fn validate_step(&self, h: f64) -> Result<(), ParamError> {
        self.loop_params.validate_step(h)?;
        let euler = |name: &str, what: &str, rate: f64| -> Result<(), ParamError> {
            if rate * h >= 2.0 {
                Err(ParamError::new(
                    name,
                    format!(
                        "the forward-Euler update of {what} is unstable for rate*h >= 2: rate {rate} 1/s \
                         with control step h = {h} s gives {:.4}; the step must be below {:.6} s",
                        rate * h,
                        2.0 / rate
                    ),
                ))
            } else {
                Ok(())
            }
        };
        if self.rho_c_update == RhoCUpdate::ForwardEuler {
            // Positivity, not only stability: for κh > 1 the step overshoots ρ_c1 ≥ 0, ρ_c
            // turns negative and ρ, which eqs. (11)–(14) divide by, can reach 0.
            // The leakage guard adds σ to the rate above its level.
            let (mut k, mut leak) = (envelope::rho_c_rate_max(self.c_1), String::new());
            if self.rho_c_guard == RhoCGuard::Leakage {
                k += self.rho_c_sigma;
                leak = " + rho_c_sigma".into();
            }
            if k * h > 1.0 {
                return Err(ParamError::new(
                    "C_1",
                    format!(
                        "the forward-Euler update of rho_c (eq. (9)) overshoots at the clamp of b: \
                         its rate C_1/(1 - {}){leak} = {k} 1/s times the control step h = {h} s is {:.4} > 1, \
                         so rho_c can turn negative and rho reach 0 (it diverges for > 2); \
                         use h <= {:.6} s, a smaller C_1, or the exact exponential rho_c update",
                        transform::B_MAX,
                        k * h,
                        1.0 / k
                    ),
                ));
            }
        }
        euler("k_xi", "xi (eq. (19))", self.k_xi)?;
        euler("sigma1", "the RBF weights (eq. (32))", self.rbf.sigma1)?;
        euler("sigma2", "lambda_hat (eq. (32))", self.rbf.sigma2)
    }
}

/// Internal states of one channel.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct ChannelState {
    /// ρ_c of eq. (9).
    rho_c: f64,
    /// ξ of eq. (19), in units of the channel's input (N or N·m) times s.
    xi: f64,
    rbf: RbfState,
    /// The input that drives the channel (U1 for x, y, z; the torque for φ, θ, ψ) saturated
    /// at the last committed sample ([`RhoCGuard::Conditional`]).
    #[serde(default)]
    saturated: bool,
}

/// Captured at the first sample: the time origin of β(t) and e1(0) of eq. (6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Start {
    t0: f64,
    e1_0: [f64; 6],
}

/// What a sample saw, for [`FirstSample::ReseedOnJump`]: `x1`, `x2` of eq. (3) and the
/// reference `[x_d, y_d, z_d, ψ_d]` with its rates.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct Seen {
    t: f64,
    x1: [f64; 6],
    x2: [f64; 6],
    r: [f64; 4],
    dr: [f64; 4],
}

impl Seen {
    fn new(t: f64, x: &QuadState, r: &ReferenceSample) -> Self {
        let (x1, x2) = (x.x1(), x.x2());
        Self {
            t,
            x1: std::array::from_fn(|i| x1[i]),
            x2: std::array::from_fn(|i| x2[i]),
            r: [r.pos.x, r.pos.y, r.pos.z, r.psi[0]],
            dr: [r.vel.x, r.vel.y, r.vel.z, r.psi[1]],
        }
    }

    /// True when some input moved by more than `fraction · ρ∞` of its channel beyond what the
    /// trapezoid rule predicts from its rates since `last`.
    fn jumped_from(&self, last: &Seen, fraction: f64, rho_inf: &[f64; 6]) -> bool {
        let h = self.t - last.t;
        let off = |y: f64, y0: f64, dy: f64, dy0: f64| (y - y0 - 0.5 * h * (dy + dy0)).abs();
        let state = (0..6)
            .any(|i| off(self.x1[i], last.x1[i], self.x2[i], last.x2[i]) > fraction * rho_inf[i]);
        let reference = (0..4).any(|j| {
            let i = if j == 3 { 5 } else { j };
            off(self.r[j], last.r[j], self.dr[j], last.dr[j]) > fraction * rho_inf[i]
        });
        state || reference
    }
}

/// The PPASMC controller: parameters and internal states.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ppasmc {
    params: PpasmcParams,
    start: Option<Start>,
    channels: [ChannelState; 6],
    /// Command filters for φ_d and θ_d.
    filters: AttitudeFilters,
    /// The inputs of the last committed sample.
    #[serde(default)]
    last: Option<Seen>,
    /// The fast path's lane parameters, derived from `params` on first use.
    #[serde(skip)]
    lanes: LaneCache,
}

/// [`lanes::LaneParams`] of the two stages (x, y, z, ψ and φ, θ), computed once from the
/// parameters; not part of the controller's state (equal whatever it holds).
#[derive(Debug, Clone, Default)]
struct LaneCache(std::sync::OnceLock<(lanes::LaneParams<4>, lanes::LaneParams<2>)>);

impl PartialEq for LaneCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::ops::Deref for LaneCache {
    type Target = std::sync::OnceLock<(lanes::LaneParams<4>, lanes::LaneParams<2>)>;
    fn deref(&self) -> &Self::Target {
        &self.0
    }
}

/// Everything one channel computes at a sample.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ChannelEval {
    u: f64,
    e1: f64,
    s: f64,
    d_hat: f64,
    lower: f64,
    upper: f64,
    violated: bool,
    d_rho_c: f64,
    /// ρ_c1 of eq. (10) and the rate κ of eq. (9) at this sample (for the exact step).
    rho_c1: f64,
    kappa: f64,
    d_rbf: RbfState,
}

/// A whole PPASMC sample: the output and every state derivative.
#[derive(Debug, Clone)]
pub struct Sample {
    out: ControlOutput,
    e1_0: [f64; 6],
    raw_attitude: [f64; 2],
    channels: [ChannelEval; 6],
    d_xi: [f64; 6],
    /// The implicit part g of ξ̇ = d_xi − g ξ ([`AntiWindupForm::xi_rates`]); 0 for eq. (19).
    xi_gain: [f64; 6],
    /// μ of [`AntiWindupForm::ChenGeRenEq19Inside`] on a channel whose ξ starts the step
    /// inside it: a step of eq. (19) stops at |ξ| = μ, where the correction takes over (as
    /// the continuous system does). Infinite otherwise.
    xi_limit: [f64; 6],
    /// This sample re-seeds e1(0), t0, ρ_c and the command filters ([`FirstSample`]).
    reseed: bool,
    /// The input that drives each channel saturates at this sample (U1 for x, y, z).
    saturated: [bool; 6],
    seen: Seen,
}

impl Sample {
    /// A placeholder for a slot that is written before it is read (`core::batch`).
    pub(crate) fn unset() -> Self {
        Sample {
            out: ControlOutput::default(),
            e1_0: [0.0; 6],
            raw_attitude: [0.0; 2],
            channels: [ChannelEval::default(); 6],
            d_xi: [0.0; 6],
            xi_gain: [0.0; 6],
            xi_limit: [f64::INFINITY; 6],
            reseed: false,
            saturated: [false; 6],
            seen: Seen::default(),
        }
    }
}

/// The parts of a [`Sample`] that advance PPASMC's internal states in
/// [`Controller::commit`]. [`Sample::splice`] commits a mix of two samples, block by block: the
/// injection experiments of `examples/masters.rs` use it to find which state turns an
/// inconsistency between the output and the committed sample into divergence.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateBlock {
    /// ξ of eq. (19) on channel i (through Δu and the form of the auxiliary system).
    Xi(usize),
    /// ρ_c of eq. (9) on channel i.
    RhoC(usize),
    /// ŵ_r and λ̂ of eq. (32) on channel i.
    Observer(usize),
    /// The command filters of φ_d and θ_d (the raw eq. (4) commands they are driven by).
    CommandFilters,
    /// e1(0) of eq. (6), captured when the controller commits its first sample.
    Start,
}

impl StateBlock {
    /// Every block, channel by channel.
    pub fn all() -> Vec<StateBlock> {
        let mut v = Vec::with_capacity(20);
        for i in 0..6 {
            v.extend([Self::Xi(i), Self::RhoC(i), Self::Observer(i)]);
        }
        v.extend([Self::CommandFilters, Self::Start]);
        v
    }
}

impl Sample {
    /// Replaces what `block` commits by what `other` would commit. Samples of the same
    /// controller state only (the derivatives are taken as they are).
    pub fn splice(&mut self, other: &Sample, block: StateBlock) {
        match block {
            StateBlock::Xi(i) => {
                self.d_xi[i] = other.d_xi[i];
                self.xi_gain[i] = other.xi_gain[i];
                self.xi_limit[i] = other.xi_limit[i];
            }
            StateBlock::RhoC(i) => {
                let (c, o) = (&mut self.channels[i], &other.channels[i]);
                c.d_rho_c = o.d_rho_c;
                c.rho_c1 = o.rho_c1;
                c.kappa = o.kappa;
                self.saturated[i] = other.saturated[i];
            }
            StateBlock::Observer(i) => self.channels[i].d_rbf = other.channels[i].d_rbf,
            StateBlock::CommandFilters => self.raw_attitude = other.raw_attitude,
            StateBlock::Start => self.e1_0 = other.e1_0,
        }
    }
}

/// Parameter functions every channel of a sample uses, computed once per sample.
#[cfg(any(test, feature = "scalar-reference"))]
struct Constants {
    /// `n^{1−Δ}` of eq. (20).
    n_pow: f64,
    /// `ln k_s2` of eq. (25).
    ln_k_s2: f64,
}

/// The desired value of one axis and its first two derivatives.
#[cfg(any(test, feature = "scalar-reference"))]
type Desired = [f64; 3];

/// How a sample's channels and cascade are computed: the fast path or the scalar reference.
type Front = fn(&Ppasmc, f64, &QuadState, &ReferenceSample) -> FrontOut;

/// The fronts of `N` controllers from [`Ppasmc::front_batch`].
pub(crate) struct BatchFront<const N: usize> {
    ev: [lanes::LaneEval<N>; 6],
    att: [(cascade::AttitudeCommand, Vector3<f64>); N],
    desired: [[[f64; 3]; 6]; N],
    e1_0: [[f64; 6]; N],
}

impl<const N: usize> BatchFront<N> {
    /// Fronts that [`Ppasmc::front_batch`] overwrites.
    pub(crate) fn unset() -> Self {
        let attitude = cascade::AttitudeCommand {
            phi_d: 0.0,
            theta_d: 0.0,
            u1: 0.0,
            uz_floored: false,
        };
        BatchFront {
            ev: [lanes::LaneEval::ZERO; 6],
            att: [(attitude, Vector3::zeros()); N],
            desired: [[[0.0; 3]; 6]; N],
            e1_0: [[0.0; 6]; N],
        }
    }

    /// The front of lane `k`.
    #[inline(always)]
    pub(crate) fn front(&self, k: usize) -> FrontOut {
        let e = &self.ev;
        let ch = [
            e[0].lane(k),
            e[1].lane(k),
            e[2].lane(k),
            e[3].lane(k),
            e[4].lane(k),
            e[5].lane(k),
        ];
        let (attitude, u_pos) = self.att[k];
        (
            ch,
            cascade_of(&ch, attitude, u_pos, self.desired[k]),
            self.e1_0[k],
        )
    }
}

/// The cascade of a sample from its six channels: U1 from eq. (4), the torques from the
/// attitude channels.
#[inline(always)]
fn cascade_of(
    ch: &[ChannelEval; 6],
    attitude: cascade::AttitudeCommand,
    u_pos: Vector3<f64>,
    desired: [[f64; 3]; 6],
) -> cascade::CascadeEval {
    cascade::CascadeEval {
        command: crate::core::types::Command {
            u1: attitude.u1,
            u_phi: ch[3].u,
            u_theta: ch[4].u,
            u_psi: ch[5].u,
        },
        attitude,
        u_pos,
        desired,
    }
}

/// The channels of a sample, its cascade and e1(0).
pub(crate) type FrontOut = ([ChannelEval; 6], cascade::CascadeEval, [f64; 6]);

impl Ppasmc {
    pub fn new(params: PpasmcParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            params,
            start: None,
            channels: [ChannelState::default(); 6],
            filters: AttitudeFilters::default(),
            last: None,
            lanes: LaneCache::default(),
        })
    }

    /// Checks a controller that was not built by [`Ppasmc::new`] (restored from a saved state):
    /// its parameters as `new` does, and its internal states ([`Ppasmc::check_state`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.params.validate()?;
        self.check_state()
    }

    /// Every internal state (e1(0) once captured, ρ_c, ξ, ŵ, λ̂ per axis, the command
    /// filters) finite and within [`crate::core::error::STATE_BOUND`].
    pub fn check_state(&self) -> Result<(), ParamError> {
        if let Some(s) = &self.start {
            Check::finite_state("t0", &[s.t0])?;
            Check::bounded_state(&s.e1_0, || "e1(0)".into())?;
        }
        // Every sample: one branch-free pass first, the named checks only if it fails.
        // `|v| <= bound` is false for NaN: the same test as `is_nan || |v| > bound`.
        let within = |v: f64| v.abs() <= crate::core::error::STATE_BOUND;
        let ok = self.channels.iter().fold(true, |ok, c| {
            c.rbf.w_hat.iter().fold(
                ok & within(c.rho_c) & within(c.xi) & within(c.rbf.lambda_hat),
                |ok, &w| ok & within(w),
            )
        });
        if ok {
            return self.filters.check_state();
        }
        for (c, a) in self.channels.iter().zip(AXES) {
            Check::bounded_state(&[c.rho_c], || format!("rho_c_{a}"))?;
            Check::bounded_state(&[c.xi], || format!("xi_{a}"))?;
            Check::bounded_state(&c.rbf.w_hat, || format!("w_hat_{a}"))?;
            Check::bounded_state(&[c.rbf.lambda_hat], || format!("lambda_hat_{a}"))?;
        }
        self.filters.check_state()
    }

    /// Whether channel `i`'s ρ_c guard sees its input saturated at the last committed sample:
    /// the channel's own input, and for φ, θ, ψ under
    /// [`RhoCGuard::CapConditionalCascade`] also U1 (through z's flag).
    pub(crate) fn guard_saturated(&self, i: usize) -> bool {
        self.channels[i].saturated
            || (self.params.rho_c_guard == RhoCGuard::CapConditionalCascade
                && i >= 3
                && self.channels[2].saturated)
    }

    /// The time origin t0 of β (eq. (7)) once captured: the first sample's time, or that of
    /// the last re-seed ([`FirstSample`]).
    pub fn t0(&self) -> Option<f64> {
        self.start.map(|s| s.t0)
    }

    /// The states a re-seed starts from: no e1(0) and time origin yet, ρ_c = 0, the command
    /// filters restarted on the next raw commands. ξ and the observer keep their values.
    fn reseeded(&self) -> Self {
        let mut c = self.clone();
        c.reset_start();
        c
    }

    fn reset_start(&mut self) {
        self.start = None;
        for ch in &mut self.channels {
            ch.rho_c = 0.0;
        }
        self.filters = AttitudeFilters::default();
    }

    /// Whether the sample `s` calls for a re-seed under [`FirstSample`].
    pub(crate) fn wants_reseed(&self, s: &Sample) -> bool {
        if self.start.is_none() {
            return false;
        }
        match self.params.first_sample {
            FirstSample::Capture => false,
            FirstSample::ReseedOnEnvelopeExit => s.out.envelope_violation,
            FirstSample::ReseedOnJump => self.last.is_some_and(|l| {
                s.seen
                    .jumped_from(&l, self.params.reseed_fraction, &self.params.rho_inf)
            }),
        }
    }

    pub fn params(&self) -> &PpasmcParams {
        &self.params
    }

    /// One channel: eqs. (6)–(18), (20)–(21), (24)–(26) and the control law (30) (the
    /// scalar reference of [`lanes::channels`]).
    #[cfg(any(test, feature = "scalar-reference"))]
    #[allow(clippy::too_many_arguments)]
    fn channel(
        &self,
        k: &Constants,
        i: usize,
        beta: [f64; 3],
        x1: f64,
        x2: f64,
        desired: Desired,
        e1_0: f64,
        f: f64,
        g: f64,
    ) -> ChannelEval {
        let p = &self.params;
        let st = &self.channels[i];
        let e1 = x1 - desired[0];
        let de1 = x2 - desired[1];
        // Eq. (6) and its derivative.
        let e_n = e1 - e1_0 * beta[0];
        let de_n = de1 - e1_0 * beta[1];
        // Eqs. (8)–(10): ρ̇_c needs b, and ρ_c1 the nominal envelope rate.
        let [mut rho, d_rho_nom, dd_rho_nom] =
            envelope::rho(p.rho_0[i], p.rho_inf[i], beta, st.rho_c);
        let floor = p.rho_floor_fraction * p.rho_inf[i];
        let floored = p.rho_floor_fraction > 0.0 && rho < floor;
        if floored {
            rho = floor;
        }
        let b = (e_n / rho).clamp(-transform::B_MAX, transform::B_MAX);
        let mut rc1 = envelope::rho_c1(p.c_2, b, e_n, de_n, d_rho_nom, p.compensation);
        let mut kappa = envelope::rho_c_rate(p.c_1, b, p.compensation);
        let d_rho_c = if p.rho_c_guard == RhoCGuard::Unguarded {
            envelope::rho_c_dot(p.c_1, b, st.rho_c, rc1, p.compensation)
        } else {
            (kappa, rc1) = envelope::guarded_rate(
                p.rho_c_guard,
                kappa,
                st.rho_c,
                rc1,
                p.rho_c_max[i],
                p.rho_c_sigma,
                self.guard_saturated(i),
            );
            kappa * (-st.rho_c + rc1)
        };
        // Eqs. (11), (13), (14); ρ̈_c is taken as 0 (docs/paper-notes.md). A floored ρ is
        // constant.
        let rho3 = if floored {
            [rho, 0.0, 0.0]
        } else {
            [rho, d_rho_nom + d_rho_c, dd_rho_nom]
        };
        let tr = transform::transform(e_n, de_n, rho3);
        let eta = p.eta[i];
        // Eq. (24) and the surface (25).
        let e2 = de_n - tr.c + eta * tr.e_rho;
        let sf = &p.surface;
        let (gamma, slope) = sf.gamma_and_slope_with(tr.e_rho, k.ln_k_s2);
        let d_gamma = slope * tr.de_rho;
        let s = gamma + e2 + sf.k_s4 * st.xi;
        // Observer (15)–(18).
        let xr = match p.rbf.input {
            RbfInput::TrackingError => [e1, de1],
            RbfInput::TransformedError => [tr.e_rho, tr.de_rho],
        };
        let h: [f64; MAX_NODES] = p.rbf.hidden(xr);
        let (d_hat, d_rbf) = st.rbf.estimate_and_derivative(&p.rbf, &h, s);
        // Control law (30).
        let s1_dot = p.reaching_law.s1_dot_with(s, k.n_pow);
        let u = (-tr.a * tr.e_rho - d_gamma - f - d_hat + desired[2] + e1_0 * beta[2] + tr.dc
            - eta * tr.de_rho
            + sf.k_s4 * p.k_xi * st.xi
            + s1_dot)
            / g;
        ChannelEval {
            u,
            e1,
            s,
            d_hat,
            lower: e1_0 * beta[0] - rho,
            upper: e1_0 * beta[0] + rho,
            violated: tr.violated,
            d_rho_c,
            rho_c1: rc1,
            kappa,
            d_rbf,
        }
    }

    fn sample(&self, t: f64, x: &QuadState, r: &ReferenceSample) -> Sample {
        self.sample_by(t, x, r, Self::front_fast)
    }

    fn sample_by(&self, t: f64, x: &QuadState, r: &ReferenceSample, front: Front) -> Sample {
        let s = self.sample_with_states(t, x, r, front);
        if !self.wants_reseed(&s) {
            return s;
        }
        Sample {
            reseed: true,
            ..self.reseeded().sample_with_states(t, x, r, front)
        }
    }

    /// β of eq. (7) on the position and on the attitude channels, and e1(0) as far as it is
    /// captured.
    fn beta_and_start(&self, t: f64) -> ([[f64; 3]; 2], [f64; 6]) {
        let p = &self.params;
        let tau = self.start.map_or(0.0, |s| t - s.t0);
        // β of eq. (7) is the same for the three channels of a stage.
        let beta = [
            offset::beta(tau, p.t_s_position),
            offset::beta(tau, p.t_s_attitude),
        ];
        (beta, self.start.map_or([0.0; 6], |s| s.e1_0))
    }

    /// The channels and the cascade, channel by channel with glibc's functions.
    #[cfg(any(test, feature = "scalar-reference"))]
    fn front_reference(&self, t: f64, x: &QuadState, r: &ReferenceSample) -> FrontOut {
        let p = &self.params;
        let lp = &p.loop_params;
        let g = lp.g_diag();
        let f = lp.drift(x);
        let (x1, x2) = (x.x1(), x.x2());
        let k = Constants {
            n_pow: p.reaching_law.n.powf(1.0 - p.reaching_law.delta_exp),
            ln_k_s2: p.surface.k_s2.ln(),
        };
        let (beta, mut e1_0) = self.beta_and_start(t);
        let mut ch: [Option<ChannelEval>; 6] = [None; 6];
        let cas = cascade::cascade(lp, &self.filters, r, |i, desired| {
            if self.start.is_none() {
                e1_0[i] = x1[i] - desired[0];
            }
            let c = self.channel(
                &k,
                i,
                beta[i / 3],
                x1[i],
                x2[i],
                desired,
                e1_0[i],
                f[i],
                g[i],
            );
            ch[i] = Some(c);
            c.u
        });
        let ch = ch.map(|c| c.expect("the cascade evaluates every channel"));
        (ch, cas, e1_0)
    }

    /// The channels and the cascade by [`lanes::channels`], with AVX2 where the CPU has it
    /// (the same operations on 4-wide registers: the same results as without it).
    fn front_fast(&self, t: f64, x: &QuadState, r: &ReferenceSample) -> FrontOut {
        #[cfg(target_arch = "x86_64")]
        if crate::core::fastmath::avx2() {
            // SAFETY: the CPU has AVX2 and FMA (`fastmath::avx2` checked both), the only
            // features the function is compiled for.
            return unsafe { self.front_avx2(t, x, r) };
        }
        self.front_lanes::<crate::core::fastmath::V<4>>(t, x, r)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn front_avx2(&self, t: f64, x: &QuadState, r: &ReferenceSample) -> FrontOut {
        self.front_lanes::<crate::core::fastmath::avx::F64x4>(t, x, r)
    }

    /// The channels and the cascade by [`lanes::channels`]: x, y, z and ψ (whose reference
    /// does not wait for eq. (4)) on four lanes (computed on `TA`: `V<4>`, or one AVX register
    /// in the AVX2 version), then φ and θ on two.
    #[inline(always)]
    fn front_lanes<TA: crate::core::fastmath::Lanes<4>>(
        &self,
        t: f64,
        x: &QuadState,
        r: &ReferenceSample,
    ) -> FrontOut {
        const A: [usize; 4] = [0, 1, 2, 5];
        const B: [usize; 2] = [3, 4];
        let p = &self.params;
        let lp = &p.loop_params;
        let f = lp.drift(x);
        let (x1, x2) = (x.x1(), x.x2());
        let (beta, mut e1_0) = self.beta_and_start(t);
        let mut desired = [[0.0; 3]; 6];
        for (i, d) in desired.iter_mut().enumerate().take(3) {
            *d = [r.pos[i], r.vel[i], r.acc[i]];
        }
        desired[5] = r.psi;
        // Every channel is written: A and B together are the six.
        let mut ch = [ChannelEval::default(); 6];
        let (lanes_a, lanes_b) = self.lanes.get_or_init(|| {
            let p = &self.params;
            let no = "one controller's options agree";
            (
                lanes::LaneParams::new([p; 4], A).expect(no),
                lanes::LaneParams::new([p; 2], B).expect(no),
            )
        });
        if self.start.is_none() {
            for i in A {
                e1_0[i] = x1[i] - desired[i][0];
            }
        }
        self.lanes::<4, TA>(lanes_a, A, beta, x1, x2, &desired, &e1_0, f, &mut ch);
        let u_pos = Vector3::new(ch[0].u, ch[1].u, ch[2].u);
        let attitude =
            cascade::attitude_from_forces_fast(&u_pos, r.psi[0], lp.uz_min_fraction * lp.m * lp.g);
        let raw = [attitude.phi_d, attitude.theta_d];
        desired[3] = self.filters.desired(lp, raw, 0);
        desired[4] = self.filters.desired(lp, raw, 1);
        if self.start.is_none() {
            for i in B {
                e1_0[i] = x1[i] - desired[i][0];
            }
        }
        self.lanes::<2, crate::core::fastmath::V<2>>(
            lanes_b, B, beta, x1, x2, &desired, &e1_0, f, &mut ch,
        );
        let cas = cascade_of(&ch, attitude, u_pos, desired);
        (ch, cas, e1_0)
    }

    /// The fronts of `N` controllers at one sample, channel by channel on `N` lanes (the
    /// batched runner, [`crate::core::batch`]), written to `out`: lane k computes what
    /// `ctrls[k]`'s own fast path computes, operation for operation.
    #[inline(always)]
    pub(crate) fn front_batch<const N: usize, T: crate::core::fastmath::Lanes<N>>(
        ctrls: [&Ppasmc; N],
        params: &[lanes::LaneParams<N>; 6],
        t: f64,
        xs: &[QuadState; N],
        rs: &[ReferenceSample; N],
        out: &mut BatchFront<N>,
    ) {
        use crate::core::fastmath::V;
        struct Pre {
            f: Vector6<f64>,
            x1: Vector6<f64>,
            x2: Vector6<f64>,
            beta: [[f64; 3]; 2],
            e1_0: [f64; 6],
            desired: [[f64; 3]; 6],
        }
        let mut pre: [Pre; N] = std::array::from_fn(|k| {
            let c = ctrls[k];
            let lp = &c.params.loop_params;
            let (x, r) = (&xs[k], &rs[k]);
            let (beta, mut e1_0) = c.beta_and_start(t);
            let (x1, x2) = (x.x1(), x.x2());
            let mut desired = [[0.0; 3]; 6];
            for (i, d) in desired.iter_mut().enumerate().take(3) {
                *d = [r.pos[i], r.vel[i], r.acc[i]];
            }
            desired[5] = r.psi;
            if c.start.is_none() {
                for i in [0, 1, 2, 5] {
                    e1_0[i] = x1[i] - desired[i][0];
                }
            }
            Pre {
                f: lp.drift(x),
                x1,
                x2,
                beta,
                e1_0,
                desired,
            }
        });
        #[inline(always)]
        fn lane<const N: usize>(f: impl Fn(usize) -> f64) -> V<N> {
            let mut v = [0.0; N];
            for (k, v) in v.iter_mut().enumerate() {
                *v = f(k);
            }
            V(v)
        }
        #[inline(always)]
        fn channel<const N: usize, T: crate::core::fastmath::Lanes<N>>(
            i: usize,
            pre: &[Pre; N],
            ctrls: &[&Ppasmc; N],
            params: &lanes::LaneParams<N>,
        ) -> lanes::LaneEval<N> {
            let st = |k: usize| &ctrls[k].channels[i];
            let inputs = lanes::LaneInputs {
                x1: lane(|k| pre[k].x1[i]),
                x2: lane(|k| pre[k].x2[i]),
                desired: std::array::from_fn(|j| lane(|k| pre[k].desired[i][j])),
                e1_0: lane(|k| pre[k].e1_0[i]),
                f: lane(|k| pre[k].f[i]),
                beta: std::array::from_fn(|j| lane(|k| pre[k].beta[i / 3][j])),
                rho_c: lane(|k| st(k).rho_c),
                xi: lane(|k| st(k).xi),
                w_hat: std::array::from_fn(|j| lane(|k| st(k).rbf.w_hat[j])),
                lambda_hat: lane(|k| st(k).rbf.lambda_hat),
                saturated: std::array::from_fn(|k| ctrls[k].guard_saturated(i)),
            };
            lanes::channels_on::<N, T>(params, &inputs)
        }
        // Written in place: each channel's evaluation is 640 bytes at N = 4, and an array of
        // Options returned by value cost several copies of it per step.
        for i in [0, 1, 2, 5] {
            out.ev[i] = channel::<N, T>(i, &pre, &ctrls, &params[i]);
        }
        for k in 0..N {
            let c = ctrls[k];
            let lp = &c.params.loop_params;
            let u_pos = Vector3::new(out.ev[0].u.0[k], out.ev[1].u.0[k], out.ev[2].u.0[k]);
            let a = cascade::attitude_from_forces_fast(
                &u_pos,
                rs[k].psi[0],
                lp.uz_min_fraction * lp.m * lp.g,
            );
            let raw = [a.phi_d, a.theta_d];
            let p = &mut pre[k];
            p.desired[3] = c.filters.desired(lp, raw, 0);
            p.desired[4] = c.filters.desired(lp, raw, 1);
            if c.start.is_none() {
                for i in [3, 4] {
                    p.e1_0[i] = p.x1[i] - p.desired[i][0];
                }
            }
            out.att[k] = (a, u_pos);
            out.desired[k] = p.desired;
            out.e1_0[k] = p.e1_0;
        }
        for i in [3, 4] {
            out.ev[i] = channel::<N, T>(i, &pre, &ctrls, &params[i]);
        }
    }

    /// Channels `idx` on `N` lanes, computed on `T`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn lanes<const N: usize, T: crate::core::fastmath::Lanes<N>>(
        &self,
        lp: &lanes::LaneParams<N>,
        idx: [usize; N],
        beta: [[f64; 3]; 2],
        x1: Vector6<f64>,
        x2: Vector6<f64>,
        desired: &[[f64; 3]; 6],
        e1_0: &[f64; 6],
        f: Vector6<f64>,
        out: &mut [ChannelEval; 6],
    ) {
        use crate::core::fastmath::V;
        fn lane<const N: usize>(idx: [usize; N], f: impl Fn(usize) -> f64) -> V<N> {
            V(idx.map(f))
        }
        let st = &self.channels;
        let inputs = lanes::LaneInputs {
            x1: lane(idx, |i| x1[i]),
            x2: lane(idx, |i| x2[i]),
            desired: std::array::from_fn(|k| lane(idx, |i| desired[i][k])),
            e1_0: lane(idx, |i| e1_0[i]),
            f: lane(idx, |i| f[i]),
            beta: std::array::from_fn(|k| lane(idx, |i| beta[i / 3][k])),
            rho_c: lane(idx, |i| st[i].rho_c),
            xi: lane(idx, |i| st[i].xi),
            w_hat: std::array::from_fn(|j| lane(idx, |i| st[i].rbf.w_hat[j])),
            lambda_hat: lane(idx, |i| st[i].rbf.lambda_hat),
            saturated: idx.map(|i| self.guard_saturated(i)),
        };
        let e = lanes::channels_on::<N, T>(lp, &inputs);
        for (k, &i) in idx.iter().enumerate() {
            out[i] = e.lane(k);
        }
    }

    fn sample_with_states(
        &self,
        t: f64,
        x: &QuadState,
        r: &ReferenceSample,
        front: Front,
    ) -> Sample {
        let f = front(self, t, x, r);
        self.sample_from_front(x, t, r, f)
    }

    /// A sample from its channels and cascade (the rest of eqs. (19) and the outputs).
    pub(crate) fn sample_from_front(
        &self,
        x: &QuadState,
        t: f64,
        r: &ReferenceSample,
        (ch, cas, e1_0): FrontOut,
    ) -> Sample {
        let p = &self.params;
        let lp = &p.loop_params;
        let command = cas.command;
        let u_pos = cas.u_pos;

        // Anti-windup auxiliary system (19): Δu = u_sat − u_d.
        let applied = lp.saturation.apply(&command);
        let du_pos = match p.anti_windup_input {
            AntiWindupInput::Eq3MeasuredAttitude => {
                cascade::applied_force(applied.u1, &x.att) - u_pos
            }
            AntiWindupInput::ThrustSaturationOnly => {
                let ratio = if command.u1 > 0.0 {
                    applied.u1 / command.u1
                } else {
                    0.0
                };
                u_pos * (ratio - 1.0)
            }
        };
        let du = Vector6::new(
            du_pos.x,
            du_pos.y,
            du_pos.z,
            applied.u_phi - command.u_phi,
            applied.u_theta - command.u_theta,
            applied.u_psi - command.u_psi,
        );
        let mut xi_gain = [0.0; 6];
        let mut xi_limit = [f64::INFINITY; 6];
        let d_xi = std::array::from_fn(|i| {
            let xi = self.channels[i].xi;
            match p.anti_windup {
                AntiWindupForm::Eq19 => -p.k_xi * xi + du[i],
                form => {
                    let mu = p.mu_xi[i / 3];
                    let (rate, gain) = form.xi_rates(p.k_xi, xi, du[i], ch[i].s, mu);
                    xi_gain[i] = gain;
                    if xi.abs() < mu {
                        xi_limit[i] = mu;
                    }
                    rate
                }
            }
        });

        let out = ControlOutput {
            d_hat: ch.map(|c| c.d_hat),
            xi: std::array::from_fn(|i| self.channels[i].xi),
            envelope_lower: ch.map(|c| c.lower),
            envelope_upper: ch.map(|c| c.upper),
            rho_c: std::array::from_fn(|i| self.channels[i].rho_c),
            envelope_violation: ch.iter().any(|c| c.violated),
            ..cas.output(lp, ch.map(|c| c.e1), ch.map(|c| c.s))
        };
        Sample {
            out,
            e1_0,
            raw_attitude: [cas.attitude.phi_d, cas.attitude.theta_d],
            channels: ch,
            d_xi,
            xi_gain,
            xi_limit,
            reseed: false,
            saturated: [
                applied.u1 != command.u1,
                applied.u1 != command.u1,
                applied.u1 != command.u1,
                applied.u_phi != command.u_phi,
                applied.u_theta != command.u_theta,
                applied.u_psi != command.u_psi,
            ],
            seen: Seen::new(t, x, r),
        }
    }
}

impl Controller for Ppasmc {
    type Sample = Sample;

    fn evaluate(&self, t: f64, x: &QuadState, r: &ReferenceSample) -> Sample {
        self.sample(t, x, r)
    }

    fn output_of(sample: &Sample) -> &ControlOutput {
        &sample.out
    }

    /// The scalar reference path: glibc's functions, the channels one by one through
    /// `cascade::cascade`, as before issue 13.
    #[cfg(any(test, feature = "scalar-reference"))]
    fn evaluate_reference(&self, t: f64, x: &QuadState, r: &ReferenceSample) -> Sample {
        self.sample_by(t, x, r, Self::front_reference)
    }

    fn commit(&mut self, t: f64, h: f64, ev: &Sample) {
        if ev.reseed {
            self.reset_start();
        }
        if self.start.is_none() {
            self.start = Some(Start {
                t0: t,
                e1_0: ev.e1_0,
            });
        }
        for (i, c) in ev.channels.iter().enumerate() {
            let st = &mut self.channels[i];
            match self.params.rho_c_update {
                RhoCUpdate::ForwardEuler => st.rho_c += h * c.d_rho_c,
                RhoCUpdate::ExactExponential => {
                    st.rho_c = envelope::rho_c_exact_step(st.rho_c, c.rho_c1, c.kappa, h)
                }
            }
            let ceiling = self.params.rho_c_guard.ceiling(self.params.rho_c_max[i]);
            if st.rho_c > ceiling {
                st.rho_c = ceiling;
            }
            if ev.xi_gain[i] == 0.0 {
                st.xi += h * ev.d_xi[i];
            } else {
                st.xi = (st.xi + h * ev.d_xi[i]) / (1.0 + h * ev.xi_gain[i]);
            }
            let lim = ev.xi_limit[i];
            if st.xi.abs() > lim {
                st.xi = lim.copysign(st.xi);
            }
            st.rbf.add_scaled(&c.d_rbf, h);
            st.saturated = ev.saturated[i];
        }
        self.filters
            .advance(&self.params.loop_params, ev.raw_attitude, h);
        self.last = Some(ev.seen);
    }

    fn kind(&self) -> ControllerKind {
        ControllerKind::Ppasmc
    }

    fn check_state(&self) -> Result<(), ParamError> {
        Ppasmc::check_state(self)
    }

    fn validate_step(&self, h: f64) -> Result<(), ParamError> {
        self.params.validate_step(h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::types::ReferenceSample;

    /// `check_state`'s branch-free pass refuses NaN, ±∞ and values beyond the bound in every
    /// state it covers, and names the state; the bound itself passes.
    #[test]
    fn check_state_refuses_every_bad_value() {
        let bound = crate::core::error::STATE_BOUND;
        let set: [fn(&mut ChannelState, f64); 4] = [
            |c, v| c.rho_c = v,
            |c, v| c.xi = v,
            |c, v| c.rbf.lambda_hat = v,
            |c, v| c.rbf.w_hat[MAX_NODES - 1] = v,
        ];
        let names = ["rho_c_", "xi_", "lambda_hat_", "w_hat_"];
        for (set, name) in set.iter().zip(names) {
            for i in [0, 5] {
                for v in [
                    f64::NAN,
                    f64::INFINITY,
                    -f64::INFINITY,
                    1.5 * bound,
                    -1.5 * bound,
                ] {
                    let mut c = Ppasmc::new(PpasmcParams::default()).unwrap();
                    set(&mut c.channels[i], v);
                    let e = c.check_state().expect_err("refused");
                    assert!(e.name.starts_with(name), "{v}: {}", e.name);
                }
                let mut c = Ppasmc::new(PpasmcParams::default()).unwrap();
                set(&mut c.channels[i], -bound);
                assert!(c.check_state().is_ok());
            }
        }
    }

    /// Drives the x channel with a prescribed error far outside its envelope (hover
    /// reference at the origin, x(t) = 0 until 2 s, then 0.3 sin(4(t − 2)) m, ρ∞ = 0.05 m),
    /// so that b sits at its clamp ±B_MAX while the error moves towards and away from the
    /// bound. Returns (smallest ρ_x, largest |b_x| before clamping) over 6 s with step h.
    fn stress(p: PpasmcParams, h: f64) -> (f64, f64) {
        let mut c = Ppasmc::new(p).unwrap();
        let r = ReferenceSample::default();
        let (mut rho_min, mut b_max) = (f64::INFINITY, 0.0f64);
        let n = (6.0 / h).round() as usize;
        for k in 0..n {
            let t = k as f64 * h;
            let mut x = QuadState::default();
            if t >= 2.0 {
                let u = 4.0 * (t - 2.0);
                x.pos.x = 0.3 * u.sin();
                x.vel.x = 1.2 * u.cos();
            }
            let s = c.evaluate(t, &x, &r);
            let o = Ppasmc::output_of(&s);
            let rho = 0.5 * (o.envelope_upper[0] - o.envelope_lower[0]);
            let mid = 0.5 * (o.envelope_upper[0] + o.envelope_lower[0]);
            rho_min = rho_min.min(rho);
            b_max = b_max.max(((o.error[0] - mid) / rho).abs());
            c.commit(t, h, &s);
        }
        (rho_min, b_max)
    }

    #[test]
    fn rho_stays_positive_at_the_b_clamp_with_the_exact_update_or_the_floor() {
        let h = 5e-3;
        let rho_inf = PpasmcParams::DEFAULT.rho_inf[0];
        // Forward Euler at κh = 500 · 5 ms = 2.5 (and already at 3 ms, κh = 1.5): ρ_c
        // overshoots below zero and ρ reaches 0 (and beyond). validate_step rejects these
        // steps for that reason.
        let euler = PpasmcParams::DEFAULT;
        for h in [3e-3, 5e-3] {
            assert_eq!(euler.validate_step(h).unwrap_err().name, "C_1");
            let (rho, b) = stress(euler, h);
            assert!(
                b > 1.0,
                "the stress case must leave the envelope: |b| = {b}"
            );
            assert!(
                rho < 0.01 * rho_inf,
                "forward Euler, h = {h}: smallest rho = {rho}"
            );
        }
        // The floor alone keeps ρ ≥ f ρ∞.
        let floored = PpasmcParams {
            rho_floor_fraction: 1.0,
            ..euler
        };
        let (rho, _) = stress(floored, h);
        assert!(rho >= rho_inf, "floor: smallest rho = {rho}");
        // The exact step alone keeps ρ_c ≥ 0, hence ρ ≥ ρ∞, and is accepted at this step.
        let exact = PpasmcParams {
            rho_c_update: RhoCUpdate::ExactExponential,
            ..euler
        };
        assert!(exact.validate_step(h).is_ok());
        let (rho, b) = stress(exact, h);
        assert!(b > 1.0, "|b| = {b}");
        assert!(
            rho >= rho_inf * (1.0 - 1e-12),
            "exact update: smallest rho = {rho}"
        );
        // At 1 ms forward Euler is a convex combination (κh ≤ 0.5): ρ ≥ ρ∞ too.
        let (rho, _) = stress(euler, 1e-3);
        assert!(
            rho >= rho_inf * (1.0 - 1e-12),
            "Euler at 1 ms: smallest rho = {rho}"
        );
    }

    #[test]
    fn validate_step_names_each_euler_limit() {
        let p = PpasmcParams::DEFAULT;
        assert!(p.validate_step(1e-3).is_ok());
        // ρ_c: κh ≤ 1, h ≤ (1 − B_MAX)/C_1 = 2 ms (to rounding).
        assert!(p.validate_step(2e-3).is_ok());
        assert_eq!(p.validate_step(2.01e-3).unwrap_err().name, "C_1");
        let exact = PpasmcParams {
            rho_c_update: RhoCUpdate::ExactExponential,
            ..p
        };
        // Then the filter (ω h < 2) is the first limit: 10 ms.
        assert!(exact.validate_step(9.9e-3).is_ok());
        assert_eq!(exact.validate_step(1e-2).unwrap_err().name, "filter_omega");
        let fast = PpasmcParams { k_xi: 1e3, ..exact };
        assert_eq!(fast.validate_step(2e-3).unwrap_err().name, "k_xi");
        let mut rbf = exact;
        rbf.rbf.sigma2 = 1e3;
        assert_eq!(rbf.validate_step(2e-3).unwrap_err().name, "sigma2");
        let bad = PpasmcParams {
            rho_floor_fraction: 1.5,
            ..p
        };
        assert_eq!(bad.validate().unwrap_err().name, "rho_floor_fraction");
    }
}

#[cfg(test)]
mod masters_tests {
    use super::*;
    use crate::core::scenario::{self, Scenario};
    use crate::core::types::Saturation;

    fn params(f: impl FnOnce(&mut PpasmcParams)) -> PpasmcParams {
        let mut p = PpasmcParams::DEFAULT;
        f(&mut p);
        p
    }

    fn run(scn: &Scenario, p: PpasmcParams) -> scenario::Run {
        let lp = LoopParams {
            saturation: scn.plant.saturation,
            ..p.loop_params
        };
        let c = Ppasmc::new(PpasmcParams {
            loop_params: lp,
            ..p
        })
        .unwrap();
        scenario::run(scn, c).unwrap()
    }

    fn short(seconds: f64, scn: Scenario) -> Scenario {
        Scenario {
            duration: seconds,
            ..scn
        }
    }

    #[test]
    fn defaults_are_the_paper_reading() {
        let p = PpasmcParams::DEFAULT;
        assert_eq!(p.anti_windup, AntiWindupForm::Eq19);
        assert_eq!(p.first_sample, FirstSample::Capture);
        assert_eq!(p.loop_params.filter_input, cascade::FilterInput::Current);
    }

    #[test]
    fn new_options_validate() {
        let bad = [
            params(|p| p.reseed_fraction = 0.0),
            params(|p| p.mu_xi = [0.0, 1.0]),
            params(|p| p.mu_xi = [1.0, -1.0]),
            params(|p| p.c_2 = -1.0),
        ];
        for p in bad {
            assert!(p.validate().is_err(), "{p:?}");
        }
        assert!(params(|p| p.c_2 = 0.0).validate().is_ok());
    }

    #[test]
    fn xi_rates_follow_the_published_forms() {
        let (k, du, s, mu) = (1.0, 3.0, -2.0, 0.5);
        assert_eq!(
            AntiWindupForm::Eq19.xi_rates(k, 0.2, du, s, mu),
            (-0.2 + 3.0, 0.0)
        );
        let chen = AntiWindupForm::ChenGeRen;
        let inside = AntiWindupForm::ChenGeRenEq19Inside;
        assert_eq!(chen.xi_rates(k, 0.2, du, s, mu), (0.0, 0.0));
        assert_eq!(inside.xi_rates(k, 0.2, du, s, mu), (-0.2 + 3.0, 0.0));
        // Outside μ: ξ̇ = −kξ − (|sΔu| + ½Δu²)/ξ² ξ + Δu.
        let xi = 1.5;
        for f in [chen, inside] {
            let (r, g) = f.xi_rates(k, xi, du, s, mu);
            let published = -k * xi - ((s * du).abs() + 0.5 * du * du) / (xi * xi) * xi + du;
            assert!((r - g * xi - published).abs() < 1e-12);
            assert!(g > 0.0);
        }
    }

    #[test]
    fn eq19_winds_up_and_chen_ge_ren_keeps_xi_within_mu_under_the_printed_limits() {
        let scn = short(3.0, Scenario::printed_limits());
        let max_xi = |p| {
            let r = run(&scn, p);
            r.trace.output.iter().fold([0.0f64; 6], |m, o| {
                std::array::from_fn(|i| m[i].max(o.xi[i].abs()))
            })
        };
        assert!(max_xi(PpasmcParams::DEFAULT)[2] > 1e3);
        let mu = [2.5, 0.01];
        let m = max_xi(params(|p| {
            p.anti_windup = AntiWindupForm::ChenGeRenEq19Inside;
            p.mu_xi = mu
        }));
        for (i, v) in m.iter().enumerate() {
            assert!(*v <= mu[i / 3], "channel {i}: {v}");
        }
        let m = max_xi(params(|p| {
            p.anti_windup = AntiWindupForm::ChenGeRen;
            p.mu_xi = mu
        }));
        assert_eq!(m, [0.0; 6], "started at 0, the published form never moves");
    }

    #[test]
    fn options_at_their_inactive_values_change_no_bit_of_the_comparison_run() {
        let scn = short(3.0, Scenario::comparison());
        let base = run(&scn, PpasmcParams::DEFAULT);
        for p in [
            params(|p| p.first_sample = FirstSample::ReseedOnJump),
            params(|p| p.first_sample = FirstSample::ReseedOnEnvelopeExit),
            params(|p| p.anti_windup = AntiWindupForm::ChenGeRenEq19Inside),
            params(|p| p.c_2 = 0.0),
            params(|p| p.rho_c_update = RhoCUpdate::ExactExponential),
        ]
        .into_iter()
        .chain(
            // ρ_c stays 0 here, so every guard is inactive (all seven: `rhoc comparison` of
            // examples/masters.rs); one of each kind.
            [
                RhoCGuard::Cap,
                RhoCGuard::Leakage,
                RhoCGuard::CapConditionalCascade,
            ]
            .map(|g| params(|p| p.rho_c_guard = g)),
        ) {
            let r = run(&scn, p);
            assert_eq!(r.trace.state, base.trace.state, "{p:?}");
            assert_eq!(r.trace.output, base.trace.output, "{p:?}");
        }
    }

    /// The first sample against a zero reference, then the true one.
    fn first_two(p: PpasmcParams) -> (Ppasmc, f64) {
        let mut c = Ppasmc::new(p).unwrap();
        let h = 1e-3;
        let helix = crate::core::reference::Helix::DEFAULT;
        let x = QuadState::default();
        let s = c.evaluate(0.0, &x, &ReferenceSample::default());
        c.commit(0.0, h, &s);
        let s = c.evaluate(h, &x, &helix.at(h));
        c.commit(h, h, &s);
        (c, h)
    }

    #[test]
    fn a_jump_of_the_reference_reseeds_e1_0_and_t0() {
        let (c, h) = first_two(PpasmcParams::DEFAULT);
        assert_eq!(c.t0(), Some(0.0));
        assert_eq!(c.start.unwrap().e1_0[0], 0.0, "captured against x_d = 0");
        let (c, _) = first_two(params(|p| p.first_sample = FirstSample::ReseedOnJump));
        assert_eq!(c.t0(), Some(h));
        let e1_0 = c.start.unwrap().e1_0;
        let r = crate::core::reference::Helix::DEFAULT.at(h);
        assert_eq!(e1_0[0], -r.pos.x);
        assert_eq!(c.channels.map(|ch| ch.rho_c), [0.0; 6]);
    }

    #[test]
    fn reseed_on_jump_recovers_the_zero_first_sample_in_closed_loop() {
        // Gauss–Seidel whose first sample sees x_d = y_d = z_d = 0.
        let scn = short(1.0, Scenario::comparison());
        let tilt = |p: PpasmcParams| {
            let mut c = Ppasmc::new(p).unwrap();
            let mut plant = crate::core::Plant::new(scn.plant, scn.initial).unwrap();
            let (h, mut t, mut max) = (scn.control_step, 0.0, 0.0f64);
            for k in 0..scn.steps() {
                let x = *plant.state();
                let r = if k == 0 {
                    ReferenceSample::default()
                } else {
                    scn.reference.at(t)
                };
                let s = c.evaluate(t, &x, &r);
                if plant.step(t, h, &Ppasmc::output_of(&s).command).is_err() {
                    return f64::INFINITY;
                }
                c.commit(t, h, &s);
                max = max.max(x.att.x.abs()).max(x.att.y.abs());
                t += h;
            }
            max
        };
        assert!(tilt(PpasmcParams::DEFAULT) > std::f64::consts::FRAC_PI_2);
        assert!(tilt(params(|p| p.first_sample = FirstSample::ReseedOnJump)) < 0.8);
    }

    #[test]
    fn splicing_every_block_commits_the_other_sample() {
        let p = PpasmcParams::DEFAULT;
        let helix = crate::core::reference::Helix::DEFAULT;
        let mut a = Ppasmc::new(p).unwrap();
        let x0 = QuadState::default();
        let s = a.evaluate(0.0, &x0, &helix.at(0.0));
        a.commit(0.0, 1e-3, &s);
        let mut b = a.clone();
        let x1 = QuadState {
            vel: nalgebra::Vector3::new(0.1, -0.2, 0.3),
            ..x0
        };
        let other = a.evaluate(1e-3, &x1, &helix.at(0.0));
        let mut mixed = a.evaluate(1e-3, &x0, &helix.at(1e-3));
        for blk in StateBlock::all() {
            mixed.splice(&other, blk);
        }
        a.commit(1e-3, 1e-3, &mixed);
        b.commit(1e-3, 1e-3, &other);
        // The committed states agree (`last` records the inputs of the sample, not a block).
        a.last = b.last;
        assert_eq!(a, b);
    }

    #[test]
    fn compensation_off_keeps_rho_c_at_zero_under_the_printed_limits() {
        let scn = Scenario {
            plant: crate::core::PlantParams {
                saturation: Saturation::PAPER_PRINTED,
                ..crate::core::PlantParams::DEFAULT
            },
            ..short(2.0, Scenario::comparison())
        };
        let r = run(&scn, params(|p| p.c_2 = 0.0));
        assert!(r.trace.output.iter().all(|o| o.rho_c == [0.0; 6]));
        let r = run(&scn, PpasmcParams::DEFAULT);
        assert!(r.trace.output.iter().any(|o| o.rho_c[2] > 0.0));
    }

    /// Re-seed on jump, Chen–Ge–Ren with eq. (19) inside μ = [2.5, 0.01], ρ_c on with the exact
    /// step, and the guard `g`.
    fn guarded(g: RhoCGuard) -> PpasmcParams {
        params(|p| {
            p.first_sample = FirstSample::ReseedOnJump;
            p.anti_windup = AntiWindupForm::ChenGeRenEq19Inside;
            p.rho_c_update = RhoCUpdate::ExactExponential;
            p.rho_c_guard = g;
        })
    }

    fn max_rho_c(r: &scenario::Run) -> [f64; 6] {
        r.trace.output.iter().fold([0.0f64; 6], |m, o| {
            std::array::from_fn(|i| m[i].max(o.rho_c[i]))
        })
    }

    #[test]
    fn conditional_cap_bounds_rho_c_under_the_printed_limits() {
        let scn = short(5.0, Scenario::printed_limits());
        let p = guarded(RhoCGuard::CapConditional);
        let r = run(&scn, p);
        let s = r.summary(&scn, 10.0);
        assert!(matches!(r.outcome, scenario::Outcome::Completed));
        assert!(s.loss_of_control_at.is_none() && s.max_tilt < 1.0, "{s:?}");
        let m = max_rho_c(&r);
        for (i, (v, max)) in m.iter().zip(p.rho_c_max).enumerate() {
            assert!(*v <= max, "channel {i}: {v}");
        }
        // Thrust saturates throughout: the position channels never widen.
        assert_eq!(&m[..3], &[0.0; 3]);
        // Unguarded, ρ_c,z runs past the level within 3 s.
        let u = run(
            &short(3.0, Scenario::printed_limits()),
            guarded(RhoCGuard::Unguarded),
        );
        assert!(max_rho_c(&u)[2] > 2.0 * p.rho_c_max[2]);
    }

    #[test]
    fn cascade_conditional_cap_is_rho_c_off_under_sustained_thrust_saturation() {
        // U1 saturates from the first sample on: every channel holds, and the run is that of
        // C2 = 0 to the bit (upright, where the unguarded ρ_c tumbles at 19.3 s).
        let scn = short(20.0, Scenario::printed_limits());
        let r = run(&scn, guarded(RhoCGuard::CapConditionalCascade));
        let off = run(
            &scn,
            params(|p| {
                p.first_sample = FirstSample::ReseedOnJump;
                p.anti_windup = AntiWindupForm::ChenGeRenEq19Inside;
                p.c_2 = 0.0;
            }),
        );
        assert_eq!(r.trace.state, off.trace.state);
        assert_eq!(max_rho_c(&r), [0.0; 6]);
        assert!(r.summary(&scn, 10.0).loss_of_control_at.is_none());
    }

    /// Largest tilt over `seconds` of the comparison scenario with the commands delayed by
    /// `delay` samples (the controller commits what it computes; the plant receives it late).
    fn tilt_with_command_delay(p: PpasmcParams, delay: usize, seconds: f64) -> f64 {
        let scn = short(seconds, Scenario::comparison());
        let lp = LoopParams {
            saturation: scn.plant.saturation,
            ..p.loop_params
        };
        let mut c = Ppasmc::new(PpasmcParams {
            loop_params: lp,
            ..p
        })
        .unwrap();
        let mut plant = crate::core::Plant::new(scn.plant, scn.initial).unwrap();
        let (h, mut t, mut max) = (scn.control_step, 0.0, 0.0f64);
        let mut sent = std::collections::VecDeque::new();
        for _ in 0..scn.steps() {
            let x = *plant.state();
            let s = c.evaluate(t, &x, &scn.reference.at(t));
            sent.push_back(Ppasmc::output_of(&s).command);
            let u = if sent.len() > delay {
                sent.pop_front().unwrap()
            } else {
                sent[0]
            };
            if plant.step(t, h, &u).is_err() {
                return f64::INFINITY;
            }
            c.commit(t, h, &s);
            max = max.max(x.att.x.abs()).max(x.att.y.abs());
            t += h;
        }
        max
    }

    #[test]
    fn conditional_cap_keeps_the_delay_margin_that_rho_c_gives() {
        // 8 samples of command delay at 1 ms: beyond the margin without ρ_c (6 samples), within
        // the margin with it (10 samples), guarded or not.
        let off = params(|p| {
            p.first_sample = FirstSample::ReseedOnJump;
            p.anti_windup = AntiWindupForm::ChenGeRenEq19Inside;
            p.c_2 = 0.0;
        });
        assert!(tilt_with_command_delay(off, 8, 3.0) > std::f64::consts::FRAC_PI_2);
        for g in [
            RhoCGuard::Unguarded,
            RhoCGuard::CapConditional,
            RhoCGuard::CapConditionalCascade,
        ] {
            let tilt = tilt_with_command_delay(guarded(g), 8, 3.0);
            assert!(tilt < 1.0, "{g:?}: {tilt}");
        }
    }

    #[test]
    fn rho_c_guard_options_validate() {
        assert!(params(|p| p.rho_c_max[3] = 0.0).validate().is_err());
        assert!(params(|p| p.rho_c_sigma = -1.0).validate().is_err());
        // Leakage adds σ to the rate forward Euler must take within κh ≤ 1.
        let leak = params(|p| p.rho_c_guard = RhoCGuard::Leakage);
        assert!(leak.validate_step(1e-3).is_ok());
        assert_eq!(leak.validate_step(2e-3).unwrap_err().name, "C_1");
        let exact = params(|p| {
            p.rho_c_guard = RhoCGuard::Leakage;
            p.rho_c_update = RhoCUpdate::ExactExponential;
        });
        assert!(exact.validate_step(2e-3).is_ok());
    }
}
