//! padsim's side of the MIT level-vial loop in `tools/peers/run.sh`.
//!
//! `cargo run --release -p padsim-bench --example peers_mit -- DIR [N] [REPEATS]` builds the
//! `mit-level-vial` design (its defaults: τ₁ = 10 s, I/C = 3 s, K = 0.04135 1/s) with the ground
//! as exported inputs, drives it for N steps of 0.01 s (default 1e6) with the reference site's
//! tilt about north and acceleration east (padsim's synthesis, seed 1, 100 Hz) through
//! `Simulator::run_inputs` — exact ZOH and RK4 — and prints steps/s (median and best of
//! REPEATS, default 3) per method: `padsim-mit <method> <median> <best>`. It writes, for the
//! Python peers, `DIR/mit_u.f64` (per step θx (rad), a_y/g), `DIR/mit_zoh_y.f64` and
//! `DIR/mit_rk4_y.f64` (δx, rad), raw little-endian f64, and `DIR/mit.json` (the loop's
//! parameters, step and N).
//!
//! The vial about north reads `δx + a_x/g` with `a_x = −a_y` (`padsim_platforms::frame`), so on
//! one axis the loop is `τ₁v̇ = θ − φ − a_y/g − v`, `(I/C)φ̈ + φ̇ = K·v`, `δ = θ − φ`.

use std::io::Write;
use std::time::Instant;

use padsim_dynamics::{Integrator, SimOptions};
use padsim_ground::{Channel, GroundSynth, Site};
use padsim_platforms::frame::STANDARD_GRAVITY_M_S2;
use padsim_platforms::{
    ATTITUDE_OUTPUT, Design, GROUND_ACCEL_INPUT, GROUND_ATTITUDE_INPUT, GROUND_RATE_INPUT,
    GroundEntry,
};

fn write_f64(path: &std::path::Path, v: &[f64]) {
    let mut f = std::fs::File::create(path)
        .unwrap_or_else(|e| panic!("cannot create {}: {e}", path.display()));
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    f.write_all(&bytes)
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = std::path::PathBuf::from(args.get(1).map(String::as_str).unwrap_or("peers_export"));
    let n: usize = args
        .get(2)
        .map(|s| s.parse::<f64>().expect("N") as usize)
        .unwrap_or(1_000_000);
    let repeats: usize = args
        .get(3)
        .map(|s| s.parse().expect("REPEATS"))
        .unwrap_or(3);
    std::fs::create_dir_all(&dir).expect("create the export folder");
    let h = 0.01;

    // The ground: the reference site at 100 Hz (one sample per step).
    let site = Site::builtin("reference").expect("the reference site");
    let mut synth = GroundSynth::new(&site, 1.0 / h, 1).expect("synthesis");
    let mut frames = vec![0.0; 6 * n];
    synth.fill(&mut frames);
    let theta: Vec<f64> = frames
        .chunks_exact(6)
        .map(|f| f[Channel::TiltX.index()])
        .collect();
    let accel_y: Vec<f64> = frames
        .chunks_exact(6)
        .map(|f| f[Channel::AccelY.index()])
        .collect();
    drop(frames);

    let design = Design::named("mit-level-vial").expect("registered");
    let Design::MitLevelVial(p) = &design else {
        unreachable!("named mit-level-vial")
    };
    let lat = padsim_platforms::frame::NOTE_SITE_LATITUDE_DEG.to_radians();
    let pd = design
        .build(GroundEntry::Exported, lat)
        .and_then(|pb| pb.build())
        .expect("the MIT diagram");
    assert!(pd.disturbances.is_empty(), "the default vial has no noise");
    let d = &pd.diagram;

    // The exported inputs, stacked per step in definition order.
    let names: Vec<String> = d.input_names().iter().map(|s| s.to_string()).collect();
    let m: usize = names.iter().map(|x| d.input_size(x).unwrap()).sum();
    let mut u = vec![0.0; m * n];
    let mut off = 0;
    for name in &names {
        let size = d.input_size(name).unwrap();
        for k in 0..n {
            let row = &mut u[k * m + off..k * m + off + size];
            match name.as_str() {
                GROUND_ACCEL_INPUT => row[1] = accel_y[k],
                GROUND_ATTITUDE_INPUT => row[0] = theta[k],
                GROUND_RATE_INPUT => {
                    // The tilt's rate, by central differences (δ does not read it).
                    let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
                    row[0] = (theta[b] - theta[a]) / ((b - a) as f64 * h);
                }
                other => {
                    let c = pd
                        .constants
                        .iter()
                        .find(|(c, _)| c == other)
                        .unwrap_or_else(|| panic!("exported input {other}: not a constant"));
                    row.copy_from_slice(&c.1);
                }
            }
        }
        off += size;
    }
    let outs: Vec<String> = d.output_names().iter().map(|s| s.to_string()).collect();
    let p_out: usize = outs.iter().map(|x| d.output_size(x).unwrap()).sum();
    let delta_at = {
        let mut o = 0;
        for name in &outs {
            if name == ATTITUDE_OUTPUT {
                break;
            }
            o += d.output_size(name).unwrap();
        }
        o
    };
    let mut y = vec![0.0; p_out * n];
    println!("padsim-mit method steps/s(median) steps/s(best)");
    for (method, label) in [(Integrator::Zoh, "zoh"), (Integrator::Rk4, "rk4")] {
        let mut rates = Vec::new();
        for _ in 0..repeats {
            let mut sim = pd
                .simulator(SimOptions {
                    step_s: h,
                    method,
                    seed: 1,
                    t0_s: 0.0,
                })
                .expect("simulator");
            let t = Instant::now();
            sim.run_inputs(&u, &mut y).expect("run");
            rates.push(n as f64 / t.elapsed().as_secs_f64());
        }
        rates.sort_by(|a, b| a.total_cmp(b));
        println!(
            "padsim-mit {label} {:.4e} {:.4e}",
            rates[rates.len() / 2],
            rates[rates.len() - 1]
        );
        let delta: Vec<f64> = y.chunks_exact(p_out).map(|r| r[delta_at]).collect();
        write_f64(&dir.join(format!("mit_{label}_y.f64")), &delta);
    }
    let mut uv = Vec::with_capacity(2 * n);
    for k in 0..n {
        uv.push(theta[k]);
        uv.push(accel_y[k] / STANDARD_GRAVITY_M_S2);
    }
    write_f64(&dir.join("mit_u.f64"), &uv);
    let meta = format!(
        "{{\"tau1_s\": {}, \"inertia_over_damping_s\": {}, \"loop_gain_per_s\": {}, \"step_s\": {h}, \"n\": {n}}}\n",
        p.vial.time_constant_s, p.inertia_over_damping_s, p.loop_gain_per_s
    );
    std::fs::write(dir.join("mit.json"), meta).expect("write mit.json");
}
