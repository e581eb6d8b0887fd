// parameters: a model's named parameters in one flat buffer each for values, gradients
// and Adam's two moments. The optimiser is then one launch for the whole model, and a
// checkpoint is a list of named views. Names and shapes follow PyTorch's state_dict.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nn/tensor.h"
#include "runtime/context.h"

namespace ptn::nn {

class Parameters {
 public:
  struct Entry {
    std::string name;  // "encoder.conv1.weight"
    Shape shape;
    std::uint64_t offset = 0;  // in floats, into the flat buffers
    std::uint32_t fan_in = 0;  // inputs feeding one output, for initialisation; 0: a bias
  };

  // Adds a parameter; all adds come before allocate().
  void add(std::string name, Shape shape, std::uint32_t fan_in);
  // Creates the four flat buffers (values, grads, m, v); m and v start at zero.
  void allocate(rt::Context& context);

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry& entry(const std::string& name) const;
  // Floats in each flat buffer, alignment padding included (padding stays zero).
  std::uint64_t size() const { return size_; }
  // Parameter values proper, without padding.
  std::uint64_t count() const;

  TensorView value(const std::string& name) const { return view(values_, entry(name)); }
  TensorView grad(const std::string& name) const { return view(grads_, entry(name)); }
  TensorView all_values() const { return flat(values_); }
  TensorView all_grads() const { return flat(grads_); }
  TensorView all_m() const { return flat(m_); }
  TensorView all_v() const { return flat(v_); }

  // How weights start (biases start at zero): a normal distribution truncated at 2 std,
  // of std 0.02 (Tf, the TensorFlow PTN's) or sqrt(2 / fan_in) (He, which keeps the
  // signal's scale through ReLU layers; see docs/training.md for what each did).
  enum class Init { Tf, He };
  // The initial values of every parameter, laid out as the flat buffer. Deterministic
  // for a seed on every platform.
  std::vector<float> initial_values(std::uint64_t seed, Init init = Init::Tf) const;

 private:
  TensorView view(const Tensor& t, const Entry& e) const;
  TensorView flat(const Tensor& t) const {
    return {t.buffer().view(0, size_ * sizeof(float)), {static_cast<std::uint32_t>(size_)}};
  }

  std::vector<Entry> entries_;
  std::uint64_t size_ = 0;
  bool allocated_ = false;
  Tensor values_, grads_, m_, v_;
};

// The entry's part of a flat array laid out as the parameters' buffers (a CPU reference's values).
inline std::vector<double> entry_slice(std::span<const double> flat, const Parameters::Entry& e) {
  return {flat.begin() + static_cast<std::ptrdiff_t>(e.offset),
          flat.begin() + static_cast<std::ptrdiff_t>(e.offset + numel(e.shape))};
}

}  // namespace ptn::nn
