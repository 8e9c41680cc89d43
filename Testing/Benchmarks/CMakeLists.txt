# Side-by-side benchmarks (plain executables printing tables); see README "Benchmarks".
# Each also runs in ctest with --quick (smallest size) so that it cannot rot.
foreach(b phantom stair_step surface_nets remesh tetrahedralize quality fair decimate improve_mesh hex refine)
  add_executable(biomesh_bench_${b} bench_${b}.cxx)
  target_link_libraries(biomesh_bench_${b} PRIVATE BioMesh3D::Filters VTK::CommonCore
    VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore VTK::FiltersGeneral
    VTK::FiltersVerdict VTK::FiltersSources VTK::ImagingSources)
  add_test(NAME bench.smoke.${b} COMMAND biomesh_bench_${b} --quick)
endforeach()
# The hex bench's smoke run takes ~30 s: it starts among the first (Testing/CMakeLists.txt, COST).
set_tests_properties(bench.smoke.hex PROPERTIES COST 30)
target_link_libraries(biomesh_bench_refine PRIVATE VTK::FiltersModeling)
target_include_directories(biomesh_bench_tetrahedralize PRIVATE "${TETGEN_INCLUDE_DIR}")
target_link_libraries(biomesh_bench_tetrahedralize PRIVATE "${TETGEN_LIBRARY}")
# CGAL Mesh_3 on the same label volume, for the side-by-side end-to-end comparison
# (bench_pipeline.py --cgal). Optional: needs Debian's libcgal-dev (GPL; header-only, so only
# this executable is affected) and -DBIOMESH_BENCH_CGAL=ON; not built or run by .ci/run.
option(BIOMESH_BENCH_CGAL "Build the CGAL Mesh_3 comparison benchmark (needs libcgal-dev)" OFF)
if(BIOMESH_BENCH_CGAL)
  find_package(CGAL REQUIRED)
  add_executable(biomesh_bench_cgal_mesh3 bench_cgal_mesh3.cxx)
  target_link_libraries(biomesh_bench_cgal_mesh3 PRIVATE CGAL::CGAL BioMesh3D::Filters)
  # The same run with CGAL's parallel Mesh_3 (TBB, Parallel_tag, CGAL_CONCURRENT_MESH_3): how
  # CGAL's users run it, and the wall-clock reference of issue 25.
  find_package(TBB QUIET)
  include(CGAL_TBB_support)
  if(TARGET CGAL::TBB_support)
    add_executable(biomesh_bench_cgal_mesh3_tbb bench_cgal_mesh3.cxx)
    target_compile_definitions(biomesh_bench_cgal_mesh3_tbb PRIVATE CGAL_CONCURRENT_MESH_3)
    target_link_libraries(biomesh_bench_cgal_mesh3_tbb PRIVATE CGAL::CGAL CGAL::TBB_support
      BioMesh3D::Filters)
  else()
    message(STATUS "TBB not found: biomesh_bench_cgal_mesh3_tbb (parallel CGAL) is not built")
  endif()
endif()
# End to end (biomesh3d tet on the 25 M-voxel liver phantom, stage by stage, against the CGAL
# figures of issue 4): a script around the command-line tool.
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(SYSTEM_PYTHON3)
  add_test(NAME bench.smoke.pipeline COMMAND "${SYSTEM_PYTHON3}"
    "${CMAKE_CURRENT_SOURCE_DIR}/bench_pipeline.py" --quick --cli $<TARGET_FILE:biomesh3d>)
  # Issue 25's harness beside CGAL-TBB, on a 48^3 torso once each (only where CGAL-TBB is built).
  if(TARGET biomesh_bench_cgal_mesh3_tbb)
    add_test(NAME bench.smoke.pipeline_cgal_parallel COMMAND "${SYSTEM_PYTHON3}"
      "${CMAKE_CURRENT_SOURCE_DIR}/bench_pipeline.py" --quick --cli $<TARGET_FILE:biomesh3d>
      --cgal-parallel $<TARGET_FILE:biomesh_bench_cgal_mesh3_tbb>)
  endif()
  # Issue 26's in-process blocks against one block, on a 48^3 torso once each.
  add_test(NAME bench.smoke.pipeline_blocks COMMAND "${SYSTEM_PYTHON3}"
    "${CMAKE_CURRENT_SOURCE_DIR}/bench_pipeline.py" --quick --blocks 2 --cli $<TARGET_FILE:biomesh3d>)
  # The quality corpus (issue 23): --quick keeps the script working; the full run is a benchmark.
  add_test(NAME bench.smoke.corpus COMMAND "${SYSTEM_PYTHON3}"
    "${CMAKE_CURRENT_SOURCE_DIR}/bench_corpus.py" --quick --cli $<TARGET_FILE:biomesh3d>
    --out "${CMAKE_CURRENT_BINARY_DIR}/corpus_quick")
endif()
