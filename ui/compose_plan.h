// What the window must redraw, decided from ImGui's draw data alone (no GL, so it is unit
// tested): the viewer keeps everything but the view (menu bar, side panel, status line, popups
// away from the view) in a cached window-sized texture, and redraws a region of that cache only
// where a draw list changed since the cache was drawn. Under Mesa llvmpipe (no GPU) rasterising
// the side panel cost 12 ms of CPU per UI frame, taken from the renderer's cores, while during a
// drag only the view changes (docs/viewer.md, "The UI's own cost").
//
// The rule that keeps it exact: a list is compared byte for byte (vertices, indices, commands),
// so equal lists rasterise to equal pixels; and the cache is only used when no other list
// draws inside the view's box, so drawing the view alone over the cached rest gives the
// pixels of a full redraw. Otherwise (a menu or dialog over the view) the window is drawn whole.
#pragma once

#include <string>
#include <vector>

#include "imgui.h"

namespace tauview::ui {

// A box of framebuffer pixels, [x0, x1) x [y0, y1), y down from the window's top.
struct PxRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  long area() const { return empty() ? 0 : long(x1 - x0) * (y1 - y0); }
  bool intersects(const PxRect& o) const;
  PxRect unite(const PxRect& o) const;       // the smallest box holding both
  PxRect intersect(const PxRect& o) const;
  bool operator==(const PxRect& o) const { return x0 == o.x0 && y0 == o.y0 && x1 == o.x1 && y1 == o.y1; }
};

// The scissor box ImGui's OpenGL 3 backend sets for a command (the same arithmetic), clamped
// to the framebuffer; empty for a command the backend skips. Callbacks draw nothing: empty.
PxRect scissor_box(const ImDrawCmd& cmd, const ImDrawData& dd, int fb_w, int fb_h);
// Every pixel a command of `list` can write: its scissor box narrowed to its vertices' box
// (ImGui's windows clip their background to the whole screen, so the scissor alone is no bound).
PxRect drawn_box(const ImDrawCmd& cmd, const ImDrawList& list, const ImDrawData& dd, int fb_w, int fb_h);

struct ComposePlan {
  // The cached path applies: the view's list was found, nothing else touches its box, and the
  // framebuffer scale is 1 (the clip arithmetic below is exact in pixels only then).
  bool composable = false;
  PxRect view;          // where the view's list draws (the union of its drawn boxes)
  PxRect damage;        // where the cache must be redrawn; empty when it is current
  int view_list = -1;   // index of the view's list in the draw data
  // The view's list is byte for byte the one last committed, in the same framebuffer: it draws
  // the same pixels if its texture's contents did not change (the caller knows that).
  bool view_same = false;
};

class DrawDataTracker {
 public:
  // Compares `dd` with what the cache holds. `view_owner` names the view's ImGui window.
  ComposePlan plan(const ImDrawData& dd, const char* view_owner, int fb_w, int fb_h);
  // The cache now holds the lists of the last plan() (call after redrawing its damage).
  void commit();
  // The cache's contents are unknown (new or resized): the next plan redraws all of it.
  void reset() { held_.clear(), view_held_valid_ = false, fb_w_ = fb_h_ = 0; }

 private:
  struct Cmd {
    PxRect box;
    ImTextureID texture;
    unsigned vtx_offset, idx_offset, elem_count;
    ImDrawCallback callback;
    void* callback_data;
    bool operator==(const Cmd& o) const;
  };
  struct List {
    std::string owner;
    std::vector<ImDrawVert> vtx;
    std::vector<ImDrawIdx> idx;
    std::vector<Cmd> cmd;
    PxRect bounds;  // union of the commands' drawn boxes: every pixel the list can write
    bool same_content(const List& o) const;
  };
  static List snapshot(const ImDrawList& l, const ImDrawData& dd, int fb_w, int fb_h);

  std::vector<List> held_, pending_;  // what the cache holds; what the last plan saw
  List view_held_, view_pending_;     // the view's list, likewise
  bool view_held_valid_ = false;
  int fb_w_ = 0, fb_h_ = 0, pending_w_ = 0, pending_h_ = 0;
};

// Narrows every command's clip rectangle in `list` to `box` (pixels, framebuffer scale 1), so
// ImGui's backend redraws only that region; commands outside it get an empty rectangle, which
// the backend skips.
void clip_list_to(ImDrawList& list, const ImDrawData& dd, const PxRect& box, int fb_w, int fb_h);

}  // namespace tauview::ui
