//! Simulation throughput (steps/s) of a one-sensor diagram under RK4, for each sensor: the cost of
//! the block's four derivative evaluations and outputs per step, of its noise sources (one block
//! per enabled term, added by `add_noisy`), plus the simulator's overhead.
#![allow(missing_docs)]

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use padsim_dynamics::{DiagramBuilder, Integrator, NoObserver, SimOptions, Simulator};
use padsim_sensors::*;

fn sim_of<S: NoisySensor + 'static>(sensor: S, out: &str, step_s: f64) -> Simulator {
    let terms: Vec<&str> = sensor.noise_terms().iter().map(|t| t.term).collect();
    let ports = sensor.input_ports();
    let mut b = DiagramBuilder::new();
    let (id, _) = add_noisy(&mut b, "sensor", sensor);
    for p in ports.iter().filter(|p| !terms.contains(&p.name.as_str())) {
        b.export_input(&p.name, id, &p.name);
    }
    b.export_output("y", id, out);
    let d = b.build().expect("diagram");
    Simulator::new(
        &d,
        SimOptions {
            step_s,
            method: Integrator::Rk4,
            seed: 1,
            t0_s: 0.0,
        },
    )
    .expect("simulator")
}

fn bench(c: &mut Criterion) {
    let steps = 10_000u64;
    let mut g = c.benchmark_group("sensor_step_rk4");
    g.throughput(Throughput::Elements(steps));
    let noisy = RateIntegratingGyroParams {
        arw_deg_per_sqrt_hr: 1e-3,
        rrw_deg_per_hr_per_sqrt_hr: 1e-3,
        pickoff_noise_rad_per_sqrt_hz: 1e-8,
        ..Default::default()
    };
    let quiet = RateIntegratingGyroParams {
        bias_instability_deg_per_hr: 0.0,
        ..Default::default()
    };
    let cases: Vec<(&str, Simulator)> = vec![
        (
            "gyro_default_21_flicker_states",
            sim_of(
                RateIntegratingGyro::new(RateIntegratingGyroParams::default()).unwrap(),
                "indicated_rate",
                1e-3,
            ),
        ),
        (
            "gyro_all_noise",
            sim_of(
                RateIntegratingGyro::new(noisy).unwrap(),
                "indicated_rate",
                1e-3,
            ),
        ),
        (
            "gyro_noise_free",
            sim_of(
                RateIntegratingGyro::new(quiet).unwrap(),
                "indicated_rate",
                1e-3,
            ),
        ),
        (
            "level_vial",
            sim_of(
                LevelVial::new(LevelVialParams {
                    noise_arcsec_per_sqrt_hz: 0.01,
                    ..Default::default()
                })
                .unwrap(),
                "indicated_tilt",
                1e-2,
            ),
        ),
        (
            "restrained_pendulum",
            sim_of(
                RestrainedPendulum::new(RestrainedPendulumParams::default()).unwrap(),
                "indicated_accel",
                1e-3,
            ),
        ),
        (
            "force_rebalance_accel",
            sim_of(
                ForceRebalanceAccel::new(ForceRebalanceAccelParams {
                    vrw_ug_per_sqrt_hz: 1.0,
                    bias_instability_ug: 1.0,
                    threshold_ug: 1.0,
                    ..Default::default()
                })
                .unwrap(),
                "indicated_accel",
                1e-4,
            ),
        ),
    ];
    for (name, mut sim) in cases {
        g.bench_function(name, |b| {
            b.iter(|| sim.run_steps(steps, &mut NoObserver).expect("run"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
