// A command graph: kernel launches and copies, each declaring the buffers it
// reads and writes, recorded once into a command buffer with exactly the
// barriers their hazards need, then submitted again and again.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/buffer.h"
#include "runtime/hazards.h"
#include "runtime/kernel.h"
#include "runtime/limits.h"
#include "runtime/vulkan.h"

namespace ptn::rt {

class Context;

// A buffer range bound to a kernel, with what the kernel does to it.
struct Arg {
  BufferView view;
  Access access;
};
inline Arg in(BufferView v) { return {v, Access::Read}; }
inline Arg out(BufferView v) { return {v, Access::Write}; }
inline Arg inout(BufferView v) { return {v, Access::ReadWrite}; }

// Whether `v` may be bound as a texel buffer of 1 or 4 floats per texel on a device with `limits`.
bool fits_texel_view(const Limits& limits, const BufferView& v, std::uint32_t floats_per_texel = 1);

// Work a node does, so that its profile can report GFLOP/s or GB/s.
struct Work {
  double flops = 0;
  double bytes = 0;
};

struct GraphOptions {
  bool profile = true;   // timestamps around each node (where the queue supports them)
  bool barriers = true;  // false only in tests that prove validation sees missing barriers
};

// Time of one node in the last completed replay.
struct NodeProfile {
  std::string name;
  double ms = 0;
  Work work;
  double gflops() const { return ms > 0 ? work.flops / (ms * 1e6) : 0; }
  double gbytes_per_s() const { return ms > 0 ? work.bytes / (ms * 1e6) : 0; }
};

class Graph {
 public:
  explicit Graph(Context& context, GraphOptions options = {});
  ~Graph();
  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  // Launches `kernel` over `groups` workgroups; args bind to bindings 0..n-1.
  // Buffers must outlive the graph. Push is the kernel's struct from its shared header.
  template <class Push>
  void dispatch(const Kernel& kernel, std::array<std::uint32_t, 3> groups, std::vector<Arg> args, const Push& push,
                Work work = {}, std::string name = {}) {
    dispatch_bytes(kernel, groups, std::move(args), &push, sizeof(Push), work, std::move(name));
  }
  // For kernels that declare PTN_PUSH_NONE.
  void dispatch(const Kernel& kernel, std::array<std::uint32_t, 3> groups, std::vector<Arg> args, Work work = {},
                std::string name = {}) {
    dispatch_bytes(kernel, groups, std::move(args), nullptr, 0, work, std::move(name));
  }
  void dispatch_bytes(const Kernel& kernel, std::array<std::uint32_t, 3> groups, std::vector<Arg> args,
                      const void* push, std::size_t push_size, Work work, std::string name);
  // A device buffer that lives as long as the graph, for intermediate results.
  BufferView scratch(VkDeviceSize bytes, std::string name);
  // Copies src to dst (same size), as in an upload from a staging buffer.
  void copy(BufferView src, BufferView dst, std::string name = "copy");
  // Copies `rows` rows of `row_bytes`, row r from src.offset + r * src_stride to
  // dst.offset + r * dst_stride: a matrix laid out anew (its rows padded) at copy speed.
  void copy_rows(BufferView src, VkDeviceSize src_stride, BufferView dst, VkDeviceSize dst_stride, std::uint64_t rows,
                 VkDeviceSize row_bytes, std::string name = "copy rows");
  // Sets every 32-bit word of dst (size a multiple of 4) to `word`.
  void fill(BufferView dst, std::uint32_t word, std::string name = "fill");

  // Records the command buffer; the first submit() does it if not called before.
  void record();
  // Submits one replay, after waiting for the previous one. A replay starts after every
  // command submitted to the queue before it, so graphs may be queued without host waits.
  void submit();
  // Waits for the replay in flight and reads its timestamps.
  void wait();
  void run() {
    submit();
    wait();
  }

  Context& context() const { return context_; }
  std::size_t node_count() const { return nodes_.size(); }
  // Barriers recorded between nodes (the final one to the host not counted).
  std::size_t barrier_count() const { return barrier_count_; }
  // Per-node times of the last completed replay; empty when profiling is off or unsupported.
  const std::vector<NodeProfile>& profile() const { return profile_; }
  // A table of the profile, one node per line.
  std::string profile_report() const;

 private:
  enum class Kind { Dispatch, Copy, Fill };
  struct Node {
    Kind kind;
    std::string name;
    const Kernel* kernel = nullptr;
    std::array<std::uint32_t, 3> groups{};
    std::vector<Arg> args;
    std::vector<std::uint8_t> push;
    std::uint32_t fill_word = 0;
    std::vector<VkBufferCopy> regions;  // Kind::Copy
    Work work;
  };

  std::vector<BufferUse> uses(const Node& node) const;
  void record_node(VkCommandBuffer cmd, const Node& node, VkDescriptorSet set);
  void check_not_recorded() const;
  void release();

  Context& context_;
  GraphOptions options_;
  std::vector<Node> nodes_;
  std::vector<std::unique_ptr<Buffer>> scratch_;
  bool recorded_ = false, in_flight_ = false;
  std::size_t barrier_count_ = 0;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkDescriptorPool descriptor_pool_ = VK_NULL_HANDLE;
  std::vector<VkBufferView> texel_views_;  // one per texel-buffer binding of every launch
  VkQueryPool queries_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
  std::vector<NodeProfile> profile_;
};

}  // namespace ptn::rt
