#!/usr/bin/env python3
"""One row per model variant of a screen (docs/calibration.md, "Screen of the variants").

Each argument is a directory holding `shard-1-of-1.json` of `qmep figure fig4 --shard 1/1` on
the screen's grid, and `summary.json` of `qmep merge` of that shard (sigma_ini, eps_hys,
eps_irr with their 95 % intervals). Prints a Markdown table with, per variant: the three
numbers; the upper edge of the all-monoperiodic band (the largest grid amplitude below which
every glass found a period-1 cycle); the sign of sigma+ - sigma- at T (mean, standard error) at
0.04 ... 0.08; P(x-[T] < 2 eps_T) at 0.04, 0.05, 0.06 (pooled histograms); and the eps_T of the
largest hardening and |delta sigma|.

usage: scripts/screen-summary.py DIR [DIR ...]
"""
import json
import math
import os
import sys


def mean_sem(v):
    m = sum(v) / len(v)
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v)) if len(v) > 1 else float("nan")
    return m, s


def cls_name(c):
    return c if isinstance(c, str) else next(iter(c))


def row(d):
    o = json.load(open(os.path.join(d, "shard-1-of-1.json")))["outcome"]
    s = json.load(open(os.path.join(d, "summary.json")))
    amps = o["config"]["amps"]
    recs = o["records"]
    f = lambda k: s[k]["value"]
    ci = lambda k: s[k].get("ci95") or [None, None]
    fmt = lambda v: "—" if v is None else f"{v:.4f}"
    sini = sum(r["sigma_ini"] for r in recs) / len(recs)
    # All-monoperiodic band: every glass period 1 (elastic or plastic1).
    edge = None
    for k, a in enumerate(amps):
        ok = all(cls_name(r["amps"][k]["class"]) in ("elastic", "plastic1") for r in recs)
        if ok:
            edge = a
        else:
            break
    signs = []
    for a in (0.04, 0.05, 0.06, 0.07, 0.08):
        if a not in amps:
            signs.append("—")
            continue
        k = amps.index(a)
        v = [r["amps"][k]["means_t"]["sigma_plus"] - r["amps"][k]["means_t"]["sigma_minus"] for r in recs]
        m, e = mean_sem(v)
        signs.append(f"{m:+.4f}({e*1e4:.0f})")
    gaps = []
    for a in (0.04, 0.05, 0.06):
        if a not in amps:
            gaps.append("—")
            continue
        h = o["pools"][amps.index(a)]["hist_t"]["x_minus"]
        tot = sum(h["counts"]) + h["below"] + h["above"]
        nb = round((2 * a - h["lo"]) / h["width"])
        gaps.append(f"{(h['below'] + sum(h['counts'][:nb])) / tot:.2f}")
    hard, ds = [], []
    for k, a in enumerate(amps):
        mt = [r["amps"][k]["means_t"] for r in recs]
        hard.append(sum(0.5 * (m["sigma_plus"] + m["sigma_minus"]) for m in mt) / len(mt) - sini)
        ds.append(abs(sum(0.5 * (m["sigma_plus"] - m["sigma_minus"]) for m in mt) / len(mt)))
    ph = amps[max(range(len(amps)), key=lambda k: hard[k])]
    pd = amps[max(range(len(amps)), key=lambda k: ds[k])]
    name = os.path.basename(os.path.normpath(d))
    return (f"| {name} | {sini:.4f} | {fmt(f('eps_hys'))} [{fmt(ci('eps_hys')[0])}, {fmt(ci('eps_hys')[1])}]"
            f" | {fmt(f('eps_irr'))} [{fmt(ci('eps_irr')[0])}, {fmt(ci('eps_irr')[1])}]"
            f" | {fmt(edge)} | {' '.join(signs)} | {' '.join(gaps)} | {ph} / {pd} ({max(hard):+.4f}) |")


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    print("| variant | σ_ini | ε_hys [95 %] | ε_irr [95 %] | mono edge | σ̄⁺−σ̄⁻ at T, 0.04 … 0.08 (sem ×10⁴) "
          "| P(x⁻<2ε_T) 0.04 0.05 0.06 | peak ε_T hardening / abs(δσ) (max hardening) |")
    print("|---|---|---|---|---|---|---|---|")
    for d in sys.argv[1:]:
        print(row(d))


if __name__ == "__main__":
    main()
