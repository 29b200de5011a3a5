#!/usr/bin/env python3
"""The numbers docs/paper-comparison.md quotes, row by row, read from a merged `figure all` run.

    scripts/comparison-numbers.py DIR

DIR is the output of `qmep merge results/all-figures-16x16-300r-shards/shard-*-of-15.json --out
DIR` (or of `qmep figure all`): one folder per figure with its CSV files and summary.json. Every
number printed is a value of those files or a stated reduction of them (a mean, a slope, a
quantile of a histogram); nothing is simulated. Standard library only.
"""

import csv
import json
import math
import sys
from pathlib import Path


def curves(path):
    """series -> list of (x, y, err) in file order (err None when empty)."""
    out = {}
    with open(path, newline="") as f:
        rows = csv.reader(f)
        next(rows)
        num = lambda t: float(t) if t not in ("", "NaN") else None  # noqa: E731
        for s, x, y, e in rows:
            if num(y) is not None:
                out.setdefault(s, []).append((float(x), num(y), num(e)))
    return out


def at(curve, x, tol=1e-9):
    for cx, cy, _ in curve:
        if abs(cx - x) < tol:
            return cy
    return None


def err_at(curve, x, tol=1e-9):
    for cx, _, ce in curve:
        if abs(cx - x) < tol:
            return ce
    return None


def interp(curve, x):
    """y at x, linear between the curve's points (None outside them)."""
    for (x0, y0, _), (x1, y1, _) in zip(curve, curve[1:]):
        if x0 - 1e-9 <= x <= x1 + 1e-9:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return None


def minima(summary, start, kind, phase):
    """eps_T -> (eps_R_min, d_min, depth in s.e.) of the memory minimum rule (docs/model.md
    §9.2) for one read-out, as summary.json's readout_minima holds it; None where there is none."""
    for m in summary.get("readout_minima", []):
        if (m["from"], m["kind"], m["phase"]) == (start, kind, phase):
            return {
                round(e, 6): (None if d is None else (r, d, sg))
                for e, r, d, sg in zip(m["eps_T"], m["eps_R_min"], m["d_min"], m["depth_sigmas"])
            }
    return {}


def show_minima(mins, es):
    return ", ".join(
        f"{e} " + ("none" if mins.get(round(e, 6)) is None else "{:g}/{:.4f} ({:.0f} s.e.)".format(*mins[round(e, 6)]))
        for e in es
    )


def f(v, d=4):
    return "—" if v is None else f"{v:.{d}f}"


def slope(curve, x0, x1):
    a, b = interp(curve, x0), interp(curve, x1)
    return None if a is None or b is None else (b - a) / (x1 - x0)


def depth(curve, x, w=0.005):
    """Mean of the curve at x - w and x + w, minus its value at x."""
    a, b, c = at(curve, x - w), at(curve, x + w), at(curve, x)
    return None if None in (a, b, c) else (a + b) / 2 - c


def argmin(curve):
    return min(curve, key=lambda p: p[1])


def argmax(curve):
    return max(curve, key=lambda p: p[1])


def hist_stats(curve):
    """Mean, standard deviation and 10/50/90 % quantiles of a density histogram."""
    pts = [(x, y) for x, y, _ in curve]
    if len(pts) < 2:
        return None
    w = pts[1][0] - pts[0][0]
    tot = sum(y for _, y in pts) * w
    if tot <= 0:
        return None
    mean = sum(x * y for x, y in pts) * w / tot
    var = sum((x - mean) ** 2 * y for x, y in pts) * w / tot
    qs, acc, out = [0.1, 0.5, 0.9], 0.0, []
    for x, y in pts:
        acc += y * w / tot
        while qs and acc >= qs[0]:
            out.append(x)
            qs.pop(0)
    return mean, math.sqrt(var), out


def main(root):
    root = Path(root)
    s2 = json.loads((root / "fig2/summary.json").read_text())
    n = s2["realizations"]
    print(f"# {root}: {n} realizations, seed {s2['seed']}, preset {s2.get('preset')}")

    def ci(k):
        v = s2[k]
        val = v.get("value", v.get("mean"))
        return f"{val:.4f} [{v['ci95'][0]:.4f}, {v['ci95'][1]:.4f}]"

    print(f"row 1 eps_hys {ci('eps_hys')}; row 2 eps_irr {ci('eps_irr')}; row 3 sigma_ini {ci('sigma_ini')}")

    fr = s2["fractions"]
    eps = fr["eps_T"]
    ix = {round(e, 6): k for k, e in enumerate(eps)}

    def fa(key, e):
        k = ix.get(round(e, 6))
        return None if k is None else fr[key][k]

    first_multi = next((e for e, m in zip(eps, fr["multi"]) if m > 0), None)
    print(
        f"row 4 all period 1 up to {s2['largest_eps_T_all_monoperiodic']}; first multiperiodic at "
        f"{first_multi} ({f(fa('multi', first_multi), 3)}); multi 0.03 {f(fa('multi', 0.03), 3)}, "
        f"0.04 {f(fa('multi', 0.04), 3)}, 0.055 {f(fa('multi', 0.055), 3)}; all cyclic up to "
        f"{s2['largest_eps_T_all_cyclic']}; none 0.06 {f(fa('none', 0.06), 3)}, 0.0625 "
        f"{f(fa('none', 0.0625), 3)}; cyclic 0.08 {f(fa('limit_cycle', 0.08), 3)}, 0.1 "
        f"{f(fa('limit_cycle', 0.1), 3)}"
    )
    mt = fr["mean_transient"]
    print(
        "row 5 mean transient: "
        + ", ".join(f"{e} {f(mt[ix[e]], 1)}" for e in [0.015, 0.03, 0.05, 0.06, 0.0675, 0.07])
    )
    rpm = curves(root / "fig5/fig5D_rpm.csv")
    mp = fr["max_period"]
    d_tt = rpm["d(T,T')"]
    print(
        "row 5a max period: "
        + ", ".join(f"{e} {mp[ix[e]]}" for e in [0.0275, 0.04, 0.05, 0.055, 0.06])
        + "; d(T,T'): "
        + ", ".join(f"{e} {f(at(d_tt, e), 3)}" for e in [0.025, 0.03, 0.05, 0.06])
    )

    seq = curves(root / "fig2/fig2A_sequential.csv")
    par = curves(root / "fig2/fig2B_parallel.csv")
    key = lambda e: f"εT={e:g} in"  # noqa: E731
    mx = lambda c, e: max(y for x, y, _ in c if x <= e + 1e-9)  # noqa: E731
    print(
        f"row 6 eps_T 0.02: max d_st for eps_R <= 0.02 seq {f(mx(seq[key(0.02)], 0.02), 5)} par "
        f"{f(mx(par[key(0.02)], 0.02), 5)}; elastic {f(fa('elastic', 0.02), 3)}; parallel argmin "
        "!= eps_T for eps_T in [0.0275, 0.0675] at: "
        + str([(e, argmin(par[key(e)])[0]) for e in eps if 0.0275 <= e <= 0.0675 + 1e-9 and abs(argmin(par[key(e)])[0] - e) > 1e-9])
    )
    print(
        "row 7 depth (mean of d_st at eps_T - 0.005 and eps_T + 0.005, minus at eps_T) seq/par: "
        + ", ".join(
            f"{e} {f(depth(seq[key(e)], e), 3)}/{f(depth(par[key(e)], e), 3)}" for e in [0.03, 0.04, 0.05, 0.06]
        )
        + "; d_st(eps_T) seq/par: "
        + ", ".join(f"{e} {f(at(seq[key(e)], e), 4)}/{f(at(par[key(e)], e), 4)}" for e in [0.03, 0.05])
    )
    dmin = curves(root / "fig2/fig2C_dmin.csv")
    print(
        "row 8 d_st^min par: "
        + ", ".join(f"{e} {f(at(dmin['parallel'], e), 3)}" for e in [0.025, 0.03, 0.035, 0.04, 0.045, 0.05, 0.055, 0.06, 0.065])
        + "; seq: "
        + ", ".join(f"{e} {f(at(dmin['sequential'], e), 3)}" for e in [0.03, 0.04, 0.05, 0.06])
    )
    for m in s2["readout_minima"]:
        name = m["kind"]
        have = [(e, d, dep) for e, d, dep in zip(eps, m["d_min"], m["depth"]) if d is not None]
        last = max((e for e, _, _ in have), default=None)
        sig = dict(zip(eps, m["depth_sigmas"]))
        beyond = [(e, dep) for e, _, dep in have if e >= 0.0675]
        print(
            f"row 8/9 memory minimum ({name}): at eps_T {[e for e, _, _ in have]}; last {last}; "
            "from 0.0675 on: "
            + ", ".join(f"{e} depth {f(dep, 3)} ({f(sig[e], 1)} s.e.)" for e, dep in beyond)
        )
    emin = curves(root / "fig2/fig2D_eps_min.csv")
    off = [
        (x, y)
        for x, y, _ in emin["parallel"]
        if abs(x - y) > 1e-9
    ]
    print(f"row 9 parallel eps_R^min != eps_T at: {[(x, round(y, 4)) for x, y in off]}")
    offs = [(x, round(y, 4)) for x, y, _ in emin["sequential"] if abs(x - y) > 1e-9]
    print(f"row 9 sequential eps_R^min != eps_T at: {offs}")

    v = curves(root / "fig3/fig3_variance.csv")
    s3 = json.loads((root / "fig3/summary.json").read_text())
    vk = lambda e: f"εT={e:g}"  # noqa: E731
    c = v[vk(0.03)]
    pk = argmax([p for p in c if p[0] > 0.03])
    half = [x for x, y, _ in c if x > 0.03 and y > pk[1] / 2]
    print(
        f"row 10 V(0.03, 0.03) {f(at(c, 0.03), 5)}, V(0.03, 0.0325) {f(at(c, 0.0325), 4)}, max "
        f"{f(pk[1], 4)} at {pk[0]}, V(0.03, 0.1) {f(at(c, 0.1), 4)}; above half peak over "
        f"[{min(half)}, {max(half)}]"
    )
    print(
        f"row 11 global max {f(s3['global_max_variance'], 4)} at eps_T {s3['at_eps_T']} eps_R "
        f"{s3['at_eps_R']}; V(eps_T, eps_T): "
        + ", ".join(f"{e} {f(at(v[vk(e)], e), 4)}" for e in [0.06, 0.0625, 0.064, 0.065, 0.0675, 0.07])
    )
    parts = []
    for e in [0.04, 0.05, 0.06, 0.065, 0.0675, 0.07, 0.08]:
        c = v[vk(e)]
        pk = argmax(c)
        half = [x for x, y, _ in c if y > pk[1] / 2]
        parts.append(f"{e}: V(eT,eT) {f(at(c, e), 4)} peak {f(pk[1], 4)} at {pk[0]} half [{min(half)}, {max(half)}]")
    print("row 11a " + "; ".join(parts))
    vm = curves(root / "s1/s1_vmax.csv")[""]
    pk = argmax(vm)
    print(
        f"row 12 V_max peak {f(pk[1], 4)} at {pk[0]}; "
        + ", ".join(f"{e} {f(at(vm, e), 4)}" for e in [0.03, 0.05, 0.06, 0.0625, 0.064, 0.065, 0.0675, 0.07, 0.075, 0.08, 0.1])
    )

    b = curves(root / "fig4/fig4B_means.csv")
    pol = curves(root / "fig4/fig4C_polarization.csv")
    sp, sm, xp, xm, sig = b["⟨σ⁺⟩"], b["⟨σ⁻⟩"], b["⟨x⁺⟩"], b["⟨x⁻⟩"], b["Σ_T"]
    hard, ds, dx = pol["⟨σ±⟩ − σ_ini"], pol["⟨δσ±⟩"], pol["⟨δx±⟩"]
    print(
        f"row 13 at 0.0225: s+ {f(at(sp, 0.0225))} s- {f(at(sm, 0.0225))} x+ {f(at(xp, 0.0225))} "
        f"x- {f(at(xm, 0.0225))} Sigma_T(0.02) {f(at(sig, 0.02))} dsigma(0.0225) "
        f"{f(at(ds, 0.0225))} +- {f(err_at(ds, 0.0225))}; Sigma_T(0.025) {f(at(sig, 0.025))}"
    )
    smx = argmax([p for p in sm if p[0] <= 0.07])
    spn = argmin([p for p in sp if p[0] <= 0.07])
    flip = next((x for (x, y, _), (_, y0, _) in zip(ds[1:], ds) if x > 0.03 and y0 < 0 <= y), None)
    print(
        "row 14 Sigma_T: "
        + ", ".join(f"{e} {f(at(sig, e))}" for e in [0.03, 0.05, 0.07, 0.12])
        + f"; s- max {f(smx[1])} at {smx[0]}; s+ min {f(spn[1])} at {spn[0]}; x+/x- at 0.05 "
        f"{f(at(xp, 0.05))}/{f(at(xm, 0.05))}; s+/s- at 0.08 {f(at(sp, 0.08))}/{f(at(sm, 0.08))}, "
        f"at 0.12 {f(at(sp, 0.12))}/{f(at(sm, 0.12))}; dsigma turns >= 0 at {flip}; dsigma(0.08) "
        f"{f(at(ds, 0.08))} +- {f(err_at(ds, 0.08))}"
    )
    print(f"row 15 Sigma_T at the hardening peak {argmax(hard)[0]}: {f(at(sig, argmax(hard)[0]))}")
    print(
        "row 15 hardening: "
        + ", ".join(f"{e} {f(at(hard, e))}" for e in [0.0275, 0.03, 0.04])
        + f"; dsigma/dx at 0.03 {f(at(ds, 0.03))}/{f(at(dx, 0.03))}"
    )
    hp = argmax(hard)
    band = [x for x, y, _ in hard if y >= hp[1] - 2 * (err_at(hard, hp[0]) or 0)]
    dsp = argmin(ds)
    print(
        f"row 16 hardening peak {f(hp[1])} +- {f(err_at(hard, hp[0]))} at {hp[0]} (within 2 s.e. "
        f"over [{min(band)}, {max(band)}]); at 0.1 {f(at(hard, 0.1))}, 0.12 {f(at(hard, 0.12))}; "
        f"|dsigma| peak {f(dsp[1])} at {dsp[0]}; dx: "
        + ", ".join(f"{e} {f(at(dx, e))}" for e in [0.03, 0.05, 0.07, 0.09, 0.12])
    )
    for name, fn in [("sigma+", "fig4D_sigma_plus.csv"), ("sigma-", "fig4D_inset_sigma_minus.csv")]:
        h = curves(root / "fig4" / fn)
        parts = []
        for e in [0.03, 0.04, 0.05, 0.06, 0.08]:
            st = hist_stats(h[f"εT={e:g} T"])
            parts.append(f"{e}: mean {st[0]:.4f} sd {st[1]:.4f} q10/50/90 {st[2][0]:.3f}/{st[2][1]:.3f}/{st[2][2]:.3f}")
        print(f"row 17 {name}: " + "; ".join(parts))
    s4 = json.loads((root / "fig4/summary.json").read_text())
    gap = {round(g["eps_T"], 6): g for g in s4["gap"]}
    print(
        "row 18 P(x-[T] < 2eT) / P(x+[T] < 2eT): "
        + ", ".join(
            f"{e} {f(gap[e]['P_xminus_T_below_2epsT'], 3)}/{f(gap[e]['P_xplus_T_below_2epsT'], 3)}"
            for e in [0.03, 0.04, 0.05, 0.06, 0.08]
        )
    )
    xm_h = curves(root / "fig4/fig4E_inset_x_minus.csv")
    parts = []
    for e in [0.03, 0.04, 0.05, 0.06, 0.08]:
        c = xm_h.get(f"εT={e:g} T")
        if c is None:
            continue
        x_t = 2 * e
        above = [y for x, y, _ in c if x_t <= x < x_t + 0.02]
        below = [y for x, y, _ in c if x_t - 0.02 <= x < x_t]
        if above and below and sum(below) > 0:
            parts.append(f"{e} {sum(above) / len(above) / (sum(below) / len(below)):.1f}")
    print("row 18 density of x-[T] just above 2eT over just below (0.02 wide): " + ", ".join(parts))
    xp_h = curves(root / "fig4/fig4E_x_plus.csv")
    xmp_h = curves(root / "fig4/fig4F_x_minus_Tprime.csv")
    xpp_h = curves(root / "fig4/fig4F_inset_x_plus_Tprime.csv")
    parts, worst = [], 0.0
    for e in [0.03, 0.04, 0.05, 0.06, 0.08]:
        k = f"εT={e:g} T"
        kp = next((c for c in xmp_h if c.startswith(f"εT={e:g} ")), None)
        kpp = next((c for c in xpp_h if c.startswith(f"εT={e:g} ")), None)
        if k not in xp_h or kp is None or kpp is None:
            continue
        a, b = hist_stats(xp_h[k]), hist_stats(xmp_h[kp])
        c_, d_ = hist_stats(xm_h[k]), hist_stats(xpp_h[kpp])
        worst = max([worst] + [abs(u - v) for u, v in zip(a[2] + c_[2], b[2] + d_[2])])
        parts.append(f"{e}: x+[T] q10 {a[2][0]:.3f} median {a[2][1]:.3f} / x-[T'] median {b[2][1]:.3f}")
    print("row 18/19 " + "; ".join(parts) + f"; largest quantile difference (10/50/90 %) {worst:.3f}")
    print(
        "row 19 largest parity_mean_gap "
        f"{f(max(g['parity_mean_gap'] for g in s4['gap']))}; largest |P(x-[T]<2eT) - P(x+[T']<2eT)| "
        f"{f(max(abs(g['P_xminus_T_below_2epsT'] - g['P_xplus_Tprime_below_2epsT']) for g in s4['gap']), 4)}"
    )

    fb = curves(root / "fig5/fig5B_from_T.csv")
    fc = curves(root / "fig5/fig5C_from_Tprime.csv")
    es = [0.03, 0.04, 0.05, 0.06]
    s5 = json.loads((root / "fig5/summary.json").read_text())
    print(
        "row 20 memory minimum eps_R^min/d_min from T in phase: "
        + show_minima(minima(s5, "T", "parallel", "in"), es)
        + "; out of phase: "
        + show_minima(minima(s5, "T", "parallel", "out"), es)
        + "; out-of-phase slope before/after eT: "
        + ", ".join(
            f"{e} {f(slope(fb[f'εT={e:g} out'], e - 0.01, e), 1)}/{f(slope(fb[f'εT={e:g} out'], e, e + 0.01), 1)}"
            for e in es
        )
    )
    dif = 0.0
    for e in [0.02] + es:
        for a, bb in [(fb[f"εT={e:g} in"], fc[f"εT={e:g} out"]), (fb[f"εT={e:g} out"], fc[f"εT={e:g} in"])]:
            for (x, y, _), (x2, y2, _) in zip(a, bb):
                dif = max(dif, abs(y - y2))
    big_err = max(e or 0 for k in fb for _, _, e in fb[k])
    print(
        "row 21 from T' out of phase: "
        + show_minima(minima(s5, "T'", "parallel", "out"), es)
        + "; in phase: "
        + show_minima(minima(s5, "T'", "parallel", "in"), es)
        + f"; largest |T in - T' out| (and out/in) {f(dif, 3)}; largest point s.e. {f(big_err, 3)}"
    )
    q = "'"
    xx, yy = rpm[f"d(X,X{q})"], rpm[f"d(Y,Y{q})"]
    print(
        "row 22 d(X,X')/d(Y,Y'): "
        + ", ".join(f"{e} {f(at(xx, e), 3)}/{f(at(yy, e), 3)}" for e in [0.03, 0.04, 0.05, 0.06, 0.08, 0.12])
        + "; ratio: "
        + ", ".join(f"{e} {f(at(xx, e) / at(yy, e), 2)}" for e in [0.04, 0.05, 0.06, 0.08])
        + "; d(X,Y): "
        + ", ".join(f"{e} {f(at(rpm['d(X,Y)'], e), 3)}" for e in [0.04, 0.06])
    )
    print(
        "row 22a d(X,T'')/d(Y,T'): "
        + ", ".join(
            f"{e} {f(at(rpm[f'd(X,T{q}{q})'], e), 4)}/{f(at(rpm[f'd(Y,T{q})'], e), 4)}"
            for e in [0.025, 0.03, 0.04, 0.06, 0.1]
        )
    )
    dm = curves(root / "fig5/fig5E_d_m.csv")
    below = {round(d["eps_T"], 6): d["mean_d_m_below"] for d in s5["d_m_below_eps_T"]}
    e5 = [0.02, 0.03, 0.046, 0.06, 0.064, 0.07, 0.074]
    parts = []
    for e in e5:
        c = dm.get(f"εT={e:g} d_m")
        if c is None:
            continue
        b0, b1 = slope(c, e - 0.01, e), slope(c, e, e + 0.01)
        ratio = None if not b0 else b1 / b0
        parts.append(f"{e}: mean below {f(below.get(round(e, 6)), 4)} at eT {f(at(c, e), 3)} slope after/before {f(ratio, 1)}")
    print("row 23 d_m (parallel): " + "; ".join(parts))

    err = curves(root / "fig6/fig6_error.csv")
    for k in ["out, ε_R ≤ ε_T", "in, ε_R ≤ ε_T"]:
        print(f"row 24/25 rms {k}: " + ", ".join(f"{x:g} {y:.4f}" for x, y, _ in err[k]))
    for fn, ph in [("fig6A_out.csv", "out"), ("fig6B_in.csv", "in")]:
        c = curves(root / "fig6" / fn)
        parts = []
        for k in c:
            if not k.endswith(" sim"):
                continue
            e = float(k.split("=")[1].split()[0])
            sim, pre = c[k], c[k.replace(" sim", " Preisach")]
            d_le = [p[1] - s_[1] for s_, p in zip(sim, pre) if s_[0] <= e + 1e-9]
            d_gt = [p[1] - s_[1] for s_, p in zip(sim, pre) if s_[0] > e + 1e-9]
            agree = next((s_[0] for s_, p in zip(sim, pre) if abs(p[1] - s_[1]) > 0.01), None)
            parts.append(
                f"{e:g}: mean pred-sim <= eT {sum(d_le) / len(d_le):+.4f}, > eT {sum(d_gt) / len(d_gt):+.3f}, "
                f"first eps_R off by > 0.01: {agree}"
            )
        print(f"row 24/25 {ph}: " + "; ".join(parts))

    ss2 = json.loads((root / "s2/summary.json").read_text())
    ss3 = json.loads((root / "s3/summary.json").read_text())
    for row, summ, start, kind, phase in [
        (26, ss2, "T", "sequential", "in"),
        (26, ss2, "T", "sequential", "out"),
        (26, ss2, "T'", "sequential", "out"),
        (26, ss2, "T'", "sequential", "in"),
        (27, ss3, "T~", "parallel", "in"),
        (27, ss3, "T~", "parallel", "out"),
    ]:
        print(f"row {row} from {start} {kind} {phase}: " + show_minima(minima(summ, start, kind, phase), es))
    s4d = curves(root / "s4/s4_d_m.csv")
    parts = []
    for e in e5[1:]:
        c = s4d.get(f"εT={e:g} d_m")
        if c is None:
            continue
        below_ = [y for x, y, _ in c if x <= e + 1e-9]
        b0, b1 = slope(c, e - 0.01, e), slope(c, e, e + 0.01)
        parts.append(f"{e}: mean below {sum(below_) / len(below_):.4f} slope after/before {f(None if not b0 else b1 / b0, 2)}")
    print("row 28 d_m (sequential): " + "; ".join(parts))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
