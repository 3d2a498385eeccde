find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(gransph_catch_main STATIC catch_main.cpp)
target_link_libraries(gransph_catch_main PUBLIC Catch2::Catch2)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/CMakeLists.txt)
  add_subdirectory(unit)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/verification/CMakeLists.txt)
  add_subdirectory(verification)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
if(TARGET gransph_render AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/paraview/CMakeLists.txt)
  add_subdirectory(paraview)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/robustness/CMakeLists.txt)
  add_subdirectory(robustness)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
# MPI: runs on 2, 3, 4 ranks bit-identical to the serial run (mpirun --oversubscribe --allow-run-as-root).
if(GRANSPH_MPI AND MPIEXEC_EXECUTABLE)
  # Compares frames (.vtu or .pvtu) particle by particle, bit for bit.
  add_executable(frame_compare mpi/frame_compare.cpp)
  target_link_libraries(frame_compare PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
  vtk_module_autoinit(TARGETS frame_compare MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
  # Compares two pictures pixel by pixel (with the renderer: VTK's IOImage is found then).
  set(png_near "")
  if(TARGET gransph_render)
    add_executable(png_near mpi/png_near.cpp)
    target_link_libraries(png_near PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
    vtk_module_autoinit(TARGETS png_near MODULES VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
    set(png_near $<TARGET_FILE:png_near>)
  endif()
  add_test(NAME mpi_bit_identical
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_test.sh $<TARGET_FILE:gransph> ${PROJECT_SOURCE_DIR}
                   ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:frame_compare> ${png_near})
  # 2.5 min alone on 2 cores; the limit leaves room for the tests ctest -j 2 runs beside it (a hang still fails).
  set_tests_properties(mpi_bit_identical PROPERTIES LABELS "mpi" TIMEOUT 900)
  # Faults on 3 ranks (a rank killed, a rank that cannot write, the disk full, SIGINT to mpirun):
  # every rank stops, one message, what is kept named and whole (about 25 s; the disk full needs root).
  add_test(NAME mpi_faults
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/faults_test.sh $<TARGET_FILE:gransph> ${PROJECT_SOURCE_DIR}
                   ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi_faults PROPERTIES LABELS "mpi;mpi_faults" TIMEOUT 300)
endif()
