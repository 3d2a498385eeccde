find_package(Catch2 2.13 REQUIRED)
include(Catch)

add_library(gransph_catch_main STATIC catch_main.cpp)
target_link_libraries(gransph_catch_main PUBLIC Catch2::Catch2)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/CMakeLists.txt)
  add_subdirectory(unit)
endif()
if(TARGET gransph_render AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
