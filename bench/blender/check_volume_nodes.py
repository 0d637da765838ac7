# Checks what Cycles' volume nodes mean, independently of cycles_scene.py's mapping:
#
#   blender -b --factory-startup --python bench/blender/check_volume_nodes.py
#
# A unit cube seen along an axis by an orthographic camera, constant sky 1, nothing else, so a
# central pixel's ray crosses exactly L = 1 of medium.
#  (a) Volume Absorption alone, colour c, density d: the image is the transmittance
#      exp(-d (1 - c) L) per channel iff sigma_a = d (1 - c).
#  (b) Volume Scatter alone, colour c, density d, in that furnace: if the node's extinction is
#      d c and its scattering d c (albedo 1), every path ends on the sky with weight 1 and the
#      image is exactly 1; if it were extinction d with albedo c, the image would be < 1 where
#      c < 1 (about exp(-d (1 - c) L) or darker).
#  (c) Scatter (colour a, density s) + Absorption (colour a, density s): extinction
#      s a + s (1 - a) = s, albedo a: compared with (b)'s logic, (c)'s transmittance of the
#      unscattered light is exp(-s L), the rest is scattered light; checked only for sanity.
# Prints one line per case with the central 8x8 pixels' mean per channel and the expectation.
import math

import bpy
import numpy as np


def setup(kind, colour, density):
    for o in list(bpy.data.objects):
        bpy.data.objects.remove(o, do_unlink=True)
    bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0, 0, 0))
    cube = bpy.context.active_object
    m = bpy.data.materials.new("vol")
    m.use_nodes = True
    nt = m.node_tree
    for n in list(nt.nodes):
        nt.nodes.remove(n)
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    nodes = []
    if kind in ("absorb", "both"):
        ab = nt.nodes.new("ShaderNodeVolumeAbsorption")
        ab.inputs["Color"].default_value = (*colour, 1.0)
        ab.inputs["Density"].default_value = density
        nodes.append(ab)
    if kind in ("scatter", "both"):
        sc = nt.nodes.new("ShaderNodeVolumeScatter")
        sc.inputs["Color"].default_value = (*colour, 1.0)
        sc.inputs["Density"].default_value = density
        sc.inputs["Anisotropy"].default_value = 0.0
        nodes.append(sc)
    if len(nodes) == 2:
        add = nt.nodes.new("ShaderNodeAddShader")
        nt.links.new(nodes[0].outputs[0], add.inputs[0])
        nt.links.new(nodes[1].outputs[0], add.inputs[1])
        nt.links.new(add.outputs[0], out.inputs["Volume"])
    else:
        nt.links.new(nodes[0].outputs[0], out.inputs["Volume"])
    m.cycles.homogeneous_volume = True
    cube.data.materials.append(m)
    cd = bpy.data.cameras.new("cam")
    cd.type = "ORTHO"
    cd.ortho_scale = 0.5
    co = bpy.data.objects.new("cam", cd)
    bpy.context.scene.collection.objects.link(co)
    co.location = (0, 0, 5)  # looking down -z through the cube
    bpy.context.scene.camera = co
    w = bpy.data.worlds.new("w")
    w.use_nodes = True
    w.node_tree.nodes["Background"].inputs["Color"].default_value = (1, 1, 1, 1)
    w.node_tree.nodes["Background"].inputs["Strength"].default_value = 1.0
    sc_ = bpy.context.scene
    sc_.world = w
    r = sc_.render
    r.engine = "CYCLES"
    r.resolution_x = r.resolution_y = 32
    r.resolution_percentage = 100
    c = sc_.cycles
    c.device = "CPU"
    c.samples = 256
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.max_bounces = 1024
    c.volume_bounces = 1024
    c.transparent_max_bounces = 64
    c.sample_clamp_direct = c.sample_clamp_indirect = 0.0
    sc_.view_settings.view_transform = "Standard"
    r.image_settings.file_format = "OPEN_EXR"
    r.image_settings.color_depth = "32"
    r.filepath = "/tmp/check_volume_nodes.exr"
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(r.filepath)
    img.colorspace_settings.name = "Linear"
    px = np.empty(len(img.pixels), dtype=np.float32)
    img.pixels.foreach_get(px)
    px = px.reshape(32, 32, img.channels)[12:20, 12:20, :3]
    bpy.data.images.remove(img)
    return px.mean(axis=(0, 1))


c = (0.25, 0.5, 1.0)
d = 2.0
got = setup("absorb", c, d)
exp = [math.exp(-d * (1 - v)) for v in c]
print("CHECK absorb colour %s density %g: got %s expected exp(-d(1-c)) %s" % (c, d, got, np.round(exp, 5)))
got = setup("scatter", c, d)
print("CHECK scatter colour %s density %g (furnace): got %s expected 1 1 1 if extinction = d c" % (c, d, got))
got = setup("both", (0.5, 0.5, 0.5), d)
print("CHECK scatter+absorb colour 0.5 density %g (furnace): got %s (< 1: half of the extinction absorbs)" % (d, got))
