// Headered formats (through ITK), the .dat reader, the NRRD/MHA writer, orientation and sample
// conversion. Fixtures are written by hand here, byte by byte, from the formats' specifications.
// [SECTION] Fixtures
// [SECTION] NRRD
// [SECTION] MetaImage
// [SECTION] NIfTI
// [SECTION] VTK
// [SECTION] Bad headers and truncation
// [SECTION] Writer round trips
// [SECTION] volvis .dat
// [SECTION] Sample conversion and orientation
// [SECTION] Rendering: anisotropic spacing and 16-bit data windows
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "io/dat_reader.h"
#include "io/header_probe.h"
#include "io/itk_reader.h"
#include "io/volume_io.h"
#include "io/volume_writer.h"
#include "io_test_util.h"
#include "render.h"
#include "test_util.h"

namespace tauview {
namespace {

using namespace iotest;

#define REQUIRE_ITK() \
  if (!itk_available()) GTEST_SKIP() << "built without ITK"

// [SECTION] Fixtures

// 4 x 3 x 2 values v(x, y, z) = x + 10 y + 100 z (+ offset), x fastest.
template <class T>
std::vector<T> ramp(double offset = 0, double scale = 1) {
  std::vector<T> v;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) v.push_back(T((x + 10 * y + 100 * z) * scale + offset));
  return v;
}

double at(const Volume& v, int x, int y, int z) { return v.value(v.index(x, y, z)); }

void expect_ramp(const Volume& v, double offset = 0, double scale = 1, double tol = 0) {
  ASSERT_EQ(v.dims[0], 4);
  ASSERT_EQ(v.dims[1], 3);
  ASSERT_EQ(v.dims[2], 2);
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) EXPECT_NEAR(at(v, x, y, z), (x + 10 * y + 100 * z) * scale + offset, tol) << x << y << z;
}

std::string nrrd_header(const std::string& type, const std::string& encoding, const std::string& extra = "") {
  return "NRRD0004\n# hand-written\ntype: " + type + "\ndimension: 3\nsizes: 4 3 2\nspacings: 0.5 1 2\nencoding: " +
         encoding + "\nendian: little\n" + extra + "\n";
}

// A NIfTI-1 header (348 bytes + 4 extension bytes) for a 4 x 3 x 2 volume.
std::string nifti_header(int16_t datatype, int16_t bitpix) {
  std::string h(352, '\0');
  auto put = [&](size_t off, const auto& v) { std::memcpy(&h[off], &v, sizeof v); };
  put(0, int32_t(348));
  int16_t dim[8] = {3, 4, 3, 2, 1, 1, 1, 1};
  std::memcpy(&h[40], dim, sizeof dim);
  put(70, datatype);
  put(72, bitpix);
  float pixdim[8] = {1, 0.5f, 1, 2, 1, 1, 1, 1};
  std::memcpy(&h[76], pixdim, sizeof pixdim);
  put(108, 352.0f);  // vox_offset
  put(112, 0.0f);    // scl_slope 0: no scaling
  put(252, int16_t(0));  // qform_code
  put(254, int16_t(0));  // sform_code
  std::memcpy(&h[344], "n+1\0", 4);
  return h;
}

std::string vtk_header(const char* mode, const char* type) {
  return std::string("# vtk DataFile Version 3.0\nhand-written\n") + mode +
         "\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3 2\nSPACING 0.5 1 2\nORIGIN 0 0 0\nPOINT_DATA 24\nSCALARS v " + type +
         " 1\nLOOKUP_TABLE default\n";
}

Volume load(const std::string& p, VolumeMeta* m = nullptr) { return load_volume(p, RawOptions{}, {}, m); }

// [SECTION] NRRD

TEST(WithoutItk, HeaderedFormatsSayWhatIsMissing) {
  if (itk_available()) GTEST_SKIP() << "built with ITK";
  TempDir d;
  std::string p = d.file("v.nrrd", nrrd_header("uint8", "raw") + bytes_of(ramp<uint8_t>()));
  EXPECT_EQ(message([&] { load(p); }),
            p + ": NRRD files need tauview built with ITK (install libinsighttoolkit5-dev and reconfigure)");
}

TEST(Nrrd, RawUint8WithSpacing) {
  REQUIRE_ITK();
  TempDir d;
  std::string p = d.file("v.nrrd", nrrd_header("uint8", "raw") + bytes_of(ramp<uint8_t>()));
  VolumeMeta m;
  Volume v = load(p, &m);
  expect_ramp(v);
  EXPECT_EQ(v.spacing.x, 0.5);
  EXPECT_EQ(v.spacing.y, 1.0);
  EXPECT_EQ(v.spacing.z, 2.0);
  EXPECT_EQ(v.source_type, SampleType::u8);
  EXPECT_EQ(m.format, "NRRD");
  EXPECT_EQ(m.reorientation, "identity");
}

TEST(Nrrd, GzipInt16KeepsNegativeValues) {
  REQUIRE_ITK();
  TempDir d;
  std::string p = d.file("v.nrrd", nrrd_header("int16", "gzip") + gzip_bytes(bytes_of(ramp<int16_t>(-1000))));
  Volume v = load(p);
  expect_ramp(v, -1000);
  EXPECT_EQ(v.source_type, SampleType::i16);
}

TEST(Nrrd, DetachedHeaderNamesItsDataFile) {
  REQUIRE_ITK();
  TempDir d;
  d.file("v.raw", bytes_of(ramp<uint16_t>(30000)));
  std::string p = d.file("v.nhdr", nrrd_header("uint16", "raw", "data file: v.raw\n"));
  expect_ramp(load(p), 30000);
}

TEST(Nrrd, SniffedWithoutExtension) {
  REQUIRE_ITK();
  TempDir d;
  std::string p = d.file("volume.bin", nrrd_header("uint8", "raw") + bytes_of(ramp<uint8_t>()));
  expect_ramp(load(p));
}

// [SECTION] MetaImage

std::string mha_header(const std::string& type, const std::string& data_file, bool compressed = false) {
  return "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\nCompressedData = " +
         std::string(compressed ? "True" : "False") + "\nElementSpacing = 0.5 1 2\nDimSize = 4 3 2\nElementType = " +
         type + "\nElementDataFile = " + data_file + "\n";
}

TEST(MetaImage, LocalFloat32IsQuantisedOverItsRange) {
  REQUIRE_ITK();
  TempDir d;
  std::string p = d.file("v.mha", mha_header("MET_FLOAT", "LOCAL") + bytes_of(ramp<float>(-1, 0.01)));
  Volume v = load(p);
  // 16-bit quantisation over [-1, 1.23]: within half a step.
  expect_ramp(v, -1, 0.01, 2.23 / 65535 * 0.51);
  EXPECT_EQ(v.source_type, SampleType::f32);
  EXPECT_NEAR(value_range(v).min, -1, 1e-6);
}

TEST(MetaImage, DetachedMhdAndCompressedMha) {
  REQUIRE_ITK();
  TempDir d;
  d.file("v.raw", bytes_of(ramp<uint16_t>()));
  expect_ramp(load(d.file("v.mhd", mha_header("MET_USHORT", "v.raw"))));
  std::string z = gzip_bytes(bytes_of(ramp<uint16_t>()), false);
  expect_ramp(load(d.file("z.mha", mha_header("MET_USHORT", "LOCAL", true) + z)));
  // MetaIO reads a gzip (not zlib) stream as zeros without complaint: we refuse it.
  std::string g = d.file("g.mha", mha_header("MET_USHORT", "LOCAL", true) + gzip_bytes(bytes_of(ramp<uint16_t>())));
  EXPECT_TRUE(contains(message([&] { load(g); }), "corrupt")) << message([&] { load(g); });
}

TEST(MetaImage, ReadsInSlabsAndReportsProgress) {
  REQUIRE_ITK();
  TempDir d;
  // 4 x 3 x 40: 16 slabs of up to 3 slices.
  std::vector<uint16_t> s;
  for (int z = 0; z < 40; ++z)
    for (int i = 0; i < 12; ++i) s.push_back(uint16_t(z * 100 + i));
  std::string head = "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
                     "DimSize = 4 3 40\nElementType = MET_USHORT\nElementDataFile = LOCAL\n";
  std::string p = d.file("slabs.mha", head + bytes_of(s));
  std::vector<double> seen;
  Volume v = load_volume(p, RawOptions{}, [&](double f) { seen.push_back(f); });
  ASSERT_EQ(v.dims[2], 40);
  for (int z = 0; z < 40; ++z) EXPECT_EQ(v.value(v.index(3, 2, z)), z * 100 + 11) << z;
  ASSERT_GE(seen.size(), 10u);
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
  EXPECT_EQ(seen.back(), 1.0);
}

TEST(MetaImage, NaNInFloatDataNamesTheVoxel) {
  REQUIRE_ITK();
  TempDir d;
  auto data = ramp<float>();
  data[1 + 4 * 2 + 12 * 1] = std::nanf("");
  std::string p = d.file("v.mha", mha_header("MET_FLOAT", "LOCAL") + bytes_of(data));
  EXPECT_EQ(message([&] { load(p); }), p + ": sample at (1, 2, 1) is NaN");
  data[1 + 4 * 2 + 12 * 1] = INFINITY;
  d.file("v.mha", mha_header("MET_FLOAT", "LOCAL") + bytes_of(data));
  EXPECT_EQ(message([&] { load(p); }), p + ": sample at (1, 2, 1) is infinite");
}

// [SECTION] NIfTI

TEST(Nifti, NiiAndNiiGzWithSpacing) {
  REQUIRE_ITK();
  TempDir d;
  std::string body = nifti_header(512, 16) + bytes_of(ramp<uint16_t>());
  for (std::string p : {d.file("v.nii", body), d.file("v.nii.gz", gzip_bytes(body))}) {
    VolumeMeta m;
    Volume v = load(p, &m);
    EXPECT_EQ(m.format, "NIfTI");
    EXPECT_EQ(v.spacing.x, 0.5);
    EXPECT_EQ(v.spacing.z, 2.0);
    EXPECT_EQ(m.file_type, "uint16");
    // No qform or sform: ITK reports an identity direction, nothing is moved.
    EXPECT_EQ(m.reorientation, "identity");
    expect_ramp(v);
  }
}

TEST(Nifti, ScannerQformIsRasSoXAndYAreFlippedBackFromLps) {
  REQUIRE_ITK();
  TempDir d;
  std::string h = nifti_header(4, 16);  // int16
  int16_t qform = 1;
  std::memcpy(&h[252], &qform, 2);  // quatern b = c = d = 0, offsets 0: index axes along +R, +A, +S
  std::string p = d.file("q.nii", h + bytes_of(ramp<int16_t>(-5)));
  VolumeMeta m;
  Volume v = load(p, &m);
  // ITK reports LPS: index x points to -L, index y to -P.
  EXPECT_NEAR(m.direction[0], -1, 1e-6);
  EXPECT_NEAR(m.direction[4], -1, 1e-6);
  EXPECT_NEAR(m.direction[8], 1, 1e-6);
  EXPECT_EQ(m.reorientation, "flipped x, flipped y");
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) EXPECT_EQ(at(v, 3 - x, 2 - y, z), x + 10 * y + 100 * z - 5);
}

// [SECTION] VTK

TEST(Vtk, BinaryIsBigEndianAndAsciiReads) {
  REQUIRE_ITK();
  TempDir d;
  expect_ramp(load(d.file("b.vtk", vtk_header("BINARY", "short") + big_endian_bytes(ramp<int16_t>(-50)))), -50);
  std::string text;
  for (float f : ramp<float>(0, 0.5)) text += std::to_string(f) + "\n";
  Volume v = load(d.file("a.vtk", vtk_header("ASCII", "float") + text));
  expect_ramp(v, 0, 0.5, 61.5 / 65535);
  EXPECT_EQ(v.spacing.x, 0.5);
}

// [SECTION] Bad headers and truncation

TEST(BadInput, TruncatedDataInEveryFormatIsAnError) {
  REQUIRE_ITK();
  TempDir d;
  auto cut = [](std::string s, size_t n) { return s.substr(0, s.size() - n); };
  std::vector<std::string> files = {
      d.file("a.nrrd", cut(nrrd_header("uint16", "raw") + bytes_of(ramp<uint16_t>()), 3)),
      d.file("b.nrrd", cut(nrrd_header("uint16", "gzip") + gzip_bytes(bytes_of(ramp<uint16_t>())), 12)),
      d.file("c.mha", cut(mha_header("MET_USHORT", "LOCAL") + bytes_of(ramp<uint16_t>()), 1)),
      d.file("d.mha", cut(mha_header("MET_USHORT", "LOCAL", true) + gzip_bytes(bytes_of(ramp<uint16_t>()), false), 9)),
      d.file("e.nii", cut(nifti_header(512, 16) + bytes_of(ramp<uint16_t>()), 2)),
      d.file("f.nii.gz", cut(gzip_bytes(nifti_header(512, 16) + bytes_of(ramp<uint16_t>())), 10)),
      d.file("g.vtk", cut(vtk_header("BINARY", "short") + big_endian_bytes(ramp<int16_t>()), 2)),
      d.file("h.vtk", vtk_header("ASCII", "short") + "1 2 3 4 5\n"),
  };
  d.file("i.raw", cut(bytes_of(ramp<uint16_t>()), 4));
  files.push_back(d.file("i.mhd", mha_header("MET_USHORT", "i.raw")));
  for (const auto& f : files) {
    std::string m = message([&] { load(f); });
    EXPECT_TRUE(contains(m, "truncated")) << f << ": " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(BadInput, HeadersClaimingTooMuchFailBeforeReading) {
  REQUIRE_ITK();
  TempDir d;
  std::string huge = "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\nendian: little\n\nxx";
  std::string p = d.file("huge.nrrd", huge);
  EXPECT_TRUE(contains(message([&] { load(p); }), "needs more memory")) << message([&] { load(p); });
  std::string mha = "ObjectType = Image\nNDims = 3\nDimSize = 60000 60000 60000\nElementType = MET_FLOAT\n"
                    "ElementDataFile = LOCAL\nxx";
  std::string q = d.file("huge.mha", mha);
  EXPECT_TRUE(contains(message([&] { load(q); }), "needs more memory")) << message([&] { load(q); });
}

TEST(BadInput, DimsSpacingTypesAndGarbage) {
  REQUIRE_ITK();
  TempDir d;
  auto expect = [&](const std::string& name, const std::string& bytes, const std::string& part) {
    std::string p = d.file(name, bytes);
    std::string m = message([&] { load(p); });
    EXPECT_TRUE(contains(m, part)) << name << ": " << m;
    EXPECT_EQ(m.rfind(p, 0), 0u) << "message must start with the file: " << m;
  };
  std::string data = bytes_of(ramp<uint8_t>());
  expect("flat.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 12 2\nencoding: raw\n\n" + data, "at least 2");
  expect("zero.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\nspacings: 0 1 1\nencoding: raw\n\n" + data,
         "spacing");
  expect("neg.mha", "ObjectType = Image\nNDims = 3\nElementSpacing = 1 -1 1\nDimSize = 4 3 2\nElementType = MET_UCHAR\n"
                    "ElementDataFile = LOCAL\n" + data, "spacing");
  expect("two.nrrd", "NRRD0004\ntype: uint8\ndimension: 2\nsizes: 4 6\nencoding: raw\n\n" + data, "not a volume");
  expect("rgb.nrrd", "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 3 4 3 2\nencoding: raw\n\n" + data + data + data,
         "");
  expect("garbage.nrrd", "this is not a volume", "not a readable NRRD file");
  expect("garbage.nii", std::string(400, 'x'), "");
  expect("garbage.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\nPOINTS 3 float\n", "");
  expect("badtype.mha", "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_STRING\nElementDataFile = LOCAL\n",
         "");
  EXPECT_TRUE(contains(message([&] { load(d.name("missing.nrrd")); }), "no such file"));
}

// [SECTION] Writer round trips

Volume sample_volume(SampleType t) {
  std::array<int, 3> dims{5, 4, 3};
  size_t n = 60;
  Vec3 spacing{0.25, 1.5, 3};
  switch (t) {
    case SampleType::u8: {
      std::vector<uint8_t> s(n);
      for (size_t i = 0; i < n; ++i) s[i] = uint8_t(i * 37 % 256);
      return volume_from_samples(s.data(), t, dims, spacing, "u8");
    }
    case SampleType::u16: {
      std::vector<uint16_t> s(n);
      for (size_t i = 0; i < n; ++i) s[i] = uint16_t(i * 1093 % 65536);
      return volume_from_samples(s.data(), t, dims, spacing, "u16");
    }
    case SampleType::i16: {
      std::vector<int16_t> s(n);
      for (size_t i = 0; i < n; ++i) s[i] = int16_t(int(i * 1093 % 65536) - 32768);
      return volume_from_samples(s.data(), t, dims, spacing, "i16");
    }
    case SampleType::f32: {
      std::vector<float> s(n);
      for (size_t i = 0; i < n; ++i) s[i] = float(std::sin(double(i)) * 3.5 + 1);
      return volume_from_samples(s.data(), t, dims, spacing, "f32");
    }
  }
  return {};
}

TEST(Writer, RoundTripsEverySampleTypeInBothFormats) {
  REQUIRE_ITK();
  TempDir d;
  for (SampleType t : {SampleType::u8, SampleType::u16, SampleType::i16, SampleType::f32})
    for (const char* ext : {".nrrd", ".mha"})
      for (bool compress : {false, true}) {
        SCOPED_TRACE(std::string(sample_type_name(t)) + ext + (compress ? " compressed" : ""));
        Volume a = sample_volume(t);
        std::string p = d.name(std::string("v_") + sample_type_name(t) + (compress ? "z" : "") + ext);
        save_volume(a, p, {compress});
        Volume b = load(p);
        EXPECT_EQ(b.dims, a.dims);
        EXPECT_EQ(b.spacing.x, a.spacing.x);
        EXPECT_EQ(b.spacing.y, a.spacing.y);
        EXPECT_EQ(b.spacing.z, a.spacing.z);
        EXPECT_EQ(b.source_type, a.source_type);
        EXPECT_EQ(b.is16, a.is16);
        EXPECT_EQ(b.data8, a.data8);
        EXPECT_EQ(b.data16, a.data16);
        EXPECT_NEAR(b.value_scale, a.value_scale, 1e-6 * a.value_scale);
        EXPECT_NEAR(b.value_offset, a.value_offset, 1e-6);
      }
}

TEST(Writer, RejectsUnknownExtensionAndUnwritablePath) {
  Volume v = sample_volume(SampleType::u8);
  EXPECT_TRUE(contains(message([&] { save_volume(v, "/tmp/x.png"); }), "must end in .nrrd or .mha"));
  EXPECT_TRUE(contains(message([&] { save_volume(v, "/nonexistent/dir/x.nrrd"); }), "cannot write"));
}

// [SECTION] volvis .dat

TEST(Dat, TextDescriptorNamesARawFileBesideIt) {
  TempDir d;
  d.file("v.raw", bytes_of(ramp<uint16_t>(7)));
  std::string p = d.file("v.dat",
                         "ObjectFileName: v.raw\nTaggedFileName: ---\nResolution:     4 3 2\n"
                         "SliceThickness: 0.5 1 2\nFormat:         USHORT\nObjectModel:    RGBA\n");
  VolumeMeta m;
  Volume v = load(p, &m);
  expect_ramp(v, 7);
  EXPECT_EQ(v.spacing.x, 0.5);
  EXPECT_EQ(v.spacing.z, 2.0);
  EXPECT_EQ(m.format, "volvis dat");
}

TEST(Dat, BinaryFormHasThreeUint16Dims) {
  TempDir d;
  std::string dims("\x04\x00\x03\x00\x02\x00", 6);
  expect_ramp(load(d.file("b.dat", dims + bytes_of(ramp<uint16_t>()))));
  std::string p = d.file("short.dat", dims + bytes_of(ramp<uint16_t>()).substr(2));
  EXPECT_TRUE(contains(message([&] { load(p); }), "expects 54 bytes, the file has 52")) << message([&] { load(p); });
}

TEST(Dat, MalformedDescriptorsAreErrors) {
  auto m = [](const std::string& text) { return message([&] { parse_dat(text, "x.dat"); }); };
  EXPECT_EQ(m("Resolution: 4 3 2\nFormat: UCHAR\n"), "x.dat: missing ObjectFileName");
  EXPECT_EQ(m("ObjectFileName: a.raw\nFormat: UCHAR\n"), "x.dat: missing Resolution");
  EXPECT_TRUE(contains(m("ObjectFileName: a.raw\nResolution: 4 3\nFormat: UCHAR\n"), "three numbers"));
  EXPECT_TRUE(contains(m("ObjectFileName: a.raw\nResolution: 4 3 2\nFormat: RGB24\n"), "unknown Format"));
  EXPECT_TRUE(contains(m("ObjectFileName: a.raw\nResolution: 4 3 2\nSliceThickness: 1 0 1\nFormat: UCHAR\n"),
                       "SliceThickness must be positive"));
  EXPECT_TRUE(contains(m("ObjectFileName: a.raw\nResolution: 4 -3 2\nFormat: UCHAR\n"), "positive"));
  DatDescriptor dd = parse_dat("objectfilename: a.raw\nRESOLUTION: 4,3,2\nformat: float\nByteOrder: BIG_ENDIAN\n", "x");
  EXPECT_EQ(dd.object_file, "a.raw");
  EXPECT_EQ(dd.dims[1], 3);
  EXPECT_EQ(dd.type, SampleType::f32);
  EXPECT_TRUE(dd.big_endian);
  TempDir t;
  std::string p = t.file("m.dat", "ObjectFileName: missing.raw\nResolution: 4 3 2\nFormat: UCHAR\n");
  EXPECT_TRUE(contains(message([&] { load(p); }), "does not exist"));
}

TEST(Dat, SharedCtHeadThroughADescriptorAndBackThroughNrrd) {
  std::string raw;
  if (!test::shared_file("data/ct_head_256x256x113_uint16.raw.gz", raw)) GTEST_SKIP() << raw << " is absent";
  TempDir d;
  std::string p = d.file("ct.dat", "ObjectFileName: " + raw + "\nResolution: 256 256 113\nSliceThickness: 1 1 2\nFormat: USHORT\n");
  Volume v = load(p);
  EXPECT_EQ(v.dims, (std::array<int, 3>{256, 256, 113}));
  EXPECT_EQ(v.spacing.z, 2.0);
  EXPECT_EQ(value_range(v).max, 3272);  // data/README.md: values run 0-3272
  if (!itk_available()) return;
  std::string n = d.name("ct.nrrd");
  save_volume(v, n, {true});
  Volume b = load(n);
  EXPECT_EQ(b.data16, v.data16);
  EXPECT_EQ(b.spacing.z, 2.0);
}

// [SECTION] Sample conversion and orientation

TEST(Conversion, WideIntegersAndDoubles) {
  std::vector<int32_t> narrow = ramp<int32_t>(-70000);
  Volume a = volume_from_file_samples(narrow.data(), FileType::i32, {4, 3, 2}, {1, 1, 1}, "i32");
  expect_ramp(a, -70000);  // 124 distinct values: exact
  EXPECT_EQ(a.value_scale, 1.0);
  std::vector<int32_t> wide = ramp<int32_t>(0, 1000);
  Volume b = volume_from_file_samples(wide.data(), FileType::i32, {4, 3, 2}, {1, 1, 1}, "i32");
  expect_ramp(b, 0, 1000, 123000.0 / 65535 * 0.51);
  std::vector<double> dbl = ramp<double>(0.5, 0.25);
  dbl[3] = -INFINITY;
  EXPECT_EQ(message([&] { volume_from_file_samples(dbl.data(), FileType::f64, {4, 3, 2}, {1, 1, 1}, "d"); }),
            "d: sample at (3, 0, 0) is infinite");
  std::vector<int8_t> i8 = ramp<int8_t>(-100, 0.5);
  expect_ramp(volume_from_file_samples(i8.data(), FileType::i8, {4, 3, 2}, {1, 1, 1}, "i8"), -100, 0.5, 0.5);
}

TEST(Orientation, SignedPermutationsAreAppliedObliqueIsKept) {
  std::vector<uint8_t> s = ramp<uint8_t>();
  Volume base = volume_from_samples(s.data(), SampleType::u8, {4, 3, 2}, {0.5, 1, 2}, "r");
  // Index x runs along physical -y, index y along +z, index z along +x.
  std::array<double, 9> dir{0, 0, 1, -1, 0, 0, 0, 1, 0};
  Volume v = base;
  VolumeMeta m;
  reorient_to_physical(v, dir, m);
  EXPECT_EQ(v.dims, (std::array<int, 3>{2, 4, 3}));
  EXPECT_EQ(v.spacing.x, 2.0);
  EXPECT_EQ(v.spacing.y, 0.5);
  EXPECT_EQ(v.spacing.z, 1.0);
  EXPECT_TRUE(contains(m.reorientation, "flipped x")) << m.reorientation;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 4; ++x) EXPECT_EQ(at(v, z, 3 - x, y), at(base, x, y, z));
  Volume o = base;
  double c = std::cos(0.3), sn = std::sin(0.3);
  reorient_to_physical(o, {c, -sn, 0, sn, c, 0, 0, 0, 1}, m);
  EXPECT_EQ(m.reorientation, "oblique: rendered in index space");
  EXPECT_EQ(o.data8, base.data8);
}

TEST(Detection, ByExtensionFolderAndContent) {
  TempDir d;
  EXPECT_EQ(detect_volume_kind(d.path.string(), false), VolumeKind::dicom);
  EXPECT_EQ(detect_volume_kind("x.NRRD", false), VolumeKind::nrrd);
  EXPECT_EQ(detect_volume_kind("x.nii.gz", false), VolumeKind::nifti);
  EXPECT_EQ(detect_volume_kind("x.mhd", false), VolumeKind::meta);
  EXPECT_EQ(detect_volume_kind("x.raw.gz", false), VolumeKind::raw);
  EXPECT_EQ(detect_volume_kind(d.file("a", "# vtk DataFile Version 3.0\n"), false), VolumeKind::vtk);
  EXPECT_EQ(detect_volume_kind(d.file("b", "ObjectType = Image\n"), false), VolumeKind::meta);
  EXPECT_EQ(detect_volume_kind(d.file("c", "ObjectType = Image\n"), true), VolumeKind::raw);
}

// [SECTION] Rendering: anisotropic spacing and 16-bit data windows

// Columns and rows of the image whose alpha exceeds 0.5.
std::pair<int, int> silhouette(const Frame& f) {
  int xmin = f.width, xmax = -1, ymin = f.height, ymax = -1;
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x)
      if (f.rgba[(size_t(y) * size_t(f.width) + size_t(x)) * 4 + 3] > 0.5f)
        xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  return {xmax - xmin + 1, ymax - ymin + 1};
}

TEST(Render, AnisotropicSpacingFromTheHeaderKeepsProportions) {
  REQUIRE_ITK();
  TempDir d;
  // A solid 17^3 block with spacing 1 x 2 x 1 is a box 16 wide and 32 tall.
  std::string body = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 17 17 17\nspacings: 1 2 1\nencoding: raw\n\n" +
                     std::string(17 * 17 * 17, char(200));
  Volume v = load(d.file("box.nrrd", body));
  TransferFunction tf;
  tf.opacity = {{0, 0.9}, {255, 0.9}};
  tf.color = {{0, 1, 1, 1}, {255, 1, 1, 1}};
  double radius = v.bounding_radius();
  Scene s = make_scene(std::make_shared<PreparedVolume>(std::move(v)), tf, Method::preint, 0.5, std::nullopt);
  OrbitParams o;
  o.ortho = true;
  RenderOptions ro;
  ro.width = ro.height = 128;
  ro.threads = 2;
  Frame f;
  Renderer r(2);
  r.render(s, orbit_camera(o, radius), ro, f);
  auto [w, h] = silhouette(f);
  // Ortho view height is 2 R; the box spans 16 / (2 R) and 32 / (2 R) of it: 2 pixels slack.
  double px = 128.0 / (2 * radius);
  EXPECT_NEAR(w, 16 * px, 2.0);
  EXPECT_NEAR(h, 32 * px, 2.0);
  EXPECT_NEAR(double(h) / w, 2.0, 0.15);
}

TEST(Render, SixteenBitWindowsAndTableSizesAgreeWithTheReference) {
  REQUIRE_ITK();
  TempDir d;
  // uint16 values 0..3000 ramping along x; the TF is opaque only within 1480..1520 (data values).
  const int n = 33;
  std::vector<uint16_t> s(size_t(n * n * n));
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) s[size_t((z * n + y) * n + x)] = uint16_t(x * 3000 / (n - 1));
  std::string p = d.file("ramp.nrrd", "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 33 33 33\nencoding: raw\n"
                                      "endian: little\n\n" + bytes_of(s));
  auto pv = std::make_shared<PreparedVolume>(load(p));
  TransferFunction tf;
  tf.opacity = {{0, 0}, {1480, 0}, {1500, 0.9}, {1520, 0}, {65535, 0}};
  tf.color = {{0, 1, 1, 1}, {65535, 1, 1, 1}};
  auto mean_alpha = [&](std::optional<DataWindow> w, int size, Method method = Method::preint) {
    Scene sc = make_scene(pv, tf, method, 0.5, std::nullopt, w, size);
    OrbitParams o;
    o.azimuth_deg = 90;  // looking along x: the feature is a slab facing the camera
    RenderOptions ro;
    ro.width = ro.height = 48;
    ro.threads = 2;
    ro.method = method;
    Frame f;
    Renderer r(2);
    r.render(sc, orbit_camera(o, pv->volume().bounding_radius()), ro, f);
    double sum = 0;
    for (size_t i = 3; i < f.rgba.size(); i += 4) sum += f.rgba[i];
    return sum / (f.rgba.size() / 4);
  };
  // Ground truth: the reference kernel integrates the TF itself, no table. Pre-integration keeps
  // a feature narrower than one table entry (Simpson over each cell of the summed table): every
  // window and table size must agree with the truth within 10% (measured: within 3%).
  double truth = mean_alpha(std::nullopt, 256, Method::reference);
  ASSERT_GT(truth, 0.05);
  for (auto [w, size] : {std::pair<std::optional<DataWindow>, int>{std::nullopt, 256},
                         {DataWindow{0, 65535}, 256}, {DataWindow{0, 65535}, 1024}, {DataWindow{0, 65535}, 4096},
                         {DataWindow{1000, 2000}, 4096}})
    EXPECT_NEAR(mean_alpha(w, size), truth, 0.1 * truth) << "table " << size;
  // A window that leaves the feature out shows nothing of it: values above the window clamp to
  // its top entry, where the TF is transparent.
  EXPECT_LT(mean_alpha(DataWindow{0, 1000}, 1024), 0.01);
}

}  // namespace
}  // namespace tauview
