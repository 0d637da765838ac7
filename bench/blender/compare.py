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


def cycles_grid(src, dst, k):
    # The grid of src ('density', octocloud's export: one voxel a leaf, octocloud's world frame)
    # as Cycles 3.4 must be given it to sample the same field, every voxel cut into k^3 voxels of
    # its value (k = 1: the voxels themselves, for octocloud's linear interpolation).
    #
    # Cut (box interpolation, k > 1): Cycles interpolates a grid trilinearly, octocloud holds a
    # leaf's density constant, and k^3 copies confine the interpolation to bands of one fine voxel
    # around each face (a ray crossing a band integrates the same optical depth as the step to
    # first order).
    #
    # Cycles 3.4's sampling, measured with check_grid_sampling.py (a single voxel of density 1,
    # orthographic transmittance profiles against the trilinear tent): it puts voxel i's value at
    # index i + 1/2, half a voxel off OpenVDB's convention (the centre at index i), and it blends
    # wrongly where an index coordinate is negative (the profile loses 14% of its optical depth
    # there). So the grid is re-indexed to start at index 2 (a zero border of one voxel, every
    # voxel stored, index 1 up), and its translation moved by half a voxel: with both, the
    # profiles agree with the tent to 1.2e-3 of transmittance.
    import pyopenvdb as vdb
    g = vdb.read(src, "density")
    lo, hi = g.evalActiveVoxelBoundingBox()
    a = np.zeros(tuple(hi[i] - lo[i] + 1 for i in range(3)), np.float32)
    g.copyToArray(a, ijk=lo)
    b = np.repeat(np.repeat(np.repeat(a, k, 0), k, 1), k, 2) if k > 1 else a
    b = np.pad(b, 1)  # a border of zeros: the trilinear field reaches half a voxel past the last
    v = g.transform.voxelSize()[0]
    t = g.transform.indexToWorld(tuple(lo))  # the centre of voxel lo
    vf = v / k
    # World centre of b[0, 0, 0] (octocloud's convention): lo's fine voxel 0, one border voxel out.
    c0 = [t[i] - v / 2 + vf / 2 - vf for i in range(3)]
    base = 1  # b[0, 0, 0] goes to index 1: every index of the grid is positive
    f = vdb.FloatGrid()
    f.name = "density"
    # A negative tolerance stores every voxel (tolerance 0 stores constant 8^3 blocks as active
    # tiles, which Cycles 3.4 rendered empty).
    f.copyFromArray(b, ijk=(base, base, base), tolerance=-1)
    xf = vdb.createLinearTransform(voxelSize=vf)
    # Cycles puts index i at T + (i + 1/2) vf; b[j] belongs at c0 + j vf, index j + base.
    xf.translate(tuple(c0[i] - (base + 0.5) * vf for i in range(3)))
    f.transform = xf
    f.gridClass = vdb.GridClass.FOG_VOLUME
    vdb.write(dst, grids=[f])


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
    ap.add_argument("--upsample", type=int, default=4,
                    help="a volume for Cycles: each leaf cut into K^3 voxels (see cycles_grid)")
    ap.add_argument("--volume-step-rate", type=float, default=0.25,
                    help="Cycles' volume step rate for a volume (in voxels of the upsampled grid)")
    ap.add_argument("--sigma-t", type=float, help="override the scene's sigma_t (both renderers)")
    ap.add_argument("--model", help="override the scene's model (both renderers)")
    ap.add_argument("--interpolation", choices=("box", "linear"),
                    help="override the scene's (a volume): linear gives Cycles the grid's own "
                         "voxels, which it interpolates trilinearly as octocloud then does")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    with open(a.scene) as f:
        scene = json.load(f)
    if a.sigma_t is not None or a.model or a.interpolation:
        # A copy of the scene with the overrides, in the work folder.
        if a.sigma_t is not None:
            scene["cloud"]["sigma_t"] = a.sigma_t
        if a.interpolation:
            scene["interpolation"] = a.interpolation
        model_path = a.model or os.path.join(os.path.dirname(os.path.abspath(a.scene)),
                                             scene["model"])
        scene["model"] = os.path.abspath(model_path)
        tag = "%s-%s-st%g-%s" % (os.path.splitext(os.path.basename(a.scene))[0],
                                 os.path.splitext(os.path.basename(scene["model"]))[0],
                                 scene["cloud"]["sigma_t"], scene.get("interpolation", "box"))
        alt = os.path.join(a.work, tag + ".json")  # the model as an absolute path
        with open(alt, "w") as f:
            json.dump(scene, f)
        a.scene = alt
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

    # A volume model, or a mesh with coverage density: the cloud is heterogeneous, so Cycles gets
    # the octree's own leaves and densities as a grid (export-leaves --out .vdb, in octocloud's
    # world frame), upsampled for box interpolation. With linear interpolation the leaves are the
    # grid's voxels at their own values (export-leaves builds box leaves), which Cycles
    # interpolates trilinearly as octocloud does: no upsampling.
    volume = None
    if model and (model.endswith(".vdb") or model.endswith(".nvdb") or
                  scene.get("cloud", {}).get("density") == "coverage"):
        leaves = os.path.join(a.work, name + "-leaves.vdb")
        cmd = [a.octocloud, "export-leaves", "--model", model, "--out", leaves]
        if "resolution" in scene:
            cmd += ["--res", repr(float(scene["resolution"]))]
        if "fill" in scene:
            cmd += ["--fill", scene["fill"]]
        if scene.get("cloud", {}).get("density") == "coverage":
            cmd += ["--density", "coverage"]
        run(cmd, os.path.join(a.work, name + "-export-vdb.log"))
        if scene.get("interpolation", "box") == "linear":
            a.upsample = 1
        volume = os.path.join(a.work, name + "-cycles-x%d.vdb" % a.upsample)
        cycles_grid(leaves, volume, a.upsample)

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
            if volume:
                cmd += ["--volume", volume, "--volume-step-rate", str(a.volume_step_rate)]
            elif boundary:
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
        if volume:
            row["cycles_volume"] = {"upsample": a.upsample, "volume_step_rate": a.volume_step_rate,
                                    "interpolation": scene.get("interpolation", "box")}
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
