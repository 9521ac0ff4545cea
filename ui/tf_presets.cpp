#include "tf_presets.h"

#include <algorithm>
#include <vector>

namespace tauview::ui {

namespace {

// [SECTION] 3D Slicer's CT presets
// Points quoted from Slicer's Modules/Loadable/VolumeRendering/Resources/presets.xml
// (scalarOpacity: HU, opacity; colorTransfer: HU, r, g, b), with its lighting attributes.
struct SlicerPreset {
  const char* name;
  std::vector<OpacityPoint> opacity;
  std::vector<ColorPoint> color;
  PresetLighting lighting;
};

const std::vector<SlicerPreset>& slicer_presets() {
  static const std::vector<SlicerPreset> p = {
      {"CT-AAA (Slicer)",
       {{-3024, 0}, {143.556, 0}, {166.222, 0.686275}, {214.389, 0.696078}, {419.736, 0.833333}, {3071, 0.803922}},
       {{-3024, 0, 0, 0},
        {143.556, 0.615686, 0.356863, 0.184314},
        {166.222, 0.882353, 0.603922, 0.290196},
        {214.389, 1, 1, 1},
        {419.736, 1, 0.937033, 0.954531},
        {3071, 0.827451, 0.658824, 1}},
       {true, 0.1, 0.9, 0.2, 10}},
      {"CT-Bone (Slicer)",
       {{-3024, 0}, {-16.4458, 0}, {641.385, 0.715686}, {3071, 0.705882}},
       {{-3024, 0, 0, 0}, {-16.4458, 0.729412, 0.254902, 0.301961}, {641.385, 0.905882, 0.815686, 0.552941}, {3071, 1, 1, 1}},
       {true, 0.1, 0.9, 0.2, 10}},
      {"CT-Muscle (Slicer)",
       {{-3024, 0}, {-155.407, 0}, {217.641, 0.676471}, {419.736, 0.833333}, {3071, 0.803922}},
       {{-3024, 0, 0, 0},
        {-155.407, 0.54902, 0.25098, 0.14902},
        {217.641, 0.882353, 0.603922, 0.290196},
        {419.736, 1, 0.937033, 0.954531},
        {3071, 0.827451, 0.658824, 1}},
       {true, 0.1, 0.9, 0.2, 10}},
  };
  return p;
}

// The relative presets, then Slicer's.
constexpr int kRelativeCount = 6;
constexpr int kBoneCt = 4;

template <class P>
double lerp_at(const std::vector<P>& pts, double s, double P::*field) {
  if (s <= pts.front().s) return pts.front().*field;
  if (s >= pts.back().s) return pts.back().*field;
  auto hi = std::upper_bound(pts.begin(), pts.end(), s, [](double v, const P& p) { return v < p.s; });
  auto lo = hi - 1;
  const double t = (s - lo->s) / (hi->s - lo->s);
  return (*lo).*field + t * ((*hi).*field - (*lo).*field);
}

// The points of `pts` shifted by `offset`, cut to [w.lo, w.hi] with end points interpolated
// there: the same function over the window (a TF is constant beyond its ends anyway).
template <class P, class Make>
std::vector<P> clip(const std::vector<P>& pts, double offset, DataWindow w, Make make) {
  std::vector<P> shifted = pts;
  for (P& p : shifted) p.s += offset;
  std::vector<P> out{make(shifted, w.lo)};
  for (const P& p : shifted)
    if (p.s > w.lo && p.s < w.hi) out.push_back(p);
  out.push_back(make(shifted, w.hi));
  return out;
}

TransferFunction slicer_tf(const SlicerPreset& sp, DataWindow w) {
  const double off = hu_zero(w);
  TransferFunction tf;
  tf.opacity = clip(sp.opacity, off, w, [](const std::vector<OpacityPoint>& p, double s) {
    return OpacityPoint{s, lerp_at(p, s, &OpacityPoint::a)};
  });
  tf.color = clip(sp.color, off, w, [](const std::vector<ColorPoint>& p, double s) {
    return ColorPoint{s, lerp_at(p, s, &ColorPoint::r), lerp_at(p, s, &ColorPoint::g), lerp_at(p, s, &ColorPoint::b)};
  });
  return tf;
}

}  // namespace

double hu_zero(DataWindow w) { return w.lo < -200 ? 0.0 : 1024.0; }

const char* const* tf_preset_names(int& count) {
  static const std::vector<const char*> names = [] {
    std::vector<const char*> n = {"Volume default",   "Grayscale ramp", "Cool to warm",
                                  "Foliage and wood", "Bone (CT)",      "Iso shell"};
    for (const SlicerPreset& p : slicer_presets()) n.push_back(p.name);
    return n;
  }();
  count = int(names.size());
  return names.data();
}

TransferFunction tf_preset(int index, DataWindow w, const TransferFunction& volume_default) {
  auto at = [&](double f) { return w.lo + f * (w.hi - w.lo); };
  TransferFunction tf;
  switch (index) {
    case 1:
      tf.opacity = {{at(0), 0}, {at(0.1), 0}, {at(1), 0.6}};
      tf.color = {{at(0), 0, 0, 0}, {at(1), 1, 1, 1}};
      break;
    case 2:
      tf.opacity = {{at(0), 0}, {at(0.15), 0}, {at(0.5), 0.15}, {at(1), 0.7}};
      tf.color = {
          {at(0), 0.23, 0.30, 0.75}, {at(0.5), 0.87, 0.87, 0.87}, {at(1), 0.71, 0.02, 0.15}};
      break;
    case 3:
      tf.opacity = {{at(0), 0},
                    {at(40 / 255.0), 0},
                    {at(60 / 255.0), 0.05},
                    {at(120 / 255.0), 0.2},
                    {at(1), 0.5}};
      tf.color = {{at(0), 0.2, 0.6, 0.2},
                  {at(100 / 255.0), 0.4, 0.8, 0.3},
                  {at(150 / 255.0), 0.6, 0.4, 0.2},
                  {at(1), 1.0, 0.85, 0.6}};
      break;
    case kBoneCt:
      tf.opacity = {{at(0), 0},       {at(0.3), 0},   {at(0.4), 0.08},
                    {at(0.55), 0.02}, {at(0.7), 0.8}, {at(1), 0.95}};
      tf.color = {{at(0), 0.6, 0.25, 0.2},
                  {at(0.45), 0.9, 0.55, 0.45},
                  {at(0.7), 0.95, 0.9, 0.8},
                  {at(1), 1, 1, 1}};
      break;
    case 5:
      tf.opacity = {{at(0), 0}, {at(0.45), 0}, {at(0.5), 0.9}, {at(0.55), 0}, {at(1), 0}};
      tf.color = {{at(0), 1, 0.8, 0.4}, {at(1), 1, 0.8, 0.4}};
      break;
    default:
      if (index >= kRelativeCount && index < kRelativeCount + int(slicer_presets().size()))
        return slicer_tf(slicer_presets()[size_t(index - kRelativeCount)], w);
      return volume_default;
  }
  return tf;
}

void apply_tf_preset(TfEditorModel& m, int index, const TransferFunction& volume_default) {
  m.set_tf(tf_preset(index, m.window(), volume_default), m.window());
}

std::optional<PresetLighting> tf_preset_lighting(int index) {
  // Bone (CT) lights as Slicer's CT-Bone does.
  if (index == kBoneCt) return PresetLighting{true, 0.1, 0.9, 0.2, 10};
  if (index >= kRelativeCount && index < kRelativeCount + int(slicer_presets().size()))
    return slicer_presets()[size_t(index - kRelativeCount)].lighting;
  return std::nullopt;
}

bool apply_preset_lighting(Shading& s, int index) {
  const auto l = tf_preset_lighting(index);
  if (!l) return false;
  const Shading before = s;
  s.on = l->shade;
  s.ambient = l->ambient, s.diffuse = l->diffuse, s.specular = l->specular, s.specular_power = l->specular_power;
  return s.on != before.on || s.ambient != before.ambient || s.diffuse != before.diffuse ||
         s.specular != before.specular || s.specular_power != before.specular_power;
}

}  // namespace tauview::ui
