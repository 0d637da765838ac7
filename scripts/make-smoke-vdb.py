# Blender (Debian's blender, 3.4) script: bakes a small Mantaflow smoke to OpenVDB files.
#   blender -b --factory-startup --python scripts/make-smoke-vdb.py -- OUT_DIR [RESOLUTION] [FRAMES]
# A 48-cell (default) gas domain with a sphere emitting smoke near its floor (gravity along -y,
# so the plume rises along +y, octocloud's up), baked frame by frame
# with the OpenVDB cache format; OUT_DIR/data holds fluid_data_NNNN.vdb (grids density, heat,
# velocity, ...). scripts/make-smoke-vdb.sh runs it and copies one frame to assets/.
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
out_dir = argv[0]
resolution = int(argv[1]) if len(argv) > 1 else 48
frames = int(argv[2]) if len(argv) > 2 else 12

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.frame_start, scene.frame_end = 1, frames
# Gravity along -y, so the smoke rises along +y: octocloud's up (Blender's is +z).
scene.use_gravity = True
scene.gravity = (0.0, -9.81, 0.0)

bpy.ops.mesh.primitive_cube_add(size=2.0, location=(0, 0, 0))
domain = bpy.context.active_object
domain.name = "SmokeDomain"
bpy.ops.object.modifier_add(type="FLUID")
settings = domain.modifiers["Fluid"]
settings.fluid_type = "DOMAIN"
d = settings.domain_settings
d.domain_type = "GAS"
d.resolution_max = resolution
d.cache_type = "ALL"
d.cache_data_format = "OPENVDB"
d.cache_directory = out_dir
d.cache_frame_start, d.cache_frame_end = 1, frames

bpy.ops.mesh.primitive_uv_sphere_add(radius=0.3, location=(0, -0.6, 0))
flow = bpy.context.active_object
bpy.ops.object.modifier_add(type="FLUID")
fl = flow.modifiers["Fluid"]
fl.fluid_type = "FLOW"
fl.flow_settings.flow_type = "SMOKE"
fl.flow_settings.flow_behavior = "INFLOW"
fl.flow_settings.density = 1.0

bpy.context.view_layer.objects.active = domain
with bpy.context.temp_override(object=domain, active_object=domain):
    bpy.ops.fluid.bake_all()
print("make-smoke-vdb: baked", frames, "frames at resolution", resolution, "into", out_dir)
