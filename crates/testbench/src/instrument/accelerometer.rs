//! The accelerometer under test: a force-rebalance accelerometer mounted on the top stage with
//! its input axis at an orientation; its indicated error is the indicated acceleration minus
//! the true input at the nominal orientation (gravity's component `g·sin(elevation)` plus the
//! applied test input).

use nalgebra::DMatrix;
use padsim_dynamics::{Block, Ctx, LinearModel, Outputs, PortSpec};
use padsim_platforms::PlatformBuild;
use padsim_platforms::frame::{MICRO_G_M_S2, STANDARD_GRAVITY_M_S2};
use padsim_sensors::{ForceRebalanceAccel, ForceRebalanceAccelParams};
use serde::{Deserialize, Serialize};

use crate::TestbenchError;
use crate::instrument::{
    INDICATED_ERROR_OUTPUT, INSTRUMENT_INPUT_OUTPUT, InstrumentDef, InstrumentKind, Mount, Subtract,
};
use crate::procedure::threshold::ThresholdModel;

/// Block names the accelerometer adds to a design's diagram.
pub mod names {
    /// The input-axis projection block ([`super::InputAxis`]).
    pub const AXIS: &str = "accel_axis";
    /// The accelerometer (`sensors::ForceRebalanceAccel`); its noise terms are `accel/vrw`, ….
    pub const ACCEL: &str = "accel";
    /// The indicated-error block (indicated − reference).
    pub const ERROR: &str = "accel_error";
    /// Constant exported input: the applied test input along the input axis (1, m/s²).
    pub const APPLIED_INPUT: &str = "accel_applied_input";
    /// Constant exported input: the true input at the nominal orientation (1, m/s²).
    pub const REFERENCE: &str = "accel_reference";
    /// Constant exported input: the angular acceleration about the hinge (1, rad/s²), zero.
    pub const ANGULAR_ACCEL: &str = "accel_angular_accel";
}

/// `[instrument] name = "accelerometer"`: the accelerometer under test and where it sits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AccelUnderTest {
    /// Azimuth of the input axis from north towards east (deg), finite. Default 0 (north).
    pub input_axis_azimuth_deg: f64,
    /// Elevation of the input axis above the horizontal (deg), in [−90, 90]. Default 90 (input
    /// axis up: the bias test of eqs. 71–75, which reads the vertical acceleration).
    pub input_axis_elevation_deg: f64,
    /// A constant test input added along the input axis (µg; the note's `b₀` of eq. 45, e.g. from
    /// a calibrated tilt or force). Default 0.
    pub applied_input_ug: f64,
    /// The accelerometer's parameters (`[instrument.params.sensor]`). Default: `sensors`'
    /// defaults (τa = 1 ms, i.e. a 160-Hz bandwidth, well above the 25 Hz the note's averaging
    /// errors need), every error term off.
    pub sensor: ForceRebalanceAccelParams,
}

impl Default for AccelUnderTest {
    fn default() -> Self {
        AccelUnderTest {
            input_axis_azimuth_deg: 0.0,
            input_axis_elevation_deg: 90.0,
            applied_input_ug: 0.0,
            sensor: ForceRebalanceAccelParams::default(),
        }
    }
}

impl AccelUnderTest {
    fn mount(&self) -> Mount {
        Mount {
            azimuth_deg: self.input_axis_azimuth_deg,
            elevation_deg: self.input_axis_elevation_deg,
        }
    }

    /// Gravity's component along the input axis at the nominal (level, still) orientation,
    /// `e·(0, 0, −g)` (m/s²).
    pub fn gravity_component_m_s2(&self) -> f64 {
        -self.mount().input_axis()[2] * STANDARD_GRAVITY_M_S2
    }

    /// The true input along the input axis at the nominal orientation (m/s²): gravity's
    /// component plus the applied input.
    pub fn nominal_input_m_s2(&self) -> f64 {
        self.gravity_component_m_s2() + self.applied_input_ug * MICRO_G_M_S2
    }
}

impl InstrumentDef for AccelUnderTest {
    fn validate(&self) -> Result<(), TestbenchError> {
        self.mount().validate()?;
        if !self.applied_input_ug.is_finite() {
            return Err(TestbenchError::InvalidParameter {
                param: "instrument.params.applied_input_ug".into(),
                reason: format!("must be finite (µg), got {}", self.applied_input_ug),
            });
        }
        self.sensor.validate().map_err(|e| TestbenchError::Sensor {
            what: "instrument.params.sensor",
            error: e,
        })
    }

    fn kind(&self) -> InstrumentKind {
        InstrumentKind::Accelerometer
    }

    fn report_unit(&self) -> (&'static str, f64) {
        ("ug", MICRO_G_M_S2)
    }

    fn is_linear(&self) -> bool {
        self.sensor.threshold_ug == 0.0
    }

    fn threshold_model(&self, step_s: f64) -> Option<ThresholdModel> {
        let accel = ForceRebalanceAccel::new(self.sensor.clone()).ok()?;
        let noise_variance = padsim_sensors::NoisySensor::noise_terms(&accel)
            .iter()
            .map(|t| crate::predict::process_variance(t.process.as_ref(), step_s))
            .sum();
        Some(ThresholdModel {
            gain: 1.0 + self.sensor.scale_factor_error_ppm * 1e-6,
            threshold_m_s2: self.sensor.threshold_ug * MICRO_G_M_S2,
            gravity_m_s2: self.gravity_component_m_s2(),
            applied_m_s2: self.applied_input_ug * MICRO_G_M_S2,
            bias_m_s2: self.sensor.bias_ug * MICRO_G_M_S2,
            noise_variance,
        })
    }

    /// The specific force on the top stage → [`InputAxis`] (+ the applied input) →
    /// `ForceRebalanceAccel` (noise terms as disturbances `accel/…`) → indicated − reference
    /// ([`INDICATED_ERROR_OUTPUT`], m/s²); exports the input before the instrument
    /// ([`INSTRUMENT_INPUT_OUTPUT`]). The clipping at full scale is never reached by ground
    /// motion, so the accelerometer is linear unless it has a threshold.
    fn add(&self, pb: &mut PlatformBuild, _latitude_rad: f64) -> Result<(), TestbenchError> {
        InstrumentDef::validate(self)?;
        let accel =
            ForceRebalanceAccel::new(self.sensor.clone()).map_err(|e| TestbenchError::Sensor {
                what: "instrument.params.sensor",
                error: e,
            })?;
        let force = pb.top_specific_force();
        let ax = pb.builder.add(
            names::AXIS,
            InputAxis {
                axis: self.mount().input_axis(),
            },
        );
        let a = pb.add_sensor(names::ACCEL, accel);
        let e = pb.builder.add(names::ERROR, Subtract);
        let b = &mut pb.builder;
        b.connect(force.block, force.port, ax, "specific_force");
        b.connect(ax, "input", a, "accel");
        b.connect(a, "indicated_accel", e, "u");
        pb.export_output(INDICATED_ERROR_OUTPUT, e, "y");
        pb.export_output(INSTRUMENT_INPUT_OUTPUT, ax, "input");
        pb.feed_constant(
            names::APPLIED_INPUT,
            vec![self.applied_input_ug * MICRO_G_M_S2],
            ax,
            "applied",
        );
        pb.feed_constant(
            names::REFERENCE,
            vec![self.nominal_input_m_s2()],
            e,
            "reference",
        );
        pb.feed_constant(names::ANGULAR_ACCEL, vec![0.0], a, "angular_accel");
        Ok(())
    }
}

/// The specific force along an instrument's input axis, plus an applied test input.
///
/// - Inputs: `specific_force` (3, m/s², platform frame), `applied` (1, m/s²).
/// - Output: `input` (1, m/s²) `e·f + applied`.
/// - State: none. Parameter: the input axis `e` (platform coordinates). Linear model: exact.
#[derive(Clone, Debug)]
pub struct InputAxis {
    axis: [f64; 3],
}

impl Block for InputAxis {
    fn input_ports(&self) -> Vec<PortSpec> {
        vec![
            PortSpec::new("specific_force", 3, "m/s^2"),
            PortSpec::scalar("applied", "m/s^2"),
        ]
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::scalar("input", "m/s^2")]
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        let f = cx.input(0);
        let e = &self.axis;
        y.set(0, e[0] * f[0] + e[1] * f[1] + e[2] * f[2] + cx.u(1));
    }
    fn linear_model(&self) -> Option<LinearModel> {
        let e = &self.axis;
        Some(LinearModel {
            a: DMatrix::zeros(0, 0),
            b: DMatrix::zeros(0, 4),
            c: DMatrix::zeros(1, 0),
            d: DMatrix::from_row_slice(1, 4, &[e[0], e[1], e[2], 1.0]),
        })
    }
}
