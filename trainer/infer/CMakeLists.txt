# ptn_infer: what ptn-eval and ptn-predict share: a checkpoint's model predicting volumes in
# chunks, identity codes, IoU, the paper's baselines and the evaluation's reports.
find_package(nlohmann_json 3 REQUIRED)
add_library(ptn_infer STATIC
  baselines.cpp
  figure.cpp
  identity.cpp
  input.cpp
  iou.cpp
  nearest.cpp
  outputs.cpp
  predictor.cpp
  report.cpp
  tally.cpp)
target_include_directories(ptn_infer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_infer PUBLIC ptn_run ptn_export ptn_data
                      PRIVATE nlohmann_json::nlohmann_json ptn_warnings)
