// Reading volumes: every format tauview knows, dispatched by load_volume().
//
//   builtin:NAME                 generated volumes (volume.h)
//   *.raw, *.gz, anything else   headerless raw, options from the command line (RawOptions)
//   *.dat                        volvis descriptor (text naming a raw file) or the binary
//                                3 x uint16 header variant (dat_reader.h)
//   *.nrrd *.nhdr *.mha *.mhd *.nii *.nii.gz *.vtk, a folder or *.dcm (DICOM series)
//                                through ITK's ImageIO when tauview was built with ITK
//                                (itk_reader.h); files without a known extension are sniffed.
//
// Every failure throws Error with one line naming the file and the problem; nothing here crashes
// or returns a partly filled volume. Sizes claimed by a header are checked against the file and
// against max_volume_bytes() before any sample is read.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "../volume.h"

namespace tauview {

struct RawOptions {
  std::optional<std::array<int64_t, 3>> dims;  // required for raw files
  SampleType type = SampleType::u8;
  bool big_endian = false;
  std::optional<Vec3> spacing;                 // overrides the header's spacing for any format
  bool operator==(const RawOptions&) const = default;
};

// Progress callback: fraction in [0, 1]. May be empty. Called from the loading thread.
using Progress = std::function<void(double)>;

// What a file said besides the samples, for `tauview info` and the viewer.
struct VolumeMeta {
  std::string format = "raw";     // raw, gzip raw, volvis dat, NRRD, MetaImage, NIfTI, VTK, DICOM, builtin
  std::string file_type;          // sample type in the file ("int32", "float64", ...)
  // Direction cosines as the file gives them: column k (direction[3 * r + k], r = 0..2) is the
  // physical direction of index axis k. ITK reports physical space in LPS for NIfTI and DICOM.
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3 origin{0, 0, 0};
  // What loading did about the orientation: "identity", "flipped y", "axes reordered ...", or
  // "oblique: rendered in index space".
  std::string reorientation = "identity";
  std::string note;               // e.g. non-uniform DICOM slice spacing
};

// Raw files named like "bonsai_256x256x128_uint16.raw[.gz]" carry their dims and sample type:
// fills opts.dims and opts.type from such a name when opts.dims is unset. Returns whether it did.
bool raw_options_from_name(const std::string& path, RawOptions& opts);

// Reads `spec` (a path or builtin:NAME). Raw files need opts.dims, or a name that gives them
// (raw_options_from_name). Throws Error.
Volume load_volume(const std::string& spec, const RawOptions& opts, const Progress& progress = {},
                   VolumeMeta* meta = nullptr);

// The raw reader itself, on a file (".gz" is read through zlib).
Volume read_raw(const std::string& path, const RawOptions& opts, const Progress& progress = {});
// The raw decoder on bytes in memory (exact size required). Throws Error naming `what`.
Volume decode_raw(const uint8_t* bytes, size_t size, const RawOptions& opts, const std::string& what);

// Converts samples of any type into a Volume's storage (uint8/uint16 kept as they are; int16
// shifted into uint16; float32 quantised over its finite range onto uint16). Throws Error
// naming `what` on NaN or inf.
Volume volume_from_samples(const void* data, SampleType type, std::array<int, 3> dims, Vec3 spacing,
                           const std::string& what);

// Sample types beyond the four of SampleType that headered files may hold.
enum class FileType { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64 };
const char* file_type_name(FileType t);
int file_type_bytes(FileType t);
// As volume_from_samples for any FileType: integer data whose value range spans at most 65536
// values is stored exactly (offset only); wider integers and float64 are quantised like float32.
Volume volume_from_file_samples(const void* data, FileType type, std::array<int, 3> dims, Vec3 spacing,
                                const std::string& what);

// Largest volume we accept (bytes of samples): half the physical memory, at most 16 GiB.
uint64_t max_volume_bytes();
// Bytes of a dims x bytes_per_sample volume; throws Error naming `what` when a dimension is below 2
// or absurd, or the product overflows or exceeds max_volume_bytes().
uint64_t checked_volume_bytes(const std::array<int64_t, 3>& dims, int bytes_per_sample, const std::string& what);


// Rearranges the voxels so that the index axes follow the physical axes when `direction` is a
// signed permutation (within 1e-3); records what it did in meta. Oblique matrices leave the volume
// as it is. Used by the ITK reader; public for tests.
void reorient_to_physical(Volume& v, const std::array<double, 9>& direction, VolumeMeta& meta);

}  // namespace tauview
