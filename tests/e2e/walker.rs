//! The walking-person transient (Figure 8): the level vial cannot tell the walker's horizontal
//! push from tilt, so the platform moves more than its base.

use padsim_dynamics::{Integrator, SimOptions};
use padsim_platforms::frame::{ARCSEC_RAD, NOTE_SITE_LATITUDE_DEG};
use padsim_platforms::{
    ATTITUDE_OUTPUT, Design, GROUND_BLOCK, GroundEntry, MitLevelVialParams, WalkerTransient,
};

/// δx(t) of the MIT platform under the transient, sampled every step (0.05 s) for 600 s.
fn delta_x(w: &WalkerTransient) -> Vec<f64> {
    let pd = Design::MitLevelVial(MitLevelVialParams::default().clone())
        .build(GroundEntry::Stream, NOTE_SITE_LATITUDE_DEG.to_radians())
        .unwrap()
        .build()
        .unwrap();
    let opts = SimOptions {
        step_s: 0.05,
        method: Integrator::Rk4,
        seed: 0,
        t0_s: 0.0,
    };
    let mut sim = pd.simulator(opts).unwrap();
    sim.attach_stream(GROUND_BLOCK, Box::new(w.stream(40.0).unwrap()))
        .unwrap();
    let out = pd.diagram.output_index(ATTITUDE_OUTPUT).unwrap();
    let mut xs = Vec::with_capacity(12_000);
    sim.run_steps(
        12_000,
        &mut |_t: f64, _k: u64, v: &padsim_dynamics::SignalView| {
            xs.push(v.output(out)[0]);
        },
    )
    .unwrap();
    xs
}

fn excursion_factor(w: &WalkerTransient) -> f64 {
    let peak = delta_x(w).iter().fold(0.0f64, |m, x| m.max(x.abs()));
    peak / (w.tilt_arcsec.abs() * ARCSEC_RAD)
}

#[test]
fn walker_moves_the_platform_more_than_its_base() {
    let w = WalkerTransient::default();
    let factor = excursion_factor(&w);
    let tilt_only = excursion_factor(&WalkerTransient {
        accel_ug: 0.0,
        ..w.clone()
    });
    println!(
        "walker ({} µg for {} s, {} arcsec): platform excursion {factor:.4} × the base tilt \
         (the note's Figure 8: 2.5×); tilt alone: {tilt_only:.3}×",
        w.accel_ug, w.duration_s, w.tilt_arcsec
    );
    // NOTES.md: a pure tilt step gives at most 1.06× with this loop.
    assert!(
        tilt_only > 0.9 && tilt_only <= 1.06,
        "tilt alone: {tilt_only}"
    );
    let step = excursion_factor(&WalkerTransient {
        accel_ug: 0.0,
        duration_s: 0.1,
        ..w.clone()
    });
    println!("a (0.1-s) tilt step alone: {step:.3}×");
    assert!(step > 0.99 && step <= 1.06, "tilt step: {step}");
    // The acceleration the vial reads as tilt makes the platform move more than its base: 1.45×
    // with the defaults, as `padsim_platforms::transient` documents.
    assert!((factor - 1.45).abs() < 0.005, "walker: {factor}");
    // A longer, stronger push comes closer to the note's 2.5×.
    let strong = excursion_factor(&WalkerTransient {
        accel_ug: 50.0,
        duration_s: 8.0,
        ..w.clone()
    });
    println!("walker, 50 µg for 8 s: {strong:.4}×");
    assert!(
        (strong - 1.9).abs() < 0.05,
        "walker, 50 µg for 8 s: {strong}"
    ); // documented 1.9×
}

#[test]
fn walker_response_is_the_sum_of_its_tilt_and_acceleration_parts() {
    // The diagram is linear: δ(tilt + accel) = δ(tilt) + δ(accel), to round-off.
    let w = WalkerTransient::default();
    let both = delta_x(&w);
    let tilt = delta_x(&WalkerTransient {
        accel_ug: 0.0,
        ..w.clone()
    });
    let acc = delta_x(&WalkerTransient {
        tilt_arcsec: 1e-300,
        ..w.clone()
    });
    let scale = both.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for ((b, t), a) in both.iter().zip(&tilt).zip(&acc) {
        assert!((b - t - a).abs() < 1e-9 * scale, "{b} vs {t} + {a}");
    }
}

#[test]
fn bad_walker_parameters_name_the_key() {
    let e = WalkerTransient {
        duration_s: 0.0,
        ..Default::default()
    }
    .stream(10.0)
    .unwrap_err();
    assert!(e.to_string().contains("duration_s"), "{e}");
    let e = WalkerTransient {
        accel_ug: f64::NAN,
        ..Default::default()
    }
    .validate()
    .unwrap_err();
    assert!(e.to_string().contains("accel_ug"), "{e}");
}
