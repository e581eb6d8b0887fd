# ptn_infer: predictor and encoder on the device (lavapipe in CI), baselines, IoU and reports
# on the CPU, and ptn-eval / ptn-predict end to end on a tiny synthetic dataset.
find_package(nlohmann_json 3 REQUIRED)
add_executable(ptn_infer_tests
  predictor_test.cpp
  baselines_test.cpp
  report_test.cpp)
target_link_libraries(ptn_infer_tests PRIVATE ptn_infer nlohmann_json::nlohmann_json GTest::gtest_main ptn_warnings)
ptn_test_binary(ptn_infer_tests)
gtest_discover_tests(ptn_infer_tests DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "PTN_VALIDATION=1" TIMEOUT 120)

# Writes a freshly initialised model's checkpoint for the program tests.
add_executable(ptn_infer_make_checkpoint make_checkpoint.cpp)
target_link_libraries(ptn_infer_make_checkpoint PRIVATE ptn_run ptn_warnings)

add_test(NAME ptn_eval_predict_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/programs.sh
  $<TARGET_FILE:ptn-data> $<TARGET_FILE:ptn-eval> $<TARGET_FILE:ptn-predict>
  $<TARGET_FILE:ptn_infer_make_checkpoint> ${CMAKE_CURRENT_SOURCE_DIR}/../expect_error.sh)
set_tests_properties(ptn_eval_predict_cli PROPERTIES ENVIRONMENT "PTN_VALIDATION=1" TIMEOUT 300)
