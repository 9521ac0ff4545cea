// The transfer-function model: control points in data values, edited by the UI, read from and
// written to JSON. Baking it into kernel tables lives in tables.h.
//
// JSON: {"unit_distance": 1.0, "opacity": [[s, a], ...], "color": [[s, r, g, b], ...]}
// a is the opacity accumulated over unit_distance of constant material, in [0, 1). At each
// opacity point tau = -ln(1 - a) / unit_distance; tau and each colour channel interpolate
// linearly between points and are constant beyond the first and last point. The emitted colour
// density is c(s) * tau(s). Other keys are ignored.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tauview {

class Json;
struct Volume;

struct OpacityPoint {
  double s = 0, a = 0;
  bool operator==(const OpacityPoint&) const = default;
};
struct ColorPoint {
  double s = 0, r = 0, g = 0, b = 0;
  bool operator==(const ColorPoint&) const = default;
};

struct TransferFunction {
  double unit_distance = 1.0;
  std::vector<OpacityPoint> opacity;
  std::vector<ColorPoint> color;

  bool operator==(const TransferFunction&) const = default;

  // Extinction density at data value s (per world unit).
  double tau(double s) const;
  std::array<double, 3> rgb(double s) const;

  // Throws Error("<what>: ...") when a point is out of range, NaN, unsorted or duplicated, or
  // an array is empty.
  void validate(const std::string& what) const;
};

// tau <-> accumulated opacity over unit distance.
double tau_from_opacity(double a, double unit_distance);
double opacity_from_tau(double tau, double unit_distance);

// Throws Error naming `what` (usually the file) on malformed JSON or invalid points.
TransferFunction tf_from_json(const Json& j, const std::string& what);
TransferFunction parse_tf(const std::string& text, const std::string& what);
TransferFunction load_tf(const std::string& path);
Json tf_to_json(const TransferFunction& tf);
void save_tf(const TransferFunction& tf, const std::string& path);

// A transfer function that shows any volume recognisably: zero over the histogram's background
// class (Otsu's split, noise included), a ramp of opacity and a cool-to-warm colour map over the
// structure's values (docs/viewer.md, "The default transfer function").
// A built-in with a designed look (builtin_look.h) gets its own TF instead.
TransferFunction default_tf(const Volume& v);

// How default_tf() reads the histogram (kDefaultTfBins bins over the value range): Otsu's split
// into background and structure, the background being the larger class.
inline constexpr int kDefaultTfBins = 256;
struct DefaultTfSplit {
  double lo = 0, hi = 1;           // the value range the histogram spans
  double threshold = 0;            // data value at Otsu's split: background below (or above)
  bool bright_background = false;  // the larger class lies above the split
  double far = 0;                  // the structure's 99.9th percentile from the split
};
DefaultTfSplit default_tf_split(const Volume& v);
// Otsu's threshold of a histogram: the bin t that maximises the between-class variance of
// bins [0, t) and [t, n).
int otsu_split(const std::vector<uint64_t>& h);

// Reads a whole file; throws Error("<path>: cannot open ...") when it cannot, and Error when the
// path is not a regular file (a device or FIFO would never end) or holds more than
// kMaxTextFileBytes.
inline constexpr uint64_t kMaxTextFileBytes = uint64_t(64) << 20;
std::string read_text_file(const std::string& path);

}  // namespace tauview
