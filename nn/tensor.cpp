#include "nn/tensor.h"

#include "runtime/error.h"

namespace ptn::nn {

std::uint64_t numel(const Shape& shape) {
  std::uint64_t n = 1;
  for (std::uint32_t d : shape) n *= d;
  return n;
}

std::string to_string(const Shape& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

Tensor::Tensor(rt::Context& context, Shape shape, std::string name)
    : shape_(std::move(shape)),
      buffer_(context, std::max<std::uint64_t>(1, nn::numel(shape_)) * sizeof(float), rt::MemoryKind::Device,
              std::move(name)) {}

void check_shape(const char* op, const char* arg, const TensorView& t, const Shape& want) {
  if (t.shape != want)
    throw rt::Error(std::string(op) + ": " + arg + " has shape " + to_string(t.shape) + ", expected " +
                    to_string(want));
  if (t.view.size < t.bytes())
    throw rt::Error(std::string(op) + ": " + arg + " of shape " + to_string(t.shape) + " needs " +
                    std::to_string(t.bytes()) + " bytes, its view has " + std::to_string(t.view.size));
}

}  // namespace ptn::nn
