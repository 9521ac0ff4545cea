// tauview render VOLUME -o OUT.png|OUT.pfm [options]
#include <cstdio>

#include "cli.h"
#include "commands.h"
#include "error.h"
#include "io/image_io.h"
#include "io/volume_io.h"
#include "render.h"

namespace tauview {

namespace {

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

}  // namespace

int cmd_render(const std::vector<std::string>& argv) {
  cli::Parser p("tauview render", "VOLUME -o OUT.png|OUT.pfm [options]");
  std::optional<std::string> out;
  std::array<int, 2> size{256, 256};
  std::array<float, 3> bg{0, 0, 0};
  bool stats = false;
  Settings set;
  p.option("-o,--output", "FILE", "output image: .png (8-bit) or .pfm (float)", [&](const std::string& v) { out = v; });
  p.option("--size", "WxH", "image size W or WxH (default 256)", [&](const std::string& v) { size = cli::to_size(v, "size"); });
  p.option("--background", "R,G,B", "background colour in [0, 1] (default 0,0,0)",
           [&](const std::string& v) { bg = cli::to_rgb(v, "background"); });
  p.flag("--stats", "print render time and sample counts", [&] { stats = true; });
  cli::add_volume_options(p, set);
  cli::add_scene_options(p, set);
  cli::add_camera_options(p, set);
  cli::add_engine_options(p, set);
  cli::add_shading_options(p, set);
  if (!p.parse(argv)) return 0;
  if (p.positional.empty() && p.session) p.positional.push_back(p.session->volume);
  if (p.positional.size() != 1) throw Error("render needs exactly one VOLUME (a file or builtin:NAME)");
  if (!out) throw Error("render needs -o OUT.png or -o OUT.pfm");
  const bool pfm = ends_with(*out, ".pfm");
  if (!pfm && !ends_with(*out, ".png")) throw Error(*out + ": output must end in .png or .pfm");
  set.volume = p.positional[0];
  RenderOptions opts = render_options_for(set);
  opts.width = size[0], opts.height = size[1];

  Volume vol;
  {
    cli::ConsoleProgress bar("loading " + set.volume);
    vol = load_volume(set.volume, set.raw, bar.callback());
  }
  TransferFunction tf = cli::load_tf_or_default(set, vol);
  double radius = vol.bounding_radius();
  auto pv = std::make_shared<PreparedVolume>(std::move(vol));
  Scene scene = make_scene(pv, tf, set);
  Camera camera = camera_for(set.camera, radius);
  Frame frame;
  Renderer renderer(opts.threads);
  RenderStats st = renderer.render(scene, camera, opts, frame);
  ImageF img = composite(frame, bg);
  if (pfm) write_pfm(*out, img);
  else write_png(*out, to_8bit(img));
  if (stats)
    std::printf("render: %.3f ms, %llu samples, %.0f nominal samples, method %s, isa %s, %dx%d\n", st.ms,
                static_cast<unsigned long long>(st.samples), st.nominal_samples, method_name(opts.method),
                isa_name(st.isa), opts.width, opts.height);
  return 0;
}

}  // namespace tauview
