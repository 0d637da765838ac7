#!/usr/bin/env python3
"""Cost against work (issue 12): the dragon from r = 0.03 down to the finest resolution that fits,
shell and solid. For each point, bench/oc_scaling.cpp (build/bench/oc_scaling) loads the mesh,
builds the octree (the fastest of --build-repeats builds), counts the traversal's loop steps per
primary ray, and renders --spp samples at --size with each light estimator (shadow rays, light
cache). Writes scaling.csv, scaling.json and scaling.png (time and error against 1/r) to
--out-dir and prints the exponents of a least-squares fit of log(figure) against log(1/r).

Error: relMSE (docs/method.md, section 6) of each render against the render of the finest
resolution of its series (same fill, estimator, spp and seed): how far the image at r is from the
finest one. Its noise floor, printed beside it, is the relMSE between two seeds of the finest.

  /usr/bin/python3 bench/scaling.py --backend cpu --size 480x270 --spp 16       # this machine
  /usr/bin/python3 bench/scaling.py --backend cuda                               # 1920x1080, 100 spp

A resolution the octree budget (--max-octree-mb) refuses ends its series (recorded as refused).
Never passes or fails on time.
"""
import argparse
import csv
import json
import math
import os
import struct
import subprocess
import sys
import time

DEFAULT_RES = "0.03,0.02,0.014,0.01,0.007,0.005,0.0035,0.0025,0.0018,0.00125,0.0009,0.000625,0.0005"


def read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, dims, scale, body = data.split(b"\n", 3)
    w, h = map(int, dims.split())
    assert magic == b"PF" and float(scale) < 0, path
    return struct.unpack("<%df" % (w * h * 3), body[: w * h * 12])


def rel_mse(x, ref):
    return sum((a - b) ** 2 / (b * b + 0.01) for a, b in zip(x, ref)) / len(ref)


def fit_exponent(xs, ys):
    """Slope of log(y) against log(x), least squares; None with fewer than 2 positive points."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx if sxx > 0 else None


def run_point(args, res, fill, estimator, out=None, seed=None):
    exe = os.path.join(args.bin_dir, "bench", "oc_scaling")  # a build folder, or a staged one
    if not os.path.exists(exe):
        exe = os.path.join(args.bin_dir, "oc_scaling")
    cmd = [exe, "--model", args.model, "--res", str(res),
           "--fill", fill, "--size", args.size, "--spp", str(args.spp), "--estimator", estimator,
           "--backend", args.backend, "--max-octree-mb", str(args.max_octree_mb),
           "--build-repeats", str(args.build_repeats if estimator == "none" else 1)]
    if args.scene:
        cmd += ["--scene", args.scene]
    if out:
        cmd += ["--out", out]
    if seed is not None:
        cmd += ["--seed", str(seed)]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        return None, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"exit {p.returncode}"
    j = json.loads(p.stdout.strip().splitlines()[-1])
    j["wall_seconds"] = time.time() - t0
    return j, None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin-dir", default="build")
    ap.add_argument("--model", default="assets/dragon_vrip.ply.gz")
    ap.add_argument("--scene", default="assets/scenes/dragon.json")
    ap.add_argument("--res", default=DEFAULT_RES, help="comma-separated leaf edges, coarse to fine")
    ap.add_argument("--fills", default="shell,solid")
    ap.add_argument("--size", default="1920x1080")
    ap.add_argument("--spp", type=int, default=100)
    ap.add_argument("--backend", default="cpu")
    ap.add_argument("--estimators", default="shadow,cache")
    ap.add_argument("--render-finest", type=float, default=0.0,
                    help="render only at r >= this (build and traversal at every r); 0: all")
    ap.add_argument("--build-repeats", type=int, default=3)
    ap.add_argument("--max-octree-mb", type=float, default=16384)
    ap.add_argument("--out-dir", default=None)
    args = ap.parse_args()
    out_dir = args.out_dir or os.path.join("bench", "results", f"scaling-{args.backend}")
    os.makedirs(out_dir, exist_ok=True)
    resolutions = [float(r) for r in args.res.split(",")]
    estimators = [e for e in args.estimators.split(",") if e]

    rows = []
    for fill in args.fills.split(","):
        for res in resolutions:
            base, err = run_point(args, res, fill, "none")
            if base is None:
                print(f"{fill} r={res}: refused: {err}", flush=True)
                rows.append({"fill": fill, "res": res, "refused": err})
                break
            row = {k: base[k] for k in ("fill", "res", "leaves", "nodes", "bytes", "traversal_bytes",
                                        "build_seconds", "build_cpu_seconds", "primary_steps_per_ray",
                                        "primary_rays_per_second", "triangles", "load_seconds",
                                        "backend", "device", "width", "height")}
            row["inv_res"] = 1.0 / res
            if res >= args.render_finest:
                for est in estimators:
                    img = os.path.join(out_dir, f"{fill}-{est}-{res:g}.pfm")
                    j, err = run_point(args, res, fill, est, out=img)
                    if j is None:
                        print(f"{fill} r={res} {est}: failed: {err}", flush=True)
                        continue
                    row[f"render_seconds_{est}"] = j["render_seconds"]
                    row[f"samples_per_second_{est}"] = j["samples_per_second"]
                    row[f"light_cache_seconds_{est}"] = j["light_cache_seconds"]
                    row[f"image_{est}"] = img
            rows.append(row)
            print(f"{fill} r={res}: {row['leaves']} leaves, {row['bytes'] / 2**20:.1f} MiB, build "
                  f"{row['build_seconds']:.3f} s, {row['primary_steps_per_ray']:.1f} steps/ray, render "
                  + ", ".join(f"{e} {row.get('render_seconds_' + e, float('nan')):.2f} s" for e in estimators),
                  flush=True)

    # Errors against the finest rendered resolution of each series, and that finest's noise floor.
    floors = {}
    for fill in args.fills.split(","):
        series = [r for r in rows if r["fill"] == fill and "refused" not in r]
        for est in estimators:
            rendered = [r for r in series if f"image_{est}" in r]
            if not rendered:
                continue
            finest = min(rendered, key=lambda r: r["res"])
            ref = read_pfm(finest[f"image_{est}"])
            for r in rendered:
                r[f"relmse_vs_finest_{est}"] = rel_mse(read_pfm(r[f"image_{est}"]), ref)
            other = os.path.join(out_dir, f"{fill}-{est}-{finest['res']:g}-seed2.pfm")
            j, err = run_point(args, finest["res"], fill, est, out=other, seed=2)
            if j is not None:
                floors[f"{fill}_{est}"] = rel_mse(read_pfm(other), ref)

    fits = {}
    for fill in args.fills.split(","):
        series = [r for r in rows if r["fill"] == fill and "refused" not in r]
        keys = ["leaves", "bytes", "build_seconds", "primary_steps_per_ray"] + \
               [f"render_seconds_{e}" for e in estimators]
        for k in keys:
            pts = [(r["inv_res"], r.get(k)) for r in series if r.get(k)]
            e = fit_exponent([p[0] for p in pts], [p[1] for p in pts])
            fits[f"{fill}.{k}"] = e
    print("\nexponents of each figure against 1/r (least squares on logs):")
    for k, v in fits.items():
        print(f"  {k}: {'n/a' if v is None else f'{v:.2f}'}")
    print("noise floors (relMSE between two seeds at the finest rendered r):", floors)

    fields = ["fill", "res", "inv_res", "leaves", "nodes", "bytes", "traversal_bytes", "build_seconds",
              "build_cpu_seconds", "primary_steps_per_ray", "primary_rays_per_second"]
    for e in estimators:
        fields += [f"render_seconds_{e}", f"samples_per_second_{e}", f"light_cache_seconds_{e}",
                   f"relmse_vs_finest_{e}"]
    fields += ["refused", "backend", "device", "width", "height", "triangles"]
    with open(os.path.join(out_dir, "scaling.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)
    with open(os.path.join(out_dir, "scaling.json"), "w") as f:
        json.dump({"args": vars(args), "rows": rows, "fits": fits, "noise_floors": floors}, f, indent=1)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found: no plot (apt-get install python3-matplotlib)")
        return
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.8))
    for fill, mark in (("shell", "o"), ("solid", "s")):
        series = [r for r in rows if r["fill"] == fill and "refused" not in r]
        if not series:
            continue
        x = [r["inv_res"] for r in series]
        ax[0].loglog(x, [r["build_seconds"] for r in series], mark + "-", label=f"{fill}: CPU build")
        for e, ls in zip(estimators, ("--", ":")):
            pts = [(r["inv_res"], r[f"render_seconds_{e}"]) for r in series if f"render_seconds_{e}" in r]
            if pts:
                ax[0].loglog(*zip(*pts), mark + ls, label=f"{fill}: render, {e}")
            pts = [(r["inv_res"], r[f"relmse_vs_finest_{e}"]) for r in series
                   if r.get(f"relmse_vs_finest_{e}", 0) > 0]
            if pts:
                ax[2].loglog(*zip(*pts), mark + ls, label=f"{fill}, {e}")
            if f"{fill}_{e}" in floors:
                ax[2].axhline(floors[f"{fill}_{e}"], ls=ls, lw=0.8, color="grey")
        ax[1].loglog(x, [r["leaves"] for r in series], mark + "-", label=f"{fill}: leaves")
        ax[1].loglog(x, [r["primary_steps_per_ray"] for r in series], mark + "--", label=f"{fill}: steps / primary ray")
    dev = rows[0].get("device", args.backend) if rows else args.backend
    ax[0].set(xlabel="1 / r", ylabel="seconds", title=f"time ({dev}; render {args.size}, {args.spp} spp)")
    ax[1].set(xlabel="1 / r", title="work: leaves and traversal steps")
    ax[2].set(xlabel="1 / r", ylabel="relMSE", title="error against the finest r (grey: noise floor)")
    for a in ax:
        a.grid(True, which="both", lw=0.3)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "scaling.png"), dpi=110)
    print("wrote", os.path.join(out_dir, "scaling.csv"), "and scaling.png")


if __name__ == "__main__":
    sys.exit(main())
