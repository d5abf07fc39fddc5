// Debian ships Dear ImGui's backends as sources only; this compiles the OpenGL3 one with a
// custom loader (its embedded loader fails under OSMesa): the GL prototypes come from
// <GL/glext.h> and the symbols from libOSMesa.
#include "render/gl.h"
#define IMGUI_IMPL_OPENGL_LOADER_CUSTOM 1
#include QSCOPE_IMGUI_OPENGL3_SOURCE
