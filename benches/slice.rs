//! Throughput of every registered design with every noise source on: one simulated hour after
//! the warm-up `check_before_run` demands of it (`required_warmup_s`), with the gyro under test's
//! noise terms on (ARW, bias instability, rate random walk, pickoff noise; the values of
//! `scenarios/gyro-noise.toml`) beside the design's own sensors' noise, the default drift test
//! and platform error, ground at 100 Hz, RK4 step 0.01 s (every design's default step),
//! frequency-domain prediction included. Throughput is reported in integrator steps per
//! second; simulated seconds per wall second = steps/s × 0.01.
//!
//! `cargo bench --bench slice`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use padsim_platforms::Design;
use padsim_testbench::{RunSpec, required_warmup_s, run};

fn slice(c: &mut Criterion) {
    let mut g = c.benchmark_group("slice_1h_at_100hz_all_noise");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(20));
    for &name in Design::NAMES {
        let mut spec = RunSpec {
            platform: Design::named(name).unwrap(),
            instrument: toml::from_str(
                "name = \"gyro\"\n[params.sensor]\narw_deg_per_sqrt_hr = 0.005\n\
                 bias_instability_deg_per_hr = 0.01\nrrw_deg_per_hr_per_sqrt_hr = 0.002\n\
                 pickoff_noise_rad_per_sqrt_hz = 1e-6\n",
            )
            .unwrap(),
            ..Default::default()
        };
        spec.run.warmup_s = required_warmup_s(&spec).unwrap();
        spec.run.duration_s = spec.run.warmup_s + 3600.0;
        let steps = (spec.run.duration_s / spec.run.step_s).round() as u64;
        g.throughput(Throughput::Elements(steps));
        g.bench_function(name, |b| b.iter(|| run(&spec).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, slice);
criterion_main!(benches);
