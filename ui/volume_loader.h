// Loads a volume on a background thread (reading, preparing the macrocell grid, the histogram
// and the default TF), reporting progress, so the viewer keeps drawing. A failed load leaves an
// error message and nothing else: the viewer keeps its previous volume.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "io/volume_io.h"
#include "prepared_volume.h"
#include "tables.h"
#include "transfer_function.h"

namespace tauview::ui {

struct LoadedVolume {
  std::string spec;  // what was asked for (path or builtin:NAME)
  RawOptions raw;    // the raw options used (given, or guessed from the file name)
  std::shared_ptr<const PreparedVolume> volume;
  DataWindow window;                 // the TF editor's x range
  std::vector<uint64_t> histogram;   // kHistogramBins bins over window
  TransferFunction default_tf;
};
inline constexpr int kHistogramBins = 256;

// The TF plot's histogram over a data window: voxels outside the window are left out (so a
// narrow window is not dwarfed by what it clips). Integer data (uint8, uint16, int16) over a
// window holding fewer than max_bins integers gets one bin per value, bin i = value
// ceil(lo) + i, instead of a comb of empty bins; otherwise max_bins equal bins over [lo, hi].
std::vector<uint64_t> window_histogram(const Volume& v, DataWindow w, int max_bins = kHistogramBins);

// Raw files named like "bonsai_256x256x256_uint8.raw[.gz]" carry their dims and type: fills
// opts from the name when opts.dims is unset. Returns whether it did.
bool guess_raw_options(const std::string& path, RawOptions& opts);

// Everything the loader does, synchronously. Throws Error.
LoadedVolume load_for_viewer(const std::string& spec, RawOptions raw, const Progress& progress = {});

class VolumeLoader {
 public:
  ~VolumeLoader();
  // Starts loading (a load already running finishes first: at most one at a time).
  void start(const std::string& spec, const RawOptions& raw);
  bool loading() const { return loading_.load(); }
  double progress() const { return progress_.load(); }
  const std::string& spec() const { return spec_; }
  // The finished result once (then empty): a volume or an error message.
  struct Result {
    std::optional<LoadedVolume> volume;
    std::string error;
  };
  std::optional<Result> take();
  // A finished result is waiting for take(). loading() turns false when the result is stored,
  // before anyone has taken it.
  bool result_ready() const;
  // Called on the loader's thread when a result is ready (the viewer wakes its event loop:
  // waiting for the next 0.1 s poll delayed the first view). Empty: nothing is called after
  // set_on_done returns.
  void set_on_done(std::function<void()> f);

 private:
  std::function<void()> on_done_;  // under mutex_
  std::thread thread_;
  std::atomic<bool> loading_{false};
  std::atomic<double> progress_{0};
  std::string spec_;
  mutable std::mutex mutex_;
  std::optional<Result> result_;
};

}  // namespace tauview::ui
