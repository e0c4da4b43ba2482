//! Closed forms of `passive-inertia`, `gyro-accel-servo` and `active-over-passive` for
//! [`super::pins`]' pin of every ground channel to δ and to the indicated error, written here
//! from each stage's block equations (the design files' doc comments and the note's Figures 2,
//! 29–31), not from padsim's transfer code nor the designs' `delta_over_theta`-style helpers.
//!
//! Each stage maps the motion of its base to the motion of what it carries, per unit of one
//! input column of the ground bus ([`Body`]: attitude, rate and acceleration as independent
//! columns — the attitude and the rate columns of a ground channel are separate inputs of the
//! diagram, so a stage sees, e.g., a base attitude with no base rate). `active-over-passive` is
//! the Figure 29 stage on the Figure 31 passive stage: the two functions composed.
//!
//! Besides the defaults that [`super::pins`] pins, [`coupled_and_networked_variants_match`]
//! pins the same closed forms on parameters that exercise what the defaults leave at zero: the
//! Heath pendulum's suspension above the CM (acceleration tilts the platform), the three
//! networks L₁, L₂, G and the accelerometer's scale-factor error.

use std::f64::consts::PI;

use padsim_dynamics::frequency_response;
use padsim_platforms::frame::{DEG_PER_HR_RAD_S, EARTH_RATE_RAD_S, STANDARD_GRAVITY_M_S2};
use padsim_platforms::{
    ActiveOverPassiveParams, Design, GyroAccelServoParams, LeadLagParams, PassiveInertiaParams,
};
use padsim_testbench::{RunSpec, Signal, linear_view};

use super::pins::{C, FREQS_HZ, Input, ONE, Top, ZERO, close, gyro_indicated};

/// A body's motion per unit of one input column at `s = j2πf`: attitude (rad), rate (rad/s)
/// and acceleration (m/s², local frame), each along north, east, down. The three are separate
/// inputs of the stage on it: the rate is not `s` times the attitude.
#[derive(Clone, Copy, Debug)]
struct Body {
    att: [C; 3],
    rate: [C; 3],
    accel: [C; 3],
    /// Of a passive stage's platform: the relative velocity `ė` of its CM per leveling axis
    /// (m/s; zero for the ground and an active stage).
    rel_vel: [C; 2],
}

impl Body {
    /// The ground's motion per unit of `input`: that column is 1, the others 0.
    fn ground(input: Input) -> Body {
        let mut b = Body {
            att: [ZERO; 3],
            rate: [ZERO; 3],
            accel: [ZERO; 3],
            rel_vel: [ZERO; 2],
        };
        match input {
            Input::Accel(k) => b.accel[k] = ONE,
            Input::Angle(k) => b.att[k] = ONE,
            Input::AngleRate(k) => b.rate[k] = ONE,
        }
        b
    }

    /// What the gyro under test sees of the body.
    fn top(&self) -> Top {
        Top {
            att: self.att,
            rate: self.rate,
        }
    }
}

/// `(ω², 2ζω)` of a spring–damper of natural frequency `f_hz` and damping ratio `zeta`.
fn stiffness_damping(f_hz: f64, zeta: f64) -> (f64, f64) {
    let w = 2.0 * PI * f_hz;
    (w * w, 2.0 * zeta * w)
}

/// The passive suspension (`passive-inertia`, the note's Figures 2, 30–31; the note prints no
/// equations, these are the design's) on a base of motion `base`.
///
/// Per leveling axis (x: tilt ψ about north, translation `u` east; y: tilt about east, `u`
/// south), with the CM's displacement `e = u − u_b` relative to the base, the spring's extension
/// `ε = e + ℓ(ψ − θ_b)`, its rate `ε̇ = ė + ℓ(ψ̇ − ω_b)` (θ_b the base attitude column, ω_b its
/// rate column), per unit mass and inertia (`k_x = ω_x²`, `c_x = 2ζ_xω_x` of `translation`;
/// `k_r = ω_θ² − gℓ/ρ² − k_xℓ²/ρ²`, `c_r = 2ζ_θω_θ − c_xℓ²/ρ²` the rotational spring and damper
/// left when `rotation`'s ω_θ, ζ_θ include gravity and the horizontal spring at P; `λ = ℓ/ρ²`):
///
/// ```text
///  ë = −k_x ε − c_x ε̇ − a_u                    (a_u: the base's acceleration along u)
///  ψ̈ = λ(−k_x ε − c_x ε̇) − (gℓ/ρ²) ψ − k_r(ψ − θ_b) − c_r(ψ̇ − ω_b)
/// ```
///
/// solved as a 2×2 system in `(e, ψ)` (Cramer). The carried body: attitude `(ψx, ψy, θ_b,z)`,
/// rate `(sψx, sψy, ω_b,z)`, acceleration along u `ü = −k_x ε − c_x ε̇` — east `+ü` for x, north
/// `−ü` for y (u is south); vertically `a_z = (k_z + c_z s)/(s² + c_z s + k_z)·a_b,z`. `a_u` is
/// `+a_east` for x, `−a_north` for y.
fn passive_stage(p: &PassiveInertiaParams, base: &Body, s: C) -> Body {
    let g = STANDARD_GRAVITY_M_S2;
    let ell = p.suspension_height_m;
    let mut out = Body {
        att: [ZERO, ZERO, base.att[2]],
        rate: [ZERO, ZERO, base.rate[2]],
        accel: [ZERO; 3],
        rel_vel: [ZERO; 2],
    };
    // (axis index, acceleration component along the axis's u, its sign: a_u = sign·a[comp]).
    for (i, axis, comp, sign) in [(0, &p.axis_x, 1, 1.0), (1, &p.axis_y, 0, -1.0)] {
        let (kx, cx) = stiffness_damping(
            axis.translation.natural_freq_hz,
            axis.translation.damping_ratio,
        );
        let (kt, ct) =
            stiffness_damping(axis.rotation.natural_freq_hz, axis.rotation.damping_ratio);
        let rho2 = axis.radius_of_gyration_m.powi(2);
        let lambda = ell / rho2;
        let gl = g * ell / rho2;
        let kr = kt - gl - kx * ell * lambda;
        let cr = ct - cx * ell * lambda;
        let dx = s * cx + kx;
        let dr = s * cr + kr;
        let s2 = s * s;
        let (th_b, w_b) = (base.att[i], base.rate[i]);
        let a_u = base.accel[comp] * sign;
        // The base's rotation at the suspension point: ℓ(k_x θ_b + c_x ω_b).
        let lever = (th_b * kx + w_b * cx) * ell;
        // (s² + D_x) e + D_x ℓ ψ = lever − a_u
        // λ D_x e + (s² + λℓD_x + gℓ/ρ² + D_r) ψ = λ·lever + k_r θ_b + c_r ω_b
        let (m11, m12) = (s2 + dx, dx * ell);
        let (m21, m22) = (dx * lambda, s2 + dx * (lambda * ell) + gl + dr);
        let r1 = lever - a_u;
        let r2 = lever * lambda + th_b * kr + w_b * cr;
        let det = m11 * m22 - m12 * m21;
        let e = (r1 * m22 - m12 * r2) / det;
        let psi = (m11 * r2 - m21 * r1) / det;
        // ü = −k_x ε − c_x ε̇ = −D_x(e + ℓψ) + lever.
        let u_dd = lever - dx * (e + psi * ell);
        out.att[i] = psi;
        out.rate[i] = s * psi;
        out.accel[comp] = u_dd * sign;
        out.rel_vel[i] = s * e;
    }
    let (kz, cz) = stiffness_damping(p.vertical.natural_freq_hz, p.vertical.damping_ratio);
    out.accel[2] = base.accel[2] * (s * cz + kz) / (s * s + s * cz + kz);
    out
}

/// `(1 + τ_lead s)/(1 + τ_lag s)`, or 1 without a network.
fn network(n: &Option<LeadLagParams>, s: C) -> C {
    match n {
        None => ONE,
        Some(n) => (s * n.lead_time_constant_s + 1.0) / (s * n.lag_time_constant_s + 1.0),
    }
}

/// `a × b`.
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `Σ_j k_j v_j` of a real and a complex 3-vector.
fn dot(k: [f64; 3], v: &[C; 3]) -> C {
    (0..3).fold(ZERO, |acc, j| acc + v[j] * k[j])
}

/// The Figure 29 servo stage (`gyro-accel-servo`; the note prints only its result, below
/// Figure 29, Section IV) on a base of motion `base`, at latitude `lat_rad`.
///
/// The drive (Figure 4) turns the platform by φ = (φx, φy) relative to its base: attitude
/// `δ = θ_b − (φx, φy, 0)`, rate `ω = ω_b − s(φx, φy, 0)`, acceleration the base's `a`; the
/// specific force in the platform frame is `f = (a_x + gδy, a_y − gδx, a_z)` (perturbation).
/// Per axis A (x: tilt about north, y: tilt about east):
///
/// - the **accelerometer** lies along east for x and north for y, reads
///   `m = c₁ f_e/(1 + τa s)` (`f_e` = `f_y` for x, `f_x` for y; c₁ = 1 + scale-factor error),
///   and the erection torques the gyro at `ω_cmd = −σ(K/g)·L₁·m` with σ = −1 for x, +1 for y
///   (so `ω_cmd = −c₁K L₁ (δ + σa/g)/(1 + τa s)`, the apparent tilt `δx − a_y/g`, `δy + a_x/g`);
/// - the **control gyro** has IA along the axis (north for x, east for y), OA down and
///   SRA = OA × IA (east for x, south for y); each case axis `e_i` senses
///   `ω_i = (e_i × Ω)·δ + e_i·ω` (Ω = ω_E(cos λ, 0, −sin λ)) and the specific force `f_i = e_i·f`;
///   its float (Figure 16, open loop, torqued by ω_cmd, its nominal Earth rate about IA
///   compensated) obeys `(τg s² + s − hΩ_SRA) θ = h(ω_IA + D_IA f_IA + D_SRA f_SRA − ω_cmd) −
///   τg s ω_OA`, with `Ω_SRA = SRA·Ω` the nominal rate about the spin axis that the float angle
///   turns into the input axis (eq. 15) and `D_IA`, `D_SRA` its g-sensitivities in rad/s per m/s²;
/// - the **servo** (Figure 5: torque motor and drive, `(I/C)φ̈ + φ̇ = (K_g/h)·G·L₂·θ`):
///   `φ_A = S θ_A`, `S = (K_g/h) G L₂/(s(1 + (I/C)s))`.
///
/// The float angles are affine in φ, `θ = α + Bφ` (α: the base's motion with φ = 0; B's columns:
/// φ = 1 about one axis on a still base), so `(I − S B) φ = S α`: a 2×2 solve (Cramer). The
/// other axis enters through the Earth-rate pick-ups (about IA, `ω_E sin λ·δy` for gyro x and
/// `−ω_E sin λ·δx` for gyro y; about OA, `Ω_north δy` for gyro x) and the IA g-sensitivity
/// (`f_IA` of gyro x is `a_x + gδy`, of gyro y `a_y − gδx`); the azimuth through gyro y's IA
/// (`−Ω_north ψ`) and both OA rates (`ω_z`).
fn gyro_accel_servo_stage(p: &GyroAccelServoParams, base: &Body, s: C, lat_rad: f64) -> Body {
    let g = STANDARD_GRAVITY_M_S2;
    let om = [
        EARTH_RATE_RAD_S * lat_rad.cos(),
        0.0,
        -EARTH_RATE_RAD_S * lat_rad.sin(),
    ];
    let (tau, h) = (p.gyro.time_constant_s, p.gyro.gain);
    let d_ia = p.gyro.g_sensitivity_ia_deg_per_hr_per_g * DEG_PER_HR_RAD_S / g;
    let d_sra = p.gyro.g_sensitivity_sra_deg_per_hr_per_g * DEG_PER_HR_RAD_S / g;
    let c1 = 1.0 + p.accelerometer.scale_factor_error_ppm * 1e-6;
    let tau_a = p.accelerometer.time_constant_s;
    let k = p.erection_gain_per_s;
    let l1 = network(&p.erection_network, s);
    let servo = network(&p.servo_network, s) * network(&p.gyro_network, s) * p.servo_gain_per_s
        / h
        / (s * (s * p.inertia_over_damping_s + 1.0));
    // Per axis: case axes [IA, OA, SRA], the accelerometer's component and σ.
    let down = [0.0, 0.0, 1.0];
    let axes = [
        ([[1.0, 0.0, 0.0], down, [0.0, 1.0, 0.0]], 1, -1.0),
        ([[0.0, 1.0, 0.0], down, [-1.0, 0.0, 0.0]], 0, 1.0),
    ];
    // The float angles of a platform of attitude `att`, rate `rate`, acceleration `acc`.
    let floats = |att: &[C; 3], rate: &[C; 3], acc: &[C; 3]| -> [C; 2] {
        let f = [acc[0] + att[1] * g, acc[1] - att[0] * g, acc[2]];
        axes.map(|(e, comp, sigma)| {
            let m = f[comp] * c1 / (s * tau_a + 1.0);
            let cmd = m * l1 * (-sigma * k / g);
            let w = |i: usize| dot(cross(e[i], om), att) + dot(e[i], rate);
            let w_sra0: f64 = (0..3).map(|j| e[2][j] * om[j]).sum();
            let drift = dot(e[0], &f) * d_ia + dot(e[2], &f) * d_sra;
            ((w(0) + drift - cmd) * h - s * w(1) * tau) / (s * s * tau + s - h * w_sra0)
        })
    };
    let alpha = floats(&base.att, &base.rate, &base.accel);
    // φ = 1 about axis b on a still base: δ = −e_b, ω = −s e_b.
    let col = |b: usize| {
        let mut att = [ZERO; 3];
        att[b] = -ONE;
        let rate = att.map(|x| x * s);
        floats(&att, &rate, &[ZERO; 3])
    };
    let (b0, b1) = (col(0), col(1));
    // (I − S B) φ = S α.
    let (m11, m12) = (ONE - servo * b0[0], -servo * b1[0]);
    let (m21, m22) = (-servo * b0[1], ONE - servo * b1[1]);
    let (r1, r2) = (servo * alpha[0], servo * alpha[1]);
    let det = m11 * m22 - m12 * m21;
    let phi = [(r1 * m22 - m12 * r2) / det, (m11 * r2 - m21 * r1) / det];
    Body {
        att: [base.att[0] - phi[0], base.att[1] - phi[1], base.att[2]],
        rate: [
            base.rate[0] - s * phi[0],
            base.rate[1] - s * phi[1],
            base.rate[2],
        ],
        accel: base.accel,
        rel_vel: [ZERO; 2],
    }
}

/// `passive-inertia` (defaults: ℓ = 0, so each axis is the transmissibility
/// `(k_r θ_b + c_r ω_b)/(s² + c_r s + k_r)` of its rotation and no acceleration tilts it): the
/// [`passive_stage`] on the ground. The azimuth follows the ground.
pub(crate) fn passive_inertia(input: Input, s: C, _lat_rad: f64) -> Top {
    passive_with(&PassiveInertiaParams::default(), input, s)
}

fn passive_with(p: &PassiveInertiaParams, input: Input, s: C) -> Top {
    passive_stage(p, &Body::ground(input), s).top()
}

/// `gyro-accel-servo` (defaults: no networks, τa = 1 s, K = 2π·0.0015 1/s, K_g = 0.4 1/s,
/// I/C = 3 s, the control gyro τg = 0.2 s, h = 330, 0.1 deg/hr/g along IA and SRA): the
/// [`gyro_accel_servo_stage`] on the ground at latitude `lat_rad`.
pub(crate) fn gyro_accel_servo(input: Input, s: C, lat_rad: f64) -> Top {
    servo_with(&GyroAccelServoParams::default(), input, s, lat_rad)
}

fn servo_with(p: &GyroAccelServoParams, input: Input, s: C, lat_rad: f64) -> Top {
    gyro_accel_servo_stage(p, &Body::ground(input), s, lat_rad).top()
}

/// `active-over-passive` (Figure 31; defaults: each stage's own): the
/// [`gyro_accel_servo_stage`] on the [`passive_stage`]'s motion — its drive's base attitude,
/// rate and acceleration (what its accelerometers and gyros feel besides the drive's angle)
/// are the passive platform's.
pub(crate) fn active_over_passive(input: Input, s: C, lat_rad: f64) -> Top {
    stacked_with(&ActiveOverPassiveParams::default(), input, s, lat_rad)
}

/// `active-over-passive` (defaults): the largest relative velocity `|ė|` of its passive stage's
/// CM (m/s per unit of `input`), the scale of the round-off padsim's linearisation leaves in δ
/// when it eliminates the servo stage's connection to the passive platform (a coupling of
/// 2.3e-17 rad per m/s of `ė`, that should be 0).
pub(crate) fn active_over_passive_relative_velocity(input: Input, s: C) -> f64 {
    let p = ActiveOverPassiveParams::default();
    let passive = passive_stage(&p.passive, &Body::ground(input), s);
    passive.rel_vel[0].norm().max(passive.rel_vel[1].norm())
}

fn stacked_with(p: &ActiveOverPassiveParams, input: Input, s: C, lat_rad: f64) -> Top {
    let passive = passive_stage(&p.passive, &Body::ground(input), s);
    gyro_accel_servo_stage(&p.active, &passive, s, lat_rad).top()
}

#[test]
fn coupled_and_networked_variants_match() {
    // The Heath pendulum (ℓ = 0.14 m: the base's acceleration tilts the platform, its tilt
    // moves the CM), all three networks of Figure 29 and a 300-ppm accelerometer scale factor.
    let heath = PassiveInertiaParams::heath_pendulum();
    let mut servo = GyroAccelServoParams {
        erection_network: Some(LeadLagParams {
            lead_time_constant_s: 20.0,
            lag_time_constant_s: 200.0,
        }),
        gyro_network: Some(LeadLagParams {
            lead_time_constant_s: 0.0,
            lag_time_constant_s: 0.05,
        }),
        servo_network: Some(LeadLagParams {
            lead_time_constant_s: 4.0,
            lag_time_constant_s: 1.0,
        }),
        ..Default::default()
    };
    servo.accelerometer.scale_factor_error_ppm = 300.0;
    let stacked = ActiveOverPassiveParams {
        passive: heath.clone(),
        active: servo.clone(),
    };
    type Form = Box<dyn Fn(Input, C, f64) -> Top>;
    let cases: Vec<(Design, Form)> = vec![
        (Design::PassiveInertia(heath.clone()), {
            let p = heath.clone();
            Box::new(move |i, s, _| passive_with(&p, i, s))
        }),
        (Design::GyroAccelServo(servo.clone()), {
            let p = servo.clone();
            Box::new(move |i, s, lat| servo_with(&p, i, s, lat))
        }),
        (Design::ActiveOverPassive(stacked.clone()), {
            let p = stacked.clone();
            Box::new(move |i, s, lat| stacked_with(&p, i, s, lat))
        }),
    ];
    for (design, form) in cases {
        let name = design.name();
        for lat_deg in [90.0, 42.4] {
            let mut spec = RunSpec {
                platform: design.clone(),
                ..Default::default()
            };
            spec.site.latitude_deg = lat_deg;
            let lat = f64::to_radians(lat_deg);
            let view = linear_view(&spec, &spec.site().unwrap()).unwrap();
            let row = |sig: Signal| view.signals.iter().find(|(s, _)| *s == sig).unwrap().1;
            let mut worst: f64 = 0.0;
            for &f in &FREQS_HZ {
                let s = C::new(0.0, 2.0 * PI * f);
                for ch in 0..6 {
                    let cols = view.columns[ch];
                    let inputs = if ch < 3 {
                        vec![(cols.value, Input::Accel(ch))]
                    } else {
                        vec![
                            (cols.value, Input::Angle(ch - 3)),
                            (cols.rate.unwrap(), Input::AngleRate(ch - 3)),
                        ]
                    };
                    for (col, input) in inputs {
                        let top = form(input, s, lat);
                        // The floors of `pins::close`: δ 1e-10, indicated error 1e-15 per unit.
                        for (sig, want, floor) in [
                            (Signal::DeltaX, top.att[0], 1e-10),
                            (Signal::DeltaY, top.att[1], 1e-10),
                            (Signal::IndicatedError, gyro_indicated(&top, lat, s), 1e-15),
                        ] {
                            let got = frequency_response(&view.model, col, row(sig), f).unwrap();
                            if want.norm() > 0.0 {
                                worst = worst.max((got - want).norm() / want.norm());
                            }
                            assert!(
                                close(got, want, floor),
                                "{name} variant, {lat_deg}°, {f} Hz, {input:?}, {sig:?}: padsim \
                                 {got} vs closed {want}"
                            );
                        }
                    }
                }
            }
            println!("{name} variant at {lat_deg}°: worst relative difference {worst:.2e}");
        }
    }
}
