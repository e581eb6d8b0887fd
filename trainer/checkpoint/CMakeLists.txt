# Checkpoints in the safetensors format (CPU only): tensors and metadata, crash-safe writes,
# strict reads, and finding the newest intact checkpoint of a run.
find_package(nlohmann_json 3 REQUIRED)

add_library(ptn_checkpoint STATIC
  dtype.cpp
  text.cpp
  tensor.cpp
  header_json.cpp
  encode.cpp
  parse.cpp
  file.cpp
  run_dir.cpp)
target_include_directories(ptn_checkpoint PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ptn_checkpoint PRIVATE nlohmann_json::nlohmann_json ptn_warnings)
