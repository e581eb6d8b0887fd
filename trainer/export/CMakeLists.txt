# ptn_export: what the trainer programs write for people and other tools (CPU only):
# predicted volumes as .npy, binvox and meshes, and PNG plots of training and evaluation.
add_library(ptn_export STATIC
  binvox.cpp
  file_bytes.cpp
  marching.cpp
  npy.cpp
  plot.cpp
  plot_raster.cpp
  ticks.cpp)
target_include_directories(ptn_export PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_export PUBLIC ptn_data_core PRIVATE ptn_data_render ptn_warnings)
