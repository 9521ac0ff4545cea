// A volume prepared for rendering: immutable once built, shared by every frame that reads it.
//
// Holds the plain samples, optionally the paper's redundant layout (each cell's 8 trilinear
// corners stored together, so one load fetches them), and the min-max macrocell grid that
// empty-space skipping classifies against the current transfer function.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tables.h"
#include "volume.h"

namespace tauview {

enum class Layout { plain, redundant };
const char* layout_name(Layout l);
Layout parse_layout(const std::string& name);  // throws Error

// Voxels per macrocell edge. 4 rather than 8: on the Table 1 scene the rays' non-empty stretches
// shrink by 30% (fewer samples) for a longer macrocell walk, 5-10% faster per frame (measured).
inline constexpr int kMacrocellSize = 4;

struct MacrocellGrid {
  int cell = kMacrocellSize;
  int gx = 0, gy = 0, gz = 0;
  std::vector<uint16_t> min, max;  // stored sample units, per macrocell
  size_t index(int x, int y, int z) const { return (size_t(z) * gy + size_t(y)) * gx + size_t(x); }
};

class PreparedVolume {
 public:
  explicit PreparedVolume(Volume v);

  const Volume& volume() const { return volume_; }
  const MacrocellGrid& macrocells() const { return macrocells_; }

  // The redundant layout is built on first use (8x the memory of the plain samples).
  // cells are indexed (z (ny-1) + y) (nx-1) + x; corner order 000,100,010,110,001,101,011,111.
  const uint64_t* redundant8() const;     // 8 x uint8 per cell
  const uint16_t* redundant16() const;    // 8 x uint16 per cell
  size_t redundant_bytes() const;
  size_t plain_bytes() const { return volume_.is16 ? volume_.data16.size() * 2 : volume_.data8.size(); }

  // Shading's layout, built on first use (only shaded frames ask for it, so unshaded rendering
  // pays nothing): per voxel, in the plain order, the stored value and its central-difference
  // gradient g in stored units per voxel (one-sided on the faces) itself, not its direction,
  // times one scale per volume k (gradient_scale()) and rounded: 8-bit data as 32 bits (value,
  // then k g as x, y, z snorm8), 16-bit data as 64 bits (value, then k g as snorm16). The
  // kernels interpolate these trilinearly, take them to world units (x 1 / spacing per axis)
  // and normalise, as the reference does with the exact world-unit gradients, so the corners
  // weigh by their gradient's magnitude (interpolated unit normals left a lit floor of 0.0043
  // RMSE on bonsai). A zero gradient is (0, 0, 0). One sample's trilinear gather so brings its
  // gradient too; 4 (8) bytes per voxel, as before. Central differences of integers are
  // multiples of 0.5, so k = 2 j (j whole) stores them exactly, on every axis whatever the
  // spacing:
  //   8-bit: k = 2, exact up to 63.5 per voxel. The few gradients with a larger component
  //     (bonsai: 0.9% of its non-zero ones) are shrunk to fit: direction kept, magnitude capped.
  //     k depends on nothing, so a volume's pieces (the ParaView plugin's ranks) store the same
  //     gradients as the whole.
  //   16-bit: k = 2 j with the largest whole j that fits the largest component into 32767
  //     (exact, nothing shrunk; ct_head: k = 20), or 32767 over that component when j = 1 does
  //     not fit (within 0.5 / k).
  const uint32_t* shaded8() const;
  const uint64_t* shaded16() const;
  size_t shaded_bytes() const { return volume_.voxel_count() * (volume_.is16 ? 8 : 4); }
  // How long building the shading layout took (0 before it was built).
  double shaded_build_ms() const { return shaded_ms_; }
  // The shading layout's k (above): stored gradient units per (stored value unit per voxel).
  // Builds the layout.
  double gradient_scale() const;
  // Gradient opacity's magnitudes (lighting.h Shading::gradient_opacity), built on first use:
  // per voxel, in the plain order, the length of the shading layout's central-difference
  // gradient in data units per world unit, quantised linearly to uint16 with 65535 at
  // gradient_magnitude_max() (which builds them too; 0 for a constant volume). 2 bytes per voxel.
  const uint16_t* gradient_magnitude16() const;
  double gradient_magnitude_max() const;
  size_t gradient_magnitude_bytes() const { return volume_.voxel_count() * 2; }

 private:
  Volume volume_;
  MacrocellGrid macrocells_;
  mutable std::once_flag redundant_once_;
  // Cache-line aligned; from 2 MiB on, advised to be backed by 2 MiB pages (layout_buffer()).
  struct FreeBytes {
    void operator()(void* p) const;
  };
  mutable std::unique_ptr<uint64_t[], FreeBytes> red8_;
  mutable std::unique_ptr<uint16_t[], FreeBytes> red16_;
  mutable std::once_flag shaded_once_;
  mutable std::unique_ptr<uint32_t[], FreeBytes> shaded8_;
  mutable std::unique_ptr<uint64_t[], FreeBytes> shaded16_;
  mutable double shaded_ms_ = 0;
  mutable double gradient_scale_ = 1;
  mutable std::once_flag magnitude_once_;
  mutable std::unique_ptr<uint16_t[], FreeBytes> magnitude16_;
  mutable double magnitude_max_ = 0;
};

// Which macrocells the current tables make empty (the TF, with the threshold folded in, is zero
// over the cell's value range). Rebuilt on every TF change.
struct EmptySpaceMap {
  int cell = kMacrocellSize;
  int gx = 0, gy = 0, gz = 0;
  std::vector<uint8_t> empty;  // 1 = empty
  size_t empty_count = 0;
  bool is_empty(int x, int y, int z) const { return empty[(size_t(z) * gy + size_t(y)) * gx + size_t(x)] != 0; }
  // Coarser copies for the kernels' screen coverage (kernel.h): level k groups 2^(k+1) cells
  // per edge and is non-empty where any cell it holds is. Built down to a single group.
  struct Level {
    int cell = 0;  // voxels per edge
    int gx = 0, gy = 0, gz = 0;
    std::vector<uint8_t> empty;
    size_t nonempty = 0;
  };
  std::vector<Level> coarse;
};
EmptySpaceMap classify_macrocells(const PreparedVolume& v, const BakedTables& t);

}  // namespace tauview
