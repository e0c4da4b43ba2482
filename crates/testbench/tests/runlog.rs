//! `[log]`'s checks and the run log's layout: the time limit of MCAP readers (refused unless a
//! coarser log time brings the run under it), rates realised as whole numbers of steps, topics
//! checked against the runs, units in field names.

use padsim_platforms::Design;
use padsim_testbench::runlog::{display_unit, unit_slug};
use padsim_testbench::{
    LogChannelSpec, LogKind, MCAP_MAX_SPAN_NS, RunSpec, check_before_run, log_layout,
};

fn err(spec: &RunSpec) -> String {
    spec.validate().unwrap_err().to_string()
}

#[test]
fn a_run_past_the_mcap_time_limit_is_refused_unless_the_log_time_is_coarser() {
    let mut s = RunSpec::default();
    assert!(s.log.enabled && s.log.rate_hz == 1.0);
    // 0.9·2^53 ns = 8.1e15 ns = 93.8 days.
    assert!((MCAP_MAX_SPAN_NS / 86_400e9 - 93.8).abs() < 0.05);
    s.run.duration_s = 100.0 * 86_400.0;
    let e = err(&s);
    assert!(
        e.starts_with("`run.duration_s` 8640000 s is 100.0 days of log time"),
        "{e}"
    );
    assert!(e.contains("log.time_scale >= 2"), "{e}");
    s.log.time_scale = 2.0;
    s.validate().unwrap();
    s.log.time_scale = 1.0;
    s.log.enabled = false;
    s.validate().unwrap();
    // Just under the limit is accepted.
    s.log.enabled = true;
    s.run.duration_s = MCAP_MAX_SPAN_NS * 1e-9 * 0.999;
    s.validate().unwrap();
}

#[test]
fn bad_log_values_name_their_key() {
    let mut s = RunSpec::default();
    s.log.rate_hz = 0.0;
    assert!(err(&s).starts_with("`log.rate_hz` must be finite and > 0"));
    let mut s = RunSpec::default();
    s.log.time_scale = 0.5;
    assert!(err(&s).starts_with("`log.time_scale` must be finite and >= 1"));
    let mut s = RunSpec::default();
    s.log.channels.insert(
        "/platform/error_angle".into(),
        LogChannelSpec {
            rate_hz: Some(f64::NAN),
            off: false,
        },
    );
    assert!(err(&s).starts_with("`log.channels.\"/platform/error_angle\".rate_hz`"));
    let mut s = RunSpec::default();
    s.log.epoch_ns = 2_200_000_000_000_000_000;
    assert!(err(&s).starts_with("`log.epoch_ns`"));
}

#[test]
fn rates_are_whole_numbers_of_steps_and_topics_are_checked() {
    let mut s = RunSpec {
        platform: Design::named("passive-inertia").unwrap(),
        ..Default::default()
    };
    s.run.duration_s = 700.0;
    s.log.rate_hz = 3.0;
    s.log.channels.insert(
        "/ground/accel".into(),
        LogChannelSpec {
            rate_hz: None,
            off: true,
        },
    );
    s.log.channels.insert(
        "/platform/error_angle".into(),
        LogChannelSpec {
            rate_hz: Some(1000.0),
            off: false,
        },
    );
    let l = log_layout(&s).unwrap();
    let g = l.channel("/ground/attitude").unwrap();
    assert_eq!(g.decimation, 33); // round(100/3)
    assert!((g.rate_hz - 100.0 / 33.0).abs() < 1e-12);
    assert_eq!(l.channel("/platform/error_angle").unwrap().decimation, 1);
    assert!(l.channel("/ground/accel").is_none());
    assert_eq!(l.channel("/scene").unwrap().decimation, 6000);
    assert_eq!(l.channel("/tf").unwrap().kind, LogKind::Transforms);
    assert_eq!(l.total_steps, 70_000);
    check_before_run(&s).unwrap();
    s.log
        .channels
        .insert("/platform/error_angel".into(), LogChannelSpec::default());
    let e = check_before_run(&s).unwrap_err().to_string();
    assert!(
        e.starts_with(
            "`log.channels.\"/platform/error_angel\"` is not a topic of this scenario's runs"
        ),
        "{e}"
    );
    assert!(e.contains("/platform/error_angle"), "{e}");
}

#[test]
fn units_go_into_field_names() {
    assert_eq!(display_unit("rad").0, "arcsec");
    assert_eq!(display_unit("rad/s").0, "deg/hr");
    assert_eq!(display_unit("m/s^2").0, "ug");
    assert_eq!(unit_slug("deg/hr"), "deg_per_hr");
    assert_eq!(unit_slug("millideg/hr"), "millideg_per_hr");
    assert_eq!(unit_slug("m/s^2"), "m_per_s2");
    assert_eq!(unit_slug("N*m"), "n_m");
    assert_eq!(unit_slug("µg"), "ug");
    let l = log_layout(&RunSpec::default()).unwrap();
    let ie = l.channel("/instrument/indicated_error").unwrap();
    assert_eq!(ie.fields[0].name, "value_millideg_per_hr");
    let tr = l.channel("/procedure/gyro-drift-filter/tau_10s").unwrap();
    assert_eq!(tr.fields[0].name, "value_millideg_per_hr");
    for c in &l.channels {
        for f in &c.fields {
            assert!(f.name.contains('_'), "{}.{}", c.topic, f.name);
        }
    }
}
