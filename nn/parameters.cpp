#include "nn/parameters.h"

#include <cmath>

#include "nn/rng.h"
#include "runtime/error.h"

namespace ptn::nn {
namespace {

// Every view starts on a 256-byte boundary, the largest minStorageBufferOffsetAlignment
// Vulkan allows, so that any device can bind each parameter on its own.
constexpr std::uint64_t kAlignFloats = 64;

// Uniform in (0, 1): never 0, as Box-Muller takes its logarithm.
double uniform01(Rng& r) { return (static_cast<double>(r.next() >> 11) + 0.5) * 0x1.0p-53; }

}  // namespace

void Parameters::add(std::string name, Shape shape, std::uint32_t fan_in) {
  if (allocated_) throw rt::Error("parameter " + name + ": added after allocate()");
  for (const Entry& e : entries_)
    if (e.name == name) throw rt::Error("parameter " + name + ": added twice");
  Entry e{std::move(name), std::move(shape), size_, fan_in};
  size_ += (numel(e.shape) + kAlignFloats - 1) / kAlignFloats * kAlignFloats;
  entries_.push_back(std::move(e));
}

void Parameters::allocate(rt::Context& context) {
  if (size_ == 0) throw rt::Error("parameters: nothing to allocate");
  allocated_ = true;
  values_ = Tensor(context, {static_cast<std::uint32_t>(size_)}, "parameters");
  grads_ = Tensor(context, {static_cast<std::uint32_t>(size_)}, "gradients");
  m_ = Tensor(context, {static_cast<std::uint32_t>(size_)}, "adam m");
  v_ = Tensor(context, {static_cast<std::uint32_t>(size_)}, "adam v");
  const std::vector<float> zeros(size_, 0.0f);
  for (Tensor* t : {&grads_, &m_, &v_}) context.upload(t->buffer(), zeros);
}

const Parameters::Entry& Parameters::entry(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.name == name) return e;
  throw rt::Error("no parameter named " + name);
}

std::uint64_t Parameters::count() const {
  std::uint64_t n = 0;
  for (const Entry& e : entries_) n += numel(e.shape);
  return n;
}

TensorView Parameters::view(const Tensor& t, const Entry& e) const {
  return {t.buffer().view(e.offset * sizeof(float), numel(e.shape) * sizeof(float)), e.shape};
}

std::vector<float> Parameters::initial_values(std::uint64_t seed, Init init) const {
  std::vector<float> out(size_, 0.0f);
  for (const Entry& e : entries_) {
    if (e.fan_in == 0) continue;  // biases start at zero
    const double std_dev = init == Init::Tf ? 0.02 : std::sqrt(2.0 / e.fan_in);
    Rng state(seed ^ fnv1a64(e.name));  // a parameter's stream depends on its name only
    for (std::uint64_t i = 0; i < numel(e.shape); ++i) {
      double z;
      do {  // Box-Muller, redrawn outside 2 std, as tf.truncated_normal does
        z = std::sqrt(-2.0 * std::log(uniform01(state))) * std::cos(6.283185307179586 * uniform01(state));
      } while (std::abs(z) > 2.0);
      out[e.offset + i] = static_cast<float>(std_dev * z);
    }
  }
  return out;
}

}  // namespace ptn::nn
