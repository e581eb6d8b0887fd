// World without MPI (PTN_MPI off, or no MPI found): one rank, and a clear error when a
// launcher starts several.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "trainer/dist/world.h"

namespace ptn::dist {

World::World(int&, char**&) {
  if (const int n = launcher_ranks(); n > 1)
    throw DistError("started as one of " + std::to_string(n) +
                    " ranks, but this build has no MPI: install libopenmpi-dev and rebuild with -DPTN_MPI=ON "
                    "(docs/distributed.md)");
}

World::~World() = default;

void World::sum(std::span<float>) const {}
void World::sum(std::span<double>) const {}
std::vector<double> World::gather(std::span<const double> values) const { return {values.begin(), values.end()}; }
void World::barrier() const {}

void World::abort(const std::string& what) const {
  std::fprintf(stderr, "error: %s\n", what.c_str());
  std::_Exit(1);
}

double World::stop_grace_seconds() const { return HUGE_VAL; }

bool World::built_with_mpi() { return false; }

}  // namespace ptn::dist
