#!/usr/bin/env python3
"""Condenses a `phong-lab bench` CSV into the tables of docs/accuracy.md.

usage: scripts/accuracy_tables.py ACCURACY.CSV [--ratios-only] [--width W --height H] [--n N]
       scripts/accuracy_tables.py --agree A.CSV B.CSV

One table per model at one resolution and shininess: each scheme against
the tessellation, with GPU time (ms, unless --ratios-only) and its ratio to
the scheme's floor, and the shading and geometric error figures. A time
unstable from round to round is marked "!", a ratio to the floor that is
unstable "~".

--agree compares two runs row by row: the ratio of their medians, over the
rows both runs call stable.
"""
import argparse
import csv

ap = argparse.ArgumentParser()
ap.add_argument("csv", nargs="+")
ap.add_argument("--ratios-only", action="store_true", help="leave absolute times out (software rasterizers)")
ap.add_argument("--width", type=int, default=1920)
ap.add_argument("--height", type=int, default=1080)
ap.add_argument("--n", type=float, default=16)
ap.add_argument("--agree", action="store_true", help="compare the medians of two runs")
a = ap.parse_args()


# The bench writes its configuration columns first, up to gpu_ms_median
# (src/bench/csv.rs, COLUMNS and FIRST_MEASURE; a test holds them there): a
# row's key is those columns, whatever axes the CSV has.
FIRST_MEASURE = "gpu_ms_median"


def read(path):
    reader = csv.DictReader(open(path))
    names = reader.fieldnames or []
    if FIRST_MEASURE not in names:
        raise SystemExit(f"{path}: no {FIRST_MEASURE} column: not a phong-lab bench CSV")
    config = names[:names.index(FIRST_MEASURE)]
    return config, list(reader)


def key(config, r):
    return tuple(r[c] for c in config)


if a.agree:
    (c1, r1), (c2, r2) = (read(p) for p in a.csv[:2])
    if c1 != c2:
        raise SystemExit(f"the two CSVs' configuration columns differ: {c1} and {c2}")
    first, second = ({key(c1, r): r for r in rows} for rows in (r1, r2))
    ratios = []
    unstable = 0
    for k, r in first.items():
        o = second.get(k)
        if o is None:
            continue
        if r["unstable"] == "true" or o["unstable"] == "true":
            unstable += 1
            continue
        ratios.append((float(o["gpu_ms_median"]) / float(r["gpu_ms_median"]), k))
    ratios.sort()
    if not ratios:
        raise SystemExit(f"no row is stable in both runs ({unstable} unstable in either)")
    within = sum(1 for q, _ in ratios if 1 / 1.10 <= q <= 1.10)
    print(f"{len(ratios)} rows stable in both runs ({unstable} left out as unstable in either)")
    print(f"second/first median: min {ratios[0][0]:.3f}, max {ratios[-1][0]:.3f}; "
          f"{within} of {len(ratios)} within 10%")
    for q, k in ratios[:3] + ratios[-3:]:
        print(f"  {q:.3f}  {' '.join(k)}")
    raise SystemExit

config, rows = read(a.csv[0])
models = sorted({r["model"] for r in rows})
for model in models:
    sel = [r for r in rows if r["model"] == model and int(r["width"]) == a.width and int(r["height"]) == a.height
           and (r["scheme"].startswith("floor-") or float(r["shininess"]) == a.n)]
    if not sel:
        continue
    print(f"\n**{model}, {a.width}×{a.height}, n = {a.n:g}**\n")
    time_col = "" if a.ratios_only else " GPU ms (p10–p90) | floor ms |"
    print(f"| segments | triangles | scheme | specular |{time_col} × floor | shading p99 | shading max | geometric px | highlight peak error |")
    print("|---:|---:|---|---|" + ("---:|---:|" if not a.ratios_only else "") + "---:|---:|---:|---:|---:|")
    order = {"flat": 0, "gouraud": 1, "phong": 2}
    for r in sorted((r for r in sel if not r["scheme"].startswith("floor-")),
                    key=lambda r: (int(r["segments"]), order[r["scheme"]], r.get("specular", ""))):
        mark = "!" if r["unstable"] == "true" else ""
        t = "" if a.ratios_only else (f" {float(r['gpu_ms_median']):.3f}{mark} ({float(r['gpu_ms_p10']):.3f}–"
                                      f"{float(r['gpu_ms_p90']):.3f}) | {float(r['floor_ms']):.3f} |")
        hp = r["highlight_peak_error_levels"]
        cap = "yes" if r["highlight_captured"] == "true" else "no"
        rmark = "~" if r["ratio_unstable"] == "true" else ""
        print(f"| {r['segments']} | {r['triangles']} | {r['scheme']} | {r.get('specular') or 'phong'} |{t} {float(r['ratio_to_floor']):.2f}{rmark} | "
              f"{float(r['shading_p99_levels']):.1f} | {float(r['shading_max_levels']):.0f} | {r['geometric_pixels']} | "
              f"{float(hp):.0f} ({cap}) |")
