find_package(Qt6 REQUIRED COMPONENTS LinguistTools)
set(CMAKE_AUTORCC ON)
add_executable(mgstudio main.cpp ${PROJECT_SOURCE_DIR}/resources/resources.qrc)
target_link_libraries(mgstudio PRIVATE mg_editor mg_options)
target_compile_definitions(mgstudio PRIVATE MG_VERSION="${PROJECT_VERSION}")
vtk_module_autoinit(TARGETS mgstudio MODULES ${VTK_LIBRARIES})
qt_add_translations(mgstudio TS_FILES ${PROJECT_SOURCE_DIR}/translations/mgstudio_de.ts
                    LUPDATE_OPTIONS -no-obsolete)
install(TARGETS mgstudio RUNTIME DESTINATION bin)
