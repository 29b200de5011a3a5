#!/usr/bin/env bash
# The paper's three numbers (σ_ini, ε_hys, ε_irr at 16×16, 𝒩_T = 10⁴, 95 % bootstrap intervals)
# as README.md and docs/accuracy.md quote them, recomputed from the shards stored in results/:
# each run's shards are decompressed into a temporary folder and merged with `qmep merge`, the
# merged CSVs are compared byte for byte with the stored figure, and the numbers are printed.
# A few seconds of CPU; it does not re-simulate (the shards hold every realization's record).
#
#   scripts/paper-numbers.sh [QMEP_BINARY]     (default: target/release/qmep)
set -euo pipefail
cd "$(dirname "$0")/.."
qmep=${1:-target/release/qmep}
[ -x "$qmep" ] || { echo "no qmep binary at $qmep: cargo build --release, or pass its path" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# `sigma_ini eps_hys eps_irr` of a fig2 summary.json, each as "value [low, high]".
numbers() {
  jq -r '[.sigma_ini.mean, .sigma_ini.ci95[0], .sigma_ini.ci95[1],
          .eps_hys.value, .eps_hys.ci95[0], .eps_hys.ci95[1],
          .eps_irr.value, .eps_irr.ci95[0], .eps_irr.ci95[1]] | @tsv' "$1" |
    awk -F'\t' '{printf "σ_ini %.4f [%.4f, %.4f]  ε_hys %.4f [%.4f, %.4f]  ε_irr %.4f [%.4f, %.4f]\n",
                 $1, $2, $3, $4, $5, $6, $7, $8, $9}'
}

# merge LABEL STORED_FIG2_DIR SUBDIR FIGURE SHARD.json.xz...: the shards decompressed and merged
# (with `--figure FIGURE` when FIGURE is not "-": shards of a run that contains fig2, projected
# onto fig2's experiment), the merged CSVs compared with the stored ones, the numbers printed.
merge() {
  local label=$1 stored=$2 sub=$3 figure=$4 dir="$work/$RANDOM$RANDOM" f
  shift 4
  mkdir -p "$dir/in"
  for f in "$@"; do xz -dc "$f" >"$dir/in/$(basename "$(dirname "$f")")-$(basename "${f%.xz}")"; done
  if [ "$figure" = - ]; then
    "$qmep" merge "$dir"/in/*.json --out "$dir/out" >/dev/null 2>&1
  else
    "$qmep" merge --figure "$figure" "$dir"/in/*.json --out "$dir/out" >/dev/null 2>&1
  fi
  for csv in "$stored"/*.csv; do
    cmp -s "$csv" "$dir/out/$sub/$(basename "$csv")" ||
      { echo "$label: $(basename "$csv") differs from $csv" >&2; exit 1; }
  done
  printf '%-34s %s\n' "$label" "$(numbers "$dir/out/$sub/summary.json")"
}

all=results/all-figures-16x16-300r-shards
echo "recomputed from the shards (merged CSVs equal to the stored figures):"
# fig2 at 1000: realizations 0-299 are figure all's (its 15 shards at 300, projected onto fig2),
# 300-999 fig2's own shards 16-50 (results/fig2-16x16-1000r-shards/README.md).
merge "fig2, 1000 realizations" results/fig2-16x16-1000r . fig2 \
  "$all"/shard-*-of-15.json.xz \
  $(for k in $(seq 16 50); do echo results/fig2-16x16-1000r-shards/shard-$k-of-50.json.xz; done)
merge "figure all, 300 realizations" results/all-figures-16x16-300r/fig2 fig2 - \
  "$all"/shard-*-of-15.json.xz
echo "stored (runs without shards):"
printf '%-34s %s\n' "calibration finalist, 200" \
  "$(jq '.variants[0].headline' results/calibration-finalists-200r/summary.json >"$work/c.json" && numbers "$work/c.json")"
printf '%-34s %s\n' "physical preset, fig2 1000" \
  "$(numbers results/fig2-16x16-1000r-physical-preset/summary.json)"
