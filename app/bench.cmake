# `tauview bench` (issue 5): the Table 1 benchmark and its report (canvas, font, figures).
target_sources(tauview_cli PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/cmd_bench.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench_output.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bench_interactive.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report/canvas.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report/font5x7.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report/bench_report.cpp)
# The bench looks for ../shared relative to the working directory first, then here.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/bench.cpp ${CMAKE_CURRENT_LIST_DIR}/bench_interactive.cpp PROPERTIES
  COMPILE_DEFINITIONS "TAUVIEW_SHARED_DIR=\"${PROJECT_SOURCE_DIR}/../shared\"")
# The interactive scene drives the viewer's GL-free render loop.
target_link_libraries(tauview_cli PRIVATE tauview_viewer_model)
