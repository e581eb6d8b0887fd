// Runs of consecutive floats at any alignment, read as rgba32f texels (bias_grad's CPU
// build): the run's texels unpacked into a float array, then float j of the run picked by
// the run's offset modulo 4 with selects, so that every index is a constant once the loops
// over j unroll (a variable index would put the array in memory).
#define PTN_RUN_TEXELS(n) (((n) + 6) / 4)  // texels a run of n floats can touch
// t[0 .. 4 * texels) = the floats of texels first, first + 1, ..., each index clamped to
// [0, last] (the clamped ones are never picked for a float of the run).
#define PTN_LOAD_RUN(image, first, last, texels, t)                                  \
  for (int q_ = 0; q_ < int(texels); ++q_) {                                         \
    const vec4 v_ = imageLoad(image, clamp(int(first) + q_, 0, int(last)));          \
    t[4 * q_] = v_.x;                                                                \
    t[4 * q_ + 1] = v_.y;                                                            \
    t[4 * q_ + 2] = v_.z;                                                            \
    t[4 * q_ + 3] = v_.w;                                                            \
  }
// Float j of the run that starts `shift` (< 4) floats into t.
#define PTN_RUN_AT(t, shift, j) \
  ((shift) == 0u ? t[j] : (shift) == 1u ? t[(j) + 1] : (shift) == 2u ? t[(j) + 2] : t[(j) + 3])
