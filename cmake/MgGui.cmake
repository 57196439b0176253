# Qt 6 and VTK for the editor, mgstudio and the GUI tests. VTK's components are listed
# explicitly: without a list Debian's VTK config looks for Qt 5 (docs/vtk-in-qt6.md).
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets OpenGL OpenGLWidgets Concurrent Test)
find_package(MPI COMPONENTS C)  # Debian's VTK config refers to MPI::MPI_C
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonColor FiltersSources FiltersGeneral FiltersCore
  RenderingCore RenderingOpenGL2 RenderingUI InteractionStyle RenderingFreeType RenderingAnnotation)
foreach(lib IN LISTS VTK_LIBRARIES)
  if(lib MATCHES "Qt")
    message(FATAL_ERROR "VTK module ${lib} is built against Qt 5 on Debian and must not be linked")
  endif()
endforeach()
