// Adam's hyperparameters, read by adam.comp from a storage buffer so that a recorded
// graph needs no re-recording between steps (nn::adam_write_step fills it), and
// the push constants of one launch.
#ifndef PTN_ADAM_H
#define PTN_ADAM_H
#include "push_types.h"
PTN_SHADER_NAMESPACE_BEGIN
struct AdamHyper {
  float lr;
  float beta1;
  float beta2;
  float eps;
  float weight_decay;
  uint step;        // 1-based step count, from which the host derives step_size
  float step_size;  // lr * sqrt(1 - beta2^step) / (1 - beta1^step), computed in double
};

// Elements param[i], grad[i], m[i], v[i] for i < count.
struct AdamPush {
  uint count;
};
PTN_SHADER_NAMESPACE_END
#endif
