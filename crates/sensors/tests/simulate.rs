//! Sensors inside `padsim-dynamics` diagrams, their noise terms fed by their sources through
//! `add_noisy`: building, stepping, the sources' names and streams, determinism by block name,
//! the level vial's tilt/acceleration equivalence under the exact ZOH path, a time-domain point
//! of the corrected eq. 43, and the realised drift-table PSD.

mod common;

use common::{opts, single};
use padsim_dynamics::{Block, Diagram, DiagramBuilder, Integrator, SignalView, Simulator};
use padsim_sensors::units::{ARCSEC_RAD, DEG_PER_HR_RAD_PER_S, G_STANDARD_M_PER_S2};
use padsim_sensors::*;

#[test]
fn every_sensor_builds_and_steps_in_a_diagram() {
    let cases: Vec<(Diagram, f64)> = vec![
        (
            single(
                "gyro",
                RateIntegratingGyro::new(RateIntegratingGyroParams::default()).unwrap(),
                "indicated_rate",
            ),
            1e-3,
        ),
        (
            single(
                "vial",
                LevelVial::new(LevelVialParams::default()).unwrap(),
                "indicated_tilt",
            ),
            0.01,
        ),
        (
            single(
                "pend",
                GravityPendulum::new(GravityPendulumParams::default()).unwrap(),
                "indicated_accel",
            ),
            1e-3,
        ),
        (
            single(
                "rp",
                RestrainedPendulum::new(RestrainedPendulumParams::default()).unwrap(),
                "indicated_accel",
            ),
            1e-3,
        ),
        (
            single(
                "level",
                PendulousLevel::new(PendulousLevelParams::default()).unwrap(),
                "indicated_tilt",
            ),
            1e-3,
        ),
        (
            single(
                "dp",
                DampedPendulum::new(DampedPendulumParams::default()).unwrap(),
                "pendulum_angle",
            ),
            1e-3,
        ),
        (
            single(
                "acc",
                ForceRebalanceAccel::new(ForceRebalanceAccelParams::default()).unwrap(),
                "indicated_accel",
            ),
            1e-4,
        ),
    ];
    for (d, h) in cases {
        let mut sim = Simulator::new(&d, opts(h, Integrator::Rk4, 3)).unwrap();
        sim.run_steps(100, &mut padsim_dynamics::NoObserver)
            .unwrap();
        assert!(sim.output("y")[0].is_finite());
    }
}

/// Every gyro noise term enabled.
fn noisy_gyro() -> RateIntegratingGyroParams {
    RateIntegratingGyroParams {
        arw_deg_per_sqrt_hr: 1e-3,
        bias_instability_deg_per_hr: 1e-3,
        rrw_deg_per_hr_per_sqrt_hr: 1e-3,
        drift_psd: vec![[0.01, 1e-2], [0.1, 1e-4], [1.0, 1e-5]],
        pickoff_noise_rad_per_sqrt_hz: 1e-7,
        ..Default::default()
    }
}

#[test]
fn add_noisy_adds_one_named_source_per_term_and_none_for_a_quiet_sensor() {
    let gyro = RateIntegratingGyro::new(noisy_gyro()).unwrap();
    let terms = gyro.noise_terms();
    let bank_states = gyro.flicker_bank().len() + gyro.drift_table_bank().len();
    let mut b = DiagramBuilder::new();
    let (id, dist) = add_noisy(&mut b, "gyro", gyro);
    assert_eq!(id.index(), 0);
    let names: Vec<&str> = dist.iter().map(|d| d.name.as_str()).collect();
    let want = [
        "gyro/arw",
        "gyro/bias_instability",
        "gyro/rrw",
        "gyro/drift_psd",
        "gyro/pickoff",
    ];
    assert_eq!(names, want);
    let mut blocks = vec!["gyro"];
    blocks.extend(want);
    assert_eq!(b.block_names(), blocks);
    // The disturbances carry the terms' own processes.
    for (d, t) in dist.iter().zip(&terms) {
        let f = 0.37;
        assert_eq!(d.process.psd(f, 1e-3), t.process.psd(f, 1e-3), "{}", d.name);
        assert_eq!(d.process.unit(), t.process.unit());
    }
    // Every noise port is connected: the diagram builds with only the physical inputs exported.
    for port in ["case_rate", "specific_force", "torque_cmd"] {
        b.export_input(port, id, port);
    }
    b.export_output("y", id, "indicated_rate");
    let d = b.build().unwrap();
    assert_eq!(
        d.input_names(),
        ["case_rate", "specific_force", "torque_cmd"]
    );
    // All the discrete state is the sources': one held value each for arw, rrw and pickoff, one
    // per Gauss–Markov state of the two banks.
    assert_eq!(d.discrete_states(), 3 + bank_states);
    // A quiet sensor is added alone.
    let mut b = DiagramBuilder::new();
    let quiet = LevelVial::new(LevelVialParams::default()).unwrap();
    let (_, dist) = add_noisy(&mut b, "vial", quiet);
    assert!(dist.is_empty());
    assert_eq!(b.block_names(), ["vial"]);
}

#[test]
fn noise_depends_on_seed_and_block_name_only() {
    let p = RateIntegratingGyroParams {
        arw_deg_per_sqrt_hr: 1e-3,
        ..Default::default()
    };
    let build = |names: [&str; 2]| {
        let mut b = DiagramBuilder::new();
        for n in names {
            let (id, _) = add_noisy(&mut b, n, RateIntegratingGyro::new(p.clone()).unwrap());
            b.export_input(&format!("{n}/w"), id, "case_rate");
            b.export_input(&format!("{n}/f"), id, "specific_force");
            b.export_input(&format!("{n}/c"), id, "torque_cmd");
            b.export_output(n, id, "sensed_rate");
        }
        b.build().unwrap()
    };
    let run = |d: &Diagram, seed: u64, name: &str| {
        let mut sim = Simulator::new(d, opts(1e-3, Integrator::Rk4, seed)).unwrap();
        let mut out = vec![];
        let mut obs = |_: f64, _: u64, v: &SignalView| out.push(v.get(name).unwrap()[0]);
        sim.run_steps(500, &mut obs).unwrap();
        out
    };
    let d1 = build(["gyro_a", "gyro_b"]);
    let d2 = build(["gyro_b", "other"]);
    let a1 = run(&d1, 5, "gyro_a");
    let b1 = run(&d1, 5, "gyro_b");
    let b2 = run(&d2, 5, "gyro_b");
    assert!(
        a1.iter()
            .zip(&run(&d1, 5, "gyro_a"))
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
    assert!(
        b1.iter().zip(&b2).all(|(x, y)| x.to_bits() == y.to_bits()),
        "adding a block changed another's noise"
    );
    assert!(a1.iter().zip(&b1).any(|(x, y)| x != y));
    assert!(a1.iter().zip(&run(&d1, 6, "gyro_a")).any(|(x, y)| x != y));
}

#[test]
fn same_seed_is_bit_identical_and_streams_are_independent() {
    let gyro = RateIntegratingGyro::new(noisy_gyro()).unwrap();
    let mut b = DiagramBuilder::new();
    let (id, _) = add_noisy(&mut b, "gyro", gyro);
    for port in ["case_rate", "specific_force", "torque_cmd"] {
        b.export_input(port, id, port);
    }
    for port in ["float_angle", "indicated_rate", "sensed_rate"] {
        b.export_output(port, id, port);
    }
    let d = b.build().unwrap();
    let run = |seed: u64| {
        let mut sim = Simulator::new(&d, opts(1e-3, Integrator::Rk4, seed)).unwrap();
        let mut out = vec![];
        let mut obs = |_: f64, _: u64, v: &SignalView| {
            for k in 0..v.len() {
                out.push(v.output(k)[0]);
            }
        };
        sim.run_steps(2000, &mut obs).unwrap();
        out
    };
    let (a, b, c) = (run(7), run(7), run(8));
    assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(a.iter().zip(&c).any(|(x, y)| x != y));
    // Each term draws from its own stream: two sources of the same process under different
    // names give different, uncorrelated sequences.
    let white = padsim_dynamics::blocks::HeldWhiteNoise::new(1.0, "1").unwrap();
    let mut b = DiagramBuilder::new();
    for name in ["gyro/arw", "gyro/pickoff"] {
        let id = b.add(name, white.clone());
        b.export_output(name, id, "y");
    }
    let d = b.build().unwrap();
    let n = 20_000u64;
    let mut rec = padsim_dynamics::Recorder::new(&d, &["gyro/arw", "gyro/pickoff"], 1).unwrap();
    Simulator::new(&d, opts(1e-3, Integrator::Rk4, 7))
        .unwrap()
        .run_steps(n, &mut rec)
        .unwrap();
    let (x, y) = (rec.column(0), rec.column(1));
    let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(p, q)| p * q).sum::<f64>();
    let r = dot(&x, &y) / (dot(&x, &x) * dot(&y, &y)).sqrt();
    // The sample correlation of independent white sequences has σ = 1/√n.
    assert!(r.abs() < 4.0 / (n as f64).sqrt(), "correlation {r}");
}

#[test]
fn vial_tilt_step_equals_acceleration_step_exactly_under_zoh() {
    let d = single(
        "vial",
        LevelVial::new(LevelVialParams::default()).unwrap(),
        "indicated_tilt",
    );
    let tilt = 5.0 * ARCSEC_RAD;
    let run = |u_tilt: f64, u_acc: f64| {
        let mut sim = Simulator::new(&d, opts(0.5, Integrator::Zoh, 1)).unwrap();
        sim.set_input("tilt", &[u_tilt]).unwrap();
        sim.set_input("accel", &[u_acc]).unwrap();
        let mut out = vec![];
        let mut obs = |t: f64, _: u64, v: &SignalView| out.push((t, v.get("y").unwrap()[0]));
        sim.run_steps(120, &mut obs).unwrap();
        out
    };
    let a = run(tilt, 0.0);
    let b = run(0.0, G_STANDARD_M_PER_S2 * tilt);
    for (k, ((t, x), (_, y))) in a.iter().zip(&b).enumerate() {
        // Equal up to the rounding of the two input paths (1/τ vs g·1/(gτ)), which accumulates
        // at most ~1 ulp per step.
        let bound = (k + 2) as f64 * f64::EPSILON * tilt;
        assert!((x - y).abs() <= bound, "t {t}: {x} vs {y}");
        let exact = tilt * (1.0 - (-t / 10.0).exp());
        assert!((x - exact).abs() <= 1e-12 * tilt, "t {t}: {x} vs {exact}");
    }
    // 63.2 % at t = τ₁ = 10 s (step 20).
    assert!((a[19].1 / tilt - (1.0 - (-1.0f64).exp())).abs() < 1e-12);
}

#[test]
fn restrained_pendulum_time_domain_point_matches_eq43() {
    let p = RestrainedPendulumParams::default();
    let d = single(
        "rp",
        RestrainedPendulum::new(p.clone()).unwrap(),
        "indicated_accel",
    );
    let wn = 2.0 * std::f64::consts::PI * p.natural_freq_hz;
    let w = 0.5 * wn;
    let per = 1000u64;
    let h = 2.0 * std::f64::consts::PI / w / per as f64;
    let mut sim = Simulator::new(&d, opts(h, Integrator::Rk4, 0)).unwrap();
    let amp = 1e-4 * G_STANDARD_M_PER_S2;
    sim.set_input("tilt", &[0.0]).unwrap();
    sim.set_input("tilt_rate", &[0.0]).unwrap();
    let settle = 60 * per;
    let (mut ss, mut sc, mut n) = (0.0, 0.0, 0u64);
    for k in 0..settle + 10 * per {
        let t = k as f64 * h;
        // Inputs held over the step at the mid-point value (second-order accurate).
        sim.set_input("accel", &[amp * (w * (t + 0.5 * h)).sin()])
            .unwrap();
        let mut obs = |t1: f64, _: u64, v: &SignalView| {
            if k >= settle {
                let y = v.get("y").unwrap()[0];
                ss += y * (w * t1).sin();
                sc += y * (w * t1).cos();
                n += 1;
            }
        };
        sim.run_steps(1, &mut obs).unwrap();
    }
    let got = 2.0 * (ss * ss + sc * sc).sqrt() / n as f64 / amp;
    assert!(
        (got / 1.1094 - 1.0).abs() < 1e-3,
        "|A| at r = 0.5: {got} (corrected eq. 43: 1.1094)"
    );
}

#[test]
fn drift_table_psd_is_realised() {
    // A Figure-12-like table ((deg/hr)²/Hz): falling as f⁻² then f⁻¹.
    let table = vec![[0.01, 1e-2], [0.1, 1e-4], [1.0, 1e-5]];
    let p = RateIntegratingGyroParams {
        loop_mode: GyroLoop::OpenLoop,
        bias_instability_deg_per_hr: 0.0,
        g_sensitivity_ia_deg_per_hr_per_g: 0.0,
        g_sensitivity_sra_deg_per_hr_per_g: 0.0,
        anisoelastic_deg_per_hr_per_g2: 0.0,
        drift_psd: table.clone(),
        ..Default::default()
    };
    let gyro = RateIntegratingGyro::new(p).unwrap();
    let bank = gyro.drift_table_bank().clone();
    let terms = gyro.noise_terms();
    assert_eq!(terms.len(), 1);
    let process = terms[0].process.clone();
    // (1) The realisation's continuous PSD follows the table (fit tolerance of psdfit: 30 %, and
    // within 10 % away from the kink at 0.1 Hz).
    let table_at = |f: f64| {
        let (i, j) = if f <= 0.1 { (0, 1) } else { (1, 2) };
        let ([f0, s0], [f1, s1]) = (table[i], table[j]);
        (s0.ln() + (f / f0).ln() / (f1 / f0).ln() * (s1 / s0).ln()).exp()
    };
    for f in [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0] {
        let r = bank.psd_one_sided(f) / DEG_PER_HR_RAD_PER_S.powi(2) / table_at(f);
        assert!((r - 1.0).abs() < 0.3, "f {f}: model/table {r}");
        if !(0.05..=0.2).contains(&f) {
            assert!((r - 1.0).abs() < 0.1, "f {f}: model/table {r}");
        }
    }
    // (2) The simulated drift has the model's (discrete-time) PSD: Hann-windowed periodograms
    // averaged over K segments; each bin is χ² with 2K dof (σ = E[P_b]/√K), bins two apart are
    // nearly independent (Hann: squared correlation 1/36), so the 3-bin average's relative σ is
    // √(Σ E[P_b]²)/(Σ E[P_b]·√K) — 1/√(3K) on a flat spectrum, more where the PSD is steep
    // across the three bins (at 0.02 Hz the lowest bin carries ~3/4 of the sum).
    let h = 0.1;
    let seg = 2048usize;
    let k_seg = 200usize;
    let d = single("gyro", gyro, "sensed_rate");
    let mut sim = Simulator::new(&d, opts(h, Integrator::Rk4, 21)).unwrap();
    let mut y = Vec::with_capacity(seg * k_seg);
    let mut obs = |_: f64, _: u64, v: &SignalView| y.push(v.get("y").unwrap()[0]);
    sim.run_steps((seg * k_seg) as u64, &mut obs).unwrap();
    let win: Vec<f64> = (0..seg)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / seg as f64).cos())
        .collect();
    let u: f64 = win.iter().map(|w| w * w).sum::<f64>();
    let psd_at_bin = |bin: usize| {
        let mut acc = 0.0;
        for s in y.chunks_exact(seg) {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, (&x, &w)) in s.iter().zip(&win).enumerate() {
                let ph = 2.0 * std::f64::consts::PI * (bin * i) as f64 / seg as f64;
                re += x * w * ph.cos();
                im -= x * w * ph.sin();
            }
            acc += (re * re + im * im) * 2.0 * h / u;
        }
        acc / k_seg as f64
    };
    // Exact expectation of the windowed periodogram of the discrete model (autocovariance
    // R(m) = Σ σ²φ^|m| against the window's autocorrelation), so the window's leakage on the
    // steep parts is in the reference rather than in the tolerance.
    let cw: Vec<f64> = (0..seg)
        .map(|m| (0..seg - m).map(|i| win[i] * win[i + m]).sum())
        .collect();
    let expected_at_bin = |bin: usize| {
        let mut acc = 0.0;
        for (m, &c) in cw.iter().enumerate() {
            let r: f64 = bank
                .times_s
                .iter()
                .zip(&bank.sigmas)
                .map(|(&t, &s)| s * s * (-(m as f64) * h / t).exp())
                .sum();
            let ph = 2.0 * std::f64::consts::PI * (bin * m) as f64 / seg as f64;
            acc += if m == 0 {
                r * c
            } else {
                2.0 * r * c * ph.cos()
            };
        }
        acc * 2.0 * h / u
    };
    for f in [0.02, 0.05, 0.1, 0.3, 1.0] {
        let b0 = (f * seg as f64 * h).round() as usize;
        let bins = [b0 - 2, b0, b0 + 2];
        let est: f64 = bins.iter().map(|&b| psd_at_bin(b)).sum::<f64>() / 3.0;
        let expected = bins.map(expected_at_bin);
        let model: f64 = expected.iter().sum::<f64>() / 3.0;
        let sigma = expected.iter().map(|e| e * e).sum::<f64>().sqrt()
            / (expected.iter().sum::<f64>() * (k_seg as f64).sqrt());
        // The sampled sequence's PSD: the held process's exact PSD without the hold's sinc².
        let fc = b0 as f64 / (seg as f64 * h);
        let x = std::f64::consts::PI * fc * h;
        let centre = process.psd(fc, h) / (x.sin() / x).powi(2);
        eprintln!("f {f}: window-smoothed / AR(1) PSD {:.3}", model / centre);
        let r = est / model;
        eprintln!("f {f}: simulated/model PSD {r:.3} (σ {sigma:.3})");
        assert!((r - 1.0).abs() < 4.0 * sigma, "f {f}: simulated/model {r}");
    }
}

/// Test-only source: the case's body rates `[IA, OA, SRA]` for the eq. 21 vibration (rotation
/// vector `(A_IA, A_SRA, A_OA)` in the right-handed frame IA, SRA, OA; `ω = J_r(φ)·φ̇`), evaluated
/// at the simulator's stage times.
#[derive(Debug)]
struct ConingDriver {
    v: [f64; 6],
    w: f64,
}

impl Block for ConingDriver {
    fn input_ports(&self) -> Vec<padsim_dynamics::PortSpec> {
        vec![]
    }
    fn output_ports(&self) -> Vec<padsim_dynamics::PortSpec> {
        vec![padsim_dynamics::PortSpec::new("rate", 3, "rad/s")]
    }
    fn outputs(&self, cx: &padsim_dynamics::Ctx, y: &mut padsim_dynamics::Outputs) {
        use nalgebra::{Matrix3, Vector3};
        let [a, b, c, d, e, f] = self.v;
        let w = self.w;
        let (s, co) = (w * cx.t_s).sin_cos();
        let p = Vector3::new(c * s + f * co, a * s + d * co, b * s + e * co);
        let pd = Vector3::new(
            w * (c * co - f * s),
            w * (a * co - d * s),
            w * (b * co - e * s),
        );
        let th = p.norm();
        let k = p.cross_matrix();
        let j = Matrix3::identity() - (1.0 - th.cos()) / (th * th) * k
            + (th - th.sin()) / (th * th * th) * k * k;
        let r = j * pd;
        y.port(0).copy_from_slice(&[r[0], r[2], r[1]]);
    }
}

#[test]
fn coning_through_the_simulator_matches_eq22() {
    let (tau, hg) = (0.2, 330.0);
    let p = RateIntegratingGyroParams {
        loop_mode: GyroLoop::OpenLoop,
        bias_instability_deg_per_hr: 0.0,
        g_sensitivity_ia_deg_per_hr_per_g: 0.0,
        g_sensitivity_sra_deg_per_hr_per_g: 0.0,
        anisoelastic_deg_per_hr_per_g2: 0.0,
        ..Default::default()
    };
    let eps = 1e-7; // h·ε ≪ 1e-3: see the unit test of the same name in gyro.rs
    let v = [
        0.9 * eps,
        -0.4 * eps,
        0.3 * eps,
        0.5 * eps,
        0.8 * eps,
        -0.2 * eps,
    ];
    let f_hz = 1.0;
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let mut b = DiagramBuilder::new();
    let drv = b.add("drive", ConingDriver { v, w });
    let (g, _) = add_noisy(&mut b, "gyro", RateIntegratingGyro::new(p).unwrap());
    b.connect(drv, "rate", g, "case_rate");
    b.export_input("f", g, "specific_force");
    b.export_input("cmd", g, "torque_cmd");
    b.export_output("rate", g, "sensed_rate");
    let d = b.build().unwrap();
    let per = 1000u64;
    let mut sim = Simulator::new(&d, opts(1.0 / (f_hz * per as f64), Integrator::Rk4, 0)).unwrap();
    let settle = 6 * per;
    let (mut sum, mut n) = (0.0, 0u64);
    let mut obs = |_: f64, k: u64, view: &SignalView| {
        if k > settle {
            sum += view.get("rate").unwrap()[0];
            n += 1;
        }
    };
    sim.run_steps(settle + 20 * per, &mut obs).unwrap();
    let got = sum / n as f64;
    let [a, b, c, d, e, f] = v;
    let den = 2.0 * (1.0 + tau * tau * w * w);
    let want = (a * (e + f * hg) - d * (b + c * hg)) * w / den
        - tau * (a * (b + c * hg) + d * (e + f * hg)) * w * w / den;
    eprintln!("coning via simulator: simulated/eq. 22 = {:.6}", got / want);
    assert!(
        (got / want - 1.0).abs() < 1e-3,
        "simulated {got:e}, eq. 22 {want:e}"
    );
}

#[test]
fn parameters_load_from_toml_strictly() {
    #[derive(serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Scenario {
        gyro: RateIntegratingGyroParams,
        vial: LevelVialParams,
        accel: ForceRebalanceAccelParams,
    }
    let text = r#"
        [gyro]
        time_constant_s = 0.7
        loop_mode = "open-loop"
        arw_deg_per_sqrt_hr = 1e-4
        drift_psd = [[0.01, 1e-2], [0.1, 1e-4], [1.0, 1e-5]]
        [vial]
        resolution_arcsec = 0.1
        [accel]
        threshold_ug = 1.0
    "#;
    let s: Scenario = toml::from_str(text).unwrap();
    assert_eq!(s.gyro.time_constant_s, 0.7);
    assert_eq!(s.gyro.gain, 330.0);
    assert_eq!(s.vial.time_constant_s, 10.0);
    RateIntegratingGyro::new(s.gyro).unwrap();
    LevelVial::new(s.vial).unwrap();
    ForceRebalanceAccel::new(s.accel).unwrap();
    let bad = "[gyro]\ntime_constant = 0.7\n[vial]\n[accel]\n";
    let err = toml::from_str::<Scenario>(bad).err().unwrap().to_string();
    assert!(err.contains("time_constant"), "{err}");
    // Defaults written back out survive a round trip.
    let out = toml::to_string(&RateIntegratingGyroParams::default()).unwrap();
    let back: RateIntegratingGyroParams = toml::from_str(&out).unwrap();
    assert_eq!(back, RateIntegratingGyroParams::default());
}

#[test]
fn gravity_pendulum_time_domain_points_match_eq38() {
    use padsim_dynamics::blocks::{Constant, Sine};
    let p = GravityPendulumParams::default();
    let wn = 2.0 * std::f64::consts::PI * p.natural_freq_hz;
    for r in [0.5, 2.0] {
        let w = r * wn;
        let f_hz = w / (2.0 * std::f64::consts::PI);
        let amp = 1e-5;
        let mut b = DiagramBuilder::new();
        let tilt = b.add("tilt", Sine::new(amp, f_hz, 0.0).unwrap());
        let rate = b.add(
            "rate",
            Sine::new(amp * w, f_hz, std::f64::consts::FRAC_PI_2).unwrap(),
        );
        let acc = b.add("acc", Constant::new(0.0).unwrap());
        let (pend, _) = add_noisy(&mut b, "pend", GravityPendulum::new(p.clone()).unwrap());
        b.connect(tilt, "y", pend, "tilt");
        b.connect(rate, "y", pend, "tilt_rate");
        b.connect(acc, "y", pend, "accel");
        b.export_output("a", pend, "indicated_accel");
        let d = b.build().unwrap();
        let per = 1000u64;
        let h = 1.0 / (f_hz * per as f64);
        let mut sim = Simulator::new(&d, opts(h, Integrator::Rk4, 0)).unwrap();
        let settle = (3.0 / (p.damping_ratio * wn) * 20.0 / (h * per as f64)).ceil() as u64 * per;
        let (mut ss, mut sc, mut n) = (0.0, 0.0, 0u64);
        let mut obs = |t: f64, k: u64, v: &SignalView| {
            if k > settle {
                let y = v.get("a").unwrap()[0];
                ss += y * (w * t).sin();
                sc += y * (w * t).cos();
                n += 1;
            }
        };
        sim.run_steps(settle + 10 * per, &mut obs).unwrap();
        let got = 2.0 * (ss * ss + sc * sc).sqrt() / n as f64 / (amp * G_STANDARD_M_PER_S2);
        let want = (1.0 - r * r).abs()
            / ((1.0 - r * r).powi(2) + 4.0 * p.damping_ratio.powi(2) * r * r).sqrt();
        assert!(
            (got / want - 1.0).abs() < 1e-3,
            "r {r}: {got} vs eq. 38 {want}"
        );
    }
}
