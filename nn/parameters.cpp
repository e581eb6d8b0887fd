#include "nn/parameters.h"

#include <cmath>

#include "runtime/error.h"

namespace ptn::nn {
namespace {

// Every view starts on a 256-byte boundary, the largest minStorageBufferOffsetAlignment
// Vulkan allows, so that any device can bind each parameter on its own.
constexpr std::uint64_t kAlignFloats = 64;

// SplitMix64, as in the data pipeline: std distributions differ between libraries.
std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
double uniform01(std::uint64_t& s) { return (static_cast<double>(splitmix(s) >> 11) + 0.5) * 0x1.0p-53; }

// FNV-1a: a parameter's stream depends on its name only (std::hash differs between libraries).
std::uint64_t name_hash(const std::string& name) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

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
    std::uint64_t state = seed ^ name_hash(e.name);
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
