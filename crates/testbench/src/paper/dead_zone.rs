//! The threshold test of eqs. 45–49: an accelerometer with a dead zone `a₀` (Figure 18) reading
//! `b₀ + b₁ sin ωt` with `b₁ = a₀`; its mean signal is `c₁a₀` × 0.31831, 0.10900, 0, 1.0000 for
//! `b₀/a₀` = 1, 0.5, 0, 2 (NOTES.md; eq. 47's printed 0.866/π drops the integrand's −a₀/2).
//!
//! `predicted`: the dead zone's exact average over the sinusoid ([`sine_dead_zone_mean`]).
//! `simulated`: the `sensors` force-rebalance accelerometer (threshold 1 µg, 1-ms loop) in the
//! time domain, its mean output over 10 whole periods of a 1-Hz input.

use std::f64::consts::PI;

use padsim_dynamics::blocks::Sine;
use padsim_dynamics::{DiagramBuilder, Integrator, SignalView, SimOptions, Simulator};
use padsim_platforms::frame::MICRO_G_M_S2;
use padsim_sensors::{ForceRebalanceAccel, ForceRebalanceAccelParams, add_noisy};

use super::{PaperRow, compare};
use crate::TestbenchError;

/// `⟨F(b₀ + b₁ sin φ)⟩` over φ for the dead zone `F(u) = c₁(u − a₀ sgn u)` outside `|u| ≤ a₀`:
/// with `α = asin(clamp((a₀ − b₀)/b₁))` and `β = asin(clamp((−a₀ − b₀)/b₁))`,
/// `c₁[(b₀ − a₀)(π − 2α) + 2b₁cos α + (b₀ + a₀)(π + 2β) − 2b₁cos β]/(2π)`.
pub fn sine_dead_zone_mean(c1: f64, a0: f64, b0: f64, b1: f64) -> f64 {
    let alpha = ((a0 - b0) / b1).clamp(-1.0, 1.0).asin();
    let beta = ((-a0 - b0) / b1).clamp(-1.0, 1.0).asin();
    let upper = (b0 - a0) * (PI - 2.0 * alpha) + 2.0 * b1 * alpha.cos();
    let lower = (b0 + a0) * (PI + 2.0 * beta) - 2.0 * b1 * beta.cos();
    c1 * (upper + lower) / (2.0 * PI)
}

/// The accelerometer's mean output (m/s²) over 10 periods of `b0 + b1 sin(2π·1 Hz·t)` after
/// one period (≫ its 1-ms loop), 4000 steps per period.
fn simulated_mean(a0_ug: f64, b0: f64, b1: f64) -> Result<f64, TestbenchError> {
    let sensor = ForceRebalanceAccel::new(ForceRebalanceAccelParams {
        threshold_ug: a0_ug,
        ..Default::default()
    })
    .map_err(|e| TestbenchError::Sensor {
        what: "dead-zone accelerometer",
        error: e,
    })?;
    let mut b = DiagramBuilder::new();
    let input = b.add("input", Sine::new(b1, 1.0, 0.0)?.with_offset(b0)?);
    let (acc, _) = add_noisy(&mut b, "accel", sensor);
    b.connect(input, "y", acc, "accel");
    b.export_input("angular_accel", acc, "angular_accel");
    b.export_output("indicated", acc, "indicated_accel");
    let d = b.build()?;
    let per = 4000u64;
    let mut sim = Simulator::new(
        &d,
        SimOptions {
            step_s: 1.0 / per as f64,
            method: Integrator::Rk4,
            seed: 0,
            t0_s: 0.0,
        },
    )?;
    let (mut sum, mut k) = (0.0, 0u64);
    sim.run_steps(11 * per, &mut |_t: f64, _s: u64, v: &SignalView| {
        k += 1;
        if k > per {
            sum += v.output(0)[0];
        }
    })?;
    Ok(sum / (10 * per) as f64)
}

/// The rows of eqs. 46–49.
///
/// # Errors
/// A run fails (a bug).
#[allow(clippy::approx_constant)] // 0.31831 is NOTES.md's printed value, compared on purpose
pub fn rows() -> Result<Vec<PaperRow>, TestbenchError> {
    let a0_ug = 1.0;
    let a0 = a0_ug * MICRO_G_M_S2;
    let mut rows = Vec::new();
    for (eq, ratio, printed, notes) in [
        ("46", 1.0, 1.0 / PI, 0.31831),
        ("47", 0.5, 0.866 / PI, 0.10900),
        ("48", 0.0, 0.0, 0.0),
        ("49", 2.0, 1.0, 1.0),
    ] {
        let pred = sine_dead_zone_mean(1.0, 1.0, ratio, 1.0);
        let sim = simulated_mean(a0_ug, ratio * a0, a0)? / a0;
        let fits = |v: f64| {
            if notes == 0.0 {
                v.abs() < 1e-9
            } else {
                (v / notes - 1.0).abs() < 5e-5
            }
        };
        let verdict = if eq == "47" {
            format!(
                "misprint in the note: corrected value matched (NOTES.md: {notes}; the printed \
                 0.866/π = {printed:.5} drops the −a₀/2 offset from the integrand){}",
                sim_clause(sim, pred)
            )
        } else if fits(pred) && fits(printed) {
            format!("match (NOTES.md: {notes:.5}){}", sim_clause(sim, pred))
        } else {
            format!("differs from NOTES.md's {notes}{}", sim_clause(sim, pred))
        };
        rows.push(
            PaperRow::new(
                format!("eq{eq}/dead-zone-mean"),
                format!("eq. {eq}, mean signal for b0 = {ratio}·a0, b1 = a0"),
                "c1·a0",
            )
            .paper(printed)
            .predicted(pred)
            .simulated(sim)
            .verdict(verdict)
            .note(
                "predicted: the dead zone's exact average over the sinusoid; simulated: the \
                 accelerometer with a 1-µg threshold, 10 periods of a 1-Hz input",
            ),
        );
    }
    Ok(rows)
}

fn sim_clause(sim: f64, pred: f64) -> String {
    if pred == 0.0 {
        format!("; simulated {sim:.2e}")
    } else {
        format!("; simulated {}", compare(sim, pred, 1e-3, "it"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sine_dead_zone_mean_matches_quadrature() {
        for (b0, b1) in [
            (1.0, 1.0),
            (0.5, 1.0),
            (0.0, 1.0),
            (2.0, 1.0),
            (-0.7, 2.5),
            (0.3, 0.2),
        ] {
            let n = 200_000;
            let direct: f64 = (0..n)
                .map(|k| {
                    let u: f64 = b0 + b1 * (2.0 * PI * (k as f64 + 0.5) / n as f64).sin();
                    if u.abs() <= 1.0 { 0.0 } else { u - u.signum() }
                })
                .sum::<f64>()
                / n as f64;
            let got = sine_dead_zone_mean(1.0, 1.0, b0, b1);
            assert!(
                (got - direct).abs() < 1e-8,
                "b0 {b0}, b1 {b1}: {got} vs {direct}"
            );
        }
    }
}
