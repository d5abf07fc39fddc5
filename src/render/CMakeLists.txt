# qscope_render: OSMesa context, ImGui frame driver (OpenGL3 backend from Debian's sources),
# PNG capture, run-time GLSL, the heat-map colormap pass.
pkg_check_modules(QSCOPE_OSMESA REQUIRED IMPORTED_TARGET osmesa)
set(QSCOPE_IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends
    CACHE PATH "Debian's Dear ImGui backend sources")
if(NOT EXISTS ${QSCOPE_IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "imgui_impl_opengl3.cpp not found in ${QSCOPE_IMGUI_BACKEND_DIR} (apt install libimgui-dev)")
endif()

# the backend, compiled without our warnings (it is not our code)
add_library(qscope_imgui_backend STATIC imgui_impl_opengl3_osmesa.cpp)
target_compile_definitions(qscope_imgui_backend PRIVATE
  QSCOPE_IMGUI_OPENGL3_SOURCE="${QSCOPE_IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp")
target_include_directories(qscope_imgui_backend PRIVATE ${PROJECT_SOURCE_DIR}/src /usr/include/imgui/backends)
target_link_libraries(qscope_imgui_backend PUBLIC PkgConfig::QSCOPE_IMGUI PkgConfig::QSCOPE_OSMESA)

add_library(qscope_render STATIC
  draw_damage.cpp
  frame_driver.cpp
  heatmap_texture.cpp
  image.cpp
  input_queue.cpp
  paths.cpp
  shader.cpp
)
target_include_directories(qscope_render PUBLIC ${PROJECT_SOURCE_DIR}/src PRIVATE /usr/include/imgui/backends)
target_compile_definitions(qscope_render PRIVATE QSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(qscope_render PUBLIC qscope_imgui_backend PkgConfig::QSCOPE_IMGUI PkgConfig::QSCOPE_OSMESA
                      PkgConfig::QSCOPE_STB PRIVATE qscope_flags)
target_compile_options(qscope_render PRIVATE -O2)
