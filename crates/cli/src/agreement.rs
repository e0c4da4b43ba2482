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
