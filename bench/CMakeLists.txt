find_package(benchmark REQUIRED)
add_executable(qscope_bench bench_rollout.cpp)
target_link_libraries(qscope_bench PRIVATE qscope_core benchmark::benchmark qscope_flags)
target_compile_options(qscope_bench PRIVATE -O3)
set_target_properties(qscope_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Learning benchmarks (fit epoch, full fit, one BSF-NFQ-real-dyn iteration).
add_executable(qscope_bench_learning bench_learning.cpp)
target_link_libraries(qscope_bench_learning PRIVATE qscope_core benchmark::benchmark qscope_flags)
target_compile_options(qscope_bench_learning PRIVATE -O3)
set_target_properties(qscope_bench_learning PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Fitting: the lockstep fitter vs the Eigen FitMlp and the FMA peak (bench_fit.cpp).
add_executable(qscope_bench_fit bench_fit.cpp bench_fma_peak.cpp)
target_link_libraries(qscope_bench_fit PRIVATE qscope_store benchmark::benchmark qscope_flags)
target_compile_options(qscope_bench_fit PRIVATE -O3)
target_compile_definitions(qscope_bench_fit PRIVATE QSCOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(qscope_bench_fit PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Remote display: pointer-to-update latency at 1600x1000 and idle bytes, native VNC vs ws vs wss
# (see bench_serve.cpp).
if(QSCOPE_GUI)
  pkg_check_modules(QSCOPE_BENCH_VNCCLIENT REQUIRED IMPORTED_TARGET libvncclient)
  add_executable(qscope_bench_serve bench_serve.cpp)
  target_include_directories(qscope_bench_serve PRIVATE ${PROJECT_SOURCE_DIR}/tests/serve
                             ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(qscope_bench_serve PRIVATE qscope_serve PkgConfig::QSCOPE_BENCH_VNCCLIENT qscope_flags)
  set_target_properties(qscope_bench_serve PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# The explorer: slider change -> coarse / full slice on screen, UI frame times while computing.
if(QSCOPE_GUI)
  add_executable(qscope_bench_explorer bench_explorer.cpp)
  target_link_libraries(qscope_bench_explorer PRIVATE qscope_explorer_panels qscope_flags)
  set_target_properties(qscope_bench_explorer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# Rendering: plot frame time at 1600x1000 (3 x 10,000 points) and `qscope shot` cold start.
if(QSCOPE_GUI)
  add_executable(qscope_bench_render bench_render.cpp)
  target_link_libraries(qscope_bench_render PRIVATE qscope_plot qscope_render benchmark::benchmark
                        qscope_flags)
  target_compile_definitions(qscope_bench_render PRIVATE QSCOPE_BINARY="$<TARGET_FILE:qscope>")
  add_dependencies(qscope_bench_render qscope)
  set_target_properties(qscope_bench_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# The server's part of an iteration click: the release frame's time and what it drew.
if(QSCOPE_GUI)
  add_executable(qscope_bench_click bench_click.cpp)
  target_link_libraries(qscope_bench_click PRIVATE qscope_explorer_panels qscope_flags)
  set_target_properties(qscope_bench_click PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
