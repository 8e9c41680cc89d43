find_package(GTest REQUIRED)
include(GoogleTest)

# GoogleTest suites: one file per algorithm (Core/) and the VTK wrappers (VTK/).
function(biomesh_gtest name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Common")
  target_link_libraries(${name} PRIVATE BioMesh3D::Filters VTK::CommonCore VTK::CommonDataModel
    VTK::CommonExecutionModel VTK::IOXMLParser GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300 LABELS unit
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endfunction()

biomesh_gtest(biomesh_core_tests
  Core/test_decimate.cxx
  Core/test_fair.cxx
  Core/test_fill_holes.cxx
  Core/test_hex_mesh.cxx
  Core/test_hex_refine.cxx
  Core/test_label_volume.cxx
  Core/test_mesh_agreement.cxx
  Core/test_improve_mesh.cxx
  Core/test_param_ranges.cxx
  Core/test_phantom.cxx
  Core/test_properties.cxx
  Core/test_quality.cxx
  Core/test_stair_step.cxx
  Core/test_surface_adjacency.cxx
  Core/test_surface_check.cxx
  Core/test_surface_edit.cxx
  Core/test_surface_nets.cxx
  Core/test_remesh.cxx
  Core/test_surface_topology.cxx
  Core/test_surface_thickness.cxx
  Core/test_surface_wedges.cxx
  Core/test_tetgen_process.cxx
  Core/test_tet_pipeline.cxx
  Core/test_tet_blocks.cxx
  Core/test_tetrahedralize.cxx
  Core/test_tet_refine.cxx
  Core/test_union_find.cxx)

# The hex refinement templates, checked exhaustively by a dependency-free program.
add_executable(biomesh_hex_templates_check Core/hex_templates_check.cxx)
target_link_libraries(biomesh_hex_templates_check PRIVATE BioMesh3D::Filters)
target_include_directories(biomesh_hex_templates_check PRIVATE "${CMAKE_SOURCE_DIR}/Filters/Core")
add_test(NAME HexTemplates.Exhaustive COMMAND biomesh_hex_templates_check)
set_tests_properties(HexTemplates.Exhaustive PROPERTIES TIMEOUT 120 LABELS unit)

# Acceptance runs on 128^3 phantoms (tens of seconds; not in the sanitizer build, where the
# smaller tests run the same stages instrumented).
if(NOT BIOMESH_SANITIZE)
  biomesh_gtest(biomesh_acceptance_tests
    Acceptance/test_surface_pipeline.cxx)
endif()

# biomesh3d's option table against Core's ranges (the table's source only: it needs no VTK).
biomesh_gtest(biomesh_cli_option_tests
  CLI/test_option_ranges.cxx
  "${PROJECT_SOURCE_DIR}/Apps/biomesh3d/options.cxx")
target_include_directories(biomesh_cli_option_tests PRIVATE "${PROJECT_SOURCE_DIR}/Apps/biomesh3d")

biomesh_gtest(biomesh_vtk_tests
  VTK/test_filters.cxx
  VTK/test_io.cxx
  VTK/test_xml_defaults.cxx)
target_link_libraries(biomesh_vtk_tests PRIVATE biomesh_io)
target_compile_definitions(biomesh_vtk_tests PRIVATE
  BIOMESH_XML_DIR="${PROJECT_SOURCE_DIR}/XML")

# pvpython: load the plugin and run every proxy. (Not in the sanitizer build: an ASan-built
# plugin cannot be loaded into the uninstrumented pvpython.)
find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
if(NOT BIOMESH_SANITIZE)
  set(biomesh_plugin_file "$<TARGET_FILE:BioMesh3D>")
  add_test(NAME pvpython.plugin
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_plugin.py" "${biomesh_plugin_file}" "${PROJECT_SOURCE_DIR}/Data")
  set_tests_properties(pvpython.plugin PROPERTIES TIMEOUT 300 ENVIRONMENT "VTK_SMP_BACKEND_IN_USE=STDThread")
  find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  # The `biomesh3d` Python module and `pvpython -m biomesh3d` give what the CLI gives.
  add_test(NAME pvpython.module
    COMMAND "${SYSTEM_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_module.py" "${PVPYTHON_EXECUTABLE}"
      "$<TARGET_FILE:biomesh3d>" "${BIOMESH_PYTHON_BUILD_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/module")
  set_tests_properties(pvpython.module PROPERTIES TIMEOUT 300)
  # BioMesh Labels To Tets on 1, 2 and 4 MPI ranks of pvbatch: one conforming mesh from the pieces.
  find_program(MPIEXEC_PROGRAM mpiexec REQUIRED)
  find_program(PVBATCH_EXECUTABLE pvbatch REQUIRED)
  add_test(NAME mpi.labels_to_tets_ranks
    COMMAND "${SYSTEM_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_mpi.py" "${MPIEXEC_PROGRAM}"
      "${PVBATCH_EXECUTABLE}" "${PVPYTHON_EXECUTABLE}" "${BIOMESH_PYTHON_BUILD_DIR}"
      "${CMAKE_CURRENT_BINARY_DIR}/mpi")
  set_tests_properties(mpi.labels_to_tets_ranks PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE)
  # What `cmake --install` puts down works: CLI, plugin auto-loading, Python module.
  add_test(NAME install.prefix
    COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/Install/test_install.sh" "${PROJECT_BINARY_DIR}"
      "${CMAKE_CURRENT_BINARY_DIR}/install_prefix" "${PVPYTHON_EXECUTABLE}")
  set_tests_properties(install.prefix PROPERTIES TIMEOUT 300)
  # The real ParaView GUI under Xvfb; skipped (exit 77, with the reason) where no X server starts.
  find_program(PARAVIEW_EXECUTABLE paraview)
  if(PARAVIEW_EXECUTABLE)
    add_test(NAME gui.paraview_smoke
      COMMAND "${SYSTEM_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/GUI/test_gui.py" "${PARAVIEW_EXECUTABLE}"
        "${biomesh_plugin_file}" "${CMAKE_CURRENT_BINARY_DIR}/gui")
    # Both start an X server (xvfb-run -a): started together they can race for the same display
    # ("bad X server connection"), so they never run at the same time.
    set_tests_properties(gui.paraview_smoke PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RESOURCE_LOCK xserver)
    add_test(NAME gui.readme_figures
      COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/GUI/test_figures.sh" "${PVPYTHON_EXECUTABLE}"
        "${PROJECT_SOURCE_DIR}/Apps/examples/readme_figures.py" "${BIOMESH_PYTHON_BUILD_DIR}"
        "${CMAKE_CURRENT_BINARY_DIR}/figures")
    set_tests_properties(gui.readme_figures PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK xserver)
  else()
    message(WARNING "paraview (the GUI) not found: the GUI smoke test is not registered")
  endif()
endif()

# The command line tool, each case its own test; outputs are read back with VTK's readers.
foreach(case tet_phantom_with_report tet_nrrd_file_and_options surface_and_quality surface_nets_extraction
    deterministic_across_threads_and_runs
    improve_command refine_command tet_electrodes
    phantom_command_writes_readable_volumes bad_inputs hex_commands torso_96_end_to_end
    large_anisotropic_volume_resample_3)
  add_test(NAME cli.${case}
    COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
      "${CMAKE_CURRENT_SOURCE_DIR}/CLI/test_cli.py" "$<TARGET_FILE:biomesh3d>"
      "${CMAKE_CURRENT_BINARY_DIR}/cli_${case}" "${PROJECT_SOURCE_DIR}/Data" ${case})
  set_tests_properties(cli.${case} PROPERTIES TIMEOUT 300)
endforeach()
set_tests_properties(cli.torso_96_end_to_end cli.large_anisotropic_volume_resample_3 PROPERTIES RUN_SERIAL TRUE)

# Real scans (Debian's libcgal-demo, installed by .ci/install-deps.sh): the real liver CT meshed
# end to end with the defaults (~45 s), asserting fidelity and the quality floors.
find_program(SYSTEM_PYTHON3_REAL python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME real.liver_default_tet
  COMMAND "${SYSTEM_PYTHON3_REAL}" "${CMAKE_CURRENT_SOURCE_DIR}/RealData/test_real_scans.py"
    "$<TARGET_FILE:biomesh3d>" "${CMAKE_CURRENT_BINARY_DIR}/real")
set_tests_properties(real.liver_default_tet PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# The real CT skull (same package), thresholded and meshed by hex layer insertion at 4 mm cells
# with the default surface (issue 24's acceptance: conformal, surface nodes on the surface or,
# at its 4 non-manifold edges, on necks at half a cell from them, min scaled Jacobian >= 0.3,
# bone volume within 2 %). ~49 s wall (37 s of it the hex command, most
# of that the hex improvement). 3 and 2 mm: Testing/Benchmarks/bench_skull_hex.py (over budget).
add_test(NAME real.skull_hex_layers
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/RealData/test_real_skull_hex.py"
    "$<TARGET_FILE:biomesh3d>" "${CMAKE_CURRENT_BINARY_DIR}/real_skull" 4)
set_tests_properties(real.skull_hex_layers PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
# The head phantom at 56^3 with the skull's outer and inner surfaces inserted into its label grid
# (issue 24's head model: conformal, min scaled Jacobian >= 0.3, the five materials' volumes,
# surface nodes on their surfaces). ~36 s wall (25 s the hex command), most of it the hex
# improvement.
add_test(NAME cli.head_hex_layers
  COMMAND "${PVPYTHON_EXECUTABLE}" --force-offscreen-rendering
    "${CMAKE_CURRENT_SOURCE_DIR}/CLI/test_head_hex.py"
    "$<TARGET_FILE:biomesh3d>" "${CMAKE_CURRENT_BINARY_DIR}/cli_head_hex" 56)
set_tests_properties(cli.head_hex_layers PROPERTIES TIMEOUT 300)

# A corpus ctest: bench_corpus.py through `biomesh3d tet` on the rows given (--only, --sizes,
# --synthetic-dims) asserting the floors given (--assert), printing where a missing row's three
# worst tets sit; NAME, the output directory under the build tree, then bench_corpus.py's options.
function(biomesh_corpus_test name outdir)
  add_test(NAME ${name}
    COMMAND "${SYSTEM_PYTHON3_REAL}" "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/bench_corpus.py" ${ARGN}
      --cli "$<TARGET_FILE:biomesh3d>" --worst 3 --pvpython "${PVPYTHON_EXECUTABLE}"
      --out "${CMAKE_CURRENT_BINARY_DIR}/${outdir}")
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
endfunction()
# The corpus of issue 23 at its small sizes through `biomesh3d tet` with the defaults: the torso
# at 64 and 72, three balls at 96, the liver phantom, and the synthetic phantoms at 48^3
# (Filters/Core/phantom.h: thin sheets and tubes, diagonal contacts, junctions, random blobs).
# Every floor is asserted on every row, with no exception list: a mesh, min dihedral >= 15
# degrees, scaled Jacobian >= 0.2, none inverted, voxel agreement >= 0.99, volumes of materials
# of 1000+ voxels within 1 %, thin materials within 3 %, every component of every material
# kept. A row that misses prints where its three worst tets sit. The real liver has its own
# test (real.liver_default_tet); the whole sweep (torso 64-192) is the benchmark bench_corpus.py.
biomesh_corpus_test(corpus.default_tet_floors corpus_small
  --sizes 64,72 --synthetic-dims 48 --only torso,balls,liver_phantom,thin,contacts,junctions,random
  --assert all)
# The 11-tissue thorax phantom (thin ribs) at 64x64x56, its default spacing, through `biomesh3d
# tet` with the defaults: the quality floors (a mesh, min dihedral >= 15 degrees, SJ >= 0.2, none
# inverted). Its fidelity rows (volumes, components: the ribs are half a voxel thick here and
# break into hundreds of pieces) are printed, not asserted.
biomesh_corpus_test(corpus.thorax_tet_floors corpus_thorax
  --sizes 64 --only thorax_64x64x56 --assert mesh,dihedral,SJ,inverted)
# The same thorax at the paper's voxel, 0.7 x 0.7 x 2.5 mm, 96x96x111, and the torso phantom at
# 1 x 1 x 3 mm: every floor. The default cuts their voxel faces into squares (StairStepParams::
# square_faces Auto); uncut, the thorax's faces are 15.6-degree slivers and it ended at SJ 0.097.
biomesh_corpus_test(corpus.thick_slices_tet_floors corpus_thick_slices
  --sizes 64 --only thorax_paper_96x96x111,aniso_torso --assert all)
# The thorax at its 2.8 x 2.8 x 2.5 mm voxel with twice the slices (128x128x222): ribs one voxel
# across whose voxels meet along edges. The quality floors (a mesh, min dihedral >= 15, SJ >=
# 0.2, none inverted): fairing holds the pinches' stars (TetPipelineParams::hold_pinches); without
# that it ended at SJ 0.189.
biomesh_corpus_test(corpus.thorax_ribs_tet_floors corpus_thorax_ribs
  --sizes 64 --only thorax_tall --assert mesh,dihedral,SJ,inverted)

# The plain VTK program runs its pipeline and reads its output back.
add_test(NAME example.vtk_pipeline
  COMMAND biomesh3d_vtk_example "${CMAKE_CURRENT_BINARY_DIR}/example_torso.vtu" 32)

# Export round trips with real readers (Debian's python3-meshio, gmsh -check).
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SYSTEM_PYTHON3)
  add_test(NAME export.meshio_gmsh
    COMMAND "${SYSTEM_PYTHON3}" "${CMAKE_CURRENT_SOURCE_DIR}/Export/test_export.py"
      "$<TARGET_FILE:biomesh3d>" "${CMAKE_CURRENT_BINARY_DIR}/export" "${PVPYTHON_EXECUTABLE}")
  set_tests_properties(export.meshio_gmsh PROPERTIES TIMEOUT 300)
endif()

# The longest tests start first (CTest runs higher COST first; a fresh checkout has no timing
# history, so without this they started in declaration order and the liver CT ran last on one
# core). The costs are their seconds in a clean-clone CI run (the hex ones after the faster
# worst-cell pass).
foreach(cost_test corpus.default_tet_floors:54 real.skull_hex_layers:49 cli.head_hex_layers:36
    real.liver_default_tet:36 cli.hex_commands:29 pvpython.plugin:28 pvpython.module:25
    export.meshio_gmsh:25 gui.paraview_smoke:23)
  string(REPLACE ":" ";" cost_pair "${cost_test}")
  list(GET cost_pair 0 cost_name)
  list(GET cost_pair 1 cost_seconds)
  if(TEST ${cost_name})
    set_tests_properties(${cost_name} PROPERTIES COST ${cost_seconds})
  endif()
endforeach()
