cmake_minimum_required(VERSION 3.25)
project(tauview VERSION 0.1.0 LANGUAGES C CXX)

# [SECTION] Options
option(TAUVIEW_BUILD_UI "Build the interactive viewer (GLFW, OpenGL, Dear ImGui)" ON)
option(TAUVIEW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TAUVIEW_WERROR "Treat warnings as errors (CI)" OFF)
option(TAUVIEW_PARAVIEW "Build the ParaView plugin (paraview/; needs scripts/setup.d/paraview.list)" OFF)
set(TAUVIEW_SANITIZER "" CACHE STRING "Sanitizer build: address (ASan+UBSan), thread, or empty")
set_property(CACHE TAUVIEW_SANITIZER PROPERTY STRINGS "" address thread)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# [SECTION] Warnings and floating point, one INTERFACE target every project target links
add_library(tauview_warnings INTERFACE)
target_compile_options(tauview_warnings INTERFACE -Wall -Wextra -Wshadow=local -Wno-unused-parameter
  # Scalar reference and SIMD kernels must round identically: no silent FMA contraction.
  -ffp-contract=off)
if(TAUVIEW_WERROR)
  target_compile_options(tauview_warnings INTERFACE -Werror)
endif()

if(NOT TAUVIEW_SANITIZER STREQUAL "")
  # GCC 12's -Wmaybe-uninitialized misfires on the sanitizers' instrumented code (in libstdc++'s
  # <regex> and std::function here): the Release build keeps the warning.
  target_compile_options(tauview_warnings INTERFACE -Wno-maybe-uninitialized)
endif()
if(TAUVIEW_SANITIZER STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(TAUVIEW_SANITIZER STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT TAUVIEW_SANITIZER STREQUAL "")
  message(FATAL_ERROR "TAUVIEW_SANITIZER must be address, thread or empty")
endif()

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(glm REQUIRED)

# [SECTION] Targets
add_subdirectory(renderer)
if(TAUVIEW_BUILD_UI)
  add_subdirectory(third_party)
endif()
# ui/ always: its GL-free viewer model (render thread) is tested in the TSan pass without the UI.
add_subdirectory(ui)
add_subdirectory(app)
if(TAUVIEW_PARAVIEW)
  add_subdirectory(paraview)
endif()

if(TAUVIEW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
