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

std::vector<double> World::gather_in_turn(std::span<const double> values, std::size_t chunks,
                                          const std::function<std::size_t(std::size_t)>& size) const {
  const std::vector<double> all = gather(values);
  if (!root()) return {};
  const auto n = static_cast<std::size_t>(size_);
  std::vector<std::size_t> at(n + 1, 0);  // where each rank's values begin in `all`
  for (std::size_t c = 0; c < chunks; ++c) at[c % n + 1] += size(c);
  for (std::size_t r = 1; r <= n; ++r) at[r] += at[r - 1];
  std::vector<double> out;
  out.reserve(all.size());
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t r = c % n, k = size(c);
    out.insert(out.end(), all.begin() + static_cast<std::ptrdiff_t>(at[r]),
               all.begin() + static_cast<std::ptrdiff_t>(at[r] + k));
    at[r] += k;
  }
  return out;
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
