# qscope_serve: the remote display. LibVNCServer (threaded) serves FrameDriver captures over RFB
# and WebSocket on one port; a small static HTTP server hands out Debian's noVNC client.
pkg_check_modules(QSCOPE_VNCSERVER REQUIRED IMPORTED_TARGET libvncserver)

add_library(qscope_serve STATIC
  demo_ui.cpp
  keysym_text.cpp
  remote_display.cpp
  serve_options.cpp
  static_http.cpp
  tcp_listen.cpp
)
target_include_directories(qscope_serve PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(qscope_serve PRIVATE QSCOPE_NOVNC_DIR="/usr/share/novnc")
target_link_libraries(qscope_serve PUBLIC qscope_render PkgConfig::QSCOPE_VNCSERVER Threads::Threads
                      PRIVATE qscope_flags)
target_compile_options(qscope_serve PRIVATE -O2)
