# Fuzz targets for every parser of outside input (docs/reliability.md, Fuzzing). Each
# <name>_fuzz.cpp defines LLVMFuzzerTestOneInput; corpus/<name>/ holds its seeds and every
# input that once broke it. In every build, ctest's fuzz_replay_<name> runs that corpus
# through the parser once (replay_main.cpp); with PTN_FUZZ, <name>_fuzz is the libFuzzer
# binary that searches for more.
set(fuzz_targets
  obj ptn_data_mesh
  off ptn_data_mesh
  dataset ptn_data_dataset
  safetensors ptn_checkpoint
  image ptn_infer
  train_options ptn_run
  train_config ptn_run)

set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
while(fuzz_targets)
  list(POP_FRONT fuzz_targets name library)
  # The target's one object, compiled once for both programs: with PTN_FUZZ it carries
  # libFuzzer's coverage, which the replay, linked without libFuzzer, simply does not read.
  add_library(fuzz_target_${name} OBJECT ${name}_fuzz.cpp)
  target_link_libraries(fuzz_target_${name} PUBLIC ${library} ptn_warnings)
  add_executable(fuzz_replay_${name} replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} PRIVATE fuzz_target_${name})
  add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${corpus}/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES PASS_REGULAR_EXPRESSION "replayed [1-9][0-9]* inputs" TIMEOUT 120)
  if(PTN_FUZZ)
    target_compile_options(fuzz_target_${name} PRIVATE -fsanitize=fuzzer-no-link)
    add_executable(${name}_fuzz)
    target_link_libraries(${name}_fuzz PRIVATE fuzz_target_${name})
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  endif()
endwhile()

# Coverage for libFuzzer where the fuzzers parse, and nowhere else: in the renderer, the
# voxeliser or the kernels' CPU references it would only slow the sanitizer build's tests.
if(PTN_FUZZ)
  # The sources, relative to `folder`, of a library defined in that folder.
  function(ptn_fuzz_coverage folder)
    list(TRANSFORM ARGN PREPEND ${PROJECT_SOURCE_DIR}/${folder}/)
    set_source_files_properties(${ARGN} DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}
                                PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  endfunction()
  ptn_fuzz_coverage(trainer/data mesh/file_text.cpp mesh/mesh_io.cpp mesh/obj_io.cpp mesh/off_io.cpp
                    dataset/format.cpp dataset/reader.cpp render/image_io.cpp render/image_ops.cpp render/stb_guard.cpp)
  ptn_fuzz_coverage(trainer/checkpoint dtype.cpp encode.cpp header_json.cpp parse.cpp tensor.cpp text.cpp)
  ptn_fuzz_coverage(trainer/run options.cpp train_cli.cpp)
  ptn_fuzz_coverage(trainer/infer input.cpp)
  target_compile_options(ptn_stb_sanitized PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(ptn_tinyobjloader_sanitized PRIVATE -fsanitize=fuzzer-no-link)
endif()

# The generated seeds (make_seeds.cpp); rerun by hand when a format changes.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE ptn_data ptn_checkpoint ptn_run ptn_stb ptn_warnings)
