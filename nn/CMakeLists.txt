# Kernels and their launchers (no raw Vulkan handles here), with CPU references.
# Every nn/<name>.cpp and shaders/<name>.comp is picked up, so adding a kernel
# is adding files (see docs/architecture.md).

# The camera is plain CPU math shared with the data pipeline, which needs no Vulkan.
add_library(ptn_camera STATIC camera.cpp)
target_include_directories(ptn_camera PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_camera PUBLIC Eigen3::Eigen PRIVATE ptn_warnings)

file(GLOB PTN_NN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM PTN_NN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/camera.cpp)
file(GLOB PTN_NN_SHADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.comp)
# The GEMM kernels also come with texel-buffer inputs, linear_backward_weight with its
# x as rgba32f texels, conv_col2im, channels_last and the projection's forward with their
# input as r32f texels (shaders/inputs.glsl); the element-wise kernels with a CPU build
# (shaders/stream.glsl).
set(PTN_NN_TEXEL_SHADERS conv_col conv_gather conv_weight_grad)
set(PTN_NN_TEXEL1_SHADERS channels_last conv_col2im perspective_projection_forward)
set(PTN_NN_TEXEL4_SHADERS linear_backward_weight)
set(PTN_NN_STREAM_SHADERS adam activation_forward activation_backward axpy bias_grad iou losses
    perspective_projection_backward_resolve reduce_sum)
foreach(list PTN_NN_TEXEL_SHADERS PTN_NN_TEXEL1_SHADERS PTN_NN_TEXEL4_SHADERS PTN_NN_STREAM_SHADERS)
  list(TRANSFORM ${list} PREPEND ${PROJECT_SOURCE_DIR}/shaders/)
  list(TRANSFORM ${list} APPEND .comp)
  list(REMOVE_ITEM PTN_NN_SHADERS ${${list}})
endforeach()
add_library(ptn_nn STATIC ${PTN_NN_SOURCES})
ptn_embed_shaders(ptn_nn NAMESPACE ptn::shaders SOURCES ${PTN_NN_SHADERS} TEXEL_SOURCES ${PTN_NN_TEXEL_SHADERS}
                  TEXEL1_SOURCES ${PTN_NN_TEXEL1_SHADERS}
                  TEXEL4_SOURCES ${PTN_NN_TEXEL4_SHADERS} STREAM_SOURCES ${PTN_NN_STREAM_SHADERS})
target_link_libraries(ptn_nn PUBLIC ptn_runtime ptn_camera Eigen3::Eigen PRIVATE ptn_warnings)
