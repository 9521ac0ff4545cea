# The ParaView plugin (TAUVIEW_PARAVIEW=ON): a "tauview Volume" representation for image data.
# ParaView's packages bundle their own VTK (9.2): it is found here only, so none of its targets or
# include paths reach the rest of the build (the renderer links no VTK).
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(ParaView REQUIRED COMPONENTS RemotingViews)
include(GNUInstallDirs)  # paraview_plugin_build defaults its destinations from it

# The plugin is a shared library: the renderer it links must be position-independent.
set_target_properties(tauview_renderer PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Plugins load at run time: a shared module (this directory only; the rest stays static).
set(BUILD_SHARED_LIBS ON)
paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS ${plugins}
  AUTOLOAD ${plugins}
  LIBRARY_SUBDIRECTORY "paraview-plugins"
  TARGET tauview_paraview_plugins)
