//! Independent pins, not only self-consistency:
//!
//! - every design's transfer from every ground channel (acceleration, tilt, tilt rate through the
//!   case geometry, azimuth) to δ and to the gyro's indicated error, against closed forms written
//!   here and in `pins_a.rs`, `pins_b.rs` from the physics — one row per design in
//!   [`closed_form`];
//! - the full-spectrum totals of the Table I study (four τ) and of the accelerometer study
//!   (T = 5 s, 50 s) against `tools/pins/pins.json`, computed outside padsim by
//!   `tools/pins/pins.py` (numpy/scipy, hand-written transfer functions and spectra);
//! - each procedure's `std_error` against the scatter of its metric over independent seeds
//!   (a χ² bound from the number of seeds).

use std::f64::consts::PI;

use nalgebra::Complex;
use padsim_dynamics::frequency_response;
use padsim_platforms::frame::{EARTH_RATE_RAD_S, STANDARD_GRAVITY_M_S2};
use padsim_platforms::{Design, MitLevelVialParams};
use padsim_testbench::procedure::{
    AllanParams, BlockAverageParams, DriftFilterParams, PlatformErrorParams, ThresholdParams,
};
use padsim_testbench::{
    Procedure, RunSpec, Signal, ground_full_spectra, linear_view, paper, quiet_gyro, run,
};

pub(crate) type C = Complex<f64>;

// ---------------------------------------------------------------------------------------------
// Closed forms
// ---------------------------------------------------------------------------------------------

/// One input column of the ground bus: an acceleration (x north, y east, z down), a rotation
/// (tilt about north, tilt about east, azimuth) or that rotation's rate.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Input {
    Accel(usize),
    Angle(usize),
    AngleRate(usize),
}

/// The top stage's motion per unit of one input column at `s = j2πf`: attitude (rad) and rate
/// (rad/s), each about north, east, down.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Top {
    pub(crate) att: [C; 3],
    pub(crate) rate: [C; 3],
}

pub(crate) const ZERO: C = C::new(0.0, 0.0);
pub(crate) const ONE: C = C::new(1.0, 0.0);

impl Top {
    fn still() -> Top {
        Top {
            att: [ZERO; 3],
            rate: [ZERO; 3],
        }
    }
    pub(crate) fn plus_scaled(self, k: C, o: Top) -> Top {
        let mut t = self;
        for i in 0..3 {
            t.att[i] += k * o.att[i];
            t.rate[i] += k * o.rate[i];
        }
        t
    }
}

/// A design's closed form: how a unit of one ground input column moves its top stage, at
/// `s = j2πf` and the site's latitude (rad; the control gyros of a design sense the Earth's rate
/// there).
type ClosedForm = fn(Input, C, f64) -> Top;

/// A design's closed form with what the comparison allows of padsim's own rounding
/// ([`every_design_transfer_holds_at_the_scale_of_each_column`]).
#[derive(Clone, Copy)]
pub(crate) struct Form {
    /// The top stage's motion per unit of each input column.
    pub(crate) top: ClosedForm,
    /// Relative tolerance of the acceleration columns: 1e-9, or 2.5e-9 for a design held by
    /// numerically linearised control gyros.
    pub(crate) accel_rel: f64,
    /// An absolute allowance on δ (rad per unit of the input) for rounding inside padsim's
    /// linearisation at a scale the closed form does not show; zero for most designs.
    pub(crate) delta_round_off: fn(Input, C) -> f64,
}

fn no_round_off(_: Input, _: C) -> f64 {
    0.0
}

/// The closed form of each design. A new design adds one row here.
fn closed_form(design: &str) -> Option<Form> {
    let form = |top, accel_rel| Form {
        top,
        accel_rel,
        delta_round_off: no_round_off,
    };
    match design {
        "bare-floor" => Some(form(bare_floor, 1e-9)),
        "mit-level-vial" => Some(form(mit_level_vial, 1e-9)),
        "passive-inertia" => Some(form(super::pins_b::passive_inertia, 1e-9)),
        "gyro-accel-servo" => Some(form(super::pins_b::gyro_accel_servo, 2.5e-9)),
        "active-over-passive" => Some(Form {
            top: super::pins_b::active_over_passive,
            accel_rel: 2.5e-9,
            // 1e-16 per m/s of the passive stage's relative velocity (the elimination's
            // 2.3e-17 rad per m/s, with margin for the other axis and the rate column).
            delta_round_off: |input, s| {
                1e-16 * super::pins_b::active_over_passive_relative_velocity(input, s)
            },
        }),
        "nortronics-blend" => Some(form(super::pins_a::nortronics_blend, 2.5e-9)),
        "pendulum-controlled" => Some(form(super::pins_a::pendulum_controlled, 1e-9)),
        _ => None,
    }
}

/// `bare-floor`: the instrument bolted to the ground; the top stage is the ground.
fn bare_floor(input: Input, _s: C, _lat_rad: f64) -> Top {
    let mut t = Top::still();
    match input {
        Input::Accel(_) => {}
        Input::Angle(k) => t.att[k] = ONE,
        Input::AngleRate(k) => t.rate[k] = ONE,
    }
    t
}

/// `mit-level-vial` (defaults): per leveling axis a level vial `τ₁v̇ + v = δ + a_app/g` drives
/// the drive `(I/C)φ̈ + φ̇ = K·v`, and the platform is `δ = θ − φ`. With `L = s(1 + τ₁s)(1 +
/// (I/C)s)`: `φ = K(θ + a_app/g)/(L + K)`, so `δ/θ = L/(L + K)` and `δ/a_app = −K/(g(L + K))`.
/// The vial sensing tilt about north lies along east and reads `a_app = −a_east`; the one
/// sensing tilt about east reads `a_app = +a_north`. The platform's rate is the ground's rate
/// minus `sφ`; the azimuth follows the ground.
fn mit_level_vial(input: Input, s: C, _lat_rad: f64) -> Top {
    let p = MitLevelVialParams::default();
    let (t1, tc, k) = (
        p.vial.time_constant_s,
        p.inertia_over_damping_s,
        p.loop_gain_per_s,
    );
    let l = s * (ONE + s * t1) * (ONE + s * tc);
    let phi_per_apparent = C::new(k, 0.0) / (l + k); // φ per unit of θ + a_app/g
    let g = STANDARD_GRAVITY_M_S2;
    let mut t = Top::still();
    match input {
        Input::Angle(a) if a < 2 => {
            t.att[a] = ONE - phi_per_apparent;
            t.rate[a] = -s * phi_per_apparent;
        }
        Input::Angle(_) => t.att[2] = ONE,
        Input::AngleRate(a) => t.rate[a] = ONE,
        Input::Accel(a) => {
            // a_east feeds the north-axis loop with a_app = −a_east; a_north the east-axis loop.
            let (axis, sign) = match a {
                1 => (0, -1.0),
                0 => (1, 1.0),
                _ => return t,
            };
            let phi = phi_per_apparent * (sign / g);
            t.att[axis] = -phi;
            t.rate[axis] = -s * phi;
        }
    }
    t
}

/// The gyro under test (input axis east, output axis down, spin reference axis south; the
/// default quiet rate-integrating gyro in its rate loop) at latitude `lat_rad`: its indicated
/// error per unit of the top stage's motion `top`.
///
/// The case senses `ω_i = (e_i × Ω)·θ + e_i·ω` about each axis `e_i` (a case axis tilted by θ
/// points along `e_i + θ × e_i`), Ω = ω_E(cos λ, 0, −sin λ). The float (Figure 16 with a
/// torque-to-balance loop `ω_tg = k_p·θ_f + k_d·θ̇_f`, `k_p = τω_n²/h`,
/// `k_d = (2ζω_nτ − 1)/h`): `τθ̈_f + (1 + hk_d)θ̇_f + h(k_p − ω_SRA,0)θ_f = hω_IA − τω̇_OA`,
/// where `ω_SRA,0 = SRA·Ω` is the nominal rate about the spin axis that the float angle turns
/// into the input axis (eq. 15); the reading is `ω_tg`.
pub(crate) fn gyro_indicated(top: &Top, lat_rad: f64, s: C) -> C {
    let g = quiet_gyro();
    let (tau, h) = (g.time_constant_s, g.gain);
    let wn = 2.0 * PI * g.loop_natural_freq_hz;
    let kp = tau * wn * wn / h;
    let kd = (2.0 * g.loop_damping_ratio * wn * tau - 1.0) / h;
    let axes = [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-1.0, 0.0, 0.0]]; // IA, OA, SRA
    let om = [
        EARTH_RATE_RAD_S * lat_rad.cos(),
        0.0,
        -EARTH_RATE_RAD_S * lat_rad.sin(),
    ];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let rate = |e: [f64; 3]| {
        let k = cross(e, om);
        (0..3).fold(ZERO, |acc, j| acc + top.att[j] * k[j] + top.rate[j] * e[j])
    };
    let (w_ia, w_oa) = (rate(axes[0]), rate(axes[1]));
    let w_sra0: f64 = (0..3).map(|j| axes[2][j] * om[j]).sum();
    let theta =
        (w_ia * h - s * w_oa * tau) / (s * s * tau + s * (1.0 + h * kd) + h * (kp - w_sra0));
    theta * (s * kd + kp)
}

/// The linearised diagram of design `name` (defaults, the gyro under test) on the reference
/// site at latitude `lat_deg`.
fn view_at(name: &str, lat_deg: f64) -> padsim_testbench::LinearView {
    let mut spec = RunSpec {
        platform: Design::named(name).unwrap(),
        ..Default::default()
    };
    spec.site.latitude_deg = lat_deg;
    linear_view(&spec, &spec.site().unwrap()).unwrap()
}

/// Frequencies of the comparison (Hz): the slow tilts, the MIT loop's resonance, the gyro loop.
pub(crate) const FREQS_HZ: [f64; 7] = [1e-5, 1e-3, 0.0118, 0.1, 1.0, 3.0, 10.0];

/// Closeness of padsim's transfer to the closed form: relative 1e-9, plus an absolute `floor`
/// for entries whose closed form is zero (the bare floor's δ per unit acceleration, the quiet
/// gyro's indicated error per unit acceleration, δ per unit ground rate): 1e-10 per unit for δ —
/// the solve runs through the gyro's states, which reach ~1e7 per unit rate at 1e-5 Hz, and its
/// round-off leaks ~1e-12 into δ — and 1e-15 (rad/s per unit) for the indicated error — the
/// mount's `cos 90°` = 6e-17 leaks a north rate into the east input axis — far below the
/// non-zero entries per unit angle or rate of `bare-floor` and `mit-level-vial` (δ's are
/// ≥ 1e-4, the indicated error's ≥ 1e-12, the azimuth's reach through the output axis at
/// 1e-5 Hz). Not below every entry: δ per unit acceleration (m/s²) falls under the δ floor at
/// high frequency (`mit-level-vial` 5.7e-10 at 10 Hz, `nortronics-blend` 1.1e-10), and
/// `nortronics-blend`'s δ/θ₀ is 6e-11 at 1e-5 Hz; so the designs' own comparison
/// ([`every_design_transfer_holds_at_the_scale_of_each_column`]) keeps these floors only for
/// entries whose closed form is zero, and [`close`] serves the variants of `pins_b.rs`.
pub(crate) fn close(got: C, want: C, floor: f64) -> bool {
    (got - want).norm() <= 1e-9 * want.norm() + floor
}

/// Every design's transfers against its closed form, without [`close`]'s absolute floors on
/// every entry (1e-10 per unit on δ, 1e-15 on the indicated error): the
/// δ floor is above `nortronics-blend`'s δ per unit acceleration from ~3 Hz up (1.1e-10
/// m⁻¹s² at 10 Hz) and above its δ/θ₀ at 1e-5 Hz (6e-11), the indicated-error floor near its
/// indicated error per unit tilt there (4e-15), so there the main test checks little or
/// nothing. Here each transfer is held to 1e-9 of the scale padsim's computation works at,
/// plus only the absolute round-off the floors are for:
///
/// - δ: the column's largest |δ| over both axes (one solve gives both, so a cross-axis term is
///   as exact as the larger response, not as its own size); for a tilt's channel
///   `H_value + s·H_rate`, also the larger of the two terms (the sum's rounding). Allowance:
///   the ~1e-12 per unit *rate* that padsim's solve leaks into δ through the instrument's gyro
///   states at the lowest frequencies — 1e-10 on a rate column, `|s|`·1e-10 on a tilt's
///   channel (where the rate column enters times `s`), none on value and acceleration columns.
/// - Indicated error: its own size; for a tilt's channel also the two terms'. Allowance: the
///   mount's `cos 90°` = 6.1e-17 that leaks the platform's rates and the Earth-rate terms
///   `(e × Ω)·θ` of its attitude into the east input axis, through the gyro's rate response
///   (|H| ≤ 1.2 up to 10 Hz): 2e-16 × (the rates + ω_E × the attitudes); and δ's own
///   allowance ([`Form::delta_round_off`]) through that response.
/// - A column no sensor of the design feels (zero on both axes: the vertical acceleration,
///   `pendulum-controlled`'s azimuth): the main test's floors.
///
/// The designs with control gyros have their acceleration columns held to 2.5e-9
/// ([`Form::accel_rel`]): at 42.4° the numerical linearisation (central differences, step ∛ε) of the
/// north control gyro, whose input axis
/// carries the nominal Earth rate ω_E cos λ = 5.4e-5 rad/s, adds the step's drift through the
/// g-sensitivity, 0.1 deg/hr/g × 6e-6 m/s² ≈ 3e-13 rad/s, to that rate and loses 4e-21 of it
/// to rounding: the coefficient comes out 1.96e-9 low (the same arithmetic in double precision
/// gives −1.9565e-9), and above ~1 Hz that path carries most of δx per horizontal
/// acceleration. At 90° the nominal rate is zero and the coefficient exact.
#[test]
fn every_design_transfer_holds_at_the_scale_of_each_column() {
    let delta_scale = |t: &Top| t.att[0].norm().max(t.att[1].norm());
    // The mount's leak into the indicated error: of the platform's rates, and of the Earth-rate
    // terms of its attitude.
    let leak = |t: &Top| {
        2e-16
            * (0..3)
                .map(|k| t.rate[k].norm() + EARTH_RATE_RAD_S * t.att[k].norm())
                .sum::<f64>()
    };
    let (delta_floor, indicated_floor) = (1e-10, 1e-15);
    let missing: Vec<&str> = Design::NAMES
        .iter()
        .map(|n| n.as_ref())
        .filter(|n: &&str| closed_form(n).is_none())
        .collect();
    assert!(
        missing.is_empty(),
        "design(s) without a closed form: {} (add one row to `closed_form`)",
        missing.join(", ")
    );
    for &name in Design::NAMES {
        let Form {
            top: form,
            accel_rel,
            delta_round_off,
        } = closed_form(name).expect("checked above");
        for lat_deg in [90.0, 42.4] {
            let lat = f64::to_radians(lat_deg);
            let view = view_at(name, lat_deg);
            let row = |sig: Signal| view.signals.iter().find(|(s, _)| *s == sig).unwrap().1;
            // Worst |padsim − closed|/scale of δ and of the indicated error over the entries
            // whose tolerance is mostly relative (not an allowance); largest share of its
            // tolerance any entry uses.
            let (mut worst, mut used): ([f64; 2], f64) = ([0.0; 2], 0.0);
            let mut check = |sig: Signal,
                             got: C,
                             want: C,
                             (rel, scale, allowance): (f64, f64, f64),
                             what: &str| {
                let diff = (got - want).norm();
                let is_delta = sig != Signal::IndicatedError;
                let tol = if scale > 0.0 {
                    if allowance < rel * scale {
                        let w = &mut worst[usize::from(!is_delta)];
                        *w = w.max(diff / scale);
                    }
                    rel * scale + allowance
                } else if is_delta {
                    delta_floor
                } else {
                    indicated_floor
                };
                used = used.max(diff / tol);
                assert!(
                    diff <= tol,
                    "{name}, {lat_deg}°, {what}, {sig:?}: padsim {got} vs closed {want} \
                     (tolerance {tol:.3e})"
                );
            };
            for &f in &FREQS_HZ {
                let s = C::new(0.0, 2.0 * PI * f);
                // δ's rounding reaches the reading through the gyro's rate response
                // (|H| ≤ 1.2): as a rate |s|·δ and through the Earth's rate.
                let through = 1.2 * (s.norm() + EARTH_RATE_RAD_S);
                for ch in 0..6 {
                    let src = &view.sources[ch].name;
                    let deltas = [(0, Signal::DeltaX), (1, Signal::DeltaY)];
                    let ind = Signal::IndicatedError;
                    if ch < 3 {
                        let top = form(Input::Accel(ch), s, lat);
                        let what = format!("{f} Hz, {src}");
                        let got = |sig| view.transfer(sig, ch, f).unwrap();
                        for (k, sig) in deltas {
                            let tol = (
                                accel_rel,
                                delta_scale(&top),
                                delta_round_off(Input::Accel(ch), s),
                            );
                            check(sig, got(sig), top.att[k], tol, &what);
                        }
                        let want = gyro_indicated(&top, lat, s);
                        let round_off = through * delta_round_off(Input::Accel(ch), s);
                        let tol = (accel_rel, want.norm(), leak(&top) + round_off);
                        check(ind, got(ind), want, tol, &what);
                        continue;
                    }
                    let (value, rate) = (
                        form(Input::Angle(ch - 3), s, lat),
                        form(Input::AngleRate(ch - 3), s, lat),
                    );
                    let combined = value.plus_scaled(s, rate);
                    let what = format!("{f} Hz, {src}");
                    let got = |sig| view.transfer(sig, ch, f).unwrap();
                    let terms = (0..2)
                        .map(|k| value.att[k].norm() + (s * rate.att[k]).norm())
                        .fold(delta_scale(&combined), f64::max);
                    let round_off = delta_round_off(Input::Angle(ch - 3), s)
                        + s.norm() * delta_round_off(Input::AngleRate(ch - 3), s);
                    for (k, sig) in deltas {
                        let tol = (1e-9, terms, s.norm() * 1e-10 + round_off);
                        check(sig, got(sig), combined.att[k], tol, &what);
                    }
                    let (iv, ir) = (
                        gyro_indicated(&value, lat, s),
                        gyro_indicated(&rate, lat, s),
                    );
                    let want = gyro_indicated(&combined, lat, s);
                    let tol = (
                        1e-9,
                        want.norm().max(iv.norm() + (s * ir).norm()),
                        leak(&value) + s.norm() * leak(&rate) + through * round_off,
                    );
                    check(ind, got(ind), want, tol, &what);
                    let cols = view.columns[ch];
                    for (col, top, allowance, rate_floor) in [
                        (
                            cols.value,
                            value,
                            delta_round_off(Input::Angle(ch - 3), s),
                            0.0,
                        ),
                        (
                            cols.rate.unwrap(),
                            rate,
                            delta_floor + delta_round_off(Input::AngleRate(ch - 3), s),
                            delta_floor,
                        ),
                    ] {
                        let what = format!("{f} Hz, {src} column {col}");
                        let got = |sig| frequency_response(&view.model, col, row(sig), f).unwrap();
                        for (k, sig) in deltas {
                            let tol = (1e-9, delta_scale(&top), allowance);
                            check(sig, got(sig), top.att[k], tol, &what);
                        }
                        let want = gyro_indicated(&top, lat, s);
                        let round_off = through * (allowance - rate_floor);
                        let tol = (1e-9, want.norm(), leak(&top) + round_off);
                        check(ind, got(ind), want, tol, &what);
                    }
                }
            }
            println!(
                "{name} at {lat_deg}°: worst |padsim − closed| over its scale {:.2e} (δ), {:.2e} \
                 (indicated error); largest share of a tolerance used {used:.3}",
                worst[0], worst[1]
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The independent script
// ---------------------------------------------------------------------------------------------

fn pins() -> serde_json::Value {
    serde_json::from_str(include_str!("../../tools/pins/pins.json")).unwrap()
}

fn pin(v: &serde_json::Value, path: &[&str]) -> f64 {
    let mut x = v;
    for p in path {
        x = &x[*p];
    }
    x.as_f64()
        .unwrap_or_else(|| panic!("pins.json has no number at {path:?}"))
}

#[test]
fn full_spectrum_totals_match_the_independent_script() {
    let pins = pins();
    let cases = [
        (
            paper::table_one_spec().unwrap(),
            "table_one_millideg_per_hr",
            "table_one",
            vec![
                ("gyro-drift-filter/tau_10s", "tau_10s"),
                ("gyro-drift-filter/tau_30s", "tau_30s"),
                ("gyro-drift-filter/tau_600s", "tau_600s"),
                ("gyro-drift-filter/tau_1800s", "tau_1800s"),
            ],
        ),
        (
            paper::accel::accelerometer_spec().unwrap(),
            "accelerometer_ug",
            "accelerometer",
            vec![
                ("block-average/T_5s", "T_5s"),
                ("block-average/T_50s", "T_50s"),
            ],
        ),
    ];
    for (spec, key, nyq_key, metrics) in cases {
        let nyquist = pin(&pins, &["nyquist_hz", nyq_key]);
        assert_eq!(nyquist, 0.5 / spec.run.step_s);
        let full = ground_full_spectra(&spec).unwrap();
        for (metric, pin_key) in metrics {
            let s = full.iter().find(|s| s.metric == metric).unwrap();
            let below = s.mean_square(0.0, nyquist).sqrt();
            let total = s.total_rms();
            let want_below = pin(&pins, &[key, pin_key, "below_nyquist"]);
            let want_total = pin(&pins, &[key, pin_key, "full"]);
            println!(
                "{metric}: below {nyquist} Hz padsim {below:.6} vs script {want_below:.6} \
                 ({:+.2e}); whole spectrum padsim {total:.6} vs script {want_total:.6} ({:+.2e})",
                below / want_below - 1.0,
                total / want_total - 1.0
            );
            // Below the estimator's Nyquist frequency both integrate the same smooth integrand.
            assert!(
                (below / want_below - 1.0).abs() < 1e-5,
                "{metric} below Nyquist"
            );
            // The whole spectrum, the digital filter's narrow alias peaks at multiples of the
            // step rate included (1.9 % of the τ = 10 s mean square): padsim's grid breaks at
            // each of the first eight (`procedure::drift_filter::alias_breakpoints`), the script
            // integrates every one to 1e4 Hz; the later ones hold ~3e-6 of the total.
            assert!(
                (total / want_total - 1.0).abs() < 1e-5,
                "{metric} whole spectrum"
            );
        }
    }
    // The spectra themselves: eq. 71's total and eq. 73's exact averaging errors.
    let a = padsim_spectra::reference::weinstock_accel();
    let ms = padsim_spectra::Psd::band_integral(&a, 0.0, f64::INFINITY);
    assert!(
        (ms / pin(&pins, &["eq71_total_g2"]) - 1.0).abs() < 1e-6,
        "{ms}"
    );
    for (t, k) in [(5.0, "T_5s"), (50.0, "T_50s")] {
        let e = padsim_spectra::reference::averaging_error_mean_square(&a, t)
            .unwrap()
            .sqrt()
            * 1e6;
        let want = pin(&pins, &["eq73_exact_ug", k]);
        println!("eq. 73, T = {t} s: padsim {e:.6} vs script {want:.6}");
        assert!((e / want - 1.0).abs() < 1e-5, "T {t}: {e} vs {want}");
    }
}

// ---------------------------------------------------------------------------------------------
// Standard errors against the scatter over seeds
// ---------------------------------------------------------------------------------------------

/// Seeds of the scatter test.
const SEEDS: u64 = 24;

/// The χ² quantile of `k` degrees of freedom at the standard normal quantile `z`
/// (Wilson–Hilferty: `k(1 − 2/(9k) + z√(2/(9k)))³`, within 1 % for k ≥ 10).
fn chi2_quantile(k: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}

/// `spec` run with seeds 1 … [`SEEDS`], on up to four threads.
fn reports_over_seeds(spec: &RunSpec) -> Vec<padsim_testbench::RunReport> {
    let workers = std::thread::available_parallelism()
        .map_or(2, |n| n.get())
        .min(4) as u64;
    std::thread::scope(|sc| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                let spec = spec.clone();
                sc.spawn(move || {
                    (1..=SEEDS)
                        .filter(|s| s % workers == w)
                        .map(|seed| {
                            let mut one = spec.clone();
                            one.run.seed = seed;
                            run(&one).unwrap()
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    })
}

#[test]
fn std_error_matches_the_scatter_over_seeds() {
    // The MIT platform, gyro east at 42.4° N: every gyro procedure on 1200 s after a 300-s
    // warm-up; then an accelerometer along north with a 1-µg dead zone under a 1-µg test input
    // (the threshold test), 1500 s after the same warm-up.
    let mut spec = RunSpec {
        platform: Design::named("mit-level-vial").unwrap(),
        procedure: vec![
            Procedure::GyroDriftFilter(DriftFilterParams {
                time_constants_s: vec![10.0],
            }),
            Procedure::BlockAverage(BlockAverageParams {
                averaging_times_s: vec![10.0],
            }),
            Procedure::AllanDeviation(AllanParams { taus_s: vec![10.0] }),
            Procedure::PlatformError(PlatformErrorParams {}),
        ],
        ..Default::default()
    };
    spec.run.warmup_s = 300.0;
    spec.run.duration_s = 1500.0;
    let mut threshold = RunSpec {
        procedure: vec![Procedure::AccelThreshold(ThresholdParams {})],
        instrument: toml::from_str(
            "name = \"accelerometer\"\n[params]\ninput_axis_azimuth_deg = 0.0\n\
             input_axis_elevation_deg = 0.0\napplied_input_ug = 1.0\n[params.sensor]\n\
             time_constant_s = 0.005\nthreshold_ug = 1.0\n",
        )
        .unwrap(),
        ..spec.clone()
    };
    threshold.run.step_s = 0.004;
    threshold.run.duration_s = 1800.0;
    let gyro_reports = reports_over_seeds(&spec);
    let threshold_reports = reports_over_seeds(&threshold);
    assert_eq!(gyro_reports.len() as u64, SEEDS);
    assert_eq!(threshold_reports.len() as u64, SEEDS);
    let n = SEEDS as f64;
    let k = n - 1.0;
    // Two-sided 99.8 %: z = ±3.09.
    let (lo, hi) = (chi2_quantile(k, -3.09), chi2_quantile(k, 3.09));
    for (metric, reports) in [
        ("gyro-drift-filter/tau_10s", &gyro_reports),
        ("block-average/T_10s", &gyro_reports),
        ("allan-deviation/tau_10s", &gyro_reports),
        ("platform-error/delta_x", &gyro_reports),
        ("platform-error/delta_y", &gyro_reports),
        ("accel-threshold/mean_reading", &threshold_reports),
        ("accel-threshold/input_rms", &threshold_reports),
    ] {
        let ms: Vec<_> = reports.iter().map(|r| r.metric(metric).unwrap()).collect();
        let mean = ms.iter().map(|m| m.simulated).sum::<f64>() / n;
        let s2 = ms.iter().map(|m| (m.simulated - mean).powi(2)).sum::<f64>() / k;
        let se2 = ms.iter().map(|m| m.std_error.powi(2)).sum::<f64>() / n;
        let chi2 = k * s2 / se2;
        let pred = ms[0].predicted.unwrap();
        let z_mean = (mean - pred) / (se2 / n).sqrt();
        println!(
            "{metric}: scatter over {SEEDS} seeds {:.4}, std_error {:.4} (ratio {:.3}); \
             χ²/{k} = {:.3} in [{:.3}, {:.3}]; mean {mean:.4} vs predicted {pred:.4} (z {z_mean:+.2})",
            s2.sqrt(),
            se2.sqrt(),
            (s2 / se2).sqrt(),
            chi2 / k,
            lo / k,
            hi / k
        );
        assert!(
            chi2 >= lo && chi2 <= hi,
            "{metric}: χ² = {chi2} outside [{lo}, {hi}] for {k} degrees of freedom"
        );
        assert!(z_mean.abs() < 3.3, "{metric}: mean over seeds z = {z_mean}");
    }
}
