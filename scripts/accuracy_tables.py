#!/usr/bin/env python3
"""Condenses a `phong-lab bench` CSV into the tables of docs/accuracy.md.

usage: scripts/accuracy_tables.py ACCURACY.CSV [--ratios-only] [--width W --height H] [--n N]

One table per model at one resolution and shininess: each scheme against
the tessellation, with GPU time (ms, unless --ratios-only) and its ratio to
the null row, and the shading and geometric error figures.
"""
import argparse
import csv

ap = argparse.ArgumentParser()
ap.add_argument("csv")
ap.add_argument("--ratios-only", action="store_true", help="leave absolute times out (software rasterizers)")
ap.add_argument("--width", type=int, default=1920)
ap.add_argument("--height", type=int, default=1080)
ap.add_argument("--n", type=float, default=16)
a = ap.parse_args()

rows = list(csv.DictReader(open(a.csv)))
for model in ("sphere", "torus"):
    sel = [r for r in rows if r["model"] == model and int(r["width"]) == a.width and int(r["height"]) == a.height
           and (r["scheme"] == "null" or float(r["shininess"]) == a.n)]
    if not sel:
        continue
    print(f"\n**{model}, {a.width}×{a.height}, n = {a.n:g}**\n")
    time_col = "" if a.ratios_only else " GPU ms |"
    print(f"| segments | triangles | scheme |{time_col} × null | shading p99 | shading max | geometric px | highlight peak error |")
    print("|---:|---:|---|" + ("---:|" if not a.ratios_only else "") + "---:|---:|---:|---:|---:|")
    order = {"flat": 0, "gouraud": 1, "phong": 2}
    for r in sorted((r for r in sel if r["scheme"] != "null"), key=lambda r: (int(r["segments"]), order[r["scheme"]])):
        t = "" if a.ratios_only else f" {float(r['gpu_ms_median']):.3f} |"
        hp = r["highlight_peak_error_levels"]
        cap = "yes" if r["highlight_captured"] == "true" else "no"
        print(f"| {r['segments']} | {r['triangles']} | {r['scheme']} |{t} {float(r['ratio_to_null']):.2f} | "
              f"{float(r['shading_p99_levels']):.1f} | {float(r['shading_max_levels']):.0f} | {r['geometric_pixels']} | "
              f"{float(hp):.0f} ({cap}) |")
