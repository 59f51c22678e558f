#!/usr/bin/env python3
"""Markdown tables from the files of `flarelab bench flare` (results.csv, references.csv, ghosts.csv) and
`flarelab bench stability` (stability.csv), for docs/PERFORMANCE.md.
    scripts/bench_tables.py DIR [DIR ...]"""
import csv
import os
import sys


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pct(v):
    return f"{100.0 * float(v):.2f}%"


def ms(v):
    v = float(v)
    return f"{v:.1f}" if v >= 10 else f"{v:.2f}"


def bench(d):
    refs = rows(os.path.join(d, "references.csv"))
    for r in refs:
        print(f"Reference {r['lens']}, sun {r['sun_deg']} deg: {r['width']}x{r['height']} px, {r['ghosts']} ghosts, "
              f"{float(r['rays']):.3g} rays in {float(r['seconds']):.0f} s; its noise: L1 {pct(r['noise_l1'])}, "
              f"relative RMSE {pct(r['noise_relative_rmse'])}\n")
    res = rows(os.path.join(d, "results.csv"))
    print("| method | target | wl | frames | wall ms | GPU ms | coarse | trace* | area* | raster | sprites | CPU record ms "
          "| L1 | rel. RMSE | energy | drawn/culled | Pareto |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in res:
        mark = " (default)" if r["is_default"] == "1" else (" (baseline)" if r["is_baseline"] == "1" else "")
        print(f"| {r['method']}{mark} | {r['target_width']}x{r['target_height']} | {r['wavelengths']} | {r['frames']} "
              f"| {ms(r['wall_frame_ms'])} | {ms(r['gpu_total_ms'])} | {ms(r['gpu_coarse_ms'])} | {ms(r['gpu_trace_ms'])} "
              f"| {ms(r['gpu_area_ms'])} | {ms(r['gpu_raster_ms'])} | {ms(r['gpu_sprites_ms'])} | {float(r['cpu_record_ms']):.3f} "
              f"| {pct(r['l1'])} | {pct(r['relative_rmse'])} | {float(r['energy_error']) * 100:+.1f}% "
              f"| {r['drawn']}/{r['culled']} | {'yes' if r['pareto'] == '1' else ''} |")
    print()
    g = rows(os.path.join(d, "ghosts.csv"))
    if g:
        print("| method | ghost (rank) | L1 | energy | reference noise L1 |")
        print("| --- | --- | --- | --- | --- |")
        for r in g:
            print(f"| {r['method']} | {r['ghost']} ({r['rank']}) | {pct(r['l1'])} | {float(r['energy_error']) * 100:+.1f}% "
                  f"| {pct(r['ref_noise_l1'])} |")
        print()


def stability(d):
    res = rows(os.path.join(d, "stability.csv"))
    print("| lens | method | sun deg | f/ | L1 | ref noise | NaN/Inf | failed | jump | folds | GPU lost | TIR | lost |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in res:
        print(f"| {r['lens']} | {r['method']} | {r['sun_deg']} | {float(r['f_number']):.2g} | {pct(r['l1'])} "
              f"| {pct(r['ref_noise_l1'])} | {r['non_finite']} | {r['failed']} | {r['jump']} | {r['folds']} "
              f"| {pct(r['gpu_lost_fraction'])} | {pct(r['tir_fraction'])} | {pct(r['lost_fraction'])} |")
    print()


for d in sys.argv[1:]:
    if os.path.exists(os.path.join(d, "results.csv")):
        bench(d)
    if os.path.exists(os.path.join(d, "stability.csv")):
        stability(d)
