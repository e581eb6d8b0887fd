# The thin Vulkan runtime: devices, memory, kernels, command graphs. Knows nothing of neural networks.
add_library(ptn_runtime STATIC
  allocator.cpp
  buffer.cpp
  context.cpp
  device_info.cpp
  dispatch_split.cpp
  error.cpp
  graph.cpp
  hazards.cpp
  instance.cpp
  kernel.cpp
  limits.cpp
  loader.cpp
  spirv_reflect.cpp)
target_include_directories(ptn_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_runtime PUBLIC volk PRIVATE ptn_warnings)
