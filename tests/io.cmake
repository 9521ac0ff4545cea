# Formats, transfer-function interchange, sessions and bad input (issue 4).
tauview_test(io_formats_test SOURCES io_formats_test.cpp LABELS unit LIBS ZLIB::ZLIB)
tauview_test(io_tf_session_test SOURCES io_tf_session_test.cpp LABELS unit LIBS tauview_settings)
if(TAUVIEW_HAVE_ITK)
  find_package(ITK 5 QUIET COMPONENTS ITKIOImageBase ITKIOGDCM ITKIOMeta ITKIONIFTI ITKIONRRD ITKIOVTK)
  # Writes a small DICOM series with ITK's GDCM ImageIO, then reads it back through tauview.
  tauview_test(io_dicom_test SOURCES io_dicom_test.cpp LABELS unit LIBS ${ITK_LIBRARIES})
  target_include_directories(io_dicom_test SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
  # What the header probe guards: ITK alone accepts each truncated file; load_volume does not.
  tauview_test(io_header_probe_test SOURCES io_header_probe_test.cpp LABELS unit LIBS ZLIB::ZLIB ${ITK_LIBRARIES})
  target_include_directories(io_header_probe_test SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
endif()

# The command line on hand-written files: exit codes and one-line errors.
add_test(NAME io_cli_test COMMAND ${CMAKE_COMMAND}
  -DTAUVIEW=$<TARGET_FILE:tauview> -DSRC=${PROJECT_SOURCE_DIR}/tests
  -DOUT=${CMAKE_CURRENT_BINARY_DIR}/io_cli_out -DHAVE_ITK=${TAUVIEW_HAVE_ITK}
  -P ${CMAKE_CURRENT_SOURCE_DIR}/io_cli_test.cmake)
set_tests_properties(io_cli_test PROPERTIES LABELS "unit")

# Fuzz findings and seeds replayed as plain tests (the fuzzers themselves: scripts/fuzz.sh).
tauview_test(io_fuzz_regress_test SOURCES io_fuzz_regress_test.cpp fuzz/fuzz_targets.cpp LABELS unit
  LIBS ZLIB::ZLIB tauview_settings)
target_compile_definitions(io_fuzz_regress_test PRIVATE TAUVIEW_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz")

# ITK reads never touch the process's stderr (another thread's output during a read arrives).
tauview_test(io_stderr_test SOURCES io_stderr_test.cpp LABELS unit threads LIBS ZLIB::ZLIB)

# The one settings model: JSON and command-line round trips of every field (app/settings).
tauview_test(settings_test SOURCES settings_test.cpp LABELS unit LIBS tauview_cli)
