# The data pipeline (CPU only) and the programs.
add_subdirectory(data)

# ptn-selfcheck: lists devices and checks that kernels run and agree with the CPU.
add_executable(ptn-selfcheck selfcheck.cpp)
target_link_libraries(ptn-selfcheck PRIVATE ptn_nn CLI11::CLI11 ptn_warnings)

# Shared by the programs: progress lines.
add_library(ptn_app STATIC progress.cpp)
target_include_directories(ptn_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_app PRIVATE ptn_warnings)

# ptn-data: datasets from ShapeNetCore, mesh folders or procedural shapes.
add_executable(ptn-data ptn_data.cpp)
target_link_libraries(ptn-data PRIVATE ptn_data ptn_app CLI11::CLI11 ptn_warnings)

# Trainer building blocks (CPU only): checkpoints, exports and plots.
add_subdirectory(checkpoint)
add_subdirectory(export)
add_subdirectory(run)
