paraview_add_plugin(TauviewVolume
  VERSION "0.1"
  MODULES TauviewVolume::Representations
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Representations/vtk.module"
  XML_DOCUMENTATION OFF)
