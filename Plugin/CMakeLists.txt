# The plugin holds no code of its own: it wraps the BioMesh3D::Filters module and
# carries one server-manager XML per filter.
file(GLOB biomesh_xmls "${CMAKE_CURRENT_SOURCE_DIR}/../XML/*.xml")
list(SORT biomesh_xmls)
paraview_add_plugin(BioMesh3D
  VERSION "${PROJECT_VERSION}"
  MODULES BioMesh3D::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
  SERVER_MANAGER_XML ${biomesh_xmls})
