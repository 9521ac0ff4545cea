// The one translation unit that includes ITK (compile time on 2 cores).
// [SECTION] Quiet ITK
// [SECTION] Header to Volume
// [SECTION] Single files
// [SECTION] DICOM series
#include "itk_reader.h"

#include "../error.h"

#if TAUVIEW_HAVE_ITK

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <vector>

#include <gdcmTrace.h>
#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#include <itkOutputWindow.h>
#include <nifti1_io.h>
#include <itkVTKImageIO.h>

namespace tauview {

bool itk_available() { return true; }

namespace {

namespace fs = std::filesystem;

// [SECTION] Quiet ITK

// ITK and the libraries under it print their own diagnostics; our contract is one line, and
// fd 2 belongs to the whole process (the viewer's other threads report there), so nothing here
// redirects it. Each library's own switch instead:
//  - ITK (itkWarningMacro, itk::OutputWindow): a silent output window and warnings off;
//  - GDCM: gdcm::Trace's debug, warning and error output off;
//  - niftilib: debug level 0 (its messages are fprintf(stderr) guarded by that level);
//  - MetaIO writes to std::cerr, which no other tauview code uses: while ITK reads, std::cerr's
//    buffer is a string that is dropped (CaptureCerr; reads are serialised by g_itk_mutex);
//  - teem (NrrdIO) collects its errors in biff, which ITK turns into the exception we report.
std::mutex g_itk_mutex;

class SilentOutputWindow : public itk::OutputWindow {
 public:
  using Self = SilentOutputWindow;
  using Superclass = itk::OutputWindow;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  void DisplayText(const char*) override {}

 protected:
  SilentOutputWindow() = default;
};

class CaptureCerr {
 public:
  CaptureCerr() : saved_(std::cerr.rdbuf(text_.rdbuf())) {}
  ~CaptureCerr() { std::cerr.rdbuf(saved_); }
  CaptureCerr(const CaptureCerr&) = delete;
  CaptureCerr& operator=(const CaptureCerr&) = delete;

 private:
  std::ostringstream text_;
  std::streambuf* saved_;
};

void quiet_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    itk::OutputWindow::SetInstance(SilentOutputWindow::New());
    itk::Object::GlobalWarningDisplayOff();
    gdcm::Trace::DebugOff();
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
    nifti_set_debug_level(0);
  });
}

// ITK's exception text spans lines, starts with its class and address, repeats the path and (for
// teem) nests the real cause in the last line. Keep that cause, on one line.
std::string one_line(const char* text, const std::string& path) {
  std::string all = text ? text : "";
  std::vector<std::string> lines;
  size_t pos = 0;
  while (pos <= all.size()) {
    size_t nl = all.find('\n', pos);
    std::string l = all.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    while (!l.empty() && std::isspace(static_cast<unsigned char>(l.back()))) l.pop_back();
    size_t a = 0;
    while (a < l.size() && std::isspace(static_cast<unsigned char>(l[a]))) ++a;
    if (a < l.size()) lines.push_back(l.substr(a));
    if (nl == std::string::npos) break;
    pos = nl + 1;
  }
  std::string out = lines.empty() ? "" : lines.back();
  if (out.rfind("itk::ERROR: ", 0) == 0) {
    size_t c = out.find("): ");
    if (c != std::string::npos) out = out.substr(c + 3);
  }
  if (out.rfind("[nrrd] ", 0) == 0) out = out.substr(7);
  // "function: message" from teem and ITK: the function name helps nobody.
  size_t colon = out.find(": ");
  if (colon != std::string::npos && colon < 48 && out.substr(0, colon).find(' ') == std::string::npos)
    out = out.substr(colon + 2);
  for (size_t at; !path.empty() && (at = out.find(path)) != std::string::npos;) out.replace(at, path.size(), "the file");
  if (out.size() > 200) out = out.substr(0, 197) + "...";
  return out.empty() ? "ITK could not read it" : out;
}

// [SECTION] Header to Volume

bool file_type_of(itk::IOComponentEnum c, FileType& t) {
  using C = itk::IOComponentEnum;
  switch (c) {
    case C::UCHAR: t = FileType::u8; return true;
    case C::CHAR: t = FileType::i8; return true;
    case C::USHORT: t = FileType::u16; return true;
    case C::SHORT: t = FileType::i16; return true;
    case C::UINT: t = FileType::u32; return true;
    case C::INT: t = FileType::i32; return true;
    case C::ULONG:
    case C::ULONGLONG: t = sizeof(unsigned long) == 8 || c == C::ULONGLONG ? FileType::u64 : FileType::u32; return true;
    case C::LONG:
    case C::LONGLONG: t = sizeof(long) == 8 || c == C::LONGLONG ? FileType::i64 : FileType::i32; return true;
    case C::FLOAT: t = FileType::f32; return true;
    case C::DOUBLE: t = FileType::f64; return true;
    default: return false;
  }
}

struct Header {
  std::array<int64_t, 3> dims{1, 1, 1};
  Vec3 spacing{1, 1, 1};
  Vec3 origin{0, 0, 0};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  FileType type = FileType::u8;
  unsigned ndims = 3;
};

// Reads the header-only fields ITK found and rejects what tauview cannot show.
Header header_of(itk::ImageIOBase& io, const std::string& what, bool allow_2d) {
  Header h;
  unsigned nd = io.GetNumberOfDimensions();
  h.ndims = nd;
  if (nd < 2 || (nd < 3 && !allow_2d)) throw Error(what + ": a " + std::to_string(nd) + "-D image is not a volume");
  for (unsigned i = 3; i < nd; ++i)
    if (io.GetDimensions(i) != 1)
      throw Error(what + ": a " + std::to_string(nd) + "-D image (size " + std::to_string(io.GetDimensions(i)) +
                  " along axis " + std::to_string(i) + ") is not a volume; tauview reads 3-D scalar volumes");
  if (io.GetNumberOfComponents() != 1)
    throw Error(what + ": " + std::to_string(io.GetNumberOfComponents()) +
                " components per voxel; tauview reads scalar volumes");
  if (!file_type_of(io.GetComponentType(), h.type))
    throw Error(what + ": unsupported sample type " +
                itk::ImageIOBase::GetComponentTypeAsString(io.GetComponentType()));
  for (unsigned i = 0; i < std::min(nd, 3u); ++i) {
    h.dims[i] = int64_t(io.GetDimensions(i));
    h.spacing[int(i)] = io.GetSpacing(i);
    h.origin[int(i)] = io.GetOrigin(i);
    std::vector<double> d = io.GetDirection(i);
    for (unsigned r = 0; r < 3; ++r) h.direction[3 * r + i] = r < d.size() ? d[r] : (r == i ? 1.0 : 0.0);
  }
  if (nd == 2) {
    for (unsigned r = 0; r < 3; ++r) h.direction[3 * r + 2] = r == 2 ? 1.0 : 0.0;
  }
  for (int a = 0; a < int(std::min(nd, 3u)); ++a)
    if (!(h.spacing[a] > 0) || !std::isfinite(h.spacing[a]))
      throw Error(what + ": spacing " + std::to_string(h.spacing[a]) + " along axis " + std::to_string(a) +
                  " (must be positive)");
  return h;
}

void read_region(itk::ImageIOBase& io, const Header& h, void* buffer) {
  itk::ImageIORegion region(h.ndims);
  for (unsigned i = 0; i < h.ndims; ++i) {
    region.SetIndex(i, 0);
    region.SetSize(i, i < 3 ? size_t(h.dims[i]) : 1);
  }
  io.SetIORegion(region);
  io.Read(buffer);
}

// [SECTION] Single files

itk::ImageIOBase::Pointer make_io(VolumeKind kind) {
  switch (kind) {
    case VolumeKind::nrrd: return itk::NrrdImageIO::New().GetPointer();
    case VolumeKind::meta: return itk::MetaImageIO::New().GetPointer();
    case VolumeKind::nifti: return itk::NiftiImageIO::New().GetPointer();
    case VolumeKind::vtk: return itk::VTKImageIO::New().GetPointer();
    default: return nullptr;
  }
}

Volume read_file(const std::string& path, VolumeKind kind, const Progress& progress, VolumeMeta& meta) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": not a regular file");
  auto io = make_io(kind);
  Header h;
  {
    // CanReadFile looks at the extension too: ask it only when the extension names the format
    // (files recognised by content go straight to ReadImageInformation).
    if (kind == detect_volume_kind(path, true) && !io->CanReadFile(path.c_str()))
      throw Error(path + ": not a readable " + std::string(volume_kind_name(kind)) + " file");
    io->SetFileName(path);
    try {
      io->ReadImageInformation();
    } catch (const itk::ExceptionObject& e) {
      throw Error(path + ": " + one_line(e.GetDescription(), path));
    }
  }
  h = header_of(*io, path, false);
  meta.file_type = file_type_name(h.type);
  meta.direction = h.direction;
  meta.origin = h.origin;
  const int bps = file_type_bytes(h.type);
  const uint64_t bytes = checked_volume_bytes(h.dims, bps, path);
  check_data_size(path, kind, bytes, bytes / uint64_t(bps));
  if (progress) progress(0.0);
  // 8-byte elements keep every sample type aligned.
  std::vector<uint64_t> buffer((bytes + 7) / 8);
  if (kind == VolumeKind::meta && read_compressed_meta(path, buffer.data(), bytes)) {
    if (io->GetByteOrder() == itk::IOByteOrderEnum::BigEndian && bps > 1) {
      auto* b = reinterpret_cast<unsigned char*>(buffer.data());
      for (uint64_t i = 0; i + uint64_t(bps) <= bytes; i += uint64_t(bps)) std::reverse(b + i, b + i + bps);
    }
  } else if ((kind == VolumeKind::meta || kind == VolumeKind::vtk) && h.ndims == 3 && io->CanStreamRead()) {
    // Slabs of slices, so that a large file shows its progress (and the viewer's bar moves).
    io->SetUseStreamedReading(true);
    const int64_t nz = h.dims[2], slab = std::max<int64_t>(1, (nz + 15) / 16);
    const uint64_t slice = uint64_t(h.dims[0]) * uint64_t(h.dims[1]) * uint64_t(bps);
    auto* out = reinterpret_cast<unsigned char*>(buffer.data());
    for (int64_t z0 = 0; z0 < nz; z0 += slab) {
      itk::ImageIORegion region(3);
      for (unsigned i = 0; i < 3; ++i) region.SetSize(i, size_t(h.dims[i]));
      region.SetIndex(2, z0);
      region.SetSize(2, size_t(std::min(slab, nz - z0)));
      {
            try {
          io->SetIORegion(region);
          io->Read(out + uint64_t(z0) * slice);
        } catch (const itk::ExceptionObject& e) {
          throw Error(path + ": " + one_line(e.GetDescription(), path));
        }
      }
      if (progress) progress(double(std::min(z0 + slab, nz)) / double(nz));
    }
  } else {
    try {
      read_region(*io, h, buffer.data());
    } catch (const itk::ExceptionObject& e) {
      throw Error(path + ": " + one_line(e.GetDescription(), path));
    }
  }
  if (progress) progress(1.0);
  Volume v = volume_from_file_samples(buffer.data(), h.type, {int(h.dims[0]), int(h.dims[1]), int(h.dims[2])},
                                      h.spacing, path);
  reorient_to_physical(v, h.direction, meta);
  return v;
}

// [SECTION] DICOM series

// The first (7FE0,0010) Pixel Data element of a DICOM file: its declared length must fit in the
// file. Encapsulated (compressed) pixel data has an undefined length and is left to GDCM.
void check_pixel_data_fits(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string tag("\xE0\x7F\x10\x00", 4);
  for (size_t at = bytes.find(tag, 128); at != std::string::npos; at = bytes.find(tag, at + 1)) {
    if (at + 8 > bytes.size()) break;
    std::string vr = bytes.substr(at + 4, 2);
    size_t header = 8;
    uint32_t len;
    if (vr == "OW" || vr == "OB" || vr == "OD" || vr == "OF" || vr == "UN") {
      if (at + 12 > bytes.size()) break;
      std::memcpy(&len, &bytes[at + 8], 4);
      header = 12;
    } else {
      std::memcpy(&len, &bytes[at + 4], 4);
    }
    if (len == 0xFFFFFFFFu) return;
    uint64_t holds = bytes.size() - (at + header);
    if (uint64_t(len) > holds)
      throw Error(file + ": truncated: the header claims " + std::to_string(len) + " bytes of pixels, the file holds " +
                  std::to_string(holds));
    return;
  }
}

Volume read_dicom(const std::string& path, const Progress& progress, VolumeMeta& meta) {
  std::error_code ec;
  const bool is_dir = fs::is_directory(path, ec);
  const std::string folder = is_dir ? path : fs::path(path).parent_path().string();
  std::vector<std::string> files;
  size_t series_count = 0;
  {
    try {
      auto names = itk::GDCMSeriesFileNames::New();
      names->SetUseSeriesDetails(true);
      names->SetDirectory(folder.empty() ? "." : folder);
      const auto& uids = names->GetSeriesUIDs();
      series_count = uids.size();
      for (const auto& uid : uids) {
        auto f = names->GetFileNames(uid);
        bool wanted = is_dir ? f.size() > files.size()
                             : std::any_of(f.begin(), f.end(), [&](const std::string& n) {
                                 return fs::equivalent(n, path, ec);
                               });
        if (wanted) files = f;
      }
    } catch (const itk::ExceptionObject& e) {
      throw Error(path + ": " + one_line(e.GetDescription(), path));
    }
  }
  if (files.empty())
    throw Error(path + (is_dir ? ": no DICOM series in this folder" : ": not a readable DICOM file"));
  if (series_count > 1)
    meta.note = std::to_string(series_count) + " series in the folder; read the " +
                (is_dir ? "largest" : "one holding this file") + " (" + std::to_string(files.size()) + " files)";

  // Every slice's header first: sizes, types and positions, before any pixel is read.
  struct Slice {
    itk::GDCMImageIO::Pointer io;
    Header h;
  };
  std::vector<Slice> slices;
  slices.reserve(files.size());
  for (const std::string& f : files) {
    Slice s{itk::GDCMImageIO::New(), {}};
    {
        s.io->SetFileName(f);
      try {
        s.io->ReadImageInformation();
      } catch (const itk::ExceptionObject& e) {
        throw Error(f + ": " + one_line(e.GetDescription(), f));
      }
    }
    s.h = header_of(*s.io, f, true);
    if (s.h.ndims == 2) s.h.dims[2] = 1;
    slices.push_back(std::move(s));
  }
  const Header& first = slices.front().h;
  for (const Slice& s : slices) {
    if (s.h.dims[0] != first.dims[0] || s.h.dims[1] != first.dims[1] || s.h.dims[2] != first.dims[2])
      throw Error(path + ": slices of different sizes in one series");
    if (s.h.type != first.type)
      throw Error(path + ": slices with different pixel types in one series (" + file_type_name(first.type) + ", " +
                  file_type_name(s.h.type) + ")");
  }
  Header h = first;
  const int64_t frames = first.dims[2];
  h.dims[2] = frames * int64_t(slices.size());
  if (slices.size() > 1) {
    if (frames != 1) throw Error(path + ": a series of multi-frame files is not supported");
    Vec3 a = first.origin, b = slices.back().h.origin;
    Vec3 span = b - a;
    double dist = length(span);
    if (!(dist > 0)) throw Error(path + ": all slices share one position (ImagePositionPatient)");
    h.spacing.z = dist / double(slices.size() - 1);
    Vec3 n = normalize(span);
    for (int r = 0; r < 3; ++r) h.direction[size_t(3 * r + 2)] = n[r];
    double lo = 1e300, hi = 0;
    for (size_t i = 1; i < slices.size(); ++i) {
      double d = length(slices[i].h.origin - slices[i - 1].h.origin);
      lo = std::min(lo, d), hi = std::max(hi, d);
    }
    if (hi - lo > 0.01 * h.spacing.z)
      meta.note += std::string(meta.note.empty() ? "" : "; ") + "slice spacing varies from " + std::to_string(lo) +
                   " to " + std::to_string(hi) + " (mean used)";
  }
  meta.format = "DICOM";
  meta.file_type = file_type_name(h.type);
  meta.direction = h.direction;
  meta.origin = h.origin;
  const int bps = file_type_bytes(h.type);
  const uint64_t bytes = checked_volume_bytes(h.dims, bps, path);
  const uint64_t slice_bytes = bytes / slices.size();
  // GDCM fills a short slice without complaint: the Pixel Data element must fit in its file.
  for (const std::string& f : files) check_pixel_data_fits(f);
  std::vector<uint64_t> buffer((bytes + 7) / 8);
  auto* out = reinterpret_cast<unsigned char*>(buffer.data());
  for (size_t i = 0; i < slices.size(); ++i) {
    {
        try {
        read_region(*slices[i].io, slices[i].h, out + i * slice_bytes);
      } catch (const itk::ExceptionObject& e) {
        throw Error(files[i] + ": " + one_line(e.GetDescription(), files[i]));
      }
    }
    if (progress) progress(double(i + 1) / double(slices.size()));
  }
  Volume v = volume_from_file_samples(buffer.data(), h.type, {int(h.dims[0]), int(h.dims[1]), int(h.dims[2])},
                                      h.spacing, path);
  reorient_to_physical(v, h.direction, meta);
  return v;
}

}  // namespace

Volume read_itk(const std::string& path, VolumeKind kind, const Progress& progress, VolumeMeta& meta) {
  std::lock_guard<std::mutex> lock(g_itk_mutex);
  quiet_once();
  CaptureCerr quiet;
  meta.format = volume_kind_name(kind);
  if (kind == VolumeKind::dicom) return read_dicom(path, progress, meta);
  return read_file(path, kind, progress, meta);
}

}  // namespace tauview

#else  // !TAUVIEW_HAVE_ITK

namespace tauview {

bool itk_available() { return false; }

Volume read_itk(const std::string& path, VolumeKind kind, const Progress&, VolumeMeta&) {
  throw Error(path + ": " + volume_kind_name(kind) +
              " files need tauview built with ITK (install libinsighttoolkit5-dev and reconfigure)");
}

}  // namespace tauview

#endif
