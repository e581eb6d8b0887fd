// Float32 tensors: a buffer (or a view of one) with a row-major shape, in
// PyTorch's layouts (NCHW, NCDHW; Conv2d weight [out, in, kh, kw], ...).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "runtime/buffer.h"
#include "runtime/context.h"

namespace ptn::nn {

using Shape = std::vector<std::uint32_t>;

// Number of elements of a shape.
std::uint64_t numel(const Shape& shape);
// "[6, 3, 64, 64]".
std::string to_string(const Shape& shape);

// A shaped view of floats in a buffer; what launchers take.
struct TensorView {
  rt::BufferView view;
  Shape shape;

  std::uint64_t numel() const { return nn::numel(shape); }
  std::uint64_t bytes() const { return numel() * sizeof(float); }
};

// A tensor that owns its device buffer.
class Tensor {
 public:
  Tensor() = default;
  Tensor(rt::Context& context, Shape shape, std::string name);

  const Shape& shape() const { return shape_; }
  std::uint64_t numel() const { return nn::numel(shape_); }
  rt::Buffer& buffer() { return buffer_; }
  const rt::Buffer& buffer() const { return buffer_; }
  TensorView view() const { return {buffer_.view(0, numel() * sizeof(float)), shape_}; }
  operator TensorView() const { return view(); }

 private:
  Shape shape_;
  rt::Buffer buffer_;
};

// Throws rt::Error naming `op` and `arg` unless t has exactly `want` shape.
void check_shape(const char* op, const char* arg, const TensorView& t, const Shape& want);

}  // namespace ptn::nn
