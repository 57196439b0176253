add_subdirectory(mgtool)
if(MG_BUILD_GUI)
  add_subdirectory(mgstudio)
endif()
