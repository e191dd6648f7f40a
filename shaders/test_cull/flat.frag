#version 450
// test_cull: the draw's colour.
layout(std140, binding = 0) uniform Params {
	vec4 color;
};
layout(location = 0) out vec4 frag;

void main()
{
	frag = color;
}
