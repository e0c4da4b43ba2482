//! End-to-end tests of the first vertical slice: ground → platform diagram → instrument →
//! procedure → report, each against an independent reference (the linear analysis of the
//! same diagram, the note's closed forms, the frequency-domain prediction with its computed
//! statistical error); the scenario files' strict errors through the real binary; batches
//! (sweeps, resumption, shards) and run logs (a killed run's MCAP, determinism) through the
//! real binary; and the hardening corpus (bad invocations of every command, random argument
//! mixes, interrupted runs).

mod e2e {
    pub mod active_over_passive;
    pub mod all_designs;
    pub mod batch;
    pub mod broken_scenarios;
    pub mod budget;
    pub mod design_bench;
    pub mod drift_test;
    pub mod gyro_accel_servo;
    pub mod hardening;
    pub mod mcap;
    pub mod mit_response;
    pub mod nortronics_blend;
    pub mod paper;
    pub mod passive_inertia;
    pub mod pendulum_controlled;
    pub mod pins;
    pub mod pins_a;
    pub mod pins_b;
    pub mod scenarios;
    pub mod sine_response;
    pub mod sine_run;
    pub mod spec_and_determinism;
    pub mod threshold;
    pub mod walker;
}
