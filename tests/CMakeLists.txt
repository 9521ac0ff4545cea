find_package(GTest REQUIRED)
include(GoogleTest)

# The tests' image readers (PNG, PFM): only tests read images back, so they are not in tauview_io.
find_package(PNG REQUIRED)
add_library(tauview_test_images STATIC image_read.cpp)
target_include_directories(tauview_test_images PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tauview_test_images PUBLIC tauview_io PRIVATE PNG::PNG tauview_warnings)

# tauview_test(NAME SOURCES... LABELS ... [LIBS ...]): one GoogleTest executable per area.
# Labels: unit (fast, no files), render (images), threads (run under TSan), gl, e2e, slow;
# select with ctest -L REGEX.
function(tauview_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LABELS;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE tauview_io tauview_test_images GTest::gtest GTest::gtest_main tauview_warnings ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    TAUVIEW_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    TAUVIEW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output"
    TAUVIEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # gtest_discover_tests flattens a list of labels into separate properties, so several labels
  # are joined into one ("render-threads"); ctest -L takes a regex, so -L threads still finds it.
  string(REPLACE ";" "-" labels "${T_LABELS}")
  # Read by the top-level tests_<label> build targets (CI's TSan pass builds tests_threads only).
  set_property(TARGET ${name} PROPERTY TAUVIEW_TEST_LABELS "${T_LABELS}")
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}"
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp" DISCOVERY_TIMEOUT 60)
endfunction()

tauview_test(json_test SOURCES json_test.cpp LABELS unit)
tauview_test(transfer_function_test SOURCES transfer_function_test.cpp LABELS unit)
tauview_test(alpha_test SOURCES alpha_test.cpp LABELS unit)
tauview_test(tables_test SOURCES tables_test.cpp LABELS unit)
tauview_test(tables_threads_test SOURCES tables_threads_test.cpp LABELS unit threads)
# The empty-space map against its previous construction (random volumes, known map).
tauview_test(empty_space_test SOURCES empty_space_test.cpp LABELS unit)
tauview_test(volume_io_test SOURCES volume_io_test.cpp LABELS unit)
tauview_test(render_test SOURCES render_test.cpp LABELS render threads)
tauview_test(thread_pool_test SOURCES thread_pool_test.cpp LABELS unit threads)
tauview_test(shading_test SOURCES shading_test.cpp LABELS render)
tauview_test(builtin_knot_test SOURCES builtin_knot_test.cpp LABELS render)
tauview_test(render_alloc_test SOURCES render_alloc_test.cpp LABELS render)
# Independent known answers: slab colour per method, ERT bound, perspective paths, 16-bit
# threshold, random scenes (SIMD vs scalar, convergence to the reference).
tauview_test(render_known_test SOURCES render_known_test.cpp LABELS render)
tauview_test(render_lattice_test SOURCES render_lattice_test.cpp LABELS render)
tauview_test(image_io_test SOURCES image_io_test.cpp LABELS unit LIBS PNG::PNG)
tauview_test(cli_progress_test SOURCES cli_progress_test.cpp LABELS unit LIBS tauview_cli)

# The command line, run as a user would.
add_test(NAME cli_test COMMAND ${CMAKE_COMMAND}
  -DTAUVIEW=$<TARGET_FILE:tauview>
  -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_out -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
set_tests_properties(cli_test PROPERTIES LABELS "unit")

# Areas with their own test lists.
include(${CMAKE_CURRENT_SOURCE_DIR}/simd.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/io.cmake OPTIONAL)
# ui.cmake guards its GL tests itself: its render-thread test runs without the UI (TSan pass).
include(${CMAKE_CURRENT_SOURCE_DIR}/ui.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench.cmake OPTIONAL)
# The camera's matrix input and distributed pieces (the ParaView plugin's renderer side).
tauview_test(camera_matrix_test SOURCES camera_matrix_test.cpp LABELS render)
tauview_test(piece_test SOURCES piece_test.cpp LABELS render)

# `tauview render` checked on the pixels it writes (named raw files, a closed-form slab).
tauview_test(cli_image_test SOURCES cli_image_test.cpp LABELS unit)
target_compile_definitions(cli_image_test PRIVATE TAUVIEW_EXE="$<TARGET_FILE:tauview>")
add_dependencies(cli_image_test tauview)

# The ParaView plugin's tests (only with TAUVIEW_PARAVIEW=ON).
include(${CMAKE_CURRENT_SOURCE_DIR}/paraview/paraview.cmake)
