#include <cstdio>
#include <cstdlib>
#include <exception>

#include "trainer/dist/world.h"

namespace ptn::dist {

int launcher_ranks() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE", "SLURM_NTASKS"})
    if (const char* v = std::getenv(name)) {
      const int n = std::atoi(v);
      if (n > 0) return n;
    }
  return 1;
}

bool alone(const char* program) {
  const int n = launcher_ranks();
  if (n > 1)
    std::fprintf(stderr, "error: %s runs as one process, not as one of %d ranks (docs/distributed.md)\n", program, n);
  return n <= 1;
}

int run_ranked(const World& world, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    if (world.parallel()) world.abort(e.what());
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace ptn::dist
