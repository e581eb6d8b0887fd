cmake_minimum_required(VERSION 3.25)
project(ptn_vulkan VERSION 0.1.0 LANGUAGES C CXX)

# Perspective Transformer Nets on Vulkan compute. Layers: trainer -> nn -> runtime.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PTN_WERROR "Treat warnings in the project's own code as errors" OFF)
option(PTN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PTN_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ON)
include(cmake/Sanitize.cmake)  # PTN_SANITIZE, PTN_FUZZ

find_package(Vulkan 1.3 REQUIRED)          # headers only: volk loads the entry points
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# volk ships as a source file in Debian (libvulkan-volk-dev); compile it once.
find_path(VOLK_INCLUDE_DIR volk.h REQUIRED)
find_file(VOLK_SOURCE volk.c PATHS ${VOLK_INCLUDE_DIR} NO_DEFAULT_PATH REQUIRED)
add_library(volk STATIC ${VOLK_SOURCE})
target_include_directories(volk SYSTEM PUBLIC ${VOLK_INCLUDE_DIR})
target_link_libraries(volk PUBLIC Vulkan::Headers ${CMAKE_DL_LIBS})
target_compile_definitions(volk PUBLIC VK_NO_PROTOTYPES)
set_target_properties(volk PROPERTIES POSITION_INDEPENDENT_CODE ON)

include(cmake/Shaders.cmake)

# Warnings for the project's own targets only. `VkFooInfo info{sType}` zero-initialises
# the other members on purpose, hence no missing-field-initializers.
add_library(ptn_warnings INTERFACE)
target_compile_options(ptn_warnings INTERFACE -Wall -Wextra -Wshadow -Wnon-virtual-dtor
                       -Wno-missing-field-initializers $<$<BOOL:${PTN_WERROR}>:-Werror>)

if(PTN_SANITIZE)
  add_subdirectory(tests/sanitizers)
endif()
add_subdirectory(runtime)
add_subdirectory(nn)
add_subdirectory(trainer)

if(PTN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(tests/fuzz)
endif()
if(PTN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
