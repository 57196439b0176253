# GUI and rendering tests: they need an X server (run under xvfb-run, see README) and Mesa.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(mg_editor_tests test_viewport.cpp test_graph_editor.cpp test_authoring.cpp test_annotating.cpp test_review.cpp test_view_baselines.cpp test_editor_hostile.cpp test_build_progress.cpp)
target_link_libraries(mg_editor_tests PRIVATE mg_demo mg_editor mg_test_support Qt6::Test GTest::gtest mg_options)
target_compile_definitions(mg_editor_tests PRIVATE
  MG_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/baselines"
  MG_ACTUAL_DIR="${CMAKE_CURRENT_BINARY_DIR}/actual")
vtk_module_autoinit(TARGETS mg_editor_tests MODULES ${VTK_LIBRARIES})
# One at a time (RUN_SERIAL): two of them bound how long the GUI thread goes without an event while
# a job runs, and painting under Xvfb's software GL slows several-fold when another test shares
# the two cores.
gtest_discover_tests(mg_editor_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS gui RUN_SERIAL TRUE
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb")

# The Qt 5 runtime is on the machine (libvtk9.1 pulls it in) but must never be loaded by us.
add_test(NAME mgstudio_links_no_qt5
         COMMAND sh -c "ldd \"$<TARGET_FILE:mgstudio>\" | grep -E 'libQt5|GUISupportQt|RenderingQt' && exit 1 || exit 0")
set_tests_properties(mgstudio_links_no_qt5 PROPERTIES LABELS gui)

# The command users run to make a picture of a take.
add_test(NAME mgstudio_screenshot_cli
         COMMAND ${CMAKE_COMMAND} -DMGSTUDIO=$<TARGET_FILE:mgstudio> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/actual/cli_shot.png
                 -DINPUT=${PROJECT_SOURCE_DIR}/tests/fixtures/t_pose.bvh -P ${CMAKE_CURRENT_SOURCE_DIR}/screenshot_cli.cmake)
set_tests_properties(mgstudio_screenshot_cli PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=xcb")

# mgstudio as scripts run it: screenshots of broken projects end, outputs never replace inputs.
add_executable(mg_mgstudio_cli_tests test_mgstudio_cli.cpp)
target_link_libraries(mg_mgstudio_cli_tests PRIVATE mg_test_support GTest::gtest_main nlohmann_json::nlohmann_json fmt::fmt mg_options)
target_compile_definitions(mg_mgstudio_cli_tests PRIVATE MGSTUDIO_PATH="$<TARGET_FILE:mgstudio>" MGTOOL_PATH="$<TARGET_FILE:mgtool>")
add_dependencies(mg_mgstudio_cli_tests mgstudio mgtool)
gtest_discover_tests(mg_mgstudio_cli_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS gui RUN_SERIAL TRUE
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb")

# The Live dock: replays and scripted fake controllers through the window (mgtool makes the
# demo graph and gives the reference walk). Its own program: it keeps its QSettings apart.
add_executable(mg_live_dock_tests test_live.cpp)
target_link_libraries(mg_live_dock_tests PRIVATE mg_demo mg_editor mg_test_support Qt6::Test GTest::gtest mg_options)
target_compile_definitions(mg_live_dock_tests PRIVATE MGTOOL_PATH="$<TARGET_FILE:mgtool>"
  MG_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/baselines"
  MG_ACTUAL_DIR="${CMAKE_CURRENT_BINARY_DIR}/actual")
add_dependencies(mg_live_dock_tests mgtool)
vtk_module_autoinit(TARGETS mg_live_dock_tests MODULES ${VTK_LIBRARIES})
gtest_discover_tests(mg_live_dock_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS gui RUN_SERIAL TRUE
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb")
