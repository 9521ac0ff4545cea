# The raycaster library: threads, SIMD and the standard library only (no GL, ImGui or GLFW);
# GLM's headers for the camera's matrix input (from_inverse_view_projection; glm::glm is found
# at the top so that every directory linking the renderer sees it).
add_library(tauview_renderer STATIC
  builtin_look.cpp
  camera.cpp
  isa.cpp
  json.cpp
  lighting.cpp
  prepared_volume.cpp
  render.cpp
  render_shading.cpp
  tables.cpp
  tables_full.cpp
  thread_pool.cpp
  transfer_function.cpp
  volume.cpp
)
target_include_directories(tauview_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tauview_renderer PUBLIC Threads::Threads glm::glm PRIVATE tauview_warnings)
# Default-constructed GLM vectors are zero and quaternions the identity (vec3.h), in every target
# that includes the renderer's headers (one definition for the whole program).
target_compile_definitions(tauview_renderer PUBLIC GLM_FORCE_CTOR_INIT)

# SIMD kernels per ISA (adds sources to tauview_renderer).
include(${CMAKE_CURRENT_SOURCE_DIR}/simd/simd.cmake)

# File formats (zlib, ITK): kept out of the core so the renderer stays dependency-free.
include(${CMAKE_CURRENT_SOURCE_DIR}/io/io.cmake)

# The 2D-table builder's loops select with comparisons: without trapping math GCC if-converts and
# vectorises them (no value changes; nothing reads the FP exception flags). Its polynomial takes
# FMAs where the clone's ISA has them (the table is exact to 1e-10 either way; the kernels keep
# -ffp-contract=off).
set_source_files_properties(tables_full.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=fast")
