// tauview convert IN OUT.nrrd|OUT.mha [--compress] [volume options]: saves any readable volume
// with its spacing (volume_writer.h says which sample type is written).
#include <cstdio>

#include "cli.h"
#include "commands.h"
#include "error.h"
#include "io/volume_io.h"
#include "io/volume_writer.h"

namespace tauview {

int cmd_convert(const std::vector<std::string>& argv) {
  cli::Parser p("tauview convert", "IN OUT.nrrd|OUT.mha [options]");
  bool compress = false, quiet = false;
  Settings set;  // the volume options of the one settings model (settings.h)
  RawOptions& raw = set.raw;
  p.flag("--compress", "gzip (NRRD) or zlib (MHA) compressed data", [&] { compress = true; });
  p.flag("--quiet", "print nothing on success", [&] { quiet = true; });
  cli::add_volume_options(p, set);
  if (!p.parse(argv)) return 0;
  // With --session and only OUT given, IN is the session's volume.
  if (p.session && p.positional.size() == 1) p.positional.insert(p.positional.begin(), p.session->volume);
  if (p.positional.size() != 2) throw Error("convert needs IN and OUT (OUT ends in .nrrd or .mha)");
  const std::string& in = p.positional[0];
  const std::string& out = p.positional[1];
  Volume v;
  {
    cli::ConsoleProgress bar("loading " + in);
    v = load_volume(in, raw, bar.callback());
  }
  WriteOptions w;
  w.compress = compress;
  save_volume(v, out, w);
  if (!quiet)
    std::printf("%s: %d x %d x %d %s, spacing %g, %g, %g\n", out.c_str(), v.dims[0], v.dims[1], v.dims[2],
                written_type(v).c_str(), v.spacing.x, v.spacing.y, v.spacing.z);
  return 0;
}

}  // namespace tauview
