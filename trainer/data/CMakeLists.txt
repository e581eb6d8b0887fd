# The data pipeline: meshes in, PTN datasets out. Plain CPU code; its one link to
# the rest of the project is the shared camera (nn/camera.h).
# One library per concept folder, so that each builds and is tested on its own.
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)  # libstb-dev compiles the implementations into libstb
add_library(ptn_stb INTERFACE)
target_include_directories(ptn_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
set(ptn_tinyobjloader tinyobjloader::tinyobjloader)
if(PTN_SANITIZE)  # the same sources, compiled under the sanitizers (tests/sanitizers)
  target_link_libraries(ptn_stb INTERFACE ptn_stb_sanitized)
  set(ptn_tinyobjloader ptn_tinyobjloader_sanitized)
else()
  target_link_libraries(ptn_stb INTERFACE ${STB_LIBRARY})
endif()

add_library(ptn_data_core INTERFACE)  # the shared value types: mesh.h, volume.h, image.h, ...
target_include_directories(ptn_data_core INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_data_core INTERFACE ptn_camera Eigen3::Eigen)

function(ptn_data_library name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT sources)  # a concept not written yet
    add_library(ptn_data_${name} INTERFACE)
    target_link_libraries(ptn_data_${name} INTERFACE ptn_data_core)
    return()
  endif()
  add_library(ptn_data_${name} STATIC ${sources})
  target_link_libraries(ptn_data_${name} PUBLIC ptn_data_core PRIVATE ptn_warnings ${ARGN})
endfunction()

ptn_data_library(mesh ${ptn_tinyobjloader})
ptn_data_library(render ptn_stb)
ptn_data_library(synth)
ptn_data_library(dataset nlohmann_json::nlohmann_json Threads::Threads)
# Turns sources into datasets with all of the above.
ptn_data_library(pipeline ptn_data_mesh ptn_data_render ptn_data_dataset Threads::Threads)

add_library(ptn_data INTERFACE)
target_link_libraries(ptn_data INTERFACE ptn_data_pipeline ptn_data_mesh ptn_data_render ptn_data_synth
                      ptn_data_dataset Threads::Threads)
