#!/usr/bin/python3
# Where and how Blender Cycles samples an OpenVDB grid (not CI; compare.py's cycles_grid relies
# on what this measures). Run with the system python (python3-openvdb, python3-numpy):
#
#   bench/blender/check_grid_sampling.py [--blender blender] [--work /tmp/oc-grid-sampling]
#
# One voxel of density 1 (voxel size 1) in a purely absorbing volume, seen by an orthographic
# camera along -z against a white sky: the transmittance across x (at y = 1/64) is
# exp(-tent(x - c) tent(y - c_y)) for a trilinear field whose voxel centre lies at x = c, with
# tent(u) = max(0, 1 - |u|) (the integral of the tent along z is 1). Three grids:
#   openvdb   voxel (0, 0, 0), no translation: OpenVDB's convention puts its centre at x = 0;
#   positive  voxel (4, 4, 4) in a zero border, translated by -4: the same centre, positive indices;
#   shifted   the positive grid translated by a further -1/2 voxel (what compare.py gives Cycles).
# For each it prints the centre of the measured profile and its largest deviation from the tent
# centred at 0. Blender 3.4.1 (Debian): openvdb centre +0.59 (half a voxel off, and 14% of the
# optical depth lost left of x = -0.5, where index coordinates are negative); positive centre
# +0.50; shifted centre 0.000, within 1.2e-3 of the tent's transmittance.
import argparse
import math
import os
import subprocess
import sys

try:
    import bpy  # inside Blender: render one grid
except ImportError:
    bpy = None


def render_in_blender():
    argv = sys.argv[sys.argv.index("--") + 1:]
    path, out = argv[0], argv[1]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    sc.render.engine = "CYCLES"
    sc.cycles.device = "CPU"
    sc.cycles.samples = 256
    sc.cycles.use_denoising = False
    sc.render.resolution_x, sc.render.resolution_y = 128, 8
    sc.render.resolution_percentage = 100
    sc.cycles.volume_step_rate = 0.05
    sc.cycles.volume_max_steps = 4096
    sc.view_settings.view_transform = "Standard"
    w = bpy.data.worlds.new("sky")
    sc.world = w
    w.use_nodes = True
    w.node_tree.nodes["Background"].inputs["Color"].default_value = (1, 1, 1, 1)
    w.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
    vol = bpy.data.volumes.new("grid")
    vol.filepath = path
    o = bpy.data.objects.new("grid", vol)
    sc.collection.objects.link(o)
    m = bpy.data.materials.new("absorb")
    m.use_nodes = True
    nt = m.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out_node = nt.nodes.new("ShaderNodeOutputMaterial")
    info = nt.nodes.new("ShaderNodeVolumeInfo")
    ab = nt.nodes.new("ShaderNodeVolumeAbsorption")
    ab.inputs["Color"].default_value = (0, 0, 0, 1)  # absorption = density
    nt.links.new(info.outputs["Density"], ab.inputs["Density"])
    nt.links.new(ab.outputs[0], out_node.inputs["Volume"])
    vol.materials.append(m)
    cam = bpy.data.cameras.new("cam")
    cam.type = "ORTHO"
    cam.ortho_scale = 4.0  # x in [-2, 2], 1/32 a pixel
    co = bpy.data.objects.new("cam", cam)
    sc.collection.objects.link(co)
    sc.camera = co
    co.location = (0.0, 0.0, 10.0)
    sc.render.image_settings.file_format = "OPEN_EXR"
    sc.render.filepath = out
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(out)
    px = list(img.pixels)
    width, height = img.size
    row = height // 2
    print("ROW", " ".join("%.6f" % px[(row * width + x) * 4] for x in range(width)), flush=True)


def make_grid(path, index, translate):
    import pyopenvdb as vdb
    g = vdb.FloatGrid()
    g.name = "density"
    acc = g.getAccessor()
    for x in range(-2, 3):
        for y in range(-2, 3):
            for z in range(-2, 3):
                acc.setValueOn((index + x, index + y, index + z), 0.0)
    acc.setValueOn((index, index, index), 1.0)
    xf = vdb.createLinearTransform(voxelSize=1.0)
    xf.translate((translate, translate, translate))
    g.transform = xf
    g.gridClass = vdb.GridClass.FOG_VOLUME
    vdb.write(path, grids=[g])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--blender", default="blender")
    ap.add_argument("--work", default="/tmp/oc-grid-sampling")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    y = 1.0 / 64.0  # the row's pixel centre
    for name, index, translate in (("openvdb", 0, 0.0), ("positive", 4, -4.0),
                                   ("shifted", 4, -4.5)):
        grid = os.path.join(a.work, name + ".vdb")
        make_grid(grid, index, translate)
        p = subprocess.run([a.blender, "-b", "--factory-startup", "--python",
                            os.path.abspath(__file__), "--", grid,
                            os.path.join(a.work, name + ".exr")],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        rows = [l for l in p.stdout.splitlines() if l.startswith("ROW ")]
        if p.returncode != 0 or not rows:
            raise SystemExit("blender failed:\n" + p.stdout[-2000:])
        t = [float(v) for v in rows[0].split()[1:]]
        xs = [-2.0 + (i + 0.5) / 32.0 for i in range(len(t))]
        tau = [-math.log(max(v, 1e-9)) for v in t]
        centre = sum(x * d for x, d in zip(xs, tau)) / max(sum(tau), 1e-12)
        worst = max(abs(v - math.exp(-max(0.0, 1.0 - abs(x)) * (1.0 - y))) for x, v in zip(xs, t))
        print("%-9s index %d translate %+.1f: profile centre %+.3f, largest deviation from the "
              "tent at 0: %.4f" % (name, index, translate, centre, worst), flush=True)


if __name__ == "__main__":
    if bpy is not None:
        render_in_blender()
    else:
        main()
