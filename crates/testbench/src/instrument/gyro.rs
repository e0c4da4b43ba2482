//! The gyro under test: a rate-integrating gyro mounted on the top stage at an orientation,
//! its case geometry, and its indicated error (indicated rate minus the true Earth-rate
//! component at the nominal orientation, eqs. 4–7).

use padsim_platforms::PlatformBuild;
pub use padsim_platforms::blocks::CaseAxes;
use padsim_platforms::frame::{DEG_PER_HR_RAD_S, earth_rate_local};
use padsim_sensors::{RateIntegratingGyro, RateIntegratingGyroParams};
use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::instrument::{INDICATED_ERROR_OUTPUT, InstrumentDef, InstrumentKind, Mount, Subtract};

/// One millidegree per hour (rad/s): the unit the gyro's indicated error is reported in.
pub const MILLIDEG_PER_HR_RAD_S: f64 = 1e-3 * DEG_PER_HR_RAD_S;

/// Block names the gyro adds to a design's diagram.
pub mod names {
    /// The case-geometry block ([`super::CaseAxes`]).
    pub const CASE: &str = "gyro_case";
    /// The gyro (`sensors::RateIntegratingGyro`); its noise terms are `gyro/arw`, ….
    pub const GYRO: &str = "gyro";
    /// The indicated-error block (indicated − reference).
    pub const ERROR: &str = "gyro_error";
    /// Constant exported input: the Earth rate in case axes at the nominal orientation
    /// (3, rad/s).
    pub const EARTH_RATE_NOMINAL: &str = "earth_rate_nominal";
    /// Constant exported input: the true Earth-rate component about the input axis at the
    /// nominal orientation (1, rad/s), subtracted from the indicated rate.
    pub const REFERENCE_RATE: &str = "reference_rate";
    /// Constant exported input: the gyro's external torque command (1, rad/s), zero.
    pub const TORQUE_CMD: &str = "gyro_torque_cmd";
}

/// `[instrument] name = "gyro"`: the gyro under test and where it sits.
///
/// The case axes `[IA, OA, SRA]` ([`Mount::axes`]): IA at `input_axis_azimuth_deg` from north
/// towards east and `input_axis_elevation_deg` above the horizontal, OA perpendicular to it in
/// the vertical plane through IA (down for a horizontal IA), SRA = OA × IA (for IA east, SRA
/// points south), so that IA × SRA = OA as `sensors::RateIntegratingGyro` requires.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GyroUnderTest {
    /// Azimuth of the input axis from north towards east (deg), finite. Default 90 (east).
    pub input_axis_azimuth_deg: f64,
    /// Elevation of the input axis above the horizontal (deg), in [−90, 90]. Default 0.
    pub input_axis_elevation_deg: f64,
    /// The gyro's parameters (`[instrument.params.sensor]`). Default: `sensors`' defaults
    /// (τ = 0.2 s, h = 330, 10-Hz rate loop) with every error term off — no bias instability,
    /// no g or g² sensitivity — so the test reads what the platform adds; its dynamics stay in.
    pub sensor: RateIntegratingGyroParams,
}

/// The gyro parameters of [`GyroUnderTest::default`]: `sensors`' defaults, error terms zeroed.
pub fn quiet_gyro() -> RateIntegratingGyroParams {
    RateIntegratingGyroParams {
        bias_instability_deg_per_hr: 0.0,
        g_sensitivity_ia_deg_per_hr_per_g: 0.0,
        g_sensitivity_sra_deg_per_hr_per_g: 0.0,
        anisoelastic_deg_per_hr_per_g2: 0.0,
        ..Default::default()
    }
}

impl Default for GyroUnderTest {
    fn default() -> Self {
        GyroUnderTest {
            input_axis_azimuth_deg: 90.0,
            input_axis_elevation_deg: 0.0,
            sensor: quiet_gyro(),
        }
    }
}

impl GyroUnderTest {
    fn mount(&self) -> Mount {
        Mount {
            azimuth_deg: self.input_axis_azimuth_deg,
            elevation_deg: self.input_axis_elevation_deg,
        }
    }

    /// The case axes `[IA, OA, SRA]` in platform coordinates (rows).
    pub fn case_axes(&self) -> [[f64; 3]; 3] {
        self.mount().axes()
    }
}

impl InstrumentDef for GyroUnderTest {
    fn validate(&self) -> Result<(), TestbenchError> {
        self.mount().validate()?;
        self.sensor.validate().map_err(|e| TestbenchError::Sensor {
            what: "instrument.params.sensor",
            error: e,
        })
    }

    fn kind(&self) -> InstrumentKind {
        InstrumentKind::Gyro
    }

    fn report_unit(&self) -> (&'static str, f64) {
        ("millideg/hr", MILLIDEG_PER_HR_RAD_S)
    }

    fn is_linear(&self) -> bool {
        // The float kinematics are linearised exactly to first order; the anisoelastic term is
        // second order in the accelerations.
        self.sensor.anisoelastic_deg_per_hr_per_g2 == 0.0
    }

    /// The platform's attitude, rate and specific force → [`CaseAxes`] →
    /// `RateIntegratingGyro` (noise terms as disturbances `gyro/…`) → indicated − reference
    /// ([`INDICATED_ERROR_OUTPUT`], rad/s).
    fn add(&self, pb: &mut PlatformBuild, latitude_rad: f64) -> Result<(), TestbenchError> {
        InstrumentDef::validate(self)?;
        let axes = self.case_axes();
        let omega = earth_rate_local(latitude_rad);
        let case = CaseAxes::new(axes, omega);
        let nominal = case.nominal_rate();
        let gyro =
            RateIntegratingGyro::new(self.sensor.clone()).map_err(|e| TestbenchError::Sensor {
                what: "instrument.params.sensor",
                error: e,
            })?;
        let (att, rate) = (pb.top.attitude, pb.top.rate);
        let force = pb.top_specific_force();
        let c = pb.builder.add(names::CASE, case);
        let g = pb.add_sensor(names::GYRO, gyro);
        let e = pb.builder.add(names::ERROR, Subtract);
        let b = &mut pb.builder;
        b.connect(att.block, att.port, c, "attitude");
        b.connect(rate.block, rate.port, c, "rate");
        b.connect(force.block, force.port, c, "specific_force");
        b.connect(c, "case_rate", g, "case_rate");
        b.connect(c, "case_force", g, "specific_force");
        b.connect(g, "indicated_rate", e, "u");
        pb.export_output(INDICATED_ERROR_OUTPUT, e, "y");
        pb.feed_constant(
            names::EARTH_RATE_NOMINAL,
            nominal.to_vec(),
            c,
            "earth_rate_nominal",
        );
        pb.feed_constant(names::REFERENCE_RATE, vec![nominal[0]], e, "reference");
        pb.feed_constant(names::TORQUE_CMD, vec![0.0], g, "torque_cmd");
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use padsim_dynamics::{Integrator, NoObserver, SimOptions};
    use padsim_platforms::frame::{ARCSEC_RAD, EARTH_RATE_RAD_S, TILT_X, TILT_Y};
    use padsim_platforms::{Design, GROUND_BLOCK, GroundEntry, SignalStream};

    /// The bare floor tilted by a constant `tilt` on `channel`: the steady filtered error.
    fn steady_error(latitude_deg: f64, channel: usize, tilt_rad: f64) -> f64 {
        let mut pb = Design::named("bare-floor")
            .unwrap()
            .build(GroundEntry::Stream, latitude_deg.to_radians())
            .unwrap();
        GyroUnderTest::default()
            .add(&mut pb, latitude_deg.to_radians())
            .unwrap();
        let pd = pb.build().unwrap();
        let mut sim = pd
            .simulator(SimOptions {
                step_s: 0.01,
                method: Integrator::Rk4,
                seed: 0,
                t0_s: 0.0,
            })
            .unwrap();
        sim.attach_stream(
            GROUND_BLOCK,
            Box::new(SignalStream::new(100.0, move |_t, fr| {
                fr[channel] = tilt_rad
            })),
        )
        .unwrap();
        sim.run_steps(1000, &mut NoObserver).unwrap(); // 10 s = 50 gyro time constants
        sim.output(INDICATED_ERROR_OUTPUT)[0]
    }

    #[test]
    fn level_still_gyro_reads_no_error_and_a_tilt_reads_its_earth_rate_pickup() {
        // On a still, level floor the indicated rate is the nominal Earth rate: zero error.
        let e0 = steady_error(42.4, TILT_X, 0.0);
        assert!(e0.abs() < 1e-15, "{e0}");
        // At the pole a 1-arcsec tilt about north turns the east input axis by 1 arcsec out
        // of the equatorial plane: −15.04 deg/hr × 4.848e-6 = −7.29e-5 deg/hr (eq. 7).
        let e = steady_error(90.0, TILT_X, ARCSEC_RAD);
        let want = -EARTH_RATE_RAD_S * ARCSEC_RAD;
        assert!((e - want).abs() < 1e-6 * want.abs(), "{e} vs {want}");
        // At 42.4° it is that times sin λ, read through the rate loop's cross-coupling (eq. 15:
        // the float angle θ = ω_IA/K_p turns the float's input axis towards SRA, which carries
        // ω_SRA = −ω_E cos λ (SRA south), so indicated = ω_IA·K_p/(K_p − ω_SRA)); a tilt about
        // the input axis (east) picks up nothing.
        let lat = 42.4f64.to_radians();
        let (kp, _) = RateIntegratingGyro::new(quiet_gyro()).unwrap().loop_gains();
        let w_sra = -EARTH_RATE_RAD_S * lat.cos();
        let e = steady_error(42.4, TILT_X, ARCSEC_RAD);
        let want = -EARTH_RATE_RAD_S * ARCSEC_RAD * lat.sin() * kp / (kp - w_sra);
        assert!((e - want).abs() < 1e-6 * want.abs(), "{e} vs {want}");
        let e = steady_error(42.4, TILT_Y, ARCSEC_RAD);
        assert!(e.abs() < 1e-6 * EARTH_RATE_RAD_S * ARCSEC_RAD, "{e}");
    }

    #[test]
    fn bad_instrument_parameters_name_the_key() {
        let g = GyroUnderTest {
            input_axis_azimuth_deg: f64::INFINITY,
            ..Default::default()
        };
        assert!(
            InstrumentDef::validate(&g)
                .unwrap_err()
                .to_string()
                .contains("input_axis_azimuth_deg")
        );
        let g = GyroUnderTest {
            input_axis_elevation_deg: 91.0,
            ..Default::default()
        };
        assert!(
            InstrumentDef::validate(&g)
                .unwrap_err()
                .to_string()
                .contains("input_axis_elevation_deg")
        );
        let mut g = GyroUnderTest::default();
        g.sensor.gain = -1.0;
        let e = InstrumentDef::validate(&g).unwrap_err().to_string();
        assert!(
            e.contains("instrument.params.sensor") && e.contains("gain"),
            "{e}"
        );
    }
}
