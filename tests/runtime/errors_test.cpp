// Error paths: each gives one message saying what went wrong and what to do.
#include <cstdlib>

#include "tests/vk_test.h"

namespace ptn::test {
namespace {

// Sets an environment variable for the scope of a test.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_.empty())
      ::unsetenv(name_);
    else
      ::setenv(name_, old_.c_str(), 1);
  }

 private:
  const char* name_;
  std::string old_;
};

TEST(Errors, UnknownDeviceNameListsTheDevices) {
  rt::ContextOptions o;
  o.device = "no-such-gpu";
  const std::string msg = error_of([&] { rt::Context ctx(o); });
  EXPECT_NE(msg.find("device 'no-such-gpu' not found; available: 0: "), std::string::npos) << msg;
}

TEST(Errors, UnknownDeviceIndex) {
  rt::ContextOptions o;
  o.device = "99";
  EXPECT_NE(error_of([&] { rt::Context ctx(o); }).find("device '99' not found"), std::string::npos);
}

TEST(Errors, DeviceFromEnvironment) {
  ScopedEnv env("PTN_DEVICE", "definitely-not-a-device");
  EXPECT_NE(error_of([&] { rt::Context ctx; }).find("'definitely-not-a-device' not found"), std::string::npos);
}

TEST(Errors, DeviceByIndexAndNameAgree) {
  rt::Instance instance;
  const auto& first = instance.devices().at(0);
  EXPECT_EQ(instance.select("0").handle, first.handle);
  EXPECT_EQ(instance.select(first.name.substr(0, 4)).handle, first.handle);
}

TEST(Errors, NoDeviceWhenNoDriverIsVisible) {
  ScopedEnv icd("VK_ICD_FILENAMES", "/nonexistent/icd.json");
  ScopedEnv drv("VK_DRIVER_FILES", "/nonexistent/icd.json");
  const std::string msg = error_of([&] { rt::Instance instance; });
  EXPECT_NE(msg.find("no Vulkan device found"), std::string::npos) << msg;
}

TEST(Errors, MissingValidationLayerIsNamed) {
  ScopedEnv layers("VK_LAYER_PATH", "/nonexistent");
  rt::InstanceOptions o;
  o.validation = true;
  const std::string msg = error_of([&] { rt::Instance instance(o); });
  EXPECT_NE(msg.find("VK_LAYER_KHRONOS_validation is not installed"), std::string::npos) << msg;
}

TEST(Errors, VkResultsBecomeTypedErrors) {
  EXPECT_THROW(rt::check(VK_ERROR_DEVICE_LOST, "vkQueueSubmit"), rt::DeviceLostError);
  EXPECT_THROW(rt::check(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkAllocateMemory"), rt::OutOfMemoryError);
  EXPECT_NO_THROW(rt::check(VK_SUCCESS, "x"));
  EXPECT_NO_THROW(rt::check(VK_INCOMPLETE, "x"));
  const std::string msg = error_of([] { rt::check(VK_ERROR_DEVICE_LOST, "waiting for a command graph"); });
  EXPECT_NE(msg.find("waiting for a command graph failed: VK_ERROR_DEVICE_LOST"), std::string::npos) << msg;
}

TEST(Errors, FormatBytes) {
  EXPECT_EQ(rt::format_bytes(512), "512 B");
  EXPECT_EQ(rt::format_bytes(1536), "1.5 KiB");
  EXPECT_EQ(rt::format_bytes(double(1ull << 40)), "1.0 TiB");
}

}  // namespace
}  // namespace ptn::test
