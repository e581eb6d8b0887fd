# What the programs share: a model in a checkpoint, batches from a dataset.
add_library(ptn_run STATIC batch.cpp model_io.cpp)
target_include_directories(ptn_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_run PUBLIC ptn_nn ptn_data ptn_checkpoint PRIVATE ptn_warnings)
