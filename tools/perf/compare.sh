#!/bin/sh
# Same-run speed comparison of padsim's linear fast path with the C reference kernel
# (limit.c, hand-vectorised ZOH, -O3 -march=native) and with scipy.signal.lsim.
#
#   tools/perf/compare.sh [N] [ROUNDS]      (from the repository root)
#
# Rounds alternate padsim and C so that a busy phase of the (shared) machine hits both; the
# summary uses the best rate of each over all rounds and prints padsim / C (per wall second and
# per second of CPU time) and padsim / lsim.
set -eu
N=${1:-1e6}
ROUNDS=${2:-3}
DIR=${TMPDIR:-/tmp}/padsim_perf_export
OUT=${TMPDIR:-/tmp}/padsim_perf_results.txt
HERE=$(cd "$(dirname "$0")" && pwd)
cargo build --release -q -p padsim-dynamics --example perf_compare
EXE=target/release/examples/perf_compare
cc -O3 -march=native -o "$DIR.driver" "$HERE/driver.c" "$HERE/limit.c" -lm
: > "$OUT"
"$EXE" "$DIR" "$N" 3 | tee -a "$OUT"   # also exports the systems and padsim's ZOH outputs
i=1
while [ "$i" -le "$ROUNDS" ]; do
    "$DIR.driver" "$DIR" "$N" 5 | tee -a "$OUT"
    "$EXE" "$DIR" "$N" 5 | tee -a "$OUT"
    i=$((i + 1))
done
if command -v python3 >/dev/null 2>&1 && python3 -c "import scipy" 2>/dev/null; then
    python3 "$HERE/lsim_peer.py" "$DIR" 1e5 3 | tee -a "$OUT"
fi
echo
echo "summary (best steps/s over all rounds; N = $N, dt = 1e-3, 1 input, 2 outputs)"
awk '
$1 == "padsim" { k = $2 " " $5; if ($4 > p[k]) p[k] = $4; if ($7 > pc[k]) pc[k] = $7 }
$1 == "c"      { if ($4 > c[$2]) c[$2] = $4; if ($9 > cc[$2]) cc[$2] = $9; err[$2] = $6 }
$1 == "py" && $5 == "scipy.signal.lsim" { if ($4 > py[$2]) py[$2] = $4 }
END {
    printf "%4s %12s %12s %12s %12s %9s %11s %11s %9s\n", "n", "padsim zoh", "padsim rk4P4", "C zoh simd4", "scipy lsim", "zoh/C", "zoh/C cpu", "zoh/lsim", "max|dy|"
    split("4 8 16", ns, " ")
    for (i = 1; i <= 3; i++) {
        n = ns[i]
        z = p[n " zoh"]; r = p[n " rk4-matrix"]
        printf "%4d %12.3e %12.3e %12.3e %12.3e %9.2f %11.2f %11.0f %9s\n", n, z, r, c[n], py[n], z / c[n], (cc[n] > 0 ? pc[n " zoh"] / cc[n] : 0), (py[n] > 0 ? z / py[n] : 0), err[n]
    }
}' "$OUT"
