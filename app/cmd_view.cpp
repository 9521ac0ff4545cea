// tauview [VOLUME] [options]: the interactive viewer (ui/viewer_app.h). Takes the same volume,
// scene, camera and engine options as `render`, plus window and scripting options.
#include <cstdio>

#include "cli.h"
#include "io/paraview_tf.h"
#include "commands.h"
#include "error.h"
#include "viewer_app.h"

namespace tauview {

namespace {

std::vector<cli::OptionSpec> view_spec() {
  return cli::concat({{{"window", true, "window size WxH in screen units (default: last size, else 1280x800)"},
                       {"background", true, "background colour R,G,B in [0, 1]"},
                       {"screenshot", true, "save the window as PNG once the image is complete, then exit"},
                       {"frames", true, "with --screenshot: display frames to draw first (default 3)"},
                       {"save-render", true, "with --screenshot: also save the rendered image as PNG"},
                       {"ini", true, "layout file (default $XDG_CONFIG_HOME/tauview/imgui.ini)"},
                       {"no-ini", false, "neither read nor write a layout file"},
                       {"help", false, "show this help"}},
                      cli::volume_options(), cli::scene_options(), cli::camera_options(), cli::engine_options()});
}

}  // namespace

int cmd_view(const std::vector<std::string>& argv) {
  auto spec = view_spec();
  cli::Args a = cli::parse(argv, spec);
  if (a.has("help")) {
    std::printf("usage: tauview [view] [VOLUME] [options]   (default VOLUME: builtin:%s)\n%s", kDefaultBuiltin,
                cli::usage_lines(spec).c_str());
    return 0;
  }
  if (a.positional.size() > 1) throw Error("the viewer takes at most one VOLUME (a file or builtin:NAME)");
  ui::ViewerConfig cfg;
  if (!a.positional.empty()) cfg.volume = a.positional[0];
  cfg.raw = cli::read_raw_options(a);
  cli::SceneOptions so = cli::read_scene_options(a);
  // The TF file is read now, so a bad one is an error on the command line, not in a window.
  // Our JSON or a ParaView preset (by content); else the --session TF, if any.
  // It is read again with the volume, so ParaView presets over [0, 1] stretch to its range.
  if (so.tf_path) cfg.tf = load_any_tf(*so.tf_path), cfg.tf_path = so.tf_path;
  else if (so.tf) cfg.tf = so.tf;
  cfg.scene.method = so.method;
  cfg.scene.step = so.step;
  cfg.scene.threshold = so.threshold;
  cfg.scene.window = so.range;
  cfg.scene.table_size = so.table_size;
  // As `render` would say; in the window the same scene would only show an error.
  if (so.method == Method::preint_full && so.table_size > 1024)
    throw Error("preint-full needs a table size of 256 or 1024 (--table-size " + std::to_string(so.table_size) + ")");
  cfg.options.ert = so.ert;
  cfg.options.ess = so.ess;
  cli::read_engine_options(a, cfg.options);
  cfg.orbit = cli::read_orbit(a);
  // A session's camera orientation, unless the command line gives angles (as read_camera does).
  if (a.session && !a.has("azimuth") && !a.has("elevation")) {
    cfg.orientation = a.session->view.orientation;
    cfg.orbit.pan_x = a.session->view.pan_x, cfg.orbit.pan_y = a.session->view.pan_y;
  }
  if (auto v = a.get("window")) cfg.window_size = cli::to_size(*v, "window");
  if (auto v = a.get("background")) cfg.background = cli::to_rgb(*v, "background");
  if (auto v = a.get("screenshot")) cfg.screenshot = *v;
  if (auto v = a.get("frames")) {
    cfg.frames = cli::to_int(*v, "frames");
    if (cfg.frames < 1 || cfg.frames > 100000) throw Error("--frames must be between 1 and 100000");
  }
  if (auto v = a.get("save-render")) cfg.render_screenshot = *v;
  if (cfg.render_screenshot && !cfg.screenshot) throw Error("--save-render needs --screenshot");
  if (a.has("frames") && !cfg.screenshot) throw Error("--frames needs --screenshot");
  if (auto v = a.get("ini")) cfg.ini_path = *v;
  cfg.no_ini = a.has("no-ini");
  return ui::run_viewer(cfg);
}

}  // namespace tauview
