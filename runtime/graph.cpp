#include "runtime/graph.h"

#include <cstdio>
#include <cstring>
#include <sstream>

#include "runtime/context.h"
#include "runtime/dispatch_split.h"
#include "runtime/error.h"
#include "shaders/push_types.h"

namespace ptn::rt {
namespace {

VkPipelineStageFlags stage_of(bool dispatch) {
  return dispatch ? VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT : VK_PIPELINE_STAGE_TRANSFER_BIT;
}

const char* access_name(Access a) { return a == Access::Read ? "in()" : a == Access::Write ? "out()" : "inout()"; }

}  // namespace

bool fits_texel_view(const Limits& limits, const BufferView& v, std::uint32_t floats_per_texel) {
  const std::uint64_t texel = 4ull * floats_per_texel;
  return v.size % texel == 0 && v.size / texel <= limits.max_texel_buffer_elements &&
         v.offset % std::max<std::uint64_t>(limits.min_texel_buffer_offset_alignment, texel) == 0;
}

namespace {

void check_texel_view(const Limits& limits, const std::string& where, const BufferView& v, std::uint32_t floats) {
  if (fits_texel_view(limits, v, floats)) return;
  const std::uint64_t texel = 4ull * floats;
  throw Error(where + ": a texel-buffer view of " + std::to_string(v.size) + " bytes at offset " +
              std::to_string(v.offset) + " needs a multiple of " + std::to_string(texel) + " bytes, at most " +
              std::to_string(limits.max_texel_buffer_elements) + " texels of " + std::to_string(texel) +
              " bytes (maxTexelBufferElements) and an offset that is a multiple of " +
              std::to_string(std::max<std::uint64_t>(limits.min_texel_buffer_offset_alignment, texel)) +
              " (minTexelBufferOffsetAlignment)");
}

}  // namespace

Graph::Graph(Context& context, GraphOptions options) : context_(context), options_(options) {
  const DeviceInfo& info = context.info();
  if (info.timestamp_valid_bits == 0 || info.timestamp_period_ns <= 0) options_.profile = false;
}

Graph::~Graph() {
  if (in_flight_) {
    try {
      wait();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: %s\n", e.what());
    }
  }
  release();
}

void Graph::release() {
  VkDevice d = context_.device();
  if (fence_) vkDestroyFence(d, fence_, nullptr);
  if (queries_) vkDestroyQueryPool(d, queries_, nullptr);
  if (descriptor_pool_) vkDestroyDescriptorPool(d, descriptor_pool_, nullptr);
  for (VkBufferView v : texel_views_) vkDestroyBufferView(d, v, nullptr);
  texel_views_.clear();
  if (pool_) vkDestroyCommandPool(d, pool_, nullptr);
  fence_ = VK_NULL_HANDLE;
  queries_ = VK_NULL_HANDLE;
  descriptor_pool_ = VK_NULL_HANDLE;
  pool_ = VK_NULL_HANDLE;
}

void Graph::check_not_recorded() const {
  if (recorded_) throw Error("the graph is already recorded; build a new graph to add nodes");
}

void Graph::dispatch_bytes(const Kernel& kernel, std::array<std::uint32_t, 3> groups, std::vector<Arg> args,
                           const void* push, std::size_t push_size, Work work, std::string name) {
  check_not_recorded();
  const Limits& limits = context_.limits();
  const std::string who = "kernel '" + kernel.name() + "'";
  if (push_size != kernel.push_size())
    throw Error(who + ": push constants of " + std::to_string(push_size) + " bytes given, the shader declares " +
                std::to_string(kernel.push_size()));
  const auto& bindings = kernel.interface().bindings;
  if (args.size() != bindings.size())
    throw Error(who + ": " + std::to_string(args.size()) + " buffers given, the shader binds " +
                std::to_string(bindings.size()));
  for (std::size_t i = 0; i < args.size(); ++i) {
    const Arg& a = args[i];
    const BindingInfo& b = bindings[i];
    const std::string where = who + " binding " + std::to_string(i) + " (" + b.name + ")";
    if (!a.view.buffer) throw Error(where + ": no buffer");
    const Access declared = !b.writable ? Access::Read : !b.readable ? Access::Write : Access::ReadWrite;
    const bool ok = declared == Access::ReadWrite ? writes(a.access) : a.access == declared;
    if (!ok)
      throw Error(where + ": passed as " + access_name(a.access) + " but the shader declares it " +
                  (declared == Access::Read    ? "readonly"
                   : declared == Access::Write ? "writeonly"
                                               : "read-write"));
    if (b.texel_words) {
      check_texel_view(limits, where, a.view, b.texel_words);
      continue;
    }
    // Uniform and storage buffers have limits of their own (64 KiB is common for uniform ones).
    const char* kind = b.uniform ? "uniform" : "storage";
    const std::uint64_t range = b.uniform ? limits.max_uniform_buffer_range : limits.max_storage_buffer_range;
    const std::uint64_t align =
        b.uniform ? limits.min_uniform_buffer_offset_alignment : limits.min_storage_buffer_offset_alignment;
    if (a.view.size > range)
      throw Error(where + ": a view of " + std::to_string(a.view.size) + " bytes exceeds the device's " + kind +
                  " buffer range of " + std::to_string(range) + " bytes (max" + (b.uniform ? "Uniform" : "Storage") +
                  "BufferRange); split the tensor");
    if (a.view.offset % align)
      throw Error(where + ": offset " + std::to_string(a.view.offset) + " is not a multiple of " +
                  std::to_string(align) + " (min" + (b.uniform ? "Uniform" : "Storage") + "BufferOffsetAlignment)");
  }
  Node n{Kind::Dispatch, name.empty() ? kernel.name() : std::move(name)};
  n.kernel = &kernel;
  n.groups = groups;
  n.args = std::move(args);
  n.push.resize(push_size);
  if (push_size) std::memcpy(n.push.data(), push, push_size);
  n.work = work;
  nodes_.push_back(std::move(n));
}

BufferView Graph::scratch(VkDeviceSize bytes, std::string name) {
  scratch_.push_back(std::make_unique<Buffer>(context_, bytes, MemoryKind::Device, std::move(name)));
  return scratch_.back()->view();
}

void Graph::copy(BufferView src, BufferView dst, std::string name) {
  if (!src.buffer || !dst.buffer || src.size != dst.size)
    throw Error("copy '" + name + "': source and destination must be views of the same size");
  copy_rows(src, src.size, dst, dst.size, 1, src.size, std::move(name));
}

void Graph::copy_rows(BufferView src, VkDeviceSize src_stride, BufferView dst, VkDeviceSize dst_stride,
                      std::uint64_t rows, VkDeviceSize row_bytes, std::string name) {
  check_not_recorded();
  const auto covers = [&](const BufferView& v, VkDeviceSize stride) {
    return v.buffer && stride >= row_bytes && (rows - 1) * stride + row_bytes <= v.size;
  };
  if (rows == 0 || row_bytes == 0 || !covers(src, src_stride) || !covers(dst, dst_stride))
    throw Error("copy '" + name + "': " + std::to_string(rows) + " rows of " + std::to_string(row_bytes) +
                " bytes at strides " + std::to_string(src_stride) + " and " + std::to_string(dst_stride) +
                " do not fit views of " + std::to_string(src.size) + " and " + std::to_string(dst.size) + " bytes");
  // vkCmdCopyBuffer's regions must not overlap.
  if (overlaps(src, dst)) throw Error("copy '" + name + "': source and destination overlap");
  Node n{Kind::Copy, std::move(name)};
  n.args = {in(src), out(dst)};
  for (std::uint64_t r = 0; r < rows; ++r)
    n.regions.push_back({src.offset + r * src_stride, dst.offset + r * dst_stride, row_bytes});
  n.work.bytes = 2.0 * static_cast<double>(rows * row_bytes);
  nodes_.push_back(std::move(n));
}

void Graph::fill(BufferView dst, std::uint32_t word, std::string name) {
  check_not_recorded();
  if (!dst.buffer || dst.size % 4 || dst.offset % 4)
    throw Error("fill '" + name + "': the view's offset and size must be multiples of 4");
  Node n{Kind::Fill, std::move(name)};
  n.args = {out(dst)};
  n.fill_word = word;
  n.work.bytes = static_cast<double>(dst.size);
  nodes_.push_back(std::move(n));
}

std::vector<BufferUse> Graph::uses(const Node& node) const {
  std::vector<BufferUse> out;
  for (const Arg& a : node.args)
    out.push_back({a.view.buffer->id(), a.view.offset, a.view.offset + a.view.size, a.access,
                   stage_of(node.kind == Kind::Dispatch)});
  return out;
}

void Graph::record() {
  if (recorded_) return;
  VkDevice d = context_.device();
  VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pool_info.queueFamilyIndex = context_.queue_family();
  check(vkCreateCommandPool(d, &pool_info, nullptr, &pool_), "vkCreateCommandPool");
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = pool_;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  check(vkAllocateCommandBuffers(d, &alloc, &cmd_), "vkAllocateCommandBuffers");
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  check(vkCreateFence(d, &fence_info, nullptr, &fence_), "vkCreateFence");

  // One descriptor set per launch, written once: replays reuse them.
  std::uint32_t sets = 0, storage = 0, uniform = 0, texel = 0;
  VkPipelineStageFlags all_stages = 0;
  for (const Node& n : nodes_) {
    all_stages |= stage_of(n.kind == Kind::Dispatch);
    if (n.kind != Kind::Dispatch) continue;
    ++sets;
    for (const auto& b : n.kernel->interface().bindings) ++(b.texel_words ? texel : b.uniform ? uniform : storage);
  }
  std::vector<VkDescriptorSet> descriptor_sets;
  if (sets) {
    std::vector<VkDescriptorPoolSize> sizes;
    if (storage) sizes.push_back({VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, storage});
    if (uniform) sizes.push_back({VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, uniform});
    if (texel) sizes.push_back({VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, texel});
    VkDescriptorPoolCreateInfo dp{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dp.maxSets = sets;
    dp.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
    dp.pPoolSizes = sizes.data();
    check(vkCreateDescriptorPool(d, &dp, nullptr, &descriptor_pool_), "vkCreateDescriptorPool");
  }
  for (const Node& n : nodes_) {
    if (n.kind != Kind::Dispatch) {
      descriptor_sets.push_back(VK_NULL_HANDLE);
      continue;
    }
    VkDescriptorSetLayout layout = n.kernel->set_layout();
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = descriptor_pool_;
    ai.descriptorSetCount = 1;
    ai.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    check(vkAllocateDescriptorSets(d, &ai, &set), "vkAllocateDescriptorSets");
    const auto& bindings = n.kernel->interface().bindings;
    std::vector<VkDescriptorBufferInfo> infos;
    std::vector<VkBufferView> views(n.args.size(), VK_NULL_HANDLE);
    for (std::uint32_t i = 0; i < n.args.size(); ++i) {
      const BufferView& v = n.args[i].view;
      infos.push_back({v.buffer->handle(), v.offset, v.size});
      if (!bindings[i].texel_words) continue;
      VkBufferViewCreateInfo vi{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
      vi.buffer = v.buffer->handle();
      const bool four = bindings[i].texel_words == 4;
      vi.format = bindings[i].texel_uint ? (four ? VK_FORMAT_R32G32B32A32_UINT : VK_FORMAT_R32_UINT)
                                         : (four ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R32_SFLOAT);
      vi.offset = v.offset;
      vi.range = v.size;
      check(vkCreateBufferView(d, &vi, nullptr, &views[i]), "vkCreateBufferView");
      texel_views_.push_back(views[i]);
    }
    std::vector<VkWriteDescriptorSet> writes_;
    for (std::uint32_t i = 0; i < infos.size(); ++i) {
      VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      w.dstSet = set;
      w.dstBinding = i;
      w.descriptorCount = 1;
      w.descriptorType = descriptor_type(bindings[i]);
      if (bindings[i].texel_words)
        w.pTexelBufferView = &views[i];
      else
        w.pBufferInfo = &infos[i];
      writes_.push_back(w);
    }
    vkUpdateDescriptorSets(d, static_cast<std::uint32_t>(writes_.size()), writes_.data(), 0, nullptr);
    descriptor_sets.push_back(set);
  }

  if (options_.profile && !nodes_.empty()) {
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = static_cast<std::uint32_t>(2 * nodes_.size());
    check(vkCreateQueryPool(d, &qi, nullptr, &queries_), "vkCreateQueryPool");
  }

  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  check(vkBeginCommandBuffer(cmd_, &begin), "vkBeginCommandBuffer");
  // Reset inside the command buffer, so every replay starts with fresh queries.
  if (queries_) vkCmdResetQueryPool(cmd_, queries_, 0, static_cast<std::uint32_t>(2 * nodes_.size()));
  // Ordered after whatever was submitted to the queue before it: graphs may be queued back
  // to back, without a host wait between them (nn::TrainStep's pipelined steps).
  if (options_.barriers && !nodes_.empty()) {
    const VkPipelineStageFlags any = stage_of(true) | stage_of(false);
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = write_access(any);
    mb.dstAccessMask = read_access(all_stages) | write_access(all_stages);
    vkCmdPipelineBarrier(cmd_, any, all_stages, 0, 1, &mb, 0, nullptr, 0, nullptr);
  }
  HazardTracker tracker(all_stages);
  VkPipelineStageFlags host_visible_writes = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    const std::vector<BufferUse> u = uses(n);
    const Barrier b = tracker.add(u);
    if (b.needed()) {
      ++barrier_count_;
      if (options_.barriers) {
        VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        mb.srcAccessMask = b.src_access;
        mb.dstAccessMask = b.dst_access;
        vkCmdPipelineBarrier(cmd_, b.src_stages, b.dst_stages, 0, b.src_access ? 1 : 0, &mb, 0, nullptr, 0, nullptr);
      }
    }
    for (const Arg& a : n.args)
      if (writes(a.access) && a.view.buffer->mapped()) host_visible_writes |= stage_of(n.kind == Kind::Dispatch);
    const auto q = static_cast<std::uint32_t>(2 * i);
    if (queries_) vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, q);
    record_node(cmd_, n, descriptor_sets[i]);
    if (queries_) vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, q + 1);
  }
  // Make device writes to mapped memory visible to the host once the fence signals.
  if (host_visible_writes) {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = write_access(host_visible_writes);
    mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd_, host_visible_writes, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
  }
  check(vkEndCommandBuffer(cmd_), "vkEndCommandBuffer");
  recorded_ = true;
}

void Graph::record_node(VkCommandBuffer cmd, const Node& n, VkDescriptorSet set) {
  switch (n.kind) {
    case Kind::Copy: {
      vkCmdCopyBuffer(cmd, n.args[0].view.buffer->handle(), n.args[1].view.buffer->handle(),
                      static_cast<std::uint32_t>(n.regions.size()), n.regions.data());
      return;
    }
    case Kind::Fill: {
      const BufferView& t = n.args[0].view;
      vkCmdFillBuffer(cmd, t.buffer->handle(), t.offset, t.size, n.fill_word);
      return;
    }
    case Kind::Dispatch: break;
  }
  const Kernel& k = *n.kernel;
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.pipeline());
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, k.layout(), 0, 1, &set, 0, nullptr);
  if (!n.push.empty())
    vkCmdPushConstants(cmd, k.layout(), VK_SHADER_STAGE_COMPUTE_BIT, Kernel::kDispatchBaseSize,
                       static_cast<std::uint32_t>(n.push.size()), n.push.data());
  for (const DispatchPart& part : split_dispatch(n.groups, context_.limits().max_workgroup_count)) {
    const shader::DispatchBase base{part.base[0], part.base[1], part.base[2], 0};
    vkCmdPushConstants(cmd, k.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof base, &base);
    vkCmdDispatch(cmd, part.count[0], part.count[1], part.count[2]);
  }
}

void Graph::submit() {
  if (in_flight_) wait();
  record();
  check(vkResetFences(context_.device(), 1, &fence_), "vkResetFences");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd_;
  check(vkQueueSubmit(context_.queue(), 1, &submit, fence_), "vkQueueSubmit");
  in_flight_ = true;
}

void Graph::wait() {
  if (!in_flight_) return;
  in_flight_ = false;
  context_.wait(fence_, "a command graph");
  if (!queries_) return;
  std::vector<std::uint64_t> ticks(2 * nodes_.size());
  check(vkGetQueryPoolResults(context_.device(), queries_, 0, static_cast<std::uint32_t>(ticks.size()),
                              ticks.size() * sizeof(std::uint64_t), ticks.data(), sizeof(std::uint64_t),
                              VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
        "vkGetQueryPoolResults");
  const std::uint32_t bits = context_.info().timestamp_valid_bits;
  const std::uint64_t mask = bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
  const double period = context_.info().timestamp_period_ns;
  profile_.clear();
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const std::uint64_t t = ((ticks[2 * i + 1] & mask) - (ticks[2 * i] & mask)) & mask;
    profile_.push_back({nodes_[i].name, static_cast<double>(t) * period * 1e-6, nodes_[i].work});
  }
}

std::string Graph::profile_report() const {
  std::ostringstream s;
  char line[160];
  double total = 0;
  for (const NodeProfile& p : profile_) {
    total += p.ms;
    int n = std::snprintf(line, sizeof line, "%-28s %10.3f ms", p.name.c_str(), p.ms);
    if (p.work.flops > 0) n += std::snprintf(line + n, sizeof line - n, "  %9.2f GFLOP/s", p.gflops());
    if (p.work.bytes > 0) std::snprintf(line + n, sizeof line - n, "  %9.2f GB/s", p.gbytes_per_s());
    s << line << "\n";
  }
  std::snprintf(line, sizeof line, "%-28s %10.3f ms", "total", total);
  s << line << "\n";
  return s.str();
}

}  // namespace ptn::rt
