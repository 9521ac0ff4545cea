// The TF presets of the editor's Preset menu. Most are built relative to the data window (the
// first is the volume's own default TF); the "(Slicer)" CT presets are 3D Slicer's volume
// property presets in Hounsfield units. The CT presets carry lighting as Slicer's do (shade,
// ambient, diffuse, specular, specular power): choosing one turns lighting on with those
// coefficients. ParaView's JSON presets have no lighting, so a TF file never changes it.
#pragma once

#include <optional>

#include "lighting.h"
#include "tf_editor_model.h"
#include "transfer_function.h"

namespace tauview::ui {

const char* const* tf_preset_names(int& count);
// index 0 (or one out of range): volume_default.
TransferFunction tf_preset(int index, DataWindow w, const TransferFunction& volume_default);
// What choosing a preset does: replaces the editor's TF over its current window (one undo step).
void apply_tf_preset(TfEditorModel& m, int index, const TransferFunction& volume_default);

// A preset's lighting, as a Slicer volume property holds it.
struct PresetLighting {
  bool shade = false;
  double ambient = 0.1, diffuse = 0.7, specular = 0.2, specular_power = 10;
};
// The lighting preset `index` carries (the CT presets), or nullopt (the others leave it).
std::optional<PresetLighting> tf_preset_lighting(int index);
// What choosing a preset does to the lighting: one with lighting sets shading on or off and
// the four coefficients (the light's direction stays); others leave `s`. Returns whether it
// changed anything.
bool apply_preset_lighting(Shading& s, int index);

// The Slicer presets are in HU. The data value of HU 0: 0 for data whose window reaches below
// -200 (signed CT, in HU), else 1024 (unsigned CT numbers, HU + 1024, as ct_head stores).
double hu_zero(DataWindow w);

}  // namespace tauview::ui
