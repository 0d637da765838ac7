// How much work one frame does: samples per pixel per pass, and while the user moves the camera
// or drags a slider, a reduced internal resolution (every divisor-th pixel per axis), both from
// the measured cost of a sample. Pure logic, no GL.
#pragma once

#include <cstdint>

namespace oc {

class FrameScheduler {
 public:
  // frame_budget_s: wall-clock seconds a render pass may take so the window stays interactive.
  // max_spp_per_pass: 1 on the CPU (one pass of 1 spp is the finest step its API offers).
  FrameScheduler(double frame_budget_s, uint32_t max_spp_per_pass);

  // Reports a finished pass: seconds it took for pixels * spp samples.
  void record_pass(double seconds, uint64_t pixels, uint32_t spp);
  // Seconds per sample (one sample of one pixel), smoothed; 0 before the first pass.
  double seconds_per_sample() const { return seconds_per_sample_; }
  double samples_per_second() const {
    return seconds_per_sample_ > 0 ? 1.0 / seconds_per_sample_ : 0.0;
  }

  // Samples per pixel for the next pass over `pixels` pixels with `remaining` samples to go to the
  // target: as many as fit the budget, at least 1, at most max_spp_per_pass and remaining.
  uint32_t spp_for_pass(uint64_t pixels, uint32_t remaining) const;
  // Divisor (1..kMaxDivisor) of the width and height so that one sample per pixel of the reduced
  // image fits the budget; 1 until a pass was measured.
  int motion_divisor(uint64_t full_pixels) const;

  // 32: a very fine octree whose full pass takes 10 s at 640x480 still moves at about 30 ms a
  // preview (20 x 15 pixels at most coarse; it is replaced at full size once the motion stops).
  static constexpr int kMaxDivisor = 32;

 private:
  double budget_s_;
  uint32_t max_spp_;
  double seconds_per_sample_ = 0.0;
};

// Reduced size for a divisor: ceil(size / divisor), at least 1 pixel.
inline int reduced_size(int size, int divisor) {
  return size <= 0 ? 0 : (size + divisor - 1) / divisor;
}

}  // namespace oc
