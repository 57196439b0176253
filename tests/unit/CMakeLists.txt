find_package(GTest REQUIRED)
include(GoogleTest)

# One executable for the core tests keeps link time low; tests are listed per case in CTest.
add_executable(mg_core_tests
  test_text.cpp test_file.cpp test_rotation.cpp test_bvh.cpp test_asf_amc.cpp test_c3d.cpp test_nexus_csv.cpp
  test_accel_csv.cpp test_manifest.cpp test_hdm05_agreement.cpp test_hostile_input.cpp test_hid_capture.cpp test_wiimote.cpp test_wiimote_driver.cpp test_pads.cpp test_frame_assembler.cpp test_device_manager.cpp
  test_filter.cpp test_virtual_accel.cpp test_sync.cpp test_project.cpp test_session_import.cpp test_calibration.cpp test_database.cpp test_demo.cpp test_alignment.cpp test_distance.cpp test_graph.cpp test_match_search.cpp test_acceptance.cpp test_paper_search.cpp test_search_settings.cpp test_eval.cpp test_synthesizer.cpp test_transition_quality.cpp test_approximate.cpp alloc_probe.cpp)
target_link_libraries(mg_core_tests PRIVATE mg_eval mg_live mg_review mg_runtime mg_graph mg_demo mg_devices mg_database mg_test_support GTest::gtest_main GTest::gmock fmt::fmt mg_options)
gtest_discover_tests(mg_core_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS core)

add_executable(mg_mgtool_tests test_mgtool.cpp test_mgtool_hostile.cpp test_mgtool_hid.cpp test_mgtool_live.cpp)
target_link_libraries(mg_mgtool_tests PRIVATE mg_graph mg_test_support GTest::gtest_main nlohmann_json::nlohmann_json fmt::fmt mg_options)
target_compile_definitions(mg_mgtool_tests PRIVATE MGTOOL_PATH="$<TARGET_FILE:mgtool>")
add_dependencies(mg_mgtool_tests mgtool)
gtest_discover_tests(mg_mgtool_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS cli)
