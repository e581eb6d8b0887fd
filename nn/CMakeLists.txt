# Kernels and their launchers (no raw Vulkan handles here), with CPU references.
# Every nn/<name>.cpp and shaders/<name>.comp is picked up, so adding a kernel
# is adding files (see docs/architecture.md).
file(GLOB PTN_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
file(GLOB PTN_NN_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.comp)
add_library(ptn_nn STATIC ${PTN_NN_SOURCES})
ptn_embed_shaders(ptn_nn NAMESPACE ptn::shaders SOURCES ${PTN_NN_SHADERS})
target_link_libraries(ptn_nn PUBLIC ptn_runtime Eigen3::Eigen PRIVATE ptn_warnings)
