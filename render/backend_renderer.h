// The Renderer and its Film written once over a Device policy: the CPU backend instantiates it
// with CpuDevice (render/cpu_renderer.cpp: TBB over host memory), the CUDA backend with
// CudaDevice (render/cuda/cuda_renderer.cu: launches over device memory). Host code only.
//
// A Device provides (clang-format is kept off the list so that it stays one entry a line):
// clang-format off
//   static constexpr Backend kBackend;        which backend it is
//   static constexpr bool kHostMemory;        whether its buffers are host memory
//   template <class T> using Buffer = ...;    owning storage: resize(count, what), get(), size(), swap()
//   std::string name() const;
//   void for_each(n, kernel, what);           kernel(i) for i < n (may run asynchronously)
//   void for_each_pixel(w, h, kernel, what);  kernel(pixel) for pixel < w * h, in the device's order
//   double timed(f);                          runs f, waits for its kernels, returns seconds
//   void synchronize();                       waits for every kernel so far
//   void upload(Buffer<T>&, const std::vector<T>&, what);
//   void download(const Buffer<T>&, std::vector<T>&), download(const Buffer<T>&, T* host, count);
//   void fill_zero(Buffer<T>&);
//   void copy_within(Buffer<T>&, const T* same_memory, count, what);   device memory only
//   bool custom_pass(params, film, first, spp);   true when it rendered the pass its own way
//   bool memory(free, total) const;           a device's own memory now (false: host memory)
//   void check_room(bytes, what) const;       throws before allocating what the device cannot hold
// clang-format on
#pragma once

#include <algorithm>
#include <type_traits>
#include <utility>
#include <vector>

#include "base/check.h"
#include "render/film.h"
#include "render/kernels.h"
#include "render/light_cache_build.h"
#include "render/renderer.h"

namespace oc {

template <class Device, class Interface>
class BackendFilm : public Interface {
 public:
  using Interface::tonemap;
  explicit BackendFilm(Device& device) : dev_(device) {}

  void resize(uint32_t width, uint32_t height) {
    this->width_ = width;
    this->height_ = height;
    accum_.resize(this->pixels() * kFilmSlots, "the accumulation buffer");
    clear();
  }
  void clear() {
    dev_.fill_zero(accum_);
    this->samples_ = 0;
  }
  void add_samples(uint32_t n) { this->samples_ += n; }
  FilmView view() { return FilmView{accum_.get(), this->width_, this->height_}; }

  void read_mean(std::vector<float>& rgb) override {
    std::vector<double> host;
    dev_.download(accum_, host);
    film_means(host, this->samples_, rgb);
  }
  double dropped_samples() override {
    std::vector<double> host;
    dev_.download(accum_, host);
    return film_dropped(host);
  }
  void tonemap(HostPixels out, const ToneMap& tone) override {
    const size_t bytes = this->pixels() * 4;
    if constexpr (Device::kHostMemory) {
      tonemap_into(out.rgba, tone);
    } else {
      staging_.resize(bytes, "the tone-mapped image");
      tonemap_into(staging_.get(), tone);
      dev_.download(staging_, out.rgba, bytes);
    }
  }

 protected:
  // rgba: memory of the device's kind, pixels() * 4 bytes.
  void tonemap_into(uint8_t* rgba, const ToneMap& tone) {
    dev_.for_each(uint32_t(this->pixels()),
                  TonemapKernel{view(), rgba, float(this->samples_), tone}, "tone map");
    dev_.synchronize();
  }

  Device& dev_;
  typename Device::template Buffer<double> accum_;
  typename Device::template Buffer<uint8_t> staging_;
};

template <class Device, class FilmType>
class BackendRenderer final : public Renderer {
 public:
  template <class... Args>
  explicit BackendRenderer(Args&&... device_args)
      : dev_(std::forward<Args>(device_args)...), film_(dev_), cache_builder_(dev_) {}

  Backend backend() const override { return Device::kBackend; }
  std::string device_name() const override { return dev_.name(); }

  // All or nothing: the new arrays are uploaded beside the old ones and swapped in only when
  // every upload succeeded, so a tree that does not fit (out of GPU memory) leaves the old
  // octree rendering.
  void set_octree(const Octree& tree) override {
    // Refused before anything is allocated when the device has not the room (beside the old
    // octree, which stays until the swap).
    dev_.check_room(backend_memory(tree, scene_, frame_).octree, "the octree's upload");
    if constexpr (!Device::kHostMemory) {
      if (tree.device) {  // built on this device: a copy within it
        set_resident_octree(*tree.device);
        return;
      }
    }
    typename Device::template Buffer<OctreeBrick> nodes;
    typename Device::template Buffer<OctreeBrick> bricks;
    typename Device::template Buffer<uint64_t> leaf_codes;
    // The traversal reads the 64-tree: its levels above the bricks and the bricks
    // (octree/tree64.h).
    if (!tree.upper64.empty()) dev_.upload(nodes, tree.upper64, "the octree's upper levels");
    dev_.upload(bricks, tree.bricks, "the octree's bricks");
    // Leaf codes give the light cache its leaf centres (8 bytes a leaf, one copy).
    dev_.upload(leaf_codes, tree.leaf_codes, "the leaf codes");
    // The physical medium's coverage density, one byte a leaf, when the octree has it.
    typename Device::template Buffer<uint8_t> coverage;
    if (!tree.coverage.empty()) dev_.upload(coverage, tree.coverage, "the leaf coverage");
    // A volume model's density, one float a leaf (octree/build_grid.h).
    typename Device::template Buffer<float> density;
    if (!tree.density.empty()) dev_.upload(density, tree.density, "the leaf densities");
    // A linear volume's 8 corner densities a leaf.
    typename Device::template Buffer<float> corners;
    if (!tree.density_corners.empty())
      dev_.upload(corners, tree.density_corners, "the leaf corner densities");
    dev_.synchronize();  // no kernel still reads the arrays about to be released
    nodes_.swap(nodes);
    bricks_.swap(bricks);
    leaf_codes_.swap(leaf_codes);
    coverage_.swap(coverage);
    have_coverage_ = !tree.coverage.empty();
    density_.swap(density);
    have_density_ = !tree.density.empty();
    corners_.swap(corners);
    have_corners_ = !tree.density_corners.empty();
    header_ = tree.header;
    brick_base_ = tree.brick_base;
    have_tree_ = true;
    cache_valid_ = false;
    cache_.resize(0, "the light cache");
    film_.clear();
  }

  bool set_resident_octree(const OctreeArrays& tree) override {
    if constexpr (Device::kHostMemory) {
      (void)tree;
      return false;
    } else {
      typename Device::template Buffer<OctreeBrick> nodes;
      typename Device::template Buffer<OctreeBrick> bricks;
      typename Device::template Buffer<uint64_t> leaf_codes;
      typename Device::template Buffer<uint8_t> coverage;
      if (tree.upper64_count > 0)
        dev_.copy_within(nodes, tree.upper64, tree.upper64_count, "the octree's upper levels");
      dev_.copy_within(bricks, tree.bricks, tree.brick_count, "the octree's bricks");
      dev_.copy_within(leaf_codes, tree.leaf_codes, tree.header.leaf_count, "the leaf codes");
      if (tree.coverage)
        dev_.copy_within(coverage, tree.coverage, tree.header.leaf_count, "the leaf coverage");
      dev_.synchronize();
      nodes_.swap(nodes);
      bricks_.swap(bricks);
      leaf_codes_.swap(leaf_codes);
      coverage_.swap(coverage);
      have_coverage_ = tree.coverage != nullptr;
      density_.resize(0, "the leaf densities");  // GPU builds are of meshes only
      have_density_ = false;
      corners_.resize(0, "the leaf corner densities");
      have_corners_ = false;
      header_ = tree.header;
      brick_base_ = tree.brick_base;
      have_tree_ = true;
      cache_valid_ = false;
      film_.clear();
      return true;
    }
  }

  void prepare_light_cache() override {
    check_ready();
    ensure_light_cache();
  }
  void read_light_cache(std::vector<float>& out) override {
    out.clear();
    if (cache_valid_) dev_.download(cache_, out);
  }

  void set_light_cache_deferred(bool deferred) override { cache_deferred_ = deferred; }
  void set_light_cache_method(LightCacheMethod method) override {
    if (method == cache_method_) return;
    cache_method_ = method;
    cache_valid_ = false;
    film_.clear();
  }
  bool light_cache_wanted() const override {
    return have_tree_ && have_frame_ && !cache_valid_ && frame_.aov == Aov::Beauty &&
           reads_light_cache(scene_);
  }
  bool set_light_cache(const std::vector<float>& cache, const Scene& for_scene,
                       const LightCacheReport& report, double seconds) override {
    if (!have_tree_ || !have_frame_ || cache.size() != header_.leaf_count ||
        !same_light_cache(for_scene, scene_))
      return false;
    typename Device::template Buffer<float> values;
    dev_.upload(values, cache, "the light cache");
    dev_.synchronize();
    cache_.swap(values);
    cache_valid_ = true;
    stats_.light_cache_seconds = seconds;
    ++stats_.light_cache_builds;
    // The estimator changes (shadow rays or a coarser cache until now): a new accumulation; an
    // AOV frame does not read the cache, and keeps its samples.
    if (frame_.aov == Aov::Beauty) film_.clear();
    return true;
  }

  bool set_frame(const Scene& scene, const Camera& camera, const FrameSettings& frame) override {
    OC_CHECK_GT(frame.width, 0);
    OC_CHECK_GT(frame.height, 0);
    OC_CHECK(frame.row_begin >= 0 && frame.rows >= 0);
    OC_CHECK_GT(frame.band_rows(), 0);
    OC_CHECK_LE(frame.row_begin + frame.band_rows(), frame.height);
    if (have_frame_ && scene == scene_ && camera == camera_ && frame == frame_) return false;
    if (!have_frame_ || !same_light_cache(scene_, scene)) cache_valid_ = false;
    // Seed changes move the cache's light samples.
    if (have_frame_ && frame.seed != frame_.seed) cache_valid_ = false;
    scene_ = scene;
    camera_ = camera;
    frame_ = frame;
    have_frame_ = true;
    film_.resize(uint32_t(frame.width), uint32_t(frame.band_rows()));  // the band only
    return true;
  }

  void reset() override { film_.clear(); }

  void render_pass(uint32_t spp) override {
    check_ready();
    ensure_light_cache();
    const RenderParams p = params();
    const FilmView film = film_.view();
    const uint32_t first = film_.samples();
    stats_.last_pass_seconds = dev_.timed([&] {
      if (!dev_.custom_pass(p, film, first, spp))
        with_render_pass_kernel(p, film, first, spp, [&](const auto& kernel) {
          dev_.for_each_pixel(film.width, film.height, kernel, "render pass");
        });
    });
    if constexpr (Device::kHostMemory) {
      if (dev_.cancelled()) {  // stopped part way: some pixels got samples, some not
        film_.clear();
        return;
      }
    }
    film_.add_samples(spp);
  }
  void set_cancel_flag(const std::atomic<bool>* flag) override {
    if constexpr (Device::kHostMemory) dev_.set_cancel(flag);
  }

  Film& film() override { return film_; }
  DeviceFilm* device_film() override {
    if constexpr (std::is_base_of_v<DeviceFilm, FilmType>) {
      return &film_;
    } else {
      return nullptr;
    }
  }
  bool device_memory(uint64_t& free_bytes, uint64_t& total_bytes) const override {
    return dev_.memory(free_bytes, total_bytes);
  }
  RenderStats stats() const override {
    RenderStats s = stats_;
    s.samples = film_.samples();
    return s;
  }

  double time_primary_traversal(uint32_t repeats, uint64_t& steps) override {
    check_ready();
    typename Device::template Buffer<uint32_t> per_pixel;
    per_pixel.resize(pixels(), "the traversal step counts");
    const PrimaryStepsKernel k{params(), per_pixel.get()};
    dev_.for_each(pixels(), k, "primary traversal (warm-up)");
    const double seconds = dev_.timed([&] {
      for (uint32_t r = 0; r < repeats; ++r) dev_.for_each(pixels(), k, "primary traversal");
    });
    std::vector<uint32_t> host;
    dev_.download(per_pixel, host);
    steps = 0;
    for (uint32_t v : host) steps += v;
    steps *= repeats;
    return seconds;
  }

 private:
  void check_ready() const {
    OC_CHECK(have_tree_ && have_frame_);
    // A volume model's density stands in for the coverage (octree/build_grid.h).
    if (needs_coverage(scene_) && !have_coverage_ && !have_density_)
      throw Error("coverage density needs an octree built with coverage (rebuild the octree)");
  }
  uint32_t pixels() const { return uint32_t(film_.pixels()); }
  RenderParams params() {
    const OctreeView view{header_, nullptr, bricks_.get(), brick_base_, nodes_.get()};
    return make_render_params(view, cache_valid_ ? cache_.get() : nullptr,
                              have_coverage_ ? coverage_.get() : nullptr,
                              have_density_ ? density_.get() : nullptr, scene_, camera_, frame_,
                              have_corners_ ? corners_.get() : nullptr);
  }
  // Only a beauty render of the opacity model with the cache estimator reads the cache: AOVs,
  // shadow rays and the physical medium never build it. Deferred (the viewer builds the cache on
  // another thread, set_light_cache): nothing is built here, and until the cache arrives the
  // pass renders with shadow rays (params() passes no cache), which have the same expectation.
  void ensure_light_cache() {
    if (cache_valid_ || cache_deferred_ || frame_.aov != Aov::Beauty || !reads_light_cache(scene_))
      return;
    cache_.resize(header_.leaf_count, "the light cache");
    RenderParams p = params();
    p.light_cache = nullptr;
    LightCacheReport report;
    LightCacheControl ctl;
    ctl.method = cache_method_;
    stats_.light_cache_seconds =
        dev_.timed([&] { cache_builder_.build(p, leaf_codes_.get(), cache_.get(), ctl, report); });
    cache_valid_ = true;
    ++stats_.light_cache_builds;
  }

  Device dev_;  // before film_, which keeps a reference to it
  FilmType film_;
  typename Device::template Buffer<OctreeBrick> nodes_;  // the 64-tree's upper levels
  typename Device::template Buffer<OctreeBrick> bricks_;
  uint32_t brick_base_ = 0;
  typename Device::template Buffer<uint64_t> leaf_codes_;
  typename Device::template Buffer<uint8_t> coverage_;
  typename Device::template Buffer<float> density_;  // a volume model's, one a leaf
  typename Device::template Buffer<float> corners_;  // a linear volume's, eight a leaf
  typename Device::template Buffer<float> cache_;
  LightCacheBuilder<Device> cache_builder_;  // after dev_
  OctreeHeader header_{};
  Scene scene_{};
  Camera camera_{};
  FrameSettings frame_{};
  RenderStats stats_{};
  bool have_tree_ = false, have_frame_ = false, cache_valid_ = false, have_coverage_ = false;
  bool have_density_ = false;
  bool have_corners_ = false;
  bool cache_deferred_ = false;
  LightCacheMethod cache_method_ = LightCacheMethod::Stratified;
};

}  // namespace oc
