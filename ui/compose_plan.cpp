#include "compose_plan.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tauview::ui {

bool PxRect::intersects(const PxRect& o) const { return !intersect(o).empty(); }

PxRect PxRect::unite(const PxRect& o) const {
  if (empty()) return o;
  if (o.empty()) return *this;
  return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
}

PxRect PxRect::intersect(const PxRect& o) const {
  PxRect r{std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
  return r.empty() ? PxRect{} : r;
}

PxRect scissor_box(const ImDrawCmd& cmd, const ImDrawData& dd, int fb_w, int fb_h) {
  if (cmd.UserCallback) return {};
  const ImVec2 off = dd.DisplayPos, scale = dd.FramebufferScale;
  const float min_x = (cmd.ClipRect.x - off.x) * scale.x, min_y = (cmd.ClipRect.y - off.y) * scale.y;
  const float max_x = (cmd.ClipRect.z - off.x) * scale.x, max_y = (cmd.ClipRect.w - off.y) * scale.y;
  if (max_x <= min_x || max_y <= min_y) return {};
  // imgui_impl_opengl3.cpp: glScissor((int)min_x, (int)(fb_h - max_y), (int)(max_x - min_x),
  // (int)(max_y - min_y)), in GL's bottom-up rows; converted to top-down rows here.
  const int x = int(min_x), gl_y = int(float(fb_h) - max_y), w = int(max_x - min_x), h = int(max_y - min_y);
  return PxRect{x, fb_h - gl_y - h, x + w, fb_h - gl_y}.intersect(PxRect{0, 0, fb_w, fb_h});
}

PxRect drawn_box(const ImDrawCmd& cmd, const ImDrawList& list, const ImDrawData& dd, int fb_w, int fb_h) {
  const PxRect clip = scissor_box(cmd, dd, fb_w, fb_h);
  if (clip.empty() || cmd.ElemCount == 0) return {};
  float min_x = 1e30f, min_y = 1e30f, max_x = -1e30f, max_y = -1e30f;
  const ImDrawIdx* idx = list.IdxBuffer.Data + cmd.IdxOffset;
  const ImDrawVert* vtx = list.VtxBuffer.Data + cmd.VtxOffset;
  for (unsigned i = 0; i < cmd.ElemCount; ++i) {
    const ImVec2 p = vtx[idx[i]].pos;
    min_x = std::min(min_x, p.x), min_y = std::min(min_y, p.y), max_x = std::max(max_x, p.x), max_y = std::max(max_y, p.y);
  }
  // GL covers the pixels whose centres (x + 0.5) lie in a triangle, so inside its vertices'
  // box: x in [ceil(min - 0.5), floor(max - 0.5)]; 1/64 pixel of slack for the rasteriser's
  // snapping of vertices to its subpixel grid. Adjacent windows (one ends at x = 875, the next
  // starts there) do not overlap.
  const ImVec2 off = dd.DisplayPos, scale = dd.FramebufferScale;
  const float e = 0.5f + 1.0f / 64;
  const PxRect verts{int(std::ceil((min_x - off.x) * scale.x - e)), int(std::ceil((min_y - off.y) * scale.y - e)),
                     int(std::floor((max_x - off.x) * scale.x - 0.5f + 1.0f / 64)) + 1,
                     int(std::floor((max_y - off.y) * scale.y - 0.5f + 1.0f / 64)) + 1};
  return clip.intersect(verts);
}

bool DrawDataTracker::Cmd::operator==(const Cmd& o) const {
  return box == o.box && texture == o.texture && vtx_offset == o.vtx_offset && idx_offset == o.idx_offset &&
         elem_count == o.elem_count && callback == o.callback && callback_data == o.callback_data;
}

bool DrawDataTracker::List::same_content(const List& o) const {
  // ImDrawVert is three packed fields (pos, uv, col) with no padding: bytes compare values.
  static_assert(sizeof(ImDrawVert) == 2 * sizeof(ImVec2) + sizeof(ImU32), "ImDrawVert has padding");
  return owner == o.owner && cmd == o.cmd && vtx.size() == o.vtx.size() && idx == o.idx &&
         std::memcmp(vtx.data(), o.vtx.data(), vtx.size() * sizeof(ImDrawVert)) == 0;
}

DrawDataTracker::List DrawDataTracker::snapshot(const ImDrawList& l, const ImDrawData& dd, int fb_w, int fb_h) {
  List s;
  s.owner = l._OwnerName ? l._OwnerName : "";
  s.vtx.assign(l.VtxBuffer.begin(), l.VtxBuffer.end());
  s.idx.assign(l.IdxBuffer.begin(), l.IdxBuffer.end());
  s.cmd.reserve(size_t(l.CmdBuffer.Size));
  for (const ImDrawCmd& c : l.CmdBuffer) {
    const PxRect box = scissor_box(c, dd, fb_w, fb_h);
    s.cmd.push_back({box, c.TextureId, c.VtxOffset, c.IdxOffset, c.ElemCount, c.UserCallback, c.UserCallbackData});
    s.bounds = s.bounds.unite(drawn_box(c, l, dd, fb_w, fb_h));
  }
  return s;
}

ComposePlan DrawDataTracker::plan(const ImDrawData& dd, const char* view_owner, int fb_w, int fb_h) {
  ComposePlan p;
  pending_.clear();
  view_pending_ = List{};
  pending_w_ = fb_w, pending_h_ = fb_h;
  if (dd.FramebufferScale.x != 1 || dd.FramebufferScale.y != 1 || fb_w <= 0 || fb_h <= 0) return p;
  for (int i = 0; i < dd.CmdListsCount; ++i) {
    const ImDrawList& l = *dd.CmdLists[i];
    if (l._OwnerName && std::strcmp(l._OwnerName, view_owner) == 0) {
      p.view_list = i;
      view_pending_ = snapshot(l, dd, fb_w, fb_h);
      p.view = view_pending_.bounds;
    } else {
      pending_.push_back(snapshot(l, dd, fb_w, fb_h));
    }
  }
  if (p.view_list < 0) return p;
  for (const List& l : pending_)
    if (l.bounds.intersects(p.view)) return p;
  p.composable = true;
  const PxRect all{0, 0, fb_w, fb_h};
  bool same_lists = fb_w == fb_w_ && fb_h == fb_h_ && held_.size() == pending_.size();
  for (size_t i = 0; same_lists && i < held_.size(); ++i) same_lists = held_[i].owner == pending_[i].owner;
  if (!same_lists) {
    // Lists came, went or changed order (the z-order the cache was drawn in): redraw it all.
    p.damage = all;
    return p;
  }
  for (size_t i = 0; i < held_.size(); ++i)
    if (!held_[i].same_content(pending_[i])) p.damage = p.damage.unite(held_[i].bounds).unite(pending_[i].bounds);
  p.view_same = view_held_valid_ && view_held_.same_content(view_pending_) && view_held_.bounds == view_pending_.bounds;
  return p;
}

void DrawDataTracker::commit() {
  held_.swap(pending_);
  view_held_valid_ = !view_pending_.owner.empty();
  std::swap(view_held_, view_pending_);
  view_pending_ = List{};
  fb_w_ = pending_w_, fb_h_ = pending_h_;
  pending_.clear();
}

void clip_list_to(ImDrawList& list, const ImDrawData& dd, const PxRect& box, int fb_w, int fb_h) {
  const ImVec2 off = dd.DisplayPos;
  for (ImDrawCmd& c : list.CmdBuffer) {
    if (c.UserCallback) continue;
    const PxRect r = scissor_box(c, dd, fb_w, fb_h).intersect(box);
    // Back to ImGui's coordinates (scale 1): the backend's arithmetic then gives exactly `r`.
    c.ClipRect = r.empty() ? ImVec4(0, 0, 0, 0)
                           : ImVec4(float(r.x0) + off.x, float(r.y0) + off.y, float(r.x1) + off.x, float(r.y1) + off.y);
  }
}

}  // namespace tauview::ui
