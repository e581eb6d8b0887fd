# GoogleTest suite, run by ctest on whatever device PTN_DEVICE picks (lavapipe in CI),
# always under the validation layer with synchronization validation.
find_package(GTest REQUIRED)
include(GoogleTest)

# Compile settings of a gtest binary. Its common headers are compiled once for the binary
# rather than once per file: gtest and vk_test.h were 3.4 s of a test file's 4-8 s (g++ -O3).
# Never a unity build (the sanitizer job's): test files each name their own Case, kN, cases.
function(ptn_test_binary target)
  target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <string> <vector> ${ARGN})
  set_target_properties(${target} PROPERTIES UNITY_BUILD OFF)
  ptn_unoptimised_when_sanitized(${target})
endfunction()

# tests/ mirrors the source tree: runtime/, nn/ and, for trainer/<folder>, <folder>/ (data,
# checkpoint, export, infer, run, pretrain); tests/ itself tests trainer/'s own files and
# its programs (the *.sh), beside fuzz/, python/ and sanitizers/.
# Every *_test.cpp of tests/, runtime/, nn/, run/ and pretrain/ joins the one test binary.
file(GLOB PTN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/runtime/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/nn/*_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/run/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/pretrain/*_test.cpp)
add_executable(ptn_tests ${PTN_TEST_SOURCES} test_main.cpp)
target_link_libraries(ptn_tests PRIVATE ptn_nn ptn_data ptn_run ptn_pretrain GTest::gtest ptn_warnings)
ptn_test_binary(ptn_tests vk_test.h)
gtest_discover_tests(ptn_tests
  DISCOVERY_MODE PRE_TEST
  PROPERTIES ENVIRONMENT "PTN_VALIDATION=1" TIMEOUT 300)

# The data pipeline needs no device: one binary per concept (tests/data/<concept>_*_test.cpp).
foreach(concept mesh render synth dataset pipeline)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/${concept}_*_test.cpp)
  if(sources)
    add_executable(ptn_data_${concept}_tests ${sources})
    target_link_libraries(ptn_data_${concept}_tests PRIVATE ptn_data GTest::gtest_main ptn_warnings)
    ptn_test_binary(ptn_data_${concept}_tests)
    target_compile_definitions(ptn_data_${concept}_tests PRIVATE
      PTN_TEST_FILES="${CMAKE_CURRENT_SOURCE_DIR}/data/files" PTN_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")
    gtest_discover_tests(ptn_data_${concept}_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)
  endif()
endforeach()

# Programs as a user runs them: from any directory, and with clear one-line errors.
set(expect ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh)
add_test(NAME selfcheck_from_root COMMAND $<TARGET_FILE:ptn-selfcheck> --validation --size 100003 WORKING_DIRECTORY /)
set_tests_properties(selfcheck_from_root PROPERTIES PASS_REGULAR_EXPRESSION "self-check passed")
add_test(NAME selfcheck_lowered_limits COMMAND $<TARGET_FILE:ptn-selfcheck> --validation --size 300001
  --limits workgroup_count=7,invocations=32,shared_memory=1K,storage_buffer_range=2M)
set_tests_properties(selfcheck_lowered_limits PROPERTIES PASS_REGULAR_EXPRESSION "self-check passed")
add_test(NAME selfcheck_kernels COMMAND $<TARGET_FILE:ptn-selfcheck> --check --validation)
set_tests_properties(selfcheck_kernels PROPERTIES PASS_REGULAR_EXPRESSION "all kernels agree with their CPU references")
add_test(NAME selfcheck_lists_devices COMMAND $<TARGET_FILE:ptn-selfcheck> --list-devices)
set_tests_properties(selfcheck_lists_devices PROPERTIES PASS_REGULAR_EXPRESSION "workgroup count.*storage buffer range")
# A libvulkan.so.1 without entry points, found first through LD_LIBRARY_PATH.
add_library(fake_vulkan_loader SHARED fake_loader/fake_loader.c)
set_target_properties(fake_vulkan_loader PROPERTIES OUTPUT_NAME vulkan SOVERSION 1
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fake_loader)
add_test(NAME error_no_loader COMMAND ${expect} "Vulkan loader \\(libvulkan.so.1\\) was not found or is unusable"
  env LD_LIBRARY_PATH=$<TARGET_FILE_DIR:fake_vulkan_loader> $<TARGET_FILE:ptn-selfcheck>)
add_test(NAME error_no_device COMMAND ${expect} "no Vulkan device found"
  env VK_ICD_FILENAMES=/nonexistent/icd.json VK_DRIVER_FILES=/nonexistent/icd.json $<TARGET_FILE:ptn-selfcheck>)
add_test(NAME error_device_not_found COMMAND ${expect} "device 'no-such-gpu' not found; available: 0: "
  $<TARGET_FILE:ptn-selfcheck> --device no-such-gpu)
add_test(NAME error_bad_option COMMAND ${expect} "error: --size: Value 0 not in range"
  $<TARGET_FILE:ptn-selfcheck> --size 0)
add_test(NAME error_bad_limits COMMAND ${expect} "limit override 'bogus'"
  $<TARGET_FILE:ptn-selfcheck> --limits bogus=3)
add_test(NAME error_storage_range COMMAND ${expect} "maxStorageBufferRange"
  $<TARGET_FILE:ptn-selfcheck> --size 100000 --limits storage_buffer_range=64K)

# ptn-data end to end, and its one-line errors.
add_test(NAME ptn_data_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ptn_data_cli.sh $<TARGET_FILE:ptn-data>
  ${CMAKE_CURRENT_SOURCE_DIR}/data/files)
add_test(NAME ptn_data_error_unknown_category COMMAND ${expect} "unknown.*categor.*chair"
  $<TARGET_FILE:ptn-data> synth --categories chiar --out ${CMAKE_CURRENT_BINARY_DIR}/never)
add_test(NAME ptn_data_error_no_root COMMAND ${expect} "/nonexistent"
  $<TARGET_FILE:ptn-data> shapenet --root /nonexistent --out ${CMAKE_CURRENT_BINARY_DIR}/never)
add_test(NAME ptn_data_error_no_dataset COMMAND ${expect} "/nonexistent: no such dataset"
  $<TARGET_FILE:ptn-data> info /nonexistent)
add_test(NAME ptn_data_error_not_a_dataset COMMAND ${expect} "not a PTN dataset|magic"
  $<TARGET_FILE:ptn-data> info ${CMAKE_CURRENT_SOURCE_DIR}/data/files/mesh_cube.obj)
add_test(NAME ptn_data_error_no_meshes COMMAND ${expect} "no .obj or .off meshes"
  $<TARGET_FILE:ptn-data> meshes --in ${CMAKE_CURRENT_SOURCE_DIR}/fake_loader --out ${CMAKE_CURRENT_BINARY_DIR}/never)

# Tests of the trainer's building blocks, one binary each.
add_subdirectory(checkpoint)
add_subdirectory(export)
add_subdirectory(infer)
add_subdirectory(python)

# ptn-train end to end: interrupted and resumed runs agree bit for bit; one-line errors.
# COST: seconds each took on the 2-vCPU VM. A clean build has no timings of earlier runs,
# and ctest would start these long tests last, in file order, and wait for them at the end.
add_test(NAME ptn_pretrain_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ptn_pretrain_cli.sh $<TARGET_FILE:ptn-data>
  $<TARGET_FILE:ptn-pretrain> $<TARGET_FILE:ptn-train>)
set_tests_properties(ptn_pretrain_cli PROPERTIES TIMEOUT 600 COST 20)
add_test(NAME ptn_train_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ptn_train_cli.sh $<TARGET_FILE:ptn-data> $<TARGET_FILE:ptn-train>)
set_tests_properties(ptn_train_resume PROPERTIES TIMEOUT 600 COST 26)
add_test(NAME ptn_train_learns COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ptn_train_learns.sh $<TARGET_FILE:ptn-data> $<TARGET_FILE:ptn-train>)
set_tests_properties(ptn_train_learns PROPERTIES COST 20)
add_test(NAME ptn_train_error_no_data COMMAND ${expect} "/nonexistent/train.ptnd"
  $<TARGET_FILE:ptn-train> --data /nonexistent --out ${CMAKE_CURRENT_BINARY_DIR}/never-run)
add_test(NAME ptn_train_error_nothing_to_resume COMMAND ${expect} "no readable checkpoint to resume"
  $<TARGET_FILE:ptn-train> --resume ${CMAKE_CURRENT_SOURCE_DIR}/fake_loader)
add_test(NAME ptn_train_error_bad_loss COMMAND ${expect} "--loss must be proj, comb or vol"
  $<TARGET_FILE:ptn-train> --data /nonexistent --loss both --out ${CMAKE_CURRENT_BINARY_DIR}/never-run)

# Reliability end to end: every program's bad-input errors, and ptn-train killed and resumed.
add_test(NAME bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh
  $<TARGET_FILE:ptn-data> $<TARGET_FILE:ptn-train> $<TARGET_FILE:ptn-eval> $<TARGET_FILE:ptn-predict>)
set_tests_properties(bad_input PROPERTIES TIMEOUT 300 COST 65)
add_test(NAME kill_resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh
  $<TARGET_FILE:ptn-data> $<TARGET_FILE:ptn-train> $<TARGET_FILE:ptn_check_run>)
set_tests_properties(kill_resume PROPERTIES TIMEOUT 400 COST 91)
add_test(NAME kill_resume_pretrain COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh
  $<TARGET_FILE:ptn-data> $<TARGET_FILE:ptn-pretrain> $<TARGET_FILE:ptn_check_run>)
set_tests_properties(kill_resume_pretrain PROPERTIES TIMEOUT 400 COST 90)

# Data parallelism on 2 ranks of this machine (docs/distributed.md); the programs that run
# as one process refuse to be several.
add_test(NAME error_pretrain_ranks COMMAND ${expect} "ptn-pretrain runs as one process, not as one of 2 ranks"
  env OMPI_COMM_WORLD_SIZE=2 $<TARGET_FILE:ptn-pretrain> --data /nonexistent --out ${CMAKE_CURRENT_BINARY_DIR}/never-run)
find_program(MPIRUN mpirun)
if(PTN_MPI AND MPIRUN)
  add_test(NAME mpi_train COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_train.sh $<TARGET_FILE:ptn-data>
    $<TARGET_FILE:ptn-train> $<TARGET_FILE:ptn-eval> $<TARGET_FILE:ptn_compare_checkpoints> $<TARGET_FILE:ptn_check_run>)
  set_tests_properties(mpi_train PROPERTIES TIMEOUT 600 COST 95)
elseif(NOT PTN_MPI)  # started by a launcher as one of several ranks: says what is missing
  add_test(NAME error_no_mpi COMMAND ${expect} "started as one of 2 ranks, but this build has no MPI"
    env OMPI_COMM_WORLD_SIZE=2 $<TARGET_FILE:ptn-train> --data /nonexistent --out ${CMAKE_CURRENT_BINARY_DIR}/never-run)
endif()

# The experiment scripts (docs/results.md) at size tiny, through this build's programs.
add_test(NAME experiments_tiny COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/experiments_tiny.sh $<TARGET_FILE_DIR:ptn-train>)
set_tests_properties(experiments_tiny PROPERTIES TIMEOUT 900 COST 100)
