#!/usr/bin/env bash
# Slips per second of qmep against GooseEPM (github.com/tdegeus/GooseEPM), side by side on this
# machine: bench/goose/driver.cpp drives GooseEPM's athermal system with the protocol of
# `qmep bench engine`'s cycling row (event-driven, weakest first, N×N periodic lattice, dense
# Eshelby propagator; see the driver for what is and is not the same), built with g++ and, where
# installed, clang++ (-O3 -march=native); the two programs run alternately, ROUNDS times each,
# and the medians and their ratios are printed. One thread each.
#
#   scripts/goose-compare.sh GOOSEEPM_DIR PRRNG_DIR [QMEP_BINARY] [SIZES] [SECONDS] [ROUNDS]
#
# GOOSEEPM_DIR and PRRNG_DIR: checkouts of github.com/tdegeus/GooseEPM and
# github.com/tdegeus/prrng (header-only; docs/performance.md names the commits measured).
# GooseEPM needs the xtensor, xtl and Boost.Math headers: on Debian or Ubuntu
# `apt-get install libxtensor-dev libboost-math-dev`. Defaults: target/release/qmep, sizes
# 16,64,128, 2 seconds a measurement, 3 rounds.
set -euo pipefail
cd "$(dirname "$0")/.."
usage() { sed -n 9,9p "$0" | sed 's/^# *//' >&2; exit 2; }
[ $# -ge 2 ] || usage
goose=$1 prrng=$2 qmep=${3:-target/release/qmep} sizes=${4:-16,64,128} secs=${5:-2} rounds=${6:-3}
[ -f "$goose/include/GooseEPM/System.h" ] || { echo "no GooseEPM checkout at $goose (include/GooseEPM/System.h)" >&2; exit 2; }
[ -f "$prrng/include/prrng.h" ] || { echo "no prrng checkout at $prrng (include/prrng.h)" >&2; exit 2; }
[ -x "$qmep" ] || { echo "no qmep binary at $qmep: cargo build --release, or pass its path" >&2; exit 2; }
for h in xtensor/xtensor.hpp boost/math/special_functions/erf.hpp; do
  echo "#include <$h>" | ${CXX:-g++} -std=c++17 -x c++ -fsyntax-only - 2>/dev/null ||
    { echo "missing header <$h>: apt-get install libxtensor-dev libboost-math-dev" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
compilers=()
for cxx in g++ clang++; do
  command -v "$cxx" >/dev/null || continue
  "$cxx" -std=c++17 -O3 -march=native -DNDEBUG -I"$goose/include" -I"$prrng/include" \
    -o "$work/driver-$cxx" bench/goose/driver.cpp
  compilers+=("$cxx")
done
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "qmep: $qmep ($("$qmep" --version)); GooseEPM $(git -C "$goose" rev-parse --short HEAD 2>/dev/null || echo '?'), prrng $(git -C "$prrng" rev-parse --short HEAD 2>/dev/null || echo '?'); ${compilers[*]}"
median() { sort -g | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }
for r in $(seq "$rounds"); do
  "$qmep" bench engine --json --sizes "$sizes" --seconds "$secs" |
    jq -r '.[] | select(.protocol == "cycling") | "\(.size) \(.slips_per_sec)"' >>"$work/qmep"
  for cxx in "${compilers[@]}"; do
    for n in ${sizes//,/ }; do "$work/driver-$cxx" "$n" "$secs" | awk '{print $1, $4}' >>"$work/$cxx"; done
  done
done
printf '\n%-6s %16s' N "qmep slips/s"
for cxx in "${compilers[@]}"; do printf ' %18s %8s' "GooseEPM $cxx" ratio; done
echo
for n in ${sizes//,/ }; do
  q=$(awk -v n="$n" '$1 == n {print $2}' "$work/qmep" | median)
  printf '%-6s %16.0f' "$n" "$q"
  for cxx in "${compilers[@]}"; do
    g=$(awk -v n="$n" '$1 == n {print $2}' "$work/$cxx" | median)
    printf ' %18.0f %7.1fx' "$g" "$(echo "$q / $g" | bc -l)"
  done
  echo
done
echo "(medians of $rounds alternating rounds, the fastest 5 ms trial of each measurement; cycling)"
