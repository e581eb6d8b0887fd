// The one include through which the project reaches Vulkan: volk's loader-less entry points.
#pragma once

#include <volk.h>
