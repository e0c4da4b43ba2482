#!/usr/bin/env python3
"""Turn the result lines of one tools/peers/run.sh into the ratios of benches/README.md.

    python3 report.py RESULTS README MACHINE_FILE

RESULTS holds the lines the run printed (perf_compare's `padsim`, the C driver's `c`,
peers_mit's `padsim-mit`, peers.py's `py`, `py-mit` and `check-mit`, synth_memory's and
synth_peer.py's synthesis lines, and the design bench's run-time table). The section between
`<!-- peers:begin -->` and `<!-- peers:end -->` of README is replaced (written to a temporary
file beside it, then renamed); MACHINE_FILE holds the machine's description and the date.
Best rates over all rounds are compared (the machine is shared: a busy phase hits a round,
not the best of several).
"""
import os
import re
import sys


def best(table, key, value):
    if value > table.get(key, 0.0):
        table[key] = value


def main():
    results, readme, machine = sys.argv[1], sys.argv[2], sys.argv[3]
    pad, c, cerr, py, pyerr = {}, {}, {}, {}, {}
    pad_med, c_med = {}, {}
    pad_cpu, c_cpu = {}, {}  # per second of the thread's CPU time: lists over the rounds
    mit, mit_err, mit_py = {}, {}, {}
    synth_rust, synth_py = 0.0, 0.0
    versions = ""
    designs = []
    in_times = False
    for line in open(results, encoding="utf-8"):
        f = line.split()
        if not f:
            in_times = False
            continue
        if line.startswith("# python"):
            versions = line[2:].strip()
        elif f[0] == "padsim" and len(f) in (5, 7) and f[1].isdigit():
            best(pad, (int(f[1]), f[4]), float(f[3]))
            pad_med.setdefault((int(f[1]), f[4]), []).append(float(f[2]))
            if len(f) == 7:
                pad_cpu.setdefault((int(f[1]), f[4]), []).append((float(f[5]), float(f[6])))
        elif f[0] == "c" and len(f) in (7, 9):
            best(c, int(f[1]), float(f[3]))
            c_med.setdefault(int(f[1]), []).append(float(f[2]))
            cerr[int(f[1])] = (float(f[5]), float(f[6]))
            if len(f) == 9:
                c_cpu.setdefault(int(f[1]), []).append((float(f[7]), float(f[8])))
        elif f[0] == "py" and len(f) == 6:
            best(py, (int(f[1]), f[4]), float(f[3]))
            pyerr[(int(f[1]), f[4])] = float(f[5])
        elif f[0] == "padsim-mit" and len(f) == 4 and f[1] != "method":
            best(mit, f[1], float(f[3]))
        elif f[0] == "py-mit":
            rate = max(mit_py.get(f[1], (0.0,))[0], float(f[3]))
            mit_py[f[1]] = (rate, float(f[4]), int(f[5]))
        elif f[0] == "check-mit":
            mit_err[f[1]] = (float(f[2]), int(f[3]))
        elif "M samples/s" in line and "mean square" in line:
            synth_rust = max(synth_rust, float(re.search(r"([0-9.]+) M samples/s", line)[1]) * 1e6)
        elif line.startswith("numpy standard_normal + lfilter"):
            synth_py = max(synth_py, float(re.search(r"best ([0-9.e+-]+) samples/s", line)[1]))
        elif line.startswith("run times"):
            in_times = True
        elif in_times and f[0] != "design" and len(f) == 5:
            designs.append((f[0], f[1], float(f[2]), float(f[3]), float(f[4])))

    out = []
    out.append(open(machine, encoding="utf-8").read().strip())
    out.append("")
    med = lambda v: sorted(v)[len(v) // 2] if v else 0.0  # noqa: E731
    ratio = lambda a, b: f"{a / b:.2f}" if a and b else "–"  # noqa: E731
    out.append("**Linear systems** (`perf_systems.rs`: n states, 1 input, 2 outputs, dense A, unit "
               "white input, dt = 1e-3 s; padsim through `Simulator::run_inputs`, the whole "
               "simulator API). Best steps/s over all rounds, per wall second and per second "
               "of the thread's CPU time (which the machine's other processes do not inflate: "
               "the honest comparison on a loaded machine); the ratios of the best rates, and "
               "in brackets of the medians of the rounds' medians:")
    out.append("")
    out.append("| n | padsim ZOH | padsim RK4 (P4 matrix) | C ZOH simd4 -O3 | padsim ZOH / C, wall "
               "(best) | (medians) | padsim ZOH per CPU s | C per CPU s | padsim ZOH / C, "
               "CPU time (best) | (medians) | max\\|dy\\| padsim vs C |")
    out.append("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n in (4, 8, 16):
        z = pad.get((n, "zoh"), 0.0)
        r = pad.get((n, "rk4-matrix"), 0.0)
        cz = c.get(n, 0.0)
        dy, ymax = cerr.get(n, (float("nan"), float("nan")))
        zm, cm = med(pad_med.get((n, "zoh"), [])), med(c_med.get(n, []))
        zc = pad_cpu.get((n, "zoh"), [])
        cc = c_cpu.get(n, [])
        zcb, ccb = max((b for _, b in zc), default=0.0), max((b for _, b in cc), default=0.0)
        zcm, ccm = med([m for m, _ in zc]), med([m for m, _ in cc])
        out.append(
            f"| {n} | {z:.3e} | {r:.3e} | {cz:.3e} | **{ratio(z, cz)}** | {ratio(zm, cm)} | "
            f"{zcb:.3e} | {ccb:.3e} | **{ratio(zcb, ccb)}** | {ratio(zcm, ccm)} | "
            f"{dy:.1e} (of {ymax:.1f}) |")
    out.append("")
    out.append("The same systems and input in Python (best wall-clock rates; every output checked "
               "against the exact first-order-hold map):")
    out.append("")
    out.append("| n | scipy lsim | padsim ZOH / lsim | control.forced_response | padsim ZOH / "
               "forced_response | lsim, forced_response err vs exact FOH |")
    out.append("|---:|---:|---:|---:|---:|---:|")
    for n in (4, 8, 16):
        z = pad.get((n, "zoh"), 0.0)
        ls = py.get((n, "scipy.signal.lsim"), 0.0)
        fr = py.get((n, "control.forced_response"), 0.0)
        out.append(
            f"| {n} | {ls:.3e} | **{z / ls if ls else 0:.0f}×** | {fr:.3e} | "
            f"**{z / fr if fr else 0:.0f}×** | "
            f"{pyerr.get((n, 'scipy.signal.lsim'), float('nan')):.1e}, "
            f"{pyerr.get((n, 'control.forced_response'), float('nan')):.1e} |")
    out.append("")
    if mit:
        zoh, rk4 = mit.get("zoh", 0.0), mit.get("rk4", 0.0)
        out.append("**The MIT level-vial loop** (`mit-level-vial`, both axes, driven by the "
                   "reference site's tilt about north and acceleration east from padsim's "
                   "synthesis, dt = 0.01 s):")
        out.append("")
        out.append("| runner | steps/s | relative error (max\\|dy\\|/max\\|y\\|) | against |")
        out.append("|---|---:|---:|---|")
        for m, rate in (("zoh", zoh), ("rk4", rk4)):
            e, n = mit_err.get(f"padsim-{m}", (float("nan"), 0))
            out.append(f"| padsim `run_inputs`, {m.upper()} | {rate:.3e} | {e:.1e} | exact ZOH "
                       f"map (scipy `cont2discrete` + `dlsim`), {n} steps |")
        for label, (rate, e, n) in mit_py.items():
            variant = label.split("[", 1)[1].rstrip("]") if "[" in label else "default"
            out.append(f"| python-control `input_output_response` (nonlinear system, solver "
                       f"{variant}) | {rate:.3e} | {e:.1e} | exact map of the input linear "
                       f"between samples, {n} steps |")
        out.append("")
        for label, (rate, e, _) in mit_py.items():
            variant = label.split("[", 1)[1].rstrip("]") if "[" in label else "default"
            out.append(f"- padsim RK4 (as a run integrates) / python-control ({variant}, "
                       f"relative error {e:.1e}): **{rk4 / rate:.0f}×**; padsim ZOH / it: "
                       f"**{zoh / rate:.0f}×**.")
        out.append("")
    if synth_rust and synth_py:
        out.append("**Ground synthesis**, one channel at 1 kHz, 2^25 samples: padsim "
                   f"(`synth_memory`, eq. 71, the multirate pyramid to 1e-6 Hz) "
                   f"{synth_rust:.3e} samples/s; numpy `standard_normal` + `scipy.signal.lfilter` "
                   f"through the shared 4th-order ground filter {synth_py:.3e} samples/s: "
                   f"**{synth_rust / synth_py:.2f}×**.")
        out.append("")
    if designs:
        out.append("**Designs**, simulated seconds per wall second (from `padsim bench designs "
                   "--short -j 1`: each run's whole wall time — stepping, ground synthesis, "
                   "estimators and its frequency-domain prediction, which these short runs do "
                   "not amortise; `cargo bench --bench slice` gives each design's steps per "
                   "second with every noise source on, over its warm-up and one simulated hour):")
        out.append("")
        out.append("| design | run | simulated s | wall s | simulated s / wall s |")
        out.append("|---|---|---:|---:|---:|")
        for d, r, s, w, x in designs:
            out.append(f"| {d} | {r} | {s:.0f} | {w:.2f} | {x:.0f} |")
        out.append("")
    if versions:
        out.append(f"Python peers: {versions} (from PyPI into a venv in the system temp "
                   "folder), one BLAS thread.")
    section = "\n".join(out).rstrip() + "\n"

    text = open(readme, encoding="utf-8").read()
    begin, end = "<!-- peers:begin -->", "<!-- peers:end -->"
    if begin not in text or end not in text:
        sys.exit(f"{readme}: no {begin} … {end} section")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    new = f"{head}{begin}\n{section}{end}{tail}"
    tmp = os.path.join(os.path.dirname(os.path.abspath(readme)), f".{os.path.basename(readme)}.tmp")
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(new)
    os.replace(tmp, readme)
    print(section)


if __name__ == "__main__":
    main()
