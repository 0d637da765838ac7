#!/usr/bin/python3
# octocloud against Blender Cycles on one scene file (bench/blender/README.md; not CI).
#
#   bench/blender/compare.py --scene bench/blender/scenes/ground.json --octocloud build-cpu/octocloud \
#       [--blender blender] [--spp 64,256] [--size 160x120] [--threads 2] [--work DIR]
#
# For every spp N: two octocloud renders and two Cycles renders with independent seeds, then
#   relMSE(x, ref) = mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01)
# (docs/method.md section 6, the project's definition), and
#   cross   = relMSE(octocloud seed A, Cycles seed A)         both renderers' noise + any bias
#   noise_o = relMSE(octocloud seed A, octocloud seed B) / 2  octocloud's own noise at N spp
#   noise_c = relMSE(Cycles seed A, Cycles seed B) / 2        Cycles' own noise at N spp
#   excess  = cross / (noise_o + noise_c)                     ~1 when they agree within noise
#   bias    = relMSE(mean of octocloud's two, mean of Cycles' two) - (noise_o + noise_c) / 2
#             (the squared relative bias; about 0, within its own noise, when they agree)
# the per-channel ratio of the image means (a global scale error shows here first), and the
# render seconds; time to relMSE e (--target) is estimated as seconds * noise / e (relMSE ~ 1 / spp
# for octocloud; Cycles' Sobol sampling can converge faster, so its estimate is conservative).
# Needs python3 with numpy (Debian python3-numpy) and Blender (Debian's 3.4.1: apt-get install
# blender).
import argparse
import json
import os
import re
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def read_pfm(path):
    with open(path, "rb") as f:
        if f.readline().strip() != b"PF":
            raise SystemExit(path + ": not a colour PFM")
        w, h = (int(v) for v in f.readline().split())
        scale = float(f.readline())
        data = np.frombuffer(f.read(), dtype="<f4" if scale < 0 else ">f4")
    return data.reshape(h, w, 3).astype(np.float64)


def relmse(x, ref):
    return float(np.mean((x - ref) ** 2 / (ref ** 2 + 0.01)))


def run(cmd, log):
    t = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.time() - t
    with open(log, "w") as f:
        f.write(" ".join(cmd) + "\n" + p.stdout)
    if p.returncode != 0:
        raise SystemExit("failed (%d): %s\n%s" % (p.returncode, " ".join(cmd), p.stdout[-2000:]))
    return p.stdout, wall


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scene", required=True)
    ap.add_argument("--octocloud", required=True)
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--spp", default="64,256", help="comma-separated spp counts")
    ap.add_argument("--size", help="WxH (default: the scene's)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seeds", default="1,2", help="two seeds: A,B")
    ap.add_argument("--work", default="/tmp/oc-blender")
    ap.add_argument("--json", help="also write the figures here")
    ap.add_argument("--target", type=float, default=1e-4, help="relMSE for the time-to estimate")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    with open(a.scene) as f:
        scene = json.load(f)
    seeds = [int(s) for s in a.seeds.split(",")]
    name = os.path.splitext(os.path.basename(a.scene))[0]
    size = ["--size", a.size] if a.size else []

    # The cloud's boundary, for the scene's model, resolution and fill (a physical cloud needs it;
    # written always, it is cheap and shows the mesh Cycles would use).
    boundary = os.path.join(a.work, name + "-boundary.obj")
    model = scene.get("model")
    if model:
        model = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(a.scene)), model))
        cmd = [a.octocloud, "export-leaves", "--model", model, "--out", boundary, "--boundary"]
        if "resolution" in scene:
            cmd += ["--res", repr(float(scene["resolution"]))]
        if "fill" in scene:
            cmd += ["--fill", scene["fill"]]
        run(cmd, os.path.join(a.work, name + "-export.log"))
    else:
        boundary = None

    rows = []
    for n in (int(v) for v in a.spp.split(",")):
        img = {"oc": [], "cy": []}
        secs = {"oc": [], "cy": []}
        for s in seeds:
            out = os.path.join(a.work, "%s-oc-%d-s%d.pfm" % (name, n, s))
            st = out[:-4] + ".json"
            run([a.octocloud, "render", "--scene", a.scene, "--out", out, "--spp", str(n), "--seed",
                 str(s), "--backend", "cpu", "--stats", st] + size, out[:-4] + ".log")
            with open(st) as f:
                secs["oc"].append(json.load(f)["render_seconds"])
            img["oc"].append(read_pfm(out))
            out = os.path.join(a.work, "%s-cy-%d-s%d.pfm" % (name, n, s))
            cmd = [a.blender, "-b", "--factory-startup", "--python",
                   os.path.join(HERE, "cycles_scene.py"), "--", "--scene", a.scene, "--out", out,
                   "--spp", str(n), "--seed", str(s), "--threads", str(a.threads)]
            if boundary:
                cmd += ["--boundary", boundary]
            if a.size:
                cmd += ["--size", a.size]
            text, _ = run(cmd, out[:-4] + ".log")
            m = re.search(r"^CYCLES_RESULT (.*)$", text, re.M)
            secs["cy"].append(json.loads(m.group(1))["render_seconds"])
            img["cy"].append(read_pfm(out))
        o1, o2 = img["oc"]
        c1, c2 = img["cy"]
        cross = relmse(o1, c1)
        noise_o = relmse(o1, o2) / 2
        noise_c = relmse(c1, c2) / 2
        bias = relmse((o1 + o2) / 2, (c1 + c2) / 2) - (noise_o + noise_c) / 2
        ratio = ((o1 + o2).mean(axis=(0, 1)) / (c1 + c2).mean(axis=(0, 1))).tolist()
        row = {"scene": name, "spp": n, "width": o1.shape[1], "height": o1.shape[0],
               "cross_relMSE": cross, "oc_noise": noise_o, "cycles_noise": noise_c,
               "excess": cross / (noise_o + noise_c) if noise_o + noise_c > 0 else float("nan"),
               "bias2_estimate": bias, "mean_ratio_oc_over_cycles": ratio,
               "oc_seconds": float(np.mean(secs["oc"])), "cycles_seconds": float(np.mean(secs["cy"]))}
        row["target"] = a.target
        for k, e in (("oc", noise_o), ("cycles", noise_c)):
            row[k + "_seconds_to_target"] = row[k + "_seconds"] * e / a.target
        rows.append(row)
        print("%-8s %5d spp %dx%d  cross %.3e  noise oc %.3e cycles %.3e  excess %.2f  bias^2 %+.1e  "
              "mean ratio oc/cycles %s  seconds oc %.2f cycles %.2f  (to relMSE %.0e: oc %.3g s, "
              "cycles %.3g s)" % (name, n, row["width"], row["height"], cross, noise_o, noise_c,
                                  row["excess"], bias, " ".join("%.5f" % r for r in ratio),
                                  row["oc_seconds"], row["cycles_seconds"], a.target,
                                  row["oc_seconds_to_target"], row["cycles_seconds_to_target"]),
              flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
