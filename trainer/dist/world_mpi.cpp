// World on MPI (built with PTN_MPI).
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "trainer/dist/world.h"

namespace ptn::dist {
namespace {

void check(int status, const char* what) {
  if (status == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(status, text, &length);
  throw DistError(std::string(what) + ": " + std::string(text, static_cast<std::size_t>(length)));
}

// Sums in place with a result identical on every rank: each block is reduced on one rank and
// sent to all. MPI_Allreduce may reduce on every rank in its own order (ring, recursive
// halving), which can leave replicas a rounding apart.
template <class T>
void sum_same_everywhere(std::span<T> values, MPI_Datatype type, int size) {
  if (size == 1 || values.empty()) return;
  const std::size_t block = (values.size() + size - 1) / size;
  // Kept from call to call: fresh pages for a gradient's size cost more than the copies.
  static std::vector<T> padded, mine;
  padded.resize(block * size);
  mine.resize(block);
  std::copy(values.begin(), values.end(), padded.begin());
  std::fill(padded.begin() + static_cast<std::ptrdiff_t>(values.size()), padded.end(), T{0});
  const int n = static_cast<int>(block);
  check(MPI_Reduce_scatter_block(padded.data(), mine.data(), n, type, MPI_SUM, MPI_COMM_WORLD),
        "MPI_Reduce_scatter_block");
  check(MPI_Allgather(mine.data(), n, type, padded.data(), n, type, MPI_COMM_WORLD), "MPI_Allgather");
  std::copy(padded.begin(), padded.begin() + static_cast<std::ptrdiff_t>(values.size()), values.begin());
}

}  // namespace

World::World(int& argc, char**& argv) {
  if (launcher_ranks() == 1 && !std::getenv("OMPI_COMM_WORLD_RANK")) return;  // alone: no MPI at all
  check(MPI_Init(&argc, &argv), "MPI_Init");
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_rank(local, &local_rank_);
  MPI_Comm_free(&local);
  if (rank_ != 0 && !std::freopen("/dev/null", "w", stdout)) std::fclose(stdout);
}

World::~World() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (initialized && !finalized) MPI_Finalize();
}

void World::sum(std::span<float> values) const { sum_same_everywhere(values, MPI_FLOAT, size_); }
void World::sum(std::span<double> values) const { sum_same_everywhere(values, MPI_DOUBLE, size_); }

std::vector<double> World::gather(std::span<const double> values) const {
  if (size_ == 1) return {values.begin(), values.end()};
  int count = static_cast<int>(values.size());
  std::vector<int> counts(root() ? size_ : 0), offsets(root() ? size_ : 0);
  check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  int total = 0;
  for (int r = 0; r < static_cast<int>(counts.size()); ++r) {
    offsets[r] = total;
    total += counts[r];
  }
  std::vector<double> all(static_cast<std::size_t>(total));
  check(MPI_Gatherv(values.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  return all;
}

void World::barrier() const {
  if (size_ > 1) check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
}

void World::abort(const std::string& what) const {
  std::fprintf(stderr, "error: rank %d of %d: %s\n", rank_, size_, what.c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, 1);
  std::_Exit(1);
}

double World::stop_grace_seconds() const {
  if (!std::getenv("OMPI_COMM_WORLD_SIZE")) return HUGE_VAL;
  const char* v = std::getenv("OMPI_MCA_odls_base_sigkill_timeout");
  return v ? std::atof(v) : 1.0;
}

bool World::built_with_mpi() { return true; }

}  // namespace ptn::dist
