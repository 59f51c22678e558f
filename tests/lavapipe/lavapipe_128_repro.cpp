// A reproducer of a lavapipe defect, independent of Flarelab's code (Mesa 22.3.6 / LLVM 15, Debian 12): on a CPU
// with AVX-512 and LP_NATIVE_VECTOR_WIDTH=128, a draw whose vertex shader writes eight vec4 varyings
// (eight_varyings.vert/.frag) corrupts the heap; glibc then aborts ("double free or corruption",
// "malloc(): invalid size"). Under Electric Fence the fault is JIT code on lavapipe's queue thread storing a
// 256-bit register's upper half (vextractf128) past an allocation. Clean at 256 and 512 bits, with 7 or 12
// varyings, with DRAW_USE_LLVM=0 (the vertex stage interpreted) and with GALLIUM_OVERRIDE_CPU_CAPS=avx (no
// AVX-512 instructions). Flarelab's own scenes hit it through other pipelines (docs/GPU.md, "Subgroup sizes").
//   for s in eight_varyings.vert eight_varyings.frag empty.frag triangles.vert positions.vert; do
//       glslangValidator --target-env vulkan1.3 -o $s.spv $s; done
//   g++ -O1 -o lavapipe_128_repro lavapipe_128_repro.cpp -lvulkan
//   FIRST=1 LP_NATIVE_VECTOR_WIDTH=128 ./lavapipe_128_repro 256 1                              aborts
//   FIRST=1 LP_NATIVE_VECTOR_WIDTH=128 GALLIUM_OVERRIDE_CPU_CAPS=avx ./lavapipe_128_repro 256 1  prints ok
// Arguments: the depth target's size, the triangles of the second (depth-only) draw. FIRST=1: the eight-varying
// draw first; BIAS, CLAMP, VB (an indexed grid mesh), NOFS, FS=file.spv vary the second draw (none of them
// matters: the eight-varying draw alone, "... 256 0", aborts too).
#include <vulkan/vulkan.h>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include <fstream>
#include <cmath>
#include <cstring>
#define CK(x) do { VkResult r_ = (x); if (r_ != VK_SUCCESS) { std::printf("%s failed: %d\n", #x, r_); std::exit(1); } } while (0)
static std::vector<uint32_t> load(const char* p) {
    std::ifstream f(p, std::ios::binary | std::ios::ate); size_t n = f.tellg(); f.seekg(0);
    std::vector<uint32_t> v(n / 4); f.read((char*)v.data(), n); return v;
}
int main(int argc, char** argv) {
    uint32_t size = argc > 1 ? atoi(argv[1]) : 2048;
    int tris = argc > 2 ? atoi(argv[2]) : 1;
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO}; app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo ii{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO}; ii.pApplicationInfo = &app;
    VkInstance inst; CK(vkCreateInstance(&ii, nullptr, &inst));
    uint32_t n = 1; VkPhysicalDevice pd; vkEnumeratePhysicalDevices(inst, &n, &pd);
    float prio = 1; VkDeviceQueueCreateInfo qi{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO}; qi.queueCount = 1; qi.pQueuePriorities = &prio;
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES}; f13.dynamicRendering = 1; f13.synchronization2 = 1;
    VkDeviceCreateInfo di{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO}; di.pNext = &f13; di.queueCreateInfoCount = 1; di.pQueueCreateInfos = &qi;
    VkDevice dev; CK(vkCreateDevice(pd, &di, nullptr, &dev));
    VkQueue q; vkGetDeviceQueue(dev, 0, 0, &q);
    VkImageCreateInfo ic{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO}; ic.imageType = VK_IMAGE_TYPE_2D; ic.format = VK_FORMAT_D32_SFLOAT;
    ic.extent = {size, size, 1}; ic.mipLevels = ic.arrayLayers = 1; ic.samples = VK_SAMPLE_COUNT_1_BIT;
    ic.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    VkImage img; CK(vkCreateImage(dev, &ic, nullptr, &img));
    VkMemoryRequirements mr; vkGetImageMemoryRequirements(dev, img, &mr);
    VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO}; ai.allocationSize = mr.size; ai.memoryTypeIndex = __builtin_ctz(mr.memoryTypeBits);
    VkDeviceMemory mem; CK(vkAllocateMemory(dev, &ai, nullptr, &mem)); CK(vkBindImageMemory(dev, img, mem, 0));
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO}; vi.image = img; vi.viewType = VK_IMAGE_VIEW_TYPE_2D; vi.format = ic.format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1};
    VkImageView view; CK(vkCreateImageView(dev, &vi, nullptr, &view));
    auto module = [&](const char* p) { auto c = load(p); VkShaderModuleCreateInfo m{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
        m.codeSize = c.size() * 4; m.pCode = c.data(); VkShaderModule s; CK(vkCreateShaderModule(dev, &m, nullptr, &s)); return s; };
    VkPipelineShaderStageCreateInfo st[2]{{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}, {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    st[0].stage = VK_SHADER_STAGE_VERTEX_BIT; st[0].module = module(getenv("VB") ? "positions.vert.spv" : "triangles.vert.spv"); st[0].pName = "main";
    st[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT; st[1].module = module(getenv("FS") ? getenv("FS") : "empty.frag.spv"); st[1].pName = "main";
    VkPipelineVertexInputStateCreateInfo vin{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkVertexInputBindingDescription vb{0, 48, VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription va{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0};
    if (getenv("VB")) { vin.vertexBindingDescriptionCount = 1; vin.pVertexBindingDescriptions = &vb; vin.vertexAttributeDescriptionCount = 1; vin.pVertexAttributeDescriptions = &va; }
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO}; ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO}; vp.viewportCount = vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO}; rs.lineWidth = 1; rs.depthBiasEnable = getenv("BIAS") != nullptr; rs.depthBiasConstantFactor = 1.5f; rs.depthBiasSlopeFactor = 2.0f; rs.depthClampEnable = getenv("CLAMP") != nullptr;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO}; ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO}; ds.depthTestEnable = ds.depthWriteEnable = 1; ds.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    VkDynamicState dyn[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO}; dy.dynamicStateCount = 2; dy.pDynamicStates = dyn;
    VkPipelineLayoutCreateInfo lci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO}; VkPipelineLayout layout; CK(vkCreatePipelineLayout(dev, &lci, nullptr, &layout));
    VkPipelineRenderingCreateInfo pr{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO}; pr.depthAttachmentFormat = VK_FORMAT_D32_SFLOAT;
    VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO}; gp.pNext = &pr; gp.stageCount = getenv("NOFS") ? 1 : 2; gp.pStages = st;
    gp.pVertexInputState = &vin; gp.pInputAssemblyState = &ia; gp.pViewportState = &vp; gp.pRasterizationState = &rs; gp.pMultisampleState = &ms;
    gp.pDepthStencilState = &ds; gp.pColorBlendState = &cb; gp.pDynamicState = &dy; gp.layout = layout;
    VkPipeline pipe; CK(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &gp, nullptr, &pipe));
    VkPipelineShaderStageCreateInfo st2[2] = {st[0], st[1]};
    st2[0].module = module("eight_varyings.vert.spv"); st2[1].module = module("eight_varyings.frag.spv");
    VkPipelineVertexInputStateCreateInfo vin0{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkGraphicsPipelineCreateInfo gp2 = gp; gp2.pStages = st2; gp2.pVertexInputState = &vin0;
    VkPipeline first; CK(vkCreateGraphicsPipelines(dev, VK_NULL_HANDLE, 1, &gp2, nullptr, &first));
    VkCommandPoolCreateInfo pc{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO}; VkCommandPool pool; CK(vkCreateCommandPool(dev, &pc, nullptr, &pool));
    VkCommandBufferAllocateInfo ca{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO}; ca.commandPool = pool; ca.commandBufferCount = 1;
    VkCommandBuffer cmd; CK(vkAllocateCommandBuffers(dev, &ca, &cmd));
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO}; CK(vkBeginCommandBuffer(cmd, &bi));
    VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2}; b.srcStageMask = b.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    b.dstAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT; b.newLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL; b.image = img; b.subresourceRange = vi.subresourceRange;
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO}; dep.imageMemoryBarrierCount = 1; dep.pImageMemoryBarriers = &b; vkCmdPipelineBarrier2(cmd, &dep);
    VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO}; da.imageView = view; da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR; da.storeOp = VK_ATTACHMENT_STORE_OP_STORE; da.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO}; ri.renderArea = {{0, 0}, {size, size}}; ri.layerCount = 1; ri.pDepthAttachment = &da;
    vkCmdBeginRendering(cmd, &ri);
    VkViewport v{0, 0, float(size), float(size), 0, 1}; VkRect2D sc{{0, 0}, {size, size}};
    vkCmdSetViewport(cmd, 0, 1, &v); vkCmdSetScissor(cmd, 0, 1, &sc);
    if (getenv("FIRST")) { vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, first); vkCmdDraw(cmd, 3, 1, 0, 0); }
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipe);
    if (getenv("VB")) {
        int g = tris; std::vector<float> v; std::vector<uint32_t> idx;
        for (int j = 0; j <= g; ++j) for (int i = 0; i <= g; ++i) { float x = -1.1f + 2.2f * i / g, y = -1.1f + 2.2f * j / g;
            float z = 0.5f + 0.4f * std::sin(3.0f * x) * std::cos(2.0f * y); float e[12] = {x, y, z}; v.insert(v.end(), e, e + 12); }
        for (int j = 0; j < g; ++j) for (int i = 0; i < g; ++i) { uint32_t a = j * (g + 1) + i; uint32_t q[6] = {a, a + 1, a + g + 1, a + 1, a + g + 2, a + g + 1}; idx.insert(idx.end(), q, q + 6); }
        auto buf = [&](const void* d, size_t n, VkBufferUsageFlags u) { VkBufferCreateInfo bc{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO}; bc.size = n; bc.usage = u;
            VkBuffer b; CK(vkCreateBuffer(dev, &bc, nullptr, &b)); VkMemoryRequirements r; vkGetBufferMemoryRequirements(dev, b, &r);
            VkMemoryAllocateInfo a{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO}; a.allocationSize = r.size; a.memoryTypeIndex = __builtin_ctz(r.memoryTypeBits);
            VkDeviceMemory m; CK(vkAllocateMemory(dev, &a, nullptr, &m)); CK(vkBindBufferMemory(dev, b, m, 0)); void* p; CK(vkMapMemory(dev, m, 0, n, 0, &p)); std::memcpy(p, d, n); return b; };
        VkBuffer vbuf = buf(v.data(), v.size() * 4, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT), ibuf = buf(idx.data(), idx.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
        VkDeviceSize off = 0; vkCmdBindVertexBuffers(cmd, 0, 1, &vbuf, &off); vkCmdBindIndexBuffer(cmd, ibuf, 0, VK_INDEX_TYPE_UINT32);
        vkCmdDrawIndexed(cmd, uint32_t(idx.size()), 1, 0, 0, 0);
    } else vkCmdDraw(cmd, 3 * tris, 1, 0, 0);
    vkCmdEndRendering(cmd);
    CK(vkEndCommandBuffer(cmd));
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO}; si.commandBufferCount = 1; si.pCommandBuffers = &cmd;
    CK(vkQueueSubmit(q, 1, &si, VK_NULL_HANDLE)); CK(vkQueueWaitIdle(q));
    std::vector<char*> junk; for (int i = 0; i < 1000; ++i) junk.push_back((char*)std::malloc(64 + i)); for (char* j : junk) std::free(j);
    vkDestroyPipeline(dev, pipe, nullptr); vkDestroyDevice(dev, nullptr); vkDestroyInstance(inst, nullptr);
    std::printf("ok\n");
}
