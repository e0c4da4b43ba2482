#!/usr/bin/env python3
"""Same-run peer for padsim's ground synthesis: what a numpy user gets for streaming noise.

Times, on 2^25 samples at 1 kHz, numpy's `standard_normal` followed by `scipy.signal.lfilter`
through the 4th-order Kanai-Tajimi x Clough-Penzien ground filter of ../shared/perf/peers.py
(the shared baseline: about 55 M samples/s on this machine), and prints samples/s (best and
median of the repeats). Run it immediately before or after
`cargo bench -p padsim-ground --bench synth` and compare the two in the same sitting:

    python3 tools/perf/synth_peer.py [repeats]

Measurement only (needs numpy and scipy); never run in CI.
"""
import os
import sys
import time

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np
import scipy.signal as sig


def ground_filter(fs):
    """The shared baseline's filter (peers.py), normalised to unit output variance."""
    wg, zg, wf, zf = 15.6, 0.6, 1.6, 0.6
    num = np.polymul([2 * zg * wg, wg ** 2], [1.0, 0.0, 0.0])
    den = np.polymul([1.0, 2 * zg * wg, wg ** 2], [1.0, 2 * zf * wf, wf ** 2])
    z, p, k = sig.tf2zpk(num, den)
    zd, pd, kd = sig.bilinear_zpk(z, p, k, fs)
    sos = sig.zpk2sos(zd, pd, kd)
    imp = np.zeros(2 ** 18)
    imp[0] = 1.0
    g = 1.0 / np.sqrt(float(np.sum(sig.sosfilt(sos, imp) ** 2)))
    b, a = sig.zpk2tf(zd, pd, kd * g)
    return np.real(b), np.real(a)


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    n = 2 ** 25
    b, a = ground_filter(1000.0)
    rng = np.random.default_rng(1)
    rates = []
    for _ in range(repeats):
        t = time.perf_counter()
        y = sig.lfilter(b, a, rng.standard_normal(n))
        rates.append(n / (time.perf_counter() - t))
    rates.sort()
    print(f"numpy standard_normal + lfilter (4th order), 2^25 samples at 1 kHz: "
          f"best {rates[-1]:.3e} samples/s, median {rates[len(rates) // 2]:.3e} samples/s "
          f"(variance {float(np.var(y)):.4f}, target 1)")


if __name__ == "__main__":
    main()
