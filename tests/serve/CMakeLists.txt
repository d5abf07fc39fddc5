# [serve]: the remote display through real VNC connections (libvncclient), the qscope serve
# process (flags, signals, soak), and a real browser (node + playwright-core + Debian chromium).
pkg_check_modules(QSCOPE_VNCCLIENT REQUIRED IMPORTED_TARGET libvncclient)
qscope_add_test_suite(qscope_serve_tests
  SOURCES test_remote_display.cpp test_serve_cli.cpp test_serve_front.cpp test_serve_protocol.cpp test_serve_units.cpp
  LIBS qscope_serve PkgConfig::QSCOPE_VNCCLIENT)
target_include_directories(qscope_serve_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(qscope_serve_tests qscope)

# The browser test: exits 77 (skipped, with the reason) only when node_modules/playwright-core
# or /usr/bin/chromium is absent; scripts/setup.sh installs both.
find_program(QSCOPE_NODE node)
if(QSCOPE_NODE)
  add_test(NAME serve_browser_novnc
           COMMAND ${QSCOPE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
                   --qscope $<TARGET_FILE:qscope> --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(serve_browser_novnc PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240 LABELS serve)
else()
  message(STATUS "node not found: the serve browser test is not registered (apt install nodejs)")
endif()
