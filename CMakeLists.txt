cmake_minimum_required(VERSION 3.16)
# C is enabled because ParaView's bundled FindHDF5 runs a C try-compile.
project(BioMesh3D VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BIOMESH_BUILD_TESTING "Build the GoogleTest, pipeline and pvpython tests" ON)
option(BIOMESH_BUILD_BENCHMARKS "Build the benchmark executables" ON)
option(BIOMESH_SANITIZE "Build the project's own code with AddressSanitizer and UBSan" OFF)
option(BIOMESH_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

if(BIOMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(ParaView REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet REQUIRED)

if(BIOMESH_FUZZ)
  # Only the fuzz targets: the plugin and tests are built by the normal configurations.
  add_subdirectory(Testing/Fuzz)
  return()
endif()

# A plugin built static cannot be loaded by ParaView.
set(BUILD_SHARED_LIBS ON)

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS biomesh_plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)
paraview_plugin_build(
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
  PLUGINS ${biomesh_plugins}
  TARGET BioMesh3D_plugins
  AUTOLOAD BioMesh3D
  PLUGINS_FILE_NAME "BioMesh3D.plugins.xml"
  INSTALL_HEADERS OFF)

add_subdirectory(Apps)

if(BIOMESH_BUILD_TESTING)
  enable_testing()
  add_subdirectory(Testing)
endif()

if(BIOMESH_BUILD_BENCHMARKS)
  add_subdirectory(Testing/Benchmarks)
endif()
