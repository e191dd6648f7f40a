/* spirv.c - GLSL to SPIR-V through glslang's C interface.
 *
 * One GLSL 450 source serves both APIs: for Vulkan it is compiled for a
 * Vulkan 1.1 client (SPIR-V 1.3), where glslang predefines VULKAN = 100; for
 * GL it is compiled as GL SPIR-V (ARB_gl_spirv, SPIR-V 1.0, GL_SPIRV = 100).
 * The output equals `glslangValidator -V` / `-G`.
 */
#include "render.h"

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
