#!/usr/bin/env bash
# Time to figure, side by side: a fixed fraction of `qmep figure fig2` at the paper's settings
# (kernel strength 1.65, preparation aged:1.5:0.5, 𝒩_T = 10⁴ cycles), run by two qmep binaries
# one after the other (ROUNDS times, the order flipping every round), each under
# /usr/bin/time -v; prints wall and CPU (user + system) seconds of every run and the medians.
#
#   scripts/time-to-figure.sh OLD_BINARY NEW_BINARY [REALIZATIONS] [ROUNDS]
#
# Both binaries get the same explicit flags (--strength/--prep rather than --preset, which older
# binaries lack), the same master seed and a fresh output directory, so they do the same work.
set -euo pipefail
old=${1:?usage: $0 OLD_BINARY NEW_BINARY [REALIZATIONS] [ROUNDS]}
new=${2:?usage: $0 OLD_BINARY NEW_BINARY [REALIZATIONS] [ROUNDS]}
reals=${3:-8}
rounds=${4:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() { # binary label round
  local out="$work/$2-$3"
  /usr/bin/time -v "$1" figure fig2 --out "$out" --strength 1.65 --prep aged:1.5:0.5 \
    --realizations "$reals" --cycles 10000 --seed 2024 --no-progress --fresh \
    >"$out.log" 2>"$out.time"
  local wall user sys
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; i++) s = s * 60 + t[i]; print s}' "$out.time")
  user=$(awk -F': ' '/User time/ {print $2}' "$out.time")
  sys=$(awk -F': ' '/System time/ {print $2}' "$out.time")
  echo "$2 $wall $(echo "$user + $sys" | bc)" | tee -a "$work/rows"
  # The same work: both must write the same summary (but for its wall time, and the preset
  # label newer binaries add).
  grep -v -e '"wall_seconds"' -e '"preset"' "$out/summary.json" >"$work/$2.summary.json"
}
echo "# label wall_s cpu_s (fig2, $reals realizations, 10^4 cycles, strength 1.65, aged:1.5:0.5)"
for r in $(seq 1 "$rounds"); do
  if [ $((r % 2)) -eq 1 ]; then run "$old" old "$r"; run "$new" new "$r"; else run "$new" new "$r"; run "$old" old "$r"; fi
done
if cmp -s "$work/old.summary.json" "$work/new.summary.json"; then
  echo "# summaries identical"
else
  echo "# summaries DIFFER"; diff "$work/old.summary.json" "$work/new.summary.json" || true
fi
med() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
for col in 2 3; do
  o=$(awk -v c=$col '$1 == "old" {print $c}' "$work/rows" | med)
  n=$(awk -v c=$col '$1 == "new" {print $c}' "$work/rows" | med)
  name=$([ $col -eq 2 ] && echo wall || echo cpu)
  echo "median $name: old $o s, new $n s, old/new $(echo "scale=2; $o / $n" | bc)"
done
