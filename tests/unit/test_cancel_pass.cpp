// Interruptible passes (issue 22, item 3): a CPU pass stops within a chunk of pixels once its
// cancel flag is set from another thread, adds no samples (the accumulation restarts at 0), and
// the next pass renders as if nothing had happened: its image equals a fresh renderer's.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "../common/traversal_oracle.h"
#include "octree/build.h"
#include "render/renderer.h"

namespace oc {
namespace {

using namespace oc::test;

TEST(CancelPass, AStoppedPassEndsFastAddsNothingAndTheNextIsClean) {
  const Mesh bunny = load_mesh(test::asset("bunny.obj"));
  BuildOptions o;
  o.resolution = 0.02;
  o.fill = Fill::Solid;
  const Octree tree = build_octree(bunny, o);
  Scene s;
  s.model = CloudModel::Physical;
  s.sigma_t = 20.0f;
  s.cloud_albedo = Vec3(0.97f);
  s.g = 0.85f;
  Camera cam;
  cam.eye = Vec3(0.0f, 0.2f, 2.4f);
  FrameSettings f;
  f.width = 160;
  f.height = 120;
  std::atomic<bool> cancel{false};
  auto r = make_cpu_renderer();
  r->set_cancel_flag(&cancel);
  r->set_octree(tree);
  r->set_frame(s, cam, f);
  // A pass of 64 samples a pixel takes seconds (a chunk of 64 pixels, all their samples, about
  // 0.1 s); stopped after 50 ms.
  const auto t0 = std::chrono::steady_clock::now();
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    cancel = true;
  });
  r->render_pass(64);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stopper.join();
  std::printf("[cancel] a 64-spp pass stopped after %.3f s\n", seconds);
  EXPECT_LT(seconds, 0.75) << "the pass did not stop at its next chunk";
  EXPECT_EQ(r->samples_done(), 0u) << "a stopped pass adds nothing";
  // The next pass, with the flag clear, is the very image of a fresh renderer's.
  cancel = false;
  r->render_pass(2);
  std::vector<float> got, want;
  r->film().read_mean(got);
  auto fresh = make_cpu_renderer();
  fresh->set_octree(tree);
  fresh->set_frame(s, cam, f);
  fresh->render_pass(2);
  fresh->film().read_mean(want);
  EXPECT_EQ(r->samples_done(), 2u);
  EXPECT_EQ(got, want);
}

}  // namespace
}  // namespace oc
