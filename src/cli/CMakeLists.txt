# The qscope executable: one file per subcommand, each registering itself with the dispatcher.
# Numeric subcommands link only qscope_core, qscope_store and qscope_experiment; GUI ones are added
# with QSCOPE_GUI.
set(QSCOPE_CLI_SOURCES
  main.cpp
  command.cpp
  common.cpp
  cmd_dataset.cpp
  cmd_eval.cpp
  cmd_slice.cpp
  task_flags.cpp
  cmd_train.cpp
  cmd_retrain.cpp
  cmd_merge.cpp
)
set(QSCOPE_CLI_GUI_SOURCES
  cmd_shot.cpp
  cmd_explore.cpp
  cmd_reproduce.cpp
)
add_executable(qscope ${QSCOPE_CLI_SOURCES})
if(QSCOPE_GUI AND QSCOPE_CLI_GUI_SOURCES)
  target_sources(qscope PRIVATE ${QSCOPE_CLI_GUI_SOURCES})
  target_link_libraries(qscope PRIVATE qscope_ui qscope_figures)
endif()
target_link_libraries(qscope PRIVATE qscope_experiment qscope_store qscope_core CLI11::CLI11 qscope_flags)
set_target_properties(qscope PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# qscope serve: the remote display (src/serve); shows the explorer once src/ui implements it
if(QSCOPE_GUI AND TARGET qscope_serve)
  target_sources(qscope PRIVATE cmd_serve.cpp)
  target_link_libraries(qscope PRIVATE qscope_serve)
  if(TARGET qscope_ui AND EXISTS ${PROJECT_SOURCE_DIR}/src/ui/explorer_app.cpp)
    target_link_libraries(qscope PRIVATE qscope_ui)
    set_source_files_properties(cmd_serve.cpp PROPERTIES COMPILE_DEFINITIONS QSCOPE_SERVE_HAS_EXPLORER)
  endif()
endif()
