# The viewer's tests. The model and render-thread tests need no GL (the render thread's test runs
# in the TSan pass, which builds without the UI); the display test runs under OSMesa; the
# end-to-end test drives the real viewer in an Xvfb window.
tauview_test(tf_editor_test SOURCES tf_editor_test.cpp LABELS unit LIBS tauview_viewer_model)
tauview_test(ui_arcball_test SOURCES ui_arcball_test.cpp LABELS unit LIBS tauview_viewer_model)
tauview_test(ui_frame_governor_test SOURCES ui_frame_governor_test.cpp LABELS unit LIBS tauview_viewer_model)
tauview_test(ui_render_loop_test SOURCES ui_render_loop_test.cpp LABELS threads LIBS tauview_viewer_model)
tauview_test(ui_render_size_test SOURCES ui_render_size_test.cpp LABELS unit LIBS tauview_viewer_model)
tauview_test(ui_status_line_test SOURCES ui_status_line_test.cpp LABELS unit LIBS tauview_viewer_model)
tauview_test(ui_tf_presets_test SOURCES ui_tf_presets_test.cpp LABELS unit render LIBS tauview_viewer_model)
tauview_test(ui_tf_file_test SOURCES ui_tf_file_test.cpp LABELS unit LIBS tauview_viewer_model)
tauview_test(ui_render_settings_test SOURCES ui_render_settings_test.cpp LABELS unit render LIBS tauview_viewer_model)
tauview_test(ui_render_thread_test SOURCES ui_render_thread_test.cpp LABELS threads LIBS tauview_viewer_model)
tauview_test(ui_viewer_controller_test SOURCES ui_viewer_controller_test.cpp LABELS unit render threads LIBS tauview_viewer_model)

if(TAUVIEW_BUILD_UI)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  # Only libOSMesa: every GL call goes through OSMesaGetProcAddress (ui/gl_loader.h).
  tauview_test(display_test SOURCES display_test.cpp LABELS gl LIBS tauview_gl_display PkgConfig::OSMESA)
  tauview_test(ui_compose_plan_test SOURCES ui_compose_plan_test.cpp LABELS unit LIBS tauview_ui_compose)

  find_program(XVFB Xvfb)
  find_program(XDOTOOL xdotool)
  find_program(IMPORT import)
  find_program(XPROP xprop)
  find_package(X11)
  if(XVFB AND XDOTOOL AND IMPORT AND XPROP AND TARGET X11::X11)
    add_test(NAME ui_e2e_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/viewer_e2e.sh
      $<TARGET_FILE:tauview> $<TARGET_FILE:ui_image_check> $<TARGET_FILE:xdnd_drop> ${CMAKE_CURRENT_BINARY_DIR}/e2e_out)
    set_tests_properties(ui_e2e_test PROPERTIES LABELS "e2e" TIMEOUT 900)
  else()
    message(STATUS "Xvfb, xdotool, import, xprop or Xlib missing: the viewer's end-to-end test is not run")
  endif()
  add_executable(ui_image_check e2e/ui_image_check.cpp)
  target_link_libraries(ui_image_check PRIVATE tauview_test_images tauview_warnings)
  if(TARGET X11::X11)
    # Drops a file on the viewer's window through XDND (xdotool cannot).
    add_executable(xdnd_drop e2e/xdnd_drop.cpp)
    target_link_libraries(xdnd_drop PRIVATE X11::X11 tauview_warnings)
  endif()
endif()
