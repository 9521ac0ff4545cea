// What the header probe (renderer/io/header_probe.cpp) guards, one test per case: ITK 5.2 reads
// each of these truncated files WITHOUT an error (a partly filled buffer; shown here by calling
// ITK's ImageIO directly), and load_volume refuses it with "truncated: ...". If a newer ITK starts
// reporting a case itself, its "ITK accepts it" expectation fails and the guard for that case
// can go. NIfTI-2: ITK 5.2 cannot read it at all, so load_volume says so in one line.
#include <gtest/gtest.h>
#include <itkImageIOBase.h>
#include <itkMetaImageIO.h>
#include <itkNiftiImageIO.h>
#include <itkNrrdImageIO.h>
#include <itkVTKImageIO.h>

#include <cstring>
#include <vector>

#include "error.h"
#include "io/header_probe.h"
#include "io/volume_io.h"
#include "io_test_util.h"

namespace tauview {
namespace {

using namespace iotest;

// 4 x 3 x 2 uint16 values 0..23.
std::string samples() {
  std::vector<uint16_t> v(24);
  for (int i = 0; i < 24; ++i) v[size_t(i)] = uint16_t(i);
  return bytes_of(v);
}
std::string cut(const std::string& s, size_t n) { return s.substr(0, s.size() - n); }

std::string mha_header(const std::string& data_file, bool compressed = false) {
  return "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\nCompressedData = " +
         std::string(compressed ? "True" : "False") + "\nDimSize = 4 3 2\nElementType = MET_USHORT\nElementDataFile = " +
         data_file + "\n";
}

// NIfTI-1: 348 bytes + 4 extension bytes; magic n+1 (single file) or ni1 (.hdr + .img).
std::string nifti1_header(const char* magic = "n+1") {
  std::string h(352, '\0');
  auto put = [&](size_t off, const auto& v) { std::memcpy(&h[off], &v, sizeof v); };
  put(0, int32_t(348));
  int16_t dim[8] = {3, 4, 3, 2, 1, 1, 1, 1};
  std::memcpy(&h[40], dim, sizeof dim);
  put(70, int16_t(512));  // uint16
  put(72, int16_t(16));
  float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
  std::memcpy(&h[76], pixdim, sizeof pixdim);
  put(108, std::strcmp(magic, "n+1") == 0 ? 352.0f : 0.0f);  // vox_offset
  std::memcpy(&h[344], magic, 4);
  return h;
}

// NIfTI-2: 540 bytes + 4 extension bytes, 64-bit dims and offsets.
std::string nifti2_header() {
  std::string h(544, '\0');
  auto put = [&](size_t off, const auto& v) { std::memcpy(&h[off], &v, sizeof v); };
  put(0, int32_t(540));
  std::memcpy(&h[4], "n+2\0\r\n\032\n", 8);
  put(12, int16_t(512));
  put(14, int16_t(16));
  int64_t dim[8] = {3, 4, 3, 2, 1, 1, 1, 1};
  std::memcpy(&h[16], dim, sizeof dim);
  double pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
  std::memcpy(&h[104], pixdim, sizeof pixdim);
  put(168, int64_t(544));  // vox_offset
  put(176, 1.0);           // scl_slope
  return h;
}

std::string vtk_header(const char* mode) {
  return std::string("# vtk DataFile Version 3.0\nx\n") + mode +
         "\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 24\n"
         "SCALARS v unsigned_short 1\nLOOKUP_TABLE default\n";
}

// Whether ITK's own ImageIO reads the whole file into a buffer without throwing.
bool itk_reads(itk::ImageIOBase* io, const std::string& path) {
  try {
    io->SetFileName(path);
    io->ReadImageInformation();
    itk::ImageIORegion region(io->GetNumberOfDimensions());
    for (unsigned i = 0; i < io->GetNumberOfDimensions(); ++i) region.SetSize(i, io->GetDimensions(i));
    io->SetIORegion(region);
    std::vector<char> buffer(io->GetImageSizeInBytes() + 64);
    io->Read(buffer.data());
    return true;
  } catch (const itk::ExceptionObject&) {
    return false;
  }
}

std::string load_error(const std::string& path) {
  try {
    load_volume(path, RawOptions{});
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void expect_guarded(itk::ImageIOBase* io, const std::string& path, const std::string& itk_path = "") {
  EXPECT_TRUE(itk_reads(io, itk_path.empty() ? path : itk_path)) << "ITK now reports " << path << " itself";
  std::string m = load_error(path);
  EXPECT_NE(m.find("truncated: the header claims"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(HeaderProbe, TruncatedLocalMetaImage) {
  TempDir d;
  expect_guarded(itk::MetaImageIO::New(), d.file("a.mha", cut(mha_header("LOCAL") + samples(), 1)));
}

TEST(HeaderProbe, TruncatedDetachedMetaImageData) {
  TempDir d;
  d.file("a.raw", cut(samples(), 4));
  expect_guarded(itk::MetaImageIO::New(), d.file("a.mhd", mha_header("a.raw")));
}

TEST(HeaderProbe, TruncatedCompressedMetaImage) {
  TempDir d;
  expect_guarded(itk::MetaImageIO::New(), d.file("a.mha", cut(mha_header("LOCAL", true) + gzip_bytes(samples(), false), 9)));
}

TEST(HeaderProbe, TruncatedNifti) {
  TempDir d;
  expect_guarded(itk::NiftiImageIO::New(), d.file("a.nii", cut(nifti1_header() + samples(), 2)));
}

TEST(HeaderProbe, TruncatedGzippedNifti) {
  TempDir d;
  expect_guarded(itk::NiftiImageIO::New(), d.file("a.nii.gz", cut(gzip_bytes(nifti1_header() + samples()), 10)));
}

TEST(HeaderProbe, TruncatedNiftiImageOfAHeaderPair) {
  TempDir d;
  d.file("a.img", cut(samples(), 6));
  expect_guarded(itk::NiftiImageIO::New(), d.file("a.hdr", nifti1_header("ni1")));
}

TEST(HeaderProbe, TruncatedBinaryVtk) {
  TempDir d;
  expect_guarded(itk::VTKImageIO::New(), d.file("a.vtk", cut(vtk_header("BINARY") + samples(), 2)));
}

TEST(HeaderProbe, TruncatedAsciiVtk) {
  TempDir d;
  expect_guarded(itk::VTKImageIO::New(), d.file("a.vtk", vtk_header("ASCII") + "1 2 3 4 5\n"));
}

// NRRD: teem reports short data itself; the probe only words it like the other formats.
TEST(HeaderProbe, TruncatedNrrdIsReportedByItkToo) {
  TempDir d;
  std::string p = d.file("a.nrrd", cut("NRRD0004\ntype: uint16\ndimension: 3\nsizes: 4 3 2\nencoding: raw\n"
                                       "endian: little\n\n" + samples(), 3));
  EXPECT_FALSE(itk_reads(itk::NrrdImageIO::New(), p));
  EXPECT_NE(load_error(p).find("truncated: the header claims 48 bytes"), std::string::npos) << load_error(p);
}

TEST(HeaderProbe, WholeFilesOfEveryCaseRead) {
  TempDir d;
  d.file("b.raw", samples());
  d.file("c.img", samples());
  for (const std::string& p : {d.file("a.mha", mha_header("LOCAL") + samples()), d.file("b.mhd", mha_header("b.raw")),
                               d.file("a.nii", nifti1_header() + samples()), d.file("c.hdr", nifti1_header("ni1")),
                               d.file("a.vtk", vtk_header("BINARY") + samples())}) {
    Volume v = load_volume(p, RawOptions{});
    EXPECT_EQ(v.dims[0], 4) << p;
    EXPECT_EQ(v.value(v.voxel_count() - 1), p.find(".vtk") != std::string::npos ? 23 * 256 : 23) << p;
  }
}

// ITK 5.2 does not read NIfTI-2 (its niftilib is NIfTI-1 only): the error says so, for .nii,
// .nii.gz and a file recognised by content. When this ITK expectation fails, ITK reads NIfTI-2
// and refuse_nifti2() should go.
TEST(HeaderProbe, Nifti2IsRefusedWithAClearErrorBecauseItk52CannotReadIt) {
  TempDir d;
  const std::string file = nifti2_header() + samples();
  const std::string nii = d.file("a.nii", file);
  EXPECT_FALSE(itk::NiftiImageIO::New()->CanReadFile(nii.c_str())) << "ITK reads NIfTI-2 now";
  EXPECT_FALSE(itk_reads(itk::NiftiImageIO::New(), nii));
  for (const std::string& p : {nii, d.file("b.nii.gz", gzip_bytes(file)), d.file("c", file)}) {
    std::string m = load_error(p);
    EXPECT_NE(m.find("NIfTI-2 files (540-byte header) are not supported: ITK 5.2"), std::string::npos) << p << ": " << m;
    EXPECT_EQ(m.rfind(p, 0), 0u) << m;
  }
  EXPECT_EQ(detect_volume_kind(d.path.string() + "/c", false), VolumeKind::nifti);
}

}  // namespace
}  // namespace tauview
