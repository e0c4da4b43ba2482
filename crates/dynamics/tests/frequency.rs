//! Time domain against frequency domain: sine steady states against H(jω), noise rms against
//! the PSD integral, exact ZOH against a closed form, poles and stability, step limits.

use nalgebra::DMatrix;
use padsim_dynamics::analysis::{max_stable_step, rk4_stability_radius};
use padsim_dynamics::blocks::{
    Constant, FirstOrderLag, Gain, LeadLag, SecondOrder, Sine, StateSpace, Sum, TransferFunction,
    WhiteNoise,
};
use padsim_dynamics::{
    Block, Complex, Diagram, DiagramBuilder, DynamicsError, Integrator, LinearModel,
    OperatingPoint, Recorder, SimConfig, SimOptions, Simulator, frequency_response, is_stable,
    linearize, mean_square_through, poles, polynomial_roots, white_noise_variance,
};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Three test diagrams; the reference enters at `sum.u0` (or the plant's input) from `src`
/// if given, else from the exported input `r`. Output `y`.
fn diagram(which: usize, src: Option<Box<dyn Block>>) -> Diagram {
    let mut b = DiagramBuilder::new();
    let entry = match which {
        0 => {
            let s = b.add("plant", SecondOrder::new(TWO_PI * 1.0, 0.3, 2.0).unwrap());
            b.export_output("y", s, "y");
            (s, "u")
        }
        1 => {
            // Lead-compensated position loop around 1/(s(s+1)).
            let sum = b.add("sum", Sum::signs("+-").unwrap());
            let lead = b.add("lead", LeadLag::new(4.0, 0.5, 0.05).unwrap());
            let plant = b.add(
                "plant",
                TransferFunction::new(&[1.0], &[1.0, 1.0, 0.0]).unwrap(),
            );
            b.connect(sum, "y", lead, "u")
                .connect(lead, "y", plant, "u")
                .connect(plant, "y", sum, "u1");
            b.export_output("y", plant, "y");
            (sum, "u0")
        }
        _ => {
            // Third-order plant, gain, lag in the feedback path, a biproper output filter.
            let sum = b.add("sum", Sum::signs("+-").unwrap());
            let k = b.add("k", Gain::new(1.5).unwrap());
            let plant = b.add(
                "plant",
                TransferFunction::new(&[2.0, 1.0], &[1.0, 2.0, 3.0, 1.0]).unwrap(),
            );
            let sensor = b.add("sensor", FirstOrderLag::new(0.2, 1.0).unwrap());
            let out = b.add(
                "out",
                TransferFunction::new(&[1.0, 0.5], &[1.0, 5.0]).unwrap(),
            );
            b.connect(sum, "y", k, "u")
                .connect(k, "y", plant, "u")
                .connect(plant, "y", sensor, "u");
            b.connect(sensor, "y", sum, "u1")
                .connect(plant, "y", out, "u");
            b.export_output("y", out, "y");
            (sum, "u0")
        }
    };
    match src {
        Some(blk) => {
            let s = b.add_boxed("src", blk);
            b.connect(s, "y", entry.0, entry.1);
        }
        None => {
            b.export_input("r", entry.0, entry.1);
        }
    }
    b.build().unwrap()
}

/// Least-squares fit y ≈ a sin ωt + b cos ωt + c; returns (amplitude, phase).
fn fit_sine(t: &[f64], y: &[f64], w: f64) -> (f64, f64) {
    let mut m = DMatrix::<f64>::zeros(3, 3);
    let mut r = nalgebra::DVector::<f64>::zeros(3);
    for (&ti, &yi) in t.iter().zip(y) {
        let g = [(w * ti).sin(), (w * ti).cos(), 1.0];
        for i in 0..3 {
            r[i] += g[i] * yi;
            for j in 0..3 {
                m[(i, j)] += g[i] * g[j];
            }
        }
    }
    let x = m.lu().solve(&r).unwrap();
    ((x[0] * x[0] + x[1] * x[1]).sqrt(), x[1].atan2(x[0]))
}

fn wrap(p: f64) -> f64 {
    (p + std::f64::consts::PI).rem_euclid(TWO_PI) - std::f64::consts::PI
}

#[test]
fn sine_steady_state_matches_frequency_response() {
    for which in 0..3 {
        let lin = linearize(&diagram(which, None), &OperatingPoint::default()).unwrap();
        assert!(is_stable(&lin).unwrap(), "diagram {which} must be stable");
        for (f, fast) in [(0.2, true), (1.0, true), (3.0, false)] {
            let d = diagram(which, Some(Box::new(Sine::new(1.0, f, 0.0).unwrap())));
            let h = 1e-3;
            let cfg = SimConfig {
                check_step: true,
                linear_fast_path: fast,
            };
            let mut sim = Simulator::with_config(
                &d,
                SimOptions {
                    step_s: h,
                    ..Default::default()
                },
                cfg,
            )
            .unwrap();
            assert_eq!(sim.uses_linear_fast_path(), fast);
            let settle = 40.0;
            sim.run_until(settle, &mut padsim_dynamics::NoObserver)
                .unwrap();
            let periods = (10.0 * f).ceil().max(2.0);
            let steps = (periods / f / h).round() as u64;
            let mut rec = Recorder::new(&d, &["y"], 1).unwrap();
            sim.run_steps(steps, &mut rec).unwrap();
            let (amp, ph) = fit_sine(&rec.t_s, &rec.column(0), TWO_PI * f);
            let hj = frequency_response(&lin, 0, 0, f).unwrap();
            eprintln!(
                "diagram {which} {f} Hz: |y|/|H| - 1 = {:+.2e}, phase err {:+.2e}",
                amp / hj.norm() - 1.0,
                wrap(ph - hj.arg())
            );
            assert!(
                (amp / hj.norm() - 1.0).abs() < 1e-3,
                "diagram {which} at {f} Hz: amplitude {amp} vs |H| {}",
                hj.norm()
            );
            assert!(
                wrap(ph - hj.arg()).abs() < 1e-3,
                "diagram {which} at {f} Hz: phase {ph} vs arg H {}",
                hj.arg()
            );
        }
    }
}

#[test]
fn closed_loop_response_poles_and_stability() {
    // r → sum(+−) → gain K → lag τ → y, unity feedback: pole −(1+K)/τ, H = K/(τs + 1 + K).
    let build = |sign: &str| {
        let mut b = DiagramBuilder::new();
        let s = b.add("sum", Sum::signs(sign).unwrap());
        let k = b.add("k", Gain::new(3.0).unwrap());
        let l = b.add("lag", FirstOrderLag::new(2.0, 1.0).unwrap());
        b.connect(s, "y", k, "u")
            .connect(k, "y", l, "u")
            .connect(l, "y", s, "u1");
        b.export_input("r", s, "u0");
        b.export_output("y", l, "y");
        b.export_output("e", s, "y");
        b.build().unwrap()
    };
    let d = build("+-");
    let m = linearize(&d, &OperatingPoint::default()).unwrap();
    let p = poles(&m).unwrap();
    assert_eq!(p.len(), 1);
    assert!((p[0].re + 2.0).abs() < 1e-12 && p[0].im.abs() < 1e-15);
    assert!(is_stable(&m).unwrap());
    let (yi, ei) = (d.output_offset("y").unwrap(), d.output_offset("e").unwrap());
    for f in [0.0, 0.05, 0.7, 10.0] {
        let s = Complex::new(0.0, TWO_PI * f);
        let hy = frequency_response(&m, 0, yi, f).unwrap();
        let want = Complex::new(3.0, 0.0) / (s * 2.0 + 4.0);
        assert!((hy - want).norm() < 1e-13, "{hy} vs {want}");
        let he = frequency_response(&m, 0, ei, f).unwrap();
        let want_e = (s * 2.0 + 1.0) / (s * 2.0 + 4.0);
        assert!((he - want_e).norm() < 1e-13);
    }
    let mp = linearize(&build("++"), &OperatingPoint::default()).unwrap();
    assert!((poles(&mp).unwrap()[0].re - 1.0).abs() < 1e-12);
    assert!(!is_stable(&mp).unwrap());
    assert!(matches!(
        frequency_response(&m, 1, 0, 1.0),
        Err(DynamicsError::InvalidOption { .. })
    ));
}

#[test]
fn polynomial_roots_are_the_known_roots_and_bad_polynomials_are_refused() {
    // 2(s + 1)(s − 3)(s² + 2s + 5) = 2s⁴ − 4s² − 32s − 30: roots −1, 3, −1 ± 2j.
    let r = polynomial_roots(&[2.0, 0.0, -4.0, -32.0, -30.0]).unwrap();
    let want = [
        Complex::new(-1.0, -2.0),
        Complex::new(-1.0, 0.0),
        Complex::new(-1.0, 2.0),
        Complex::new(3.0, 0.0),
    ];
    assert_eq!(r.len(), 4);
    for w in &want {
        let nearest = r
            .iter()
            .map(|z| (z - w).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-9, "{w} not among {r:?}");
    }
    assert!(polynomial_roots(&[4.0]).unwrap().is_empty());
    for bad in [&[][..], &[0.0, 1.0], &[1.0, f64::NAN]] {
        assert!(matches!(
            polynomial_roots(bad),
            Err(DynamicsError::Numerical { .. })
        ));
    }
}

fn sinc2(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { (x.sin() / x).powi(2) }
}

#[test]
fn psd_integral_resolves_a_sharp_resonance() {
    // β = 1e-3 at 5 Hz: the peak is 0.01 Hz wide. Lyapunov, closed form and PSD integral agree.
    let mut b = DiagramBuilder::new();
    let s = b.add("res", SecondOrder::new(TWO_PI * 5.0, 1e-3, 1.0).unwrap());
    b.export_input("u", s, "u");
    b.export_output("y", s, "y");
    let m = linearize(&b.build().unwrap(), &OperatingPoint::default()).unwrap();
    let s0 = 1.0;
    let lyap = white_noise_variance(&m, 0, 0, s0).unwrap();
    // Closed form for ÿ + 2βωn ẏ + ωn² y = ωn² w, two-sided intensity S0/2: var = ωn S0 / (8β).
    let closed = TWO_PI * 5.0 * s0 / (8.0 * 1e-3);
    assert!((lyap / closed - 1.0).abs() < 1e-9, "{lyap} vs {closed}");
    let freq = mean_square_through(&m, 0, 0, &|_f| s0, 1e-6, 1e4).unwrap();
    assert!((freq / lyap - 1.0).abs() < 1e-7, "{freq} vs {lyap}");
}

#[test]
fn psd_integral_matches_lyapunov_for_white_input() {
    for which in 0..3 {
        let m = linearize(&diagram(which, None), &OperatingPoint::default()).unwrap();
        if m.d[(0, 0)] != 0.0 {
            assert!(white_noise_variance(&m, 0, 0, 1.0).is_err());
            continue;
        }
        let s0 = 2.5e-3;
        let lyap = white_noise_variance(&m, 0, 0, s0).unwrap();
        let freq = mean_square_through(&m, 0, 0, &|_f| s0, 1e-9, 1e5).unwrap();
        assert!(
            (freq / lyap - 1.0).abs() < 1e-7,
            "diagram {which}: {freq} vs {lyap}"
        );
    }
}

/// Simulated mean square of a noise-driven output against ∫|H|² S_in df, with the tolerance from
/// the estimator's variance: Var(mean of y²) ≈ (1/T) ∫₀^∞ S_y(f)² df (Gaussian y, T ≫ correlation time).
fn noise_case(m: &LinearModel, d: &Diagram, s0: f64, h: f64, t_run: f64, seed: u64) {
    let s_in = |f: f64| s0 * sinc2(std::f64::consts::PI * f * h); // held white noise
    let (f1, f2) = (1e-6, 50.0 / h);
    let ms = mean_square_through(m, 0, 0, &s_in, f1, f2).unwrap();
    let s_y2 = |f: f64| {
        let hh = frequency_response(m, 0, 0, f).unwrap().norm_sqr();
        s_in(f) * s_in(f) * hh
    };
    // ∫ S_y² = ∫ |H|⁴ S_in² df = ∫ |H|² (|H|² S_in²) df.
    let int_sy2 = mean_square_through(m, 0, 0, &s_y2, f1, f2).unwrap();
    let settle = 20.0;
    let mut sim = Simulator::new(
        d,
        SimOptions {
            step_s: h,
            seed,
            ..Default::default()
        },
    )
    .unwrap();
    sim.run_until(settle, &mut padsim_dynamics::NoObserver)
        .unwrap();
    let (mut acc, mut n) = (0.0, 0u64);
    let mut obs = |_t: f64, _k: u64, v: &padsim_dynamics::SignalView| {
        let y = v.output(0)[0];
        acc += y * y;
        n += 1;
    };
    sim.run_steps((t_run / h).round() as u64, &mut obs).unwrap();
    let sim_ms = acc / n as f64;
    let se = (int_sy2 / t_run).sqrt();
    eprintln!(
        "noise: simulated {sim_ms:.6e}, predicted {ms:.6e}, σ {se:.3e} ({:+.2}σ)",
        (sim_ms - ms) / se
    );
    assert!(
        (sim_ms - ms).abs() < 4.0 * se,
        "simulated {sim_ms} vs predicted {ms} (σ = {se}, {:.2}σ)",
        (sim_ms - ms) / se
    );
    // The test has teeth: the standard error is a few per cent of the value.
    assert!(se / ms < 0.1, "relative standard error {}", se / ms);
}

#[test]
fn noise_rms_matches_frequency_domain_within_statistical_error() {
    let s0 = 1e-4;
    for which in [0, 1] {
        let m = linearize(&diagram(which, None), &OperatingPoint::default()).unwrap();
        let d = diagram(which, Some(Box::new(WhiteNoise::new(s0, 1).unwrap())));
        noise_case(&m, &d, s0, 1e-3, 300.0, 5);
    }
}

#[test]
fn zoh_matches_driven_mass_spring_damper_exactly() {
    let (mass, c, k, force) = (2.0, 0.8, 50.0, 3.0);
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -k / mass, -c / mass]);
    let bm = DMatrix::from_row_slice(2, 1, &[0.0, 1.0 / mass]);
    let ss = StateSpace::new(
        a,
        bm,
        DMatrix::from_row_slice(1, 2, &[1.0, 0.0]),
        DMatrix::zeros(1, 1),
    )
    .unwrap();
    let w = (k / mass).sqrt();
    let z = c / (2.0 * (k * mass).sqrt());
    let wd = w * (1.0 - z * z).sqrt();
    let exact = |t: f64| {
        force / k * (1.0 - (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin()))
    };
    for via_constant in [true, false] {
        let mut b = DiagramBuilder::new();
        let s = b.add("msd", ss.clone());
        if via_constant {
            let f = b.add("force", Constant::new(force).unwrap());
            b.connect(f, "y", s, "u");
        } else {
            b.export_input("force", s, "u");
        }
        b.export_output("x", s, "y");
        let d = b.build().unwrap();
        // A coarse step (ωh = 0.25): exact ZOH does not care.
        let mut sim = Simulator::new(
            &d,
            SimOptions {
                step_s: 0.05,
                method: Integrator::Zoh,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(sim.uses_linear_fast_path());
        if !via_constant {
            sim.set_input("force", &[force]).unwrap();
        }
        let mut worst: f64 = 0.0;
        let mut obs = |t: f64, _k: u64, v: &padsim_dynamics::SignalView| {
            worst = worst.max((v.output(0)[0] - exact(t)).abs());
        };
        sim.run_steps(400, &mut obs).unwrap();
        assert!(worst < 1e-10 * force / k, "worst error {worst:e}");
    }
}

#[test]
fn rk4_stability_boundary_and_complex_mode_step_limit() {
    assert!((rk4_stability_radius(std::f64::consts::PI) - 2.785_293_563_405_282).abs() < 1e-9);
    assert!(
        (rk4_stability_radius(std::f64::consts::FRAC_PI_2) - 2.0 * std::f64::consts::SQRT_2).abs()
            < 1e-9
    );
    // On the boundary |R| = 1, just inside < 1.
    for th in [1.8, 2.2, 2.6, 3.0] {
        let r = rk4_stability_radius(th);
        let z = Complex::new(th.cos(), th.sin()) * r;
        let rz = padsim_dynamics::analysis::rk4_stability_function(z).norm();
        assert!((rz - 1.0).abs() < 1e-9, "θ = {th}: |R| = {rz}");
    }
    // A lightly damped oscillator at 10 rad/s: the limit follows the eigenvalue's direction.
    let (w, zeta) = (10.0f64, 0.05f64);
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * zeta * w]);
    let ss = StateSpace::new(
        a,
        DMatrix::zeros(2, 0),
        DMatrix::identity(2, 2),
        DMatrix::zeros(2, 0),
    )
    .unwrap();
    let mut b = DiagramBuilder::new();
    b.add("osc", ss);
    let d = b.build().unwrap();
    // Undamped: RK4 is stable up to 2√2/ω; forward Euler at no step (|1 + jωh| > 1).
    let undamped = Complex::new(0.0, w);
    let h_rk4 = max_stable_step(Integrator::Rk4, undamped).unwrap();
    assert!((h_rk4 - 2.0 * 2f64.sqrt() / w).abs() < 1e-15, "{h_rk4}");
    assert_eq!(max_stable_step(Integrator::Euler, undamped), Some(0.0));
    assert_eq!(
        max_stable_step(Integrator::Euler, Complex::new(0.0, 0.0)),
        None
    );
    assert_eq!(
        max_stable_step(Integrator::Euler, Complex::new(2.0, 0.0)),
        None
    );
    let undamped_osc = || {
        let mut b = DiagramBuilder::new();
        let ss = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, 0.0]),
            DMatrix::zeros(2, 0),
            DMatrix::identity(2, 2),
            DMatrix::zeros(2, 0),
        )
        .unwrap();
        b.add("osc", ss);
        b.build().unwrap()
    };
    let euler = SimOptions {
        step_s: 1e-4,
        method: Integrator::Euler,
        ..Default::default()
    };
    match Simulator::new(&undamped_osc(), euler).unwrap_err() {
        DynamicsError::StepTooLarge { max_step_s, .. } => assert_eq!(max_step_s, 0.0),
        other => panic!("{other}"),
    }
    let lam = Complex::new(-zeta * w, w * (1.0 - zeta * zeta).sqrt());
    let hmax = max_stable_step(Integrator::Rk4, lam).unwrap();
    assert!(hmax > 0.28 && hmax < 0.30, "{hmax}");
    let e = Simulator::new(
        &d,
        SimOptions {
            step_s: hmax * 1.01,
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains(&format!("{hmax:e}")), "{e}");
    assert!(
        Simulator::new(
            &d,
            SimOptions {
                step_s: hmax * 0.99,
                ..Default::default()
            }
        )
        .is_ok()
    );
    // And the limit is real: just above it the free response grows, just below it decays.
    for (fac, grows) in [(1.02, true), (0.98, false)] {
        let cfg = SimConfig {
            check_step: false,
            linear_fast_path: true,
        };
        let mut b = DiagramBuilder::new();
        let ss = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * zeta * w]),
            DMatrix::zeros(2, 0),
            DMatrix::identity(2, 2),
            DMatrix::zeros(2, 0),
        )
        .unwrap()
        .with_initial_state(&[1.0, 0.0])
        .unwrap();
        let o = b.add("osc", ss);
        b.export_output("x", o, "y");
        let d = b.build().unwrap();
        let mut sim = Simulator::with_config(
            &d,
            SimOptions {
                step_s: hmax * fac,
                ..Default::default()
            },
            cfg,
        )
        .unwrap();
        sim.run_steps(2_000, &mut padsim_dynamics::NoObserver)
            .unwrap();
        let x = sim.output("x")[0].abs();
        assert_eq!(x > 1.0, grows, "factor {fac}: |x| = {x}");
    }
}
