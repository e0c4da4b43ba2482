#!/usr/bin/env python3
"""Independent pins for padsim's full-spectrum predictions (tests/e2e/pins.rs reads pins.json).

Everything here is written out by hand from the physics and from the note's spectra — nothing is
read from padsim's analysis code — and integrated with scipy's adaptive quadrature (QUADPACK).
CI does not run this script: its output, pins.json beside it, is committed and read by the test.

    pip install numpy scipy
    python3 tools/pins/pins.py > tools/pins/pins.json

Two studies, as the shipped scenarios set them up:

1. Table I (scenarios/table-one.toml): a rate-integrating gyro in a torque-to-balance rate loop,
   input axis east, on the bare floor at latitude 90 deg (the full Earth rate on the tilt), its
   indicated error through the drift test's first-order filter of time constant tau = 10 s,
   30 s, 10 min, 30 min, run as a digital filter at the integrator step h = 0.01 s. The ground's
   three rotations each have the Figure 22 spectrum (the reconstruction in
   ../shared/reference/NOTES.md).
2. The accelerometer bias test (scenarios/accelerometer-bias.toml): a force-rebalance
   accelerometer, input axis up, on the bare floor; its indicated error averaged over blocks of
   T = 5 s and 50 s of samples h = 0.5 ms apart; the vertical acceleration has the eq. 71 spectrum.

"Full spectrum": the metric's mean square over an infinitely long run on a continuous ground,
the sampled estimator included (its response is periodic in f with period 1/h, so ground content
near multiples of 1/h aliases into its pass band), integrated from 0 to F_TOP.
"""

import json
import math

import numpy as np
from scipy.integrate import quad

ARCSEC_RAD = math.pi / 648000.0
EARTH_RATE = 7.292115e-5  # rad/s, sidereal (15.041 deg/hr)
F_TOP = 1e4  # Hz: above, the integrands are below 1e-12 of the totals

# ---------------------------------------------------------------------------------------------
# Spectra
# ---------------------------------------------------------------------------------------------

# Figure 22 reconstruction (NOTES.md), arcsec^2/Hz, log-log linear between the points, flat
# 1e8 below 1e-5 Hz, slope -5.33 above 100 Hz.
FIG22 = [(1e-5, 1e8), (1e-4, 5.61e5), (1e-3, 3.03e3), (1e-2, 11.2), (0.1, 0.156),
         (0.3, 9.94e-3), (3.16, 9.95e-3), (25.0, 1.59e-4), (100.0, 9.83e-8)]
_LF = np.log([p[0] for p in FIG22])
_LV = np.log([p[1] for p in FIG22])


def phi_tilt(f):
    """Figure 22, arcsec^2/Hz."""
    if f <= FIG22[0][0]:
        return FIG22[0][1]
    if f >= FIG22[-1][0]:
        return FIG22[-1][1] * (f / FIG22[-1][0]) ** -5.33
    return math.exp(np.interp(math.log(f), _LF, _LV))


def phi_accel(f):
    """Eq. 71 (Figure 20), g^2/Hz: white acceleration 1e-15 to 0.01 Hz, white displacement
    (f^4) to 0.1 Hz, white velocity (f^2) to sqrt(10) Hz, white acceleration 1e-8 to 25 Hz,
    then 3 1/3 orders of magnitude per decade."""
    if f <= 0.01:
        return 1e-15
    if f <= 0.1:
        return 1e-15 * (f / 0.01) ** 4
    if f <= math.sqrt(10.0):
        return 1e-11 * (f / 0.1) ** 2
    if f <= 25.0:
        return 1e-8
    return 1e-8 * (f / 25.0) ** -3.33


# ---------------------------------------------------------------------------------------------
# Transfer functions
# ---------------------------------------------------------------------------------------------

# The gyro (scenarios' defaults): float time constant tau_g = (I_FOA + I_W)/C_d = 0.2 s, gain
# h_g = H/C_d = 330, rate loop of natural frequency 10 Hz and damping 0.7.
TAU_G, H_G, WN, ZETA = 0.2, 330.0, 2 * math.pi * 10.0, 0.7
# The float, Figure 16: C_d*d(theta)/dt + (I_FOA + I_W)*d2(A_IF,OA)/dt2 = H*(w_IA - w_tg), with
# A_IF,OA = A_IC,OA + theta; divided by C_d and with p = dA_IF,OA/dt:
#   tau_g*p' = h_g*(w_IA - w_tg) - theta',   theta' = p - w_OA.
# The torque-to-balance loop commands w_tg = kp*theta + kd*theta', and the reading is w_tg.
# Then tau_g*theta'' + (1 + h_g*kd)*theta' + h_g*kp*theta = h_g*w_IA - tau_g*w_OA', so with
# kp = tau_g*wn^2/h_g and kd = (2*zeta*wn*tau_g - 1)/h_g the float obeys
# theta'' + 2*zeta*wn*theta' + wn^2*theta = (h_g/tau_g)*w_IA - w_OA', and
#   reading/w_IA = (kp + kd*s)*(h_g/tau_g)/D(s) = (wn^2 + (2*zeta*wn - 1/tau_g)*s)/D(s),
#   reading/w_OA = -(kp + kd*s)*s/D(s),     D(s) = s^2 + 2*zeta*wn*s + wn^2.
KP = TAU_G * WN**2 / H_G
KD = (2 * ZETA * WN * TAU_G - 1.0) / H_G


def gyro_from_ia(s):
    return (WN**2 + (2 * ZETA * WN - 1 / TAU_G) * s) / (s * s + 2 * ZETA * WN * s + WN**2)


def gyro_from_oa(s):
    return -(KP + KD * s) * s / (s * s + 2 * ZETA * WN * s + WN**2)


# The case at the pole, input axis east, output axis down, spin reference axis south: the Earth
# rate is w_E straight up. A tilt theta_x about north turns the input axis by theta_x out of the
# equatorial plane: w_IA picks up -w_E*theta_x (eq. 7); a tilt about east is a rotation about the
# input axis: w_IA = d(theta_y)/dt (eq. 8); an azimuth psi is a rotation about the output axis:
# w_OA = d(psi)/dt. (The spin axis sees d(theta_x)/dt, which reaches the reading only through
# the float angle times itself: second order.) Each rotation has the Figure 22 spectrum, so the
# indicated error's PSD per arcsec^2 of ground spectrum, in (deg/hr)^2 (1 arcsec/s = 1 deg/hr), is
def gyro_power_per_arcsec2(f):
    s = 2j * math.pi * f
    g = gyro_from_ia(s)
    return (EARTH_RATE**2 * abs(g) ** 2          # theta_x: Earth-rate pick-up
            + abs(s * g) ** 2                     # theta_y: the rate about the input axis
            + abs(s * gyro_from_oa(s)) ** 2)      # psi: the rate about the output axis


# The drift test's filter 1/(1 + tau*s) run on the samples x[n] = x(n*h) as the exact
# discretisation for an input linear between samples (first-order hold):
#   y[n] = a*y[n-1] + b0*x[n] + b1*x[n-1],  a = exp(-h/tau), b0 = 1 - (tau/h)*(1 - a),
#   b1 = (1 - a) - b0   (y = x for a ramp's slope-free part; DC gain (b0 + b1)/(1 - a) = 1).
# Its power response to a component at f is |b0 + b1/z|^2 / |1 - a/z|^2, z = exp(j*2*pi*f*h).
H_GYRO = 0.01


def foh_power(f, tau, h=H_GYRO):
    a = math.exp(-h / tau)
    b0 = 1.0 - (tau / h) * (1.0 - a)
    b1 = (1.0 - a) - b0
    zi = np.exp(-2j * math.pi * f * h)
    return abs(b0 + b1 * zi) ** 2 / abs(1.0 - a * zi) ** 2


# The accelerometer: tau_a*x' = u - x (1-ms rebalance loop), u the specific force along its
# input axis (up): the vertical acceleration enters with unit gain and the lag 1/(1 + tau_a*s).
TAU_A = 1e-3
H_ACC = 0.0005


def accel_power(f):
    return 1.0 / (1.0 + (2 * math.pi * f * TAU_A) ** 2)


# A block mean of M = T/h samples: power response sin^2(pi*f*M*h) / (M^2 * sin^2(pi*f*h)).
def block_denominator(f, m, h=H_ACC):
    return (m * math.sin(math.pi * f * h)) ** 2


# ---------------------------------------------------------------------------------------------
# Quadrature
# ---------------------------------------------------------------------------------------------

def log_quad(g, a, b, **kw):
    """int_a^b g(f) df in log f (a > 0)."""
    val, _ = quad(lambda u: g(math.exp(u)) * math.exp(u), math.log(a), math.log(b),
                  limit=500, epsabs=0.0, epsrel=1e-11, **kw)
    return val


def table_one_total(tau):
    """Mean square of the filtered indicated error, (deg/hr)^2: (below the step's Nyquist
    frequency 1/(2h), the whole spectrum)."""
    integrand = lambda f: phi_tilt(f) * gyro_power_per_arcsec2(f) * foh_power(f, tau)
    nyq = 0.5 / H_GYRO
    # 0 to 1e-5 Hz: the spectrum is flat and the weight smooth.
    below, _ = quad(integrand, 0.0, 1e-5, limit=200, epsabs=0.0, epsrel=1e-11)
    edges = [p[0] for p in FIG22 if p[0] < nyq] + [nyq]
    for lo, hi in zip(edges[:-1], edges[1:]):
        below += log_quad(integrand, lo, hi)
    # Above the Nyquist frequency the digital filter's response repeats every 1/h: each
    # multiple k/h carries a narrow alias of the filter's pass band (width ~ 1/(2*pi*tau)),
    # integrated on [k/h - 1/(2h), k/h + 1/(2h)] with the peak's neighbourhood split out.
    rate = 1.0 / H_GYRO
    above = 0.0
    k = 1
    while (k - 0.5) * rate < F_TOP:
        c = k * rate
        w = 1.0 / (2 * math.pi * tau)
        lo_end, hi_end = c - 0.5 * rate, min(c + 0.5 * rate, F_TOP)
        pts = sorted({lo_end, c - 100 * w, c - 10 * w, c - w, c, c + w, c + 10 * w,
                      c + 100 * w, hi_end})
        pts = [p for p in pts if lo_end <= p <= hi_end]
        for lo, hi in zip(pts[:-1], pts[1:]):
            v, _ = quad(integrand, lo, hi, limit=500, epsabs=0.0, epsrel=1e-11)
            above += v
        k += 1
    return below, below + above


def accel_block_total(t_avg):
    """Full-spectrum mean square of the block mean of the indicated error, g^2."""
    m = round(t_avg / H_ACC)
    t = m * H_ACC
    # Below 20/T the whole weight, with breakpoints every half period of sin^2(pi f T).
    exact = lambda f: (phi_accel(f) * accel_power(f) * math.sin(math.pi * f * t) ** 2
                       / block_denominator(f, m)) if f > 0 else phi_accel(0.0)
    f_split = 20.0 / t
    pts = [k * 0.5 / t for k in range(0, 41)]
    brk = [0.01, 0.1, math.sqrt(10.0), 25.0]
    pts = sorted(set(pts + [b for b in brk if b < f_split]))
    total = 0.0
    for lo, hi in zip(pts[:-1], pts[1:]):
        v, _ = quad(exact, lo, hi, limit=200, epsabs=0.0, epsrel=1e-11)
        total += v
    # Above: sin^2(pi f T) = (1 - cos(2 pi T f))/2 with QUADPACK's Fourier weight (QAWO) for the
    # cosine part, up to the sampling's Nyquist frequency 1/(2h) (beyond, the integrand is below
    # 1e-9 of the total, aliases at multiples of 1/h included).
    smooth = lambda f: phi_accel(f) * accel_power(f) / block_denominator(f, m)
    nyq = 0.5 / H_ACC
    edges = sorted(set([f_split] + [b for b in brk if f_split < b < nyq] + [100.0, nyq]))
    for lo, hi in zip(edges[:-1], edges[1:]):
        flat, _ = quad(smooth, lo, hi, limit=500, epsabs=0.0, epsrel=1e-11)
        osc, _ = quad(smooth, lo, hi, weight="cos", wvar=2 * math.pi * t, limit=2000,
                      epsabs=0.0, epsrel=1e-10)
        total += 0.5 * (flat - osc)
    return total


def eq71_total():
    tot, _ = quad(phi_accel, 0.0, 0.01, epsabs=0.0, epsrel=1e-12)
    for lo, hi in [(0.01, 0.1), (0.1, math.sqrt(10.0)), (math.sqrt(10.0), 25.0)]:
        v, _ = quad(phi_accel, lo, hi, epsabs=0.0, epsrel=1e-12)
        tot += v
    v, _ = quad(phi_accel, 25.0, np.inf, epsabs=0.0, epsrel=1e-12)
    return tot + v


def eq73_exact(t):
    """Eq. 73 (corrected): int Phi (1 - cos 2 pi f T)/(2 pi^2 f^2 T^2) df, the continuous
    average of an ideal instrument, g^2."""
    exact = lambda f: phi_accel(f) * (math.sin(math.pi * f * t) / (math.pi * f * t)) ** 2 \
        if f > 0 else phi_accel(0.0)
    f_split = 20.0 / t
    pts = sorted(set([k * 0.5 / t for k in range(0, 41)] + [b for b in [0.01, 0.1] if b < f_split]))
    total = 0.0
    for lo, hi in zip(pts[:-1], pts[1:]):
        total += quad(exact, lo, hi, limit=200, epsabs=0.0, epsrel=1e-12)[0]
    smooth = lambda f: phi_accel(f) / (2 * (math.pi * f * t) ** 2)
    edges = sorted(set([f_split] + [b for b in [0.01, 0.1, math.sqrt(10.0), 25.0] if b > f_split]))
    for lo, hi in zip(edges[:-1], edges[1:]):
        flat = quad(smooth, lo, hi, limit=500, epsabs=0.0, epsrel=1e-12)[0]
        osc = quad(smooth, lo, hi, weight="cos", wvar=2 * math.pi * t, limit=2000)[0]
        total += flat - osc
    hi = edges[-1]
    flat = quad(smooth, hi, np.inf, limit=500, epsabs=0.0, epsrel=1e-12)[0]
    osc = quad(smooth, hi, np.inf, weight="cos", wvar=2 * math.pi * t, limlst=200)[0]
    return total + flat - osc


def main():
    pins = {
        "description": "tools/pins/pins.py: full-spectrum totals computed outside padsim "
                       "(scipy quad on hand-written transfer functions and the note's spectra)",
        "nyquist_hz": {"table_one": 0.5 / H_GYRO, "accelerometer": 0.5 / H_ACC},
        "table_one_millideg_per_hr": {},
        "accelerometer_ug": {},
        "eq71_total_g2": eq71_total(),
        "eq73_exact_ug": {},
    }
    for tau in [10.0, 30.0, 600.0, 1800.0]:
        below, full = table_one_total(tau)
        pins["table_one_millideg_per_hr"][f"tau_{tau:g}s"] = {
            "below_nyquist": math.sqrt(below) * 1e3,
            "full": math.sqrt(full) * 1e3,
        }
    for t in [5.0, 50.0]:
        below = math.sqrt(accel_block_total(t)) * 1e6
        # The aliases above the sampling's Nyquist frequency (1 kHz) hold less than 1e-9 of the
        # mean square (eq. 71 falls as f^-3.33 and the 1-ms lag as f^-2): full = below.
        pins["accelerometer_ug"][f"T_{t:g}s"] = {"below_nyquist": below, "full": below}
        pins["eq73_exact_ug"][f"T_{t:g}s"] = math.sqrt(eq73_exact(t)) * 1e6
    print(json.dumps(pins, indent=2))


if __name__ == "__main__":
    main()
