# LiveBridge: finite-element and reduced models of living capillary bridges.
cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED
  HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)
# Must come before project(): picks deal.II's compiler and flags.
deal_ii_initialize_cached_variables()

# Debian's deal.II silently turns anything but Release/Debug into Debug, and an
# empty build type into Debug too: default to Release and reject the rest.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Release or Debug" FORCE)
endif()
if(NOT CMAKE_BUILD_TYPE MATCHES "^(Release|Debug)$")
  message(FATAL_ERROR "CMAKE_BUILD_TYPE must be Release or Debug, got '${CMAKE_BUILD_TYPE}'")
endif()

project(livebridge VERSION 0.1.0 LANGUAGES CXX)

foreach(_feature MPI P4EST TRILINOS PETSC SUNDIALS)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR "LiveBridge needs deal.II configured with ${_feature}.")
  endif()
endforeach()

# scripts/build --sanitize: AddressSanitizer and UndefinedBehaviorSanitizer on
# the project's code (deal.II and its dependencies are not instrumented).
option(LIVEBRIDGE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(LIVEBRIDGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

file(GLOB LIVEBRIDGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cc
  ${CMAKE_SOURCE_DIR}/src/phase_field/*.cc)
list(REMOVE_ITEM LIVEBRIDGE_SOURCES ${CMAKE_SOURCE_DIR}/src/main.cc)

# livebridge::source_version() (run_info.json): git describe of the source
# tree, taken again at every build.
set(LIVEBRIDGE_VERSION_SOURCE ${CMAKE_BINARY_DIR}/generated/source_version.cc)
add_custom_target(livebridge_source_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DOUTPUT=${LIVEBRIDGE_VERSION_SOURCE} -DFALLBACK=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${LIVEBRIDGE_VERSION_SOURCE}
  VERBATIM)

# One shared library that the executable and the tests link.
add_library(livebridge_core SHARED ${LIVEBRIDGE_SOURCES}
  ${LIVEBRIDGE_VERSION_SOURCE})
add_dependencies(livebridge_core livebridge_source_version)
target_include_directories(livebridge_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(livebridge_core PUBLIC
  LIVEBRIDGE_VERSION="${PROJECT_VERSION}")
deal_ii_setup_target(livebridge_core)
# std::array brace elision is idiomatic C++14; deal.II switches the warning on.
target_compile_options(livebridge_core PUBLIC -Wno-missing-braces)
# Debian leaks -g into deal.II's flags; -g0 after the setup keeps objects small.
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(livebridge_core PRIVATE -g0)
endif()

add_executable(livebridge src/main.cc)
target_link_libraries(livebridge livebridge_core)
deal_ii_setup_target(livebridge)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(livebridge PRIVATE -g0)
endif()

# Coarse meshes: gmsh .geo sources turned into ASCII .msh at build time
# (-3: 3D geometries get volume cells; 2D ones are meshed up to surfaces).
find_program(GMSH_PROGRAM gmsh)
file(GLOB LIVEBRIDGE_GEO CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/meshes/*.geo)
set(LIVEBRIDGE_MESHES)
foreach(_geo ${LIVEBRIDGE_GEO})
  get_filename_component(_name ${_geo} NAME_WE)
  set(_msh ${CMAKE_BINARY_DIR}/meshes/${_name}.msh)
  add_custom_command(OUTPUT ${_msh}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/meshes
    COMMAND ${GMSH_PROGRAM} -3 -format msh41 -v 2 ${_geo} -o ${_msh}
    DEPENDS ${_geo}
    COMMENT "gmsh ${_name}.geo")
  list(APPEND LIVEBRIDGE_MESHES ${_msh})
endforeach()
if(LIVEBRIDGE_MESHES)
  if(NOT GMSH_PROGRAM)
    message(FATAL_ERROR "gmsh not found: run scripts/install-deps")
  endif()
  add_custom_target(meshes ALL DEPENDS ${LIVEBRIDGE_MESHES})
endif()

# Tests (GoogleTest, numdiff and MPI are needed only for them).
option(BUILD_TESTING "Build the tests (ctest)" ON)
if(BUILD_TESTING)
  enable_testing()
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_subdirectory(tests)
endif()
