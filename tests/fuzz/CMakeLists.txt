# libFuzzer targets, one per reader (clang, with the asan preset's ASan + UBSan). Each runs as a
# CTest test for a bounded time, seeded with the shared recordings when they are present.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MG_BUILD_FUZZ needs clang (use the asan preset)")
endif()
set(MG_FUZZ_SECONDS 25 CACHE STRING "How long each fuzz target runs in the test suite")
set(DATA ${MG_SHARED_DIR}/data)

function(mg_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SEEDS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE mg_graph mg_database mg_options)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME ${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}> ${MG_FUZZ_SECONDS}
                   ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name} ${ARG_SEEDS})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

set(FIX ${PROJECT_SOURCE_DIR}/tests/fixtures)
mg_fuzz_target(fuzz_bvh SEEDS ${FIX}/t_pose.bvh ${DATA}/cmu-bvh/131_01.bvh)
mg_fuzz_target(fuzz_asf SEEDS ${DATA}/hdm05/HDM_dg.asf ${DATA}/cmu-asf-amc/07-walk.asf)
mg_fuzz_target(fuzz_amc SEEDS ${DATA}/hdm05/HDM_dg_06-03_03_120.amc)
mg_fuzz_target(fuzz_c3d SEEDS ${DATA}/hdm05/HDM_dg_06-03_03_120.c3d ${DATA}/gears-golf-c3d/C3D_TA_Iron.c3d)
mg_fuzz_target(fuzz_nexus_csv SEEDS ${DATA}/utd-mhad/a01_s1_t1.trajectories.csv)
mg_fuzz_target(fuzz_accel_csv SEEDS ${DATA}/utd-mhad/a01_s1_t1.accel.csv)
mg_fuzz_target(fuzz_manifest SEEDS ${DATA}/utd-mhad/manifest.csv)
mg_fuzz_target(fuzz_project SEEDS ${FIX}/t_pose.mgproj)
mg_fuzz_target(fuzz_graph SEEDS ${FIX}/small.mggraph)
