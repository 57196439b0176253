# Where tests, benchmarks and fuzzers find the shared recordings and our fixtures.
add_library(mg_test_support INTERFACE)
target_include_directories(mg_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(mg_test_support INTERFACE
  MG_SHARED_DATA_DIR="${MG_SHARED_DIR}/data"
  MG_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/tests/fixtures")

if(MG_BUILD_TESTS)
  add_subdirectory(unit)
endif()
if(MG_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
if(MG_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MG_BUILD_TESTS AND MG_BUILD_GUI)
  add_subdirectory(editor)
endif()
