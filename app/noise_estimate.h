// The image's error estimated from its own noise while it renders (issue 20's progress line):
// no reference needed. Two nested means of one pixel's samples, m_a over the first a and m_b
// over the first b > a, differ by sigma^2 (1/a - 1/b) in expectation, and the b-sample mean's
// own variance is sigma^2 / b, so
//     relMSE(b) ~= (1 / 3P) sum over pixels and channels (m_b - m_a)^2 / (m_b^2 + 0.01) * a / (b -
//     a),
// the measure of docs/method.md, section 6, with m_b standing in for the reference. Snapshots of
// the mean image are taken at about 1, 2, 4, ... samples a pixel (a host copy each doubling).
// Host code; images are linear RGB, 3 floats a pixel.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace oc {

class NoiseEstimate {
 public:
  // Whether the image at spp samples a pixel should be observed (the next snapshot point).
  bool wants(uint32_t spp) const { return spp >= next_; }
  // The mean image at spp samples a pixel (spp > the last observation's).
  void observe(uint32_t spp, const std::vector<float>& rgb);
  // The estimated relMSE at the last observation, or a negative value before the second one.
  double relmse() const { return relmse_; }
  uint32_t relmse_spp() const { return relmse_spp_; }
  // Samples a pixel to an estimated relMSE of `target` (relMSE falls as 1 / spp), or 0 if unknown.
  double spp_for(double target) const;

 private:
  uint32_t next_ = 1;
  uint32_t snapshot_spp_ = 0;
  std::vector<float> snapshot_;
  double relmse_ = -1.0;
  uint32_t relmse_spp_ = 0;
};

// The progress line's figures: "64/256 spp, 35.2 M samples/s, 3.1 s left, est. relMSE 2.3e-3".
std::string progress_note(uint32_t spp, uint32_t spp_target, double pixels, double seconds,
                          const NoiseEstimate& noise);

}  // namespace oc
