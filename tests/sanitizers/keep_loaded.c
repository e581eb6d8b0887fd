// Preloaded into every test process of the sanitizer build (cmake/Sanitize.cmake): dlclose
// does nothing. The Vulkan loader unloads the driver and the layers when an instance is
// destroyed; LeakSanitizer, which looks at exit, then sees the allocations those libraries
// never freed with "<unknown module>" frames, which no suppression can name. Kept loaded,
// their frames name libvulkan_lvp.so and friends, and lsan.supp suppresses exactly those.
// Compiled without sanitizers: it is also preloaded into the shells and tools test scripts run.
int dlclose(void* handle) {
  (void)handle;
  return 0;
}
