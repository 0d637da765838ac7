// Where the viewer's parts sit in the window: the panel docked at the left side (or a thin strip
// when collapsed, nothing when the UI is hidden), the draggable splitter between panel and image,
// the one-line status strip over the image and the image itself, which nothing covers. Pure
// logic, no GL.
//
// Units: rectangles in framebuffer pixels, origin at the top-left corner, y down. Sizes the user
// chooses (the panel width) are kept in design pixels: one design pixel is `unit` framebuffer
// pixels, unit = content scale (the DPI scale, 1 at 96 dpi) x framebuffer scale (framebuffer
// pixels per window unit, 2 on a Retina screen), so a panel keeps its look across screens.
#pragma once

namespace oc {

struct PixelRect {
  int x = 0, y = 0, w = 0, h = 0;  // framebuffer pixels, top-left origin
  bool empty() const { return w <= 0 || h <= 0; }
};
inline bool operator==(const PixelRect& a, const PixelRect& b) {
  return a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h;
}

// What the user chose (panel splitter, collapse button, the hide-UI key).
struct LayoutChoice {
  float panel_width = 300.0f;  // design pixels, splitter excluded
  bool collapsed = false;      // the panel is a thin strip with an expand button
  bool ui_hidden = false;      // no panel, no status: the image fills the window
};

struct ViewLayout {
  PixelRect panel;     // the docked panel, or the collapsed strip; empty when hidden
  PixelRect splitter;  // the bar that drags the panel width; empty when collapsed or hidden
  PixelRect status;    // one line over the image; empty when hidden
  PixelRect image;     // the rendered image (its size is the render resolution)
};

// Design-pixel sizes of the layout's parts.
constexpr float kMinPanelWidth = 160.0f;
constexpr float kMaxPanelWidth = 1200.0f;
constexpr float kSplitterWidth = 6.0f;
constexpr float kCollapsedStripWidth = 28.0f;
constexpr float kStatusHeight = 22.0f;
// The panel (with its splitter) never takes more than this share of the window width, the
// collapsed strip and the status strip never more than a quarter: the image always keeps most
// of the window, down to a few pixels.
constexpr double kMaxPanelShare = 0.45;
constexpr double kMaxStripShare = 0.25;

// The layout of a framebuffer of fb_width x fb_height pixels (0 x 0 when minimised: all empty).
ViewLayout compute_layout(int fb_width, int fb_height, double unit, const LayoutChoice& choice);

// The framebuffer size whose layout has an image of exactly image_width x image_height pixels
// (the viewer opens its window so that --size is the image's size).
void framebuffer_for_image(int image_width, int image_height, double unit,
                           const LayoutChoice& choice, int& fb_width, int& fb_height);

// The panel width after the splitter moved by dx framebuffer pixels (right = wider), clamped to
// [kMinPanelWidth, kMaxPanelWidth] design pixels and to what the window's width allows.
float dragged_panel_width(const ViewLayout& layout, int fb_width, double unit, double dx_px);

}  // namespace oc
