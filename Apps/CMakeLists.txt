# Command line tools and examples. They link the filter library and VTK:: targets only.
add_library(biomesh_io STATIC common/biomesh_io.cxx)
target_include_directories(biomesh_io PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/common")
find_package(ZLIB REQUIRED) # .inr.gz volumes
target_link_libraries(biomesh_io PUBLIC BioMesh3D::Filters VTK::CommonCore VTK::CommonDataModel
  VTK::CommonExecutionModel VTK::IOImage VTK::IOXML VTK::IOLegacy ZLIB::ZLIB)

add_executable(biomesh3d biomesh3d/main.cxx biomesh3d/options.cxx biomesh3d/report.cxx
  biomesh3d/io.cxx biomesh3d/cmd_tet.cxx biomesh3d/cmd_hex.cxx biomesh3d/cmd_mesh.cxx)
target_link_libraries(biomesh3d PRIVATE biomesh_io BioMesh3D::Filters VTK::CommonCore)
set_target_properties(biomesh3d PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins/BioMesh3D")
install(TARGETS biomesh3d RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

# A plain VTK program: no ParaView library, just the filters and VTK.
add_executable(biomesh3d_vtk_example examples/vtk_pipeline.cxx)
target_link_libraries(biomesh3d_vtk_example PRIVATE BioMesh3D::Filters VTK::CommonCore
  VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOXML)
