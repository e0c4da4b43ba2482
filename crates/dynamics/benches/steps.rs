//! Steps per second of linear diagrams of 4, 8 and 16 states (1 input, 2 outputs, dense A;
//! the systems of `examples/perf_systems.rs`, like the shared baseline
//! `../shared/perf/peers.py`), for:
//! - `zoh/inputs`: exact ZOH through `Simulator::run_inputs` (the `lsim` convention, the same
//!   work as the C reference kernel of `tools/perf/limit.c`);
//! - `rk4-matrix/inputs`: RK4 as the precomputed `P4` matrix, same loop;
//! - `zoh/steps`, `rk4-matrix/steps`: `run_steps` with a no-op observer (per-step outputs);
//! - `rk4-4stage/steps`: the generic four-stage RK4 evaluating every block.
//!
//! `cargo bench -p padsim-dynamics --bench steps`. Throughput is reported in steps ("elements").

#[path = "../examples/perf_systems.rs"]
mod perf_systems;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use padsim_dynamics::blocks::StateSpace;
use padsim_dynamics::{
    Diagram, DiagramBuilder, Integrator, NoObserver, SimConfig, SimOptions, Simulator,
};

const H: f64 = 1e-3;

fn diagram(n: usize) -> Diagram {
    let (a, b, c, d) = perf_systems::test_system(n, 1);
    let mut bld = DiagramBuilder::new();
    let s = bld.add("plant", StateSpace::new(a, b, c, d).expect("system"));
    bld.export_input("u", s, "u");
    bld.export_output("y", s, "y");
    bld.build().expect("diagram")
}

fn sim(d: &Diagram, method: Integrator, fast: bool) -> Simulator {
    Simulator::with_config(
        d,
        SimOptions {
            step_s: H,
            method,
            seed: 0,
            t0_s: 0.0,
        },
        SimConfig {
            check_step: true,
            linear_fast_path: fast,
        },
    )
    .expect("simulator")
}

fn bench_steps(c: &mut Criterion) {
    let steps = 100_000usize;
    let u = perf_systems::test_input(steps, 1);
    let mut y = vec![0.0; 2 * steps];
    let mut g = c.benchmark_group("linear");
    g.sample_size(20);
    for n in [4usize, 8, 16] {
        let d = diagram(n);
        g.throughput(Throughput::Elements(steps as u64));
        for (label, method) in [
            ("zoh/inputs", Integrator::Zoh),
            ("rk4-matrix/inputs", Integrator::Rk4),
        ] {
            g.bench_with_input(BenchmarkId::new(label, n), &n, |bch, _| {
                bch.iter(|| {
                    let mut s = sim(&d, method, true);
                    s.run_inputs(&u, &mut y).expect("run");
                    y[2 * steps - 1]
                })
            });
        }
        for (label, method) in [
            ("zoh/steps", Integrator::Zoh),
            ("rk4-matrix/steps", Integrator::Rk4),
        ] {
            g.bench_with_input(BenchmarkId::new(label, n), &n, |bch, _| {
                bch.iter(|| {
                    let mut s = sim(&d, method, true);
                    s.set_input("u", &[1.0]).expect("input");
                    s.run_steps(steps as u64, &mut NoObserver).expect("run");
                    s.output("y")[0]
                })
            });
        }
        let gen_steps = steps / 10;
        g.throughput(Throughput::Elements(gen_steps as u64));
        g.bench_with_input(BenchmarkId::new("rk4-4stage/steps", n), &n, |bch, _| {
            bch.iter(|| {
                let mut s = sim(&d, Integrator::Rk4, false);
                s.set_input("u", &[1.0]).expect("input");
                s.run_steps(gen_steps as u64, &mut NoObserver).expect("run");
                s.output("y")[0]
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_steps);
criterion_main!(benches);
