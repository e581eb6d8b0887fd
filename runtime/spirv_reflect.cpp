#include "runtime/spirv_reflect.h"

#include <algorithm>
#include <map>
#include <optional>

#include "runtime/error.h"

namespace ptn::rt {
namespace {

// SPIR-V enumerants used below (SPIR-V 1.6 spec, section 3).
enum : std::uint32_t {
  kMagic = 0x07230203,
  OpName = 5,
  OpEntryPoint = 15,
  OpExecutionMode = 16,
  OpCapability = 17,
  OpTypeInt = 21,
  OpTypeFloat = 22,
  OpTypeVector = 23,
  OpTypeImage = 25,
  OpTypeArray = 28,
  OpTypeRuntimeArray = 29,
  OpTypeStruct = 30,
  OpTypePointer = 32,
  OpConstant = 43,
  OpVariable = 59,
  OpDecorate = 71,
  OpMemberDecorate = 72,
  DecSpecId = 1,
  DecBlock = 2,
  DecBufferBlock = 3,
  DecArrayStride = 6,
  DecNonWritable = 24,
  DecNonReadable = 25,
  DecBinding = 33,
  DecDescriptorSet = 34,
  DecOffset = 35,
  StorageUniformConstant = 0,
  StorageUniform = 2,
  StoragePushConstant = 9,
  StorageBuffer = 12,
  ModeLocalSize = 17,
  ExecutionModelGLCompute = 5,
  CapGroupNonUniformArithmetic = 63,
  CapGroupNonUniformBallot = 64,
  CapGroupNonUniformShuffle = 65,
  DimBuffer = 5,
  FormatRgba32f = 1,
  FormatR32f = 3,
  FormatRgba32ui = 30,
  FormatR32ui = 33,
};

struct Type {
  std::uint32_t op = 0;
  std::vector<std::uint32_t> operands;  // the instruction's words after the result id
};

struct Module {
  std::map<std::uint32_t, Type> types;
  std::map<std::uint32_t, std::uint32_t> constants;  // id -> first literal word
  std::map<std::uint32_t, std::string> names;
  std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>> decorations;  // id -> decoration -> operand
  std::map<std::uint32_t, std::map<std::uint32_t, std::map<std::uint32_t, std::uint32_t>>> member_decorations;
  struct Var {
    std::uint32_t id, pointer_type, storage;
  };
  std::vector<Var> variables;
};

std::string literal_string(std::span<const std::uint32_t> words) {
  std::string s;
  for (std::uint32_t w : words)
    for (int b = 0; b < 4; ++b) {
      const char c = static_cast<char>((w >> (8 * b)) & 0xff);
      if (!c) return s;
      s += c;
    }
  return s;
}

// Byte size of a type as laid out by its Offset/ArrayStride decorations.
std::optional<std::uint32_t> type_size(const Module& m, std::uint32_t id) {
  auto it = m.types.find(id);
  if (it == m.types.end()) return std::nullopt;
  const Type& t = it->second;
  switch (t.op) {
    case OpTypeInt:
    case OpTypeFloat: return t.operands.at(0) / 8;
    case OpTypeVector: {
      auto c = type_size(m, t.operands.at(0));
      return c ? std::optional(*c * t.operands.at(1)) : std::nullopt;
    }
    case OpTypeArray: {
      auto len = m.constants.find(t.operands.at(1));
      auto dec = m.decorations.find(id);
      if (len == m.constants.end() || dec == m.decorations.end() || !dec->second.count(DecArrayStride))
        return std::nullopt;
      return len->second * dec->second.at(DecArrayStride);
    }
    case OpTypeStruct: {
      std::uint32_t size = 0;
      auto md = m.member_decorations.find(id);
      for (std::uint32_t i = 0; i < t.operands.size(); ++i) {
        auto member = type_size(m, t.operands[i]);
        if (!member || md == m.member_decorations.end() || !md->second.count(i) || !md->second.at(i).count(DecOffset))
          return std::nullopt;
        size = std::max(size, md->second.at(i).at(DecOffset) + *member);
      }
      return size;
    }
    default: return std::nullopt;
  }
}

bool all_members_have(const Module& m, std::uint32_t struct_id, std::uint32_t decoration) {
  auto t = m.types.find(struct_id);
  if (t == m.types.end() || t->second.op != OpTypeStruct || t->second.operands.empty()) return false;
  auto md = m.member_decorations.find(struct_id);
  if (md == m.member_decorations.end()) return false;
  for (std::uint32_t i = 0; i < t->second.operands.size(); ++i)
    if (!md->second.count(i) || !md->second.at(i).count(decoration)) return false;
  return true;
}

}  // namespace

ShaderInterface reflect(std::span<const std::uint32_t> words, const std::string& name) {
  auto fail = [&](const std::string& why) -> Error { return Error("shader '" + name + "': " + why); };
  if (words.size() < 5 || words[0] != kMagic) throw fail("not SPIR-V (bad magic number or too short)");

  Module m;
  ShaderInterface out;
  bool compute = false;
  for (std::size_t pos = 5; pos < words.size();) {
    const std::uint32_t count = words[pos] >> 16, op = words[pos] & 0xffff;
    if (count == 0 || pos + count > words.size()) throw fail("truncated SPIR-V instruction");
    const std::span<const std::uint32_t> arg = words.subspan(pos + 1, count - 1);
    auto at = [&](std::size_t i) {
      if (i >= arg.size()) throw fail("malformed SPIR-V instruction");
      return arg[i];
    };
    switch (op) {
      case OpName: m.names[at(0)] = literal_string(arg.subspan(1)); break;
      case OpEntryPoint: compute = compute || at(0) == ExecutionModelGLCompute; break;
      case OpExecutionMode:
        if (at(1) == ModeLocalSize) out.local_size = {at(2), at(3), at(4)};
        break;
      case OpCapability:
        if (at(0) == CapGroupNonUniformArithmetic) out.uses_subgroup_arithmetic = true;
        if (at(0) == CapGroupNonUniformShuffle) out.uses_subgroup_shuffle = true;
        if (at(0) == CapGroupNonUniformBallot) out.uses_subgroup_ballot = true;
        break;
      case OpTypeInt:
      case OpTypeFloat:
      case OpTypeVector:
      case OpTypeArray:
      case OpTypeRuntimeArray:
      case OpTypeStruct:
      case OpTypePointer:
      case OpTypeImage: m.types[at(0)] = Type{op, {arg.begin() + 1, arg.end()}}; break;
      case OpConstant: m.constants[at(1)] = at(2); break;
      case OpVariable: m.variables.push_back({at(1), at(0), at(2)}); break;
      case OpDecorate: m.decorations[at(0)][at(1)] = arg.size() > 2 ? arg[2] : 0; break;
      case OpMemberDecorate: m.member_decorations[at(0)][at(1)][at(2)] = arg.size() > 3 ? arg[3] : 0; break;
      default: break;
    }
    pos += count;
  }
  if (!compute) throw fail("has no GLCompute entry point");

  for (const auto& [id, decs] : m.decorations)
    if (decs.count(DecSpecId)) out.spec_ids.insert(decs.at(DecSpecId));

  for (const auto& v : m.variables) {
    if (v.storage != StorageUniform && v.storage != StorageBuffer && v.storage != StoragePushConstant &&
        v.storage != StorageUniformConstant)
      continue;
    auto ptr = m.types.find(v.pointer_type);
    if (ptr == m.types.end() || ptr->second.op != OpTypePointer || ptr->second.operands.size() < 2)
      throw fail("variable %" + std::to_string(v.id) + " has no pointer type");
    const std::uint32_t block = ptr->second.operands[1];
    std::uint32_t texel_words = 0;
    bool texel_uint = false;
    if (v.storage == StorageUniformConstant) {
      // A buffer image of 32-bit floats or words is the one opaque binding this runtime knows.
      auto image = m.types.find(block);
      const bool buffer_image = image != m.types.end() && image->second.op == OpTypeImage &&
                                image->second.operands.size() >= 7 && image->second.operands[1] == DimBuffer;
      const std::uint32_t format = buffer_image ? image->second.operands[6] : 0;
      texel_words = format == FormatRgba32f || format == FormatRgba32ui ? 4
                    : format == FormatR32f || format == FormatR32ui     ? 1
                                                                        : 0;
      texel_uint = format == FormatRgba32ui || format == FormatR32ui;
      if (!texel_words)
        throw fail(
            "variable %" + std::to_string(v.id) +
            ": the only opaque types supported are imageBuffer (r32f, rgba32f) and uimageBuffer (r32ui, rgba32ui)");
    }
    if (v.storage == StoragePushConstant) {
      auto size = type_size(m, block);
      if (!size) throw fail("push-constant block has a layout this reflection cannot size");
      out.push_constant_size = *size;
      continue;
    }
    const auto& decs = m.decorations[v.id];
    if (decs.count(DecDescriptorSet) && decs.at(DecDescriptorSet) != 0)
      throw fail("uses descriptor set " + std::to_string(decs.at(DecDescriptorSet)) + "; only set 0 is supported");
    BindingInfo b;
    b.binding = decs.count(DecBinding) ? decs.at(DecBinding) : 0;
    // Anonymous instances are named "_", "__0", ... by glslang: use the block's name then.
    const std::string& var_name = m.names[v.id];
    b.name = !var_name.empty() && var_name[0] != '_' ? var_name : m.names[block];
    const bool buffer_block = m.decorations[block].count(DecBufferBlock) > 0;
    b.uniform = v.storage == StorageUniform && !buffer_block;
    b.texel_words = texel_words;
    b.texel_uint = texel_uint;
    b.writable = !b.uniform && !decs.count(DecNonWritable) && !all_members_have(m, block, DecNonWritable);
    b.readable = !decs.count(DecNonReadable) && !all_members_have(m, block, DecNonReadable);
    out.bindings.push_back(b);
  }
  std::sort(out.bindings.begin(), out.bindings.end(), [](auto& a, auto& b) { return a.binding < b.binding; });
  // Several declarations of one binding (a float[] and a vec4[] view of one buffer) are one binding.
  std::vector<BindingInfo> merged;
  for (const BindingInfo& b : out.bindings) {
    if (merged.empty() || merged.back().binding != b.binding) {
      merged.push_back(b);
      continue;
    }
    BindingInfo& first = merged.back();
    if (first.uniform != b.uniform || first.texel_words != b.texel_words || first.texel_uint != b.texel_uint)
      throw fail("binding " + std::to_string(b.binding) + " is declared as two kinds of buffer");
    first.readable = first.readable || b.readable;
    first.writable = first.writable || b.writable;
  }
  out.bindings = std::move(merged);
  for (std::uint32_t i = 0; i < out.bindings.size(); ++i)
    if (out.bindings[i].binding != i)
      throw fail("bindings must be numbered 0..n-1 without gaps (binding " + std::to_string(out.bindings[i].binding) +
                 " found at position " + std::to_string(i) + ")");
  return out;
}

}  // namespace ptn::rt
