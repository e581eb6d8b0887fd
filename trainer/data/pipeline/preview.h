// `ptn-data preview`: a contact sheet for a person to check a dataset by eye.
#pragma once

#include <cstdint>

#include "trainer/data/dataset/reader.h"
#include "trainer/data/image.h"

namespace ptn::data {

// One row per object (spread evenly over the dataset): `views` input images, their
// masks, and the object's voxels rendered from the same views with the dataset's camera,
// so that masks and voxels can be compared at a glance.
Image preview_sheet(const Dataset& dataset, std::uint32_t objects, std::uint32_t views);

}  // namespace ptn::data
