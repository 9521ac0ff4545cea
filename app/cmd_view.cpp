// tauview [VOLUME] [options]: the interactive viewer (ui/viewer_app.h). Takes the same volume,
// scene, camera and engine options as `render`, plus window and scripting options.
#include <cstdio>

#include "cli.h"
#include "io/paraview_tf.h"
#include "commands.h"
#include "error.h"
#include "viewer_app.h"

namespace tauview {

int cmd_view(const std::vector<std::string>& argv) {
  cli::Parser p("tauview", "[view] [VOLUME] [options]   (default VOLUME: builtin:" + std::string(kDefaultBuiltin) + ")");
  ui::ViewerConfig cfg;
  Settings& set = cfg.settings;
  bool frames_given = false;
  p.option("--window", "WxH", "window size in screen units (default: last size, else 1280x800)",
           [&](const std::string& v) { cfg.window_size = cli::to_size(v, "window"); });
  p.option("--background", "R,G,B", "background colour in [0, 1]",
           [&](const std::string& v) { cfg.background = cli::to_rgb(v, "background"); });
  p.option("--screenshot", "FILE", "save the window as PNG once the image is complete, then exit",
           [&](const std::string& v) { cfg.screenshot = v; });
  p.option("--frames", "N", "with --screenshot: display frames to draw first (default 3)", [&](const std::string& v) {
    cfg.frames = cli::to_int(v, "frames"), frames_given = true;
    if (cfg.frames < 1 || cfg.frames > 100000) throw Error("--frames must be between 1 and 100000");
  });
  p.option("--save-render", "FILE", "with --screenshot: also save the rendered image as PNG",
           [&](const std::string& v) { cfg.render_screenshot = v; });
  p.option("--ini", "FILE", "layout file (default $XDG_CONFIG_HOME/tauview/imgui.ini)",
           [&](const std::string& v) { cfg.ini_path = v; });
  p.flag("--no-ini", "neither read nor write a layout file", [&] { cfg.no_ini = true; });
  p.option("--frame-log", "FILE", "write one CSV row per displayed frame to FILE (docs/viewer.md)",
           [&](const std::string& v) { cfg.frame_log = v; });
  cli::add_settings_options(p, set);
  if (!p.parse(argv)) return 0;
  if (p.positional.empty() && p.session) p.positional.push_back(p.session->volume);
  if (p.positional.size() > 1) throw Error("the viewer takes at most one VOLUME (a file or builtin:NAME)");
  set.volume = p.positional.empty() ? std::string() : p.positional[0];
  // The TF file is read now, so a bad one is an error on the command line, not in a window.
  // Our JSON or a ParaView preset (by content). The viewer reads it again with the volume, so
  // ParaView presets over [0, 1] stretch to its range.
  if (set.tf_path) load_any_tf(*set.tf_path);
  // As `render` would say; in the window the same scene would only show an error.
  if (set.scene.method == Method::preint_full && set.scene.table_size > 1024)
    throw Error("preint-full needs a table size of 256 or 1024 (--table-size " + std::to_string(set.scene.table_size) +
                ")");
  if (cfg.render_screenshot && !cfg.screenshot) throw Error("--save-render needs --screenshot");
  if (frames_given && !cfg.screenshot) throw Error("--frames needs --screenshot");
  return ui::run_viewer(cfg);
}

}  // namespace tauview
