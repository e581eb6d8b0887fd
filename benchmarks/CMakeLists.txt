# Google Benchmark microbenchmarks of the runtime: dispatch and submit overhead,
# copy bandwidth, host transfers, and what a load and an FMA cost inside a kernel.
find_package(benchmark REQUIRED)

add_executable(ptn-bench-runtime runtime_bench.cpp)
ptn_embed_shaders(ptn-bench-runtime NAMESPACE ptn::bench_shaders SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/empty.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/load_ssbo.comp ${CMAKE_CURRENT_SOURCE_DIR}/shaders/load_ubo.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/load_texel.comp ${CMAKE_CURRENT_SOURCE_DIR}/shaders/load_texel4.comp ${CMAKE_CURRENT_SOURCE_DIR}/shaders/share_b.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/fma_tile.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/stream_ssbo.comp ${CMAKE_CURRENT_SOURCE_DIR}/shaders/stream_texel_in.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/stream_texel_out.comp ${CMAKE_CURRENT_SOURCE_DIR}/shaders/stream_texel_out1.comp
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/stream_u64.comp)
target_link_libraries(ptn-bench-runtime PRIVATE ptn_nn benchmark::benchmark ptn_warnings)

if(PTN_BUILD_TESTS)
  # Every benchmark, briefly, so that CI notices when one breaks (or skips itself with an
  # error, such as a queue without timestamps); the figures mean nothing.
  add_test(NAME bench_runtime_smoke COMMAND ptn-bench-runtime --benchmark_min_time=0.01)
  set_tests_properties(bench_runtime_smoke PROPERTIES ENVIRONMENT PTN_VALIDATION=0
                       FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endif()

# Kernel microbenchmarks at the paper's layer shapes: every benchmarks/kernels/*_bench.cpp.
file(GLOB PTN_KERNEL_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/kernels/*_bench.cpp)
if(PTN_KERNEL_BENCHES)
  add_executable(ptn-bench-kernels ${PTN_KERNEL_BENCHES} ${CMAKE_CURRENT_SOURCE_DIR}/kernels/main.cpp)
  target_include_directories(ptn-bench-kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/kernels)
  target_link_libraries(ptn-bench-kernels PRIVATE ptn_nn benchmark::benchmark ptn_warnings)
  if(PTN_BUILD_TESTS)
    add_test(NAME bench_kernels_smoke COMMAND ptn-bench-kernels --benchmark_min_time=0.01)
    set_tests_properties(bench_kernels_smoke PROPERTIES ENVIRONMENT "PTN_VALIDATION=0;PTN_BENCH_REPETITIONS=1"
                         FAIL_REGULAR_EXPRESSION "ERROR OCCURRED" TIMEOUT 600)
  endif()
endif()

# The whole training step at the paper's size (docs/benchmarks.md, "Training step").
add_executable(ptn-bench-step step_bench.cpp)
target_link_libraries(ptn-bench-step PRIVATE ptn_nn CLI11::CLI11 ptn_warnings)
if(PTN_BUILD_TESTS)
  add_test(NAME bench_step_smoke COMMAND ptn-bench-step --f-dim 2 --views 2 --steps 1)
  set_tests_properties(bench_step_smoke PROPERTIES PASS_REGULAR_EXPRESSION "encoder trained: step")
endif()
