//! Same-run speed comparison helper for `tools/perf/compare.sh`.
//!
//! `cargo run --release -p padsim-dynamics --example perf_compare -- DIR [N] [REPEATS]` builds
//! the test systems for n = 4, 8, 16 (see `perf_systems.rs`), times padsim's simulation of
//! N steps (default 1e6) through `Simulator::run_inputs` for exact ZOH and for RK4 (the
//! precomputed P4 matrix path, and the generic four-stage path on 1e5 steps), prints steps/s
//! (median and best of REPEATS, default 5; a fourth argument restricts the run to one n) per
//! wall second and per second of the thread's CPU time (which a shared machine's other
//! processes do not inflate: the honest rate under load), and writes, for the C driver,
//! `DIR/n{n}_{AdT,Bd,C,D,A,B}.f64`, `DIR/u.f64` and padsim's ZOH output `DIR/n{n}_y.f64`
//! (raw little-endian f64).
//!
//! Output lines: `padsim <n> <wall median> <wall best> <method> <cpu median> <cpu best>`.

#[path = "perf_systems.rs"]
mod perf_systems;

use std::io::Write;
use std::time::Instant;

use padsim_dynamics::blocks::StateSpace;
use padsim_dynamics::{
    DiagramBuilder, Integrator, SimConfig, SimOptions, Simulator, zoh_discretize,
};

fn write_f64(path: &std::path::Path, v: &[f64]) {
    let mut f = std::fs::File::create(path)
        .unwrap_or_else(|e| panic!("cannot create {}: {e}", path.display()));
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    f.write_all(&bytes)
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

fn col_major_transpose(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    // AT row-major = column j of M contiguous = M column-major.
    m.as_slice().to_vec()
}

fn row_major(m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

/// CPU time of this thread, in seconds.
fn thread_cpu_s() -> f64 {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ThreadCPUTime);
    t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64
}

/// Median and best of a set of rates.
fn med_best(mut rates: Vec<f64>) -> (f64, f64) {
    rates.sort_by(|a, b| a.total_cmp(b));
    (rates[rates.len() / 2], *rates.last().unwrap())
}

/// Steps/s of `repeats` runs: (wall median, wall best), (CPU median, CPU best).
fn time_run(
    sim_of: &dyn Fn() -> Simulator,
    u: &[f64],
    y: &mut [f64],
    repeats: usize,
) -> ((f64, f64), (f64, f64)) {
    let (mut wall, mut cpu) = (Vec::new(), Vec::new());
    for _ in 0..repeats {
        let mut sim = sim_of();
        let (t, c) = (Instant::now(), thread_cpu_s());
        sim.run_inputs(u, y).expect("run");
        let (dt, dc) = (t.elapsed().as_secs_f64(), thread_cpu_s() - c);
        wall.push(u.len() as f64 / dt);
        cpu.push(u.len() as f64 / dc);
    }
    (med_best(wall), med_best(cpu))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = std::path::PathBuf::from(args.get(1).map(String::as_str).unwrap_or("perf_export"));
    let n_steps: usize = args
        .get(2)
        .map(|s| s.parse::<f64>().expect("N") as usize)
        .unwrap_or(1_000_000);
    let repeats: usize = args
        .get(3)
        .map(|s| s.parse().expect("REPEATS"))
        .unwrap_or(5);
    let only: Option<usize> = args.get(4).map(|s| s.parse().expect("N_STATES"));
    std::fs::create_dir_all(&dir).expect("create export dir");
    let h = 1e-3;
    let u = perf_systems::test_input(n_steps, 1);
    write_f64(&dir.join("u.f64"), &u);
    let mut y = vec![0.0; 2 * n_steps];
    println!("padsim n steps/s(median) steps/s(best) method steps/cpu-s(median) steps/cpu-s(best)");
    for n in [4usize, 8, 16] {
        if only.is_some_and(|o| o != n) {
            continue;
        }
        let (a, b, c, d) = perf_systems::test_system(n, 1);
        let (ad, bd) = zoh_discretize(&a, &b, h);
        write_f64(
            &dir.join(format!("n{n}_AdT.f64")),
            &col_major_transpose(&ad),
        );
        write_f64(&dir.join(format!("n{n}_Bd.f64")), bd.as_slice());
        write_f64(&dir.join(format!("n{n}_A_T.f64")), &col_major_transpose(&a));
        write_f64(&dir.join(format!("n{n}_B.f64")), b.as_slice());
        write_f64(&dir.join(format!("n{n}_C.f64")), &row_major(&c));
        write_f64(&dir.join(format!("n{n}_D.f64")), d.as_slice());
        let mut bld = DiagramBuilder::new();
        let s = bld.add("plant", StateSpace::new(a, b, c, d).expect("system"));
        bld.export_input("u", s, "u");
        bld.export_output("y", s, "y");
        let diagram = bld.build().expect("diagram");
        for (method, fast, label) in [
            (Integrator::Zoh, true, "zoh"),
            (Integrator::Rk4, true, "rk4-matrix"),
            (Integrator::Rk4, false, "rk4-4stage"),
        ] {
            let mk = || {
                Simulator::with_config(
                    &diagram,
                    SimOptions {
                        step_s: h,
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
            };
            let len = if fast { n_steps } else { n_steps / 10 };
            let ((med, best), (cmed, cbest)) = time_run(&mk, &u[..len], &mut y[..2 * len], repeats);
            println!("padsim {n} {med:.4e} {best:.4e} {label} {cmed:.4e} {cbest:.4e}");
            if label == "zoh" {
                write_f64(&dir.join(format!("n{n}_y.f64")), &y);
            }
        }
    }
}
