# Data parallelism over MPI ranks (docs/distributed.md). Without MPI the same interface
# runs one rank, so everything else builds and works alone.
find_package(MPI COMPONENTS C)
option(PTN_MPI "Build with MPI for multi-GPU and multi-machine training" ${MPI_C_FOUND})
if(PTN_MPI AND NOT MPI_C_FOUND)
  message(FATAL_ERROR "PTN_MPI is on but no MPI was found: install libopenmpi-dev and openmpi-bin")
endif()
if(PTN_MPI)
  add_library(ptn_dist STATIC world_common.cpp world_mpi.cpp)
  target_link_libraries(ptn_dist PRIVATE MPI::MPI_C)
  target_compile_definitions(ptn_dist PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)  # the C API only
else()
  add_library(ptn_dist STATIC world_common.cpp world_single.cpp)
endif()
target_include_directories(ptn_dist PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_dist PRIVATE ptn_warnings)
