#!/usr/bin/env python3
"""One table of the model search of issue 23 from several `qmep figure scorecard` runs.

Each argument is a directory holding the `scorecard.json` of one run (one or more variants).
Prints Markdown: a claim × variant table (✓ pass, ✗ fail, · not scored) with the number of
claims passed and whether the three calibrated numbers (sigma_ini, eps_hys, eps_irr) pass, then
one line per variant with the values of the claims the search turns on.

usage: scripts/scorecard-table.py DIR [DIR ...]
"""
import json
import os
import sys

THREE = ("sigma_ini", "eps_hys", "eps_irr")
# Claims whose value is printed beside the verdicts (the tension of issue 23).
SHOWN = ("sigma_ini", "eps_hys", "eps_irr", "mono_edge", "dsigma_peak", "dm_zero")


def load(dirs):
    rows = []
    for d in dirs:
        with open(os.path.join(d, "scorecard.json")) as f:
            doc = json.load(f)
        for v in doc["variants"]:
            rows.append((os.path.basename(os.path.normpath(d)), v))
    return rows


def mark(c):
    if c.get("pass") is None:
        return "·"
    return "✓" if c["pass"] else "✗"


def main(dirs):
    rows = load(dirs)
    if not rows:
        sys.exit("no scorecard.json found")
    ids = [c["id"] for c in rows[0][1]["claims"]]
    names = [v["variant"] or name for name, v in rows]
    bys = [{c["id"]: c for c in v["claims"]} for _, v in rows]
    print("| claim | " + " | ".join(f"`{n}`" for n in names) + " |")
    print("|---" * (len(names) + 1) + "|")
    print("| **passed** | " + " | ".join(f"**{v['passed']}/{v['scored']}**" for _, v in rows) + " |")
    print(
        "| three numbers in band | "
        + " | ".join("yes" if all(b[i].get("pass") for i in THREE if i in b) else "no" for b in bys)
        + " |"
    )
    for i in ids:
        print(f"| {i} | " + " | ".join(mark(b[i]) if i in b else "·" for b in bys) + " |")
    print("| CPU s | " + " | ".join(f"{v['cpu_seconds']:.0f}" for _, v in rows) + " |")
    print()
    print("| variant | " + " | ".join(SHOWN) + " | δσ at 0.04 … 0.08 |")
    print("|---" * (len(SHOWN) + 2) + "|")
    for name, v in rows:
        by = {c["id"]: c for c in v["claims"]}
        vals = " | ".join(by[i]["ours"] if i in by else "·" for i in SHOWN)
        ds = by.get("dsigma_sign", {}).get("ours", "·")
        label = v["variant"] or name
        print(f"| {label} | {vals} | {ds} |")


if __name__ == "__main__":
    main(sys.argv[1:])
