// tinyobjloader, compiled with the sanitizers (see CMakeLists.txt here).
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
