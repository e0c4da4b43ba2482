//! End-to-end tests of the first vertical slice: ground → platform diagram → instrument →
//! procedure → report, each against an independent reference (the linear analysis of the
//! same diagram, the note's closed forms, the frequency-domain prediction with its computed
//! statistical error); the scenario files' strict errors through the real binary; and batches
//! (sweeps, resumption, shards) and run logs (a killed run's MCAP, determinism) through the
//! real binary.

mod e2e {
    pub mod active_over_passive;
    pub mod batch;
    pub mod broken_scenarios;
    pub mod budget;
    pub mod drift_test;
    pub mod gyro_accel_servo;
    pub mod mcap;
    pub mod mit_response;
    pub mod paper;
    pub mod passive_inertia;
    pub mod pins;
    pub mod scenarios;
    pub mod sine_response;
    pub mod spec_and_determinism;
    pub mod threshold;
    pub mod walker;
}
