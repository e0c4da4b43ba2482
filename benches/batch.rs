//! Batch throughput: the same batch of 8 equal runs (the MIT level-vial platform, 8 Monte-Carlo
//! seeds of 20 simulated minutes each, ground at 100 Hz, RK4 step 0.01 s, predictions
//! included) on a local pool of 1 and of 2 threads (`padsim_cli::batch::execute`, as
//! `padsim batch -j N` runs it, without writing files). Throughput is reported in runs per
//! second; the ratio of the two is the batch's parallel speed-up.
//!
//! `cargo bench --bench batch`

use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use padsim_cli::batch::{BatchProgress, PlannedRun, execute};

const SCENARIO: &str = "[run]\nduration_s = 1200.0\nwarmup_s = 600.0\n\
                        [platform]\nname = \"mit-level-vial\"\n\
                        [[procedure]]\nname = \"gyro-drift-filter\"\nparams = { time_constants_s = [10.0] }\n\
                        [[procedure]]\nname = \"platform-error\"\n\
                        [sweep]\nseeds = 8\n";

fn batch(c: &mut Criterion) {
    let origin = Path::new("bench-batch.toml");
    let expansion = padsim_scenario::expand_text(SCENARIO, origin).expect("the bench's scenario");
    let planned: Vec<PlannedRun> = expansion
        .runs
        .into_iter()
        .enumerate()
        .map(|(index, run)| PlannedRun {
            index,
            file: origin.to_path_buf(),
            scenario: expansion.name.clone(),
            spec_hash: padsim_scenario::spec_hash(&run.spec),
            run,
        })
        .collect();
    let runs: Vec<&PlannedRun> = planned.iter().collect();
    let mut g = c.benchmark_group("batch_8_runs_of_20_min");
    g.sample_size(10);
    g.measurement_time(std::time::Duration::from_secs(30));
    g.throughput(Throughput::Elements(runs.len() as u64));
    for jobs in [1, 2] {
        g.bench_function(format!("j{jobs}"), |b| {
            b.iter(|| {
                let progress = BatchProgress::new(runs.len(), 0, 0, true);
                let results = execute(&runs, jobs, &progress, None, &|_, r| r).unwrap();
                assert!(results.iter().all(Result::is_ok));
                results
            })
        });
    }
    g.finish();
}

criterion_group!(benches, batch);
criterion_main!(benches);
