# GL-free plot geometry, exports and scene JSON: no context needed.
file(GLOB QSCOPE_UI_GEOMETRY_TEST_SOURCES CONFIGURE_DEPENDS geometry/*.cpp)
qscope_add_test_suite(qscope_ui_geometry_tests SOURCES ${QSCOPE_UI_GEOMETRY_TEST_SOURCES} LIBS qscope_plot_geometry)

# Rendered: pixels, reference image, interaction, scenes and `qscope shot`.
file(GLOB QSCOPE_UI_TEST_SOURCES CONFIGURE_DEPENDS *.cpp)
qscope_add_test_suite(qscope_ui_tests SOURCES ${QSCOPE_UI_TEST_SOURCES} LIBS qscope_ui)
add_dependencies(qscope_ui_tests qscope)

# The explorer's GL-free logic: sweep service, state and scenes, session.
file(GLOB QSCOPE_EXPLORER_LOGIC_TEST_SOURCES CONFIGURE_DEPENDS explorer_logic/*.cpp)
qscope_add_test_suite(qscope_explorer_logic_tests SOURCES ${QSCOPE_EXPLORER_LOGIC_TEST_SOURCES} LIBS qscope_explorer_logic)
