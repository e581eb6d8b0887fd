# What the programs share: a model in a checkpoint, batches from a dataset.
add_library(ptn_run STATIC batch.cpp model_io.cpp options.cpp pretrain_batch.cpp run_log.cpp stop_signal.cpp train_cli.cpp trainer.cpp)
target_include_directories(ptn_run PUBLIC ${PROJECT_SOURCE_DIR})
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(ptn_run PUBLIC ptn_nn ptn_dist ptn_data ptn_checkpoint ptn_export ptn_app nlohmann_json::nlohmann_json
                      CLI11::CLI11 PRIVATE ptn_warnings)
