/* spirv.c - GLSL to SPIR-V through glslang's C interface, and what the
 * SPIR-V declares (its uniform blocks and samplers).
 *
 * One GLSL 450 source serves both APIs: for Vulkan it is compiled for a
 * Vulkan 1.1 client (SPIR-V 1.3), where glslang predefines VULKAN = 100; for
 * GL it is compiled as GL SPIR-V (ARB_gl_spirv, SPIR-V 1.0, GL_SPIRV = 100).
 * The output equals `glslangValidator -V` / `-G`.
 *
 * The reflection reads the few instructions that say what a shader binds
 * (names, decorations, types, constants, variables; SPIR-V 1.x, section 3 of
 * the specification for the numbers), so render.c checks uniform sizes and
 * texture bindings the same way on every backend.
 */
#include "bench/render/render_impl.h"

#include <glslang/Include/glslang_c_interface.h>
#include <glslang/Public/resource_limits_c.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *log_or(const char *a, const char *b)
{
	return a && a[0] ? a : b && b[0] ? b : "no log";
}

uint32_t *tb__glsl_to_spirv(char stage, const char *src, bool vulkan, size_t *word_count, char *err, size_t errlen)
{
	static bool initialised;
	if (!initialised)
		initialised = glslang_initialize_process() != 0;
	const char *stage_name = stage == 'v' ? "vertex" : "fragment";
	int messages = GLSLANG_MSG_SPV_RULES_BIT | (vulkan ? GLSLANG_MSG_VULKAN_RULES_BIT : 0);
	const glslang_input_t input = {
		.language = GLSLANG_SOURCE_GLSL,
		.stage = stage == 'v' ? GLSLANG_STAGE_VERTEX : GLSLANG_STAGE_FRAGMENT,
		.client = vulkan ? GLSLANG_CLIENT_VULKAN : GLSLANG_CLIENT_OPENGL,
		.client_version = vulkan ? GLSLANG_TARGET_VULKAN_1_1 : GLSLANG_TARGET_OPENGL_450,
		.target_language = GLSLANG_TARGET_SPV,
		.target_language_version = vulkan ? GLSLANG_TARGET_SPV_1_3 : GLSLANG_TARGET_SPV_1_0,
		.code = src,
		.default_version = 450,
		.default_profile = GLSLANG_NO_PROFILE,
		.messages = (glslang_messages_t)messages,
		.resource = glslang_default_resource(),
	};
	*word_count = 0;
	if (errlen)
		err[0] = 0;
	if (!initialised || (stage != 'v' && stage != 'f')) {
		snprintf(err, errlen, "%s shader: glslang cannot start (stage '%c')", stage_name, stage);
		return NULL;
	}
	glslang_shader_t *shader = glslang_shader_create(&input);
	glslang_program_t *program = NULL;
	uint32_t *words = NULL;
	if (!shader) {
		snprintf(err, errlen, "%s shader: glslang_shader_create failed", stage_name);
		return NULL;
	}
	if (!glslang_shader_preprocess(shader, &input) || !glslang_shader_parse(shader, &input)) {
		snprintf(err, errlen, "%s shader does not compile: %s", stage_name,
			 log_or(glslang_shader_get_info_log(shader), glslang_shader_get_info_debug_log(shader)));
		goto done;
	}
	program = glslang_program_create();
	glslang_program_add_shader(program, shader);
	if (!glslang_program_link(program, messages)) {
		snprintf(err, errlen, "%s shader does not link: %s", stage_name,
			 log_or(glslang_program_get_info_log(program), glslang_program_get_info_debug_log(program)));
		goto done;
	}
	glslang_program_SPIRV_generate(program, input.stage);
	size_t n = glslang_program_SPIRV_get_size(program);
	const char *msg = glslang_program_SPIRV_get_messages(program);
	if (n == 0 || !(words = malloc(n * sizeof *words))) {
		snprintf(err, errlen, "%s shader: no SPIR-V generated: %s", stage_name, log_or(msg, NULL));
		goto done;
	}
	glslang_program_SPIRV_get(program, words);
	*word_count = n;
done:
	for (size_t len = strlen(err); len > 0 && (err[len - 1] == '\n' || err[len - 1] == ' '); len--)
		err[len - 1] = 0; /* the logs end in blank lines */
	if (program)
		glslang_program_delete(program);
	glslang_shader_delete(shader);
	return words;
}

/* --- reflection ----------------------------------------------------------- */

/* The opcodes, decorations, storage classes and dimensions read here. */
enum {
	SPV_MAGIC = 0x07230203,
	OP_NAME = 5,
	OP_TYPE_INT = 21,
	OP_TYPE_FLOAT = 22,
	OP_TYPE_VECTOR = 23,
	OP_TYPE_MATRIX = 24,
	OP_TYPE_IMAGE = 25,
	OP_TYPE_SAMPLER = 26,
	OP_TYPE_SAMPLED_IMAGE = 27,
	OP_TYPE_ARRAY = 28,
	OP_TYPE_RUNTIME_ARRAY = 29,
	OP_TYPE_STRUCT = 30,
	OP_TYPE_POINTER = 32,
	OP_CONSTANT = 43,
	OP_VARIABLE = 59,
	OP_DECORATE = 71,
	OP_MEMBER_DECORATE = 72,
	DEC_BLOCK = 2,
	DEC_BUFFER_BLOCK = 3,
	DEC_ROW_MAJOR = 4,
	DEC_ARRAY_STRIDE = 6,
	DEC_MATRIX_STRIDE = 7,
	DEC_BINDING = 33,
	DEC_SET = 34,
	DEC_OFFSET = 35,
	SC_UNIFORM_CONSTANT = 0,
	SC_UNIFORM = 2,
	SC_STORAGE_BUFFER = 12,
	DIM_2D = 1,
	DIM_CUBE = 3,
	MAX_MEMBERS = 64,
};

/* What the reflection keeps of each id. */
typedef struct spv_id {
	uint16_t op;            /* the instruction that defined it (0: none yet) */
	uint32_t a, b, c, e;    /* its first operands after the result id */
	const uint32_t *members; /* OpTypeStruct: member type ids */
	uint32_t nmembers;
	uint32_t binding, set, array_stride;
	bool has_binding, block, buffer_block;
	const char *name;       /* OpName's literal (inside the words) */
	size_t name_len;
	uint32_t member_offset[MAX_MEMBERS], member_matrix_stride[MAX_MEMBERS];
	bool member_row_major[MAX_MEMBERS];
} spv_id;

static void copy_name(char *dst, size_t n, const spv_id *id)
{
	size_t len = id->name && id->name_len < n ? id->name_len : 0;
	memcpy(dst, id->name ? id->name : "", len);
	dst[len] = 0;
}

/* Bytes a value of type t spans in a block (std140 offsets and strides as
 * decorated); matrix_stride and row_major: the decorations of the member
 * holding it. 0 for a type it does not know. */
static size_t type_size(const spv_id *ids, uint32_t bound, uint32_t t, uint32_t matrix_stride, bool row_major,
			int depth)
{
	if (t >= bound || depth > 16)
		return 0;
	const spv_id *d = &ids[t];
	switch (d->op) {
	case OP_TYPE_INT:
	case OP_TYPE_FLOAT: return d->a / 8;
	case OP_TYPE_VECTOR: return d->b * type_size(ids, bound, d->a, 0, false, depth + 1);
	case OP_TYPE_MATRIX: {
		/* a: column type, b: columns; row major strides the rows */
		uint32_t rows = d->a < bound ? ids[d->a].b : 0;
		return (size_t)matrix_stride * (row_major ? rows : d->b);
	}
	case OP_TYPE_ARRAY: {
		uint32_t len = d->b < bound && ids[d->b].op == OP_CONSTANT ? ids[d->b].b : 0;
		return (size_t)len * d->array_stride;
	}
	case OP_TYPE_STRUCT: {
		size_t end = 0;
		for (uint32_t m = 0; m < d->nmembers && m < MAX_MEMBERS; m++) {
			size_t e = d->member_offset[m] + type_size(ids, bound, d->members[m],
								   d->member_matrix_stride[m], d->member_row_major[m],
								   depth + 1);
			end = e > end ? e : end;
		}
		return end;
	}
	default: return 0;
	}
}

bool tb__spirv_reflect(const uint32_t *words, size_t count, tb__spirv_info *info, char *err, size_t errlen)
{
	memset(info, 0, sizeof *info);
	if (count < 5 || words[0] != SPV_MAGIC) {
		snprintf(err, errlen, "not SPIR-V (%zu words)", count);
		return false;
	}
	uint32_t bound = words[3];
	if (bound == 0 || bound > (1u << 22)) {
		snprintf(err, errlen, "SPIR-V id bound %u out of range", bound);
		return false;
	}
	spv_id *ids = calloc(bound, sizeof *ids);
	if (!ids) {
		snprintf(err, errlen, "out of memory for %u SPIR-V ids", bound);
		return false;
	}
	bool ok = true;
	for (size_t i = 5; i < count && ok;) {
		uint32_t n = words[i] >> 16, op = words[i] & 0xffff;
		if (n == 0 || i + n > count) {
			snprintf(err, errlen, "SPIR-V instruction at word %zu runs past the end", i);
			ok = false;
			break;
		}
		const uint32_t *w = words + i;
		uint32_t res = 0; /* the id an instruction defines, at w[1] or (with a result type) w[2] */
		switch (op) {
		case OP_NAME:
			if (n >= 3 && w[1] < bound) {
				ids[w[1]].name = (const char *)(w + 2);
				ids[w[1]].name_len = strnlen((const char *)(w + 2), (n - 2) * 4);
			}
			break;
		case OP_DECORATE:
			if (n >= 3 && w[1] < bound) {
				spv_id *d = &ids[w[1]];
				uint32_t v = n >= 4 ? w[3] : 0;
				if (w[2] == DEC_BLOCK)
					d->block = true;
				else if (w[2] == DEC_BUFFER_BLOCK)
					d->buffer_block = true;
				else if (w[2] == DEC_ARRAY_STRIDE)
					d->array_stride = v;
				else if (w[2] == DEC_BINDING)
					d->binding = v, d->has_binding = true;
				else if (w[2] == DEC_SET)
					d->set = v;
			}
			break;
		case OP_MEMBER_DECORATE:
			if (n >= 4 && w[1] < bound && w[2] < MAX_MEMBERS) {
				spv_id *d = &ids[w[1]];
				uint32_t v = n >= 5 ? w[4] : 0;
				if (w[3] == DEC_OFFSET)
					d->member_offset[w[2]] = v;
				else if (w[3] == DEC_MATRIX_STRIDE)
					d->member_matrix_stride[w[2]] = v;
				else if (w[3] == DEC_ROW_MAJOR)
					d->member_row_major[w[2]] = true;
			}
			break;
		case OP_TYPE_INT:
		case OP_TYPE_FLOAT:
		case OP_TYPE_VECTOR:
		case OP_TYPE_MATRIX:
		case OP_TYPE_IMAGE:
		case OP_TYPE_SAMPLER:
		case OP_TYPE_SAMPLED_IMAGE:
		case OP_TYPE_ARRAY:
		case OP_TYPE_RUNTIME_ARRAY:
		case OP_TYPE_STRUCT:
		case OP_TYPE_POINTER:
			res = n >= 2 ? w[1] : 0;
			if (res && res < bound) {
				spv_id *d = &ids[res];
				d->op = (uint16_t)op;
				d->a = n >= 3 ? w[2] : 0;
				d->b = n >= 4 ? w[3] : 0;
				d->c = n >= 5 ? w[4] : 0;
				d->e = n >= 6 ? w[5] : 0;
				if (op == OP_TYPE_STRUCT) {
					d->members = w + 2;
					d->nmembers = n - 2;
				}
			}
			break;
		case OP_CONSTANT:
		case OP_VARIABLE:
			res = n >= 3 ? w[2] : 0;
			if (res && res < bound) {
				spv_id *d = &ids[res];
				d->op = (uint16_t)op;
				d->a = w[1];                /* result type */
				d->b = n >= 4 ? w[3] : 0;   /* constant's low word / variable's storage class */
			}
			break;
		default: break;
		}
		i += n;
	}
	/* The variables: uniform blocks, sampled textures, anything else bound. */
	for (uint32_t v = 1; v < bound && ok; v++) {
		const spv_id *var = &ids[v];
		if (var->op != OP_VARIABLE || (var->b != SC_UNIFORM && var->b != SC_UNIFORM_CONSTANT &&
					       var->b != SC_STORAGE_BUFFER))
			continue;
		uint32_t ptr = var->a;
		uint32_t t = ptr < bound && ids[ptr].op == OP_TYPE_POINTER ? ids[ptr].b : 0;
		if (t >= bound || !t)
			continue;
		char name[64];
		copy_name(name, sizeof name, var);
		if (!name[0] && ids[t].op == OP_TYPE_STRUCT)
			copy_name(name, sizeof name, &ids[t]);
		const spv_id *type = &ids[t];
		if (var->b == SC_UNIFORM_CONSTANT && type->op != OP_TYPE_SAMPLED_IMAGE) {
			if (type->op == OP_TYPE_IMAGE || type->op == OP_TYPE_SAMPLER || type->op == OP_TYPE_ARRAY) {
				snprintf(err, errlen, "'%s' at binding %u is a %s; render.h binds combined samplers "
					 "(sampler2D, samplerCube) and one uniform block only", name, var->binding,
					 type->op == OP_TYPE_ARRAY ? "sampler array" : "separate image or sampler");
				ok = false;
			}
			continue;
		}
		if (var->b == SC_STORAGE_BUFFER || (var->b == SC_UNIFORM && type->buffer_block)) {
			snprintf(err, errlen, "'%s' at binding %u is a storage buffer; render.h binds one uniform "
				 "block and combined samplers only", name, var->binding);
			ok = false;
			continue;
		}
		if (info->count == TB__SPIRV_MAX_RESOURCES) {
			snprintf(err, errlen, "more than %d uniform blocks and samplers", TB__SPIRV_MAX_RESOURCES);
			ok = false;
			continue;
		}
		tb__spirv_resource *r = &info->res[info->count++];
		r->set = (int)var->set;
		r->binding = var->has_binding ? (int)var->binding : -1;
		snprintf(r->name, sizeof r->name, "%s", name);
		if (type->op == OP_TYPE_SAMPLED_IMAGE) {
			const spv_id *img = type->a < bound ? &ids[type->a] : NULL;
			/* OpTypeImage: a sampled type, b Dim, c depth, e arrayed */
			bool plain = img && img->op == OP_TYPE_IMAGE && !img->e;
			r->sampler = true;
			r->type = plain && img->b == DIM_2D ? TB_TEXTURE_2D
				  : plain && img->b == DIM_CUBE ? TB_TEXTURE_CUBE : TB_TEXTURE_DEFAULT;
		} else {
			r->size = type_size(ids, bound, t, 0, false, 0);
		}
	}
	free(ids);
	return ok;
}
