// Scalar volumes on a regular grid, as the renderer sees them.
//
// Convention (VTK/ParaView point data): samples sit at grid points; the box spans (N-1)*spacing
// per axis and is centred on the world origin. x varies fastest in memory.
//
// Storage is uint8 or uint16. Sources of other types (int16, float32) are mapped onto uint16 by
// an affine map recorded in value_scale/value_offset, so data values stay exact for int16 and
// are quantised to 1/65535 of the range for float32.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vec3.h"

namespace tauview {

enum class SampleType { u8, u16, i16, f32 };

const char* sample_type_name(SampleType t);
// Throws Error for an unknown name.
SampleType parse_sample_type(const std::string& name);
int sample_type_bytes(SampleType t);

struct Volume {
  std::array<int, 3> dims{0, 0, 0};
  Vec3 spacing{1, 1, 1};
  SampleType source_type = SampleType::u8;  // type in the file (for `info`)
  bool is16 = false;                        // storage: data16 if true, else data8
  std::vector<uint8_t> data8;
  std::vector<uint16_t> data16;
  // data value = stored * value_scale + value_offset
  double value_scale = 1.0;
  double value_offset = 0.0;
  std::string name;

  size_t voxel_count() const { return size_t(dims[0]) * size_t(dims[1]) * size_t(dims[2]); }
  size_t index(int x, int y, int z) const {
    return (size_t(z) * size_t(dims[1]) + size_t(y)) * size_t(dims[0]) + size_t(x);
  }
  uint32_t stored(size_t i) const { return is16 ? data16[i] : data8[i]; }
  double value(size_t i) const { return stored(i) * value_scale + value_offset; }
  // Box extent in world units: (N-1) * spacing per axis.
  Vec3 extent() const {
    return {(dims[0] - 1) * spacing.x, (dims[1] - 1) * spacing.y, (dims[2] - 1) * spacing.z};
  }
  double bounding_radius() const { return 0.5 * length(extent()); }
  // Largest value the storage can hold (255 or 65535).
  uint32_t stored_max() const { return is16 ? 65535u : 255u; }
};

// Range of data values actually present.
struct ValueRange {
  double min = 0, max = 0;
};
ValueRange value_range(const Volume& v);

// Histogram of data values over [range.min, range.max] in `bins` equal bins.
std::vector<uint64_t> histogram(const Volume& v, ValueRange range, int bins);

// Checks dims >= 2, spacing > 0 and finite, storage size matches. Throws Error naming `what`.
void validate(const Volume& v, const std::string& what);

// Built-in generated volumes, selected on the command line as builtin:NAME.
// Throws Error for an unknown name (the message lists the known ones).
Volume make_builtin(const std::string& name);
std::vector<std::string> builtin_names();
// The volume the viewer opens when none is given: the knot phantom, which has its own look
// (builtin_look.h: a bone-and-skin TF, shading on).
inline const char* kDefaultBuiltin = "knot";
// builtin:knot's grid (kKnotSize^3 uint8).
inline constexpr int kKnotSize = 128;

// Test helpers that also serve as built-ins: a constant volume and a linear ramp along x.
// An n^3 uint8 volume of f(x, y, z) at the grid points mapped onto [-1, 1]^3, clamped to
// [0, 1] and scaled to 0..255 (the analytic built-ins, the bench's generated large scene).
Volume sample_unit_cube(int n, const std::function<double(double, double, double)>& f);
Volume make_constant(std::array<int, 3> dims, uint8_t value);
Volume make_ramp_x(std::array<int, 3> dims, double v0, double v1, bool is16 = false);

}  // namespace tauview
