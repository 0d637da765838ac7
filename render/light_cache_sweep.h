// The swept light cache (docs/method.md, section 3): per leaf, the mean over K light points y_k,
// shared by every leaf, of V_k(x) / |y_k - x|^2, where V_k is the transmittance from the leaf
// centre x to y_k, swept through the leaves' bounding box layer by layer along the axis that
// points to the light, nearest layer first. F_k(p), the transmittance from a point p of a layer
// face to y_k, is kept at grid points over the cell centres of each face:
//
//   F_k(p) = (1 - alpha)^(leaves the segment p -> y_k enters in the layer beyond the face)
//            * F_k(interpolated bilinearly at the point where the segment meets the next face)
//   V_k(x) = (1 - alpha)^(leaves other than x's that x -> y_k enters in x's own layer)
//            * F_k(interpolated where the segment meets the face toward the light)
//
// and F_k = 1 on the box's face toward the light. Every count inside a layer is exact cell
// stepping; the only approximation is the interpolation of F between grid points (a lateral
// blur of at most half a cell per layer), the method's bias, measured in BENCHMARKS.md. Kernels
// in the host/device style of render/kernels.h: no recursion, no virtual calls, fixed summation
// order, no transcendental function (the light points come from the host), so both backends
// give the same bits.
#pragma once

#include <cstdint>

#include "base/hostdev.h"
#include "base/vec3.h"
#include "octree/morton.h"
#include "render/integrator.h"

namespace oc {

// The steepest lateral step (cells per layer) the sweep accepts; a light nearer to the side of
// the box than that is cached exactly (LightCacheMethod::Exact) instead.
constexpr float kMaxSweepSlope = 4.0f;

// The grid the sweep runs over: the leaves' bounding box, in cells (cell units, box-relative:
// cell (0, 0, 0) is the box's lowest leaf cell). Pointers are host or device memory, as the
// backend's.
struct LightSweepGrid {
  int32_t lo[3];              // the box's lowest cell, root cell coordinates
  int32_t n[3];               // the box's size in cells
  const uint32_t* occupancy;  // bit (z * n[1] + y) * n[0] + x: a leaf in box cell (x, y, z)
  OC_HD bool occupied(int32_t x, int32_t y, int32_t z) const {
    if (x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2]) return false;
    const uint64_t bit =
        (uint64_t(z) * uint64_t(n[1]) + uint64_t(y)) * uint64_t(n[0]) + uint64_t(x);
    return ((occupancy[bit >> 5] >> (bit & 31u)) & 1u) != 0u;
  }
};

// One sweep: its axis a (layers are the planes of constant a), the lateral axes u = a + 1 and
// v = a + 2 (mod 3), the side of the light (+1: beyond the box's high a face, layers run from
// n[a] - 1 down to 0; -1: beyond the low face, layers run up) and the light points.
struct LightSweep {
  LightSweepGrid grid;
  uint32_t axis;
  int32_t side;
  int32_t nu, nv;           // a layer's padded size: n[u] + 2, n[v] + 2 (a ring of empty cells)
  uint32_t points;          // K
  const Vec3* light_cell;   // K points, box-relative cell units, components (a, u, v)
  const Vec3* light_world;  // the same K points, world units
  float one_minus_alpha;

  // The occupancy bits' strides and the box's size along a, u and v (set by set_axes()).
  uint64_t stride_a, stride_u, stride_v;
  int32_t size_a, size_u, size_v;

  OC_HD void set_axes() {
    const uint64_t stride[3] = {1u, uint64_t(grid.n[0]), uint64_t(grid.n[0]) * uint64_t(grid.n[1])};
    const uint32_t u = (axis + 1) % 3, v = (axis + 2) % 3;
    stride_a = stride[axis];
    stride_u = stride[u];
    stride_v = stride[v];
    size_a = grid.n[axis];
    size_u = grid.n[u];
    size_v = grid.n[v];
  }
  OC_HD bool occupied_auv(int32_t l, int32_t cu, int32_t cv) const {
    if (l < 0 || cu < 0 || cv < 0 || l >= size_a || cu >= size_u || cv >= size_v) return false;
    const uint64_t bit = uint64_t(l) * stride_a + uint64_t(cu) * stride_u + uint64_t(cv) * stride_v;
    return ((grid.occupancy[bit >> 5] >> (bit & 31u)) & 1u) != 0u;
  }

  // (1 - alpha) to the number of leaves in layer l that the 2D segment from the lateral centre
  // of cell (cu, cv) to that point plus (hu, hv) enters; the start cell counts when with_start.
  // Exact cell stepping (a corner passed exactly enters neither side cell).
  OC_HD float cross_layer(int32_t l, int32_t cu, int32_t cv, float hu, float hv,
                          bool with_start) const {
    float v = with_start && occupied_auv(l, cu, cv) ? one_minus_alpha : 1.0f;
    if (!(fabsf(hu) > 0.5f || fabsf(hv) > 0.5f)) return v;  // stays in the start cell
    const float inf = oc_inf();
    const int32_t step_u = hu > 0.0f ? 1 : -1, step_v = hv > 0.0f ? 1 : -1;
    const float du = hu != 0.0f ? 1.0f / fabsf(hu) : inf, dv = hv != 0.0f ? 1.0f / fabsf(hv) : inf;
    float tu = 0.5f * du, tv = 0.5f * dv;  // segment parameter of the next u and v faces
    int32_t iu = cu, iv = cv;
    for (int guard = 0; guard < 2 * int(kMaxSweepSlope) + 4; ++guard) {
      if (tu >= 1.0f && tv >= 1.0f) break;
      if (tu < tv) {
        iu += step_u;
        tu += du;
      } else if (tv < tu) {
        iv += step_v;
        tv += dv;
      } else {
        iu += step_u;
        iv += step_v;
        tu += du;
        tv += dv;
      }
      if (occupied_auv(l, iu, iv)) v *= one_minus_alpha;
    }
    return v;
  }

  // F at lateral point (pu, pv) (cell units) of a face: bilinear over the face's grid points,
  // which lie over the cell centres (padded index iu = cu + 1); 1 beyond the grid.
  OC_HD float face_at(const float* face, uint32_t k, float pu, float pv) const {
    if (!face) return 1.0f;
    const float x = pu + 0.5f, z = pv + 0.5f;  // padded index coordinates of the point
    const float fx = floorf(x), fz = floorf(z);
    const int32_t i0 = int32_t(fx), j0 = int32_t(fz);
    const float wx = x - fx, wz = z - fz;
    const float* f = face + size_t(k) * size_t(nu) * size_t(nv);
    const float g00 = g_at(f, i0, j0), g10 = g_at(f, i0 + 1, j0);
    const float g01 = g_at(f, i0, j0 + 1), g11 = g_at(f, i0 + 1, j0 + 1);
    const float g0 = g00 + (g10 - g00) * wx, g1 = g01 + (g11 - g01) * wx;
    return g0 + (g1 - g0) * wz;
  }

  OC_HD float g_at(const float* f, int32_t iu, int32_t iv) const {
    if (iu < 0 || iv < 0 || iu >= nu || iv >= nv) return 1.0f;  // empty space beyond the ring
    return f[size_t(iv) * size_t(nu) + size_t(iu)];
  }

  // The a coordinate (cell units) of layer l's face toward the light.
  OC_HD float face_plane(int32_t l) const { return side > 0 ? float(l + 1) : float(l); }

  // V_k from the centre of leaf (l, cu, cv): its own layer up to the face toward the light (the
  // leaf itself not counted), then F_k of that face, interpolated where the segment meets it.
  // face: F_k of layer l's face toward the light (null: nothing of the box beyond it).
  OC_HD float from_centre(const float* face, uint32_t k, int32_t l, int32_t cu, int32_t cv) const {
    const Vec3 y = light_cell[k];
    const float ca = float(l) + 0.5f, cu_f = float(cu) + 0.5f, cv_f = float(cv) + 0.5f;
    const float inv = 1.0f / fabsf(y.x - ca);  // > 0: the light lies beyond the box along a
    const float hu = 0.5f * ((y.y - cu_f) * inv), hv = 0.5f * ((y.z - cv_f) * inv);
    return cross_layer(l, cu, cv, hu, hv, false) * face_at(face, k, cu_f + hu, cv_f + hv);
  }

  // F_k at grid point (cu, cv) of the face between layer l - side and layer l (layer l's face
  // away from the light): across layer l to its face toward the light, then F_k there.
  // face: F_k of layer l's face toward the light (null: nothing beyond).
  OC_HD float across(const float* face, uint32_t k, int32_t l, int32_t cu, int32_t cv) const {
    const Vec3 y = light_cell[k];
    const float pa = face_plane(l - side), cu_f = float(cu) + 0.5f, cv_f = float(cv) + 0.5f;
    const float inv = 1.0f / fabsf(y.x - pa);
    const float su = (y.y - cu_f) * inv, sv = (y.z - cv_f) * inv;  // lateral cells per layer
    return cross_layer(l, cu, cv, su, sv, true) * face_at(face, k, cu_f + su, cv_f + sv);
  }
};

// Crossing layer l: F_k at every padded grid point of the face on layer l's far side from the
// light, from F_k of its near face.
struct LightSweepLayerKernel {
  LightSweep sweep;
  const float* face;  // F of layer l's face toward the light; null when nothing lies beyond it
  float* out;         // K * nu * nv floats: F of its face away from the light
  int32_t layer;
  OC_HD void operator()(uint32_t index) const {
    const int32_t iu = int32_t(index % uint32_t(sweep.nu)),
                  iv = int32_t(index / uint32_t(sweep.nu));
    const size_t plane = size_t(sweep.nu) * size_t(sweep.nv);
    for (uint32_t k = 0; k < sweep.points; ++k)
      out[size_t(k) * plane + size_t(index)] = sweep.across(face, k, layer, iu - 1, iv - 1);
  }
};

// The cache of the leaves in layer l: the mean over the K points of V_k / d^2, 0 where the
// threshold, the ground or the sphere cuts the segment (as the exact cache's shadow rays).
struct LightSweepLeafKernel {
  LightSweep sweep;
  OctreeHeader header;
  Scene scene;
  const float* face;           // F of the layer's face toward the light (null: nothing beyond)
  const uint32_t* order;       // leaves sorted by their coordinate along the sweep's axis
  uint32_t first;              // this layer's leaves: order[first ..]
  const uint64_t* leaf_codes;  // Morton code per leaf
  float* cache;                // one float per leaf, units 1 / world length^2
  OC_HD void operator()(uint32_t index) const {
    const uint32_t leaf = order[first + index];
    uint32_t cell[3];
    morton_decode(leaf_codes[leaf], cell[0], cell[1], cell[2]);
    const Vec3 x = leaf_center(header, cell);
    const uint32_t a = sweep.axis;
    const int32_t l = int32_t(cell[a]) - sweep.grid.lo[a];
    const int32_t cu = int32_t(cell[(a + 1) % 3]) - sweep.grid.lo[(a + 1) % 3];
    const int32_t cv = int32_t(cell[(a + 2) % 3]) - sweep.grid.lo[(a + 2) % 3];
    double sum = 0.0;
    for (uint32_t k = 0; k < sweep.points; ++k) {
      float v = sweep.from_centre(face, k, l, cu, cv);
      if (v < scene.threshold) v = 0.0f;
      const Vec3 y = sweep.light_world[k];
      const Ray ray{x, y - x};
      if (scene.sphere && hit_sphere(scene, ray, kRayEpsilon, 1.0f) > 0.0f) v = 0.0f;
      if (scene.ground && ((x.y - scene.ground_y) * (y.y - scene.ground_y) < 0.0f)) v = 0.0f;
      sum += double(v / dot(ray.d, ray.d));
    }
    cache[leaf] = float(sum / double(sweep.points));
  }
};

}  // namespace oc
