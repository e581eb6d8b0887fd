// Intersection over union of one predicted volume with its ground truth, on the CPU, by
// the rule of nn/iou.h: predicted occupied where > threshold, truth where > 0.5, and IoU 1
// when both are empty.
#pragma once

#include <span>

namespace ptn::infer {

// IoU of pred against truth (same size; InferError otherwise).
double voxel_iou(std::span<const float> pred, std::span<const float> truth, float threshold = 0.5f);

}  // namespace ptn::infer
