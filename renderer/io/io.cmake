# File formats. Own readers (raw, .dat, header probes, NRRD/MHA writer, ParaView presets)
# need only zlib; headered formats go through ITK when it is found. All ITK code is in
# itk_reader.cpp, the only TU that includes ITK headers (compile time).
add_library(tauview_io STATIC
  ${CMAKE_CURRENT_LIST_DIR}/image_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/volume_io.cpp
  ${CMAKE_CURRENT_LIST_DIR}/header_probe.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dat_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/itk_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/volume_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/paraview_tf.cpp
)
target_include_directories(tauview_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# PNG through libpng (libpng-dev).
find_package(PNG REQUIRED)
target_link_libraries(tauview_io PUBLIC tauview_renderer PRIVATE ZLIB::ZLIB PNG::PNG tauview_warnings)

option(TAUVIEW_WITH_ITK "Read NRRD, MetaImage, NIfTI, VTK and DICOM through ITK when it is installed" ON)
set(TAUVIEW_HAVE_ITK 0)
if(TAUVIEW_WITH_ITK)
  find_package(ITK 5 QUIET COMPONENTS ITKIOImageBase ITKIONRRD ITKIOMeta ITKIONIFTI ITKIOVTK ITKIOGDCM ITKGDCM ITKNIFTI)
  if(ITK_FOUND)
    set(TAUVIEW_HAVE_ITK 1)
  else()
    message(STATUS "tauview: ITK not found; NRRD/MHA/NIfTI/VTK/DICOM reading disabled (apt-get install libinsighttoolkit5-dev)")
  endif()
endif()
# Tests (another directory scope) need to know.
set(TAUVIEW_HAVE_ITK ${TAUVIEW_HAVE_ITK} CACHE INTERNAL "tauview_io was built with ITK")
if(TAUVIEW_HAVE_ITK)
  message(STATUS "tauview: reading NRRD/MHA/NIfTI/VTK/DICOM through ITK ${ITK_VERSION}")
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/itk_reader.cpp PROPERTIES
    COMPILE_DEFINITIONS TAUVIEW_HAVE_ITK=1)
  target_include_directories(tauview_io SYSTEM PRIVATE ${ITK_INCLUDE_DIRS})
  target_link_libraries(tauview_io PRIVATE ${ITK_LIBRARIES})
endif()
