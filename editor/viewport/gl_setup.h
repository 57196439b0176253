#pragma once
// Must run before QApplication is created: the OpenGL format VTK needs (3.2 core, no
// multisampling in the context) and the xcb platform (Debian's VTK initialises GLEW through
// GLX only, which fails under Wayland).
namespace mg::editor {
void prepare_gl_environment();
}
