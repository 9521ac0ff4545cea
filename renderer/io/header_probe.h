// Our own small readers of headered formats: which format a path holds, and where a header says
// its samples are. ITK reads the samples, but ITK 5.2 fills a partial buffer without complaint
// when MHA, NIfTI or VTK data is truncated (PLATFORM.md), so the loader checks the claimed size
// against the file with these first. No ITK in here: this file builds (and is fuzzed) without it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace tauview {

enum class VolumeKind { raw, dat, nrrd, meta, nifti, vtk, dicom };
const char* volume_kind_name(VolumeKind k);  // "raw", "volvis dat", "NRRD", "MetaImage", ...

// By folder (DICOM series), extension, or, when the extension says nothing and no raw --dims
// were given, by the file's first bytes. Unknown files are raw (which then needs --dims).
VolumeKind detect_volume_kind(const std::string& path, bool have_raw_dims);

enum class DataEncoding { raw, gzip, zlib, ascii, hex, unsupported };

struct DataLocation {
  std::string file;            // file holding the samples; empty: the header's own file
  uint64_t offset = 0;         // byte offset of the (encoded) samples in that file
  bool at_end = false;         // the samples are the last bytes of the file ("byte skip: -1")
  uint64_t decoded_skip = 0;   // decoded bytes before the samples (NIfTI vox_offset in a .nii.gz)
  DataEncoding encoding = DataEncoding::raw;
  std::string encoding_name;   // for messages about unsupported encodings
};

// Parse the start of a header (`head`: the first bytes of the file, at most a few MB; for a
// .nii.gz the decompressed start). Relative data file names are left as written. Throw Error
// naming `what` when the header is malformed in a way that hides where the data is.
DataLocation probe_nrrd(std::string_view head, const std::string& what);
DataLocation probe_meta(std::string_view head, const std::string& what);
DataLocation probe_vtk(std::string_view head, const std::string& what);
DataLocation probe_nifti(std::string_view head, bool gzipped, const std::string& what);

// NIfTI-2 files (540-byte header, magic n+2) are refused with an error that says why: ITK 5.2,
// which tauview reads NIfTI through, reads only NIfTI-1 (its niftilib has no NIfTI-2 code; it
// calls such a file "not a NIFTI file"). tests/io_header_probe_test.cpp checks that ITK still
// cannot read one, so this refusal goes when a newer ITK does. No-op for other files.
void refuse_nifti2(const std::string& path);

// Checks that the file(s) behind `path` hold at least `bytes` bytes of samples (`samples`
// values for text encodings) where the header says they are. Throws Error naming the file:
// "truncated: the header claims N bytes of samples, the file holds M". DICOM is checked per slice
// by the ITK reader instead.
void check_data_size(const std::string& path, VolumeKind kind, uint64_t bytes, uint64_t samples);

// MetaIO reads some zlib-compressed MetaImage data as zeros without complaint (small images
// without CompressedDataSize): the loader decompresses MetaImage data itself with this. Returns
// false when the file's data is not compressed; throws Error when it is corrupt or short.
bool read_compressed_meta(const std::string& path, void* out, uint64_t bytes);

}  // namespace tauview
