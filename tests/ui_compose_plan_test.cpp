// The window composer's plan (ui/compose_plan.h), from real ImGui frames built without a window
// or GL: which region of the cached UI must be redrawn, and when the cache may not be used.
// The GL side (that a composed frame equals a whole redraw pixel for pixel) is checked in the
// e2e test with TAUVIEW_UI_CHECK=1.
#include <gtest/gtest.h>

#include <string>

#include "compose_plan.h"
#include "imgui.h"

namespace tauview::ui {
namespace {

constexpr int kW = 400, kH = 300;

class ComposePlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(kW, kH);
    io.DeltaTime = 1.0f / 60;
    unsigned char* px = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&px, &w, &h);
    io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(intptr_t(1)));
    ImGui::GetStyle().WindowBorderSize = 0;  // as the viewer's style: no border over the view's edge
  }
  void TearDown() override { ImGui::DestroyContext(); }

  // One UI frame: a view window (left half, a filled rectangle as its image), a panel window
  // (right half, one line of text) and, if asked, a small window at `popup`.
  ImDrawData& frame(const std::string& panel_text, const ImVec2* popup = nullptr, float fb_scale = 1,
                    ImU32 view_colour = IM_COL32(200, 100, 50, 255)) {
    ImGui::GetIO().DisplayFramebufferScale = ImVec2(fb_scale, fb_scale);
    ImGui::NewFrame();
    const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                   ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(kW / 2, kH));
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
    ImGui::Begin("##view", nullptr, fixed | ImGuiWindowFlags_NoBackground);
    ImGui::PopStyleVar();
    ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(0, 0), ImVec2(kW / 2, kH), view_colour);
    ImGui::End();
    ImGui::SetNextWindowPos(ImVec2(kW / 2, 0));
    ImGui::SetNextWindowSize(ImVec2(kW / 2, kH));
    ImGui::Begin("##panel", nullptr, fixed);
    ImGui::TextUnformatted(panel_text.c_str());
    ImGui::End();
    if (popup) {
      ImGui::SetNextWindowPos(*popup);
      ImGui::SetNextWindowSize(ImVec2(60, 40));
      ImGui::Begin("##popup", nullptr, fixed & ~ImGuiWindowFlags_NoBringToFrontOnFocus);
      ImGui::TextUnformatted("popup");
      ImGui::End();
    }
    ImGui::Render();
    return *ImGui::GetDrawData();
  }
  ComposePlan plan(ImDrawData& dd, int w = kW, int h = kH) { return tracker_.plan(dd, "##view", w, h); }

  DrawDataTracker tracker_;
};

TEST_F(ComposePlanTest, FirstFrameRedrawsAllThenNothingWhileUnchanged) {
  ComposePlan p = plan(frame("hello"));
  ASSERT_TRUE(p.composable);
  EXPECT_EQ(p.view, (PxRect{0, 0, kW / 2, kH}));
  EXPECT_EQ(p.damage, (PxRect{0, 0, kW, kH}));
  tracker_.commit();
  for (int i = 0; i < 3; ++i) {
    p = plan(frame("hello"));
    ASSERT_TRUE(p.composable);
    EXPECT_TRUE(p.damage.empty()) << "frame " << i;
    tracker_.commit();
  }
}

TEST_F(ComposePlanTest, TheViewListIsSameOnlyWhenItAndTheFramebufferAreUnchanged) {
  // With the window as the cache an unchanged view list (and texture) is not drawn again.
  EXPECT_FALSE(plan(frame("hello")).view_same) << "nothing committed yet";
  tracker_.commit();
  ComposePlan p = plan(frame("hello"));
  EXPECT_TRUE(p.view_same);
  tracker_.commit();
  p = plan(frame("changed panel"));
  EXPECT_TRUE(p.view_same) << "a panel change leaves the view's list alone";
  EXPECT_FALSE(p.damage.intersects(p.view));
  tracker_.commit();
  p = plan(frame("changed panel", nullptr, 1, IM_COL32(10, 20, 30, 255)));
  EXPECT_FALSE(p.view_same) << "the view's list drew another colour";
  tracker_.commit();
  EXPECT_TRUE(plan(frame("changed panel", nullptr, 1, IM_COL32(10, 20, 30, 255))).view_same);
  tracker_.commit();
  EXPECT_FALSE(plan(frame("changed panel", nullptr, 1, IM_COL32(10, 20, 30, 255)), kW + 8, kH).view_same)
      << "another framebuffer size";
  tracker_.reset();
  EXPECT_FALSE(plan(frame("changed panel", nullptr, 1, IM_COL32(10, 20, 30, 255))).view_same) << "after reset";
}

TEST_F(ComposePlanTest, AChangedPanelIsRedrawnOnlyInThePanel) {
  plan(frame("hello"));
  tracker_.commit();
  const ComposePlan p = plan(frame("hello, world"));
  ASSERT_TRUE(p.composable);
  ASSERT_FALSE(p.damage.empty());
  EXPECT_GE(p.damage.x0, kW / 2);  // the panel's half only
  EXPECT_LE(p.damage.x1, kW);
  // Not committed (the cache was not redrawn): the same change is still pending next frame.
  EXPECT_FALSE(plan(frame("hello, world")).damage.empty());
}

TEST_F(ComposePlanTest, AWindowOverTheViewIsDrawnWhole) {
  plan(frame("hello"));
  tracker_.commit();
  const ImVec2 over_view(150, 100), over_panel(300, 100);
  EXPECT_FALSE(plan(frame("hello", &over_view)).composable);
  // A new window away from the view changes the lists: the cache is redrawn whole.
  ComposePlan p = plan(frame("hello", &over_panel));
  ASSERT_TRUE(p.composable);
  EXPECT_EQ(p.damage, (PxRect{0, 0, kW, kH}));
  // The frames drawn whole did not touch the cache: once the popup is gone, nothing is due.
  plan(frame("hello", &over_view));
  p = plan(frame("hello"));
  ASSERT_TRUE(p.composable);
  EXPECT_TRUE(p.damage.empty());
}

TEST_F(ComposePlanTest, ResizeRedrawsAllAndAFramebufferScaleIsNotComposed) {
  plan(frame("hello"));
  tracker_.commit();
  EXPECT_EQ(plan(frame("hello"), kW, kH + 1).damage, (PxRect{0, 0, kW, kH + 1}));
  EXPECT_FALSE(plan(frame("hello", nullptr, 2)).composable);
}

TEST(ComposePlan, ScissorBoxIsTheOpenGl3BackendsArithmetic) {
  ImDrawData dd;
  dd.DisplayPos = ImVec2(0, 0);
  dd.FramebufferScale = ImVec2(1, 1);
  ImDrawCmd c;
  c.ClipRect = ImVec4(10.5f, 20.25f, 30.7f, 40.9f);
  // glScissor(int(10.5), int(100 - 40.9), int(20.2), int(20.65)) = (10, 59, 20, 20): rows 21..40.
  EXPECT_EQ(scissor_box(c, dd, 200, 100), (PxRect{10, 21, 30, 41}));
  c.ClipRect = ImVec4(-5, -5, 500, 500);
  EXPECT_EQ(scissor_box(c, dd, 200, 100), (PxRect{0, 0, 200, 100}));
  c.ClipRect = ImVec4(30, 10, 30, 50);  // empty: the backend skips it
  EXPECT_TRUE(scissor_box(c, dd, 200, 100).empty());
}

TEST(ComposePlan, DrawnBoxHoldsThePixelCentresItsTrianglesCover) {
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  unsigned char* px = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&px, &w, &h);
  ImDrawList list(ImGui::GetDrawListSharedData());
  list._ResetForNewFrame();
  list.PushClipRect(ImVec2(0, 0), ImVec2(200, 100));
  list.PushTextureID(ImTextureID(nullptr));
  list.AddRectFilled(ImVec2(10, 20), ImVec2(30, 40), IM_COL32_WHITE);  // centres 10.5..29.5
  ImDrawData dd;
  dd.DisplayPos = ImVec2(0, 0);
  dd.FramebufferScale = ImVec2(1, 1);
  EXPECT_EQ(drawn_box(list.CmdBuffer[0], list, dd, 200, 100), (PxRect{10, 20, 30, 40}));
  // Narrowed to a box, the command's scissor is that box's part of it; outside it, nothing.
  clip_list_to(list, dd, PxRect{20, 0, 100, 30}, 200, 100);
  EXPECT_EQ(scissor_box(list.CmdBuffer[0], dd, 200, 100), (PxRect{20, 0, 100, 30}));
  clip_list_to(list, dd, PxRect{150, 50, 200, 100}, 200, 100);
  EXPECT_TRUE(scissor_box(list.CmdBuffer[0], dd, 200, 100).empty());
  list._ClearFreeMemory();
  ImGui::DestroyContext();
}

}  // namespace
}  // namespace tauview::ui
