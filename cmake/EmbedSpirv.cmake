# cmake -P script: writes a SPIR-V binary (SPV) as a C++ array of 32-bit words (OUT).
file(READ ${SPV} hex HEX)
string(LENGTH "${hex}" n)
math(EXPR rem "${n} % 8")
if(n EQUAL 0 OR NOT rem EQUAL 0)
  message(FATAL_ERROR "${SPV}: not a whole number of 32-bit words")
endif()
# SPIR-V files are little-endian words: reverse the four bytes of each.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," words "${hex}")
string(REGEX REPLACE "(([^,]*,){8})" "\\1\n  " words "${words}")
file(WRITE ${OUT} "// Generated from ${NAME}.comp by cmake/EmbedSpirv.cmake.
#include \"runtime/shader_code.h\"
namespace {
const std::uint32_t ${NAME}_words[] = {
  ${words}
};
}  // namespace
namespace ${NAMESPACE} {
extern const ::ptn::rt::ShaderCode ${NAME}{\"${NAME}\", ${NAME}_words, std::size(${NAME}_words)};
}  // namespace ${NAMESPACE}
")
