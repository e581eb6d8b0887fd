/* Stands in for a broken Vulkan loader: a libvulkan.so.1 without vkGetInstanceProcAddr. */
int ptn_fake_vulkan_loader = 1;
