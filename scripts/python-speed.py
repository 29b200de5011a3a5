"""Speed of the Python package against the engine and the command line (issue 27, item 5).

  python scripts/python-speed.py --qmep target/release/qmep [--sizes 16,64] [--rounds 7]

Needs the package built with the release profile (`pip install ./python`) and the binary of
the same commit (`cargo build --release`). Three measurements, each as alternating rounds
(the machine is shared: ratios of runs side by side, medians over rounds):

1. `Glass.avalanche()` in a Python loop against the same avalanches in one call
   (`Glass._avalanches`, the same Rust code without the Python calls and their Events): slips
   per second of each, and the cost of one call, (Python loop − Rust loop) / avalanches.
2. The Python loop's slips per second against `qmep bench engine`'s cycling row (the same
   protocol: the `physical` preset, cycles 0 → 0.05 → −0.05 → 0, one thread).
3. `qmep.train(...)` against `qmep train ... --json` (the `physical` preset, at ε_T = 0.1 where
   the glass never locks in), wall time of the call against wall time of the process, and the
   slips per second of each (the call's with its preparation, the command's from its own
   `seconds`, the training alone). Wall times on a shared machine are noisy: instruction
   counts settle it (bench/runs/2026-12-23-amd-epyc/python.md, callgrind).
"""

import argparse
import json
import statistics
import subprocess
import time

import qmep

AMP = 0.05  # the amplitude of `qmep bench engine`'s cycling row
LEGS = [(+1, AMP), (-1, -AMP), (+1, 0.0)]


def python_loop(g, cycles):
    """`cycles` cycles avalanche by avalanche from Python: (seconds, calls, slips)."""
    calls = slips = 0
    t = time.perf_counter()
    for _ in range(cycles):
        for d, lim in LEGS:
            while True:
                e = g.avalanche(d, lim)
                calls += 1
                if e.slips == 0:
                    break
                slips += e.slips
    return time.perf_counter() - t, calls, slips


def rust_loop(g, cycles):
    """The same avalanches in one call per leg: (seconds, avalanches, slips)."""
    calls = slips = 0
    t = time.perf_counter()
    for _ in range(cycles):
        for d, lim in LEGS:
            n, s = g._avalanches(d, lim)
            calls += n + 1
            slips += s
    return time.perf_counter() - t, calls, slips


def bench_engine(exe, size):
    out = subprocess.run([exe, "bench", "engine", "--sizes", str(size), "--seconds", "1",
                          "--json"], capture_output=True, text=True, check=True).stdout
    rows = json.loads(out)
    row = next(r for r in rows if r["protocol"] == "cycling")
    return row["slips_per_sec"], row["mean_slips_per_sec"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qmep", required=True, help="the qmep binary of the same commit")
    ap.add_argument("--sizes", default="16,64")
    ap.add_argument("--rounds", type=int, default=7)
    a = ap.parse_args()
    for n in map(int, a.sizes.split(",")):
        cycles = 200 if n == 16 else 20
        base = qmep.Glass(size=n, seed=1, preset="physical")
        for _ in range(5):
            base.cycle(AMP)
        py, rs, eng, eng_mean = [], [], [], []
        for r in range(a.rounds):
            order = [0, 1] if r % 2 == 0 else [1, 0]
            for k in order:
                g = base.copy()
                if k == 0:
                    py.append(python_loop(g, cycles))
                else:
                    rs.append(rust_loop(g, cycles))
            best, mean = bench_engine(a.qmep, n)
            eng.append(best)
            eng_mean.append(mean)
        assert all(p[1:] == q[1:] for p, q in zip(py, rs)), "the same work"
        calls, slips = py[0][1], py[0][2]
        t_py = statistics.median(p[0] for p in py)
        t_rs = statistics.median(q[0] for q in rs)
        print(f"N = {n}: {cycles} cycles, {calls} avalanche() calls, {slips} slips per round")
        print(f"  Python loop {slips / t_py / 1e6:.2f} M slips/s, Rust loop "
              f"{slips / t_rs / 1e6:.2f} M slips/s (medians of {a.rounds}): ratio "
              f"{t_rs / t_py:.3f}; per call {1e6 * (t_py - t_rs) / calls:.2f} µs beyond the engine")
        ratios = sorted(q[0] / p[0] for p, q in zip(py, rs))
        print(f"  per-round ratios Rust/Python time: {', '.join(f'{x:.3f}' for x in ratios)}")
        print(f"  qmep bench engine cycling: best {statistics.median(eng) / 1e6:.2f}, mean "
              f"{statistics.median(eng_mean) / 1e6:.2f} M slips/s; Python loop / bench mean "
              f"{slips / t_py / statistics.median(eng_mean):.3f}")
        # qmep.train against qmep train.
        # The model of `qmep bench engine` (the `physical` preset), at an amplitude where the
        # glass does not lock in, so that every cycle of the budget runs.
        kw = dict(size=n, seed=3, amp=0.1, cycles=3000 if n == 16 else 200, preset="physical")
        flags = [f"--{k}={v}" for k, v in kw.items()]
        tp, tc, tc_in = [], [], []
        for r in range(a.rounds):
            for k in ([0, 1] if r % 2 == 0 else [1, 0]):
                t = time.perf_counter()
                if k == 0:
                    s_py = qmep.train(**kw)
                    tp.append(time.perf_counter() - t)
                else:
                    out = subprocess.run([a.qmep, "train", *flags, "--json"],
                                         capture_output=True, text=True, check=True).stdout
                    tc.append(time.perf_counter() - t)
                    s_cli = json.loads(out)
                    tc_in.append(s_cli["seconds"])
        del s_cli["seconds"]
        assert s_py == s_cli, "the same summary"
        ratios = sorted(c / p for p, c in zip(tp, tc))
        print(f"  train {kw}: qmep.train {statistics.median(tp):.3f} s, qmep train "
              f"{statistics.median(tc):.3f} s (process); CLI/Python per round: "
              f"{', '.join(f'{x:.3f}' for x in ratios)} (median {statistics.median(ratios):.3f})")
        slips = s_py["total_slips"]
        print(f"  train slips/s: qmep.train {slips / statistics.median(tp) / 1e6:.2f} M (whole "
              f"call, preparation included), qmep train {slips / statistics.median(tc_in) / 1e6:.2f}"
              f" M (its own `seconds`, the training alone), {slips} slips")


if __name__ == "__main__":
    main()
