# The ParaView plugin's tests (TAUVIEW_PARAVIEW=ON), label `paraview`: pvbatch under a private
# Xvfb (tests/paraview/xvfb.sh), one rank against `tauview render`, two ranks against one,
# the GUI showing the representation.
if(NOT TAUVIEW_PARAVIEW)
  return()
endif()
find_program(TAUVIEW_PVBATCH pvbatch REQUIRED)
find_program(TAUVIEW_MPIRUN mpirun REQUIRED)
set(pv_dir ${CMAKE_CURRENT_SOURCE_DIR}/paraview)
set(pv_out ${CMAKE_CURRENT_BINARY_DIR}/paraview_out)
file(MAKE_DIRECTORY ${pv_out})
set(pv_plugin $<TARGET_FILE:TauviewVolume>)
set(pv_data ${PROJECT_SOURCE_DIR}/../shared/data/neghip_64x64x64_uint8.raw)
set(pv_tf ${PROJECT_SOURCE_DIR}/../shared/tf/table1.json)
set(pv_methods standard,preint,preint-simple,preint-exact,preint-full,reference)
# Shaded (the volume property's Shade with VTK's default coefficients): a headlight for each
# table method, one fixed light, and gradient opacity (TauviewGradientOpacity, 20..60). Not the
# shaded `reference`: it took 19 s per 256^2 image on the loaded 2-core VM, twice per run.
set(pv_shaded standard preint preint-simple preint-exact preint-full preint-full/fixed:40,30 preint-full/go:20,60)
set(pv_common --plugin ${pv_plugin} --raw ${pv_data} --dims 64,64,64 --tf ${pv_tf} --methods ${pv_methods})

# One rank: every method, unshaded and shaded, against `tauview render` (--shade) of the same
# camera and TF, RMSE <= 1/255.
add_test(NAME paraview_one_rank
  COMMAND ${pv_dir}/xvfb.sh ${TAUVIEW_PVBATCH} ${pv_dir}/pv_render.py ${pv_common}
          --shaded ${pv_shaded} --out ${pv_out}/one --tauview $<TARGET_FILE:tauview> --rmse 1.0)
# Two ranks (the volume split at z = 31, an oblique camera through the split): every method
# against the one-rank images, mean <= 0.5/255 and p99 <= 2/255; the log must show ordered
# compositing and two different extents (tests/paraview/mpi_test.sh). Shaded, also a max of
# 2/255: the gradients at the split need the neighbour's voxels (pv_render.py --shaded-max).
add_test(NAME paraview_two_ranks
  COMMAND ${pv_dir}/mpi_test.sh 2 ${TAUVIEW_MPIRUN} ${TAUVIEW_PVBATCH} ${pv_dir}/pv_render.py ${pv_common}
          --shaded ${pv_shaded} --shaded-max 2 --out ${pv_out}/two --compare ${pv_out}/one)
# Two ranks on a single cell (ParaView's Wavelet, float32, 2 x 2 x 2 points): one rank gets the
# cell, the other an empty piece, which must draw nothing and not crash: one extent only in the
# log (ParaView does not even call the mapper of an empty piece; when it does, the mapper logs
# "tauview: empty piece"). The raw reader itself fails on an empty piece with an MPI error,
# before any representation runs.
add_test(NAME paraview_empty_piece
  COMMAND ${pv_dir}/mpi_test.sh 2 ${TAUVIEW_MPIRUN} ${TAUVIEW_PVBATCH} ${pv_dir}/pv_render.py
          --plugin ${pv_plugin} --wavelet 2,2,2 --tf ${pv_tf} --size 64 --min-pixels 1 --out ${pv_out}/cell)
set_tests_properties(paraview_empty_piece PROPERTIES ENVIRONMENT "TAUVIEW_EXPECT_EXTENTS=1")
# Two ranks on a one-point-thick volume (Wavelet 64 x 64 x 1): each rank's piece is one plane,
# which has no cell. Each must report its one-plane piece, draw nothing (a black image, shaded
# too) and not crash. The same volume two points thick draws 500 pixels at this size.
add_test(NAME paraview_one_plane_piece
  COMMAND ${pv_dir}/mpi_test.sh 2 ${TAUVIEW_MPIRUN} ${TAUVIEW_PVBATCH} ${pv_dir}/pv_render.py
          --plugin ${pv_plugin} --wavelet 64,64,1 --tf ${pv_tf} --size 64 --min-pixels 0 --max-pixels 0
          --methods preint --shaded preint-full --out ${pv_out}/plane)
set_tests_properties(paraview_one_plane_piece PROPERTIES ENVIRONMENT "TAUVIEW_EXPECT_EXTENTS=0;TAUVIEW_EXPECT_PLANES=2")
# Four ranks, oversubscribed on 2 cores (the volume split at y = 31 and z = 31, the camera
# crossing both planes): the same checks as two ranks, four different extents.
add_test(NAME paraview_four_ranks
  COMMAND ${pv_dir}/mpi_test.sh 4 ${TAUVIEW_MPIRUN} ${TAUVIEW_PVBATCH} ${pv_dir}/pv_render.py ${pv_common}
          --shaded preint-full preint-full/fixed:40,30 --out ${pv_out}/four --compare ${pv_out}/one)
# The ParaView GUI under Xvfb loads the plugin and shows the representation (screenshot:
# paraview_out/gui/gui.png).
find_program(TAUVIEW_PARAVIEW_GUI paraview REQUIRED)
add_test(NAME paraview_gui COMMAND ${pv_dir}/gui_test.sh ${pv_plugin} ${pv_out}/gui ${pv_data})
set_tests_properties(paraview_two_ranks paraview_four_ranks PROPERTIES DEPENDS paraview_one_rank)
set_tests_properties(paraview_one_rank paraview_two_ranks paraview_four_ranks paraview_gui paraview_empty_piece paraview_one_plane_piece PROPERTIES LABELS "paraview" TIMEOUT 400
  # Both start an Xvfb and ParaView's engines: on 2 cores they run one at a time.
  RUN_SERIAL TRUE)
if(NOT EXISTS ${pv_data})
  set_tests_properties(paraview_one_rank paraview_two_ranks paraview_four_ranks paraview_gui PROPERTIES DISABLED TRUE)
endif()
