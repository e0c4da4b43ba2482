#!/usr/bin/env python3
"""The Python peers of tools/peers/run.sh, on the systems and inputs padsim exported.

    python3 peers.py DIR [N] [REPEATS] [N_MIT]

DIR holds what `perf_compare` (the LTI test systems of crates/dynamics/examples/perf_systems.rs,
n = 4, 8, 16, and their unit white input) and `peers_mit` (the MIT level-vial loop's ground
inputs and padsim's outputs) wrote. On the first N steps (default 1e5) of the LTI input, times
`scipy.signal.lsim` and `control.forced_response` (both first-order hold, as their defaults),
on the first N_MIT steps (default 2e4) of the MIT inputs `control.input_output_response` of
the loop written as a python-control nonlinear system (what a Python engineer would script:
default solver settings; and with the solver's step held to the input's sampling), and checks every output against a reference with the same hold:

- FOH (lsim, forced_response, input_output_response, whose right-hand side interpolates the
  input linearly): the exact map of an input linear between samples ([`reference`]);
- ZOH (padsim's `run_inputs`): the exact ZOH discretisation run by `dlsim`.

Prints one line per measurement (parsed by tools/peers/report.py):

    py <n> <steps/s median> <steps/s best> <method> <max|dy|/max|y|>
    py-mit <method> <steps/s median> <steps/s best> <max|dy|/max|y|> <steps>
    check-mit padsim-<method> <max|dy|/max|y|> <steps>

Measurement only; never run in CI. BLAS threads are pinned to 1 (as the shared baseline does).
"""
import json
import os
import sys
import time

for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402
from scipy import signal  # noqa: E402
from scipy.linalg import expm  # noqa: E402
import control  # noqa: E402

H_LTI = 1e-3  # perf_systems' step


def load(d, name, shape=None):
    v = np.fromfile(os.path.join(d, name), dtype="<f8")
    return v if shape is None else v.reshape(shape)


def rel_err(y, ref):
    y = np.asarray(y, dtype=float).reshape(ref.shape)
    return float(np.max(np.abs(y - ref)) / np.max(np.abs(ref)))


def reference(a, b, c, d, u, h, method):
    """The exact response of (A, B, C, D) to the samples `u` (steps x inputs) held as `method`
    says, at the sample times (steps x outputs).

    'zoh': `cont2discrete(..., 'zoh')` run by `dlsim`. 'foh' (the input linear between samples,
    as lsim, forced_response and an ODE solver's interpolated input see it): the map
    x[k+1] = Φx[k] + (Γ₁ − Γ₂)u[k] + Γ₂u[k+1] from the exponential of the augmented matrix
    [[A h, B h, 0], [0, 0, I], [0, 0, 0]] (Φ, Γ₁, Γ₂ its first block row), run here.
    (scipy's `cont2discrete(..., 'foh')` is the non-causal triangle hold, a different system:
    0.7 % from lsim on these inputs.)
    """
    u = np.asarray(u, dtype=float).reshape(len(u), -1)
    if method == "zoh":
        ad, bd, cd, dd, _ = signal.cont2discrete((a, b, c, d), h, method="zoh")
        _, y, _ = signal.dlsim((ad, bd, cd, dd, h), u)
        return np.asarray(y).reshape(len(u), -1)
    n, m = a.shape[0], u.shape[1]
    big = np.zeros((n + 2 * m, n + 2 * m))
    big[:n, :n] = a * h
    big[:n, n:n + m] = b * h
    big[n:n + m, n + m:] = np.eye(m)
    e = expm(big)
    phi, g1, g2 = e[:n, :n], e[:n, n:n + m], e[:n, n + m:]
    g0 = g1 - g2
    x = np.zeros(n)
    y = np.empty((len(u), c.shape[0]))
    for k in range(len(u)):
        y[k] = c @ x + d @ u[k]
        if k + 1 < len(u):
            x = phi @ x + g0 @ u[k] + g2 @ u[k + 1]
    return y


def timed(fn, n_steps, repeats):
    rates, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        rates.append(n_steps / (time.perf_counter() - t0))
    rates.sort()
    return rates[len(rates) // 2], rates[-1], out


def lti(d, n_steps, repeats):
    u = load(d, "u.f64")[:n_steps]
    t = np.arange(n_steps) * H_LTI
    for n in (4, 8, 16):
        a = load(d, f"n{n}_A_T.f64", (n, n)).T  # the file holds A column-major
        b = load(d, f"n{n}_B.f64", (n, 1))
        c = load(d, f"n{n}_C.f64", (2, n))
        dd = load(d, f"n{n}_D.f64", (2, 1))
        ref = reference(a, b, c, dd, u, H_LTI, "foh")
        sys_c = control.ss(a, b, c, dd)
        for label, fn, pick in (
            ("scipy.signal.lsim", lambda: signal.lsim((a, b, c, dd), u, t), lambda r: r[1]),
            ("control.forced_response", lambda: control.forced_response(sys_c, t, u),
             lambda r: np.asarray(r.outputs).T),
        ):
            med, best, out = timed(fn, n_steps, repeats)
            print(f"py {n} {med:.4e} {best:.4e} {label} {rel_err(pick(out), ref):.2e}", flush=True)


def mit(d, n_steps, repeats):
    meta = json.load(open(os.path.join(d, "mit.json")))
    tau1, t_id, k, h = (meta[x] for x in ("tau1_s", "inertia_over_damping_s",
                                           "loop_gain_per_s", "step_s"))
    n_all = meta["n"]
    u_all = load(d, "mit_u.f64", (n_all, 2))  # θx (rad), a_y/g
    # x = [v, φ, ω]: τ₁v̇ = θ − φ − a_y/g − v, φ̇ = ω, (I/C)ω̇ = K·v − ω; δ = θ − φ.
    a = np.array([[-1 / tau1, -1 / tau1, 0.0], [0.0, 0.0, 1.0], [k / t_id, 0.0, -1 / t_id]])
    b = np.array([[1 / tau1, -1 / tau1], [0.0, 0.0], [0.0, 0.0]])
    c = np.array([[0.0, -1.0, 0.0]])
    dd = np.array([[1.0, 0.0]])
    # padsim's outputs, all N steps, against the exact ZOH map.
    ref_zoh = reference(a, b, c, dd, u_all, h, "zoh")
    for method in ("zoh", "rk4"):
        y = load(d, f"mit_{method}_y.f64")
        print(f"check-mit padsim-{method} {rel_err(y, ref_zoh):.2e} {n_all}", flush=True)

    def updfcn(t, x, u, params):
        v, phi, w = x
        return [(u[0] - phi - u[1] - v) / tau1, w, (k * v - w) / t_id]

    def outfcn(t, x, u, params):
        return [u[0] - x[1]]

    sys_nl = control.nlsys(updfcn, outfcn, inputs=2, outputs=1, states=3, name="mit")
    u = u_all[:n_steps]
    t = np.arange(n_steps) * h
    ref_foh = reference(a, b, c, dd, u, h, "foh")
    # As scripted (solve_ivp's RK45 with its default tolerances, free to step over many input
    # samples), and with the solver held to the input's sampling (max_step = dt), which it needs
    # to see the acceleration's 3-25 Hz content at all.
    for label, kwargs in (("default", None), ("max_step=dt", {"max_step": h})):
        def go(kwargs=kwargs):
            if kwargs is None:
                return control.input_output_response(sys_nl, t, u.T)
            return control.input_output_response(sys_nl, t, u.T, solve_ivp_kwargs=kwargs)
        med, best, out = timed(go, n_steps, repeats)
        err = rel_err(np.asarray(out.outputs).reshape(-1, 1), ref_foh)
        print(f"py-mit control.input_output_response[{label}] {med:.4e} {best:.4e} {err:.2e} "
              f"{n_steps}", flush=True)


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "peers_export"
    n_steps = int(float(sys.argv[2])) if len(sys.argv) > 2 else 100_000
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    n_mit = int(float(sys.argv[4])) if len(sys.argv) > 4 else 20_000
    print(f"# python {sys.version.split()[0]}, numpy {np.__version__}, scipy "
          f"{__import__('scipy').__version__}, control {control.__version__}", flush=True)
    lti(d, n_steps, repeats)
    mit(d, n_mit, repeats)


if __name__ == "__main__":
    main()
