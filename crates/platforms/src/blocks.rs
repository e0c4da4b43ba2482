//! The blocks the designs are assembled from, besides `dynamics` and `sensors` blocks: the
//! ground's entry into a diagram, the specific force on a body, a leveling drive's kinematics,
//! and the leveling servo's network and drive.

use nalgebra::DMatrix;
use padsim_dynamics::{Block, Ctx, LinearModel, Outputs, PortSpec};

use crate::frame::{STANDARD_GRAVITY_M_S2, cross, dot};

/// Output port names of the ground blocks ([`GroundSource`], [`GroundInputs`]).
pub mod ground_ports {
    /// Ground acceleration (3, m/s²): x north, y east, z down.
    pub const ACCEL: &str = "accel";
    /// Ground attitude (3, rad): tilt about north, tilt about east, azimuth.
    pub const ATTITUDE: &str = "attitude";
    /// Ground angular rate (3, rad/s), the time derivative of `attitude`.
    pub const RATE: &str = "rate";
}

fn ground_output_ports() -> Vec<PortSpec> {
    vec![
        PortSpec::new(ground_ports::ACCEL, 3, "m/s^2"),
        PortSpec::new(ground_ports::ATTITUDE, 3, "rad"),
        PortSpec::new(ground_ports::RATE, 3, "rad/s"),
    ]
}

/// Catmull–Rom cubic through frames `p0..p3` (uniform spacing) at fraction `f ∈ [0, 1)` of the
/// `p1 → p2` interval: returns `(value, d value / d f)`. The same cubic as
/// `padsim_dynamics::stream::Interpolation::Cubic`.
#[inline]
pub fn catmull_rom(p0: f64, p1: f64, p2: f64, p3: f64, f: f64) -> (f64, f64) {
    let a1 = 0.5 * (p2 - p0);
    let a2 = p0 - 2.5 * p1 + 2.0 * p2 - 0.5 * p3;
    let a3 = 0.5 * (p3 - p0) + 1.5 * (p1 - p2);
    (
        p1 + f * (a1 + f * (a2 + f * a3)),
        a1 + f * (2.0 * a2 + 3.0 * f * a3),
    )
}

/// The Fourier transform `k̂(ν) = ∫ k(x) e^{−i2πνx} dx` of the Catmull–Rom kernel `k` (real
/// and even), at `ν = f / frame_rate`. The interpolated signal of a sequence with (periodic)
/// PSD `S_seq(f)` has the PSD `k̂(f/r)²·S_seq(f)` at every `f` (images included), and its
/// derivative `(2πf)²` times that: what [`GroundSource`] feeds a diagram.
///
/// Computed by 8-point Gauss–Legendre on `16 + 2⌈4|ν|⌉` sub-intervals of `[0, 2]` (more
/// sub-intervals as the cosine oscillates faster; exact to ~1e-13 for `ν ≤ 8`).
pub fn catmull_rom_spectrum(nu: f64) -> f64 {
    use padsim_spectra::integrate::{GL8_W as W, GL8_X as X};
    let k = |x: f64| {
        if x <= 1.0 {
            1.5 * x * x * x - 2.5 * x * x + 1.0
        } else {
            -0.5 * x * x * x + 2.5 * x * x - 4.0 * x + 2.0
        }
    };
    let sub = 16 + (4.0 * nu.abs()).ceil() as usize * 2;
    let w = 2.0 / sub as f64;
    let mut sum = 0.0;
    for s in 0..sub {
        let mid = (s as f64 + 0.5) * w;
        for (x, wt) in X.iter().zip(W.iter()) {
            let t = mid + 0.5 * w * x;
            sum += wt * k(t) * (2.0 * std::f64::consts::PI * nu * t).cos();
        }
    }
    2.0 * sum * 0.5 * w
}

/// Plays the six-channel ground stream into a diagram, with its time derivative.
///
/// - Inputs: none. Stream: 6 channels in the order of [`crate::frame::GROUND_CHANNELS`] (SI).
/// - Outputs: `accel` (3, m/s²), `attitude` (3, rad), `rate` (3, rad/s).
/// - State: none (the simulator owns the stream window).
/// - Equation: each channel is the Catmull–Rom cubic through the four frames around the
///   evaluation time (the interpolation of `dynamics::StreamSource`, `Interpolation::Cubic`);
///   `rate` is the exact time derivative of the interpolated attitude. The cubic has a
///   continuous derivative, so the rate is well defined at frames, and RK4 sees a smooth input
///   within each frame interval. The spectrum a diagram sees is the sequence's spectrum times
///   [`catmull_rom_spectrum`]².
///
/// This block exists beside `dynamics::StreamSource` because a gyro on a platform needs the
/// ground's angular *rate*, which that block does not provide.
#[derive(Clone, Debug, Default)]
pub struct GroundSource;

impl Block for GroundSource {
    fn input_ports(&self) -> Vec<PortSpec> {
        Vec::new()
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        ground_output_ports()
    }
    fn direct_feedthrough(&self, _input: usize, _output: usize) -> bool {
        false
    }
    fn stream_channels(&self) -> Option<usize> {
        Some(crate::frame::GROUND_CHANNEL_COUNT)
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        let Some(w) = cx.stream else {
            y.data.fill(0.0);
            return;
        };
        let c = w.channels;
        // (the simulator checks the stream has 6 channels; dividing by the constant is cheap)
        let frames = if c == 6 {
            w.samples.len() / 6
        } else {
            w.samples.len() / c.max(1)
        };
        if frames == 0 {
            y.data.fill(0.0);
            return;
        }
        let last = frames as i64 - 1;
        let inv_dt = 1.0 / w.dt_s;
        let s = (cx.t_s - w.t0_s) * inv_dt;
        // floor without a libm call: s ≥ 0 inside the window; before it, clamp below.
        let mut i = s as i64;
        if (i as f64) > s {
            i -= 1;
        }
        let f = s - i as f64;
        let out = &mut *y.data;
        if c == 6 && i >= 1 && i + 2 <= last {
            // The whole stencil is inside the window: one slice, no clamping.
            let base = (i as usize - 1) * 6;
            let st: &[f64; 24] = w.samples[base..base + 24].try_into().expect("24 samples");
            for ch in 0..6 {
                let (v, dv) = catmull_rom(st[ch], st[6 + ch], st[12 + ch], st[18 + ch], f);
                out[ch] = v;
                if ch >= 3 {
                    out[ch + 3] = dv * inv_dt;
                }
            }
        } else {
            let at = |k: i64, ch: usize| w.samples[(k.clamp(0, last) as usize) * c + ch];
            for ch in 0..c.min(6) {
                let (v, dv) =
                    catmull_rom(at(i - 1, ch), at(i, ch), at(i + 1, ch), at(i + 2, ch), f);
                out[ch] = v;
                if ch >= 3 {
                    out[ch + 3] = dv * inv_dt;
                }
            }
        }
    }
}

/// The ground as exported inputs, for the linear analysis of a design.
///
/// - Inputs: `accel` (3, m/s²), `attitude` (3, rad), `rate` (3, rad/s). A caller driving it
///   must keep `rate` the derivative of `attitude`; the analysis does so with `T = H_attitude +
///   s·H_rate`.
/// - Outputs: the same three ports (pass-through), so a design's wiring does not depend on how
///   its ground enters.
/// - State: none. Linear model: `y = u` (exact).
#[derive(Clone, Debug, Default)]
pub struct GroundInputs;

impl Block for GroundInputs {
    fn input_ports(&self) -> Vec<PortSpec> {
        ground_output_ports()
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        ground_output_ports()
    }
    fn direct_feedthrough(&self, input: usize, output: usize) -> bool {
        input == output
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        for p in 0..3 {
            y.port(p).copy_from_slice(cx.input(p));
        }
    }
    fn linear_model(&self) -> Option<LinearModel> {
        Some(LinearModel {
            a: DMatrix::zeros(0, 0),
            b: DMatrix::zeros(0, 9),
            c: DMatrix::zeros(9, 0),
            d: DMatrix::identity(9, 9),
        })
    }
}

/// Port names of [`SpecificForce`].
pub mod specific_force_ports {
    /// Input: the body's attitude (3, rad).
    pub const ATTITUDE: &str = "attitude";
    /// Input: the body's acceleration, local frame (3, m/s²).
    pub const ACCEL: &str = "accel";
    /// Input: gravity (1, m/s²), the magnitude `g` (an exported constant).
    pub const GRAVITY: &str = "gravity";
    /// Output: the specific force in the body's frame (3, m/s²).
    pub const FORCE: &str = "force";
}

/// The specific force a sensor on a body feels, in the body's frame (see [`crate::frame`]).
///
/// - Inputs: `attitude` (3, rad), `accel` (3, m/s², local frame), `gravity` (1, m/s²).
/// - Output: `force` (3, m/s²) `f = (a_x + g₀θy, a_y − g₀θx, a_z − g)`: first order in the
///   small angles; `g₀` (standard gravity, a parameter, so the block stays linear in its
///   inputs) multiplies the tilts, the input `g` enters `f_z` (an accelerometer along z at rest
///   reads `−g`).
/// - State: none. Linear model: exact.
#[derive(Clone, Debug, Default)]
pub struct SpecificForce;

impl SpecificForce {
    /// Rows `force(3)`; columns `attitude(3)`, `accel(3)`, `gravity`.
    fn matrix() -> DMatrix<f64> {
        let g = STANDARD_GRAVITY_M_S2;
        let mut d = DMatrix::zeros(3, 7);
        d[(0, 3)] = 1.0;
        d[(0, 1)] = g;
        d[(1, 4)] = 1.0;
        d[(1, 0)] = -g;
        d[(2, 5)] = 1.0;
        d[(2, 6)] = -1.0;
        d
    }
}

impl Block for SpecificForce {
    fn input_ports(&self) -> Vec<PortSpec> {
        use specific_force_ports::*;
        vec![
            PortSpec::new(ATTITUDE, 3, "rad"),
            PortSpec::new(ACCEL, 3, "m/s^2"),
            PortSpec::scalar(GRAVITY, "m/s^2"),
        ]
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::new(specific_force_ports::FORCE, 3, "m/s^2")]
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        let g = STANDARD_GRAVITY_M_S2;
        let th = cx.input(0);
        let a = cx.input(1);
        let d = &mut *y.data;
        d[0] = a[0] + g * th[1];
        d[1] = a[1] - g * th[0];
        d[2] = a[2] - cx.u(2);
    }
    fn linear_model(&self) -> Option<LinearModel> {
        Some(LinearModel {
            a: DMatrix::zeros(0, 0),
            b: DMatrix::zeros(0, 7),
            c: DMatrix::zeros(3, 0),
            d: Self::matrix(),
        })
    }
}

/// Port names of [`LevelingDrive`].
pub mod drive_ports {
    /// Input: the base's attitude (3, rad).
    pub const BASE_ATTITUDE: &str = "base_attitude";
    /// Input: the base's angular rate (3, rad/s).
    pub const BASE_RATE: &str = "base_rate";
    /// Input: the base's acceleration (3, m/s², local frame).
    pub const BASE_ACCEL: &str = "base_accel";
    /// Input: drive angle φ about north (1, rad).
    pub const DRIVE_ANGLE_X: &str = "drive_angle_x";
    /// Input: drive angle φ about east (1, rad).
    pub const DRIVE_ANGLE_Y: &str = "drive_angle_y";
    /// Input: drive rate φ̇ about north (1, rad/s).
    pub const DRIVE_RATE_X: &str = "drive_rate_x";
    /// Input: drive rate φ̇ about east (1, rad/s).
    pub const DRIVE_RATE_Y: &str = "drive_rate_y";
    /// Output: the platform's attitude relative to the true vertical and azimuth (3, rad).
    pub const ATTITUDE: &str = "attitude";
    /// Output: the platform's angular rate (3, rad/s).
    pub const RATE: &str = "rate";
    /// Output: the platform's acceleration (3, m/s², local frame): the base's.
    pub const ACCEL: &str = "accel";
    /// Output: tilt about north (1, rad), the first attitude component (for a level vial).
    pub const TILT_X: &str = "tilt_x";
    /// Output: tilt about east (1, rad).
    pub const TILT_Y: &str = "tilt_y";
    /// Output: the acceleration a vial sensing tilt about north feels, signed as a tilt:
    /// `−a_y` (1, m/s²).
    pub const VIAL_ACCEL_X: &str = "vial_accel_x";
    /// Output: the same for tilt about east: `+a_x` (1, m/s²).
    pub const VIAL_ACCEL_Y: &str = "vial_accel_y";
    /// Output: the rate of the tilt about north, δ̇x (1, rad/s) — what a pendulum hanging from
    /// the platform needs beside `tilt_x`.
    pub const TILT_RATE_X: &str = "tilt_rate_x";
    /// Output: the rate of the tilt about east, δ̇y (1, rad/s).
    pub const TILT_RATE_Y: &str = "tilt_rate_y";
}

/// A platform on a two-axis leveling drive over a base (Figure 4's gimbal): the carried motion.
///
/// - Inputs: `base_attitude` (3, rad), `base_rate` (3, rad/s), `base_accel` (3, m/s²);
///   `drive_angle_x`, `drive_angle_y` (rad) and `drive_rate_x`, `drive_rate_y` (rad/s): the
///   drive's angle φ of the platform relative to its base about north and east (the note's φ,
///   Figure 4), and their rates.
/// - Outputs: `attitude` (3, rad) `δ = (θx − φx, θy − φy, ψ)` — the platform relative to the
///   true vertical (the note's δ = θ₀ − φ); azimuth follows the base; `rate` (3, rad/s), its
///   derivative; `accel` (3, m/s²), the base's; `tilt_x`, `tilt_y` (rad) = δx, δy;
///   `vial_accel_x` = `−a_y`, `vial_accel_y` = `+a_x` (m/s²), the accelerations signed so that
///   a level vial reading `tilt + accel/g` measures the tilt from the *apparent* vertical;
///   `tilt_rate_x`, `tilt_rate_y` (rad/s) = δ̇x, δ̇y.
/// - State: none. Linear model: exact.
///
/// Translation of the platform relative to its base (lever arms about the drive's pivot) is
/// neglected: the platform's acceleration is the base's.
#[derive(Clone, Debug, Default)]
pub struct LevelingDrive;

impl LevelingDrive {
    /// Rows attitude(3), rate(3), accel(3), tilt_x, tilt_y, vial_accel_x, vial_accel_y,
    /// tilt_rate_x, tilt_rate_y; columns base attitude(3), rate(3), accel(3), φx, φy, φ̇x, φ̇y.
    fn matrix() -> DMatrix<f64> {
        let mut d = DMatrix::zeros(15, 13);
        for k in 0..9 {
            d[(k, k)] = 1.0;
        }
        d[(0, 9)] = -1.0;
        d[(1, 10)] = -1.0;
        d[(3, 11)] = -1.0;
        d[(4, 12)] = -1.0;
        d[(9, 0)] = 1.0;
        d[(9, 9)] = -1.0;
        d[(10, 1)] = 1.0;
        d[(10, 10)] = -1.0;
        d[(11, 7)] = -1.0;
        d[(12, 6)] = 1.0;
        d[(13, 3)] = 1.0;
        d[(13, 11)] = -1.0;
        d[(14, 4)] = 1.0;
        d[(14, 12)] = -1.0;
        d
    }
}

impl Block for LevelingDrive {
    fn input_ports(&self) -> Vec<PortSpec> {
        use drive_ports::*;
        vec![
            PortSpec::new(BASE_ATTITUDE, 3, "rad"),
            PortSpec::new(BASE_RATE, 3, "rad/s"),
            PortSpec::new(BASE_ACCEL, 3, "m/s^2"),
            PortSpec::scalar(DRIVE_ANGLE_X, "rad"),
            PortSpec::scalar(DRIVE_ANGLE_Y, "rad"),
            PortSpec::scalar(DRIVE_RATE_X, "rad/s"),
            PortSpec::scalar(DRIVE_RATE_Y, "rad/s"),
        ]
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        use drive_ports::*;
        vec![
            PortSpec::new(ATTITUDE, 3, "rad"),
            PortSpec::new(RATE, 3, "rad/s"),
            PortSpec::new(ACCEL, 3, "m/s^2"),
            PortSpec::scalar(TILT_X, "rad"),
            PortSpec::scalar(TILT_Y, "rad"),
            PortSpec::scalar(VIAL_ACCEL_X, "m/s^2"),
            PortSpec::scalar(VIAL_ACCEL_Y, "m/s^2"),
            PortSpec::scalar(TILT_RATE_X, "rad/s"),
            PortSpec::scalar(TILT_RATE_Y, "rad/s"),
        ]
    }
    fn direct_feedthrough(&self, input: usize, output: usize) -> bool {
        // Port spans in the stacked vectors: inputs 3, 3, 3, 1, 1, 1, 1; outputs 3, 3, 3, 1, 1,
        // 1, 1, 1, 1 (the first seven spans are the inputs').
        const SPANS: [(usize, usize); 9] = [
            (0, 3),
            (3, 6),
            (6, 9),
            (9, 10),
            (10, 11),
            (11, 12),
            (12, 13),
            (13, 14),
            (14, 15),
        ];
        let d = Self::matrix();
        let (r0, r1) = SPANS[output];
        let (c0, c1) = SPANS[input];
        (r0..r1).any(|r| (c0..c1).any(|c| d[(r, c)] != 0.0))
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        let th = cx.input(0);
        let w = cx.input(1);
        let a = cx.input(2);
        let (px, py, wx, wy) = (cx.u(3), cx.u(4), cx.u(5), cx.u(6));
        let dx = th[0] - px;
        let dy = th[1] - py;
        let d = &mut *y.data;
        d[0] = dx;
        d[1] = dy;
        d[2] = th[2];
        d[3] = w[0] - wx;
        d[4] = w[1] - wy;
        d[5] = w[2];
        d[6] = a[0];
        d[7] = a[1];
        d[8] = a[2];
        d[9] = dx;
        d[10] = dy;
        d[11] = -a[1];
        d[12] = a[0];
        d[13] = w[0] - wx;
        d[14] = w[1] - wy;
    }
    fn linear_model(&self) -> Option<LinearModel> {
        Some(LinearModel {
            a: DMatrix::zeros(0, 0),
            b: DMatrix::zeros(0, 13),
            c: DMatrix::zeros(15, 0),
            d: Self::matrix(),
        })
    }
}

/// One leveling axis's servo: loop gain and optional network G(s), torque motor and the
/// platform's drive (Figures 4–5).
///
/// - Input: `indicated_tilt` (1, rad), the sensor signal `v` the torque motor acts on: a level
///   vial's or a pendulum's reading, or a control gyro's lead-compensated float angle.
/// - Outputs: `angle` (1, rad) φ, the platform's angle relative to the ground (the note's φ,
///   Figure 4); `rate` (1, rad/s) φ̇.
/// - State: `(φ, φ̇)`, and the network's lag state `x` when there is a network.
/// - Parameters: loop gain `K = K₁/C` (1/s) — torque-motor gain over the drive's damping, with
///   the vial's unit scale factor; `I/C` (s); optional network `(τ_lead, τ_lag)` (s).
/// - Equations: torque `K₁·G(s)·v` on `I φ̈ + C φ̇ = torque`, i.e.
///   `(I/C) φ̈ + φ̇ = u`, `u = K·G(s)·v`, with `G(s) = (1 + τ_lead s)/(1 + τ_lag s)
///   = r + (1 − r)/(1 + τ_lag s)`, `r = τ_lead/τ_lag`, realised as `τ_lag ẋ = v − x`,
///   `u = K (r v + (1 − r) x)`; `G = 1` without a network. The drive holds the platform to the
///   base when no torque acts, which is why the platform follows the ground at high frequency
///   (|δ/θ₀| → 1 in eq. 3).
/// - Linear model: exact.
#[derive(Clone, Debug)]
pub struct LevelingServo {
    gain_per_s: f64,
    inertia_over_damping_s: f64,
    lead_lag_s: Option<(f64, f64)>,
}

impl LevelingServo {
    /// A servo of loop gain `gain_per_s`, ratio `inertia_over_damping_s` and optional lead-lag
    /// `(τ_lead, τ_lag)`; the caller validates (finite, `I/C > 0`, `τ_lag > 0`).
    pub fn new(
        gain_per_s: f64,
        inertia_over_damping_s: f64,
        lead_lag_s: Option<(f64, f64)>,
    ) -> Self {
        LevelingServo {
            gain_per_s,
            inertia_over_damping_s,
            lead_lag_s,
        }
    }

    /// `(r, 1 − r)` of the network (`(1, 0)` without one).
    #[inline]
    fn split(&self) -> (f64, f64) {
        match self.lead_lag_s {
            None => (1.0, 0.0),
            Some((lead, lag)) => (lead / lag, 1.0 - lead / lag),
        }
    }
}

impl Block for LevelingServo {
    fn input_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::scalar("indicated_tilt", "rad")]
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![
            PortSpec::scalar("angle", "rad"),
            PortSpec::scalar("rate", "rad/s"),
        ]
    }
    fn continuous_states(&self) -> usize {
        2 + usize::from(self.lead_lag_s.is_some())
    }
    fn direct_feedthrough(&self, _input: usize, _output: usize) -> bool {
        false
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        y.set(0, cx.xc[0]);
        y.set(1, cx.xc[1]);
    }
    fn derivatives(&self, cx: &Ctx, dx: &mut [f64]) {
        let v = cx.u(0);
        let (r, q) = self.split();
        let u = match self.lead_lag_s {
            None => self.gain_per_s * v,
            Some((_, lag)) => {
                dx[2] = (v - cx.xc[2]) / lag;
                self.gain_per_s * (r * v + q * cx.xc[2])
            }
        };
        dx[0] = cx.xc[1];
        dx[1] = (u - cx.xc[1]) / self.inertia_over_damping_s;
    }
    fn linear_model(&self) -> Option<LinearModel> {
        let (t, k) = (self.inertia_over_damping_s, self.gain_per_s);
        let (r, q) = self.split();
        let n = self.continuous_states();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DMatrix::zeros(n, 1);
        a[(0, 1)] = 1.0;
        a[(1, 1)] = -1.0 / t;
        b[(1, 0)] = k * r / t;
        if let Some((_, lag)) = self.lead_lag_s {
            a[(1, 2)] = k * q / t;
            a[(2, 2)] = -1.0 / lag;
            b[(2, 0)] = 1.0 / lag;
        }
        let mut c = DMatrix::zeros(2, n);
        c[(0, 0)] = 1.0;
        c[(1, 1)] = 1.0;
        Some(LinearModel {
            a,
            b,
            c,
            d: DMatrix::zeros(2, 1),
        })
    }
}

/// Resolves a platform's motion in a gyro's case axes: shared by the gyro under test
/// (`padsim_testbench::instrument::GyroUnderTest`) and the control gyros of the designs that
/// carry one (`nortronics-blend`, `gyro-accel-servo`).
///
/// - Inputs: `attitude` (3, rad), `rate` (3, rad/s), `specific_force` (3, m/s², platform frame),
///   `earth_rate_nominal` (3, rad/s) — the Earth rate in case axes at the nominal orientation
///   (a constant).
/// - Outputs: `case_rate` (3, rad/s), the case's inertial rate in `[IA, OA, SRA]`;
///   `case_force` (3, m/s²), the specific force in the same axes.
/// - State: none. Parameters: the case axes `e_i` (rows) and the Earth-rate vector Ω (local).
/// - Equation (small angles, see [`crate::frame`]): `case_rate_i = nominal_i +
///   (e_i × Ω)·θ + e_i·ω`, since a case axis `e_i` tilted by θ points along `e_i + θ × e_i` and
///   `(θ × e_i)·Ω = θ·(e_i × Ω)`; `case_force_i = e_i·f`. For IA east this is
///   `ω_IA = −ω_E(ψ cos λ + θx sin λ) + θ̇y` (eqs. 4–7 with the platform's own rate added).
/// - Linear model: exact.
#[derive(Clone, Debug)]
pub struct CaseAxes {
    axes: [[f64; 3]; 3],
    earth_rate: [f64; 3],
    /// `e_i × Ω`, the attitude coefficients of `case_rate_i`.
    pickup: [[f64; 3]; 3],
}

impl CaseAxes {
    /// Case axes `axes` (rows, platform coordinates), Earth rate `earth_rate` (local frame).
    pub fn new(axes: [[f64; 3]; 3], earth_rate: [f64; 3]) -> Self {
        let pickup = [
            cross(axes[0], earth_rate),
            cross(axes[1], earth_rate),
            cross(axes[2], earth_rate),
        ];
        CaseAxes {
            axes,
            earth_rate,
            pickup,
        }
    }

    /// The nominal Earth rate in case axes, `e_i·Ω`.
    pub fn nominal_rate(&self) -> [f64; 3] {
        [
            dot(self.axes[0], self.earth_rate),
            dot(self.axes[1], self.earth_rate),
            dot(self.axes[2], self.earth_rate),
        ]
    }

    fn matrix(&self) -> DMatrix<f64> {
        // rows: case_rate(3), case_force(3); cols: attitude(3), rate(3), force(3), nominal(3)
        let mut d = DMatrix::zeros(6, 12);
        for i in 0..3 {
            for j in 0..3 {
                d[(i, j)] = self.pickup[i][j];
                d[(i, 3 + j)] = self.axes[i][j];
                d[(3 + i, 6 + j)] = self.axes[i][j];
            }
            d[(i, 9 + i)] = 1.0;
        }
        d
    }
}

impl Block for CaseAxes {
    fn input_ports(&self) -> Vec<PortSpec> {
        vec![
            PortSpec::new("attitude", 3, "rad"),
            PortSpec::new("rate", 3, "rad/s"),
            PortSpec::new("specific_force", 3, "m/s^2"),
            PortSpec::new("earth_rate_nominal", 3, "rad/s"),
        ]
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![
            PortSpec::new("case_rate", 3, "rad/s"),
            PortSpec::new("case_force", 3, "m/s^2"),
        ]
    }
    fn direct_feedthrough(&self, input: usize, output: usize) -> bool {
        matches!((input, output), (0, 0) | (1, 0) | (3, 0) | (2, 1))
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        let (th, w, f, nom) = (cx.input(0), cx.input(1), cx.input(2), cx.input(3));
        let out = &mut *y.data;
        for i in 0..3 {
            let (e, k) = (&self.axes[i], &self.pickup[i]);
            out[i] = nom[i]
                + k[0] * th[0]
                + k[1] * th[1]
                + k[2] * th[2]
                + e[0] * w[0]
                + e[1] * w[1]
                + e[2] * w[2];
            out[3 + i] = e[0] * f[0] + e[1] * f[1] + e[2] * f[2];
        }
    }
    fn linear_model(&self) -> Option<LinearModel> {
        Some(LinearModel {
            a: DMatrix::zeros(0, 0),
            b: DMatrix::zeros(0, 12),
            c: DMatrix::zeros(6, 0),
            d: self.matrix(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{EARTH_RATE_RAD_S, earth_rate_local};
    use nalgebra::{Matrix3, Rotation3, Vector3};
    use padsim_sensors::earth_rate_in_case;

    #[test]
    fn case_axes_match_the_exact_rotation_to_first_order() {
        // Independent reference: sensors' earth_rate_in_case with the case axes rotated
        // exactly (Rotation3 of the attitude vector).
        for lat_deg in [0.0, 42.4, 90.0] {
            let lat = f64::to_radians(lat_deg);
            // IA east, OA down, SRA south (the gyro under test's default mount).
            let axes = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]];
            let om = earth_rate_local(lat);
            let ca = CaseAxes::new(axes, om);
            let th = [3e-6, -5e-6, 7e-6];
            let rot = Rotation3::from_scaled_axis(Vector3::new(th[0], th[1], th[2]));
            let rows: Vec<Vector3<f64>> = axes
                .iter()
                .map(|e| rot * Vector3::new(e[0], e[1], e[2]))
                .collect();
            let case_from_local = Matrix3::from_rows(&[
                rows[0].transpose(),
                rows[1].transpose(),
                rows[2].transpose(),
            ]);
            let exact = earth_rate_in_case(lat, &case_from_local);
            let d = ca.matrix();
            let nominal = ca.nominal_rate();
            for i in 0..3 {
                let lin = nominal[i] + (0..3).map(|j| d[(i, j)] * th[j]).sum::<f64>();
                // The first-order form drops the rotation's second-order terms: the remainder
                // is at most |θ|²·ω_E (|θ| ≈ 9e-6 rad here).
                let tol = dot(th, th) * EARTH_RATE_RAD_S;
                assert!(
                    (lin - exact[i]).abs() < tol,
                    "lat {lat_deg}, axis {i}: {lin} vs {}",
                    exact[i]
                );
            }
        }
    }

    #[test]
    fn catmull_rom_spectrum_is_interpolating() {
        assert!((catmull_rom_spectrum(0.0) - 1.0).abs() < 1e-13);
        // An interpolating kernel's spectrum sums to 1 over its images: Σ_m k̂(ν + m) = 1.
        for &nu in &[0.1, 0.25, 0.4] {
            let s: f64 = (-8..=8).map(|m| catmull_rom_spectrum(nu + m as f64)).sum();
            assert!((s - 1.0).abs() < 2e-4, "ν {nu}: {s}");
        }
    }

    #[test]
    fn catmull_rom_derivative_matches_finite_difference() {
        let (p0, p1, p2, p3) = (0.3, -1.0, 2.0, 0.5);
        for &f in &[0.0, 0.3, 0.9] {
            let h = 1e-6;
            let (v1, _) = catmull_rom(p0, p1, p2, p3, f + h);
            let (v0, _) = catmull_rom(p0, p1, p2, p3, f - h);
            let (_, d) = catmull_rom(p0, p1, p2, p3, f);
            assert!(((v1 - v0) / (2.0 * h) - d).abs() < 1e-6);
        }
        assert_eq!(catmull_rom(p0, p1, p2, p3, 0.0).0, p1);
    }
}

#[cfg(test)]
mod kernel_parseval {
    use super::*;

    #[test]
    fn catmull_rom_spectrum_satisfies_parseval_for_value_and_derivative() {
        // ∫k² dx = ∫k̂² dν and ∫k'² dx = ∫(2πν)² k̂² dν: the variance of the interpolant (and
        // of its derivative) of a unit white sequence, by direct quadrature of the kernel.
        let kern = |x: f64| {
            let a = x.abs();
            if a <= 1.0 {
                (
                    1.5 * a * a * a - 2.5 * a * a + 1.0,
                    (4.5 * a * a - 5.0 * a) * x.signum(),
                )
            } else {
                (
                    -0.5 * a * a * a + 2.5 * a * a - 4.0 * a + 2.0,
                    (-1.5 * a * a + 5.0 * a - 4.0) * x.signum(),
                )
            }
        };
        let n = 100_000;
        let (mut k2, mut d2) = (0.0, 0.0);
        for i in 0..n {
            let x = -2.0 + 4.0 * (i as f64 + 0.5) / n as f64;
            let (k, d) = kern(x);
            k2 += k * k * 4.0 / n as f64;
            d2 += d * d * 4.0 / n as f64;
        }
        let m = 80_000;
        let (mut pk, mut pd) = (0.0, 0.0);
        for i in 0..m {
            let nu = -20.0 + 40.0 * (i as f64 + 0.5) / m as f64;
            let s = catmull_rom_spectrum(nu);
            pk += s * s * 40.0 / m as f64;
            pd += (2.0 * std::f64::consts::PI * nu).powi(2) * s * s * 40.0 / m as f64;
        }
        assert!((k2 - 57.0 / 70.0).abs() < 1e-8, "{k2}"); // ∫k² = 57/70
        assert!((pk / k2 - 1.0).abs() < 1e-6, "{pk} vs {k2}");
        assert!((pd / d2 - 1.0).abs() < 1e-5, "{pd} vs {d2}");
    }
}
