#!/usr/bin/env bash
# Alternates builds of examples/cycling_only.rs (one per version of the engine) and prints, per
# binary, the median and the largest best-trial slips/s over the rounds:
#
#   scripts/ab-cycling.sh N ROUNDS BINARY...
#
# Build each version with `cargo build --release --example cycling_only` and copy
# target/release/examples/cycling_only aside. Each run measures 0.6 s of cycling.
set -euo pipefail
n=${1:?usage: $0 N ROUNDS BINARY...}
rounds=${2:?usage: $0 N ROUNDS BINARY...}
shift 2
for _ in $(seq "$rounds"); do
  for b in "$@"; do
    echo "$b $("$b" "$n" 0.6 | awk '{print $2}')"
  done
done | awk '{v[$1] = v[$1] " " $2} END {for (k in v) print k, v[k]}' | while read -r b vals; do
  echo "$b $(echo "$vals" | tr ' ' '\n' | sort -n | awk '{a[NR] = $1} END {printf "median %.3f max %.3f", a[int((NR + 1) / 2)], a[NR]}')"
done
