// The Rendering panel's controls as functions of the settings they edit (the viewer's live
// Settings, settings.h), and the scene parameters and request derived from them. The widgets only
// call these, so tests check without a window that each control (method, sample distance, table
// size, threshold, ERT, ESS, threads, ISA, resolution, voxel layout, Shade) reaches the scene
// snapshot or the RenderOptions.
#pragma once

#include <cstdint>
#include <memory>

#include "render.h"
#include "render_size.h"
#include "render_thread.h"
#include "scene_builder.h"
#include "settings.h"
#include "tf_editor_model.h"

namespace tauview::ui {

// The ERT checkbox switches between the renderer's default cut-off and none.
inline constexpr float kErtOn = 0.004f;
bool early_termination(const EngineSettings& e);
void set_early_termination(EngineSettings& e, bool on);

// The sample distance slider, in grid units (never below 0.01).
void set_sample_distance(SceneSettings& s, double step);

// The threads slider shows the count in use: 0 (all) shows the hardware's.
int threads_shown(const EngineSettings& e, int hardware_threads);

// The resolution slider, in percent of the view's pixels.
int resolution_percent(float resolution);
float resolution_from_percent(int percent);

// The threshold checkbox: on puts the threshold at a tenth of the data window, off removes it
// (one undo step either way).
void set_threshold_enabled(TfEditorModel& m, bool on);

// The voxel layout: the redundant one (each cell's 8 corners together, one load per sample) is
// faster but takes 8 samples per cell, 8x the plain samples' memory
// (PreparedVolume::redundant_bytes). `automatic` takes it when plain + redundant need under a quarter of RAM.
enum class LayoutMode { automatic, plain, redundant };
inline constexpr int kLayoutModeCount = 3;
const char* layout_mode_label(LayoutMode m);
Layout choose_layout(LayoutMode mode, uint64_t plain_bytes, uint64_t redundant_bytes, uint64_t ram_bytes);
// The machine's physical memory (0 when unknown: then automatic takes plain).
uint64_t physical_memory_bytes();

// The parameters of the next scene snapshot, derived from the settings: their scene part with
// the editor's threshold and window (the editor owns those: they have undo), and lighting tables
// when Settings::shading.on (the Shade checkbox: one field, which the request's lighting and the
// scene's tables both follow).
SceneParams scene_params_for(const Settings& s, const TfEditorModel& tf);

// The request for a built scene: the panel's options (ERT, ESS, threads, ISA), the method the
// scene was built for, and the size to render.
RenderRequest make_render_request(std::shared_ptr<const Scene> scene, Method method,
                                  const RenderOptions& panel, RenderSize size, const Camera& camera,
                                  uint64_t tag);

}  // namespace tauview::ui
