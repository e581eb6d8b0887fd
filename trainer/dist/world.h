// The processes of one run: MPI's world when started by mpirun and built with MPI
// (PTN_MPI), else this process alone. Data parallelism needs only what is here: sums of
// gradients and losses, gathers of evaluation results, and stopping every rank at once
// (docs/distributed.md).
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "trainer/error.h"

namespace ptn::dist {

struct DistErrorTag;
using DistError = Error<DistErrorTag>;

class World {
 public:
  // Joins the job (MPI_Init) when built with MPI; throws DistError when started by a
  // launcher with more than one rank in a build without MPI. Ranks other than 0 print
  // nothing on standard output: rank 0 speaks for the run.
  World(int& argc, char**& argv);
  ~World();  // MPI_Finalize
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // This rank's index among the ranks on its machine (one device each).
  int local_rank() const { return local_rank_; }
  bool root() const { return rank_ == 0; }
  bool parallel() const { return size_ > 1; }

  // Replaces each value by its sum over the ranks: the same on every rank, since each sum is
  // computed once and sent to all (reduce-scatter, then all-gather).
  void sum(std::span<float> values) const;
  void sum(std::span<double> values) const;
  // Every rank's `values`, concatenated in rank order, on rank 0 (empty elsewhere); the
  // counts may differ between ranks.
  std::vector<double> gather(std::span<const double> values) const;
  // The values of chunks dealt out in turn (chunk c computed on rank c mod N, each rank's
  // concatenated in chunk order), on rank 0 in chunk order (empty elsewhere); chunk c holds
  // size(c) values.
  std::vector<double> gather_in_turn(std::span<const double> values, std::size_t chunks,
                                     const std::function<std::size_t(std::size_t)>& size) const;
  // The device index spread over a machine's devices (rt::ContextOptions::spread): this
  // rank's local rank, or -1 (the best device) alone.
  int device_spread() const { return parallel() ? local_rank_ : -1; }
  // Waits until every rank arrives.
  void barrier() const;
  // Ends the whole job from any rank: prints "error: rank R of N: what" and stops every rank
  // (MPI_Abort), so that none waits forever on the one that failed.
  [[noreturn]] void abort(const std::string& what) const;

  // Seconds the launcher leaves a rank between SIGTERM and SIGKILL when the job is stopped
  // (Open MPI's odls_base_sigkill_timeout, 1 unless set); infinity where unknown or alone.
  double stop_grace_seconds() const;

  static bool built_with_mpi();

 private:
  int rank_ = 0, size_ = 1, local_rank_ = 0;
};

// Runs a program's body and returns its exit status. An exception prints one error line;
// with several ranks it names the rank and stops them all.
int run_ranked(const World& world, const std::function<int()>& body);

// The rank count a launcher (mpirun, srun) says this process belongs to, from its
// environment; 1 when started alone.
int launcher_ranks();

// For the programs that run as one process (ptn-data, ptn-pretrain, ptn-predict): false,
// after one error line naming `program`, when a launcher started several, which would all
// write the same files.
bool alone(const char* program);

}  // namespace ptn::dist
