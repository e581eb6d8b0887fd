# With PTN_SANITIZE, the third-party parsers that read outside input (stb_image for PNG/JPEG,
# tinyobjloader for OBJ) are compiled here from the very Debian headers that the prebuilt
# libstb and libtinyobjloader come from: ASan then sees their memory accesses and the fuzzers
# their branches, which the prebuilt libraries would hide.
find_path(PTN_STB_HEADERS stb_image.h PATH_SUFFIXES stb REQUIRED)
add_library(ptn_stb_sanitized STATIC stb_image.c)
set(ignorelist ${CMAKE_CURRENT_SOURCE_DIR}/ubsan_ignorelist.txt)
target_compile_options(ptn_stb_sanitized PRIVATE -fsanitize-ignorelist=${ignorelist})
set_source_files_properties(stb_image.c PROPERTIES OBJECT_DEPENDS ${ignorelist})
target_include_directories(ptn_stb_sanitized SYSTEM PUBLIC ${PTN_STB_HEADERS})

find_package(tinyobjloader REQUIRED)
add_library(ptn_tinyobjloader_sanitized STATIC tiny_obj_loader.cpp)
target_include_directories(ptn_tinyobjloader_sanitized SYSTEM PUBLIC
  $<TARGET_PROPERTY:tinyobjloader::tinyobjloader,INTERFACE_INCLUDE_DIRECTORIES>)

add_library(ptn_keep_loaded SHARED keep_loaded.c)
target_compile_options(ptn_keep_loaded PRIVATE -fno-sanitize=all)
target_link_options(ptn_keep_loaded PRIVATE -fno-sanitize=all)
