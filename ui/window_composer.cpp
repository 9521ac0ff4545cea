#include "window_composer.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "imgui_impl_opengl3.h"

namespace tauview::ui {

namespace {

// GL's scissor and blit boxes count rows from the bottom; PxRect from the top.
void scissor(const PxRect& r, int fb_h) { gl::Scissor(r.x0, fb_h - r.y1, r.x1 - r.x0, r.y1 - r.y0); }

void clear_box(const PxRect& r, std::array<float, 3> bg, int fb_h) {
  gl::Enable(GL_SCISSOR_TEST);
  scissor(r, fb_h);
  gl::ClearColor(bg[0], bg[1], bg[2], 1);
  gl::Clear(GL_COLOR_BUFFER_BIT);
  gl::Disable(GL_SCISSOR_TEST);
}

// ImGui's backend draws a draw data's lists in order; this one holds a subset of `dd`'s.
struct SubDrawData {
  ImDrawData data;
  std::vector<ImDrawList*> lists;
  explicit SubDrawData(const ImDrawData& dd) : data(dd) {}
  ImDrawData* get() {
    data.CmdLists = lists.data();
    data.CmdListsCount = int(lists.size());
    data.TotalVtxCount = data.TotalIdxCount = 0;
    for (ImDrawList* l : lists) data.TotalVtxCount += l->VtxBuffer.Size, data.TotalIdxCount += l->IdxBuffer.Size;
    return &data;
  }
};

// Redraws the bound framebuffer inside `damage` only: a cleared box and every list of `rest`
// clipped to it, in the same order as a whole redraw, so the box gets the pixels a whole redraw
// would. The lists' clip rectangles are restored as ImGui made them.
void redraw_damage(SubDrawData& rest, const ImDrawData& dd, const PxRect& damage, std::array<float, 3> bg, int fb_w,
                   int fb_h) {
  clear_box(damage, bg, fb_h);
  std::vector<ImVec4> clips;
  for (ImDrawList* l : rest.lists)
    for (const ImDrawCmd& cmd : l->CmdBuffer) clips.push_back(cmd.ClipRect);
  for (ImDrawList* l : rest.lists) clip_list_to(*l, dd, damage, fb_w, fb_h);
  ImGui_ImplOpenGL3_RenderDrawData(rest.get());
  size_t k = 0;
  for (ImDrawList* l : rest.lists)
    for (ImDrawCmd& cmd : l->CmdBuffer) cmd.ClipRect = clips[k++];
}

}  // namespace

WindowComposer::~WindowComposer() {
  if (!gl::DeleteTextures) return;
  release(cache_);
  release(check_);
}

bool WindowComposer::ensure(Target& t, int w, int h) {
  if (t.tex && t.w == w && t.h == h) return false;
  if (!t.tex) gl::GenTextures(1, &t.tex), gl::GenFramebuffers(1, &t.fbo);
  GLint prev_tex = 0, prev_fbo = 0;
  gl::GetIntegerv(GL_TEXTURE_BINDING_2D, &prev_tex);
  gl::GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prev_fbo);
  gl::BindTexture(GL_TEXTURE_2D, t.tex);
  gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl::BindFramebuffer(GL_FRAMEBUFFER, t.fbo);
  gl::FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.tex, 0);
  gl::BindFramebuffer(GL_FRAMEBUFFER, GLuint(prev_fbo));
  gl::BindTexture(GL_TEXTURE_2D, GLuint(prev_tex));
  t.w = w, t.h = h;
  return true;
}

void WindowComposer::release(Target& t) {
  if (t.fbo) gl::DeleteFramebuffers(1, &t.fbo);
  if (t.tex) gl::DeleteTextures(1, &t.tex);
  t = Target{};
}

void WindowComposer::set_enabled(bool on) {
  if (on == enabled_) return;
  enabled_ = on;
  tracker_.reset();
  if (!on && gl::DeleteTextures) release(cache_);
}

void WindowComposer::set_window_keeps_pixels(bool on) {
  if (on == keep_window_) return;
  keep_window_ = on;
  tracker_.reset();
  if (on && gl::DeleteTextures) release(cache_);
}

void WindowComposer::draw_whole(ImDrawData& dd, std::array<float, 3> bg, int fb_w, int fb_h) {
  gl::Viewport(0, 0, fb_w, fb_h);
  gl::Disable(GL_SCISSOR_TEST);
  gl::ClearColor(bg[0], bg[1], bg[2], 1);
  gl::Clear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(&dd);
}

WindowComposer::Result WindowComposer::draw(ImDrawData& dd, const char* view_owner, bool view_opaque,
                                            std::array<float, 3> bg, int fb_w, int fb_h, bool view_changed) {
  Result res;
  GLint out_fbo = 0;
  gl::GetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &out_fbo);
  if (bg != cache_background_) tracker_.reset(), cache_background_ = bg;
  const ComposePlan plan = enabled_ ? tracker_.plan(dd, view_owner, fb_w, fb_h) : ComposePlan{};
  if (!plan.composable) {
    draw_whole(dd, bg, fb_w, fb_h);
    // The window now holds this frame, not what the tracker last saw: redraw it all next time.
    if (keep_window_) tracker_.reset();
    return res;
  }
  if (keep_window_) return draw_in_window(dd, plan, view_opaque, view_changed, bg, GLuint(out_fbo), fb_w, fb_h);
  SubDrawData rest(dd), view(dd);
  for (int i = 0; i < dd.CmdListsCount; ++i) (i == plan.view_list ? view : rest).lists.push_back(dd.CmdLists[i]);
  const PxRect all{0, 0, fb_w, fb_h};
  const PxRect damage = ensure(cache_, fb_w, fb_h) ? all : plan.damage;
  gl::Viewport(0, 0, fb_w, fb_h);
  if (!damage.empty()) {
    gl::BindFramebuffer(GL_FRAMEBUFFER, cache_.fbo);
    redraw_damage(rest, dd, damage, bg, fb_w, fb_h);
    res.cache_px = damage.area();
  }
  tracker_.commit();

  // The window: the cache around the view, then the view's list, over a clear only when the
  // view's list does not cover its box (llvmpipe clears a whole window by tiles, cheaply, but a
  // scissored clear of the view's box is a 2-3 ms fill).
  gl::BindFramebuffer(GL_FRAMEBUFFER, GLuint(out_fbo));
  gl::Disable(GL_SCISSOR_TEST);
  if (!view_opaque) {
    gl::ClearColor(bg[0], bg[1], bg[2], 1);
    gl::Clear(GL_COLOR_BUFFER_BIT);
  }
  gl::BindFramebuffer(GL_READ_FRAMEBUFFER, cache_.fbo);
  gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(out_fbo));
  const PxRect& v = plan.view;
  const PxRect strips[4] = {{0, 0, fb_w, v.y0}, {0, v.y1, fb_w, fb_h}, {0, v.y0, v.x0, v.y1}, {v.x1, v.y0, fb_w, v.y1}};
  for (const PxRect& s : strips) {
    if (s.empty()) continue;
    gl::BlitFramebuffer(s.x0, fb_h - s.y1, s.x1, fb_h - s.y0, s.x0, fb_h - s.y1, s.x1, fb_h - s.y0, GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
  }
  gl::BindFramebuffer(GL_FRAMEBUFFER, GLuint(out_fbo));
  ImGui_ImplOpenGL3_RenderDrawData(view.get());
  res.composed = true;
  if (self_check_) check_against(dd, bg, plan.view, GLuint(out_fbo), fb_w, fb_h);
  return res;
}

WindowComposer::Result WindowComposer::draw_in_window(ImDrawData& dd, const ComposePlan& plan, bool view_opaque,
                                                      bool view_changed, std::array<float, 3> bg, GLuint out_fbo,
                                                      int fb_w, int fb_h) {
  // As the cache's redraw below, but in the window: it still holds the last frame (the tracker
  // reset whenever it may not: a new size, a frame drawn whole, another background).
  Result res;
  SubDrawData rest(dd), view(dd);
  for (int i = 0; i < dd.CmdListsCount; ++i) (i == plan.view_list ? view : rest).lists.push_back(dd.CmdLists[i]);
  gl::BindFramebuffer(GL_FRAMEBUFFER, out_fbo);
  gl::Viewport(0, 0, fb_w, fb_h);
  if (!plan.damage.empty()) {
    redraw_damage(rest, dd, plan.damage, bg, fb_w, fb_h);
    res.cache_px = plan.damage.area();
  }
  tracker_.commit();
  // The view's list is drawn when it or its texture changed, or the damage's clear reached its
  // box (661k pixels for an 875x756 view: about 3 ms of llvmpipe on a frame that only moved the
  // pointer over the panel); over a clear of its box only when it does not cover the box itself.
  if (view_changed || !plan.view_same || plan.damage.intersects(plan.view)) {
    if (!view_opaque) clear_box(plan.view, bg, fb_h);
    ImGui_ImplOpenGL3_RenderDrawData(view.get());
    res.view_drawn = true;
  }
  res.composed = true;
  if (self_check_) check_against(dd, bg, plan.view, out_fbo, fb_w, fb_h);
  return res;
}

void WindowComposer::check_against(ImDrawData& dd, std::array<float, 3> bg, const PxRect& view, GLuint out_fbo,
                                   int fb_w, int fb_h) {
  // Against a whole redraw of the same frame: in the window for the view's box (drawn there
  // directly either way), and into a texture like the cache for the rest. A whole redraw into
  // the window itself differs from any texture by 1/255 in a few dozen pixels of the side
  // panel (Mesa rasterises window framebuffers upside down), which is no fault of the cache.
  const size_t n = size_t(fb_w) * fb_h * 4;
  std::vector<uint8_t> composed(n), whole_window(n), whole_texture(n);
  gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl::BindFramebuffer(GL_FRAMEBUFFER, out_fbo);
  gl::ReadPixels(0, 0, fb_w, fb_h, GL_RGBA, GL_UNSIGNED_BYTE, composed.data());
  ensure(check_, fb_w, fb_h);
  gl::BindFramebuffer(GL_FRAMEBUFFER, check_.fbo);
  draw_whole(dd, bg, fb_w, fb_h);
  gl::ReadPixels(0, 0, fb_w, fb_h, GL_RGBA, GL_UNSIGNED_BYTE, whole_texture.data());
  gl::BindFramebuffer(GL_FRAMEBUFFER, out_fbo);
  draw_whole(dd, bg, fb_w, fb_h);  // what is shown
  gl::ReadPixels(0, 0, fb_w, fb_h, GL_RGBA, GL_UNSIGNED_BYTE, whole_window.data());
  long differ = 0, first = -1;
  int max_diff = 0;
  for (int gy = 0; gy < fb_h; ++gy)
    for (int x = 0; x < fb_w; ++x) {
      const int y = fb_h - 1 - gy;  // rows read bottom-up; PxRect counts from the top
      const bool in_view = x >= view.x0 && x < view.x1 && y >= view.y0 && y < view.y1;
      const size_t i = (size_t(gy) * fb_w + x) * 4;
      // (With the window as the cache everything was drawn in the window.)
      const std::vector<uint8_t>& ref = in_view || keep_window_ ? whole_window : whole_texture;
      int d = 0;
      for (size_t ch = 0; ch < 3; ++ch) d = std::max(d, std::abs(int(composed[i + ch]) - int(ref[i + ch])));  // RGB
      if (d == 0) continue;
      if (first < 0) first = long(y) * fb_w + x;
      ++differ, max_diff = std::max(max_diff, d);
    }
  ++checked_;
  if (differ) {
    ++differing_;
    std::fprintf(stderr, "ui check: frame %ld: %ld pixels differ from a whole redraw (up to %d/255, first at x %ld, y %ld)\n",
                 checked_, differ, max_diff, first % fb_w, first / fb_w);
  } else if (checked_ == 1 || checked_ % 64 == 0) {
    std::fprintf(stderr, "ui check: %ld composed frames, all equal to a whole redraw\n", checked_);
  }
}

}  // namespace tauview::ui
