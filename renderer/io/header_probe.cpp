// [SECTION] Detection
// [SECTION] Header probes (NRRD, MetaImage, VTK, NIfTI)
// [SECTION] Size checks
#include "header_probe.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "../error.h"

namespace tauview {

namespace fs = std::filesystem;

const char* volume_kind_name(VolumeKind k) {
  switch (k) {
    case VolumeKind::raw: return "raw";
    case VolumeKind::dat: return "volvis dat";
    case VolumeKind::nrrd: return "NRRD";
    case VolumeKind::meta: return "MetaImage";
    case VolumeKind::nifti: return "NIfTI";
    case VolumeKind::vtk: return "VTK";
    case VolumeKind::dicom: return "DICOM";
  }
  return "?";
}

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

using FilePtr = std::unique_ptr<FILE, int (*)(FILE*)>;

FilePtr open_file(const std::string& path) {
  FilePtr f(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!f) throw Error(path + ": cannot open file: " + std::strerror(errno));
  return f;
}

std::string read_head(const std::string& path, size_t max_bytes) {
  FilePtr f = open_file(path);
  std::string head(max_bytes, '\0');
  size_t got = std::fread(head.data(), 1, max_bytes, f.get());
  head.resize(got);
  return head;
}

// The decompressed start of a gzip file (for .nii.gz).
std::string read_gz_head(const std::string& path, size_t max_bytes) {
  gzFile g = gzopen(path.c_str(), "rb");
  if (!g) throw Error(path + ": cannot open file");
  std::unique_ptr<gzFile_s, int (*)(gzFile)> guard(g, gzclose);
  std::string head(max_bytes, '\0');
  int got = gzread(g, head.data(), unsigned(max_bytes));
  if (got < 0) throw Error(path + ": corrupt gzip data");
  head.resize(size_t(got));
  return head;
}

bool parse_u64(const std::string& s, uint64_t& out) {
  if (s.empty() || !std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  errno = 0;
  char* end = nullptr;
  unsigned long long v = std::strtoull(s.c_str(), &end, 10);
  if (errno || *end) return false;
  out = v;
  return true;
}

}  // namespace

// [SECTION] Detection

VolumeKind detect_volume_kind(const std::string& path, bool have_raw_dims) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return VolumeKind::dicom;
  std::string p = lower(fs::path(path).filename().string());
  if (ends_with(p, ".nrrd") || ends_with(p, ".nhdr")) return VolumeKind::nrrd;
  if (ends_with(p, ".mha") || ends_with(p, ".mhd")) return VolumeKind::meta;
  if (ends_with(p, ".nii") || ends_with(p, ".nii.gz") || ends_with(p, ".hdr")) return VolumeKind::nifti;
  if (ends_with(p, ".vtk")) return VolumeKind::vtk;
  if (ends_with(p, ".dcm") || ends_with(p, ".ima")) return VolumeKind::dicom;
  if (ends_with(p, ".dat")) return VolumeKind::dat;
  if (ends_with(p, ".raw") || ends_with(p, ".raw.gz") || have_raw_dims) return VolumeKind::raw;
  // No telling extension: look at the content.
  std::string head;
  try {
    head = read_head(path, 512);
  } catch (const Error&) {
    return VolumeKind::raw;  // the raw reader reports the problem
  }
  if (head.rfind("NRRD000", 0) == 0) return VolumeKind::nrrd;
  if (head.rfind("ObjectType", 0) == 0 || head.rfind("NDims", 0) == 0) return VolumeKind::meta;
  if (head.rfind("# vtk DataFile", 0) == 0) return VolumeKind::vtk;
  if (head.size() >= 132 && head.compare(128, 4, "DICM") == 0) return VolumeKind::dicom;
  if (head.size() >= 348 && (head.compare(344, 4, std::string("n+1\0", 4)) == 0)) return VolumeKind::nifti;
  if (head.size() >= 8 && (head.compare(4, 4, std::string("n+2\0", 4)) == 0)) return VolumeKind::nifti;
  return VolumeKind::raw;
}

// [SECTION] Header probes (NRRD, MetaImage, VTK, NIfTI)

namespace {

// Splits `head` into lines; `end` receives the offset just past each line's newline.
template <class F>
void for_lines(std::string_view head, F&& f) {
  size_t pos = 0;
  while (pos < head.size()) {
    size_t nl = head.find('\n', pos);
    bool complete = nl != std::string_view::npos;
    size_t end = complete ? nl + 1 : head.size();
    std::string_view line = head.substr(pos, end - pos);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
    if (!f(line, end, complete)) return;
    pos = end;
  }
}

}  // namespace

DataLocation probe_nrrd(std::string_view head, const std::string& what) {
  if (head.substr(0, 7) != "NRRD000") throw Error(what + ": not a NRRD file (no NRRD000x magic)");
  DataLocation loc;
  bool header_end = false;
  uint64_t line_skip = 0;
  int64_t byte_skip = 0;
  bool first = true;
  for_lines(head, [&](std::string_view line, size_t end, bool complete) {
    if (first) {
      first = false;
      return true;
    }
    if (line.empty() && complete) {
      header_end = true;
      loc.offset = end;
      return false;
    }
    if (line[0] == '#') return true;
    size_t colon = line.find(": ");
    if (colon == std::string_view::npos) return true;  // key:=value pairs and oddities
    std::string key = lower(trim(line.substr(0, colon)));
    std::string value = trim(line.substr(colon + 2));
    if (key == "encoding") {
      std::string e = lower(value);
      loc.encoding_name = e;
      if (e == "raw") loc.encoding = DataEncoding::raw;
      else if (e == "gzip" || e == "gz") loc.encoding = DataEncoding::gzip;
      else if (e == "ascii" || e == "text" || e == "txt") loc.encoding = DataEncoding::ascii;
      else if (e == "hex") loc.encoding = DataEncoding::hex;
      else loc.encoding = DataEncoding::unsupported;
    } else if (key == "data file" || key == "datafile") {
      if (value.empty() || value.find(' ') != std::string::npos || value == "LIST")
        throw Error(what + ": multi-file detached NRRD data ('data file: " + value + "') is not supported");
      loc.file = value;
    } else if (key == "line skip" || key == "lineskip") {
      if (!parse_u64(value, line_skip) || line_skip > 1000000) throw Error(what + ": bad 'line skip: " + value + "'");
    } else if (key == "byte skip" || key == "byteskip") {
      if (value == "-1") byte_skip = -1;
      else {
        uint64_t b = 0;
        if (!parse_u64(value, b) || b > (uint64_t(1) << 50)) throw Error(what + ": bad 'byte skip: " + value + "'");
        byte_skip = int64_t(b);
      }
    }
    return true;
  });
  if (loc.file.empty() && !header_end) throw Error(what + ": NRRD header has no end (no blank line before the data)");
  if (!loc.file.empty()) loc.offset = 0;
  if (line_skip > 0) {
    // Line skip counts lines of the data file; only attached data can be scanned here.
    if (!loc.file.empty()) throw Error(what + ": 'line skip' with a detached data file is not supported");
    size_t pos = loc.offset;
    for (uint64_t i = 0; i < line_skip; ++i) {
      size_t nl = head.find('\n', pos);
      if (nl == std::string_view::npos) throw Error(what + ": 'line skip' runs past the end of the file");
      pos = nl + 1;
    }
    loc.offset = pos;
  }
  if (byte_skip == -1) {
    if (loc.encoding != DataEncoding::raw) throw Error(what + ": 'byte skip: -1' needs raw encoding");
    loc.at_end = true;
  } else {
    loc.offset += uint64_t(byte_skip);
  }
  return loc;
}

DataLocation probe_meta(std::string_view head, const std::string& what) {
  DataLocation loc;
  bool found = false;
  bool compressed = false;
  int64_t header_size = 0;
  for_lines(head, [&](std::string_view line, size_t end, bool) {
    size_t eq = line.find('=');
    if (eq == std::string_view::npos) return true;
    std::string key = trim(line.substr(0, eq));
    std::string value = trim(line.substr(eq + 1));
    if (key == "CompressedData") {
      compressed = lower(value) == "true";
    } else if (key == "HeaderSize") {
      if (value == "-1") header_size = -1;
      else {
        uint64_t b = 0;
        if (!parse_u64(value, b) || b > (uint64_t(1) << 50)) throw Error(what + ": bad HeaderSize '" + value + "'");
        header_size = int64_t(b);
      }
    } else if (key == "ElementDataFile") {
      found = true;
      if (value == "LOCAL" || value == "Local" || value == "local") {
        loc.offset = end;
      } else {
        if (value.empty() || value.rfind("LIST", 0) == 0 || value.find('%') != std::string::npos ||
            value.find(' ') != std::string::npos)
          throw Error(what + ": multi-file MetaImage data ('ElementDataFile = " + value + "') is not supported");
        loc.file = value;
      }
      return false;  // ElementDataFile is the last header field
    }
    return true;
  });
  if (!found) throw Error(what + ": MetaImage header has no ElementDataFile");
  // MetaIO inflates a zlib stream only (a gzip one reads as zeros without complaint).
  loc.encoding = compressed ? DataEncoding::zlib : DataEncoding::raw;
  loc.encoding_name = compressed ? "zlib" : "raw";
  if (header_size == -1) {
    if (compressed) throw Error(what + ": HeaderSize = -1 with compressed data is not supported");
    loc.at_end = true;
  } else {
    loc.offset += uint64_t(header_size);
  }
  return loc;
}

DataLocation probe_vtk(std::string_view head, const std::string& what) {
  if (head.substr(0, 14) != "# vtk DataFile") throw Error(what + ": not a VTK legacy file");
  DataLocation loc;
  int n = 0;
  bool scalars = false, done = false, have_format = false;
  for_lines(head, [&](std::string_view line, size_t end, bool) {
    ++n;
    if (n == 1 || n == 2) return true;  // version line, title
    std::string t = trim(line);
    if (t.empty()) return true;
    std::string word = lower(t.substr(0, t.find(' ')));
    if (!have_format) {
      have_format = true;
      if (word == "ascii") loc.encoding = DataEncoding::ascii, loc.encoding_name = "ascii";
      else if (word == "binary") loc.encoding = DataEncoding::raw, loc.encoding_name = "binary";
      else throw Error(what + ": VTK file says '" + t + "' where ASCII or BINARY belongs");
      return true;
    }
    if (word == "scalars" || word == "color_scalars" || word == "vectors") {
      scalars = true;
      loc.offset = end;
      return word == "scalars";  // only SCALARS may be followed by LOOKUP_TABLE
    }
    if (scalars) {
      if (word == "lookup_table") loc.offset = end;
      done = true;
      return false;
    }
    return true;
  });
  if (!scalars) throw Error(what + ": VTK file has no SCALARS section");
  (void)done;
  return loc;
}

namespace {
const char* nifti2_message() {
  return ": NIfTI-2 files (540-byte header) are not supported: ITK 5.2, which tauview reads NIfTI "
         "through, reads only NIfTI-1; save it as NIfTI-1 (or NRRD)";
}
}  // namespace

void refuse_nifti2(const std::string& path) {
  std::string head;
  try {
    head = ends_with(lower(path), ".gz") ? read_gz_head(path, 8) : read_head(path, 8);
  } catch (const Error&) {
    return;  // the reader reports unreadable files
  }
  if (head.size() < 8) return;
  int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, head.data(), 4);
  uint32_t u = uint32_t(sizeof_hdr);
  u = (u >> 24) | ((u >> 8) & 0xff00u) | ((u << 8) & 0xff0000u) | (u << 24);
  if ((sizeof_hdr == 540 || u == 540) && head.compare(4, 3, "n+2") == 0) throw Error(path + nifti2_message());
}

DataLocation probe_nifti(std::string_view head, bool gzipped, const std::string& what) {
  if (head.size() < 348) throw Error(what + ": truncated NIfTI header (" + std::to_string(head.size()) + " of 348 bytes)");
  int32_t sizeof_hdr;
  std::memcpy(&sizeof_hdr, head.data(), 4);
  bool swap = false;
  if (sizeof_hdr == 540) throw Error(what + nifti2_message());
  if (sizeof_hdr != 348) {
    uint32_t u = uint32_t(sizeof_hdr);
    u = (u >> 24) | ((u >> 8) & 0xff00u) | ((u << 8) & 0xff0000u) | (u << 24);
    if (u == 540) throw Error(what + nifti2_message());
    if (u != 348) throw Error(what + ": not a NIfTI-1 file (header size " + std::to_string(sizeof_hdr) + ")");
    swap = true;
  }
  uint32_t raw;
  std::memcpy(&raw, head.data() + 108, 4);
  if (swap) raw = (raw >> 24) | ((raw >> 8) & 0xff00u) | ((raw << 8) & 0xff0000u) | (raw << 24);
  float vox;
  std::memcpy(&vox, &raw, 4);
  if (!(vox >= 0 && vox < 1e12f)) throw Error(what + ": NIfTI vox_offset is not a valid offset");
  DataLocation loc;
  std::string magic(head.substr(344, 3));
  if (magic == "n+1") {
    if (gzipped) loc.encoding = DataEncoding::gzip, loc.encoding_name = "gzip", loc.decoded_skip = uint64_t(vox);
    else loc.offset = uint64_t(vox);
  } else if (magic == "ni1") {
    loc.file = "";  // the caller derives the .img name
    loc.offset = uint64_t(vox);
    loc.encoding_name = "pair";
  } else {
    throw Error(what + ": NIfTI magic is neither n+1 nor ni1");
  }
  return loc;
}

// [SECTION] Size checks

namespace {

[[noreturn]] void truncated(const std::string& file, uint64_t claimed, uint64_t holds, const char* unit,
                            const char* holder = "the file holds") {
  throw Error(file + ": truncated: the header claims " + std::to_string(claimed) + " " + unit + " of samples, " +
              holder + " " + std::to_string(holds));
}

// Decodes a gzip or zlib stream from `offset` until `needed` bytes came out (or the end).
uint64_t inflated_size(const std::string& file, uint64_t offset, uint64_t needed, bool zlib_only) {
  FilePtr f = open_file(file);
  if (std::fseek(f.get(), long(offset), SEEK_SET) != 0) throw Error(file + ": cannot seek to the data");
  z_stream zs{};
  if (inflateInit2(&zs, zlib_only ? 15 : 15 + 32) != Z_OK) throw Error(file + ": zlib initialisation failed");
  std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&zs, inflateEnd);
  std::vector<unsigned char> in(1 << 20), out(1 << 20);
  uint64_t total = 0;
  bool ended = false;
  while (total < needed) {
    if (zs.avail_in == 0) {
      size_t got = std::fread(in.data(), 1, in.size(), f.get());
      if (got == 0) break;
      zs.next_in = in.data();
      zs.avail_in = unsigned(got);
    }
    zs.next_out = out.data();
    zs.avail_out = unsigned(out.size());
    int rc = inflate(&zs, Z_NO_FLUSH);
    total += out.size() - zs.avail_out;
    if (rc == Z_STREAM_END) {
      ended = true;
      // gzip allows several members one after another.
      if (zs.avail_in >= 2 && zs.next_in[0] == 0x1f && zs.next_in[1] == 0x8b) {
        inflateReset(&zs);
        ended = false;
        continue;
      }
      break;
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR)
      throw Error(file + ": compressed data is corrupt (" + (zs.msg ? zs.msg : "zlib error") + ")");
  }
  (void)ended;
  return total;
}

// Decodes exactly `bytes` bytes of a zlib stream at `offset` into out.
void inflate_into(const std::string& file, uint64_t offset, unsigned char* out, uint64_t bytes) {
  FilePtr f = open_file(file);
  if (std::fseek(f.get(), long(offset), SEEK_SET) != 0) throw Error(file + ": cannot seek to the data");
  z_stream zs{};
  if (inflateInit2(&zs, 15) != Z_OK) throw Error(file + ": zlib initialisation failed");
  std::unique_ptr<z_stream, int (*)(z_stream*)> guard(&zs, inflateEnd);
  std::vector<unsigned char> in(1 << 20);
  uint64_t done = 0;
  while (done < bytes) {
    if (zs.avail_in == 0) {
      size_t got = std::fread(in.data(), 1, in.size(), f.get());
      if (got == 0) break;
      zs.next_in = in.data();
      zs.avail_in = unsigned(got);
    }
    zs.next_out = out + done;
    zs.avail_out = unsigned(std::min<uint64_t>(bytes - done, 1u << 30));
    unsigned before = zs.avail_out;
    int rc = inflate(&zs, Z_NO_FLUSH);
    done += before - zs.avail_out;
    if (rc == Z_STREAM_END) break;
    if (rc != Z_OK && rc != Z_BUF_ERROR)
      throw Error(file + ": compressed data is corrupt (" + (zs.msg ? zs.msg : "zlib error") + ")");
  }
  if (done < bytes) truncated(file, bytes, done, "bytes", "the compressed data holds");
}

uint64_t count_tokens(const std::string& file, uint64_t offset, uint64_t needed, bool hex) {
  FilePtr f = open_file(file);
  if (std::fseek(f.get(), long(offset), SEEK_SET) != 0) throw Error(file + ": cannot seek to the data");
  uint64_t n = 0;
  bool in_token = false;
  int c;
  while (n < needed && (c = std::fgetc(f.get())) != EOF) {
    if (hex) {
      if (std::isxdigit(c)) ++n;
      continue;
    }
    bool space = std::isspace(c) != 0;
    if (!space && !in_token) ++n;
    in_token = !space;
  }
  return n;
}

}  // namespace

bool read_compressed_meta(const std::string& path, void* out, uint64_t bytes) {
  DataLocation loc = probe_meta(read_head(path, 4u << 20), path);
  if (loc.encoding != DataEncoding::zlib) return false;
  std::string file = path;
  if (!loc.file.empty()) {
    fs::path p(loc.file), folder = fs::path(path).parent_path();
    file = (p.is_absolute() || folder.empty()) ? loc.file : (folder / p).string();
  }
  inflate_into(file, loc.offset, static_cast<unsigned char*>(out), bytes);
  return true;
}

void check_data_size(const std::string& path, VolumeKind kind, uint64_t bytes, uint64_t samples) {
  const uint64_t kHead = 4u << 20;
  DataLocation loc;
  std::string folder = fs::path(path).parent_path().string();
  auto resolve = [&](const std::string& name) {
    if (name.empty()) return path;
    fs::path p(name);
    return (p.is_absolute() || folder.empty()) ? name : (fs::path(folder) / p).string();
  };
  std::string lp = lower(path);
  switch (kind) {
    case VolumeKind::nrrd: loc = probe_nrrd(read_head(path, kHead), path); break;
    case VolumeKind::meta: loc = probe_meta(read_head(path, kHead), path); break;
    case VolumeKind::vtk: loc = probe_vtk(read_head(path, kHead), path); break;
    case VolumeKind::nifti: {
      bool gz = ends_with(lp, ".gz");
      std::string head = gz ? read_gz_head(path, 352) : read_head(path, 352);
      loc = probe_nifti(head, gz, path);
      if (loc.encoding_name == "pair") {
        // .hdr + .img (possibly .img.gz)
        std::string base = path.substr(0, path.size() - (gz ? 7 : 4));
        std::error_code ec;
        std::string img = base + ".img";
        if (!fs::exists(img, ec) && fs::exists(img + ".gz", ec)) {
          img += ".gz";
          loc.encoding = DataEncoding::gzip;
          loc.decoded_skip = loc.offset;
          loc.offset = 0;
        }
        if (!fs::exists(img, ec)) throw Error(path + ": the image file " + img + " is missing");
        loc.file = img;
      }
      break;
    }
    default: return;
  }
  const std::string file = resolve(loc.file);
  std::error_code ec;
  if (!fs::exists(file, ec)) throw Error(path + ": the data file " + file + " is missing");
  uint64_t size = fs::file_size(file, ec);
  if (ec) throw Error(file + ": cannot read file size");
  switch (loc.encoding) {
    case DataEncoding::raw: {
      uint64_t holds = loc.at_end ? size : (size > loc.offset ? size - loc.offset : 0);
      if (holds < bytes) truncated(file, bytes, holds, "bytes");
      break;
    }
    case DataEncoding::gzip:
    case DataEncoding::zlib: {
      uint64_t got = inflated_size(file, loc.offset, bytes + loc.decoded_skip, loc.encoding == DataEncoding::zlib);
      uint64_t holds = got > loc.decoded_skip ? got - loc.decoded_skip : 0;
      if (holds < bytes) truncated(file, bytes, holds, "bytes", "the compressed data holds");
      break;
    }
    case DataEncoding::ascii: {
      uint64_t got = count_tokens(file, loc.offset, samples, false);
      if (got < samples) truncated(file, samples, got, "values");
      break;
    }
    case DataEncoding::hex: {
      uint64_t got = count_tokens(file, loc.offset, 2 * bytes, true);
      if (got < 2 * bytes) truncated(file, 2 * bytes, got, "hex digits");
      break;
    }
    case DataEncoding::unsupported:
      throw Error(path + ": data encoding '" + loc.encoding_name + "' is not supported");
  }
}

}  // namespace tauview
