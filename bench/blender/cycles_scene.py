# Builds an octocloud scene file's scene in Blender Cycles and renders it to linear float
# (an independent renderer to compare octocloud with; bench/blender/compare.py drives it).
#
#   blender -b --factory-startup --python bench/blender/cycles_scene.py -- \
#       --scene S.json [--boundary leaves.obj] --out cycles.exr|cycles.pfm --spp N \
#       [--threads T] [--seed S] [--size WxH] [--sphere-segments U]
#
# Debian's Blender 3.4.1 (apt-get install blender). Prints one line "CYCLES_RESULT {json}" with
# the render time. No fudge factors: every conversion between the two renderers' conventions is
# derived below where it is made.
import argparse
import json
import math
import os
import sys
import tempfile
import time

import bpy
import bmesh
import numpy as np
from mathutils import Matrix, Vector

# ---- octocloud's defaults (render/scene.h, render/camera.h, render/renderer.h FrameSettings,
# app/render_job.h): a key absent from a scene file keeps these in `octocloud render --scene`.
DEFAULTS = {
    "size": [640, 480],
    "spp": 16,
    "exposure": 1.0,
    "max_bounces": 5,
    "camera": {"eye": [0.0, 0.1, 2.2], "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0],
               "fov_y_deg": 40.0},
    "sky": [0.55, 0.65, 0.8],
    "ground": {"y": -0.75, "albedo": [0.6, 0.6, 0.6]},
    "light": {"position": [1.5, 2.5, 1.5], "intensity": [12.0, 11.5, 10.5], "radius": 0.05},
    "sphere": None,
    "sphere_defaults": {"center": [0.9, -0.45, 0.3], "radius": 0.3, "material": "glass",
                        "ior": 1.5, "tint": [1.0, 1.0, 1.0]},
    "cloud": {"model": "report", "alpha": 0.35, "albedo": [1.0, 1.0, 1.0], "g": 0.0,
              "density": "uniform", "max_volume_bounces": 64},
}
# grid, density_cutoff, keep_units, interpolation: how octocloud builds a volume model; Cycles
# gets the grid itself (--volume), interpolated trilinearly.
TOP_KEYS = {"model", "resolution", "fill", "grid", "density_cutoff", "keep_units",
            "interpolation", "camera", "size", "spp", "cloud", "ground", "light",
            "sky", "sphere", "max_bounces", "exposure", "comment"}
CLOUD_KEYS = {"alpha", "albedo", "threshold", "estimator", "light_cache_samples",
              # the physical medium (render/scene.h): extinction per world unit,
              # single-scattering albedo, Henyey-Greenstein g, density, volume bounces
              "model", "sigma_t", "g", "density", "max_volume_bounces"}


def die(msg):
    print("cycles_scene.py: " + msg, file=sys.stderr)
    sys.exit(1)


def args_after_dashes():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(prog="cycles_scene.py")
    ap.add_argument("--scene", required=True)
    ap.add_argument("--boundary", help="export-leaves --boundary OBJ (a physical cloud of a mesh)")
    ap.add_argument("--volume",
                    help="a .vdb float grid 'density' in octocloud's world frame (export-leaves "
                         "--out x.vdb, upsampled by compare.py): a heterogeneous physical cloud")
    ap.add_argument("--volume-step-rate", type=float, default=0.25,
                    help="Cycles' volume step rate for --volume (smaller: finer ray marching)")
    ap.add_argument("--out", required=True, help=".exr or .pfm (linear float)")
    ap.add_argument("--spp", type=int, required=True)
    ap.add_argument("--threads", type=int, default=0, help="0: all cores")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--size", help="WxH (default: the scene's)")
    ap.add_argument("--sphere-segments", type=int, default=512,
                    help="UV sphere segments around (half as many rings); 512: silhouette "
                         "within 2e-5 radii of the true sphere")
    return ap.parse_args(argv)


# ---- axes: octocloud is right-handed with y up; Blender is right-handed with z up.
# (x, y, z)_oc -> (x, -z, y)_blender is the rotation by +90 degrees about x (the matrix
# [[1,0,0],[0,0,-1],[0,1,0]] has determinant +1), so handedness, cross products and face
# orientation carry over unchanged: oc's +y (up) is Blender's +z, oc's +z (towards the default
# camera) is Blender's -y (Blender's "front" view looks along +y).
def to_bl(v):
    return Vector((float(v[0]), -float(v[2]), float(v[1])))


def rgba(c):
    return (float(c[0]), float(c[1]), float(c[2]), 1.0)


def load_scene(path):
    with open(path) as f:
        j = json.load(f)
    unknown = set(j) - TOP_KEYS
    if unknown:
        die("unknown key(s) in %s: %s" % (path, ", ".join(sorted(unknown))))
    s = json.loads(json.dumps(DEFAULTS))
    for k in ("size", "spp", "exposure", "max_bounces", "sky", "model", "resolution", "fill"):
        if k in j:
            s[k] = j[k]
    for k in ("camera", "light"):
        s[k].update(j.get(k, {}))
    if "ground" in j:
        s["ground"] = None if j["ground"] is None else {**DEFAULTS["ground"], **j["ground"]}
    if j.get("sphere") is not None:
        s["sphere"] = {**DEFAULTS["sphere_defaults"], **j["sphere"]}
    c = j.get("cloud", {})
    bad = set(c) - CLOUD_KEYS
    if bad:
        die("unknown cloud key(s): " + ", ".join(sorted(bad)))
    s["cloud"].update(c)
    return s


def clear_scene():
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o, do_unlink=True)
    for block in (bpy.data.meshes, bpy.data.materials, bpy.data.lights, bpy.data.cameras):
        for b in list(block):
            block.remove(b)


def new_object(name, mesh):
    o = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(o)
    return o


def node_material(name):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nt = m.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    out.target = "CYCLES"
    return m, nt, out


def add_ground(g):
    # octocloud: the infinite Lambertian plane y = ground_y, lit from either side (the normal
    # faces the incoming ray). Here: a plane of half-size 1e7 at z = ground_y, made of nested
    # square rings (half-sizes 10, 100, ..., 1e7) so that every hit near the scene is computed
    # from vertices of magnitude <= 10 (float positions good to ~1e-6, not the ~1 of one
    # 1e7-wide quad). With the edge at 1e5, from the camera (about 1 above the plane) it lay
    # 1e-5 rad below the horizon, a fifth of a percent of a pixel at 160x120, but at the horizon
    # the octocloud image shows ground there and Cycles sky: a bias of relMSE ~5e-9 in the lit
    # ground scene, as large as both renderers' noise at 1024 spp (measured,
    # bench/results/blender-notes.md). Out to 1e7 it is 1e-7 rad, far below everything else.
    z = float(g["y"])
    sizes = [10.0, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7]
    verts, faces = [], []
    corners = [(-1, -1), (1, -1), (1, 1), (-1, 1)]  # counter-clockwise seen from +z
    for s in sizes:
        for cx, cy in corners:
            verts.append((cx * s, cy * s, z))
    faces.append((0, 1, 2, 3))
    for r in range(len(sizes) - 1):
        a, b = 4 * r, 4 * (r + 1)
        for k in range(4):
            k1 = (k + 1) % 4
            faces.append((a + k, b + k, b + k1, a + k1))
    me = bpy.data.meshes.new("ground")
    me.from_pydata(verts, [], faces)
    me.validate()
    o = new_object("ground", me)
    m, nt, out = node_material("ground")
    bsdf = nt.nodes.new("ShaderNodeBsdfDiffuse")  # roughness 0: Lambert, albedo / pi
    bsdf.inputs["Color"].default_value = rgba(g["albedo"])
    bsdf.inputs["Roughness"].default_value = 0.0
    nt.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    me.materials.append(m)


def add_sphere(s, segments):
    bm = bmesh.new()
    bmesh.ops.create_uvsphere(bm, u_segments=segments, v_segments=max(8, segments // 2),
                              radius=float(s["radius"]))
    me = bpy.data.meshes.new("sphere")
    bm.to_mesh(me)
    bm.free()
    for p in me.polygons:
        p.use_smooth = True  # interpolated normals: the shading normal of the true sphere
    o = new_object("sphere", me)
    o.location = to_bl(s["center"])
    m, nt, out = node_material("sphere")
    # octocloud glass: exact unpolarised Fresnel, reflect with probability F else refract,
    # throughput times tint at every hit. Cycles' sharp Glass BSDF: the same Fresnel choice, its
    # colour multiplying both lobes. Mirror: perfect reflection times tint = sharp Glossy BSDF
    # (no Fresnel) with colour tint.
    if s["material"] == "glass":
        bsdf = nt.nodes.new("ShaderNodeBsdfGlass")
        bsdf.distribution = "SHARP"
        bsdf.inputs["IOR"].default_value = float(s["ior"])
    elif s["material"] == "mirror":
        bsdf = nt.nodes.new("ShaderNodeBsdfGlossy")
        bsdf.distribution = "SHARP"
    else:
        die("sphere.material must be glass or mirror")
    bsdf.inputs["Color"].default_value = rgba(s["tint"])
    nt.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    me.materials.append(m)


def read_boundary_obj(path):
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                x, y, z = (float(t) for t in line.split()[1:4])
                verts.append(tuple(to_bl((x, y, z))))
            elif line.startswith("f "):
                faces.append(tuple(int(t.split("/")[0]) - 1 for t in line.split()[1:]))
    if not verts or not faces:
        die(path + ": no vertices or faces")
    return verts, faces


def add_volume_cloud(c, path, step_rate):
    # The grid in octocloud's world frame as a Volume object, turned into Blender's frame by the
    # axis map (x, y, z) -> (x, -z, y) (a rotation of +90 degrees about x). Its density
    # attribute times sigma_t feeds the same Scatter + Absorption pair as the homogeneous cloud,
    # so the extinction is sigma_t * density and the albedo the scene's. Cycles ray-marches a
    # heterogeneous volume; its step is the voxel size times step_rate (scene volume_step_rate).
    sigma_t = float(c["sigma_t"])
    albedo = c.get("albedo", [1.0, 1.0, 1.0])
    vol = bpy.data.volumes.new("cloud")
    vol.filepath = os.path.abspath(path)
    o = bpy.data.objects.new("cloud", vol)
    bpy.context.scene.collection.objects.link(o)
    vol.grids.load()
    if not any(g.name == "density" for g in vol.grids):
        die(path + ": Blender found no grid 'density' (" + vol.grids.error_message + ")")
    o.rotation_euler = (math.pi / 2.0, 0.0, 0.0)
    m, nt, out = node_material("cloud")
    info = nt.nodes.new("ShaderNodeVolumeInfo")
    mul = nt.nodes.new("ShaderNodeMath")
    mul.operation = "MULTIPLY"
    mul.inputs[1].default_value = sigma_t
    nt.links.new(info.outputs["Density"], mul.inputs[0])
    sc = nt.nodes.new("ShaderNodeVolumeScatter")
    sc.inputs["Color"].default_value = rgba(albedo)
    sc.inputs["Anisotropy"].default_value = float(c.get("g", 0.0))
    ab = nt.nodes.new("ShaderNodeVolumeAbsorption")
    ab.inputs["Color"].default_value = rgba(albedo)
    nt.links.new(mul.outputs[0], sc.inputs["Density"])
    nt.links.new(mul.outputs[0], ab.inputs["Density"])
    add = nt.nodes.new("ShaderNodeAddShader")
    nt.links.new(sc.outputs[0], add.inputs[0])
    nt.links.new(ab.outputs[0], add.inputs[1])
    nt.links.new(add.outputs[0], out.inputs["Volume"])
    vol.materials.append(m)
    bpy.context.scene.cycles.volume_step_rate = step_rate
    bpy.context.scene.cycles.volume_max_steps = 4096
    return o


def add_cloud(c, boundary):
    model = c.get("model", "report")
    if model == "report":
        # The report's model (per-voxel alpha compositing, the voxel lit at its centre) has no
        # physical counterpart in Cycles. alpha 0 is no cloud at all in octocloud (every leaf
        # adds alpha * ... = 0 and keeps the transmittance at 1): nothing to build.
        if float(c.get("alpha", DEFAULTS["cloud"]["alpha"])) != 0.0:
            die("cloud.model \"report\" with alpha > 0 has no Cycles counterpart: use "
                "\"model\": \"physical\" or alpha 0")
        return None
    if model != "physical":
        die("cloud.model must be \"report\" or \"physical\"")
    if c.get("density", "uniform") != "uniform":
        die("cloud.density \"%s\": only \"uniform\" is representable by the boundary mesh "
            "(a per-leaf density needs a voxel grid)" % c["density"])
    if not boundary:
        die("a physical cloud needs --boundary leaves.obj (octocloud export-leaves --boundary)")
    verts, faces = read_boundary_obj(boundary)
    me = bpy.data.meshes.new("cloud")
    me.from_pydata(verts, [], faces)
    o = new_object("cloud", me)
    m, nt, out = node_material("cloud")
    # A homogeneous medium inside the closed boundary, no surface (the Surface socket left
    # empty: the boundary itself is invisible, only the volume shades). Volume Scatter gives
    # sigma_s = density * colour and adds only that to the extinction (the node alone is a
    # non-absorbing medium of extinction density * colour, Henyey-Greenstein, anisotropy g);
    # Volume Absorption gives sigma_a = density * (1 - colour) (Cycles' svm_node_closure_volume:
    # weight = colour, or 1 - colour for absorption, times density, is both the closure's weight
    # and its extinction). With density = sigma_t and colour = albedo for both:
    # sigma_s + sigma_a = sigma_t and sigma_s / sigma_t = albedo per channel, the medium of
    # octocloud's physical model. (Equivalently: Scatter colour 1 density albedo sigma_t plus
    # Absorption colour 0 density (1 - albedo) sigma_t, for a grey albedo.) Measured, not only
    # read: bench/blender/check_volume_nodes.py (Absorption colour (0.25, 0.5, 1) density 2
    # across L = 1 gives exp(-2 (1 - c)) per channel to 1e-5; Scatter alone with that colour in
    # a furnace of sky 1 gives 1.00 in every channel, so its albedo is 1 and its extinction
    # density * colour), and the absorber-only bunny against octocloud's --aov transmittance
    # (bench/results/blender-notes.md). World units are the same in both scenes (the axis map is
    # a rotation), so sigma_t per world unit needs no scale.
    sigma_t = float(c["sigma_t"])
    albedo = c.get("albedo", [1.0, 1.0, 1.0])
    sc = nt.nodes.new("ShaderNodeVolumeScatter")
    sc.inputs["Color"].default_value = rgba(albedo)
    sc.inputs["Density"].default_value = sigma_t
    sc.inputs["Anisotropy"].default_value = float(c.get("g", 0.0))
    ab = nt.nodes.new("ShaderNodeVolumeAbsorption")
    ab.inputs["Color"].default_value = rgba(albedo)
    ab.inputs["Density"].default_value = sigma_t
    add = nt.nodes.new("ShaderNodeAddShader")
    nt.links.new(sc.outputs[0], add.inputs[0])
    nt.links.new(ab.outputs[0], add.inputs[1])
    nt.links.new(add.outputs[0], out.inputs["Volume"])
    m.cycles.homogeneous_volume = True  # exact distance sampling, no ray marching
    me.materials.append(m)
    return o


def add_light(l):
    # octocloud: a point light of radius R, intensity I per channel: irradiance I cos / d^2 at a
    # receiver (render/scene.h), so a Lambertian ground of albedo a shows a / pi * I cos / d^2.
    # Cycles 3.4: a point light of power P [W] (colour c) has radiant intensity c P / (4 pi)
    # (its disk of radius R facing the receiver has radiance c P / (4 pi) / (pi R^2)), giving
    # irradiance c P / (4 pi) cos / d^2. So c P / (4 pi) = I: P = 4 pi max(I), c = I / max(I).
    I = [float(v) for v in l["intensity"]]
    imax = max(I)
    ld = bpy.data.lights.new("light", "POINT")
    ld.energy = 4.0 * math.pi * imax if imax > 0 else 0.0
    ld.color = tuple(v / imax for v in I) if imax > 0 else (1.0, 1.0, 1.0)
    ld.shadow_soft_size = float(l["radius"])  # the soft-shadow radius, ours
    ld.cycles.cast_shadow = True
    ld.cycles.use_multiple_importance_sampling = True
    ld.cycles.max_bounces = 1024
    o = bpy.data.objects.new("light", ld)
    bpy.context.scene.collection.objects.link(o)
    o.location = to_bl(l["position"])
    # octocloud's light is reached only by next-event estimation: no ray ever hits it, so the
    # camera does not see it and a mirror or glass sphere neither reflects it nor focuses it
    # (no caustic of the light). In Cycles, rays after a glossy or transmission event would hit
    # the light's disk; those are switched off here. Diffuse and volume-scatter visibility stay
    # on: Cycles' next-event estimation for diffuse surfaces and volumes is gated by them, and
    # the diffuse/volume rays that hit the disk are weighted by MIS against it (same
    # expectation as next-event estimation alone).
    o.visible_camera = False
    o.visible_glossy = False
    o.visible_transmission = False
    return o


def add_camera(cam, width, height):
    # octocloud (render/camera.h): forward = normalise(target - eye), right =
    # normalise(cross(forward, up)), true up = cross(right, forward), vertical fov, pixel (i, j)
    # through x = (2(i+u)/W - 1) tan(fov/2) W/H, y = (1 - 2(j+v)/H) tan(fov/2). A Blender camera
    # looks along its local -z with local +y up and local +x right; with sensor fit VERTICAL and
    # angle_y = fov its image plane spans the same tangents (square pixels).
    e, t, u = (np.array(cam[k], dtype=np.float64) for k in ("eye", "target", "up"))
    f = t - e
    f /= np.linalg.norm(f)
    r = np.cross(f, u)
    r /= np.linalg.norm(r)
    up = np.cross(r, f)
    R = Matrix((to_bl(r), to_bl(up), to_bl(-f))).transposed()  # columns: local x, y, z
    cd = bpy.data.cameras.new("camera")
    cd.type = "PERSP"
    cd.sensor_fit = "VERTICAL"
    cd.angle_y = math.radians(float(cam["fov_y_deg"]))
    cd.shift_x = cd.shift_y = 0.0
    cd.clip_start = 1e-4
    cd.clip_end = 1e9
    o = bpy.data.objects.new("camera", cd)
    bpy.context.scene.collection.objects.link(o)
    o.matrix_world = Matrix.Translation(to_bl(e)) @ R.to_4x4()
    bpy.context.scene.camera = o


def write_pfm(path, rgb):
    # rgb: H x W x 3 float32, rows bottom to top (Blender's order and PFM's).
    h, w, _ = rgb.shape
    with open(path, "wb") as f:
        f.write(b"PF\n%d %d\n-1.0\n" % (w, h))
        f.write(np.ascontiguousarray(rgb, dtype="<f4").tobytes())


def main():
    a = args_after_dashes()
    t0 = time.time()
    s = load_scene(a.scene)
    width, height = s["size"]
    if a.size:
        width, height = (int(v) for v in a.size.lower().split("x"))
    clear_scene()
    sc = bpy.context.scene

    # World: octocloud's constant sky (radiance seen by every escaping ray) = a constant
    # background of strength 1.
    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = rgba(s["sky"])
    bg.inputs["Strength"].default_value = 1.0
    sc.world = world

    if s["ground"] is not None:
        add_ground(s["ground"])
    if s["sphere"] is not None:
        add_sphere(s["sphere"], a.sphere_segments)
    if a.volume:
        cloud = add_volume_cloud(s["cloud"], a.volume, a.volume_step_rate)
    else:
        cloud = add_cloud(s["cloud"], a.boundary)
    add_light(s["light"])
    add_camera(s["camera"], width, height)

    r = sc.render
    r.engine = "CYCLES"
    r.resolution_x, r.resolution_y, r.resolution_percentage = width, height, 100
    r.pixel_aspect_x = r.pixel_aspect_y = 1.0
    r.film_transparent = False
    r.use_compositing = False
    r.use_sequencer = False
    r.use_persistent_data = False
    if a.threads > 0:
        r.threads_mode = "FIXED"
        r.threads = a.threads
    # Film: scene-linear radiance straight out. EXR stores the linear render result; the view
    # transform is set to Standard / no look / exposure 0 / gamma 1 anyway.
    vs = sc.view_settings
    vs.view_transform = "Standard"
    vs.look = "None"
    vs.exposure = 0.0
    vs.gamma = 1.0
    sc.display_settings.display_device = "sRGB"

    c = sc.cycles
    c.device = "CPU"
    c.samples = a.spp
    c.seed = a.seed
    c.use_animated_seed = False
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.sample_clamp_direct = 0.0  # 0: no clamping
    c.sample_clamp_indirect = 0.0
    c.light_sampling_threshold = 0.0  # 0.01 by default skips dim lights: a bias
    c.blur_glossy = 0.0
    # Caustics on: octocloud follows diffuse -> glass/mirror -> sky (and ground) paths.
    c.caustics_reflective = True
    c.caustics_refractive = True
    if hasattr(c, "use_guiding"):
        c.use_guiding = False  # path guiding (3.4): off, plain path tracing
    # Pixel filter: octocloud jitters uniformly inside the pixel (a 1-pixel box filter).
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    # Bounces. octocloud's max_bounces M counts surface interactions, each with next-event
    # estimation of the light (the M-th too); the sky is reached by the bounce ray of the
    # interactions 1 .. M-1. Cycles' max_bounces B traces B bounce rays (next-event estimation
    # at interactions 1 .. B+1, the sky included). B = M - 1 gives the same point-light paths;
    # Cycles then also lights the M-th interaction by the sky, which octocloud does not: the
    # bench scenes use M = 32, where such paths (all after Russian roulette) are far below noise.
    #
    # Volume bounces. octocloud's max_volume_bounces V bounds the scattering events of a path in
    # the medium, next-event estimation at every one (the V-th too), and they are counted apart
    # from the surface interactions (render/integrator.h: medium_segment counts volume_bounces,
    # path_step_for counts bounce). Cycles' volume_bounces V does the same (next-event estimation
    # at the scattering event, the path ends after the V-th), but Cycles also counts every
    # volume scattering event in its total `bounce`, which max_bounces caps (path_state_next:
    # bounce + 1 for every non-transparent event, volume scatter included). With the total at
    # B, a dense cloud's paths would be cut after B scattering events in Cycles only (a dark
    # bias in thick media). So the total is B + V and the per-type limits (diffuse, glossy,
    # transmission B each, volume V) do the capping; a path mixing surface types can then take
    # more than B surface interactions in Cycles (octocloud caps their sum at M), which after
    # Russian roulette at M = 32 is far below noise.
    # The boundary mesh has no surface shader: its crossings are transparent bounces (their own
    # counter, 1024; a shadow ray or path through the bunny crosses a few dozen at most).
    M = int(s["max_bounces"])
    B = max(0, M - 1)
    V = int(s["cloud"].get("max_volume_bounces", 64)) if cloud else 0
    c.max_bounces = B + V
    c.diffuse_bounces = B
    c.glossy_bounces = B
    c.transmission_bounces = B
    c.transparent_max_bounces = 1024
    c.volume_bounces = V
    c.min_light_bounces = 0
    c.min_transparent_bounces = 0

    out = os.path.abspath(a.out)
    exr = out if out.lower().endswith(".exr") else None
    if exr is None and not out.lower().endswith(".pfm"):
        die("--out must be .exr or .pfm")
    tmpdir = None
    if exr is None:
        tmpdir = tempfile.mkdtemp(prefix="cycles_")
        exr = os.path.join(tmpdir, "render.exr")
    r.image_settings.file_format = "OPEN_EXR"
    r.image_settings.color_mode = "RGB"
    r.image_settings.color_depth = "32"
    r.image_settings.exr_codec = "ZIP"
    r.filepath = exr
    setup = time.time() - t0
    t1 = time.time()
    bpy.ops.render.render(write_still=True)
    render_seconds = time.time() - t1
    if not os.path.exists(exr):
        die("Cycles wrote no image")
    if tmpdir:
        img = bpy.data.images.load(exr)
        img.colorspace_settings.name = "Linear"  # the EXR's values as stored, no conversion
        px = np.empty(len(img.pixels), dtype=np.float32)
        img.pixels.foreach_get(px)
        w, h = img.size
        ch = img.channels
        write_pfm(out, px.reshape(h, w, ch)[:, :, :3])
        os.remove(exr)
        os.rmdir(tmpdir)
    print("CYCLES_RESULT " + json.dumps({
        "out": out, "spp": a.spp, "seed": a.seed, "width": width, "height": height,
        "threads": a.threads or os.cpu_count(), "setup_seconds": setup,
        "render_seconds": render_seconds, "blender": bpy.app.version_string,
        "max_bounces": B}), flush=True)


main()
