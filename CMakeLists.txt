# csph: cylindrical (axisymmetric) SPH with material strength on PETSc TS.
# Units everywhere: cm, g, microseconds (pressure in Mbar).
cmake_minimum_required(VERSION 3.18)
project(csph LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O3 without -ffast-math: results must be reproducible bit for bit.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -march=x86-64-v2 -ffp-contract=off -DNDEBUG")

find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
# petscviewerhdf5.h includes hdf5.h, which PETSc's pkg-config does not put on the path.
pkg_check_modules(HDF5MPI REQUIRED IMPORTED_TARGET hdf5-openmpi)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

file(GLOB_RECURSE CSPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM CSPH_SOURCES ${CMAKE_SOURCE_DIR}/src/main.cpp)

add_library(csph_core STATIC ${CSPH_SOURCES})
target_include_directories(csph_core PUBLIC ${CMAKE_SOURCE_DIR}/src)

# The version written into every output file: `git describe` of the source at
# build time (cmake/csph_version.cmake; -DCSPH_VERSION=TEXT is the fallback
# outside a git checkout).
set(CSPH_VERSION "" CACHE STRING "Version text when the source is not a git checkout")
set(CSPH_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/csph_version.h)
add_custom_target(csph_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_SOURCE_DIR} -DOUT=${CSPH_VERSION_HEADER} -DFALLBACK=${CSPH_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/csph_version.cmake
  BYPRODUCTS ${CSPH_VERSION_HEADER}
  COMMENT "csph version (git describe)" VERBATIM)
add_dependencies(csph_core csph_version)
target_include_directories(csph_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(csph_core PUBLIC PkgConfig::PETSC PkgConfig::HDF5MPI MPI::MPI_CXX
                      Eigen3::Eigen Boost::headers OpenMP::OpenMP_CXX)
target_compile_options(csph_core PRIVATE -Wall -Wextra)
target_compile_definitions(csph_core PRIVATE CSPH_OPTIONS_DIR="${CMAKE_SOURCE_DIR}/options")

add_executable(csph src/main.cpp)
target_link_libraries(csph PRIVATE csph_core)
set_target_properties(csph PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

enable_testing()
add_subdirectory(tests)
add_subdirectory(examples)
