# One VTK module: the VTK-free algorithms of Core/ compiled together with their thin VTK
# wrappers in VTK/. Only the wrappers (CLASSES) are wrapped for ParaView's client-server layer.
set(classes
  VTK/vtkBioMeshDecimate
  VTK/vtkBioMeshEditSurface
  VTK/vtkBioMeshEllipsoidSource
  VTK/vtkBioMeshFair
  VTK/vtkBioMeshFillHoles
  VTK/vtkBioMeshHexFromLabels
  VTK/vtkBioMeshHexLayerInsertion
  VTK/vtkBioMeshImproveMesh
  VTK/vtkBioMeshLabelsToTets
  VTK/vtkBioMeshMeshWriter
  VTK/vtkBioMeshPhantomSource
  VTK/vtkBioMeshQuality
  VTK/vtkBioMeshRefineBase
  VTK/vtkBioMeshRefineHex
  VTK/vtkBioMeshRefineTet
  VTK/vtkBioMeshStairStepSurface
  VTK/vtkBioMeshSurfaceNets
  VTK/vtkBioMeshRemesh
  VTK/vtkBioMeshSurfaceCheck
  VTK/vtkBioMeshTetrahedralize)

set(core_sources
  Core/cell_metrics.cxx
  Core/fair.cxx
  Core/fill_holes.cxx
  Core/ellipsoid.cxx
  Core/hex_from_labels.cxx
  Core/hex_layer_insertion.cxx
  Core/hex_layer_pinches.cxx
  Core/hex_refine.cxx
  Core/hex_templates.cxx
  Core/hex_worst_cell.cxx
  Core/improve/classify.cxx
  Core/improve/flips.cxx
  Core/improve/insertion.cxx
  Core/improve/rebuild.cxx
  Core/improve/smoothing.cxx
  Core/label_volume.cxx
  Core/mesh_adjacency.cxx
  Core/mesh_agreement.cxx
  Core/mesh_export.cxx
  Core/exodus_export.cxx
  Core/memory_budget.cxx
  Core/improve_mesh.cxx
  Core/parallel.cxx
  Core/param_ranges.cxx
  Core/phantom.cxx
  Core/decimate.cxx
  Core/decimate_blocks.cxx
  Core/decimate_intersection_grid.cxx
  Core/decimate_relax.cxx
  Core/quality.cxx
  Core/stair_step_surface.cxx
  Core/surface_thickness.cxx
  Core/surface_wedges.cxx
  Core/surface_adjacency.cxx
  Core/surface_check.cxx
  Core/surface_edit.cxx
  Core/surface_features.cxx
  Core/surface_nets.cxx
  Core/remesh.cxx
  Core/surface_topology.cxx
  Core/tet_refine.cxx
  Core/tetgen_process.cxx
  Core/tet_pipeline.cxx
  Core/tet_blocks.cxx
  Core/tetrahedralize.cxx
  Core/triangle_geometry.cxx
  Core/triangle_locator.cxx)

set(core_headers
  Core/cell_metrics.h
  Core/cell_metrics_kernels.h
  Core/errors.h
  Core/fair.h
  Core/fill_holes.h
  Core/ellipsoid.h
  Core/greedy_colour.h
  Core/hex_from_labels.h
  Core/hex_layer_insertion.h
  Core/hex_layer_internal.h
  Core/hex_mesh.h
  Core/hex_refine.h
  Core/hex_templates.h
  Core/improve/improver.h
  Core/label_volume.h
  Core/mesh_adjacency.h
  Core/mesh_agreement.h
  Core/mesh_export.h
  Core/memory_budget.h
  Core/improve_mesh.h
  Core/parallel.h
  Core/param_ranges.h
  Core/phantom.h
  Core/progress.h
  Core/decimate.h
  Core/decimate_internal.h
  Core/quality.h
  Core/radix_sort.h
  Core/stair_step_surface.h
  Core/surface_thickness.h
  Core/surface_wedges.h
  Core/surface_adjacency.h
  Core/surface_check.h
  Core/surface_edit.h
  Core/surface_features.h
  Core/surface_nets.h
  Core/remesh.h
  Core/surface_mesh.h
  Core/surface_topology.h
  Core/tet_refine.h
  Core/tetgen_process.h
  Core/tet_pipeline.h
  Core/tet_blocks.h
  Core/tetrahedralize.h
  Core/triangle_geometry.h
  Core/triangle_locator.h
  Core/union_find.h
  Core/volume_mesh.h)

vtk_module_add_module(BioMesh3D::Filters
  CLASSES ${classes}
  SOURCES ${core_sources} VTK/vtkBioMeshConvert.cxx
  PRIVATE_HEADERS ${core_headers} VTK/vtkBioMeshConvert.h)

vtk_module_include(BioMesh3D::Filters
  PUBLIC
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/VTK>"
    "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/Core>"
  PRIVATE
    "${TETGEN_INCLUDE_DIR}")
vtk_module_link(BioMesh3D::Filters PRIVATE "${TETGEN_LIBRARY}" Eigen3::Eigen)

# verdict.h includes verdict_config.h, which Debian's paraview-dev does not install.
find_file(BIOMESH_VERDICT_CONFIG verdict_config.h PATHS ${VTK_PREFIX_PATH}/include PATH_SUFFIXES paraview-5.11 vtk-9.2 NO_CACHE)
if(NOT BIOMESH_VERDICT_CONFIG)
  vtk_module_include(BioMesh3D::Filters PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Core/compat")
endif()
