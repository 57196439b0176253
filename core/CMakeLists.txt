# GUI-free libraries. One target per folder; see cmake/MgCore.cmake for the Qt/VTK guard.
add_subdirectory(base)
add_subdirectory(math)
add_subdirectory(mocap)
add_subdirectory(sensors)
add_subdirectory(database)
add_subdirectory(demo)
add_subdirectory(graph)
mg_check_core_purity()
