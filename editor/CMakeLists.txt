# Qt 6 Widgets + VTK. VTK's own Qt module is Qt 5 only on Debian, so the viewport hosts a
# vtkGenericOpenGLRenderWindow in a QOpenGLWidget itself (docs/vtk-in-qt6.md in ../shared).
# Qt and VTK are found in the top-level CMakeLists.txt (cmake/MgGui.cmake).
set(CMAKE_AUTOMOC ON)

add_library(mg_editor STATIC
  viewport/vtk_viewport.cpp viewport/vtk_viewport.h viewport/gl_setup.cpp viewport/gl_setup.h
  viewport/take_scene.cpp viewport/take_scene.h viewport/still_renderer.cpp viewport/still_renderer.h
  jobs/load_take_job.cpp jobs/load_take_job.h
  document/document.cpp document/document.h
  jobs/import_job.cpp jobs/import_job.h jobs/live_job.cpp jobs/live_job.h
  jobs/build_graph_job.cpp jobs/build_graph_job.h jobs/build_progress.cpp jobs/build_progress.h jobs/playback_job.cpp jobs/playback_job.h jobs/evaluation_job.cpp jobs/evaluation_job.h jobs/background.h
  jobs/sync_job.cpp jobs/sync_job.h jobs/measure_job.cpp jobs/measure_job.h
  views/signal_plot.cpp views/signal_plot.h views/distance_view.cpp views/distance_view.h
  views/graph_view.cpp views/graph_view.h views/graph_panel.cpp views/graph_panel.h views/build_dialog.cpp views/build_dialog.h views/playback_panel.cpp views/playback_panel.h views/evaluation_view.cpp views/evaluation_view.h views/search_settings_edit.cpp views/search_settings_edit.h views/live_panel.cpp views/live_panel.h views/live_plot.cpp views/live_plot.h
  views/label_track.cpp views/label_track.h views/trace_view.cpp views/trace_view.h views/transition_inspector.cpp views/transition_inspector.h
  controllers/evaluation_controller.cpp controllers/evaluation_controller.h
  controllers/graph_controller.cpp controllers/graph_controller.h
  controllers/labels_controller.cpp controllers/labels_controller.h
  controllers/review_controller.cpp controllers/review_controller.h
  controllers/live_controller.cpp controllers/live_controller.h
  controllers/playback_controller.cpp controllers/playback_controller.h
  controllers/project_controller.cpp controllers/project_controller.h
  controllers/takes_controller.cpp controllers/takes_controller.h
  main_window.cpp main_window.h)
target_include_directories(mg_editor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mg_editor
  PUBLIC mg_eval mg_live mg_review mg_runtime mg_graph mg_database Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL Qt6::Concurrent ${VTK_LIBRARIES}
  PRIVATE mg_options)
target_compile_definitions(mg_editor PUBLIC QT_NO_CAST_FROM_ASCII QT_NO_CAST_TO_ASCII QT_NO_FOREACH
                                            QT_NO_URL_CAST_FROM_STRING QT_DISABLE_DEPRECATED_BEFORE=0x060000)
vtk_module_autoinit(TARGETS mg_editor MODULES ${VTK_LIBRARIES})
