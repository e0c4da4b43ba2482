//! Closed forms of `pendulum-controlled` and `nortronics-blend` for
//! [`super::pins::every_design_transfer_holds_at_the_scale_of_each_column`]: for each ground input column
//! the top stage's attitude and rate, written here from the block equations of each design's
//! diagram (the sensors' and blocks' documented equations) with the design's default
//! parameters — not from padsim's transfer code or the designs' own response helpers.
//!
//! Each form solves for both the platform's attitude δ and the drive's angle φ = θ₀ − δ (the
//! platform's rate is ω₀ − sφ), so that no difference of two nearly equal numbers enters where
//! the loop holds the platform far below the ground's motion (|δ| ≪ |θ₀|) or where the drive
//! hardly moves (|φ| ≪ |θ₀|: the tilt's own column above the loop's band, whose rate the
//! instrument reads).

use std::f64::consts::PI;

use padsim_platforms::frame::{DEG_PER_HR_RAD_S, EARTH_RATE_RAD_S, STANDARD_GRAVITY_M_S2};
use padsim_platforms::{NortronicsBlendParams, PendulumControlledParams};

use super::pins::{C, Input, ONE, Top, ZERO};

/// The ground input column as the three vectors a stage sees: attitude θ₀ (rad), rate ω₀
/// (rad/s), acceleration a (m/s²), each (north, east, down) — one of them a unit vector.
fn ground(input: Input) -> ([C; 3], [C; 3], [C; 3]) {
    let mut v = ([ZERO; 3], [ZERO; 3], [ZERO; 3]);
    match input {
        Input::Angle(k) => v.0[k] = ONE,
        Input::AngleRate(k) => v.1[k] = ONE,
        Input::Accel(k) => v.2[k] = ONE,
    }
    v
}

/// `pendulum-controlled` (defaults; the note's Figure 13): per leveling axis a damped pendulum
/// hangs from the platform and drives the torque motor and drive of Figure 4 with no network.
///
/// The pendulum (eq. 37 with the case's angle from the pendulum as the reading, the pickoff's
/// −1 undoing the block's `pendulum_angle` sign): with the case's tilt `T`, its rate `R` and
/// the acceleration `α` (in g) along the sensitive axis, `z̈ + 2βω_n ż + ω_n² z = −2βω_n R +
/// ω_n² α` and the reading is `v = T + z`, so `v = T + (ω_n² α − 2βω_n R)/D`,
/// `D = s² + 2βω_n s + ω_n²`. With `R = sT` this is eq. 38's `(N·T + ω_n² α)/D`,
/// `N = s² + ω_n²`; the diagram keeps `R` the platform's rate, `ω₀ − sφ`, which per input
/// column is not `s` times its tilt `θ₀ − φ`. The servo: `M φ = K v`, `M = s(1 + Ts)`
/// (`T = I/C`). With `δ = θ₀ − φ` and `P = MD + KN` (the design's characteristic polynomial):
///
/// ```text
///   δ = [(MD − 2βω_n K s)·θ₀ + 2βω_n K·ω₀ − K ω_n²·α] / P
///   φ = K·(D·θ₀ − 2βω_n·ω₀ + ω_n²·α) / P,                  δ̇ = ω₀ − sφ
/// ```
///
/// (θ₀ and ω₀ consistent, ω₀ = sθ₀: δ/θ₀ = MD/P.) The pendulum of the tilt about north lies
/// along east and reads `α = −a_east/g`; the one of the tilt about east reads `α = +a_north/g`
/// (the drive's `vial_accel` outputs). The azimuth and its rate follow the ground; the
/// vertical acceleration reaches no pendulum.
pub(crate) fn pendulum_controlled(input: Input, s: C, _lat_rad: f64) -> Top {
    let p = PendulumControlledParams::default();
    let wn = 2.0 * PI * p.pendulum.natural_freq_hz;
    let bw = 2.0 * p.pendulum.damping_ratio * wn; // 2βω_n
    let (k, t) = (p.loop_gain_per_s, p.inertia_over_damping_s);
    let d = s * s + s * bw + wn * wn;
    let n = s * s + wn * wn;
    let m = s * (ONE + s * t);
    let den = m * d + n * k;
    let (th0, w0, a) = ground(input);
    let g = STANDARD_GRAVITY_M_S2;
    // α per axis: about north −a_east/g, about east +a_north/g.
    let alpha = [-a[1] / g, a[0] / g];
    let mut top = Top { att: th0, rate: w0 };
    for ax in 0..2 {
        let drive = (d * th0[ax] - w0[ax] * bw + alpha[ax] * (wn * wn)) * k / den; // φ
        top.att[ax] = ((m * d - s * (bw * k)) * th0[ax] + w0[ax] * (bw * k)
            - alpha[ax] * (k * wn * wn))
            / den;
        top.rate[ax] = w0[ax] - s * drive;
    }
    top
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `Σ_j c_j·v_j` of a complex row and a complex vector.
fn dotc(c: &[C; 3], v: &[C; 3]) -> C {
    c[0] * v[0] + c[1] * v[1] + c[2] * v[2]
}

/// `nortronics-blend` (defaults; the note's Figures 10–11): per leveling axis a control gyro
/// holds the platform through a lead network and the drive of Figure 4, and an accelerometer
/// erects the gyro (torques it) below the transition. Both axes are solved together, with
/// every first-order coupling of the diagram: the control gyros' Earth-rate pick-up through
/// their tilted cases, the float's cross-coupling with the spin axis's Earth rate (eq. 15),
/// the output-axis rate, and their g-sensitivity to the platform's specific force.
///
/// Per axis `a` with unit vector `u` (north for the tilt about north, east for the tilt about
/// east), the sensors in platform coordinates: gyro input axis `IA = u`, output axis
/// `OA = down`, spin axis `SRA = down × u` (east, resp. south; `IA × SRA = OA`); the
/// accelerometer's input axis `v = u × down` (west, resp. north), so it reads `g·δ_a ∓ a`
/// like the level vial. With the platform's attitude `Δ = (δx, δy, ψ₀)`, its rate
/// `W = (ω₀x − sφx, ω₀y − sφy, ω₀z)` (the ground's rate column less the drive's rate) and
/// the specific force on it `F = a + g·(δy, −δx, 0)` (perturbation; `frame`'s first order),
/// and Ω = ω_E(cos λ, 0, −sin λ):
///
/// ```text
///   case rates (eqs. 4–7):   ω_e = (e × Ω)·Δ + e·W                      (e = IA, OA)
///   float (Figure 16, open loop, θ̇ = p − ω_OA, τṗ = h(ω_IA + ω_SRA,0·θ + d − ω_tg) − θ̇):
///                            θ·(τs² + s − h·ω_SRA,0) = h(ω_IA + d − ω_tg) − τs·ω_OA
///                            ω_SRA,0 = SRA·Ω,  d = D_IA·IA·F + D_SRA·SRA·F
///   accelerometer:           r = c₁·(v·F)/(1 + τ_a s)
///   erection + reference:    ω_tg = −(K_a ω_f²/g)·(s + ω_i)/(s (s + ω_f)²)·r
///   lead, servo, drive:      φ = (K/h)·G(s)·θ/(s(1 + Ts)),  G = ((1 + s/ω_z)/(1 + s/ω_p))ⁿ
///                            δ = θ₀ − φ
/// ```
///
/// (the reference rate `IA·Ω` that the torque command adds only cancels the nominal input
/// rate; neither enters the perturbation). `K` is the gain at which `|K·G/(s(1 + τs)(1 +
/// Ts))| = 1` at `s = j2πf_bw` — the definition of `servo_bandwidth_hz` — with the lead's zeros
/// at `2πf_bw/√ratio` and poles at `2πf_bw·√ratio`; `K_a = 2πf_t`, `ω_i` and `ω_f` its
/// ratios. Writing `φ_a = c_Δ·Δ + c_W·W + c_F·F` and substituting `φ = θ₀ − δ`:
///
/// ```text
///   Σ_b [1_ab + c_Δ,ab + s·c_W,ab + g·c_F·J e_b]·δ_b
///       = θ₀a − c_Δ,az ψ₀ − Σ_b c_W,ab (ω₀b − sθ₀b) − c_W,az ω₀z − c_F·a,
///   J x = (x_y, −x_x, 0),
/// ```
///
/// a 2×2 system per input column, and the same matrix on
/// `c_Δ·(θ₀x, θ₀y, ψ₀) + c_W·ω₀ + c_F·(a + g·J θ₀)` gives φ; then `δ̇_a = ω₀a − sφ_a`. The
/// azimuth and its rate follow the ground. Channels: each axis's accelerometer reads the horizontal acceleration
/// across its leveling axis (west: `−a_east`, north: `+a_north`); the gyros' g-sensitivity
/// reads the acceleration along their input and spin axes (north gyro: north and east; east
/// gyro: east and south) — so each horizontal acceleration moves both axes; the vertical
/// acceleration reaches no sensor. The tilts reach both gyros through their Earth-rate
/// pick-up (`(IA × Ω)·Δ`, `(OA × Ω)·Δ`) and the azimuth the east gyro's (`ψ₀·(e × Ω)_z =
/// −ω_E cos λ·ψ₀`); the azimuth rate reaches both through the output axis (`−τs·ω₀z`).
pub(crate) fn nortronics_blend(input: Input, s: C, lat_rad: f64) -> Top {
    let p = NortronicsBlendParams::default();
    let g = STANDARD_GRAVITY_M_S2;
    let (tau, h, t) = (
        p.gyro.time_constant_s,
        p.gyro.gain,
        p.inertia_over_damping_s,
    );
    // The gyro loop: lead network G, its gain K from the crossover at the bandwidth.
    let wc = 2.0 * PI * p.servo_bandwidth_hz;
    let (wz, wp) = (wc / p.lead_ratio.sqrt(), wc * p.lead_ratio.sqrt());
    let lead = |s: C| ((ONE + s / wz) / (ONE + s / wp)).powi(p.lead_stages as i32);
    let plant = |s: C| s * (ONE + s * tau) * (ONE + s * t);
    let jc = C::new(0.0, wc);
    let k = 1.0 / (lead(jc) / plant(jc)).norm();
    let servo = lead(s) * (k / h) / (s * (ONE + s * t)); // φ per float angle
    // Erection: accelerometer lag, filter and PI.
    let ka = 2.0 * PI * p.transition_freq_hz;
    let (wi, wf) = (
        p.drift_integral_corner_ratio * ka,
        p.accel_filter_corner_ratio * ka,
    );
    let accel = (1.0 + 1e-6 * p.accelerometer.scale_factor_error_ppm)
        / (ONE + s * p.accelerometer.time_constant_s);
    let erect = -(s + wi) * (ka * wf * wf / g) / (s * (s + wf) * (s + wf));
    let d_ia = p.gyro.g_sensitivity_ia_deg_per_hr_per_g * DEG_PER_HR_RAD_S / g;
    let d_sra = p.gyro.g_sensitivity_sra_deg_per_hr_per_g * DEG_PER_HR_RAD_S / g;
    let om = [
        EARTH_RATE_RAD_S * lat_rad.cos(),
        0.0,
        -EARTH_RATE_RAD_S * lat_rad.sin(),
    ];
    let down = [0.0, 0.0, 1.0];
    let re = |x: f64| C::new(x, 0.0);
    // φ_a = c_Δ·Δ + c_W·W + c_F·F, per axis.
    let (mut c_d, mut c_w, mut c_f) = ([[ZERO; 3]; 2], [[ZERO; 3]; 2], [[ZERO; 3]; 2]);
    for ax in 0..2 {
        let mut u = [0.0; 3];
        u[ax] = 1.0;
        let (ia, oa, sra, v) = (u, down, cross(down, u), cross(u, down));
        let (k_ia, k_oa) = (cross(ia, om), cross(oa, om));
        let per_float = servo / (s * s * tau + s - re(h * dot(sra, om)));
        for j in 0..3 {
            c_d[ax][j] = per_float * (re(h * k_ia[j]) - s * (tau * k_oa[j]));
            c_w[ax][j] = per_float * (re(h * ia[j]) - s * (tau * oa[j]));
            c_f[ax][j] =
                per_float * (re(h * (d_ia * ia[j] + d_sra * sra[j])) - erect * accel * (h * v[j]));
        }
    }
    let jv = |x: [C; 3]| [x[1], -x[0], ZERO];
    let (th0, w0, a) = ground(input);
    // The rate the gyros see of the ground's rate column beyond the consistent tilt's.
    let w_excess = [w0[0] - s * th0[0], w0[1] - s * th0[1], w0[2]];
    let mut m = [[ZERO; 2]; 2];
    let (mut rhs_delta, mut rhs_phi) = ([ZERO; 2], [ZERO; 2]);
    let force_th0 = jv(th0).map(|x| x * g);
    for ax in 0..2 {
        for b in 0..2 {
            let mut e = [ZERO; 3];
            e[b] = ONE;
            m[ax][b] = c_d[ax][b] + s * c_w[ax][b] + dotc(&c_f[ax], &jv(e)) * g;
            if ax == b {
                m[ax][b] += ONE;
            }
        }
        rhs_delta[ax] =
            th0[ax] - c_d[ax][2] * th0[2] - dotc(&c_w[ax], &w_excess) - dotc(&c_f[ax], &a);
        rhs_phi[ax] = dotc(&c_d[ax], &th0)
            + dotc(&c_w[ax], &w0)
            + dotc(&c_f[ax], &[a[0] + force_th0[0], a[1] + force_th0[1], a[2]]);
    }
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let solve = |r: [C; 2]| {
        [
            (r[0] * m[1][1] - m[0][1] * r[1]) / det,
            (m[0][0] * r[1] - m[1][0] * r[0]) / det,
        ]
    };
    let (delta, phi) = (solve(rhs_delta), solve(rhs_phi));
    let mut top = Top { att: th0, rate: w0 };
    for ax in 0..2 {
        top.att[ax] = delta[ax];
        top.rate[ax] = w0[ax] - s * phi[ax];
    }
    top
}
