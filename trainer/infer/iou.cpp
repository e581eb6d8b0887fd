#include "trainer/infer/iou.h"

#include <cstdint>
#include <string>

#include "trainer/infer/error.h"

namespace ptn::infer {

double voxel_iou(std::span<const float> pred, std::span<const float> truth, float threshold) {
  if (pred.size() != truth.size())
    throw InferError("voxel_iou: prediction has " + std::to_string(pred.size()) + " voxels, truth " +
                     std::to_string(truth.size()));
  std::uint64_t inter = 0, uni = 0;  // integer counts: exact, whatever the order
  for (std::size_t i = 0; i < pred.size(); ++i) {
    const bool p = pred[i] > threshold, t = truth[i] > 0.5f;
    inter += p && t;
    uni += p || t;
  }
  return uni == 0 ? 1.0 : static_cast<double>(inter) / static_cast<double>(uni);
}

}  // namespace ptn::infer
