// How the per-leaf light cache is computed (render/kernels.h, render/light_cache_build.h): the
// choice a benchmark or test makes; renders use the stratified cache. Host and device code.
#pragma once

#include <cstdint>

namespace oc {

enum class LightCacheMethod {
  Stratified,  // LightCacheKernel: the stratified points of render/light_points.h (the default)
  Exact,       // LightCachePartialKernel: independent random points (the reference)
};

// The stratified cache stops a shadow traversal once its transmittance falls under this (and
// counts it as 0): at most 1e-5 of a fully lit leaf's value is lost, and a ray into a dense cloud
// ends after 27 leaves at alpha 0.35 instead of crossing it.
constexpr float kLightCacheCutoff = 1e-5f;

}  // namespace oc
