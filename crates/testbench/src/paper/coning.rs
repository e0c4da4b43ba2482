//! The rate-integrating gyro's steady-state error under angular vibration (eqs. 12–36): eq. 22
//! for a general vibration, eq. 32's maximum (Figure 17's two curves, the airborne τ = 1 ms,
//! h = 1.65 and the shipboard τ = 0.2 s, h = 330 designs), eq. 33's constant and the 0.002
//! deg/hr per arcsec² reference sensitivity.
//!
//! padsim's linear analysis drops this second-order effect (the gyro's small-angle model is
//! first order), so `predicted` is the note's closed form (eq. 22, or eq. 32 with eq. 33's
//! corrected constant) and the check is `simulated`: the `sensors` gyro, free float (open loop,
//! as in eq. 16), driven in the time domain by the exact case rates of the vibration, its mean
//! sensed rate over whole periods — the rectification comes out of its kinematics (eqs. 13, 15),
//! not from a formula.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Vector3};
use padsim_dynamics::{
    Block, Ctx, DiagramBuilder, Integrator, Outputs, PortSpec, SignalView, SimOptions, Simulator,
};
use padsim_platforms::frame::{ARCSEC_RAD, DEG_PER_HR_RAD_S};
use padsim_sensors::{GyroLoop, RateIntegratingGyro, RateIntegratingGyroParams, add_noisy};

use super::{PaperRow, compare, rounds_to};
use crate::TestbenchError;
use crate::instrument::quiet_gyro;

/// The vibration amplitude of the runs (rad): `h·ε` ≤ 3e-6, so the float's integration of the
/// rectified rate itself (a third-order term of relative size ~`h·ε`) stays far below 1e-3.
const EPS_RAD: f64 = 1e-8;

/// Drives a gyro case with eq. 21's single-frequency angular vibration.
///
/// - Inputs: none. Output: `case_rate` (3, rad/s) in case axes `[IA, OA, SRA]`.
/// - Parameters: eq. 21's coefficients `a..f` (rad) — `A_SRA* = a sin ωt + d cos ωt`,
///   `A_OA = b sin ωt + e cos ωt`, `A_IA = c sin ωt + f cos ωt` — and ω.
/// - Equation: the angles are a rotation vector `φ` in the right-handed frame (IA, SRA, OA);
///   the body rates are exact, `ω = J_r(φ)·φ̇` with the right Jacobian
///   `J_r = I − (1 − cos|φ|)/|φ|²·[φ]× + (|φ| − sin|φ|)/|φ|³·[φ]×²`, its coefficients
///   evaluated without cancellation ([`one_minus_cos_over_sq`], [`x_minus_sin_over_cube`]).
#[derive(Clone, Debug)]
struct ConingDrive {
    v: [f64; 6],
    w: f64,
}

impl Block for ConingDrive {
    fn input_ports(&self) -> Vec<PortSpec> {
        Vec::new()
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::new("case_rate", 3, "rad/s")]
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        let [a, b, c, d, e, f] = self.v;
        let w = self.w;
        let (s, co) = (w * cx.t_s).sin_cos();
        let p = Vector3::new(c * s + f * co, a * s + d * co, b * s + e * co);
        let pd = Vector3::new(
            w * (c * co - f * s),
            w * (a * co - d * s),
            w * (b * co - e * s),
        );
        let th = p.norm();
        let k = p.cross_matrix();
        let j =
            Matrix3::identity() - one_minus_cos_over_sq(th) * k + x_minus_sin_over_cube(th) * k * k;
        let r = j * pd;
        y.port(0).copy_from_slice(&[r[0], r[2], r[1]]);
    }
}

/// `(1 − cos x)/x²`, as `½·(sin(x/2)/(x/2))²`: the direct form loses every digit for the
/// vibration's `x ~ 1e-8` (`1 − cos x` rounds to 0), which would drop the case's own coning
/// (eq. 13) from the body rates.
fn one_minus_cos_over_sq(x: f64) -> f64 {
    let h = 0.5 * x;
    if h.abs() < 1e-8 {
        0.5
    } else {
        0.5 * (h.sin() / h).powi(2)
    }
}

/// `(x − sin x)/x³`, by its series below 1e-2 (where the direct form cancels).
fn x_minus_sin_over_cube(x: f64) -> f64 {
    if x.abs() < 1e-2 {
        let x2 = x * x;
        1.0 / 6.0 - x2 / 120.0 + x2 * x2 / 5040.0
    } else {
        (x - x.sin()) / (x * x * x)
    }
}

/// Eq. 22 (correct as printed, NOTES.md): the mean rate about the input axis (rad/s) for eq.
/// 21's coefficients `v`, float time constant `tau`, gain `h`, circular frequency `w`.
pub fn eq22(v: [f64; 6], tau: f64, h: f64, w: f64) -> f64 {
    let [a, b, c, d, e, f] = v;
    let den = 2.0 * (1.0 + tau * tau * w * w);
    (a * (e + f * h) - d * (b + c * h)) * w / den
        - tau * (a * (b + c * h) + d * (e + f * h)) * w * w / den
}

/// Eq. 32: the largest mean rate (rad/s) for a vibration of total squared magnitude `eps2`
/// (rad², eq. 27).
pub fn eq32(eps2: f64, tau: f64, h: f64, w: f64) -> f64 {
    eps2 * (1.0 + h * h).sqrt() * w / (4.0 * (1.0 + tau * tau * w * w).sqrt())
}

/// The orientation that attains eq. 32 for `ε`: `a = 0`, `d = ε/√2`, `c = h·b`, `f = h·e`,
/// `(b, e) = −(1, τω)·ε/(√2·√(1 + τ²ω²)·√(1 + h²))` (Lagrange, eqs. 28–31 with `ℓ₁ = 0`).
pub fn worst_orientation(eps: f64, tau: f64, h: f64, w: f64) -> [f64; 6] {
    let rho = eps / 2f64.sqrt();
    let n = (1.0 + tau * tau * w * w).sqrt();
    let g = (1.0 + h * h).sqrt();
    let (b, e) = (-rho / (n * g), -rho * tau * w / (n * g));
    [0.0, b, h * b, rho, e, h * e]
}

/// The gyro of a design: `sensors`' parameters with the float free and every error term off.
fn free_float(tau: f64, h: f64) -> RateIntegratingGyroParams {
    RateIntegratingGyroParams {
        time_constant_s: tau,
        gain: h,
        loop_mode: GyroLoop::OpenLoop,
        ..quiet_gyro()
    }
}

/// The mean sensed rate (rad/s) of `gyro` under the vibration `v` at `f_hz`, over 10 whole
/// periods after ten float time constants (at least two periods). Steps: at most τ/10 and at
/// most a 200th of a period, a whole number per period.
fn mean_sensed_rate(
    gyro: &RateIntegratingGyroParams,
    v: [f64; 6],
    f_hz: f64,
) -> Result<f64, TestbenchError> {
    let tau = gyro.time_constant_s;
    let period = 1.0 / f_hz;
    let per_period = (period / (tau / 10.0)).ceil().max(200.0) as u64;
    let h = period / per_period as f64;
    let settle = ((10.0 * tau / period).ceil() as u64).max(2) * per_period;
    let n = settle + 10 * per_period;
    let sensor = RateIntegratingGyro::new(gyro.clone()).map_err(|e| TestbenchError::Sensor {
        what: "coning gyro",
        error: e,
    })?;
    let mut b = DiagramBuilder::new();
    let drive = b.add(
        "drive",
        ConingDrive {
            v,
            w: 2.0 * PI * f_hz,
        },
    );
    let (g, _) = add_noisy(&mut b, "gyro", sensor);
    b.connect(drive, "case_rate", g, "case_rate");
    b.export_input("specific_force", g, "specific_force");
    b.export_input("torque_cmd", g, "torque_cmd");
    b.export_output("sensed_rate", g, "sensed_rate");
    let d = b.build()?;
    let mut sim = Simulator::new(
        &d,
        SimOptions {
            step_s: h,
            method: Integrator::Rk4,
            seed: 0,
            t0_s: 0.0,
        },
    )?;
    let (mut sum, mut k) = (0.0f64, 0u64);
    sim.run_steps(n, &mut |_t: f64, _s: u64, view: &SignalView| {
        k += 1;
        if k > settle {
            sum += view.output(0)[0];
        }
    })?;
    Ok(sum / (n - settle) as f64)
}

/// deg/hr per arcsec² of a mean rate (rad/s) under a vibration of `eps2` rad².
fn per_arcsec2(rate_rad_s: f64, eps2: f64) -> f64 {
    rate_rad_s / DEG_PER_HR_RAD_S / (eps2 / (ARCSEC_RAD * ARCSEC_RAD))
}

/// The rows of eqs. 22, 32, 33 and Figure 17.
///
/// # Errors
/// A run fails (a bug).
pub fn rows() -> Result<Vec<PaperRow>, TestbenchError> {
    let mut rows = Vec::new();
    let designs = [("airborne", 1e-3, 1.65), ("shipboard", 0.2, 330.0)];
    let eps2 = EPS_RAD * EPS_RAD;

    // Eq. 22: a general vibration (every coefficient non-zero), shipboard gyro, 1 Hz.
    let (tau, hg): (f64, f64) = (0.2, 330.0);
    let raw: [f64; 6] = [0.9, -0.4, 0.3, 0.5, 0.8, -0.2];
    let norm = raw.iter().map(|x| x * x).sum::<f64>().sqrt();
    let v = raw.map(|x| x * EPS_RAD / norm);
    let v2: f64 = v.iter().map(|x| x * x).sum();
    let f = 1.0;
    let w = 2.0 * PI * f;
    let pred = per_arcsec2(eq22(v, tau, hg, w), v2);
    let sim = per_arcsec2(mean_sensed_rate(&free_float(tau, hg), v, f)?, v2);
    rows.push(
        PaperRow::new(
            "eq22/general-vibration-1hz",
            "eq. 22, a general vibration (a..f = 0.9, -0.4, 0.3, 0.5, 0.8, -0.2), tau = 0.2 s, h = 330, 1 cps",
            "deg/hr per arcsec^2",
        )
        .predicted(pred)
        .simulated(sim)
        .verdict(format!(
            "{} (eq. 22 is right as printed; eqs. 16 and 20 have sign slips, NOTES.md)",
            compare(sim, pred, 1e-3, "eq. 22")
        ))
        .note(
            "no printed value; predicted: eq. 22 (padsim's linear analysis drops this \
             second-order term); simulated: the free-float gyro driven by the vibration's exact \
             case rates, its mean sensed rate over 10 periods",
        ),
    );

    // Figure 17: eq. 32's maximum for the two designs.
    for (name, tau, hg) in designs {
        for f in [0.1, 1.0, 10.0, 100.0, 1000.0] {
            let w = 2.0 * PI * f;
            let pred = per_arcsec2(eq32(eps2, tau, hg, w), eps2);
            let v = worst_orientation(EPS_RAD, tau, hg, w);
            let sim = per_arcsec2(mean_sensed_rate(&free_float(tau, hg), v, f)?, eps2);
            rows.push(
                PaperRow::new(
                    format!("fig17/{name}/f-{f:e}hz"),
                    format!("Figure 17, {name} gyro (tau = {tau} s, h = {hg}), f = {f:e} cps"),
                    "deg/hr per arcsec^2",
                )
                .predicted(pred)
                .simulated(sim)
                .verdict(format!(
                    "figure lost in the text: no printed value; simulated {}",
                    compare(sim, pred, 1e-3, "eq. 32")
                ))
                .note(
                    "predicted: eq. 32 with eq. 33's corrected constant 1/(4·206265); simulated: \
                     the vibration oriented as the maximum requires (a = 0, d = ε/√2, c = hb, \
                     f = he), free float",
                ),
            );
        }
    }

    // Eq. 33's constant: E_max/(ω√(1 + h²)ε²/√(1 + τ²ω²)) with ε in arcsec and E in deg/hr.
    let (tau, hg, f): (f64, f64, f64) = (0.2, 330.0, 20.0);
    let w = 2.0 * PI * f;
    let shape = w * (1.0 + hg * hg).sqrt() / (1.0 + (tau * w).powi(2)).sqrt();
    let constant = ARCSEC_RAD / 4.0;
    let v = worst_orientation(EPS_RAD, tau, hg, w);
    let sim_rate = per_arcsec2(mean_sensed_rate(&free_float(tau, hg), v, f)?, eps2);
    rows.push(
        PaperRow::new("eq33/constant", "eq. 33, the constant", "deg/hr per (arcsec^2·rad/s)")
            .paper(1.23e-6)
            .predicted(constant)
            .simulated(sim_rate / shape)
            .verdict(format!(
                "misprint in the note: corrected value matched ({}; NOTES.md: 1.212e-6)",
                compare(sim_rate / shape, constant, 1e-3, "1/(4·206265)")
            ))
            .note("simulated: the shipboard gyro at 20 Hz in its worst orientation, over ω√(1 + h²)/√(1 + τ²ω²)"),
    );

    // The reference sensitivity: 0.002 deg/hr per arcsec² at high frequency (h/τ ≈ 1650 1/s).
    let limit = constant * (1.0 + hg * hg).sqrt() / tau;
    let f = 100.0;
    let w = 2.0 * PI * f;
    let v = worst_orientation(EPS_RAD, tau, hg, w);
    let sim = per_arcsec2(mean_sensed_rate(&free_float(tau, hg), v, f)?, eps2);
    rows.push(
        PaperRow::new(
            "section-ii/coning-sensitivity",
            "Section II, reference sensitivity to angular vibration (text: 0.002 deg/hr/sec^2)",
            "deg/hr per arcsec^2",
        )
        .paper(0.002)
        .predicted(limit)
        .simulated(sim)
        .verdict(if rounds_to(limit, 0.002, 2) && rounds_to(sim, 0.002, 2) {
            "match to the note's 2 significant digits (h/τ = 1650 1/s, NOTES.md)"
        } else {
            "differs from the note's 0.002"
        })
        .note("predicted: eq. 32's high-frequency limit √(1 + h²)/τ·(1/(4·206265)) for the shipboard gyro; simulated at 100 Hz (τω = 126)"),
    );
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobian_coefficients_keep_their_digits_at_small_angles() {
        for x in [1e-9, 1e-8, 3e-5, 5e-3, 1e-2, 0.3, 1.0] {
            // The series to four terms below 0.1 (its remainder < 1e-13), the direct forms
            // above (no cancellation left there) as the reference.
            let x2: f64 = x * x;
            let (a, b) = if x < 0.1 {
                (
                    0.5 - x2 / 24.0 + x2 * x2 / 720.0 - x2 * x2 * x2 / 40320.0,
                    1.0 / 6.0 - x2 / 120.0 + x2 * x2 / 5040.0 - x2 * x2 * x2 / 362880.0,
                )
            } else {
                ((1.0 - x.cos()) / x2, (x - x.sin()) / (x2 * x))
            };
            assert!((one_minus_cos_over_sq(x) / a - 1.0).abs() < 1e-9, "{x}");
            assert!((x_minus_sin_over_cube(x) / b - 1.0).abs() < 1e-9, "{x}");
        }
    }

    #[test]
    fn case_coning_of_the_drive_is_eq13() {
        // The case's own rectified rate about IA (eq. 13): mean A_OA·dA_SRA/dt = −b·d·ω/2 for
        // a = 0, whatever the float. The drive's body rates must carry it at ε = 1e-8.
        let (b, d, w) = (0.6e-8, 0.8e-8, 2.0 * PI);
        let drive = ConingDrive {
            v: [0.0, b, 0.0, d, 0.0, 0.0],
            w,
        };
        let n = 10_000;
        let mut sum = 0.0;
        for k in 0..n {
            let t = k as f64 / n as f64;
            let signals = [0.0; 0];
            let cx = Ctx {
                t_s: t,
                step: 0,
                h_s: 1e-4,
                seed: padsim_random::StreamSeed::new(0, "drive"),
                xc: &[],
                xd: &[],
                stream: None,
                signals: &signals,
                input_slots: &[],
            };
            let mut out = [0.0; 3];
            let offsets = [0, 3];
            drive.outputs(
                &cx,
                &mut Outputs {
                    data: &mut out,
                    offsets: &offsets,
                },
            );
            sum += out[0];
        }
        let want = -b * d * w / 2.0;
        assert!(
            (sum / n as f64 / want - 1.0).abs() < 1e-6,
            "{} vs {want}",
            sum / n as f64
        );
    }

    #[test]
    fn worst_orientation_attains_eq32() {
        for (tau, h, f) in [(0.2, 330.0, 1.0), (1e-3, 1.65, 100.0)] {
            let w = 2.0 * PI * f;
            let v = worst_orientation(1e-7, tau, h, w);
            let sq: f64 = v.iter().map(|x| x * x).sum();
            assert!((sq / 1e-14 - 1.0).abs() < 1e-12);
            assert!((eq22(v, tau, h, w) / eq32(1e-14, tau, h, w) - 1.0).abs() < 1e-12);
        }
    }
}
