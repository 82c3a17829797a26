#version 330 core
#include "color.glsl"
// Two of the four time-of-day cube maps mixed by u_blend, or one (BLEND 0: a single tap),
// plus the halo, faded into the fog colour near the horizon.
#ifndef BLEND
#define BLEND 1
#endif

in vec3 v_dir;
in vec4 v_glow_fog;
flat in vec3 v_fog;

uniform samplerCube u_sky_a;
uniform samplerCube u_sky_b;
uniform float u_blend;

out vec4 out_color;

void main() {
#if BLEND
    vec3 sky = mix(texture(u_sky_a, v_dir).rgb, texture(u_sky_b, v_dir).rgb, u_blend);
#else
    vec3 sky = texture(u_sky_a, v_dir).rgb;
#endif
    out_color = encode_output(mix(sky + v_glow_fog.rgb, v_fog, v_glow_fog.a), 1.0);
}
