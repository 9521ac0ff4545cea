#include "volume_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>

#include "error.h"

namespace tauview::ui {

bool guess_raw_options(const std::string& path, RawOptions& opts) {
  if (opts.dims || path.rfind("builtin:", 0) == 0) return false;
  static const std::regex re(R"((\d+)x(\d+)x(\d+)_(uint8|uint16|int16|float32)\.raw(\.gz)?$)");
  std::smatch m;
  std::string name = std::filesystem::path(path).filename().string();
  if (!std::regex_search(name, m, re)) return false;
  opts.dims = std::array<int64_t, 3>{std::stoll(m[1]), std::stoll(m[2]), std::stoll(m[3])};
  opts.type = parse_sample_type(m[4]);
  return true;
}

std::vector<uint64_t> window_histogram(const Volume& v, DataWindow w, int max_bins) {
  const bool integers = v.source_type != SampleType::f32 && v.value_scale == 1 && v.value_offset == std::round(v.value_offset);
  const double first = std::ceil(w.lo), count = std::floor(w.hi) - first + 1;
  double lo = w.lo, width = w.hi - w.lo;
  int bins = max_bins;
  if (integers && count >= 1 && count < max_bins) bins = int(count), lo = first - 0.5, width = count;
  std::vector<uint64_t> h(size_t(std::max(bins, 1)), 0);
  if (!(width > 0)) return h;
  const double scale = bins / width;
  const size_t n = v.voxel_count();
  for (size_t i = 0; i < n; ++i) {
    const double x = v.value(i);
    if (x < w.lo || x > w.hi) continue;
    ++h[size_t(std::clamp(int((x - lo) * scale), 0, bins - 1))];
  }
  return h;
}

LoadedVolume load_for_viewer(const std::string& spec, RawOptions raw, const Progress& progress) {
  // Each step's share of the bar, from one 512^3 uint16 load on the idle 2-core machine (read
  // 485 ms, data window 128, histogram 257, default TF 299, prepare 235): the passes after the
  // read took 65% of the time, and a bar that sat at the read's end for them looked stuck.
  auto report = [&](double f) {
    if (progress) progress(f);
  };
  guess_raw_options(spec, raw);
  Volume v = load_volume(spec, raw, [&](double f) { report(0.35 * f); });
  LoadedVolume out;
  out.spec = spec;
  out.raw = raw;
  out.window = default_window(v);
  report(0.44);
  out.histogram = window_histogram(v, out.window);
  report(0.62);
  out.default_tf = default_tf(v);
  report(0.83);
  out.volume = std::make_shared<PreparedVolume>(std::move(v));
  report(1.0);
  return out;
}

VolumeLoader::~VolumeLoader() {
  if (thread_.joinable()) thread_.join();
}

void VolumeLoader::start(const std::string& spec, const RawOptions& raw) {
  if (thread_.joinable()) thread_.join();
  spec_ = spec;
  progress_ = 0;
  loading_ = true;
  thread_ = std::thread([this, spec, raw] {
    Result r;
    try {
      r.volume = load_for_viewer(spec, raw, [this](double f) { progress_ = f; });
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    result_ = std::move(r);
    loading_ = false;
    if (on_done_) on_done_();
  });
}

void VolumeLoader::set_on_done(std::function<void()> f) {
  std::lock_guard<std::mutex> lock(mutex_);
  on_done_ = std::move(f);
}

bool VolumeLoader::result_ready() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return result_.has_value();
}

std::optional<VolumeLoader::Result> VolumeLoader::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<Result> r = std::move(result_);
  result_.reset();
  return r;
}

}  // namespace tauview::ui
