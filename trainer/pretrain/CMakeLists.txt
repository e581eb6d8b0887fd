# Encoder pre-training: the curriculum loop behind ptn-pretrain.
add_library(ptn_pretrain STATIC options.cpp pretrainer.cpp)
target_include_directories(ptn_pretrain PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_pretrain PUBLIC ptn_run PRIVATE ptn_warnings)
