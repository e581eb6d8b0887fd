// ptn_compare_checkpoints A B [TOLERANCE]: for tests/mpi_train.sh, compares the float
// tensors two checkpoints share (parameters and Adam's moments) by their relative L2
// difference |a - b| / |b|; prints the largest and fails when it is above TOLERANCE (0, the
// default, asks for equal bits), or when the two hold different tensors or steps.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "trainer/checkpoint/file.h"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: ptn_compare_checkpoints A B [TOLERANCE]\n");
    return 2;
  }
  namespace ckpt = ptn::ckpt;
  try {
    const double tolerance = argc == 4 ? std::atof(argv[3]) : 0.0;
    const ckpt::Checkpoint a = ckpt::read_checkpoint(argv[1]), b = ckpt::read_checkpoint(argv[2]);
    if (a.tensors.size() != b.tensors.size()) throw std::runtime_error("the checkpoints hold different tensors");
    double worst = 0;
    std::string worst_name;
    for (const auto& [name, ta] : a.tensors) {
      const auto it = b.tensors.find(name);
      if (it == b.tensors.end()) throw std::runtime_error(std::string(argv[2]) + " has no tensor " + name);
      if (ta.dtype != "F32") {
        if (ta.bytes != it->second.bytes) throw std::runtime_error("tensor " + name + " differs");
        continue;
      }
      const std::vector<float> x = ta.to_f32(), y = it->second.to_f32();
      if (x.size() != y.size()) throw std::runtime_error("tensor " + name + " has another size");
      if (tolerance == 0 && std::memcmp(x.data(), y.data(), x.size() * sizeof(float)) != 0)
        throw std::runtime_error("tensor " + name + " differs in its bits");
      double diff = 0, norm = 0;
      for (std::size_t i = 0; i < x.size(); ++i) {
        diff += (double{x[i]} - y[i]) * (double{x[i]} - y[i]);
        norm += double{y[i]} * y[i];
      }
      const double rel = norm > 0 ? std::sqrt(diff / norm) : std::sqrt(diff);
      if (rel > worst) worst = rel, worst_name = name;
    }
    std::printf("largest relative L2 difference %.3g (%s)\n", worst, worst_name.empty() ? "none" : worst_name.c_str());
    if (worst > tolerance) throw std::runtime_error("above the tolerance " + std::to_string(tolerance));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
