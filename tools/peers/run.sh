#!/bin/sh
# padsim side by side with its peers, in one run, on one machine:
#
#   tools/peers/run.sh [N] [ROUNDS] [N_PY] [N_MIT]     (from anywhere in the repository)
#
# - the linear test systems of crates/dynamics/examples/perf_systems.rs (n = 4, 8, 16; N steps,
#   default 1e6): padsim's ZOH and RK4 through `Simulator::run_inputs` (perf_compare) against
#   the hand-vectorised -O3 C kernel of ../shared/perf/limit.c (its copy tools/perf/limit.c,
#   run by tools/perf/driver.c, which checks padsim's ZOH output against it), in alternating
#   rounds (default 3);
# - the same systems and input in scipy.signal.lsim and control.forced_response (N_PY steps,
#   default 1e5), each output checked against the exact FOH map;
# - the MIT level-vial loop driven by the reference site's ground: padsim (peers_mit, N steps)
#   against a python-control nonlinear input_output_response of the same loop (N_MIT steps,
#   default 2e4), padsim checked against the exact ZOH map, python-control against the FOH map;
# - ground synthesis, one channel at 1 kHz, 2^25 samples: padsim (synth_memory) against numpy's
#   filtered white noise (tools/perf/synth_peer.py);
# - every design's simulated seconds per wall second, from `padsim bench designs --short -j 1`.
#
# The Python peers are installed from PyPI (numpy, scipy, control) into a venv in the system
# temp folder. The ratios, the machine and the date are written into benches/README.md (the
# section between its peers markers). Measurement only: never run in CI; the machine is shared,
# so the best rates over the rounds are compared.
set -eu
N=${1:-1e6}
ROUNDS=${2:-3}
N_PY=${3:-1e5}
N_MIT=${4:-2e4}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
cd "$ROOT"
TMP=${TMPDIR:-/tmp}
DIR="$TMP/padsim_peers"
VENV="$TMP/padsim-peers-venv"
RESULTS="$DIR/results.txt"
MACHINE="$DIR/machine.md"
mkdir -p "$DIR"

if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install -q --disable-pip-version-check numpy scipy control

cargo build --release -q -p padsim-dynamics --example perf_compare
cargo build --release -q -p padsim-bench --example peers_mit
cargo build --release -q -p padsim-ground --example synth_memory
cargo build --release -q --bin padsim
cc -O3 -march=native -o "$DIR/driver" tools/perf/driver.c tools/perf/limit.c -lm

{
    echo "Measured $(date -u '+%Y-%m-%d %H:%M UTC') by \`tools/peers/run.sh $N $ROUNDS $N_PY $N_MIT\` at $(git rev-parse --short=12 HEAD 2>/dev/null || echo 'an unknown revision')."
    echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores ($(lscpu | sed -n 's/^Flags:.*\(avx512f\).*/AVX-512/p; s/^Flags:.*\(avx2\).*/AVX2/p' | head -1)); load average $(cut -d' ' -f1-3 /proc/loadavg) at the start (a shared machine)."
    echo "Compilers: $(rustc --version), $(cc --version | head -1) \`-O3 -march=native\`."
} > "$MACHINE"

: > "$RESULTS"
PERF="target/release/examples/perf_compare"
"$PERF" "$DIR" "$N" 3 | tee -a "$RESULTS"      # also exports the systems and padsim's ZOH output
i=1
while [ "$i" -le "$ROUNDS" ]; do
    "$DIR/driver" "$DIR" "$N" 5 | tee -a "$RESULTS"
    "$PERF" "$DIR" "$N" 5 | tee -a "$RESULTS"
    i=$((i + 1))
done
target/release/examples/peers_mit "$DIR" "$N" 3 | tee -a "$RESULTS"
"$VENV/bin/python" tools/peers/peers.py "$DIR" "$N_PY" 3 "$N_MIT" | tee -a "$RESULTS"
target/release/examples/synth_memory 33554.432 1000 | tee -a "$RESULTS"
"$VENV/bin/python" tools/perf/synth_peer.py 3 | tee -a "$RESULTS"
target/release/padsim bench designs --short -j 1 --quiet | sed -n '/^run times/,/^$/p' | tee -a "$RESULTS"
echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)." >> "$MACHINE"

"$VENV/bin/python" tools/peers/report.py "$RESULTS" benches/README.md "$MACHINE"
echo "wrote the ratios into benches/README.md (raw lines: $RESULTS)"
