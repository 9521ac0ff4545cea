# Command-line parsing: CLI11 (header-only, libcli11-dev).
find_package(CLI11 CONFIG REQUIRED)

# The settings model and session files (also linked by the viewer model in ui/).
add_subdirectory(settings)

add_library(tauview_cli STATIC cli.cpp cmd_render.cpp cmd_info.cpp)
target_include_directories(tauview_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tauview_cli PUBLIC tauview_settings PRIVATE CLI11::CLI11 tauview_warnings)

add_executable(tauview main.cpp)
target_link_libraries(tauview PRIVATE tauview_cli tauview_warnings)

# `tauview bench` (adds to tauview_cli), the viewer (adds to tauview), `tauview convert`.
include(${CMAKE_CURRENT_SOURCE_DIR}/bench.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/view.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/convert.cmake)
