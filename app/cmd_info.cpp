// tauview info VOLUME... : dims, type, spacing, value range and a histogram summary.
#include <cmath>
#include <cstdio>

#include "cli.h"
#include "commands.h"
#include "error.h"
#include "io/volume_io.h"

namespace tauview {

int cmd_info(const std::vector<std::string>& argv) {
  cli::Parser p("tauview info", "VOLUME... [options]");
  Settings set;  // the volume options of the one settings model (settings.h)
  RawOptions& raw = set.raw;
  cli::add_volume_options(p, set);
  if (!p.parse(argv)) return 0;
  if (p.positional.empty() && p.session) p.positional.push_back(p.session->volume);
  if (p.positional.empty()) throw Error("info needs at least one VOLUME");
  for (const std::string& path : p.positional) {
    VolumeMeta meta;
    Volume v;
    {
      cli::ConsoleProgress bar("loading " + path);
      v = load_volume(path, raw, bar.callback(), &meta);
    }
    ValueRange r = value_range(v);
    std::printf("%s\n", path.c_str());
    std::printf("  format    %s\n", meta.format.c_str());
    std::printf("  dims      %d x %d x %d (%zu voxels)\n", v.dims[0], v.dims[1], v.dims[2], v.voxel_count());
    std::printf("  type      %s", meta.file_type.empty() ? sample_type_name(v.source_type) : meta.file_type.c_str());
    if (v.value_scale != 1.0 || v.value_offset != 0.0)
      std::printf(" (stored as %s: value = stored * %g + %g)", v.is16 ? "uint16" : "uint8", v.value_scale, v.value_offset);
    std::printf("\n");
    std::printf("  spacing   %g, %g, %g\n", v.spacing.x, v.spacing.y, v.spacing.z);
    Vec3 e = v.extent();
    std::printf("  extent    %g x %g x %g (world units)\n", e.x, e.y, e.z);
    std::printf("  range     %g .. %g\n", r.min, r.max);
    const auto& d = meta.direction;
    std::printf("  origin    %g, %g, %g\n", meta.origin.x, meta.origin.y, meta.origin.z);
    std::printf("  direction [%g %g %g] [%g %g %g] [%g %g %g] (columns: index axes in the file's space)\n", d[0], d[3],
                d[6], d[1], d[4], d[7], d[2], d[5], d[8]);
    std::printf("  oriented  %s\n", meta.reorientation.c_str());
    if (!meta.note.empty()) std::printf("  note      %s\n", meta.note.c_str());
    constexpr int kBins = 16;
    auto h = histogram(v, r, kBins);
    uint64_t peak = 1;
    for (auto c : h) peak = std::max(peak, c);
    double total = double(v.voxel_count());
    std::printf("  histogram (%d bins, %% of voxels)\n", kBins);
    double w = (r.max - r.min) / kBins;
    for (int i = 0; i < kBins; ++i) {
      int bar = int(std::lround(40.0 * std::log1p(double(h[size_t(i)])) / std::log1p(double(peak))));
      std::printf("  %10.4g  %6.2f%%  %s\n", r.min + i * w, 100.0 * double(h[size_t(i)]) / total,
                  std::string(size_t(bar), '#').c_str());
    }
  }
  return 0;
}

}  // namespace tauview
