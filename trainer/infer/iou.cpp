#include "trainer/infer/iou.h"

#include <cstdint>
#include <string>

#include "nn/iou.h"
#include "trainer/infer/error.h"

namespace ptn::infer {

double voxel_iou(std::span<const float> pred, std::span<const float> truth, float threshold) {
  if (pred.size() != truth.size())
    throw InferError("voxel_iou: prediction has " + std::to_string(pred.size()) + " voxels, truth " +
                     std::to_string(truth.size()));
  double iou = 0;
  std::uint32_t counts[2];
  nn::iou_reference(pred, truth, 1, threshold, {&iou, 1}, counts);  // the device kernel's own rule
  return iou;
}

}  // namespace ptn::infer
