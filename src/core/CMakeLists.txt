# qscope_core: numbers only (std + Eigen). Never GL, ImGui, VNC or UI file formats.
add_library(qscope_core STATIC
  cartpole.cpp
  dataset.cpp
  evaluate.cpp
  parallel.cpp
  policy.cpp
  qnet_kernel.cpp
  rollout.cpp
  slice.cpp
  mlp.cpp
  adam.cpp
  train.cpp
  model.cpp
  nfq.cpp
)
target_include_directories(qscope_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(qscope_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE qscope_flags)
target_compile_options(qscope_core PRIVATE -O3)
