# libFuzzer targets (clang only), built on their own:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DBIOMESH_FUZZ=ON && cmake --build build-fuzz
# The Core algorithms are compiled into each target with ASan + UBSan + fuzzer coverage;
# VTK (for vtkSMPTools and the exodusII library) and TetGen are linked as they are.
# .ci/fuzz builds them and runs each for a short time; README "Tests" gives the long run.
file(GLOB biomesh_core_sources "${PROJECT_SOURCE_DIR}/Filters/Core/*.cxx"
  "${PROJECT_SOURCE_DIR}/Filters/Core/improve/*.cxx")
add_library(biomesh_fuzz_core STATIC ${biomesh_core_sources})
target_include_directories(biomesh_fuzz_core PUBLIC "${PROJECT_SOURCE_DIR}/Filters/Core" "${TETGEN_INCLUDE_DIR}")
find_file(BIOMESH_FUZZ_VERDICT_CONFIG verdict_config.h PATHS ${VTK_PREFIX_PATH}/include PATH_SUFFIXES paraview-5.11 vtk-9.2 NO_CACHE)
if(NOT BIOMESH_FUZZ_VERDICT_CONFIG)
  target_include_directories(biomesh_fuzz_core PRIVATE "${PROJECT_SOURCE_DIR}/Filters/Core/compat")
endif()
target_compile_options(biomesh_fuzz_core PUBLIC -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
  -fno-sanitize-recover=undefined -gline-tables-only -O1)
target_link_libraries(biomesh_fuzz_core PUBLIC VTK::CommonCore VTK::verdict VTK::exodusII Eigen3::Eigen "${TETGEN_LIBRARY}")
foreach(t label_volume surface volume_mesh phantom_spec)
  add_executable(biomesh_fuzz_${t} fuzz_${t}.cxx)
  target_link_libraries(biomesh_fuzz_${t} PRIVATE biomesh_fuzz_core)
  target_link_options(biomesh_fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
