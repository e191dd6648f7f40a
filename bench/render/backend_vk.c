/* backend_vk.c - the Vulkan backend: headless, plain C, one graphics queue.
 *
 * Why it looks like this:
 * - One render pass (RGBA8 colour and D32 depth, both cleared) serves every
 *   target, with a framebuffer per target. Render passes exist on every
 *   Vulkan version and driver, so there is a single path (no dynamic
 *   rendering) and every pipeline is compatible with every target.
 * - One layout convention: every colour image (textures and the targets' own
 *   images) rests in SHADER_READ_ONLY_OPTIMAL between operations; transfers
 *   and the render pass move it away and back. The render pass's external
 *   dependencies order each pass after earlier sampling, transfers and passes,
 *   and later sampling and transfers after it, so a texture rendered into can
 *   be sampled (or mipmapped) later in the same frame.
 * - Uploads and readbacks use their own command buffer, submitted and waited
 *   at once; render.c refuses them inside a frame (on every backend), where
 *   their order against the frame's recorded commands would differ from GL's.
 *   Mipmap generation inside a frame is recorded into the frame (dynamic cube
 *   maps).
 * - Calls arrive checked by render.c (call order, handles, ranges, bindings,
 *   uniform sizes: render_impl.h); programs arrive compiled to SPIR-V there.
 * - Per draw, the uniforms are copied into a host-visible ring and a fresh
 *   descriptor set is written, from pools reset at every frame_begin.
 * - Objects live in small growable pools indexed by handle id (0 invalid).
 * - RGB8 textures are R8G8B8A8_UNORM images too: their sampling view
 *   swizzles alpha to ONE and reads force alpha 255, so they look like RGB
 *   everywhere; render-target views keep the identity swizzle (attachments
 *   require it).
 */
#include "bench/render/render_impl.h"

#include <vulkan/vulkan.h>

#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define RING_BYTES (4u << 20)
#define MAX_IN_FLIGHT 64 /* pipelined frames submitted before a wait */
#define SETS_PER_POOL 1024u
#define COLOR_FORMAT VK_FORMAT_R8G8B8A8_UNORM
#define DEPTH_FORMAT VK_FORMAT_D32_SFLOAT
/* Timestamps: the frame's begin and end, then each pass's. */
#define QUERY_COUNT (2 + 2 * TB_MAX_PASSES)
#define SHADER_READ VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL
#define TRANSFER_SRC VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL
#define TRANSFER_DST VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL
#define MAX_DEVICES 16 /* physical devices looked at */
/* SwiftShader, Google's CPU Vulkan, as Debian's chromium ships it: texbench
 * lists it beside the system's drivers (tb_vk_icds_add). */
#ifndef TB_SWIFTSHADER_ICD
#define TB_SWIFTSHADER_ICD "/usr/lib/chromium/vk_swiftshader_icd.json"
#endif

typedef struct {
	VkBuffer buf;
	VkDeviceMemory mem;
	void *map;
	VkDeviceSize size;
} vk_buf;

/* A sampling view of some of a texture's levels (a binding's level range). */
typedef struct {
	int base, count;
	VkImageView view;
} vk_range_view;

/* Every pooled type starts with `used`. */
typedef struct {
	bool used;
	VkImage image;
	VkDeviceMemory mem;
	VkImageView view; /* all levels and layers, 2D or cube; RGB8: alpha ONE */
	vk_range_view *ranges; /* views of level ranges draws asked for, made on first use */
	int nranges;
	int w, h, levels, layers;
	bool rgb; /* TB_FORMAT_RGB8: alpha samples and reads as 1 */
} vk_tex;

typedef struct {
	bool used;
	VkSampler smp;
} vk_smp;

typedef struct {
	bool used;
	vk_buf b;
} vk_bufobj;

typedef struct {
	bool used;
	VkPipeline pipe;
} vk_prog;

typedef struct {
	bool used;
	int w, h, face, level;
	uint32_t tex; /* 0: the colour image is `own` */
	vk_tex own;
	VkImage depth;
	VkDeviceMemory depth_mem;
	VkImageView color_view, depth_view;
	VkFramebuffer fb;
} vk_target;

typedef struct {
	char *v; /* v[0] unused; slot i holds the object with id i */
	uint32_t n;
	size_t size;
	const char *what;
} pool;

typedef struct {
	VkInstance inst;
	VkPhysicalDevice phys;
	VkDevice dev;
	VkQueue queue;
	uint32_t qfam, timestamp_bits;
	VkPhysicalDeviceProperties props;
	VkPhysicalDeviceMemoryProperties mem;
	bool anisotropy, custom_border;
	VkCommandPool cmd_pool;
	VkCommandBuffer frame_cb, once_cb;
	VkCommandBuffer main_cb; /* the frame's when each frame is waited for */
	/* Pipelined (dev->pipelined): each frame in flight has its own command
	 * buffer; they share the ring and the descriptor pools, which are
	 * reset only when none is in flight. */
	VkCommandBuffer flight_cbs[MAX_IN_FLIGHT];
	uint32_t nflight_cbs, in_flight;
	VkDeviceSize frame_ring; /* ring bytes the last frame used */
	VkFence fence;
	VkQueryPool queries; /* 2 for the frame, then 2 per pass; or none */
	int passes;          /* passes begun in the current frame */
	VkRenderPass pass;
	VkDescriptorSetLayout set_layout;
	VkPipelineLayout pipe_layout;
	VkDescriptorPool *pools;
	uint32_t npools, cur_pool;
	vk_buf ring, staging;
	VkDeviceSize ring_used;
	vk_tex dummy; /* 1x1, bound to unused texture slots */
	VkSampler default_smp;
	bool in_frame; /* mipmap generation is recorded into the frame */
	pool textures, samplers, buffers, programs, targets;
	VkDebugUtilsMessengerEXT messenger; /* with tb_device_opts.debug: the validation layer's messages */
} vk_state;

/* --- helpers -------------------------------------------------------------- */

static const char *res_name(VkResult r)
{
	switch (r) {
#define R(x) \
	case x: \
		return #x;
		R(VK_NOT_READY) R(VK_TIMEOUT) R(VK_INCOMPLETE) R(VK_ERROR_OUT_OF_HOST_MEMORY)
		R(VK_ERROR_OUT_OF_DEVICE_MEMORY) R(VK_ERROR_INITIALIZATION_FAILED) R(VK_ERROR_DEVICE_LOST)
		R(VK_ERROR_MEMORY_MAP_FAILED) R(VK_ERROR_LAYER_NOT_PRESENT) R(VK_ERROR_EXTENSION_NOT_PRESENT)
		R(VK_ERROR_FEATURE_NOT_PRESENT) R(VK_ERROR_INCOMPATIBLE_DRIVER) R(VK_ERROR_TOO_MANY_OBJECTS)
		R(VK_ERROR_FORMAT_NOT_SUPPORTED) R(VK_ERROR_FRAGMENTED_POOL) R(VK_ERROR_OUT_OF_POOL_MEMORY)
		R(VK_ERROR_UNKNOWN)
#undef R
	default:
		return "VkResult";
	}
}

/* True on VK_SUCCESS; else records "<what>: <VkResult name> (<number>)". */
static bool ok(tb_device *dev, VkResult r, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static bool ok(tb_device *dev, VkResult r, const char *fmt, ...)
{
	if (r == VK_SUCCESS)
		return true;
	char what[256];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(what, sizeof what, fmt, ap);
	va_end(ap);
	return tb__device_fail(dev, "%s: %s (%d)", what, res_name(r), (int)r);
}

static void *slot_find(pool *p, uint32_t id)
{
	char *s = id && id < p->n ? p->v + id * p->size : NULL;
	return s && *(bool *)s ? s : NULL;
}

static void *slot_get(tb_device *dev, pool *p, uint32_t id)
{
	void *s = slot_find(p, id);
	if (!s)
		tb__device_fail(dev, "internal error: Vulkan %s %u does not exist", p->what, id);
	return s;
}

static void *slot_new(tb_device *dev, pool *p, uint32_t *id)
{
	uint32_t i = 1;
	while (i < p->n && *(bool *)(p->v + i * p->size))
		i++;
	if (i >= p->n) {
		uint32_t m = p->n ? p->n * 2 : 16;
		char *v = realloc(p->v, m * p->size);
		if (!v) {
			tb__device_fail(dev, "%s: out of memory for %u handles", p->what, m);
			return NULL;
		}
		memset(v + p->n * p->size, 0, (m - p->n) * p->size);
		p->v = v;
		p->n = m;
	}
	char *s = p->v + i * p->size;
	memset(s, 0, p->size);
	*(bool *)s = true;
	*id = i;
	return s;
}

static bool alloc_mem(tb_device *dev, VkMemoryRequirements req, VkMemoryPropertyFlags want, VkDeviceMemory *mem,
		      const char *what)
{
	vk_state *v = dev->impl;
	for (uint32_t i = 0; i < v->mem.memoryTypeCount; i++)
		if ((req.memoryTypeBits & (1u << i)) && (v->mem.memoryTypes[i].propertyFlags & want) == want) {
			VkMemoryAllocateInfo ai = { VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, NULL, req.size, i };
			return ok(dev, vkAllocateMemory(v->dev, &ai, NULL, mem), "vkAllocateMemory for %s (%llu bytes)",
				  what, (unsigned long long)req.size);
		}
	return tb__device_fail(dev, "%s: no memory type with flags 0x%x among types 0x%x", what, (unsigned)want,
			       req.memoryTypeBits);
}

/* A host-visible, coherent, mapped buffer; on failure the caller frees it. */
static bool buf_new(tb_device *dev, VkDeviceSize size, VkBufferUsageFlags usage, vk_buf *b, const char *what)
{
	vk_state *v = dev->impl;
	VkBufferCreateInfo ci = { .sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO, .size = size, .usage = usage };
	VkMemoryRequirements req;
	if (!ok(dev, vkCreateBuffer(v->dev, &ci, NULL, &b->buf), "vkCreateBuffer for %s", what))
		return false;
	vkGetBufferMemoryRequirements(v->dev, b->buf, &req);
	if (!alloc_mem(dev, req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, &b->mem,
		       what) ||
	    !ok(dev, vkBindBufferMemory(v->dev, b->buf, b->mem, 0), "vkBindBufferMemory for %s", what) ||
	    !ok(dev, vkMapMemory(v->dev, b->mem, 0, VK_WHOLE_SIZE, 0, &b->map), "vkMapMemory for %s", what))
		return false;
	b->size = size;
	return true;
}

static void buf_free(vk_state *v, vk_buf *b)
{
	vkDestroyBuffer(v->dev, b->buf, NULL);
	vkFreeMemory(v->dev, b->mem, NULL);
	*b = (vk_buf){ 0 };
}

static bool image_new(tb_device *dev, const VkImageCreateInfo *ci, VkImage *img, VkDeviceMemory *mem, const char *what)
{
	vk_state *v = dev->impl;
	VkMemoryRequirements req;
	if (!ok(dev, vkCreateImage(v->dev, ci, NULL, img), "vkCreateImage for %s (%ux%u)", what, ci->extent.width,
		ci->extent.height))
		return false;
	vkGetImageMemoryRequirements(v->dev, *img, &req);
	return alloc_mem(dev, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, mem, what) &&
	       ok(dev, vkBindImageMemory(v->dev, *img, *mem, 0), "vkBindImageMemory for %s", what);
}

/* alpha_one: swizzle alpha to ONE (sampling views of RGB8 textures only). */
static bool view_new(tb_device *dev, VkImage img, VkImageViewType type, VkFormat format, VkImageSubresourceRange range,
		     bool alpha_one, VkImageView *view, const char *what)
{
	vk_state *v = dev->impl;
	VkImageViewCreateInfo ci = { .sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO, .image = img, .viewType = type,
				     .format = format, .subresourceRange = range };
	if (alpha_one)
		ci.components.a = VK_COMPONENT_SWIZZLE_ONE;
	return ok(dev, vkCreateImageView(v->dev, &ci, NULL, view), "vkCreateImageView for %s", what);
}

static VkImageSubresourceRange color_range(int level, int levels, int layer, int layers)
{
	return (VkImageSubresourceRange){ VK_IMAGE_ASPECT_COLOR_BIT, (uint32_t)level, (uint32_t)levels,
					  (uint32_t)layer, (uint32_t)layers };
}

/* The accesses and stages a layout stands for. SHADER_READ as a source also
 * covers the colour writes of a render pass that ended in it. */
static void layout_scope(VkImageLayout l, bool src, VkAccessFlags *access, VkPipelineStageFlags *stage)
{
	switch (l) {
	case TRANSFER_SRC:
		*access = src ? 0 : VK_ACCESS_TRANSFER_READ_BIT;
		*stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
		break;
	case TRANSFER_DST:
		*access = VK_ACCESS_TRANSFER_WRITE_BIT;
		*stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
		break;
	case SHADER_READ:
		*access = src ? VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT : VK_ACCESS_SHADER_READ_BIT;
		*stage = VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT |
			 (src ? VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT : 0);
		break;
	default:
		*access = 0;
		*stage = VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT;
	}
}

static void barrier(VkCommandBuffer cb, VkImage img, VkImageSubresourceRange range, VkImageLayout from, VkImageLayout to)
{
	VkImageMemoryBarrier b = { .sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER, .oldLayout = from,
				   .newLayout = to, .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
				   .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .image = img,
				   .subresourceRange = range };
	VkPipelineStageFlags src, dst;
	layout_scope(from, true, &b.srcAccessMask, &src);
	layout_scope(to, false, &b.dstAccessMask, &dst);
	vkCmdPipelineBarrier(cb, src, dst, 0, 0, NULL, 0, NULL, 1, &b);
}

static VkCommandBuffer once_begin(tb_device *dev, const char *what)
{
	vk_state *v = dev->impl;
	VkCommandBufferBeginInfo bi = { .sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
					.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT };
	return ok(dev, vkBeginCommandBuffer(v->once_cb, &bi), "vkBeginCommandBuffer for %s", what) ? v->once_cb
												  : VK_NULL_HANDLE;
}

static bool submit_wait(tb_device *dev, VkCommandBuffer cb, const char *what)
{
	vk_state *v = dev->impl;
	VkSubmitInfo si = { .sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .commandBufferCount = 1, .pCommandBuffers = &cb };
	return ok(dev, vkEndCommandBuffer(cb), "vkEndCommandBuffer for %s", what) &&
	       ok(dev, vkQueueSubmit(v->queue, 1, &si, v->fence), "vkQueueSubmit for %s", what) &&
	       ok(dev, vkWaitForFences(v->dev, 1, &v->fence, VK_TRUE, UINT64_MAX), "vkWaitForFences for %s", what) &&
	       ok(dev, vkResetFences(v->dev, 1, &v->fence), "vkResetFences for %s", what);
}

static bool staging_fit(tb_device *dev, VkDeviceSize size)
{
	vk_state *v = dev->impl;
	if (v->staging.size >= size)
		return true;
	buf_free(v, &v->staging);
	if (buf_new(dev, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, &v->staging,
		    "staging buffer"))
		return true;
	buf_free(v, &v->staging);
	return false;
}

/* --- textures ------------------------------------------------------------- */

static void tex_free(vk_state *v, vk_tex *t)
{
	for (int i = 0; i < t->nranges; i++)
		vkDestroyImageView(v->dev, t->ranges[i].view, NULL);
	free(t->ranges);
	t->ranges = NULL;
	t->nranges = 0;
	vkDestroyImageView(v->dev, t->view, NULL);
	vkDestroyImage(v->dev, t->image, NULL);
	vkFreeMemory(v->dev, t->mem, NULL);
	t->view = VK_NULL_HANDLE;
	t->image = VK_NULL_HANDLE;
	t->mem = VK_NULL_HANDLE;
}

/* An RGBA8 image, cleared to zero and left in SHADER_READ (the convention);
 * rgb: an RGB8 texture (see the top of the file). */
static bool tex_init(tb_device *dev, vk_tex *t, int w, int h, int levels, bool cube, bool rgb, const char *what)
{
	*t = (vk_tex){ t->used, .w = w, .h = h, .levels = levels, .layers = cube ? 6 : 1, .rgb = rgb };
	VkImageCreateInfo ci = { .sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO,
				 .flags = cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0,
				 .imageType = VK_IMAGE_TYPE_2D, .format = COLOR_FORMAT,
				 .extent = { (uint32_t)w, (uint32_t)h, 1 }, .mipLevels = (uint32_t)levels,
				 .arrayLayers = (uint32_t)t->layers, .samples = VK_SAMPLE_COUNT_1_BIT,
				 .tiling = VK_IMAGE_TILING_OPTIMAL,
				 .usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
					  VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,
				 .initialLayout = VK_IMAGE_LAYOUT_UNDEFINED };
	VkImageSubresourceRange all = color_range(0, levels, 0, t->layers);
	if (!image_new(dev, &ci, &t->image, &t->mem, what) ||
	    !view_new(dev, t->image, cube ? VK_IMAGE_VIEW_TYPE_CUBE : VK_IMAGE_VIEW_TYPE_2D, COLOR_FORMAT, all, rgb,
		      &t->view, what))
		return false;
	VkCommandBuffer cb = once_begin(dev, what);
	if (!cb)
		return false;
	barrier(cb, t->image, all, VK_IMAGE_LAYOUT_UNDEFINED, TRANSFER_DST);
	vkCmdClearColorImage(cb, t->image, TRANSFER_DST, &(VkClearColorValue){ .float32 = { 0 } }, 1, &all);
	barrier(cb, t->image, all, TRANSFER_DST, SHADER_READ);
	return submit_wait(dev, cb, what);
}

/* The sampling view of levels base..base+count-1 of t: the texture's own
 * view for all of them, else one made the first time a draw asks. */
static bool tex_range_view(tb_device *dev, vk_tex *t, int base, int count, VkImageView *out)
{
	if (base == 0 && count == t->levels) {
		*out = t->view;
		return true;
	}
	for (int i = 0; i < t->nranges; i++)
		if (t->ranges[i].base == base && t->ranges[i].count == count) {
			*out = t->ranges[i].view;
			return true;
		}
	vk_range_view *r = realloc(t->ranges, (size_t)(t->nranges + 1) * sizeof *r);
	if (!r)
		return tb__device_fail(dev, "draw: out of memory for a view of levels %d..%d", base, base + count - 1);
	t->ranges = r;
	r = &t->ranges[t->nranges];
	char what[64];
	snprintf(what, sizeof what, "levels %d..%d of a texture", base, base + count - 1);
	if (!view_new(dev, t->image, t->layers == 6 ? VK_IMAGE_VIEW_TYPE_CUBE : VK_IMAGE_VIEW_TYPE_2D, COLOR_FORMAT,
		      color_range(base, count, 0, t->layers), t->rgb, &r->view, what))
		return false;
	r->base = base;
	r->count = count;
	t->nranges++;
	*out = r->view;
	return true;
}

static void vk_texture_destroy(tb_device *dev, uint32_t id)
{
	vk_state *v = dev->impl;
	vk_tex *t = slot_find(&v->textures, id);
	if (t) {
		tex_free(v, t);
		t->used = false;
	}
}

static uint32_t vk_texture_create(tb_device *dev, const tb_texture_desc *d)
{
	vk_state *v = dev->impl;
	char what[160];
	uint32_t id = 0;
	snprintf(what, sizeof what, "texture '%s'", d->label ? d->label : "");
	vk_tex *t = slot_new(dev, &v->textures, &id);
	if (t && !tex_init(dev, t, d->width, d->height, d->levels, d->type == TB_TEXTURE_CUBE,
			   d->format == TB_FORMAT_RGB8, what)) {
		vk_texture_destroy(dev, id);
		return 0;
	}
	return id;
}

static bool vk_texture_upload(tb_device *dev, uint32_t id, int face, int level, const uint8_t *rgba)
{
	vk_state *v = dev->impl;
	vk_tex *t = slot_get(dev, &v->textures, id);
	if (!t)
		return false;
	uint32_t w = (uint32_t)tb_level_size(t->w, level), h = (uint32_t)tb_level_size(t->h, level);
	if (!staging_fit(dev, (VkDeviceSize)w * h * 4))
		return false;
	memcpy(v->staging.map, rgba, (size_t)w * h * 4);
	VkCommandBuffer cb = once_begin(dev, "texture upload");
	if (!cb)
		return false;
	VkImageSubresourceRange r = color_range(level, 1, face, 1);
	VkBufferImageCopy c = { .imageSubresource = { VK_IMAGE_ASPECT_COLOR_BIT, (uint32_t)level, (uint32_t)face, 1 },
				.imageExtent = { w, h, 1 } };
	barrier(cb, t->image, r, SHADER_READ, TRANSFER_DST);
	vkCmdCopyBufferToImage(cb, v->staging.buf, t->image, TRANSFER_DST, 1, &c);
	barrier(cb, t->image, r, TRANSFER_DST, SHADER_READ);
	return submit_wait(dev, cb, "texture upload");
}

static bool image_read(tb_device *dev, VkImage img, int face, int level, int w, int h, uint8_t *rgba, const char *what)
{
	vk_state *v = dev->impl;
	size_t bytes = (size_t)w * (size_t)h * 4;
	if (!staging_fit(dev, bytes))
		return false;
	VkCommandBuffer cb = once_begin(dev, what);
	if (!cb)
		return false;
	VkImageSubresourceRange r = color_range(level, 1, face, 1);
	VkBufferImageCopy c = { .imageSubresource = { VK_IMAGE_ASPECT_COLOR_BIT, (uint32_t)level, (uint32_t)face, 1 },
				.imageExtent = { (uint32_t)w, (uint32_t)h, 1 } };
	VkMemoryBarrier host = { VK_STRUCTURE_TYPE_MEMORY_BARRIER, NULL, VK_ACCESS_TRANSFER_WRITE_BIT,
				 VK_ACCESS_HOST_READ_BIT };
	barrier(cb, img, r, SHADER_READ, TRANSFER_SRC);
	vkCmdCopyImageToBuffer(cb, img, TRANSFER_SRC, v->staging.buf, 1, &c);
	barrier(cb, img, r, TRANSFER_SRC, SHADER_READ);
	vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &host, 0, NULL, 0,
			     NULL);
	if (!submit_wait(dev, cb, what))
		return false;
	memcpy(rgba, v->staging.map, bytes);
	return true;
}

/* RGB8 images hold whatever alpha was uploaded or rendered: reads show 1. */
static void force_alpha(uint8_t *rgba, size_t pixels)
{
	for (size_t i = 0; i < pixels; i++)
		rgba[4 * i + 3] = 255;
}

static bool vk_texture_read(tb_device *dev, uint32_t id, int face, int level, uint8_t *rgba)
{
	vk_state *v = dev->impl;
	vk_tex *t = slot_get(dev, &v->textures, id);
	int w = t ? tb_level_size(t->w, level) : 0, h = t ? tb_level_size(t->h, level) : 0;
	if (!t || !image_read(dev, t->image, face, level, w, h, rgba, "texture read"))
		return false;
	if (t->rgb)
		force_alpha(rgba, (size_t)w * (size_t)h);
	return true;
}

/* A linear blit chain, level by level; inside a frame it is recorded there. */
static bool vk_texture_generate_mipmaps(tb_device *dev, uint32_t id)
{
	vk_state *v = dev->impl;
	vk_tex *t = slot_get(dev, &v->textures, id);
	VkFormatProperties fp;
	VkFormatFeatureFlags need = VK_FORMAT_FEATURE_BLIT_SRC_BIT | VK_FORMAT_FEATURE_BLIT_DST_BIT |
				    VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
	if (!t)
		return false;
	vkGetPhysicalDeviceFormatProperties(v->phys, COLOR_FORMAT, &fp);
	if ((fp.optimalTilingFeatures & need) != need)
		return tb__device_unsupported(dev, "generate mipmaps: R8G8B8A8_UNORM lacks linear blits here (features 0x%x)",
				       (unsigned)fp.optimalTilingFeatures);
	VkCommandBuffer cb = v->in_frame ? v->frame_cb : once_begin(dev, "generate mipmaps");
	if (!cb)
		return false;
	uint32_t layers = (uint32_t)t->layers;
	barrier(cb, t->image, color_range(0, 1, 0, t->layers), SHADER_READ, TRANSFER_SRC);
	for (int i = 1; i < t->levels; i++) {
		VkImageSubresourceRange r = color_range(i, 1, 0, t->layers);
		VkImageBlit b = {
			.srcSubresource = { VK_IMAGE_ASPECT_COLOR_BIT, (uint32_t)i - 1, 0, layers },
			.srcOffsets = { { 0, 0, 0 }, { tb_level_size(t->w, i - 1), tb_level_size(t->h, i - 1), 1 } },
			.dstSubresource = { VK_IMAGE_ASPECT_COLOR_BIT, (uint32_t)i, 0, layers },
			.dstOffsets = { { 0, 0, 0 }, { tb_level_size(t->w, i), tb_level_size(t->h, i), 1 } },
		};
		barrier(cb, t->image, r, SHADER_READ, TRANSFER_DST);
		vkCmdBlitImage(cb, t->image, TRANSFER_SRC, t->image, TRANSFER_DST, 1, &b, VK_FILTER_LINEAR);
		barrier(cb, t->image, r, TRANSFER_DST, TRANSFER_SRC);
	}
	barrier(cb, t->image, color_range(0, t->levels, 0, t->layers), TRANSFER_SRC, SHADER_READ);
	return v->in_frame || submit_wait(dev, cb, "generate mipmaps");
}

/* --- samplers and buffers ------------------------------------------------- */

static VkSamplerAddressMode wrap_mode(tb_wrap w)
{
	switch (w) {
	case TB_WRAP_CLAMP_TO_EDGE:
		return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
	case TB_WRAP_CLAMP_TO_BORDER:
		return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
	case TB_WRAP_MIRRORED_REPEAT:
		return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
	default:
		return VK_SAMPLER_ADDRESS_MODE_REPEAT;
	}
}

static bool is_color(const float *c, float r, float g, float b, float a)
{
	return c[0] == r && c[1] == g && c[2] == b && c[3] == a;
}

static bool sampler_make(tb_device *dev, const tb_sampler_desc *d, VkSampler *out)
{
	vk_state *v = dev->impl;
	const float *c = d->border_color;
	float bias_max = v->props.limits.maxSamplerLodBias;
	VkSamplerCustomBorderColorCreateInfoEXT custom = {
		.sType = VK_STRUCTURE_TYPE_SAMPLER_CUSTOM_BORDER_COLOR_CREATE_INFO_EXT,
		.customBorderColor.float32 = { c[0], c[1], c[2], c[3] }, .format = COLOR_FORMAT,
	};
	VkSamplerCreateInfo ci = {
		.sType = VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO,
		.magFilter = d->mag_filter == TB_FILTER_NEAREST ? VK_FILTER_NEAREST : VK_FILTER_LINEAR,
		.minFilter = d->min_filter == TB_FILTER_NEAREST ? VK_FILTER_NEAREST : VK_FILTER_LINEAR,
		.mipmapMode = d->mip_filter == TB_MIP_LINEAR ? VK_SAMPLER_MIPMAP_MODE_LINEAR
							     : VK_SAMPLER_MIPMAP_MODE_NEAREST,
		.addressModeU = wrap_mode(d->wrap_s), .addressModeV = wrap_mode(d->wrap_t),
		.addressModeW = wrap_mode(d->wrap_r),
		.mipLodBias = d->lod_bias > bias_max ? bias_max : d->lod_bias < -bias_max ? -bias_max : d->lod_bias,
		.anisotropyEnable = v->anisotropy && d->max_anisotropy > 1, .maxAnisotropy = d->max_anisotropy,
		.minLod = d->min_lod, .maxLod = d->max_lod, .borderColor = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK,
	};
	if (d->mip_filter == TB_MIP_NONE) {
		/* No mipmapping, the spec's way: nearest mip mode with maxLod 0.25.
		 * Clamping keeps lambda's sign, so the mag/min choice stays GL's. */
		ci.minLod = d->min_lod < 0.25f ? d->min_lod : 0.25f;
		ci.maxLod = d->max_lod < 0.25f ? d->max_lod : 0.25f;
	}
	if (ci.maxLod < ci.minLod)
		ci.maxLod = ci.minLod;
	if (ci.addressModeU == VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER ||
	    ci.addressModeV == VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER ||
	    ci.addressModeW == VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER) {
		if (is_color(c, 0, 0, 0, 1))
			ci.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK;
		else if (is_color(c, 1, 1, 1, 1))
			ci.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
		else if (!is_color(c, 0, 0, 0, 0)) {
			if (!v->custom_border)
				return tb__device_unsupported(dev,
						       "sampler: border colour (%g, %g, %g, %g) needs "
						       "VK_EXT_custom_border_color, which this device lacks",
						       c[0], c[1], c[2], c[3]);
			ci.borderColor = VK_BORDER_COLOR_FLOAT_CUSTOM_EXT;
			ci.pNext = &custom;
		}
	}
	return ok(dev, vkCreateSampler(v->dev, &ci, NULL, out), "vkCreateSampler");
}

static void vk_sampler_destroy(tb_device *dev, uint32_t id)
{
	vk_state *v = dev->impl;
	vk_smp *s = slot_find(&v->samplers, id);
	if (s) {
		vkDestroySampler(v->dev, s->smp, NULL);
		s->used = false;
	}
}

static uint32_t vk_sampler_create(tb_device *dev, const tb_sampler_desc *d)
{
	vk_state *v = dev->impl;
	uint32_t id = 0;
	vk_smp *s = slot_new(dev, &v->samplers, &id);
	if (s && !sampler_make(dev, d, &s->smp)) {
		s->used = false;
		return 0;
	}
	return id;
}

static void vk_buffer_destroy(tb_device *dev, uint32_t id)
{
	vk_state *v = dev->impl;
	vk_bufobj *b = slot_find(&v->buffers, id);
	if (b) {
		buf_free(v, &b->b);
		b->used = false;
	}
}

static uint32_t vk_buffer_create(tb_device *dev, const tb_buffer_desc *d)
{
	vk_state *v = dev->impl;
	char what[160];
	uint32_t id = 0;
	vk_bufobj *b = slot_new(dev, &v->buffers, &id);
	snprintf(what, sizeof what, "buffer '%s'", d->label ? d->label : "");
	if (!b)
		return 0;
	if (!buf_new(dev, d->size,
		     d->type == TB_BUFFER_INDEX ? VK_BUFFER_USAGE_INDEX_BUFFER_BIT : VK_BUFFER_USAGE_VERTEX_BUFFER_BIT,
		     &b->b, what)) {
		vk_buffer_destroy(dev, id);
		return 0;
	}
	memcpy(b->b.map, d->data, d->size);
	return id;
}

/* --- programs ------------------------------------------------------------- */

static void vk_program_destroy(tb_device *dev, uint32_t id)
{
	vk_state *v = dev->impl;
	vk_prog *p = slot_find(&v->programs, id);
	if (p) {
		vkDestroyPipeline(v->dev, p->pipe, NULL);
		p->used = false;
	}
}

/* From the SPIR-V render.c compiled (Vulkan flavour, defines included). */
static uint32_t vk_program_create(tb_device *dev, const tb_program_desc *d, const tb__shader_code *code)
{
	vk_state *v = dev->impl;
	const uint32_t *spv[2] = { code->vs_spirv, code->fs_spirv };
	size_t words[2] = { code->vs_words, code->fs_words };
	VkShaderModule mods[2] = { VK_NULL_HANDLE, VK_NULL_HANDLE };
	VkPipelineShaderStageCreateInfo stages[2];
	VkVertexInputAttributeDescription attrs[TB_MAX_ATTRIBS];
	static const VkFormat formats[4] = { VK_FORMAT_R32_SFLOAT, VK_FORMAT_R32G32_SFLOAT, VK_FORMAT_R32G32B32_SFLOAT,
					     VK_FORMAT_R32G32B32A32_SFLOAT };
	uint32_t id = 0, nattr = 0;
	VkPipeline pipe = VK_NULL_HANDLE;
	if (!spv[0] || !spv[1]) {
		tb__device_fail(dev, "program '%s/%s': no SPIR-V (fixed function is GL's only)", d->technique, d->name);
		return 0;
	}
	for (int i = 0; i < 2; i++) {
		VkShaderModuleCreateInfo mi = { .sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO,
						.codeSize = words[i] * sizeof *spv[i], .pCode = spv[i] };
		VkResult r = vkCreateShaderModule(v->dev, &mi, NULL, &mods[i]);
		if (!ok(dev, r, "vkCreateShaderModule for program '%s/%s'", d->technique, d->name))
			goto done;
		stages[i] = (VkPipelineShaderStageCreateInfo){
			.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO,
			.stage = i ? VK_SHADER_STAGE_FRAGMENT_BIT : VK_SHADER_STAGE_VERTEX_BIT, .module = mods[i],
			.pName = "main",
		};
	}
	for (; nattr < TB_MAX_ATTRIBS && d->attribs[nattr].components; nattr++) {
		const tb_vertex_attrib *a = &d->attribs[nattr];
		attrs[nattr] = (VkVertexInputAttributeDescription){ (uint32_t)a->location, 0, formats[a->components - 1],
								    (uint32_t)a->offset };
	}
	VkVertexInputBindingDescription binding = { 0, (uint32_t)d->stride, VK_VERTEX_INPUT_RATE_VERTEX };
	VkPipelineVertexInputStateCreateInfo vi = { .sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO,
						    .vertexBindingDescriptionCount = nattr ? 1 : 0,
						    .pVertexBindingDescriptions = &binding,
						    .vertexAttributeDescriptionCount = nattr,
						    .pVertexAttributeDescriptions = attrs };
	VkPipelineInputAssemblyStateCreateInfo ia = {
		.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO,
		.topology = d->primitive == TB_PRIM_TRIANGLE_STRIP ? VK_PRIMITIVE_TOPOLOGY_TRIANGLE_STRIP
								   : VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST,
	};
	VkPipelineViewportStateCreateInfo vp = { .sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO,
						 .viewportCount = 1, .scissorCount = 1 };
	VkPipelineRasterizationStateCreateInfo rs = { .sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO,
						      .polygonMode = VK_POLYGON_MODE_FILL,
						      .cullMode = d->cull == TB_CULL_BACK    ? VK_CULL_MODE_BACK_BIT
								  : d->cull == TB_CULL_FRONT ? VK_CULL_MODE_FRONT_BIT
											      : VK_CULL_MODE_NONE,
						      /* Vulkan's facing area has the opposite sign to
						       * GL's, and our viewport keeps NDC's y: a triangle
						       * counter-clockwise in NDC is clockwise to Vulkan */
						      .frontFace = VK_FRONT_FACE_CLOCKWISE, .lineWidth = 1 };
	VkPipelineMultisampleStateCreateInfo ms = { .sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO,
						    .rasterizationSamples = VK_SAMPLE_COUNT_1_BIT };
	VkPipelineDepthStencilStateCreateInfo ds = { .sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO,
						     .depthTestEnable = d->depth_test,
						     .depthWriteEnable = d->depth_test,
						     .depthCompareOp = VK_COMPARE_OP_LESS };
	/* As glBlendFunc(SRC_ALPHA, ONE_MINUS_SRC_ALPHA): alpha blends alike. */
	VkPipelineColorBlendAttachmentState att = { .blendEnable = d->blend == TB_BLEND_ALPHA,
						    .srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA,
						    .dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA,
						    .colorBlendOp = VK_BLEND_OP_ADD,
						    .srcAlphaBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA,
						    .dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA,
						    .alphaBlendOp = VK_BLEND_OP_ADD, .colorWriteMask = 0xf };
	VkPipelineColorBlendStateCreateInfo cb = { .sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO,
						   .attachmentCount = 1, .pAttachments = &att };
	VkDynamicState dyn[2] = { VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR };
	VkPipelineDynamicStateCreateInfo dy = { .sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO,
						.dynamicStateCount = 2, .pDynamicStates = dyn };
	VkGraphicsPipelineCreateInfo pi = { .sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, .stageCount = 2,
					    .pStages = stages, .pVertexInputState = &vi, .pInputAssemblyState = &ia,
					    .pViewportState = &vp, .pRasterizationState = &rs,
					    .pMultisampleState = &ms, .pDepthStencilState = &ds,
					    .pColorBlendState = &cb, .pDynamicState = &dy, .layout = v->pipe_layout,
					    .renderPass = v->pass };
	if (!ok(dev, vkCreateGraphicsPipelines(v->dev, VK_NULL_HANDLE, 1, &pi, NULL, &pipe),
		"vkCreateGraphicsPipelines for program '%s/%s'", d->technique, d->name))
		goto done;
	vk_prog *p = slot_new(dev, &v->programs, &id);
	if (p)
		p->pipe = pipe;
	else
		vkDestroyPipeline(v->dev, pipe, NULL);
done:
	for (int i = 0; i < 2; i++)
		vkDestroyShaderModule(v->dev, mods[i], NULL);
	return id;
}

/* --- targets -------------------------------------------------------------- */

static void vk_target_destroy(tb_device *dev, uint32_t id)
{
	vk_state *v = dev->impl;
	vk_target *t = slot_find(&v->targets, id);
	if (!t)
		return;
	vkDestroyFramebuffer(v->dev, t->fb, NULL);
	vkDestroyImageView(v->dev, t->color_view, NULL);
	vkDestroyImageView(v->dev, t->depth_view, NULL);
	vkDestroyImage(v->dev, t->depth, NULL);
	vkFreeMemory(v->dev, t->depth_mem, NULL);
	tex_free(v, &t->own);
	t->used = false;
}

static uint32_t vk_target_create(tb_device *dev, const tb__target_call *d)
{
	vk_state *v = dev->impl;
	vk_tex *tex = NULL;
	uint32_t id = 0;
	if (d->texture && !(tex = slot_get(dev, &v->textures, d->texture)))
		return 0;
	vk_target *t = slot_new(dev, &v->targets, &id);
	if (!t)
		return 0;
	t->tex = d->texture;
	t->face = d->face;
	t->level = d->level;
	t->w = d->width;
	t->h = d->height;
	if (!tex && !tex_init(dev, &t->own, t->w, t->h, 1, false, false, "render target"))
		goto fail;
	VkImageCreateInfo ci = { .sType = VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO, .imageType = VK_IMAGE_TYPE_2D,
				 .format = DEPTH_FORMAT, .extent = { (uint32_t)t->w, (uint32_t)t->h, 1 },
				 .mipLevels = 1, .arrayLayers = 1, .samples = VK_SAMPLE_COUNT_1_BIT,
				 .tiling = VK_IMAGE_TILING_OPTIMAL,
				 .usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT };
	if (!image_new(dev, &ci, &t->depth, &t->depth_mem, "render target depth") ||
	    !view_new(dev, tex ? tex->image : t->own.image, VK_IMAGE_VIEW_TYPE_2D, COLOR_FORMAT,
		      color_range(t->level, 1, t->face, 1), false, &t->color_view, "render target") ||
	    !view_new(dev, t->depth, VK_IMAGE_VIEW_TYPE_2D, DEPTH_FORMAT,
		      (VkImageSubresourceRange){ VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, 0, 1 }, false, &t->depth_view,
		      "render target depth"))
		goto fail;
	VkImageView views[2] = { t->color_view, t->depth_view };
	VkFramebufferCreateInfo fi = { .sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, .renderPass = v->pass,
				       .attachmentCount = 2, .pAttachments = views, .width = (uint32_t)t->w,
				       .height = (uint32_t)t->h, .layers = 1 };
	if (ok(dev, vkCreateFramebuffer(v->dev, &fi, NULL, &t->fb), "vkCreateFramebuffer for a %dx%d target", t->w,
	       t->h))
		return id;
fail:
	vk_target_destroy(dev, id);
	return 0;
}

static bool vk_target_read(tb_device *dev, uint32_t id, uint8_t *rgba)
{
	vk_state *v = dev->impl;
	vk_target *t = slot_get(dev, &v->targets, id);
	vk_tex *tex = t && t->tex ? slot_get(dev, &v->textures, t->tex) : t ? &t->own : NULL;
	if (!tex || !image_read(dev, tex->image, t->face, t->level, t->w, t->h, rgba, "target read"))
		return false;
	if (tex->rgb) /* as GL reads an RGB8 attachment */
		force_alpha(rgba, (size_t)t->w * (size_t)t->h);
	return true;
}

/* --- frames --------------------------------------------------------------- */

static bool vk_finish(tb_device *dev)
{
	vk_state *v = dev->impl;
	v->in_flight = 0;
	return ok(dev, vkQueueWaitIdle(v->queue), "vkQueueWaitIdle for the frames in flight");
}

static bool vk_frame_begin(tb_device *dev)
{
	vk_state *v = dev->impl;
	VkCommandBufferBeginInfo bi = { .sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO,
					.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT };
	/* in flight: wait when the command buffers run out or the ring may not
	 * hold another frame like the last */
	if (v->in_flight > 0 && (v->in_flight >= MAX_IN_FLIGHT || v->ring_used + 2 * v->frame_ring > RING_BYTES) &&
	    !vk_finish(dev))
		return false;
	if (v->in_flight == 0) {
		for (uint32_t i = 0; i < v->npools; i++)
			if (!ok(dev, vkResetDescriptorPool(v->dev, v->pools[i], 0), "vkResetDescriptorPool"))
				return false;
		v->cur_pool = 0;
		v->ring_used = 0;
	}
	v->frame_ring = v->ring_used; /* until frame end: where this frame starts */
	v->frame_cb = v->main_cb;
	if (dev->pipelined) {
		if (v->in_flight == v->nflight_cbs) {
			VkCommandBufferAllocateInfo cai = { .sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
							    .commandPool = v->cmd_pool,
							    .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY,
							    .commandBufferCount = 1 };
			if (!ok(dev, vkAllocateCommandBuffers(v->dev, &cai, &v->flight_cbs[v->nflight_cbs]),
				"vkAllocateCommandBuffers for a frame in flight"))
				return false;
			v->nflight_cbs++;
		}
		v->frame_cb = v->flight_cbs[v->in_flight];
	}
	if (!ok(dev, vkBeginCommandBuffer(v->frame_cb, &bi), "vkBeginCommandBuffer for a frame"))
		return false;
	if (tb__test_api_misuse()) /* a line width without the wideLines feature: for the layer to report */
		vkCmdSetLineWidth(v->frame_cb, 2.0f);
	if (v->queries && !dev->pipelined) {
		vkCmdResetQueryPool(v->frame_cb, v->queries, 0, QUERY_COUNT);
		vkCmdWriteTimestamp(v->frame_cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, v->queries, 0);
	}
	v->passes = 0;
	v->in_frame = true;
	return true;
}

static bool vk_pass_begin(tb_device *dev, uint32_t id, const float c[4])
{
	vk_state *v = dev->impl;
	vk_target *t = slot_get(dev, &v->targets, id);
	if (!t)
		return false;
	if (v->queries && !dev->pipelined && v->passes < TB_MAX_PASSES)
		vkCmdWriteTimestamp(v->frame_cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, v->queries,
				    2 + 2 * (uint32_t)v->passes);
	VkClearValue clear[2] = { { .color.float32 = { 0, 0, 0, 0 } }, { .depthStencil = { 1, 0 } } };
	memcpy(clear[0].color.float32, c, sizeof clear[0].color.float32);
	VkRect2D area = { { 0, 0 }, { (uint32_t)t->w, (uint32_t)t->h } };
	VkRenderPassBeginInfo bi = { .sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, .renderPass = v->pass,
				     .framebuffer = t->fb, .renderArea = area, .clearValueCount = 2,
				     .pClearValues = clear };
	/* Positive height: NDC y = -1 is image row 0, the readback's first row. */
	VkViewport vp = { 0, 0, (float)t->w, (float)t->h, 0, 1 };
	vkCmdBeginRenderPass(v->frame_cb, &bi, VK_SUBPASS_CONTENTS_INLINE);
	vkCmdSetViewport(v->frame_cb, 0, 1, &vp);
	vkCmdSetScissor(v->frame_cb, 0, 1, &area);
	return true;
}

/* A descriptor set from this frame's pools, adding a pool when they are full. */
static VkDescriptorSet set_alloc(tb_device *dev)
{
	vk_state *v = dev->impl;
	for (;;) {
		bool fresh = v->cur_pool == v->npools;
		if (fresh) {
			VkDescriptorPoolSize sizes[2] = {
				{ VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, SETS_PER_POOL },
				{ VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, SETS_PER_POOL * TB_MAX_TEXTURES },
			};
			VkDescriptorPoolCreateInfo ci = { .sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO,
							  .maxSets = SETS_PER_POOL, .poolSizeCount = 2,
							  .pPoolSizes = sizes };
			VkDescriptorPool *p = realloc(v->pools, (v->npools + 1) * sizeof *p);
			if (!p) {
				tb__device_fail(dev, "draw: out of memory for descriptor pools");
				return VK_NULL_HANDLE;
			}
			v->pools = p;
			if (!ok(dev, vkCreateDescriptorPool(v->dev, &ci, NULL, &p[v->npools]), "vkCreateDescriptorPool"))
				return VK_NULL_HANDLE;
			v->npools++;
		}
		VkDescriptorSetAllocateInfo ai = { .sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO,
						   .descriptorPool = v->pools[v->cur_pool], .descriptorSetCount = 1,
						   .pSetLayouts = &v->set_layout };
		VkDescriptorSet set = VK_NULL_HANDLE;
		VkResult r = vkAllocateDescriptorSets(v->dev, &ai, &set);
		if (r == VK_SUCCESS)
			return set;
		if (fresh || (r != VK_ERROR_OUT_OF_POOL_MEMORY && r != VK_ERROR_FRAGMENTED_POOL)) {
			ok(dev, r, "vkAllocateDescriptorSets");
			return VK_NULL_HANDLE;
		}
		v->cur_pool++;
	}
}

static bool vk_draw(tb_device *dev, const tb__draw_call *d)
{
	vk_state *v = dev->impl;
	VkDescriptorImageInfo img[TB_MAX_TEXTURES];
	vk_prog *p = slot_get(dev, &v->programs, d->program);
	vk_bufobj *vb = p ? slot_get(dev, &v->buffers, d->vertices) : NULL;
	vk_bufobj *ib = vb && d->indices ? slot_get(dev, &v->buffers, d->indices) : NULL;
	if (!vb || (d->indices && !ib))
		return false;
	for (int i = 0; i < TB_MAX_TEXTURES; i++) {
		const tb__draw_binding *b = &d->textures[i];
		vk_tex *t = b->texture ? slot_get(dev, &v->textures, b->texture) : &v->dummy;
		vk_smp *s = b->texture ? slot_get(dev, &v->samplers, b->sampler) : NULL;
		VkImageView view = t ? t->view : VK_NULL_HANDLE;
		if (!t || (b->texture && !s))
			return false;
		if (b->texture && !tex_range_view(dev, t, b->base, b->count, &view))
			return false;
		img[i] = (VkDescriptorImageInfo){ s ? s->smp : v->default_smp, view, SHADER_READ };
	}
	VkDeviceSize align = v->props.limits.minUniformBufferOffsetAlignment;
	VkDeviceSize off = (v->ring_used + align - 1) / align * align;
	if (off + TB_MAX_UNIFORM_BYTES > v->ring.size)
		return tb__device_fail(dev, "draw: the %u-byte uniform ring is full: too many draws in one frame",
				       RING_BYTES);
	/* The block as GL gets it: the draw's bytes, then zeros to the block's size. */
	if (d->uniforms_size)
		memcpy((char *)v->ring.map + off, d->uniforms, d->uniforms_size);
	if (d->block_size > d->uniforms_size)
		memset((char *)v->ring.map + off + d->uniforms_size, 0, d->block_size - d->uniforms_size);
	v->ring_used = off + (d->block_size > d->uniforms_size ? d->block_size : d->uniforms_size);
	VkDescriptorSet set = set_alloc(dev);
	if (!set)
		return false;
	/* The whole block size is bound: the shader may declare more than the C struct fills. */
	VkDescriptorBufferInfo ubo = { v->ring.buf, off, TB_MAX_UNIFORM_BYTES };
	VkWriteDescriptorSet w[2] = {
		{ .sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = set, .dstBinding = 0,
		  .descriptorCount = 1, .descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, .pBufferInfo = &ubo },
		{ .sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, .dstSet = set,
		  .dstBinding = 1, /* rolls over bindings 1..TB_MAX_TEXTURES */
		  .descriptorCount = TB_MAX_TEXTURES, .descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
		  .pImageInfo = img },
	};
	VkCommandBuffer cb = v->frame_cb;
	VkDeviceSize zero = 0;
	vkUpdateDescriptorSets(v->dev, 2, w, 0, NULL);
	vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, p->pipe);
	vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, v->pipe_layout, 0, 1, &set, 0, NULL);
	vkCmdBindVertexBuffers(cb, 0, 1, &vb->b.buf, &zero);
	if (ib) {
		vkCmdBindIndexBuffer(cb, ib->b.buf, 0, VK_INDEX_TYPE_UINT32);
		vkCmdDrawIndexed(cb, (uint32_t)d->count, 1, (uint32_t)d->first, 0, 0);
	} else
		vkCmdDraw(cb, (uint32_t)d->count, 1, (uint32_t)d->first, 0);
	return true;
}

static bool vk_pass_end(tb_device *dev)
{
	vk_state *v = dev->impl;
	vkCmdEndRenderPass(v->frame_cb); /* leaves the colour image in SHADER_READ */
	if (v->queries && !dev->pipelined && v->passes < TB_MAX_PASSES)
		vkCmdWriteTimestamp(v->frame_cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, v->queries,
				    3 + 2 * (uint32_t)v->passes);
	v->passes++;
	return true;
}

/* Pipelined: submitted, not waited for (vk_finish waits). */
static bool vk_frame_submit(tb_device *dev)
{
	vk_state *v = dev->impl;
	v->in_frame = false;
	v->frame_ring = v->ring_used - v->frame_ring;
	VkSubmitInfo si = { .sType = VK_STRUCTURE_TYPE_SUBMIT_INFO, .commandBufferCount = 1,
			    .pCommandBuffers = &v->frame_cb };
	if (!ok(dev, vkEndCommandBuffer(v->frame_cb), "vkEndCommandBuffer for a frame in flight") ||
	    !ok(dev, vkQueueSubmit(v->queue, 1, &si, VK_NULL_HANDLE), "vkQueueSubmit for a frame in flight"))
		return false;
	v->in_flight++;
	return true;
}

static bool vk_frame_end(tb_device *dev, double *gpu_ms)
{
	vk_state *v = dev->impl;
	uint64_t ts[QUERY_COUNT];
	if (v->queries)
		vkCmdWriteTimestamp(v->frame_cb, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, v->queries, 1);
	v->in_frame = false;
	if (!submit_wait(dev, v->frame_cb, "a frame"))
		return false;
	if (!v->queries)
		return true;
	/* the frame's pair, then each pass's (only those written) */
	uint32_t passes = v->passes <= TB_MAX_PASSES ? (uint32_t)v->passes : 0;
	if (!ok(dev,
		vkGetQueryPoolResults(v->dev, v->queries, 0, 2 + 2 * passes, sizeof ts, ts, sizeof ts[0],
				      VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
		"vkGetQueryPoolResults"))
		return false;
	uint64_t mask = v->timestamp_bits >= 64 ? ~0ull : (1ull << v->timestamp_bits) - 1;
	double period = v->props.limits.timestampPeriod / 1e6;
	*gpu_ms = (double)((ts[1] - ts[0]) & mask) * period;
	for (uint32_t p = 0; p < passes; p++)
		dev->pass_ms[p] = (double)((ts[3 + 2 * p] - ts[2 + 2 * p]) & mask) * period;
	dev->pass_timed = (int)passes;
	return true;
}

/* --- open and close ------------------------------------------------------- */

static void vk_close(tb_device *dev)
{
	vk_state *v = dev->impl;
	if (!v)
		return;
	if (v->dev) {
		vkDeviceWaitIdle(v->dev);
		for (uint32_t i = 1; i < v->targets.n; i++)
			vk_target_destroy(dev, i);
		for (uint32_t i = 1; i < v->textures.n; i++)
			vk_texture_destroy(dev, i);
		for (uint32_t i = 1; i < v->samplers.n; i++)
			vk_sampler_destroy(dev, i);
		for (uint32_t i = 1; i < v->buffers.n; i++)
			vk_buffer_destroy(dev, i);
		for (uint32_t i = 1; i < v->programs.n; i++)
			vk_program_destroy(dev, i);
		for (uint32_t i = 0; i < v->npools; i++)
			vkDestroyDescriptorPool(v->dev, v->pools[i], NULL);
		tex_free(v, &v->dummy);
		vkDestroySampler(v->dev, v->default_smp, NULL);
		buf_free(v, &v->ring);
		buf_free(v, &v->staging);
		vkDestroyPipelineLayout(v->dev, v->pipe_layout, NULL);
		vkDestroyDescriptorSetLayout(v->dev, v->set_layout, NULL);
		vkDestroyRenderPass(v->dev, v->pass, NULL);
		vkDestroyQueryPool(v->dev, v->queries, NULL);
		vkDestroyFence(v->dev, v->fence, NULL);
		vkDestroyCommandPool(v->dev, v->cmd_pool, NULL);
		vkDestroyDevice(v->dev, NULL);
	}
	if (v->messenger) {
		PFN_vkDestroyDebugUtilsMessengerEXT destroy =
			(PFN_vkDestroyDebugUtilsMessengerEXT)vkGetInstanceProcAddr(v->inst, "vkDestroyDebugUtilsMessengerEXT");
		if (destroy)
			destroy(v->inst, v->messenger, NULL);
	}
	if (v->inst)
		vkDestroyInstance(v->inst, NULL);
	free(v->targets.v);
	free(v->textures.v);
	free(v->samplers.v);
	free(v->buffers.v);
	free(v->programs.v);
	free(v->pools);
	free(v);
	dev->impl = NULL;
}

/* Digits: an index; else a case-insensitive name substring. */
static bool device_matches(const char *want, uint32_t index, const char *name)
{
	if (strspn(want, "0123456789") == strlen(want))
		return strtoul(want, NULL, 10) == index;
	for (const char *s = name; *s; s++) {
		size_t i = 0;
		while (want[i] && s[i] && tolower((unsigned char)s[i]) == tolower((unsigned char)want[i]))
			i++;
		if (!want[i])
			return true;
	}
	return false;
}

static bool has_extension(VkPhysicalDevice phys, const char *name)
{
	uint32_t n = 0;
	bool found = false;
	vkEnumerateDeviceExtensionProperties(phys, NULL, &n, NULL);
	VkExtensionProperties *e = calloc(n ? n : 1, sizeof *e);
	if (e && vkEnumerateDeviceExtensionProperties(phys, NULL, &n, e) >= 0)
		for (uint32_t i = 0; i < n && !found; i++)
			found = strcmp(e[i].extensionName, name) == 0;
	free(e);
	return found;
}

/* The validation layer's messages into the device's debug report: errors
 * count, warnings and performance warnings are recorded; info and verbose
 * messages are dropped. */
static VKAPI_ATTR VkBool32 VKAPI_CALL debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
						    VkDebugUtilsMessageTypeFlagsEXT types,
						    const VkDebugUtilsMessengerCallbackDataEXT *data, void *user)
{
	if (severity < VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT)
		return VK_FALSE;
	bool error = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
	tb__device_debug((tb_device *)user, error,
			 error ? "error" : types & VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT ? "performance" : "warning",
			 data && data->pMessage ? data->pMessage : "(no message)");
	return VK_FALSE;
}

static bool has_layer(const char *name)
{
	VkLayerProperties l[64];
	uint32_t n = 64;
	if (vkEnumerateInstanceLayerProperties(&n, l) < 0)
		return false;
	for (uint32_t i = 0; i < n; i++)
		if (strcmp(l[i].layerName, name) == 0)
			return true;
	return false;
}

/* --- which ICDs, which device -------------------------------------------------- */

/* Whether the ':'-separated list holds path as one entry. */
static bool path_listed(const char *list, const char *path)
{
	size_t n = strlen(path);
	for (const char *p = list; p && *p; p = strchr(p, ':') ? strchr(p, ':') + 1 : NULL)
		if (strncmp(p, path, n) == 0 && (p[n] == ':' || p[n] == 0))
			return true;
	return false;
}

const tb_vk_icds *tb_vk_icds_add(void)
{
	static tb_vk_icds s;
	static bool decided;
	if (decided)
		return &s;
	decided = true;
	const char *icd = getenv("VK_ICD_FILENAMES"), *drivers = getenv("VK_DRIVER_FILES");
	const char *add = getenv("VK_ADD_DRIVER_FILES");
	const char *restrict_var = icd && icd[0] ? "VK_ICD_FILENAMES" : drivers && drivers[0] ? "VK_DRIVER_FILES" : NULL;
	if (access(TB_SWIFTSHADER_ICD, R_OK) != 0) {
		snprintf(s.note, sizeof s.note, "none added: %s (SwiftShader, from Debian's chromium) is absent",
			 TB_SWIFTSHADER_ICD);
	} else if (restrict_var) {
		snprintf(s.note, sizeof s.note, "none added: %s is set, which restricts the loader to the drivers it "
			 "names", restrict_var);
	} else if (add && path_listed(add, TB_SWIFTSHADER_ICD)) {
		/* a texbench that started this one (texbench ab), or the user */
		snprintf(s.added, sizeof s.added, "%s", TB_SWIFTSHADER_ICD);
		snprintf(s.note, sizeof s.note, "%s (SwiftShader) was on VK_ADD_DRIVER_FILES already", TB_SWIFTSHADER_ICD);
	} else {
		char value[4096];
		int len = snprintf(value, sizeof value, "%s%s%s", add && add[0] ? add : "", add && add[0] ? ":" : "",
				   TB_SWIFTSHADER_ICD);
		if (len >= (int)sizeof value)
			snprintf(s.note, sizeof s.note, "none added: VK_ADD_DRIVER_FILES is longer than %zu characters "
				 "with %s", sizeof value - 1, TB_SWIFTSHADER_ICD);
		else if (setenv("VK_ADD_DRIVER_FILES", value, 1) != 0)
			snprintf(s.note, sizeof s.note, "none added: setenv(VK_ADD_DRIVER_FILES) failed: %s",
				 strerror(errno));
		else {
			snprintf(s.added, sizeof s.added, "%s", TB_SWIFTSHADER_ICD);
			snprintf(s.note, sizeof s.note, "added %s (SwiftShader, from Debian's chromium) to "
				 "VK_ADD_DRIVER_FILES", TB_SWIFTSHADER_ICD);
		}
	}
	return &s;
}

static const char *const device_types[] = { "other", "integrated-gpu", "discrete-gpu", "virtual-gpu", "cpu" };

/* The default pick's order of device types: GPUs first, the CPU last. */
static int type_rank(VkPhysicalDeviceType t)
{
	switch (t) {
	case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
	case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
	case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
	case VK_PHYSICAL_DEVICE_TYPE_CPU: return 4;
	default: return 3;
	}
}

/* The backend name that picks device i of n: "vk:" and the first word of its
 * name (letters and digits, three or more, not all digits) that no other
 * device's name holds, lower-case; else "vk:<index>". */
static void backend_for(tb_vk_device_info *info, uint32_t n, uint32_t i)
{
	snprintf(info[i].backend, sizeof info[i].backend, "vk:%u", i);
	const char *s = info[i].name;
	while (*s) {
		size_t len = 0;
		while (isalnum((unsigned char)s[len]))
			len++;
		char word[TB_BACKEND_NAME_MAX - 2];
		if (len >= 3 && len < sizeof word && strspn(s, "0123456789") < len) {
			for (size_t k = 0; k < len; k++)
				word[k] = (char)tolower((unsigned char)s[k]);
			word[len] = 0;
			bool unique = true;
			for (uint32_t j = 0; j < n && unique; j++)
				unique = j == i || !device_matches(word, j, info[j].name);
			if (unique) {
				snprintf(info[i].backend, sizeof info[i].backend, "vk:%s", word);
				return;
			}
		}
		s += len ? len : 1;
	}
}

/* The instance's physical devices in the loader's order, described, with the
 * default pick marked (render.h, tb_vk_device_info). api: the instance's
 * version (VkPhysicalDeviceDriverProperties needs 1.2 or the extension).
 * Returns the count; *r the enumeration's result. */
static uint32_t find_devices(VkInstance inst, uint32_t api, VkPhysicalDevice phys[MAX_DEVICES],
			     tb_vk_device_info info[MAX_DEVICES], VkResult *r)
{
	uint32_t n = MAX_DEVICES;
	*r = vkEnumeratePhysicalDevices(inst, &n, phys); /* VK_INCOMPLETE: the first MAX_DEVICES */
	if (*r < 0)
		return 0;
	const tb_vk_icds *icds = tb_vk_icds_add();
	int best = -1, best_key = 0;
	for (uint32_t i = 0; i < n; i++) {
		VkPhysicalDeviceProperties p;
		vkGetPhysicalDeviceProperties(phys[i], &p);
		tb_vk_device_info *d = &info[i];
		*d = (tb_vk_device_info){ .index = (int)i };
		snprintf(d->name, sizeof d->name, "%s", p.deviceName);
		snprintf(d->type, sizeof d->type, "%s", (unsigned)p.deviceType < 5 ? device_types[p.deviceType] : "other");
		VkDriverId id = 0;
		if ((api >= VK_API_VERSION_1_2 && p.apiVersion >= VK_API_VERSION_1_2) ||
		    has_extension(phys[i], VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME)) {
			VkPhysicalDeviceDriverProperties dp = { .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES };
			VkPhysicalDeviceProperties2 p2 = { .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, .pNext = &dp };
			vkGetPhysicalDeviceProperties2(phys[i], &p2);
			id = dp.driverID;
			snprintf(d->driver, sizeof d->driver, "%.60s%s%.60s", dp.driverName, dp.driverInfo[0] ? " " : "",
				 dp.driverInfo);
		} else
			snprintf(d->driver, sizeof d->driver, "driverVersion 0x%08x", p.driverVersion);
		/* the ICD texbench added is SwiftShader's: its devices are vk's
		 * default only where nothing else is */
		d->added = icds->added[0] && id == VK_DRIVER_ID_GOOGLE_SWIFTSHADER;
		int key = (d->added ? 8 : 0) + type_rank(p.deviceType);
		if (best < 0 || key < best_key) {
			best = (int)i;
			best_key = key;
		}
	}
	if (best >= 0)
		info[best].is_default = true;
	for (uint32_t i = 0; i < n; i++)
		backend_for(info, n, i);
	return n;
}

/* want: an index or part of a name (vk:DEVICE, --device); NULL or "": the
 * default pick. */
static bool pick_device(tb_device *dev, const char *want, uint32_t api)
{
	vk_state *v = dev->impl;
	VkPhysicalDevice phys[MAX_DEVICES];
	tb_vk_device_info info[MAX_DEVICES];
	VkResult r;
	uint32_t n = find_devices(v->inst, api, phys, info, &r);
	if (r < 0)
		return ok(dev, r, "vkEnumeratePhysicalDevices");
	if (n == 0)
		return tb__device_fail(dev, "no Vulkan physical device (is mesa-vulkan-drivers installed?)");
	bool any = want && want[0];
	for (uint32_t i = 0; i < n; i++)
		if (any ? device_matches(want, i, info[i].name) : info[i].is_default) {
			v->phys = phys[i];
			return true;
		}
	char list[300] = "";
	for (uint32_t i = 0; i < n; i++) {
		size_t len = strlen(list);
		snprintf(list + len, sizeof list - len, "%s%u: %.48s [%s]", i ? ", " : "", i, info[i].name, info[i].backend);
	}
	/* where SwiftShader was not added, why (a restricted loader, no chromium) */
	const tb_vk_icds *icds = tb_vk_icds_add();
	return tb__device_fail(dev, "no Vulkan device matches '%s' (found %s; texbench list shows them%s%.150s)", want,
			       list, icds->added[0] ? "" : "; SwiftShader's ICD: ", icds->added[0] ? "" : icds->note);
}

int tb_vk_devices(tb_vk_device_info *out, int max, char *err, size_t errlen)
{
	tb_vk_icds_add();
	uint32_t loader = VK_API_VERSION_1_0;
	if (vkEnumerateInstanceVersion(&loader) != VK_SUCCESS || loader < VK_API_VERSION_1_1) {
		snprintf(err, errlen, "the Vulkan loader offers version %u.%u; 1.1 is needed", VK_API_VERSION_MAJOR(loader),
			 VK_API_VERSION_MINOR(loader));
		return -1;
	}
	uint32_t api = loader < VK_API_VERSION_1_3 ? loader : VK_API_VERSION_1_3;
	VkApplicationInfo app = { .sType = VK_STRUCTURE_TYPE_APPLICATION_INFO, .pApplicationName = "texbench",
				  .apiVersion = api };
	VkInstanceCreateInfo ici = { .sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, .pApplicationInfo = &app };
	VkInstance inst;
	VkResult r = vkCreateInstance(&ici, NULL, &inst);
	if (r != VK_SUCCESS) {
		snprintf(err, errlen, "no Vulkan driver: vkCreateInstance: %s (%d)%s", res_name(r), (int)r,
			 r == VK_ERROR_INCOMPATIBLE_DRIVER ? " (is mesa-vulkan-drivers installed?)" : "");
		return -1;
	}
	VkPhysicalDevice phys[MAX_DEVICES];
	tb_vk_device_info info[MAX_DEVICES];
	uint32_t n = find_devices(inst, api, phys, info, &r);
	vkDestroyInstance(inst, NULL);
	if (r < 0) {
		snprintf(err, errlen, "vkEnumeratePhysicalDevices: %s (%d)", res_name(r), (int)r);
		return -1;
	}
	for (uint32_t i = 0; i < n && (int)i < max; i++)
		out[i] = info[i];
	return (int)n;
}

static bool open_device(tb_device *dev, const tb_device_opts *opts)
{
	vk_state *v = dev->impl;
	tb_vk_icds_add(); /* before the loader reads its list */
	uint32_t loader = VK_API_VERSION_1_0;
	if (vkEnumerateInstanceVersion(&loader) != VK_SUCCESS || loader < VK_API_VERSION_1_1)
		return tb__device_fail(dev, "the Vulkan loader offers version %u.%u; 1.1 is needed",
				       VK_API_VERSION_MAJOR(loader), VK_API_VERSION_MINOR(loader));
	const char *layer = "VK_LAYER_KHRONOS_validation", *debug_ext = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
	bool validate = opts->debug && has_layer(layer);
	if (opts->debug && !validate)
		return tb__device_unsupported(dev, "--debug: the Khronos validation layer (%s) is not installed (Debian: "
					      "vulkan-validationlayers)", layer);
	uint32_t api = loader < VK_API_VERSION_1_3 ? loader : VK_API_VERSION_1_3;
	VkApplicationInfo app = { .sType = VK_STRUCTURE_TYPE_APPLICATION_INFO, .pApplicationName = "texbench",
				  .apiVersion = api };
	VkInstanceCreateInfo ici = { .sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO, .pApplicationInfo = &app,
				     .enabledLayerCount = validate ? 1 : 0, .ppEnabledLayerNames = &layer,
				     .enabledExtensionCount = validate ? 1 : 0, .ppEnabledExtensionNames = &debug_ext };
	VkResult r = vkCreateInstance(&ici, NULL, &v->inst);
	if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
		return tb__device_fail(dev, "no Vulkan driver: vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER (%d) "
					    "(is mesa-vulkan-drivers installed?)",
				       (int)r);
	if (!ok(dev, r, "vkCreateInstance"))
		return false;
	if (validate) {
		PFN_vkCreateDebugUtilsMessengerEXT create =
			(PFN_vkCreateDebugUtilsMessengerEXT)vkGetInstanceProcAddr(v->inst, "vkCreateDebugUtilsMessengerEXT");
		VkDebugUtilsMessengerCreateInfoEXT mi = {
			.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT,
			.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
					   VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
			.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
				       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
				       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT,
			.pfnUserCallback = debug_message, .pUserData = dev };
		if (!create || !ok(dev, create(v->inst, &mi, NULL, &v->messenger), "vkCreateDebugUtilsMessengerEXT"))
			return false;
		dev->debugging = true;
	}
	if (!pick_device(dev, opts->device, api))
		return false;
	vkGetPhysicalDeviceProperties(v->phys, &v->props);
	vkGetPhysicalDeviceMemoryProperties(v->phys, &v->mem);
	const VkPhysicalDeviceProperties *p = &v->props;
	if (p->apiVersion < VK_API_VERSION_1_1)
		return tb__device_fail(dev, "Vulkan device '%s' offers version %u.%u; 1.1 is needed", p->deviceName,
				       VK_API_VERSION_MAJOR(p->apiVersion), VK_API_VERSION_MINOR(p->apiVersion));

	VkQueueFamilyProperties qf[16];
	uint32_t nq = 16;
	vkGetPhysicalDeviceQueueFamilyProperties(v->phys, &nq, qf);
	for (v->qfam = 0; v->qfam < nq && !(qf[v->qfam].queueFlags & VK_QUEUE_GRAPHICS_BIT); v->qfam++)
		;
	if (v->qfam == nq)
		return tb__device_fail(dev, "Vulkan device '%s' has no graphics queue", p->deviceName);
	v->timestamp_bits = qf[v->qfam].timestampValidBits;

	VkPhysicalDeviceCustomBorderColorFeaturesEXT border = {
		.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT
	};
	bool border_ext = has_extension(v->phys, VK_EXT_CUSTOM_BORDER_COLOR_EXTENSION_NAME);
	VkPhysicalDeviceFeatures2 f2 = { .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2,
					 .pNext = border_ext ? &border : NULL };
	vkGetPhysicalDeviceFeatures2(v->phys, &f2);
	v->anisotropy = f2.features.samplerAnisotropy;
	v->custom_border = border_ext && border.customBorderColors;
	border = (VkPhysicalDeviceCustomBorderColorFeaturesEXT){
		.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT, .customBorderColors = VK_TRUE
	};
	f2 = (VkPhysicalDeviceFeatures2){ .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2,
					  .pNext = v->custom_border ? &border : NULL,
					  .features.samplerAnisotropy = v->anisotropy };
	float prio = 1;
	const char *ext = VK_EXT_CUSTOM_BORDER_COLOR_EXTENSION_NAME;
	VkDeviceQueueCreateInfo qi = { .sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO,
				       .queueFamilyIndex = v->qfam, .queueCount = 1, .pQueuePriorities = &prio };
	VkDeviceCreateInfo dci = { .sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, .pNext = &f2,
				   .queueCreateInfoCount = 1, .pQueueCreateInfos = &qi,
				   .enabledExtensionCount = v->custom_border ? 1 : 0,
				   .ppEnabledExtensionNames = &ext };
	if (!ok(dev, vkCreateDevice(v->phys, &dci, NULL, &v->dev), "vkCreateDevice for '%s'", p->deviceName))
		return false;
	vkGetDeviceQueue(v->dev, v->qfam, 0, &v->queue);

	VkFormatProperties fp;
	vkGetPhysicalDeviceFormatProperties(v->phys, DEPTH_FORMAT, &fp);
	if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT))
		return tb__device_fail(dev, "Vulkan device '%s' cannot render to D32_SFLOAT depth", p->deviceName);

	VkCommandPoolCreateInfo cpi = { .sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO,
					.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT,
					.queueFamilyIndex = v->qfam };
	VkCommandBuffer cbs[2];
	VkCommandBufferAllocateInfo cai = { .sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO,
					    .level = VK_COMMAND_BUFFER_LEVEL_PRIMARY, .commandBufferCount = 2 };
	VkFenceCreateInfo fci = { .sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO };
	bool timestamps = p->limits.timestampComputeAndGraphics && v->timestamp_bits;
	VkQueryPoolCreateInfo qpi = { .sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO,
				      .queryType = VK_QUERY_TYPE_TIMESTAMP, .queryCount = QUERY_COUNT };
	if (!ok(dev, vkCreateCommandPool(v->dev, &cpi, NULL, &v->cmd_pool), "vkCreateCommandPool") ||
	    !(cai.commandPool = v->cmd_pool) ||
	    !ok(dev, vkAllocateCommandBuffers(v->dev, &cai, cbs), "vkAllocateCommandBuffers") ||
	    !ok(dev, vkCreateFence(v->dev, &fci, NULL, &v->fence), "vkCreateFence") ||
	    (timestamps && !ok(dev, vkCreateQueryPool(v->dev, &qpi, NULL, &v->queries), "vkCreateQueryPool")))
		return false;
	v->frame_cb = v->main_cb = cbs[0];
	v->once_cb = cbs[1];

	/* The render pass: its external dependencies order passes against
	 * sampling and transfers before and after (see the top of the file). */
	VkAttachmentDescription att[2] = {
		{ 0, COLOR_FORMAT, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE,
		  VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED,
		  SHADER_READ },
		{ 0, DEPTH_FORMAT, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_DONT_CARE,
		  VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED,
		  VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL },
	};
	VkAttachmentReference cref = { 0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL };
	VkAttachmentReference dref = { 1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL };
	VkSubpassDescription sub = { .pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS, .colorAttachmentCount = 1,
				     .pColorAttachments = &cref, .pDepthStencilAttachment = &dref };
	VkPipelineStageFlags frag = VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
				    VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT |
				    VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
	VkPipelineStageFlags shaders = VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT |
				       VK_PIPELINE_STAGE_TRANSFER_BIT;
	VkSubpassDependency deps[2] = {
		{ VK_SUBPASS_EXTERNAL, 0, frag | shaders, frag,
		  VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
			  VK_ACCESS_TRANSFER_WRITE_BIT,
		  VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
			  VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
		  0 },
		{ 0, VK_SUBPASS_EXTERNAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, shaders,
		  VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
		  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT, 0 },
	};
	VkRenderPassCreateInfo rpi = { .sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, .attachmentCount = 2,
				       .pAttachments = att, .subpassCount = 1, .pSubpasses = &sub,
				       .dependencyCount = 2, .pDependencies = deps };
	VkDescriptorSetLayoutBinding bind[1 + TB_MAX_TEXTURES];
	for (uint32_t i = 0; i <= TB_MAX_TEXTURES; i++)
		bind[i] = (VkDescriptorSetLayoutBinding){
			i, i ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1,
			VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, NULL
		};
	VkDescriptorSetLayoutCreateInfo sli = { .sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO,
						.bindingCount = 1 + TB_MAX_TEXTURES, .pBindings = bind };
	VkPipelineLayoutCreateInfo pli = { .sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO,
					   .setLayoutCount = 1, .pSetLayouts = &v->set_layout };
	tb_sampler_desc sd = tb_sampler_desc_defaults(&(tb_sampler_desc){ 0 });
	if (!ok(dev, vkCreateRenderPass(v->dev, &rpi, NULL, &v->pass), "vkCreateRenderPass") ||
	    !ok(dev, vkCreateDescriptorSetLayout(v->dev, &sli, NULL, &v->set_layout), "vkCreateDescriptorSetLayout") ||
	    !ok(dev, vkCreatePipelineLayout(v->dev, &pli, NULL, &v->pipe_layout), "vkCreatePipelineLayout") ||
	    !buf_new(dev, RING_BYTES + TB_MAX_UNIFORM_BYTES, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, &v->ring,
		     "uniform ring") ||
	    !tex_init(dev, &v->dummy, 1, 1, 1, false, false, "dummy texture") || !sampler_make(dev, &sd, &v->default_smp))
		return false;

	tb_caps *c = &dev->caps;
	snprintf(c->api, sizeof c->api, "Vulkan");
	snprintf(c->api_version, sizeof c->api_version, "%u.%u.%u", VK_API_VERSION_MAJOR(p->apiVersion),
		 VK_API_VERSION_MINOR(p->apiVersion), VK_API_VERSION_PATCH(p->apiVersion));
	snprintf(c->renderer, sizeof c->renderer, "%.127s", p->deviceName);
	snprintf(c->vendor, sizeof c->vendor, "0x%04x", p->vendorID);
	if ((api >= VK_API_VERSION_1_2 && p->apiVersion >= VK_API_VERSION_1_2) ||
	    has_extension(v->phys, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME)) {
		VkPhysicalDeviceDriverProperties dp = { .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES };
		VkPhysicalDeviceProperties2 p2 = { .sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, .pNext = &dp };
		vkGetPhysicalDeviceProperties2(v->phys, &p2);
		snprintf(c->driver, sizeof c->driver, "%.60s %.60s", dp.driverName, dp.driverInfo);
	} else
		snprintf(c->driver, sizeof c->driver, "driverVersion 0x%08x", p->driverVersion);
	static const char *types[] = { "other", "integrated-gpu", "discrete-gpu", "virtual-gpu", "cpu" };
	snprintf(c->device_type, sizeof c->device_type, "%s",
		 (unsigned)p->deviceType < 5 ? types[p->deviceType] : "other");
	c->glsl_version = 450;
	c->max_texture_size = (int)p->limits.maxImageDimension2D;
	c->max_cube_size = (int)p->limits.maxImageDimensionCube;
	c->max_anisotropy = v->anisotropy ? p->limits.maxSamplerAnisotropy : 1;
	c->max_lod_bias = p->limits.maxSamplerLodBias;
	c->subpixel_bits = (int)p->limits.subPixelPrecisionBits;
	c->subtexel_bits = (int)p->limits.subTexelPrecisionBits;
	c->mipmap_bits = (int)p->limits.mipmapPrecisionBits;
	c->npot = c->seamless_cube = c->seamless_always = true;
	c->timestamps = c->timestamps_trusted = timestamps;
	if (timestamps)
		snprintf(c->timestamps_note, sizeof c->timestamps_note,
			 "vkCmdWriteTimestamp around the frame, period %g ns, %u valid bits",
			 (double)p->limits.timestampPeriod, v->timestamp_bits);
	else
		snprintf(c->timestamps_note, sizeof c->timestamps_note, "no timestamps on the graphics queue");
	return true;
}

static bool vk_open(tb_device *dev, const tb_device_opts *opts)
{
	vk_state *v = calloc(1, sizeof *v);
	if (!v)
		return tb__device_fail(dev, "out of memory");
	v->textures = (pool){ .size = sizeof(vk_tex), .what = "texture" };
	v->samplers = (pool){ .size = sizeof(vk_smp), .what = "sampler" };
	v->buffers = (pool){ .size = sizeof(vk_bufobj), .what = "buffer" };
	v->programs = (pool){ .size = sizeof(vk_prog), .what = "program" };
	v->targets = (pool){ .size = sizeof(vk_target), .what = "target" };
	dev->impl = v;
	if (open_device(dev, opts))
		return true;
	vk_close(dev);
	return false;
}

const tb_backend_ops tb__vk_ops = {
	.name = "vk", .spirv_vulkan = true, .open = vk_open, .close = vk_close, .texture_create = vk_texture_create,
	.texture_upload = vk_texture_upload, .texture_generate_mipmaps = vk_texture_generate_mipmaps,
	.texture_read = vk_texture_read, .texture_destroy = vk_texture_destroy, .sampler_create = vk_sampler_create,
	.sampler_destroy = vk_sampler_destroy, .buffer_create = vk_buffer_create, .buffer_destroy = vk_buffer_destroy,
	.program_create = vk_program_create, .program_destroy = vk_program_destroy, .target_create = vk_target_create,
	.target_read = vk_target_read, .target_destroy = vk_target_destroy, .frame_begin = vk_frame_begin,
	.pass_begin = vk_pass_begin, .draw = vk_draw, .pass_end = vk_pass_end, .frame_end = vk_frame_end,
	.frame_submit = vk_frame_submit, .finish = vk_finish,
};
