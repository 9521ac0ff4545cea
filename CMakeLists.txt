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
  # CI time (README, "CI"): the sanitizer trees compile at -O1 with line tables only (-g1), about
  # half the compile time of RelWithDebInfo's -O2 -g; symbolised stack traces keep file:line,
  # only the local variables are gone from the debugger. These come after
  # CMAKE_CXX_FLAGS_<CONFIG> on the command line, so they override its -O2 -g (-DNDEBUG stays).
  add_compile_options(-O1 -g1)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # One register-allocation region per function: the SIMD kernels' instrumented functions are
    # huge and GCC's regional allocator took 40% of their compile (each kernel TU under ASan:
    # 200 s at -O2 -g, 90 s at -O1 -g1, 50 s with this). Code quality only, no semantics.
    add_compile_options(-fira-region=one)
  endif()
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
  # tests_threads: builds the test executables (tauview_test) labelled threads and what they
  # link, nothing else. CI's TSan pass runs only `ctest -L threads`, so it builds this instead of
  # the whole tree (half its translation units). ctest lists a gtest_discover_tests executable
  # that is not built as <name>_NOT_BUILT without labels, so a threads test added outside
  # tauview_test would silently drop out of that pass: add them through tauview_test.
  add_custom_target(tests_threads)
  get_directory_property(tauview_test_dir_targets DIRECTORY tests BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS tauview_test_dir_targets)
    get_target_property(t_labels ${t} TAUVIEW_TEST_LABELS)
    if(t_labels AND "threads" IN_LIST t_labels)
      add_dependencies(tests_threads ${t})
    endif()
  endforeach()
endif()
