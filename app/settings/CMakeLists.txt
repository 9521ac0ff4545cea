# Layering: renderer <- io (both renderer/) <- tauview_settings (here) <- viewer model (ui/) and
# the commands (app/). The one settings model (settings.h: what to show and how) and its file
# form, the session, are application policy: the renderer library takes only the narrow inputs
# derived from them in settings.cpp (BakeParams, RenderOptions, Camera), so it links nothing
# from here.
add_library(tauview_settings STATIC settings.cpp settings_scene.cpp session.cpp)
target_include_directories(tauview_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tauview_settings PUBLIC tauview_io PRIVATE tauview_warnings)
