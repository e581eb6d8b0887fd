# The data pipeline (CPU only) and the programs.
add_subdirectory(data)

# ptn-selfcheck: lists devices and checks that kernels run and agree with the CPU.
add_executable(ptn-selfcheck selfcheck.cpp)
target_link_libraries(ptn-selfcheck PRIVATE ptn_nn CLI11::CLI11 ptn_warnings)
