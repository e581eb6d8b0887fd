# PTN_SANITIZE: every target of the project under AddressSanitizer and UndefinedBehaviorSanitizer
# (clang); PTN_FUZZ (on by default with it): also the libFuzzer targets of tests/fuzz, in the
# same build, the parsers' sources instrumented for coverage (tests/fuzz/CMakeLists.txt).
# See docs/reliability.md.
#
#   CC=clang CXX=clang++ cmake -S . -B build-asan -DPTN_SANITIZE=ON
#   ctest --test-dir build-asan      # the sanitizers' options come with the build (below)
include(CMakeDependentOption)
option(PTN_SANITIZE "Build everything with ASan and UBSan (clang only)" OFF)
cmake_dependent_option(PTN_FUZZ "Build the libFuzzer targets of tests/fuzz" ON "PTN_SANITIZE" OFF)

# Targets whose own code is thin (test binaries, the programs' main files) compile at -O0
# under the sanitizers: clang's instrumented -O3 took twice the time to compile, and the
# work they run is in the libraries, which keep -O3.
function(ptn_unoptimised_when_sanitized)
  if(PTN_SANITIZE)
    foreach(target IN LISTS ARGN)
      target_compile_options(${target} PRIVATE -O0)
    endforeach()
  endif()
endfunction()

if(PTN_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang" OR NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PTN_SANITIZE needs clang (configure with CC=clang CXX=clang++)")
  endif()
  # Every UB report is fatal, so a test fails on the first one instead of scrolling past it.
  # Line tables are all a report needs, and link and symbolize much faster than full -g.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)

  # ctest reads this file before any test runs (TEST_INCLUDE_FILES), so every test, and every
  # program a test script starts, gets the sanitizers' options and suppressions, and
  # tests/sanitizers/keep_loaded.c preloaded (it explains why). Reports go
  # to files in sanitizer-reports/ rather than stderr: the test scripts hide the stderr of
  # programs they expect to fail, and a report there would go unseen. The folder is emptied
  # when ctest starts; scripts/test-sanitize.sh fails if anything is in it at the end.
  set(supp ${PROJECT_SOURCE_DIR}/tests/sanitizers)
  set(reports ${PROJECT_BINARY_DIR}/sanitizer-reports)
  file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/sanitizer_env.cmake CONTENT
"file(REMOVE_RECURSE \"${reports}\")
file(MAKE_DIRECTORY \"${reports}\")
set(ENV{ASAN_OPTIONS} \"log_path=${reports}/report:detect_leaks=1:check_initialization_order=1:strict_init_order=1\")
set(ENV{LSAN_OPTIONS} \"suppressions=${supp}/lsan.supp:print_suppressions=0\")
set(ENV{LD_PRELOAD} \"$<TARGET_FILE:ptn_keep_loaded>\")
set(ENV{UBSAN_OPTIONS} \"log_path=${reports}/report:print_stacktrace=1:halt_on_error=1\")
")
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES
               ${PROJECT_BINARY_DIR}/sanitizer_env.cmake)
endif()
