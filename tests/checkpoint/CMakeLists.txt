# Checkpoint tests: no device needed.
add_executable(ptn_checkpoint_tests
  tensor_test.cpp
  format_test.cpp
  corrupt_test.cpp
  file_test.cpp
  run_dir_test.cpp)
target_link_libraries(ptn_checkpoint_tests PRIVATE ptn_checkpoint GTest::gtest_main ptn_warnings)
ptn_test_binary(ptn_checkpoint_tests)
gtest_discover_tests(ptn_checkpoint_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)

# Reads back every checkpoint of a run directory, for tests/kill_resume.sh.
add_executable(ptn_check_run check_run.cpp)
target_link_libraries(ptn_check_run PRIVATE ptn_checkpoint ptn_warnings)

# Compares two checkpoints' tensors, for tests/mpi_train.sh.
add_executable(ptn_compare_checkpoints compare_checkpoints.cpp)
target_link_libraries(ptn_compare_checkpoints PRIVATE ptn_checkpoint ptn_warnings)
