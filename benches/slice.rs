//! Throughput of the first vertical slice: one simulated hour (after a 10-minute warm-up) of
//! each registered design with the default gyro drift test and platform error, ground at 100 Hz, RK4 step 0.01 s, frequency-domain
//! prediction included. Throughput is reported in integrator steps per second; simulated
//! seconds per wall second = steps/s × 0.01.
//!
//! `cargo bench --bench slice`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use padsim_platforms::Design;
use padsim_testbench::{RunSpec, run};

fn slice(c: &mut Criterion) {
    let mut g = c.benchmark_group("slice_1h_at_100hz");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(20));
    for &name in Design::NAMES {
        let mut spec = RunSpec {
            platform: Design::named(name).unwrap(),
            ..Default::default()
        };
        spec.run.duration_s = 4200.0;
        spec.run.warmup_s = 600.0;
        let steps = (spec.run.duration_s / spec.run.step_s).round() as u64;
        g.throughput(Throughput::Elements(steps));
        g.bench_function(name, |b| b.iter(|| run(&spec).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, slice);
criterion_main!(benches);
