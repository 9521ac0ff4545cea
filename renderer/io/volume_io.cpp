// [SECTION] Sizes and limits
// [SECTION] Sample conversion
// [SECTION] Raw reader
// [SECTION] Reorientation
// [SECTION] Dispatch
#include "volume_io.h"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <regex>
#include <vector>

#include "../error.h"
#include "dat_reader.h"
#include "header_probe.h"
#include "itk_reader.h"

namespace tauview {

// [SECTION] Sizes and limits

uint64_t max_volume_bytes() {
  long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  uint64_t phys = (pages > 0 && page > 0) ? uint64_t(pages) * uint64_t(page) : (uint64_t(8) << 30);
  return std::min<uint64_t>(phys / 2, uint64_t(16) << 30);
}

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string human_bytes(uint64_t b) {
  char buf[64];
  if (b >= (uint64_t(1) << 30)) std::snprintf(buf, sizeof buf, "%.1f GiB", double(b) / double(uint64_t(1) << 30));
  else if (b >= (uint64_t(1) << 20)) std::snprintf(buf, sizeof buf, "%.1f MiB", double(b) / double(1 << 20));
  else std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(b));
  return buf;
}

std::string dims_text(const std::array<int64_t, 3>& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

}  // namespace

uint64_t checked_volume_bytes(const std::array<int64_t, 3>& d, int bytes_per_sample, const std::string& what) {
  for (int a = 0; a < 3; ++a) {
    if (d[size_t(a)] < 2)
      throw Error(what + ": dimension " + std::to_string(d[size_t(a)]) + " is too small (each must be at least 2)");
    if (d[size_t(a)] > (int64_t(1) << 20))
      throw Error(what + ": dimension " + std::to_string(d[size_t(a)]) + " is absurdly large");
  }
  unsigned __int128 n = (unsigned __int128)d[0] * (unsigned __int128)d[1] * (unsigned __int128)d[2] *
                        (unsigned __int128)bytes_per_sample;
  uint64_t limit = max_volume_bytes();
  // The storage is at most 2 bytes a voxel whatever the file holds; count the larger of the two.
  unsigned __int128 stored = (unsigned __int128)d[0] * (unsigned __int128)d[1] * (unsigned __int128)d[2] * 2u;
  if (n > limit || stored > limit)
    throw Error(what + ": " + dims_text(d) + " with " + std::to_string(bytes_per_sample) +
                "-byte samples needs more memory than tauview allows (" + human_bytes(limit) + ")");
  // A voxel count beyond int range would overflow Volume::dims arithmetic elsewhere.
  if (d[0] * d[1] > (int64_t(1) << 40)) throw Error(what + ": " + dims_text(d) + " is too large");
  return uint64_t(n);
}

// [SECTION] Sample conversion

const char* file_type_name(FileType t) {
  switch (t) {
    case FileType::u8: return "uint8";
    case FileType::i8: return "int8";
    case FileType::u16: return "uint16";
    case FileType::i16: return "int16";
    case FileType::u32: return "uint32";
    case FileType::i32: return "int32";
    case FileType::u64: return "uint64";
    case FileType::i64: return "int64";
    case FileType::f32: return "float32";
    case FileType::f64: return "float64";
  }
  return "?";
}

int file_type_bytes(FileType t) {
  switch (t) {
    case FileType::u8:
    case FileType::i8: return 1;
    case FileType::u16:
    case FileType::i16: return 2;
    case FileType::u32:
    case FileType::i32:
    case FileType::f32: return 4;
    case FileType::u64:
    case FileType::i64:
    case FileType::f64: return 8;
  }
  return 1;
}

namespace {

[[noreturn]] void throw_bad_sample(size_t i, std::array<int, 3> dims, double value, const std::string& what) {
  size_t x = i % size_t(dims[0]), y = (i / size_t(dims[0])) % size_t(dims[1]),
         z = i / (size_t(dims[0]) * size_t(dims[1]));
  throw Error(what + ": sample at (" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) +
              ") is " + (std::isnan(value) ? "NaN" : "infinite"));
}

// Floating-point samples: the finite range [lo, hi] maps onto 0..65535.
template <class T>
void quantise_float(const T* s, Volume& v, const std::string& what) {
  size_t n = v.voxel_count();
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (size_t i = 0; i < n; ++i) {
    double x = double(s[i]);
    if (!std::isfinite(x)) throw_bad_sample(i, v.dims, x, what);
    lo = std::min(lo, x), hi = std::max(hi, x);
  }
  double range = hi - lo;
  if (!std::isfinite(range)) throw Error(what + ": the value range is too wide to represent");
  v.is16 = true;
  v.data16.resize(n);
  double scale = range > 0 ? 65535.0 / range : 0.0;
  for (size_t i = 0; i < n; ++i) v.data16[i] = uint16_t(std::lround((double(s[i]) - lo) * scale));
  v.value_scale = range > 0 ? range / 65535.0 : 1.0;
  v.value_offset = lo;
}

// Integer samples: exact when the values span at most 65536 values, else quantised.
template <class T>
void convert_integer(const T* s, Volume& v) {
  size_t n = v.voxel_count();
  auto [a, b] = std::minmax_element(s, s + n);
  const double lo = double(*a), hi = double(*b);
  v.is16 = true;
  v.data16.resize(n);
  if (hi - lo <= 65535.0) {
    const T base = *a;
    for (size_t i = 0; i < n; ++i) v.data16[i] = uint16_t(s[i] - base);
    v.value_scale = 1.0;
    v.value_offset = lo;
  } else {
    double scale = 65535.0 / (hi - lo);
    for (size_t i = 0; i < n; ++i) v.data16[i] = uint16_t(std::lround((double(s[i]) - lo) * scale));
    v.value_scale = (hi - lo) / 65535.0;
    v.value_offset = lo;
  }
}

}  // namespace

Volume volume_from_samples(const void* data, SampleType type, std::array<int, 3> dims, Vec3 spacing,
                           const std::string& what) {
  Volume v;
  v.dims = dims;
  v.spacing = spacing;
  v.source_type = type;
  size_t n = v.voxel_count();
  switch (type) {
    case SampleType::u8:
      v.data8.assign(static_cast<const uint8_t*>(data), static_cast<const uint8_t*>(data) + n);
      break;
    case SampleType::u16:
      v.is16 = true;
      v.data16.resize(n);
      std::memcpy(v.data16.data(), data, n * 2);
      break;
    case SampleType::i16: {
      v.is16 = true;
      v.data16.resize(n);
      const auto* s = static_cast<const int16_t*>(data);
      for (size_t i = 0; i < n; ++i) v.data16[i] = uint16_t(int32_t(s[i]) + 32768);
      v.value_offset = -32768;
      break;
    }
    case SampleType::f32:
      quantise_float(static_cast<const float*>(data), v, what);
      break;
  }
  validate(v, what);
  return v;
}

Volume volume_from_file_samples(const void* data, FileType type, std::array<int, 3> dims, Vec3 spacing,
                                const std::string& what) {
  switch (type) {
    case FileType::u8: return volume_from_samples(data, SampleType::u8, dims, spacing, what);
    case FileType::u16: return volume_from_samples(data, SampleType::u16, dims, spacing, what);
    case FileType::i16: return volume_from_samples(data, SampleType::i16, dims, spacing, what);
    case FileType::f32: return volume_from_samples(data, SampleType::f32, dims, spacing, what);
    default: break;
  }
  Volume v;
  v.dims = dims;
  v.spacing = spacing;
  switch (type) {
    case FileType::i8: convert_integer(static_cast<const int8_t*>(data), v), v.source_type = SampleType::i16; break;
    case FileType::u32: convert_integer(static_cast<const uint32_t*>(data), v), v.source_type = SampleType::u16; break;
    case FileType::i32: convert_integer(static_cast<const int32_t*>(data), v), v.source_type = SampleType::i16; break;
    case FileType::u64: convert_integer(static_cast<const uint64_t*>(data), v), v.source_type = SampleType::u16; break;
    case FileType::i64: convert_integer(static_cast<const int64_t*>(data), v), v.source_type = SampleType::i16; break;
    case FileType::f64: quantise_float(static_cast<const double*>(data), v, what), v.source_type = SampleType::f32; break;
    default: break;
  }
  // Integers that were quantised are no longer exact: call them float for the TF defaults.
  if (v.value_scale != 1.0) v.source_type = SampleType::f32;
  validate(v, what);
  return v;
}

// [SECTION] Raw reader

namespace {

// Swaps bytes in place if needed and converts; `bytes` holds exactly the expected size.
// Decodes samples the caller owns (byte-swapped in place).
Volume decode_owned(uint8_t* bytes, size_t size, const RawOptions& opts, const std::string& what) {
  const auto& d = *opts.dims;
  int bpv = sample_type_bytes(opts.type);
  if (opts.big_endian && bpv > 1)
    for (size_t i = 0; i + size_t(bpv) <= size; i += size_t(bpv)) std::reverse(bytes + i, bytes + i + bpv);
  Vec3 spacing = opts.spacing.value_or(Vec3{1, 1, 1});
  return volume_from_samples(bytes, opts.type, {int(d[0]), int(d[1]), int(d[2])}, spacing, what);
}

}  // namespace

Volume decode_raw(const uint8_t* bytes, size_t size, const RawOptions& opts, const std::string& what) {
  if (!opts.dims) throw Error(what + ": a raw volume needs --dims X,Y,Z (and --type), or a name like NAME_64x64x64_uint8.raw");
  const auto& d = *opts.dims;
  const uint64_t expected = checked_volume_bytes(d, sample_type_bytes(opts.type), what);
  if (uint64_t(size) != expected)
    throw Error(what + ": size mismatch: " + dims_text(d) + " " + sample_type_name(opts.type) + " expects " +
                std::to_string(expected) + " bytes, the data has " + std::to_string(size));
  // A copy, so that 2- and 4-byte samples are aligned whatever the caller passes.
  std::vector<uint8_t> owned(bytes, bytes + size);
  return decode_owned(owned.data(), owned.size(), opts, what);
}

Volume read_raw(const std::string& path, const RawOptions& opts, const Progress& progress) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory, not a raw volume");
  // A device or FIFO would block or never end (gzopen on a FIFO waits for a writer).
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": not a regular file");
  if (!opts.dims) throw Error(path + ": a raw volume needs --dims X,Y,Z (and --type), or a name like NAME_64x64x64_uint8.raw");
  const auto& d = *opts.dims;
  const uint64_t expected = checked_volume_bytes(d, sample_type_bytes(opts.type), path);
  const bool gz = ends_with(path, ".gz");
  // Not value-initialised: zero-filling a large buffer (and faulting in its pages) before the
  // read overwrites it took most of a second for 256 MB, with the progress bar standing at 0.
  std::unique_ptr<uint8_t[]> bytes;
  if (!gz) {
    uint64_t actual = fs::file_size(path, ec);
    if (ec) throw Error(path + ": cannot read file size");
    if (actual != expected)
      throw Error(path + ": size mismatch: " + dims_text(d) + " " + sample_type_name(opts.type) + " expects " +
                  std::to_string(expected) + " bytes, the file has " + std::to_string(actual));
    bytes.reset(new uint8_t[expected]);
    std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), std::fclose);
    if (!f) throw Error(path + ": cannot open file: " + std::strerror(errno));
    const uint64_t chunk = uint64_t(8) << 20;
    for (uint64_t off = 0; off < expected;) {
      size_t want = size_t(std::min(chunk, expected - off));
      size_t got = std::fread(bytes.get() + off, 1, want, f.get());
      if (got != want) throw Error(path + ": read error after " + std::to_string(off + got) + " bytes");
      off += got;
      if (progress) progress(double(off) / double(expected));
    }
  } else {
    gzFile f = gzopen(path.c_str(), "rb");
    if (!f) throw Error(path + ": cannot open file");
    std::unique_ptr<gzFile_s, int (*)(gzFile)> guard(f, gzclose);
    gzbuffer(f, 1 << 20);
    bytes.reset(new uint8_t[expected]);
    const uint64_t chunk = uint64_t(8) << 20;
    uint64_t off = 0;
    while (off < expected) {
      unsigned want = unsigned(std::min(chunk, expected - off));
      int got = gzread(f, bytes.get() + off, want);
      if (got < 0) {
        int err = 0;
        throw Error(path + ": corrupt gzip data (" + gzerror(f, &err) + ")");
      }
      if (got == 0) break;
      off += uint64_t(got);
      if (progress) progress(double(off) / double(expected));
    }
    if (off < expected)
      throw Error(path + ": truncated: " + dims_text(d) + " " + sample_type_name(opts.type) + " expects " +
                  std::to_string(expected) + " bytes, the gzip stream holds " + std::to_string(off));
    uint8_t extra;
    int more = gzread(f, &extra, 1);
    if (more > 0)
      throw Error(path + ": size mismatch: the gzip stream holds more than the " + std::to_string(expected) +
                  " bytes " + dims_text(d) + " " + sample_type_name(opts.type) + " expects");
    if (more < 0) {
      int err = 0;
      throw Error(path + ": corrupt gzip data (" + gzerror(f, &err) + ")");
    }
  }
  // Every byte was read: both branches throw before a short buffer gets here.
  Volume v = decode_owned(bytes.get(), size_t(expected), opts, path);
  v.name = fs::path(path).filename().string();
  return v;
}

// [SECTION] Reorientation

void reorient_to_physical(Volume& v, const std::array<double, 9>& dir, VolumeMeta& meta) {
  // Column k of dir is the physical direction of index axis k; find its dominant physical axis.
  std::array<int, 3> axis{};
  std::array<bool, 3> flip{};
  std::array<bool, 3> used{};
  for (int k = 0; k < 3; ++k) {
    int best = 0;
    for (int r = 1; r < 3; ++r)
      if (std::abs(dir[size_t(3 * r + k)]) > std::abs(dir[size_t(3 * best + k)])) best = r;
    double off = 0;
    for (int r = 0; r < 3; ++r)
      if (r != best) off = std::max(off, std::abs(dir[size_t(3 * r + k)]));
    if (off > 1e-3 || std::abs(std::abs(dir[size_t(3 * best + k)]) - 1.0) > 1e-3 || used[size_t(best)]) {
      meta.reorientation = "oblique: rendered in index space";
      return;
    }
    used[size_t(best)] = true;
    axis[size_t(k)] = best;
    flip[size_t(k)] = dir[size_t(3 * best + k)] < 0;
  }
  bool permuted = axis[0] != 0 || axis[1] != 1 || axis[2] != 2;
  if (!permuted && !flip[0] && !flip[1] && !flip[2]) {
    meta.reorientation = "identity";
    return;
  }
  std::string what;
  if (permuted) {
    const char* names = "xyz";
    what = "axes reordered (file x,y,z -> ";
    for (int k = 0; k < 3; ++k) what += std::string(1, names[axis[size_t(k)]]) + (k < 2 ? "," : ")");
  }
  for (int k = 0; k < 3; ++k)
    if (flip[size_t(k)]) what += std::string(what.empty() ? "" : ", ") + "flipped " + "xyz"[k];
  meta.reorientation = what;

  std::array<int, 3> od = v.dims, nd{};
  Vec3 ns;
  for (int k = 0; k < 3; ++k) nd[size_t(axis[size_t(k)])] = od[size_t(k)], ns[axis[size_t(k)]] = v.spacing[k];
  // Strides in the new volume of a step along each old axis, and where old (0,0,0) lands.
  std::array<int64_t, 3> nstride{1, int64_t(nd[0]), int64_t(nd[0]) * nd[1]};
  std::array<int64_t, 3> step{};
  int64_t start = 0;
  for (int k = 0; k < 3; ++k) {
    int64_t s = nstride[size_t(axis[size_t(k)])];
    step[size_t(k)] = flip[size_t(k)] ? -s : s;
    if (flip[size_t(k)]) start += s * (od[size_t(k)] - 1);
  }
  auto remap = [&](auto& data) {
    std::remove_reference_t<decltype(data)> out(data.size());
    size_t i = 0;
    for (int z = 0; z < od[2]; ++z)
      for (int y = 0; y < od[1]; ++y) {
        int64_t base = start + z * step[2] + y * step[1];
        for (int x = 0; x < od[0]; ++x) out[size_t(base + x * step[0])] = data[i++];
      }
    data.swap(out);
  };
  if (v.is16) remap(v.data16);
  else remap(v.data8);
  v.dims = nd;
  v.spacing = ns;
}

// [SECTION] Dispatch

bool raw_options_from_name(const std::string& path, RawOptions& opts) {
  if (opts.dims || path.rfind("builtin:", 0) == 0) return false;
  static const std::regex re(R"((\d{1,9})x(\d{1,9})x(\d{1,9})_(uint8|uint16|int16|float32)\.raw(\.gz)?$)");
  std::smatch m;
  const std::string name = std::filesystem::path(path).filename().string();
  if (!std::regex_search(name, m, re)) return false;
  opts.dims = std::array<int64_t, 3>{std::stoll(m[1]), std::stoll(m[2]), std::stoll(m[3])};
  opts.type = parse_sample_type(m[4]);
  return true;
}

Volume load_volume(const std::string& spec, const RawOptions& given, const Progress& progress, VolumeMeta* meta) {
  RawOptions opts = given;
  raw_options_from_name(spec, opts);
  VolumeMeta local;
  VolumeMeta& m = meta ? *meta : local;
  m = VolumeMeta{};
  if (spec.rfind("builtin:", 0) == 0) {
    Volume v = make_builtin(spec.substr(8));
    if (opts.spacing) v.spacing = *opts.spacing;
    validate(v, spec);
    m.format = "builtin";
    m.file_type = sample_type_name(v.source_type);
    return v;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  if (spec.empty()) throw Error("empty volume path");
  if (!fs::exists(spec, ec)) throw Error(spec + ": no such file or folder");
  VolumeKind kind = detect_volume_kind(spec, opts.dims.has_value());
  Volume v;
  switch (kind) {
    case VolumeKind::raw:
      v = read_raw(spec, opts, progress);
      m.format = ends_with(spec, ".gz") ? "gzip raw" : "raw";
      m.file_type = sample_type_name(opts.type);
      break;
    case VolumeKind::dat:
      v = read_dat(spec, progress, &m);
      break;
    default:
      if (kind == VolumeKind::nifti) refuse_nifti2(spec);  // before ITK, which calls it "not NIfTI"
      v = read_itk(spec, kind, progress, m);
      break;
  }
  if (opts.spacing) v.spacing = *opts.spacing;
  validate(v, spec);
  if (v.name.empty()) v.name = fs::path(spec).filename().string();
  if (v.name.empty()) v.name = fs::path(spec).parent_path().filename().string();
  return v;
}

}  // namespace tauview
