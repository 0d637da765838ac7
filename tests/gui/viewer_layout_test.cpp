// The viewer's layout and view logic, against oc_viewer_core (no GL): the docked panel's
// rectangles from the window size and scale, the window for a given image size, the splitter,
// the start view and F framing the model in the image, the viridis colour map and the AOV
// ranges, the key event queue, the wireframe's readable level and the status line.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "app/viewer_core/colormap.h"
#include "app/viewer_core/key_queue.h"
#include "app/viewer_core/orbit_camera.h"
#include "app/viewer_core/panel_layout.h"
#include "app/viewer_core/status_line.h"
#include "app/viewer_core/view_settings.h"
#include "app/viewer_core/wireframe_boxes.h"
#include "octree/build.h"
#include "tests/unit/test_helpers.h"

namespace oc {
namespace {

// ---- layout ------------------------------------------------------------------------------

// The parts tile the window: panel | splitter | (status over image), no overlap, no gap.
void expect_tiles(const ViewLayout& l, int fw, int fh) {
  EXPECT_EQ(l.panel.x, 0);
  EXPECT_EQ(l.panel.h, fh);
  EXPECT_EQ(l.image.x, l.panel.w + l.splitter.w);
  EXPECT_EQ(l.image.x + l.image.w, fw);
  EXPECT_EQ(l.status.x, l.image.x);
  EXPECT_EQ(l.status.w, l.image.w);
  EXPECT_EQ(l.status.y, 0);
  EXPECT_EQ(l.image.y, l.status.h);
  EXPECT_EQ(l.image.y + l.image.h, fh);
}

TEST(PanelLayout, DockedPanelLeavesTheImageUncovered) {
  for (const auto& [fw, fh] : std::vector<std::pair<int, int>>{
           {640, 480}, {1280, 720}, {320, 240}, {1920, 1080}, {100, 80}, {3, 2}}) {
    SCOPED_TRACE(std::to_string(fw) + "x" + std::to_string(fh));
    const ViewLayout l = compute_layout(fw, fh, 1.0, LayoutChoice{});
    expect_tiles(l, fw, fh);
    // The panel never takes more than 45% of the width; the image keeps the rest.
    EXPECT_LE(l.panel.w + l.splitter.w, int(kMaxPanelShare * fw));
    EXPECT_GE(l.image.w, fw - int(kMaxPanelShare * fw));
    EXPECT_GE(l.image.h, fh - int(kMaxStripShare * fh));
    EXPECT_FALSE(l.image.empty());
  }
  // At 1280x720 the panel has its chosen width (300 design pixels at scale 1) and the status
  // line its 22.
  const ViewLayout l = compute_layout(1280, 720, 1.0, LayoutChoice{});
  EXPECT_EQ(l.panel.w, 300);
  EXPECT_EQ(l.splitter.w, 6);
  EXPECT_EQ(l.status.h, 22);
  EXPECT_EQ(l.image.w, 1280 - 306);
  EXPECT_EQ(l.image.h, 720 - 22);
  // 640x480: capped at 45% (288 px with the splitter).
  const ViewLayout s = compute_layout(640, 480, 1.0, LayoutChoice{});
  EXPECT_EQ(s.panel.w + s.splitter.w, 288);
  EXPECT_EQ(s.image.w, 352);
}

TEST(PanelLayout, ScalesWithTheContentScale) {
  const ViewLayout a = compute_layout(1920, 1080, 1.0, LayoutChoice{});
  const ViewLayout b = compute_layout(1920, 1080, 2.0, LayoutChoice{});
  EXPECT_EQ(b.panel.w, 2 * a.panel.w);
  EXPECT_EQ(b.status.h, 2 * a.status.h);
  expect_tiles(b, 1920, 1080);
  // 1.5 rounds to whole pixels and still tiles.
  const ViewLayout c = compute_layout(1000, 700, 1.5, LayoutChoice{});
  EXPECT_EQ(c.panel.w, 441);  // min(450, 0.45 * 1000 - 9)
  expect_tiles(c, 1000, 700);
}

TEST(PanelLayout, CollapsedHiddenAndMinimised) {
  LayoutChoice c;
  c.collapsed = true;
  const ViewLayout strip = compute_layout(640, 480, 1.0, c);
  EXPECT_EQ(strip.panel.w, 28);
  EXPECT_TRUE(strip.splitter.empty());
  expect_tiles(strip, 640, 480);
  c.ui_hidden = true;
  const ViewLayout hidden = compute_layout(640, 480, 1.0, c);
  EXPECT_TRUE(hidden.panel.empty());
  EXPECT_TRUE(hidden.status.empty());
  EXPECT_EQ(hidden.image, (PixelRect{0, 0, 640, 480}));
  const ViewLayout none = compute_layout(0, 0, 1.0, LayoutChoice{});
  EXPECT_TRUE(none.image.empty());
  EXPECT_TRUE(none.panel.empty());
}

TEST(PanelLayout, ShrinkingAndRegrowingGivesTheSameLayoutBack) {
  const ViewLayout before = compute_layout(1024, 768, 1.0, LayoutChoice{});
  (void)compute_layout(320, 240, 1.0, LayoutChoice{});
  const ViewLayout after = compute_layout(1024, 768, 1.0, LayoutChoice{});
  EXPECT_EQ(before.panel, after.panel);
  EXPECT_EQ(before.image, after.image);
  // The choice is never rewritten by a small window: the width comes back in full.
  EXPECT_EQ(after.panel.w, 300);
}

TEST(PanelLayout, WindowForAnImageSize) {
  for (double unit : {1.0, 1.25, 2.0}) {
    for (const auto& [iw, ih] :
         std::vector<std::pair<int, int>>{{480, 360}, {640, 480}, {1920, 1080}, {64, 48}}) {
      int fw = 0, fh = 0;
      framebuffer_for_image(iw, ih, unit, LayoutChoice{}, fw, fh);
      const ViewLayout l = compute_layout(fw, fh, unit, LayoutChoice{});
      EXPECT_EQ(l.image.w, iw) << unit << " " << iw;
      EXPECT_EQ(l.image.h, ih) << unit << " " << ih;
    }
  }
  int fw = 0, fh = 0;
  framebuffer_for_image(480, 360, 1.0, LayoutChoice{}, fw, fh);
  EXPECT_EQ(fw, 480 + 306);
  EXPECT_EQ(fh, 360 + 22);
}

TEST(PanelLayout, SplitterDragIsClamped) {
  const ViewLayout l = compute_layout(1280, 720, 1.0, LayoutChoice{});
  EXPECT_FLOAT_EQ(dragged_panel_width(l, 1280, 1.0, 50.0), 350.0f);
  EXPECT_FLOAT_EQ(dragged_panel_width(l, 1280, 1.0, -1000.0), kMinPanelWidth);
  // At most 45% of the window, splitter included.
  EXPECT_FLOAT_EQ(dragged_panel_width(l, 1280, 1.0, 5000.0), float(0.45 * 1280 - 6));
  // At scale 2 a 100-pixel drag is 50 design pixels.
  const ViewLayout l2 = compute_layout(1920, 1080, 2.0, LayoutChoice{});
  EXPECT_FLOAT_EQ(dragged_panel_width(l2, 1920, 2.0, 100.0), 350.0f);
}

// ---- framing in the image ----------------------------------------------------------------

Camera test_camera() {
  Camera c;
  c.eye = Vec3(0.0f, 0.3f, 1.6f);
  c.target = Vec3(0.0f, 0.0f, 0.0f);
  c.up = Vec3(0.0f, 1.0f, 0.0f);
  c.fov_y_deg = 40.0f;
  return c;
}

TEST(Framing, StartViewIsUnchangedWhenTheModelFitsAndBacksOffWhenNot) {
  const Camera c = test_camera();
  const Vec3d lo(-0.3, -0.3, -0.3), hi(0.3, 0.3, 0.3);
  // A wide image: the box fits; the camera stays bit for bit (the CLI's image is reproduced).
  ASSERT_TRUE(box_in_view(c, lo, hi, 4.0 / 3.0));
  const Camera same = back_off_to_fit(c, lo, hi, 4.0 / 3.0);
  EXPECT_TRUE(same == c);
  // A narrow image (the part of a small window beside the panel): the eye backs off along the
  // view until every corner is inside, with the direction and target kept.
  const double narrow = 0.4;
  ASSERT_FALSE(box_in_view(c, lo, hi, narrow));
  const Camera fit = back_off_to_fit(c, lo, hi, narrow);
  EXPECT_TRUE(box_in_view(fit, lo, hi, narrow));
  EXPECT_FALSE(box_in_view(fit, lo, hi, narrow, 0.9));  // the nearest such distance, not far off
  EXPECT_GT(length(Vec3d(fit.eye) - Vec3d(fit.target)), length(Vec3d(c.eye) - Vec3d(c.target)));
  const CameraBasis a = camera_basis(c), b = camera_basis(fit);
  EXPECT_NEAR(dot(a.forward, b.forward), 1.0, 1e-6);
  EXPECT_EQ(fit.target.x, c.target.x);
  EXPECT_EQ(fit.target.y, c.target.y);
  EXPECT_EQ(fit.target.z, c.target.z);
}

TEST(Framing, FrameBoxFitsTheImageAspect) {
  const Camera c = test_camera();
  const Vec3d lo(0.2, -0.1, -0.2), hi(0.9, 0.5, 0.1);
  for (double aspect : {0.5, 1.0, 16.0 / 9.0}) {
    const Camera f = frame_box(c, lo, hi, aspect);
    EXPECT_TRUE(box_in_view(f, lo, hi, aspect)) << aspect;
    // Centred on the box.
    EXPECT_NEAR(f.target.x, 0.55, 1e-6);
  }
  // Framed for a wide window it may not fit the narrow image beside the panel: the aspect
  // matters (F frames for the image, not the window).
  const Camera wide = frame_box(c, lo, hi, 2.0);
  EXPECT_FALSE(box_in_view(wide, lo, hi, 0.5));
}

// ---- colour map --------------------------------------------------------------------------

TEST(Colormap, ViridisAtKnownPoints) {
  auto eq = [](Rgb8 c, int r, int g, int b) {
    EXPECT_EQ(int(c.r), r);
    EXPECT_EQ(int(c.g), g);
    EXPECT_EQ(int(c.b), b);
  };
  eq(viridis(0.0f), 68, 1, 84);     // #440154
  eq(viridis(0.25f), 59, 82, 139);  // #3b528b
  eq(viridis(0.5f), 33, 145, 140);  // #21918c
  eq(viridis(0.75f), 94, 201, 98);  // #5ec962
  eq(viridis(1.0f), 253, 231, 37);  // #fde725
  // Halfway between two stops: their mean.
  eq(viridis(1.0f / 16.0f), 70, 23, 104);
  // Out of range and NaN clamp to the ends.
  eq(viridis(-3.0f), 68, 1, 84);
  eq(viridis(7.0f), 253, 231, 37);
  eq(viridis(std::nanf("")), 68, 1, 84);
  // Perceptual: the luminance rises monotonically with t.
  double last = -1.0;
  for (int i = 0; i <= 256; ++i) {
    const Rgb8 c = viridis(float(i) / 256.0f);
    const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(y, last - 0.75) << i;  // 8-bit rounding may tie
    last = std::max(last, y);
  }
  EXPECT_GT(0.2126 * 253 + 0.7152 * 231, 5.0 * (0.2126 * 68 + 0.7152 * 1 + 0.0722 * 84));
}

TEST(Colormap, AovRangesAndImage) {
  // Count: 0 .. the largest finite value; transmittance always 0 .. 1.
  const std::vector<float> rgb = {0, 0, 0, 3, 3, 3, 12, 12, 12, INFINITY, INFINITY, INFINITY};
  const ValueRange count = aov_value_range(Aov::Count, rgb);
  EXPECT_EQ(count.lo, 0.0f);
  EXPECT_EQ(count.hi, 12.0f);
  const ValueRange t = aov_value_range(Aov::Transmittance, rgb);
  EXPECT_EQ(t.lo, 0.0f);
  EXPECT_EQ(t.hi, 1.0f);
  EXPECT_EQ(aov_value_range(Aov::OpticalDepth, std::vector<float>(6, 0.0f)).hi, 1.0f);
  // A 2x2 image, flipped for GL: the bottom row of the output is the top row of the input.
  std::vector<uint8_t> rgba(16);
  colormap_image(rgb, 2, 2, count, /*flip_y=*/true, rgba.data());
  const Rgb8 lo = viridis(0.0f), quarter = viridis(0.25f), hi = viridis(1.0f);
  EXPECT_EQ(rgba[8], lo.r);        // input (0, 0) = 0 -> output row 1
  EXPECT_EQ(rgba[12], quarter.r);  // input (1, 0) = 3 of 12
  EXPECT_EQ(rgba[0], hi.r);        // input (0, 1) = 12 -> output row 0
  EXPECT_EQ(rgba[4], hi.r);        // infinity clamps to the top
  EXPECT_EQ(rgba[3], 255);
  EXPECT_EQ(legend_label(Aov::Count, count), "count 0 - 12");
  EXPECT_EQ(legend_label(Aov::Transmittance, t), "transmittance 0 - 1");
}

TEST(ViewChoices, AovCycleAndTheBlotchyHint) {
  Scene report;
  EXPECT_EQ(next_aov(report, Aov::Beauty), Aov::Count);
  EXPECT_EQ(next_aov(report, Aov::Count), Aov::Transmittance);
  EXPECT_EQ(next_aov(report, Aov::Transmittance), Aov::Beauty);
  EXPECT_EQ(next_aov(report, Aov::OpticalDepth), Aov::Beauty);  // not shown for this model
  Scene phys;
  phys.model = CloudModel::Physical;
  EXPECT_EQ(next_aov(phys, Aov::Transmittance), Aov::OpticalDepth);
  EXPECT_EQ(next_aov(phys, Aov::OpticalDepth), Aov::Beauty);
}

// ---- key queue ---------------------------------------------------------------------------

TEST(KeyQueue, ATapWithinOneFrameIsKept) {
  KeyQueue q;
  // Press and release between two frames (a slow frame): the press is queued.
  q.push(87, KeyAction::Press, 0, false);
  q.push(87, KeyAction::Release, 0, false);
  q.push(80, KeyAction::Press, 1, false);
  q.push(80, KeyAction::Repeat, 1, false);  // a held key does not repeat the shortcut
  q.push(80, KeyAction::Release, 1, false);
  const std::vector<KeyEvent> keys = q.take();
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].key, 87);
  EXPECT_EQ(keys[1].key, 80);
  EXPECT_EQ(keys[1].mods, 1);
  EXPECT_TRUE(q.take().empty());  // each press is delivered once
  // Two taps of the same key in one frame are two presses (W twice: the overlay back off).
  q.push(87, KeyAction::Press, 0, false);
  q.push(87, KeyAction::Release, 0, false);
  q.push(87, KeyAction::Press, 0, false);
  EXPECT_EQ(q.take().size(), 2u);
}

TEST(KeyQueue, KeysTypedIntoATextFieldAreNotShortcuts) {
  KeyQueue q;
  q.push(87, KeyAction::Press, 0, /*text_input=*/true);
  EXPECT_EQ(q.size(), 0u);
  q.push(87, KeyAction::Press, 0, false);
  EXPECT_EQ(q.size(), 1u);
}

TEST(KeyQueue, IsBoundedKeepingTheNewest) {
  KeyQueue q;
  for (int i = 0; i < int(KeyQueue::kCapacity) + 10; ++i) q.push(i, KeyAction::Press, 0, false);
  const std::vector<KeyEvent> keys = q.take();
  ASSERT_EQ(keys.size(), KeyQueue::kCapacity);
  EXPECT_EQ(keys.front().key, 10);
  EXPECT_EQ(keys.back().key, int(KeyQueue::kCapacity) + 9);
}

// A text field's key state (KeyStateReplay): a tap within one frame is down for one frame and up
// for the next; Ctrl+A tapped within one frame keeps Ctrl down while A is down.
TEST(KeyStateReplay, ATapHoldsItsKeyForOneFrame) {
  KeyStateReplay r;
  const int kCtrl = 341, kA = 65, kEnter = 257;
  // One slow frame: Ctrl down, A down, A up, Ctrl up, then Enter tapped.
  r.push({kCtrl, 0, 0, KeyAction::Press});
  r.push({kA, 0, 2, KeyAction::Press});
  r.push({kA, 0, 2, KeyAction::Release});
  r.push({kCtrl, 0, 0, KeyAction::Release});
  r.push({kEnter, 0, 0, KeyAction::Press});
  r.push({kEnter, 0, 0, KeyAction::Release});
  std::map<int, bool> down;
  auto frame = [&] {
    std::vector<KeyStateEvent> seen;
    r.drain_for_frame([&](const KeyStateEvent& e) {
      if (e.action != KeyAction::Repeat) down[e.key] = e.action == KeyAction::Press;
      seen.push_back(e);
    });
    return seen;
  };
  // Frame 1: both presses, so ImGui sees Ctrl and A down together (select all).
  EXPECT_EQ(frame().size(), 2u);
  EXPECT_TRUE(down[kCtrl] && down[kA]);
  // Frame 2: the releases and Enter's press (Enter changes for the first time this frame).
  EXPECT_EQ(frame().size(), 3u);
  EXPECT_FALSE(down[kCtrl] || down[kA]);
  EXPECT_TRUE(down[kEnter]);
  // Frame 3: Enter's release; then nothing is left.
  EXPECT_EQ(frame().size(), 1u);
  EXPECT_FALSE(down[kEnter]);
  EXPECT_EQ(r.size(), 0u);
  EXPECT_TRUE(frame().empty());
}

// Typing: letters ImGui does not read pass at once with their characters; a character after a
// read key's press (Backspace, then "x") waits for the next frame, so ImGui, which takes a
// frame's characters before its keys, deletes before it inserts.
TEST(KeyStateReplay, TypingKeepsItsOrderAndFlows) {
  KeyStateReplay r;
  const int kBackspace = 259, kS = 83;
  r.set_read_keys({kBackspace, 65});
  auto ch = [](unsigned c) { return KeyStateEvent{0, 0, 0, KeyAction::Press, c}; };
  // "ss", Backspace, "x": press s, 's', release s, press s, 's', release s, Backspace tap, 'x'.
  for (int k = 0; k < 2; ++k) {
    r.push({kS, 0, 0, KeyAction::Press});
    r.push(ch('s'));
    r.push({kS, 0, 0, KeyAction::Release});
  }
  r.push({kBackspace, 0, 0, KeyAction::Press});
  r.push({kBackspace, 0, 0, KeyAction::Release});
  r.push(ch('x'));
  std::vector<std::vector<unsigned>> frames;  // characters and keys (as 1000 + key) a frame
  while (r.size() > 0) {
    frames.emplace_back();
    r.drain_for_frame([&](const KeyStateEvent& e) {
      if (e.character)
        frames.back().push_back(e.character);
      else if (e.key == kBackspace)
        frames.back().push_back(1000 + unsigned(e.action == KeyAction::Press));
    });
    ASSERT_LT(frames.size(), 10u);
  }
  ASSERT_EQ(frames.size(), 2u);
  // Frame 1: both s (unread keys do not wait) and Backspace's press; 'x' waits.
  EXPECT_EQ(frames[0], (std::vector<unsigned>{'s', 's', 1001}));
  // Frame 2: Backspace's release and 'x'.
  EXPECT_EQ(frames[1], (std::vector<unsigned>{1000, 'x'}));
}

TEST(KeyStateReplay, RepeatsPassAndTheQueueIsBounded) {
  KeyStateReplay r;
  r.push({66, 0, 0, KeyAction::Press});
  r.push({66, 0, 0, KeyAction::Repeat});
  r.push({66, 0, 0, KeyAction::Repeat});
  size_t n = 0;
  r.drain_for_frame([&](const KeyStateEvent&) { ++n; });
  EXPECT_EQ(n, 3u);  // a repeat changes no state: it does not wait for the next frame
  for (size_t i = 0; i < KeyStateReplay::kCapacity + 5; ++i)
    r.push({int(i % 2 ? 66 : 67), 0, 0, KeyAction::Press});
  EXPECT_EQ(r.size(), KeyStateReplay::kCapacity);
}

// ---- wireframe levels --------------------------------------------------------------------

Mesh cube_mesh() {
  return test::make_box(Vec3(-0.5f), Vec3(0.5f));
}

TEST(WireframeLevels, LevelRangesAndTheReadableLevel) {
  BuildOptions o;
  o.resolution = 0.01;
  const Octree t = build_octree(cube_mesh(), o);
  const WireframeBoxes w = make_wireframe_boxes(t, 1u << 22);
  ASSERT_TRUE(w.inner_levels);
  const uint32_t depth = w.depth;
  ASSERT_EQ(w.level_count.size(), size_t(depth) + 1);
  EXPECT_EQ(w.level_first[depth], 0u);
  EXPECT_EQ(w.level_count[depth], w.leaf_boxes);
  EXPECT_EQ(w.level_count[0], 1u);  // the root
  size_t total = 0;
  for (uint32_t l = 0; l <= depth; ++l) {
    total += w.level_count[l];
    for (size_t i = 0; i < w.level_count[l]; ++i)
      ASSERT_FLOAT_EQ(w.boxes[w.level_first[l] + i].size, float(std::ldexp(w.root_size, -int(l))));
  }
  EXPECT_EQ(total, w.boxes.size());
  // Close up, in a big image, the leaves are readable; from further away a coarser level.
  const double fov = 40.0;
  const int h = 1080;
  const double px_per_world_at_1 = h / (2.0 * std::tan(fov * M_PI / 360.0));
  const int near_level = readable_level(w, 0.2, fov, h);
  EXPECT_EQ(near_level, int(depth));  // leaves of ~0.01 at 0.2: ~70 px
  const int far_level = readable_level(w, 3.0, fov, 240);
  EXPECT_LT(far_level, int(depth));
  // Its boxes are at least 6 px, the next finer level's are not.
  const double world_px = 3.0 / (px_per_world_at_1 * 240.0 / h);
  EXPECT_GE(std::ldexp(w.root_size, -far_level) / world_px, kReadableBoxPixels - 1e-9);
  EXPECT_LT(std::ldexp(w.root_size, -(far_level + 1)) / world_px, kReadableBoxPixels);
  // The style picks the run.
  WireframeStyle style;
  const WireRange r = wire_range(w, style, 3.0, fov, 240);
  EXPECT_EQ(r.level, far_level);
  EXPECT_EQ(r.first, w.level_first[far_level]);
  EXPECT_EQ(r.count, w.level_count[far_level]);
  EXPECT_LT(r.count, w.leaf_boxes);
  style.levels = WireLevels::Leaves;
  EXPECT_EQ(wire_range(w, style, 3.0, fov, 240).count, w.leaf_boxes);
  style.levels = WireLevels::All;
  EXPECT_EQ(wire_range(w, style, 3.0, fov, 240).count, w.boxes.size());
  // Capped to leaves only: readable draws the leaves.
  const WireframeBoxes leaves_only = make_wireframe_boxes(t, w.leaf_boxes + 1);
  EXPECT_EQ(readable_level(leaves_only, 3.0, fov, 240), int(depth));
}

// ---- status line -------------------------------------------------------------------------

TEST(StatusLine, SamplesTimesAndWhatIsBuilt) {
  PanelInfo info;
  ViewSettings s;
  s.target_spp = 64;
  info.spp_done = 12;
  info.ms_per_frame = 31.2;
  info.pass_ms = 28.0;
  info.samples_per_second = 1.25e6;
  EXPECT_EQ(status_line(info, s), "12 / 64 spp | frame 31 ms, pass 28 ms | 1.25 M samples/s");
  info.building = true;
  info.build_stage = "building octree";
  info.build_progress = 0.4f;
  info.background_status = "light cache 30%";
  EXPECT_EQ(status_line(info, s),
            "12 / 64 spp | frame 31 ms, pass 28 ms | 1.25 M samples/s | building octree 40% | "
            "light cache 30%");
  info.building = false;
  info.background_status.clear();
  info.spp_done = 64;
  EXPECT_NE(status_line(info, s).find("(done)"), std::string::npos);
  s.paused = true;
  EXPECT_NE(status_line(info, s).find("(paused)"), std::string::npos);
  // The time to the target: 52 spp left of a 640x480 image at 1.25 M samples/s = 12.8 s.
  s.paused = false;
  info.spp_done = 12;
  info.image_width = info.render_width = 640;
  info.image_height = info.render_height = 480;
  EXPECT_NE(status_line(info, s).find("| about 13 s to 64 spp"), std::string::npos)
      << status_line(info, s);
  s.target_spp = 4096;  // 4084 spp: 1004 s
  EXPECT_NE(status_line(info, s).find("| about 17 min to 4096 spp"), std::string::npos)
      << status_line(info, s);
  info.render_width = 320;  // moving: a smaller image, no estimate
  EXPECT_EQ(status_line(info, s).find("about"), std::string::npos);
  // The error estimated from the image's own noise, once there is one.
  EXPECT_EQ(status_line(info, s).find("relMSE"), std::string::npos);
  info.preview = "preview while moving: 1/3 size, 16 volume events";
  EXPECT_NE(status_line(info, s).find("| preview while moving: 1/3 size, 16 volume events"),
            std::string::npos)
      << status_line(info, s);
  info.preview.clear();
  info.relmse_estimate = 2.345e-3;
  EXPECT_NE(status_line(info, s).find("| est. relMSE 2.3e-03"), std::string::npos)
      << status_line(info, s);
}

// A narrow window leaves out the least needed parts first: frame and pass time, the sample rate,
// the time to the target and the background work, then the build, the preview label and the
// error estimate; the spp count stays (and is cut at the edge if even it does not fit).
TEST(StatusLine, NarrowBarLeavesOutTheLeastNeededPartsFirst) {
  ViewSettings s;
  s.target_spp = 64;
  PanelInfo info;
  info.spp_done = 12;
  info.ms_per_frame = 31.2;
  info.pass_ms = 28.0;
  info.samples_per_second = 1.25e6;
  info.image_width = info.render_width = 640;
  info.image_height = info.render_height = 480;
  info.relmse_estimate = 2.345e-3;
  info.building = true;
  info.build_stage = "building octree";
  info.build_progress = 0.4f;
  info.background_status = "light cache 30%";
  const auto parts = status_parts(info, s);
  const auto chars = [](const std::string& t) { return float(t.size()); };  // 1 unit a character
  const std::string full = status_line(info, s);
  EXPECT_EQ(fit_status_line(parts, float(full.size()), chars), full);
  EXPECT_EQ(full,
            "12 / 64 spp | frame 31 ms, pass 28 ms | 1.25 M samples/s | about 13 s to 64 spp | "
            "est. relMSE 2.3e-03 | building octree 40% | light cache 30%");
  EXPECT_EQ(fit_status_line(parts, float(full.size()) - 1.0f, chars),
            "12 / 64 spp | 1.25 M samples/s | about 13 s to 64 spp | est. relMSE 2.3e-03 | "
            "building octree 40% | light cache 30%");
  EXPECT_EQ(fit_status_line(parts, 90.0f, chars),
            "12 / 64 spp | about 13 s to 64 spp | est. relMSE 2.3e-03 | building octree 40%");
  EXPECT_EQ(fit_status_line(parts, 70.0f, chars),
            "12 / 64 spp | est. relMSE 2.3e-03 | building octree 40%");
  EXPECT_EQ(fit_status_line(parts, 40.0f, chars), "12 / 64 spp | est. relMSE 2.3e-03");
  EXPECT_EQ(fit_status_line(parts, 5.0f, chars), "12 / 64 spp");
  // Every fitted line is made of whole parts of the full one, in its order.
  for (float w = 0.0f; w < float(full.size()) + 2.0f; w += 1.0f) {
    const std::string line = fit_status_line(parts, w, chars);
    EXPECT_TRUE(line.size() <= size_t(w) || line == "12 / 64 spp") << w << ": " << line;
    size_t at = 0;
    for (const auto& p : parts) {
      const size_t f = line.find(p.text, at);
      if (f != std::string::npos) at = f + p.text.size();
    }
    EXPECT_EQ(at, line.size()) << line;
  }
}

}  // namespace
}  // namespace oc
