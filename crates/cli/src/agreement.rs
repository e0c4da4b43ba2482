//! Whether a run agrees with its own prediction: a time-domain metric more than
//! [`AGREEMENT_Z`] standard errors from its frequency-domain prediction says so, so that a run
//! whose step passed the checks but whose result departs from what the same diagram predicts
//! does not exit 0 silently.
//!
//! [`disagreements`] gives one line per such metric; `padsim run` prints them as `warning:`
//! lines after its table (a batch's summary carries every z already).

use padsim_testbench::RunReport;

use crate::output::fmt_sig;

/// How many standard errors a metric may depart from its prediction (5: a chance of about
/// 6e-7 for a Gaussian estimate).
pub const AGREEMENT_Z: f64 = 5.0;

/// One line per metric of `reports` whose `|z| > AGREEMENT_Z`, naming the design, the metric,
/// both values and z.
pub fn disagreements(reports: &[RunReport]) -> Vec<String> {
    let mut out = Vec::new();
    for r in reports {
        for m in &r.metrics {
            let (Some(p), Some(z)) = (m.predicted, m.z_score()) else {
                continue;
            };
            if z.abs() > AGREEMENT_Z || !z.is_finite() {
                out.push(format!(
                    "design `{}`, {}: simulated {} {} is {} standard errors from its prediction \
                     {} (more than {AGREEMENT_Z}): check run.step_s, run.duration_s and the \
                     design's linearity",
                    r.metadata.design,
                    m.name,
                    fmt_sig(m.simulated, 4),
                    m.unit,
                    if z.is_finite() {
                        format!("{z:+.1}")
                    } else {
                        "infinitely many".into()
                    },
                    fmt_sig(p, 4)
                ));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use padsim_testbench::{Metric, RunMetadata};

    fn report(metrics: Vec<Metric>) -> RunReport {
        RunReport {
            metrics,
            predictions: Vec::new(),
            bands: Vec::new(),
            metadata: RunMetadata {
                padsim_version: String::new(),
                git_revision: None,
                design: "bare-floor".into(),
                site: "reference".into(),
                seed: 1,
                duration_s: 1.0,
                warmup_s: 0.0,
                measured_s: 1.0,
                step_s: 0.01,
                ground_rate_hz: 100.0,
                integrator: "rk4".into(),
                steps: 100,
                samples: 100,
                linear: true,
                sources: Vec::new(),
                spec: serde_json::Value::Null,
            },
        }
    }

    fn metric(name: &str, simulated: f64, predicted: Option<f64>) -> Metric {
        Metric {
            name: name.into(),
            unit: "arcsec".into(),
            simulated,
            std_error: 1.0,
            predicted,
        }
    }

    #[test]
    fn only_a_departure_beyond_five_standard_errors_is_named() {
        let r = report(vec![
            metric("ok", 4.9, Some(0.0)),
            metric("off", 15.0, Some(5.0)),
            metric("nonlinear", 100.0, None),
        ]);
        let d = disagreements(&[r]);
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(d[0].contains("design `bare-floor`, off: simulated 15 arcsec is +10.0 standard errors from its prediction 5"), "{}", d[0]);
    }
}
