//! Frame, sign and unit conventions shared by every design, and the small-angle kinematics of
//! an instrument riding on a platform.
//!
//! # Frame
//! The local frame is NED-like: **x north, y east, z down**, right-handed. A platform's
//! attitude is the small rotation `θ = (θx, θy, ψ)` (rad) that carries the local level frame
//! into the platform's frame: `θx` about north, `θy` about east, `ψ` about down (azimuth). To
//! first order the platform's axes in local coordinates are `e_i' = e_i + θ × e_i`, so
//!
//! - a positive `θx` moves `e_y` to `(−ψ, 1, θx)`: the east end of the platform dips down;
//! - a positive `θy` moves `e_x` to `(1, ψ, −θy)`: the north end rises;
//! - a positive `ψ` turns north towards east.
//!
//! # Ground channels
//! In the order of `padsim_ground::Channel::ALL` ([`GROUND_CHANNELS`]): acceleration along x,
//! y, z (m/s²), tilt about x (north), tilt about y (east), azimuth about z (rad). Tilts are the
//! ground's normal relative to the true vertical (the note's θ₀, Figure 4).
//!
//! # Specific force (what a level vial or an accelerometer feels)
//! The specific force is `f = a − g_vec` with `g_vec = (0, 0, g)` (gravity points down, +z). In
//! the platform frame, to first order in the small angles and the accelerations,
//!
//! ```text
//! f_p = f − θ × f = (a_x + g·θy,  a_y − g·θx,  a_z − g)        (m/s²)
//! ```
//!
//! (at rest and level an accelerometer along z reads −g, "up"). A level vial (or
//! accelerometer) along the platform's **east** axis therefore measures the tilt about
//! **north** as `−f_py/g = θx − a_y/g`, and one along the **north** axis measures the tilt about
//! **east** as `f_px/g = θy + a_x/g` ([`apparent_tilt`]). A horizontal acceleration `a` is
//! indistinguishable from a tilt `∓a/g`: that is the level vial's (and the note's, Section I)
//! fundamental limitation.
//!
//! # Earth rate seen by a gyro
//! With latitude λ the Earth rate in the local frame is `Ω = ω_E (cos λ, 0, −sin λ)` (north
//! component, and an *up* component, which is −z), `ω_E` = [`EARTH_RATE_RAD_S`]. An instrument
//! axis `e` fixed to the platform points along `e + θ × e` in local coordinates, so it senses
//!
//! ```text
//! ω_IA = (e + θ × e) · (Ω + ω) ≈ e·Ω + (θ × e)·Ω + e·ω     (first order)
//! ```
//!
//! with `ω` the platform's own angular rate relative to the local frame. For the east axis
//! `e = e_y`, `θ × e_y = (−ψ, 0, θx)`, so the misalignment pick-up is
//! `−ω_E (ψ cos λ + θx sin λ)` and the rate term is `θ̇y` ([`input_axis_rate`]). At the pole a
//! tilt about north picks up the full 15.04 deg/hr per radian (7.29e-5 (deg/hr)/arcsec), the
//! note's worst case (eq. 7).

/// Latitude of the note's test station (deg, north): Cambridge, Mass. (the NASA Electronics
/// Research Center's Kendall Square laboratory), 42.4° N. The default site's latitude.
pub const NOTE_SITE_LATITUDE_DEG: f64 = 42.4;
/// Standard gravity (m/s²).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;
/// Earth's rotation rate relative to inertial space, ω_E (rad/s; 15.041 deg/hr).
pub const EARTH_RATE_RAD_S: f64 = 7.292_115e-5;
/// One second of arc (rad).
pub const ARCSEC_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);
/// One degree per hour (rad/s). (1 arcsec/s is exactly 1 deg/hr.)
pub const DEG_PER_HR_RAD_S: f64 = ARCSEC_RAD;
/// One micro-g (m/s²), with g = [`STANDARD_GRAVITY_M_S2`].
pub const MICRO_G_M_S2: f64 = 1e-6 * STANDARD_GRAVITY_M_S2;

/// Number of ground channels.
pub const GROUND_CHANNEL_COUNT: usize = 6;
/// Index of the north acceleration channel (m/s²).
pub const ACCEL_X: usize = 0;
/// Index of the east acceleration channel (m/s²).
pub const ACCEL_Y: usize = 1;
/// Index of the down acceleration channel (m/s²).
pub const ACCEL_Z: usize = 2;
/// Index of the tilt about north (rad).
pub const TILT_X: usize = 3;
/// Index of the tilt about east (rad).
pub const TILT_Y: usize = 4;
/// Index of the azimuth about down (rad).
pub const AZIMUTH_Z: usize = 5;
/// Names of the ground channels in stream order (the order of `padsim_ground::Channel::ALL`),
/// with their SI units.
pub const GROUND_CHANNELS: [(&str, &str); GROUND_CHANNEL_COUNT] = [
    ("accel_x", "m/s^2"),
    ("accel_y", "m/s^2"),
    ("accel_z", "m/s^2"),
    ("tilt_x", "rad"),
    ("tilt_y", "rad"),
    ("azimuth_z", "rad"),
];

/// The Earth-rate vector in the local frame at latitude `latitude_rad`:
/// `ω_E (cos λ, 0, −sin λ)` (rad/s).
pub fn earth_rate_local(latitude_rad: f64) -> [f64; 3] {
    [
        EARTH_RATE_RAD_S * latitude_rad.cos(),
        0.0,
        -EARTH_RATE_RAD_S * latitude_rad.sin(),
    ]
}

/// A horizontal unit vector at `azimuth_rad` from north towards east: `(cos α, sin α, 0)`.
pub fn horizontal_axis(azimuth_rad: f64) -> [f64; 3] {
    [azimuth_rad.cos(), azimuth_rad.sin(), 0.0]
}

/// Cross product `a × b`.
#[inline]
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Dot product `a · b`.
#[inline]
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Specific force in the platform frame (m/s²), first order in the small attitude `θ` and the
/// acceleration `a`: `(a_x + g θy, a_y − g θx, a_z − g)`. See the module doc.
#[inline]
pub fn specific_force(accel_m_s2: [f64; 3], attitude_rad: [f64; 3]) -> [f64; 3] {
    let g = STANDARD_GRAVITY_M_S2;
    [
        accel_m_s2[0] + g * attitude_rad[1],
        accel_m_s2[1] - g * attitude_rad[0],
        accel_m_s2[2] - g,
    ]
}

/// The tilts a level vial (or accelerometer) reads on the platform, `[about north, about east]`
/// (rad): `[θx − a_y/g, θy + a_x/g]`. A level vial along the east axis reads the first, one
/// along the north axis the second.
#[inline]
pub fn apparent_tilt(accel_m_s2: [f64; 3], attitude_rad: [f64; 3]) -> [f64; 2] {
    let g = STANDARD_GRAVITY_M_S2;
    [
        attitude_rad[0] - accel_m_s2[1] / g,
        attitude_rad[1] + accel_m_s2[0] / g,
    ]
}

/// One of a platform's two leveling axes, with the ground channels that drive it: the tilt
/// about north (`X`, attitude component 0) is read together with the acceleration along east,
/// the tilt about east (`Y`, component 1) with the acceleration along north
/// ([`apparent_tilt`]: `θx − a_y/g`, `θy + a_x/g`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LevelingAxis {
    /// Tilt about north (θx).
    X,
    /// Tilt about east (θy).
    Y,
}

impl LevelingAxis {
    /// Both axes, `X` first.
    pub const BOTH: [LevelingAxis; 2] = [LevelingAxis::X, LevelingAxis::Y];

    /// The attitude component (0 for `X`, 1 for `Y`).
    pub fn index(self) -> usize {
        match self {
            LevelingAxis::X => 0,
            LevelingAxis::Y => 1,
        }
    }

    /// `"x"` or `"y"` (for block and parameter names).
    pub fn name(self) -> &'static str {
        match self {
            LevelingAxis::X => "x",
            LevelingAxis::Y => "y",
        }
    }

    /// The ground tilt channel of this axis ([`TILT_X`] or [`TILT_Y`]).
    pub fn tilt_channel(self) -> usize {
        match self {
            LevelingAxis::X => TILT_X,
            LevelingAxis::Y => TILT_Y,
        }
    }

    /// The horizontal acceleration component `c` (0 north, 1 east; also the ground channel)
    /// that reads as this axis's tilt, and its sign `σ`: the apparent tilt is `θ + σ·a_c/g`
    /// (`X`: `(ACCEL_Y, −1)`, `Y`: `(ACCEL_X, +1)`), and a level sensor (accelerometer) along
    /// the horizontal axis `c` reads it as `σ·f_c/g`.
    pub fn tilt_accel(self) -> (usize, f64) {
        match self {
            LevelingAxis::X => (ACCEL_Y, -1.0),
            LevelingAxis::Y => (ACCEL_X, 1.0),
        }
    }

    /// The unit vector along the axis (north for `X`, east for `Y`), local coordinates.
    pub fn unit(self) -> [f64; 3] {
        match self {
            LevelingAxis::X => [1.0, 0.0, 0.0],
            LevelingAxis::Y => [0.0, 1.0, 0.0],
        }
    }
}

/// The rate sensed about a platform-fixed axis `axis` (unit vector in platform coordinates at
/// nominal orientation): `(e + θ × e)·Ω + e·ω` (rad/s), first order. `earth_rate` is
/// [`earth_rate_local`], `rate_rad_s` the platform's angular rate relative to the local frame.
#[inline]
pub fn input_axis_rate(
    axis: [f64; 3],
    attitude_rad: [f64; 3],
    rate_rad_s: [f64; 3],
    earth_rate: [f64; 3],
) -> f64 {
    dot(axis, earth_rate) + dot(cross(attitude_rad, axis), earth_rate) + dot(axis, rate_rad_s)
}

/// The coefficients `(k_att, k_rate)` of the linear map `δω_IA = k_att·θ + k_rate·ω` of
/// [`input_axis_rate`] minus its nominal value `e·Ω`: `k_att = e × Ω` (because
/// `(θ × e)·Ω = θ·(e × Ω)`) and `k_rate = e`.
pub fn input_axis_coefficients(axis: [f64; 3], earth_rate: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    (cross(axis, earth_rate), axis)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn east_axis_pickup_matches_the_closed_form() {
        // −ω_E (ψ cos λ + θx sin λ) + θ̇y for e = east.
        let lat = 42.4f64.to_radians();
        let om = earth_rate_local(lat);
        let th = [3e-6, -2e-6, 5e-6];
        let w = [1e-7, 2e-7, -3e-7];
        let e = horizontal_axis(std::f64::consts::FRAC_PI_2);
        let got = input_axis_rate(e, th, w, om) - dot(e, om);
        let want = -EARTH_RATE_RAD_S * (th[2] * lat.cos() + th[0] * lat.sin()) + w[1];
        assert!(
            (got - want).abs() < 1e-20 + 1e-12 * want.abs(),
            "{got} vs {want}"
        );
        let (ka, kr) = input_axis_coefficients(e, om);
        let lin = dot(ka, th) + dot(kr, w);
        assert!((lin - want).abs() < 1e-12 * want.abs());
    }

    #[test]
    fn small_rotation_moves_east_axis_as_documented() {
        let th = [1e-3, 2e-3, 3e-3];
        let ey = [0.0, 1.0, 0.0];
        let c = cross(th, ey);
        assert_eq!(c, [-3e-3, 0.0, 1e-3]); // e_y -> (−ψ, 1, θx)
        let ex = [1.0, 0.0, 0.0];
        assert_eq!(cross(th, ex), [0.0, 3e-3, -2e-3]); // e_x -> (1, ψ, −θy)
    }

    #[test]
    fn pole_worst_case_is_full_earth_rate_per_radian() {
        let om = earth_rate_local(std::f64::consts::FRAC_PI_2);
        let e = horizontal_axis(std::f64::consts::FRAC_PI_2);
        let (ka, _) = input_axis_coefficients(e, om);
        // Tilt about north picks up −ω_E per radian.
        assert!((ka[0] + EARTH_RATE_RAD_S).abs() < 1e-18);
        // 1 arcsec -> 7.29e-5 deg/hr (NOTES.md: 7.29e-5 with the sidereal rate)
        let per_arcsec = EARTH_RATE_RAD_S * ARCSEC_RAD / DEG_PER_HR_RAD_S;
        assert!((per_arcsec - 7.292e-5).abs() < 1e-8, "{per_arcsec}");
    }

    #[test]
    fn leveling_axes_name_the_acceleration_that_reads_as_their_tilt() {
        // apparent_tilt is θ + σ·a_c/g with (c, σ) = tilt_accel(), and a sensor along the
        // horizontal c reads it as σ·f_c/g.
        let g = STANDARD_GRAVITY_M_S2;
        let th = [2e-6, -3e-6, 0.0];
        for axis in LevelingAxis::BOTH {
            let (c, sigma) = axis.tilt_accel();
            let mut a = [0.0; 3];
            a[c] = 4e-5;
            let want = apparent_tilt(a, th)[axis.index()];
            assert!((th[axis.index()] + sigma * a[c] / g - want).abs() < 1e-20);
            assert!((sigma * specific_force(a, th)[c] / g - want).abs() < 1e-20);
            assert_eq!(axis.tilt_channel(), TILT_X + axis.index());
            assert_eq!(axis.unit()[axis.index()], 1.0);
        }
    }

    #[test]
    fn acceleration_is_indistinguishable_from_tilt() {
        let g = STANDARD_GRAVITY_M_S2;
        let a = [0.0, 1e-4 * g, 0.0];
        let tilt = apparent_tilt(a, [0.0; 3]);
        let tilt2 = apparent_tilt([0.0; 3], [-1e-4, 0.0, 0.0]);
        assert!((tilt[0] - tilt2[0]).abs() < 1e-18);
        let f = specific_force([0.0; 3], [1e-4, 0.0, 0.0]);
        assert!((-f[1] / g - 1e-4).abs() < 1e-18);
        let f = specific_force([0.0; 3], [0.0, 1e-4, 0.0]);
        assert!((f[0] / g - 1e-4).abs() < 1e-18);
    }
}
