#!/usr/bin/env bash
# Do two busy cores slow each other? Runs one fixed training (the unit of fig2's cost, one
# thread) alone and then as two copies at once, alternating, and prints the user CPU seconds
# of every run and their medians:
#
#   scripts/two-cores.sh QMEP [ROUNDS] [CYCLES]
#
# Needs a quiet machine (nothing else on either core): CPU seconds of the same work alone and
# beside a copy differ only by what the two cores share (caches, memory, the host's core).
set -euo pipefail
qmep=${1:?usage: $0 QMEP [ROUNDS] [CYCLES]}
rounds=${2:-3}
cycles=${3:-10000}
run() {
  /usr/bin/time -f %U "$qmep" train --size 16 --seed 1 --amp 0.09 --cycles "$cycles" \
    --strength 1.65 --prep aged:1.5:0.5 --json 2>&1 >/dev/null | tail -1
}
median() { sort -n | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
alone=()
pair=()
for r in $(seq "$rounds"); do
  alone+=("$(run)")
  a=$(mktemp)
  b=$(mktemp)
  run >"$a" &
  run >"$b" &
  wait
  pair+=("$(cat "$a")" "$(cat "$b")")
  rm -f "$a" "$b"
  echo "round $r: alone ${alone[-1]} s, two at once ${pair[-2]} s and ${pair[-1]} s" >&2
done
ma=$(printf '%s\n' "${alone[@]}" | median)
mp=$(printf '%s\n' "${pair[@]}" | median)
echo "user CPU s, median: alone $ma, two at once $mp, ratio $(awk -v a="$ma" -v p="$mp" 'BEGIN {printf "%.3f", p / a}')"
