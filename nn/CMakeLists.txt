# Kernels and their launchers (no raw Vulkan handles here), with CPU references.
add_library(ptn_nn STATIC
  axpy.cpp
  fill.cpp
  reduce_sum.cpp)
ptn_embed_shaders(ptn_nn NAMESPACE ptn::shaders SOURCES
  ${PROJECT_SOURCE_DIR}/shaders/axpy.comp
  ${PROJECT_SOURCE_DIR}/shaders/fill.comp
  ${PROJECT_SOURCE_DIR}/shaders/reduce_sum.comp)
target_link_libraries(ptn_nn PUBLIC ptn_runtime Eigen3::Eigen PRIVATE ptn_warnings)
