# The viewer: a GL-free model (always built, so the TSan pass without the UI still tests the
# render thread) and, with TAUVIEW_BUILD_UI, the GL display and the ImGui application.

# [SECTION] Viewer model: TF editor, arcball, render thread, scene building, loading, and the
# viewer's state and controller (no GL)
add_library(tauview_viewer_model STATIC
  arcball.cpp
  frame_governor.cpp
  frame_log.cpp
  refinement.cpp
  render_loop.cpp
  render_settings.cpp
  render_thread.cpp
  scene_builder.cpp
  status_line.cpp
  tf_editor_model.cpp
  tf_file.cpp
  tf_presets.cpp
  viewer_controller.cpp
  volume_loader.cpp
)
target_include_directories(tauview_viewer_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# tauview_settings (app/settings): the session the viewer loads and saves.
target_link_libraries(tauview_viewer_model PUBLIC tauview_settings PRIVATE tauview_warnings)

if(NOT TAUVIEW_BUILD_UI)
  return()
endif()

# [SECTION] Shaders, embedded at build time as raw string literals
set(TAUVIEW_SHADER_DIR ${PROJECT_SOURCE_DIR}/shaders)
set(TAUVIEW_SHADER_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders_embedded.h)
add_custom_command(OUTPUT ${TAUVIEW_SHADER_HEADER}
  COMMAND ${CMAKE_COMMAND} -DOUT=${TAUVIEW_SHADER_HEADER} -DDIR=${TAUVIEW_SHADER_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  DEPENDS ${TAUVIEW_SHADER_DIR}/display.vert ${TAUVIEW_SHADER_DIR}/display.frag
          ${CMAKE_CURRENT_SOURCE_DIR}/embed_shaders.cmake
  COMMENT "Embedding shaders")

# [SECTION] GL display (own loader: works with GLFW and OSMesa contexts; links no libGL)
add_library(tauview_gl_display STATIC gl_loader.cpp frame_display.cpp ${TAUVIEW_SHADER_HEADER})
target_include_directories(tauview_gl_display PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(tauview_gl_display PUBLIC tauview_renderer PRIVATE tauview_warnings)

# [SECTION] The ImGui application
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED)
# What the window redraws, from ImGui's draw data alone (no GL: unit tested).
add_library(tauview_ui_compose STATIC compose_plan.cpp)
target_include_directories(tauview_ui_compose PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tauview_ui_compose PUBLIC tauview_imgui PRIVATE tauview_warnings)
add_library(tauview_ui STATIC tf_editor_widget.cpp viewer_app.cpp viewer_menus.cpp viewer_panels.cpp window_composer.cpp)
target_include_directories(tauview_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tauview_ui PUBLIC tauview_viewer_model tauview_gl_display
  PRIVATE tauview_ui_compose tauview_imgui glfw OpenGL::GL ${CMAKE_DL_LIBS} tauview_warnings)
