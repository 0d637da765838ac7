#include "app/noise_estimate.h"

#include <cmath>
#include <cstdio>

namespace oc {

void NoiseEstimate::observe(uint32_t spp, const std::vector<float>& rgb) {
  if (spp == 0 || spp <= snapshot_spp_) return;
  if (snapshot_spp_ > 0 && snapshot_.size() == rgb.size() && !rgb.empty()) {
    double sum = 0.0;
    for (size_t i = 0; i < rgb.size(); ++i) {
      const double b = rgb[i], d = b - double(snapshot_[i]);
      if (std::isfinite(d)) sum += d * d / (b * b + 0.01);
    }
    const double a = snapshot_spp_;
    relmse_ = sum / double(rgb.size()) * a / (double(spp) - a);
    relmse_spp_ = spp;
  }
  snapshot_ = rgb;
  snapshot_spp_ = spp;
  next_ = spp * 2u > spp ? spp * 2u : spp;  // the next doubling (saturates)
}

double NoiseEstimate::spp_for(double target) const {
  if (!(relmse_ > 0.0) || !(target > 0.0)) return 0.0;
  return double(relmse_spp_) * relmse_ / target;
}

std::string progress_note(uint32_t spp, uint32_t spp_target, double pixels, double seconds,
                          const NoiseEstimate& noise) {
  char buf[160];
  const double sps = seconds > 0.0 ? pixels * spp / seconds : 0.0;
  int n =
      std::snprintf(buf, sizeof buf, "%u/%u spp, %.1f M samples/s", spp, spp_target, sps * 1e-6);
  if (spp > 0 && spp < spp_target && seconds > 0.0) {
    const double left = seconds * (double(spp_target) - spp) / spp;
    n += std::snprintf(buf + n, sizeof buf - size_t(n), ", %.1f s left", left);
  }
  if (noise.relmse() >= 0.0)
    std::snprintf(buf + n, sizeof buf - size_t(n), ", est. relMSE %.2g", noise.relmse());
  return buf;
}

}  // namespace oc
