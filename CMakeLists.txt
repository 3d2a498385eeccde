cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian's VTK MPI target needs it.
project(gransph VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GRANSPH_NATIVE "Optimise for the build machine's CPU (-march=native)" OFF)
option(GRANSPH_RENDER "Build the off-screen renderer (VTK + OSMesa) and `gransph render`" ON)
option(GRANSPH_MPI "Domain decomposition over MPI (Open MPI), where MPI is found" ON)
option(GRANSPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(GRANSPH_NATIVE)
  add_compile_options(-march=native)
endif()
if(GRANSPH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(GDAL REQUIRED)  # DEMs in (bed.surface_file) and hazard maps out, as GeoTIFF
# One find_package for VTK with every component any target uses (the renderer's components bring
# imported dependencies — X11, GLEW, Freetype — that must be visible where VTK is found).
set(GRANSPH_VTK_COMPONENTS CommonCore CommonDataModel FiltersCore IOXML IOXMLParser)
if(GRANSPH_RENDER)
  list(APPEND GRANSPH_VTK_COMPONENTS CommonExecutionModel CommonMisc IOCore IOImage
       RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle
       ChartsCore ViewsContext2D RenderingContext2D RenderingContextOpenGL2)
endif()
if(GRANSPH_MPI)
  find_package(MPI COMPONENTS C CXX)
  if(NOT MPI_FOUND)
    message(STATUS "MPI not found: gransph runs on one rank (install libopenmpi-dev openmpi-bin for mpirun)")
    set(GRANSPH_MPI OFF)
  endif()
endif()
find_package(VTK 9.1 REQUIRED COMPONENTS ${GRANSPH_VTK_COMPONENTS})

# The revision the build came from, for run.json.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE GRANSPH_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT GRANSPH_GIT_REVISION)
  set(GRANSPH_GIT_REVISION "unknown")
endif()

# The layers, each a folder (a ctest, `layers`, checks that no include goes up):
#   src/       gransph_solver    the solver library (and its two small header/leaf targets below)
#   analysis/  gransph_analysis  frames read back, slip surfaces, the report's studies
#   render/    gransph_render    pictures: scenes, colour maps, OSMesa, PNG, mp4, the report's charts
#   cli/       gransph           the command line: the one place that includes CLI11

# Analytic reference values (header-only, src/reference/analytic.hpp, only <cmath>): the solver
# library, the analysis and the tests all link it.
add_library(gransph_reference INTERFACE)
target_include_directories(gransph_reference INTERFACE ${PROJECT_SOURCE_DIR}/src)

# The one atomic writer (src/io/atomic_file): every file the solver, the analysis and the renderer
# write is whole or absent.
add_library(gransph_atomic_file STATIC src/io/atomic_file.cpp)
target_include_directories(gransph_atomic_file PUBLIC ${PROJECT_SOURCE_DIR}/src)

add_subdirectory(src)
add_subdirectory(analysis)
if(GRANSPH_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(cli)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
add_subdirectory(benchmarks)
