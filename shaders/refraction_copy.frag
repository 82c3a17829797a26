#version 330 core
// What lies under the water, for its refraction: the opaque scene's colour and depth copied
// texel for texel into textures the water pass can sample while it draws into the scene.
// Drawn, where a blit would be a copy by the CPU that first waits for the rasteriser to
// finish the whole scene; the depth goes into a float colour target (a depth texture read
// as .r gives the same number).
uniform sampler2D u_color;
uniform sampler2D u_depth;

layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth;

void main() {
    ivec2 texel = ivec2(gl_FragCoord.xy);
    out_color = texelFetch(u_color, texel, 0);
    out_depth = texelFetch(u_depth, texel, 0).r;
}
