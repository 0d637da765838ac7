// The progress line's error estimate (app/noise_estimate.h): on images whose pixels are means of
// independent noisy samples with known truth, the estimate from two nested means agrees with
// the true relMSE against the truth (within 8% from 16 spp on, 100,000 pixels; the estimate's
// stand-in denominator biases it upwards at fewer samples), for doubling and uneven
// snapshot points; it stays unknown until a second snapshot; and the progress note says it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "app/noise_estimate.h"

namespace oc {
namespace {

TEST(NoiseEstimate, NestedMeansGiveTheTrueRelMse) {
  const size_t pixels = 100000;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> mean_of(0.05, 3.0);
  std::normal_distribution<double> unit;
  std::vector<double> truth(pixels * 3), sigma(pixels * 3), sum(pixels * 3, 0.0);
  for (size_t i = 0; i < truth.size(); ++i) {
    truth[i] = mean_of(rng);
    sigma[i] = 0.5 * truth[i] + 0.1;
  }
  for (const std::vector<uint32_t>& points :
       {std::vector<uint32_t>{1, 2, 4, 8, 16, 32}, std::vector<uint32_t>{3, 7, 20, 45}}) {
    std::fill(sum.begin(), sum.end(), 0.0);
    NoiseEstimate est;
    EXPECT_LT(est.relmse(), 0.0);
    uint32_t done = 0;
    std::vector<float> rgb(truth.size());
    for (uint32_t spp : points) {
      for (; done < spp; ++done)
        for (size_t i = 0; i < sum.size(); ++i) sum[i] += truth[i] + sigma[i] * unit(rng);
      double true_rel = 0.0;
      for (size_t i = 0; i < sum.size(); ++i) {
        rgb[i] = float(sum[i] / spp);
        const double d = rgb[i] - truth[i];
        true_rel += d * d / (truth[i] * truth[i] + 0.01);
      }
      true_rel /= double(sum.size());
      ASSERT_TRUE(est.wants(spp));
      est.observe(spp, rgb);
      if (spp == points.front()) {
        EXPECT_LT(est.relmse(), 0.0) << "one snapshot cannot tell noise from signal";
        continue;
      }
      // The stand-in denominator (m_b^2 for truth^2) biases it a little at few samples.
      std::printf("[noise] %u spp: estimated %.4g, true %.4g\n", spp, est.relmse(), true_rel);
      if (spp >= 16) {
        EXPECT_NEAR(est.relmse() / true_rel, 1.0, 0.08) << "at " << spp << " spp";
      } else {  // a few samples: it overestimates (noisy m_b^2 in the denominator), never under
        EXPECT_GT(est.relmse(), 0.9 * true_rel) << "at " << spp << " spp";
        EXPECT_LT(est.relmse(), 4.0 * true_rel) << "at " << spp << " spp";
      }
      EXPECT_EQ(est.relmse_spp(), spp);
      EXPECT_NEAR(est.spp_for(est.relmse() / 4.0), 4.0 * spp, 1e-6 * spp);
    }
  }
}

TEST(NoiseEstimate, SnapshotsAtDoublingsAndANoteThatSaysIt) {
  NoiseEstimate est;
  EXPECT_TRUE(est.wants(1));
  const std::vector<float> a(30, 1.0f), b(30, 1.1f);
  est.observe(4, a);
  EXPECT_FALSE(est.wants(7));
  EXPECT_TRUE(est.wants(8));
  est.observe(8, b);
  EXPECT_GT(est.relmse(), 0.0);
  const std::string note = progress_note(8, 64, 100.0, 2.0, est);
  EXPECT_NE(note.find("8/64 spp"), std::string::npos) << note;
  EXPECT_NE(note.find("s left"), std::string::npos) << note;
  EXPECT_NE(note.find("est. relMSE"), std::string::npos) << note;
  const std::string none = progress_note(8, 64, 100.0, 2.0, NoiseEstimate());
  EXPECT_EQ(none.find("relMSE"), std::string::npos) << none;
}

}  // namespace
}  // namespace oc
