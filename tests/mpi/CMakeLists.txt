# MPI (tests/CMakeLists.txt adds this folder with MPI and mpiexec): runs on 2, 3, 4 ranks bit-identical
# to the serial run (mpirun --oversubscribe --allow-run-as-root). Label mpi (mpi_faults: the faults).
# Compares frames (.vtu or .pvtu) particle by particle, bit for bit.
add_executable(frame_compare frame_compare.cpp)
target_link_libraries(frame_compare PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
vtk_module_autoinit(TARGETS frame_compare MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
# Compares two pictures pixel by pixel (with the renderer: VTK's IOImage is found then).
set(png_near "")
if(TARGET gransph_render)
  add_executable(png_near png_near.cpp)
  target_link_libraries(png_near PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
  vtk_module_autoinit(TARGETS png_near MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
  set(png_near $<TARGET_FILE:png_near>)
endif()
add_test(NAME mpi_bit_identical
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:gransph> ${PROJECT_SOURCE_DIR}
                 ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:frame_compare> ${png_near})
# 2.5 min alone on 2 cores; the limit leaves room for the tests ctest -j 2 runs beside it (a hang still fails).
set_tests_properties(mpi_bit_identical PROPERTIES LABELS "mpi" TIMEOUT 900)
# Faults on 3 ranks (a rank killed, a rank that cannot write, the disk full, SIGINT to mpirun):
# every rank stops, one message, what is kept named and whole (about 25 s; the disk full needs root).
add_test(NAME mpi_faults
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults_test.sh $<TARGET_FILE:gransph> ${PROJECT_SOURCE_DIR}
                 ${MPIEXEC_EXECUTABLE})
set_tests_properties(mpi_faults PROPERTIES LABELS "mpi;mpi_faults" TIMEOUT 300)
# frame_compare itself on a 3D DEM run's frames (their field data hold strings), serial and on 2
# ranks (a few seconds).
add_test(NAME frame_compare_dem
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/frame_compare_test.sh $<TARGET_FILE:gransph> $<TARGET_FILE:frame_compare>
                 ${MPIEXEC_EXECUTABLE})
set_tests_properties(frame_compare_dem PROPERTIES LABELS "mpi" TIMEOUT 120)
