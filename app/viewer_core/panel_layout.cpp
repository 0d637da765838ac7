#include "app/viewer_core/panel_layout.h"

#include <algorithm>
#include <cmath>

namespace oc {

namespace {
int design_to_px(double design, double unit) {
  return int(std::lround(design * unit));
}
}  // namespace

ViewLayout compute_layout(int fw, int fh, double unit, const LayoutChoice& c) {
  ViewLayout l;
  if (fw <= 0 || fh <= 0) return l;
  if (!(unit > 0.0)) unit = 1.0;
  if (c.ui_hidden) {
    l.image = PixelRect{0, 0, fw, fh};
    return l;
  }
  int side = 0;  // framebuffer pixels left of the image: panel + splitter, or the strip
  if (c.collapsed) {
    side = std::min(design_to_px(kCollapsedStripWidth, unit), int(kMaxStripShare * fw));
    l.panel = PixelRect{0, 0, side, fh};
  } else {
    const int max_side = int(kMaxPanelShare * fw);
    const int splitter = std::min(design_to_px(kSplitterWidth, unit), max_side);
    const double wanted =
        std::clamp(double(c.panel_width), double(kMinPanelWidth), double(kMaxPanelWidth));
    const int panel = std::max(0, std::min(design_to_px(wanted, unit), max_side - splitter));
    side = panel + splitter;
    l.panel = PixelRect{0, 0, panel, fh};
    l.splitter = PixelRect{panel, 0, splitter, fh};
  }
  const int status = std::min(design_to_px(kStatusHeight, unit), int(kMaxStripShare * fh));
  l.status = PixelRect{side, 0, fw - side, status};
  l.image = PixelRect{side, status, fw - side, fh - status};
  return l;
}

void framebuffer_for_image(int iw, int ih, double unit, const LayoutChoice& c, int& fw, int& fh) {
  fw = std::max(1, iw);
  fh = std::max(1, ih);
  // The side parts depend on the window size only through their caps; a few corrections reach
  // the fixed point (each one moves by the remaining difference).
  for (int i = 0; i < 16; ++i) {
    const ViewLayout l = compute_layout(fw, fh, unit, c);
    const int dw = iw - l.image.w, dh = ih - l.image.h;
    if (dw == 0 && dh == 0) return;
    fw = std::max(1, fw + dw);
    fh = std::max(1, fh + dh);
  }
}

float dragged_panel_width(const ViewLayout& l, int fw, double unit, double dx_px) {
  if (!(unit > 0.0)) unit = 1.0;
  const double max_px = kMaxPanelShare * fw - l.splitter.w;
  double px = double(l.panel.w) + dx_px;
  px = std::min(px, max_px);
  const double design = std::clamp(px / unit, double(kMinPanelWidth), double(kMaxPanelWidth));
  return float(design);
}

}  // namespace oc
