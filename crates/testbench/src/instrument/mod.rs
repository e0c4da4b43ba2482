//! Instruments under test, one file each, and their one registry ([`Instrument`]).
//!
//! An instrument is a parameter struct implementing [`InstrumentDef`]: it mounts its blocks on
//! the top stage's motion at an orientation ([`Mount`]: input-axis azimuth and elevation) at
//! the site's latitude, and exports its indicated error [`INDICATED_ERROR_OUTPUT`] — the
//! indicated output minus the true input at the nominal orientation — which the procedures
//! reduce. Adding one is a new file plus one registry row.

pub mod accelerometer;
pub mod gyro;

use nalgebra::DMatrix;
use padsim_dynamics::{Block, Ctx, LinearModel, Outputs, PortSpec};
use padsim_platforms::PlatformBuild;
use padsim_platforms::frame::cross;

use crate::TestbenchError;

pub use accelerometer::AccelUnderTest;
pub use gyro::{CaseAxes, GyroUnderTest, MILLIDEG_PER_HR_RAD_S, quiet_gyro};

/// Exported output of every instrument: its indicated error (1, SI: rad/s for a gyro, m/s² for
/// an accelerometer) — indicated output minus the true input at the nominal orientation.
pub const INDICATED_ERROR_OUTPUT: &str = "indicated_error";
/// Exported output of an accelerometer: the specific force along its input axis plus the
/// applied test input, before the instrument (1, m/s²) — what its threshold acts on.
pub const INSTRUMENT_INPUT_OUTPUT: &str = "instrument_input";

/// What an instrument measures (procedures check they suit it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InstrumentKind {
    /// An angular-rate sensor.
    Gyro,
    /// A specific-force sensor.
    Accelerometer,
}

/// An instrument under test, as its parameter struct.
pub trait InstrumentDef: std::fmt::Debug + Send + Sync {
    /// Check every parameter, naming the first bad one (`instrument.params.…`).
    fn validate(&self) -> Result<(), TestbenchError>;
    /// What it measures.
    fn kind(&self) -> InstrumentKind;
    /// The unit its indicated error is reported in, and SI units per that unit.
    fn report_unit(&self) -> (&'static str, f64);
    /// Whether its blocks are linear in their inputs (to first order).
    fn is_linear(&self) -> bool;
    /// Mount the instrument on `pb.top` at latitude `latitude_rad`, its noise terms as
    /// disturbances, and export [`INDICATED_ERROR_OUTPUT`].
    fn add(&self, pb: &mut PlatformBuild, latitude_rad: f64) -> Result<(), TestbenchError>;
    /// The dead-zone model of an accelerometer at step `step_s` (for the threshold test);
    /// `None` for other instruments.
    fn threshold_model(&self, step_s: f64) -> Option<crate::procedure::threshold::ThresholdModel> {
        let _ = step_s;
        None
    }
}

padsim_platforms::registry! {
    /// The instrument under test, named, with its parameters (`[instrument]`, `name` then
    /// `[instrument.params]`). The default is the first row.
    pub enum Instrument: InstrumentDef, "instrument" {
        "gyro" => Gyro(GyroUnderTest), "rate-integrating gyro, its case axes and Earth-rate reference (eqs. 4-7, 12-22)";
        "accelerometer" => Accelerometer(AccelUnderTest), "force-rebalance accelerometer with threshold (eqs. 37-49)";
    }
}

/// An instrument's orientation on the platform: its input axis by azimuth (from north towards
/// east) and elevation (above the horizontal), in degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mount {
    /// Azimuth (deg), finite.
    pub azimuth_deg: f64,
    /// Elevation (deg), in [−90, 90].
    pub elevation_deg: f64,
}

impl Mount {
    /// Check the angles, naming `instrument.params.input_axis_*`.
    pub fn validate(&self) -> Result<(), TestbenchError> {
        if !self.azimuth_deg.is_finite() {
            return Err(TestbenchError::InvalidParameter {
                param: "instrument.params.input_axis_azimuth_deg".into(),
                reason: format!("must be finite (deg), got {}", self.azimuth_deg),
            });
        }
        if !(self.elevation_deg.is_finite() && (-90.0..=90.0).contains(&self.elevation_deg)) {
            return Err(TestbenchError::InvalidParameter {
                param: "instrument.params.input_axis_elevation_deg".into(),
                reason: format!("must be in [-90, 90] (deg), got {}", self.elevation_deg),
            });
        }
        Ok(())
    }

    /// The input axis in platform coordinates (x north, y east, z down): elevation up is −z.
    pub fn input_axis(&self) -> [f64; 3] {
        let (a, e) = (
            self.azimuth_deg.to_radians(),
            self.elevation_deg.to_radians(),
        );
        [e.cos() * a.cos(), e.cos() * a.sin(), -e.sin()]
    }

    /// Case axes `[IA, OA, SRA]` (rows): OA perpendicular to IA in the vertical plane through it
    /// (down for a horizontal IA), SRA = OA × IA.
    pub fn axes(&self) -> [[f64; 3]; 3] {
        let (a, e) = (
            self.azimuth_deg.to_radians(),
            self.elevation_deg.to_radians(),
        );
        let ia = self.input_axis();
        let oa = [e.sin() * a.cos(), e.sin() * a.sin(), e.cos()];
        let sra = cross(oa, ia);
        [ia, oa, sra]
    }
}

/// `y = u − reference`: an indicated output minus its true value.
///
/// - Inputs: `u` (1), `reference` (1). Output: `y` (1). No state. Linear model: exact.
#[derive(Clone, Debug, Default)]
pub struct Subtract;

impl Block for Subtract {
    fn input_ports(&self) -> Vec<PortSpec> {
        vec![
            PortSpec::scalar("u", "1"),
            PortSpec::scalar("reference", "1"),
        ]
    }
    fn output_ports(&self) -> Vec<PortSpec> {
        vec![PortSpec::scalar("y", "1")]
    }
    fn outputs(&self, cx: &Ctx, y: &mut Outputs) {
        y.set(0, cx.u(0) - cx.u(1));
    }
    fn linear_model(&self) -> Option<LinearModel> {
        Some(LinearModel {
            a: DMatrix::zeros(0, 0),
            b: DMatrix::zeros(0, 2),
            c: DMatrix::zeros(1, 0),
            d: DMatrix::from_row_slice(1, 2, &[1.0, -1.0]),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use padsim_platforms::frame::dot;

    #[test]
    fn mount_axes_are_orthonormal_and_right_handed() {
        for (az, el) in [
            (90.0, 0.0),
            (0.0, 0.0),
            (37.0, 90.0),
            (200.0, -30.0),
            (10.0, 45.0),
        ] {
            let m = Mount {
                azimuth_deg: az,
                elevation_deg: el,
            };
            let [ia, oa, sra] = m.axes();
            for (u, v) in [(ia, oa), (ia, sra), (oa, sra)] {
                assert!(dot(u, v).abs() < 1e-15);
            }
            for u in [ia, oa, sra] {
                assert!((dot(u, u) - 1.0).abs() < 1e-15);
            }
            // IA × SRA = OA (the gyro's convention).
            let c = cross(ia, sra);
            for k in 0..3 {
                assert!((c[k] - oa[k]).abs() < 1e-15);
            }
        }
        // Horizontal east IA: OA down, SRA south (the stage-1 gyro).
        let [ia, oa, sra] = Mount {
            azimuth_deg: 90.0,
            elevation_deg: 0.0,
        }
        .axes();
        assert!((ia[1] - 1.0).abs() < 1e-15 && (oa[2] - 1.0).abs() < 1e-15);
        assert!((sra[0] + 1.0).abs() < 1e-15);
        // Vertical IA points up (−z).
        let ia = Mount {
            azimuth_deg: 0.0,
            elevation_deg: 90.0,
        }
        .input_axis();
        assert!((ia[2] + 1.0).abs() < 1e-15);
    }
}
