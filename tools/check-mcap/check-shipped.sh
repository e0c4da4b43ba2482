#!/usr/bin/env bash
# Runs every shipped scenario (a sweep: one run per parameter point, its first seed) for the
# shortest duration it accepts, its log at 0.02 Hz (the same channels and schemas, fewer
# messages), with the values it logged (--log-values), and checks every log with both readers
# (check.mjs: @mcap/core and Foxglove's ros2msg decoders under Node; check.py: the Python mcap
# readers and mcap-ros2-support). Needs `npm ci` and `pip install -r requirements.txt` here
# first (.ci/run does both, the Python packages in a virtual environment named by $PYTHON).
#
# usage: tools/check-mcap/check-shipped.sh [PADSIM_BINARY]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${1:-$root/target/release/padsim}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
files=()
for f in "$root"/scenarios/*.toml; do
  name=$(basename "$f" .toml)
  if grep -q '^\[sweep\]' "$f"; then
    i=0
    for id in $("$bin" dump --expand "$f" | tail -n +2 | awk '{print $2}' | grep -v '/seed=[1-9]'); do
      "$bin" dump --run "$id" "$f" > "$work/$name-$i.toml"
      files+=("$work/$name-$i.toml")
      i=$((i + 1))
    done
  else
    files+=("$f")
  fi
done
n=0
for f in "${files[@]}"; do
  out="$work/out-$(basename "$f" .toml)"
  if ! "$bin" run "$f" -o "$out" --shortest --log-rate-hz 0.02 --no-plots --log-values > /dev/null 2> "$out.err"; then
    echo "check-mcap: $f: padsim run failed:" >&2
    cat "$out.err" >&2
    exit 1
  fi
  for m in "$out"/*.mcap; do
    node "$here/check.mjs" "$m" --values "${m%.mcap}.values.jsonl"
    "${PYTHON:-python3}" "$here/check.py" "$m" --values "${m%.mcap}.values.jsonl"
    n=$((n + 1))
  done
done
echo "check-mcap: every shipped scenario's log checked by both readers"
echo "$n passed, 0 failed"
