vtk_module_add_module(TauviewVolume::Representations
  FORCE_STATIC  # built into the plugin library itself
  CLASSES vtkOpenGLTauviewImageDisplay vtkTauviewVolumeMapper vtkTauviewVolumeRepresentation)
# The renderer only in the .cxx files: the wrapped headers see VTK types alone.
vtk_module_link(TauviewVolume::Representations PRIVATE tauview_renderer)
paraview_add_server_manager_xmls(XMLS TauviewVolumeRepresentation.xml)
