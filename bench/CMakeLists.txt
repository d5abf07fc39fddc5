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
