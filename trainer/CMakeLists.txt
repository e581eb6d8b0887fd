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
target_link_libraries(ptn-data PRIVATE ptn_data ptn_dist ptn_app CLI11::CLI11 ptn_warnings)

# Trainer building blocks (CPU only): checkpoints, exports and plots.
add_subdirectory(checkpoint)
add_subdirectory(export)
add_subdirectory(dist)
add_subdirectory(run)

# ptn-train: the training loop (trainer/run/trainer.h).
add_executable(ptn-train ptn_train.cpp)
target_link_libraries(ptn-train PRIVATE ptn_run CLI11::CLI11 ptn_warnings)

# ptn-pretrain: encoder pre-training (trainer/pretrain).
add_subdirectory(pretrain)
add_executable(ptn-pretrain ptn_pretrain.cpp)
target_link_libraries(ptn-pretrain PRIVATE ptn_pretrain CLI11::CLI11 ptn_warnings)

# Using a trained model: prediction and evaluation (trainer/infer).
add_subdirectory(infer)

# ptn-eval: the paper's protocol on a split, with the mean-shape and nearest-neighbour baselines.
add_executable(ptn-eval ptn_eval.cpp)
target_link_libraries(ptn-eval PRIVATE ptn_infer ptn_dist ptn_app CLI11::CLI11 ptn_warnings)

# ptn-predict: one image (a file, or a dataset's view) to .npy, .binvox, .obj and a picture.
add_executable(ptn-predict ptn_predict.cpp)
target_link_libraries(ptn-predict PRIVATE ptn_infer ptn_app CLI11::CLI11 ptn_warnings)

ptn_unoptimised_when_sanitized(ptn-selfcheck ptn-data ptn-train ptn-pretrain ptn-eval ptn-predict)
