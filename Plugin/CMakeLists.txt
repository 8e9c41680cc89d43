# The plugin holds no code of its own: it wraps the BioMesh3D::Filters module and
# carries one server-manager XML per filter.
file(GLOB biomesh_xmls "${CMAKE_CURRENT_SOURCE_DIR}/../XML/*.xml")
list(SORT biomesh_xmls)
paraview_add_plugin(BioMesh3D
  VERSION "${PROJECT_VERSION}"
  MODULES BioMesh3D::Filters
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/vtk.module"
  SERVER_MANAGER_XML ${biomesh_xmls})

# The pvpython module `biomesh3d`: copied next to the built plugin so tests can use it from the
# build tree, and installed where pvpython finds it. `_paths.py` records where the plugin is.
set(BIOMESH_PYTHON_SOURCES __init__.py __main__.py)
if(NOT BIOMESH_PYTHON_INSTALL_DIR)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import sys; print('%d.%d' % sys.version_info[:2])"
    OUTPUT_VARIABLE _biomesh_pyver OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT _biomesh_pyver)
    set(_biomesh_pyver 3.11)
  endif()
  set(BIOMESH_PYTHON_INSTALL_DIR "lib/python${_biomesh_pyver}/dist-packages" CACHE STRING
    "Where `cmake --install` puts the biomesh3d Python module (relative to the prefix)")
endif()
set(_biomesh_plugin_rel "${CMAKE_INSTALL_LIBDIR}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins/BioMesh3D/BioMesh3D.so")
set(BIOMESH_PYTHON_BUILD_DIR "${CMAKE_BINARY_DIR}/lib/python" CACHE INTERNAL "")
set(_biomesh_py_outputs)
foreach(f IN LISTS BIOMESH_PYTHON_SOURCES)
  add_custom_command(OUTPUT "${BIOMESH_PYTHON_BUILD_DIR}/biomesh3d/${f}"
    COMMAND "${CMAKE_COMMAND}" -E copy "${CMAKE_CURRENT_SOURCE_DIR}/python/biomesh3d/${f}"
      "${BIOMESH_PYTHON_BUILD_DIR}/biomesh3d/${f}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/python/biomesh3d/${f}")
  list(APPEND _biomesh_py_outputs "${BIOMESH_PYTHON_BUILD_DIR}/biomesh3d/${f}")
endforeach()
# Build tree: the plugin in this build; installed: the plugin under the install prefix
# (relative to the module, so a moved prefix still works).
file(WRITE "${BIOMESH_PYTHON_BUILD_DIR}/biomesh3d/_paths.py"
  "import os\nPLUGIN_CANDIDATES = [\"${CMAKE_BINARY_DIR}/${_biomesh_plugin_rel}\"]\n")
file(RELATIVE_PATH _biomesh_py_to_prefix "/prefix/${BIOMESH_PYTHON_INSTALL_DIR}/biomesh3d" "/prefix")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py"
  "import os\nPLUGIN_CANDIDATES = [os.path.normpath(os.path.join(os.path.dirname(__file__), \"${_biomesh_py_to_prefix}\", \"${_biomesh_plugin_rel}\"))]\n")
add_custom_target(biomesh3d_python ALL DEPENDS ${_biomesh_py_outputs})
install(FILES ${_biomesh_py_outputs} "${CMAKE_CURRENT_BINARY_DIR}/install/_paths.py"
  DESTINATION "${BIOMESH_PYTHON_INSTALL_DIR}/biomesh3d")
