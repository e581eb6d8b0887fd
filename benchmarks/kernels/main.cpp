#include "bench_main.h"
#include "bench_util.h"

int main(int argc, char** argv) { return ptn::bench::run_benchmarks(argc, argv, ptn::bench::context); }
