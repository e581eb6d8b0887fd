#include "runtime/instance.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "runtime/error.h"
#include "runtime/loader.h"

namespace ptn::rt {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr const char* kPortabilityEnumeration = "VK_KHR_portability_enumeration";
constexpr const char* kNoDevice =
    "no Vulkan device found: install mesa-vulkan-drivers (the CPU device) or your GPU's driver, "
    "and check that VK_ICD_FILENAMES / VK_DRIVER_FILES do not hide it";

std::vector<std::string> instance_extensions() {
  std::uint32_t n = 0;
  vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> props(n);
  vkEnumerateInstanceExtensionProperties(nullptr, &n, props.data());
  std::vector<std::string> names;
  for (const auto& p : props) names.emplace_back(p.extensionName);
  return names;
}

bool has_layer(const char* name) {
  std::uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  return std::any_of(layers.begin(), layers.end(), [&](const auto& l) { return std::strcmp(l.layerName, name) == 0; });
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

int type_rank(const std::string& type) {
  if (type == "discrete GPU") return 0;
  if (type == "integrated GPU") return 1;
  if (type == "virtual GPU") return 2;
  if (type == "CPU") return 3;
  return 4;
}

}  // namespace

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

Instance::Instance(InstanceOptions options)
    : validation_(options.validation || env_flag("PTN_VALIDATION")), print_messages_(options.print_messages) {
  load_vulkan();
  const std::uint32_t loader_version = volkGetInstanceVersion();
  if (loader_version < VK_API_VERSION_1_1)
    throw Error("the Vulkan loader supports only Vulkan 1.0; Vulkan 1.1 or newer is needed (update libvulkan1)");
  api_version_ = std::min<std::uint32_t>(loader_version, VK_API_VERSION_1_3);

  std::vector<const char*> extensions, layers;
  const auto available = instance_extensions();
  auto available_ext = [&](const char* e) {
    return std::find(available.begin(), available.end(), e) != available.end();
  };
  VkInstanceCreateFlags flags = 0;
  if (available_ext(kPortabilityEnumeration)) {  // lists MoltenVK and other non-conformant drivers
    extensions.push_back(kPortabilityEnumeration);
    flags |= VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR;
  }

  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = &Instance::on_message;
  messenger_info.pUserData = this;

  const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;
  features.pNext = &messenger_info;

  if (validation_) {
    if (!has_layer(kValidationLayer))
      throw Error(std::string("validation was requested but ") + kValidationLayer +
                  " is not installed (apt-get install vulkan-validationlayers)");
    if (!available_ext(VK_EXT_DEBUG_UTILS_EXTENSION_NAME))
      throw Error("validation was requested but VK_EXT_debug_utils is not available");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "ptn";
  app.pEngineName = "ptn-vulkan";
  app.apiVersion = api_version_;
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pNext = validation_ ? &features : nullptr;
  info.flags = flags;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  const VkResult created = vkCreateInstance(&info, nullptr, &instance_);
  if (created == VK_ERROR_INCOMPATIBLE_DRIVER) throw Error(kNoDevice);  // the loader found no usable driver
  check(created, "vkCreateInstance");
  // Device-level entry points go through the loader's trampolines, so several
  // instances and devices can live side by side.
  volkLoadInstance(instance_);

  try {
    if (validation_)
      check(vkCreateDebugUtilsMessengerEXT(instance_, &messenger_info, nullptr, &messenger_),
            "vkCreateDebugUtilsMessengerEXT");
    std::uint32_t n = 0;
    const VkResult r = vkEnumeratePhysicalDevices(instance_, &n, nullptr);
    if (r == VK_ERROR_INITIALIZATION_FAILED || (r == VK_SUCCESS && n == 0)) throw Error(kNoDevice);
    check(r, "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> handles(n);
    check(vkEnumeratePhysicalDevices(instance_, &n, handles.data()), "vkEnumeratePhysicalDevices");
    for (std::uint32_t i = 0; i < n; ++i) devices_.push_back(query_device_info(handles[i], i, api_version_));
  } catch (...) {
    if (messenger_) vkDestroyDebugUtilsMessengerEXT(instance_, messenger_, nullptr);
    vkDestroyInstance(instance_, nullptr);
    throw;
  }
}

namespace {
std::atomic<std::size_t> unclaimed_messages{0};
}

std::size_t Instance::unclaimed_validation_messages() { return unclaimed_messages; }

Instance::~Instance() {
  if (messenger_) vkDestroyDebugUtilsMessengerEXT(instance_, messenger_, nullptr);
  if (instance_) vkDestroyInstance(instance_, nullptr);  // may still report, through the create-time messenger
  std::lock_guard lock(messages_mutex_);
  unclaimed_messages += messages_.size();
}

const DeviceInfo& Instance::select(const std::string& selector_arg, int spread) const {
  std::string selector = selector_arg;
  if (selector.empty())
    if (const char* env = std::getenv("PTN_DEVICE")) selector = env;
  if (selector.empty()) {
    const DeviceInfo& best = *std::min_element(
        devices_.begin(), devices_.end(),
        [](const DeviceInfo& a, const DeviceInfo& b) { return type_rank(a.type) < type_rank(b.type); });
    if (spread < 0) return best;
    std::vector<const DeviceInfo*> same;
    for (const auto& d : devices_)
      if (type_rank(d.type) == type_rank(best.type)) same.push_back(&d);
    return *same[static_cast<std::size_t>(spread) % same.size()];
  }
  const bool numeric = std::all_of(selector.begin(), selector.end(), [](unsigned char c) { return std::isdigit(c); });
  for (const auto& d : devices_) {
    if (numeric ? std::to_string(d.index) == selector : lower(d.name).find(lower(selector)) != std::string::npos)
      return d;
  }
  std::string names;
  for (const auto& d : devices_) names += (names.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name;
  throw Error("device '" + selector + "' not found; available: " + names);
}

std::vector<std::string> Instance::validation_messages() const {
  std::lock_guard lock(messages_mutex_);
  return messages_;
}

std::vector<std::string> Instance::take_validation_messages() {
  std::lock_guard lock(messages_mutex_);
  return std::exchange(messages_, {});
}

VKAPI_ATTR VkBool32 VKAPI_CALL Instance::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                    VkDebugUtilsMessageTypeFlagsEXT,
                                                    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* self = static_cast<Instance*>(user);
  const char* level = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
  std::string text = std::string("validation ") + level + ": " + (data->pMessage ? data->pMessage : "");
  if (self->print_messages_) std::fprintf(stderr, "%s\n", text.c_str());
  std::lock_guard lock(self->messages_mutex_);
  self->messages_.push_back(std::move(text));
  return VK_FALSE;
}

}  // namespace ptn::rt
