#include "fuzz_targets.h"

#include <string>

#include "error.h"
#include "io/dat_reader.h"
#include "io/header_probe.h"
#include "io/paraview_tf.h"
#include "session.h"
#include "io/volume_io.h"
#include "json.h"
#include "transfer_function.h"

namespace tauview::fuzz {

namespace {

template <class F>
int guarded(F&& f) {
  try {
    f();
  } catch (const Error&) {
  }
  return 0;
}

std::string text(const uint8_t* d, size_t n) { return std::string(reinterpret_cast<const char*>(d), n); }

}  // namespace

int raw_dat(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  // First byte picks the reader; for raw, the next bytes pick small dims, type and byte order.
  uint8_t mode = data[0] % 3;
  data += 1, size -= 1;
  return guarded([&] {
    if (mode == 0) {
      if (size < 4) return;
      RawOptions o;
      o.dims = std::array<int64_t, 3>{data[0] % 9, data[1] % 9, data[2] % 9};
      o.type = SampleType(data[3] % 4);
      o.big_endian = (data[3] & 4) != 0;
      Volume v = decode_raw(data + 4, size - 4, o, "fuzz.raw");
      value_range(v);
    } else if (mode == 1) {
      Volume v = decode_dat_binary(data, size, "fuzz.dat");
      value_range(v);
    } else {
      DatDescriptor d = parse_dat(text(data, size), "fuzz.dat");
      (void)d;
    }
  });
}

int tf_json(const uint8_t* data, size_t size) {
  return guarded([&] {
    TransferFunction tf = parse_tf(text(data, size), "fuzz.json");
    // A valid TF must also serialise and parse back to itself.
    TransferFunction back = parse_tf(tf_to_json(tf).dump(), "again.json");
    if (back.opacity.size() != tf.opacity.size()) __builtin_trap();
  });
}

int paraview(const uint8_t* data, size_t size) {
  return guarded([&] {
    auto presets = parse_paraview_presets(text(data, size), "fuzz.json");
    for (const auto& p : presets) {
      TransferFunction tf = tf_from_paraview(p, "fuzz.json");
      ParaViewPreset again = paraview_from_tf(tf, "again");
      tf_from_paraview(again, "again.json");
    }
  });
}

int session(const uint8_t* data, size_t size) {
  return guarded([&] {
    Settings s = settings_from_json(Json::parse(text(data, size), "fuzz.json"), "fuzz.json", "");
    Settings back = settings_from_json(settings_to_json(s), "again.json", "");
    camera_for(back.camera, 1.0);
  });
}

int headers(const uint8_t* data, size_t size) {
  std::string t = text(data, size);
  guarded([&] { probe_nrrd(t, "fuzz.nrrd"); });
  guarded([&] { probe_meta(t, "fuzz.mha"); });
  guarded([&] { probe_vtk(t, "fuzz.vtk"); });
  guarded([&] { probe_nifti(t, false, "fuzz.nii"); });
  return 0;
}

}  // namespace tauview::fuzz
