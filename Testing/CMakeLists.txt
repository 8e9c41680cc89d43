find_package(GTest REQUIRED)
include(GoogleTest)

# GoogleTest suites: one file per algorithm (Core/) and the VTK wrappers (VTK/).
function(biomesh_gtest name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Common")
  target_link_libraries(${name} PRIVATE BioMesh3D::Filters VTK::CommonCore VTK::CommonDataModel
    VTK::CommonExecutionModel VTK::IOXMLParser GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

biomesh_gtest(biomesh_core_tests
  Core/test_label_volume.cxx
  Core/test_phantom.cxx
  Core/test_quality.cxx
  Core/test_stair_step.cxx
  Core/test_surface_topology.cxx
  Core/test_tetgen_process.cxx
  Core/test_tetrahedralize.cxx)

biomesh_gtest(biomesh_vtk_tests
  VTK/test_filters.cxx
  VTK/test_xml_defaults.cxx)
target_compile_definitions(biomesh_vtk_tests PRIVATE
  BIOMESH_XML_DIR="${PROJECT_SOURCE_DIR}/XML")
