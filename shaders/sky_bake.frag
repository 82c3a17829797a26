#version 330 core
#include "color.glsl"
#include "sky.glsl"
// The sky as the dome shows it, baked into a 2D map whenever the time of day has moved it
// (about every half second): two of the four time-of-day cube maps mixed by u_blend (or one,
// BLEND 0), the glow round the sun, faded into the fog colour towards the horizon, and
// already display-encoded, so the dome's every pixel is one plain 2D tap. The map is laid
// out by sky_bake.vert; outside the horizon's circle it keeps the fog colour it was
// cleared to.
#ifndef BLEND
#define BLEND 1
#endif

in vec3 v_dir;

uniform samplerCube u_sky_a;
uniform samplerCube u_sky_b;
uniform float u_blend;
uniform vec3 u_fog_linear;
uniform vec3 u_to_sun;  // in the sky's frame
uniform vec3 u_glow;

out vec4 out_color;

void main() {
    vec3 dir = normalize(v_dir);
#if BLEND
    vec3 sky = mix(texture(u_sky_a, dir).rgb, texture(u_sky_b, dir).rgb, u_blend);
#else
    vec3 sky = texture(u_sky_a, dir).rgb;
#endif
    float halo = max(dot(dir, u_to_sun), 0.0);
    halo *= halo;
    halo *= halo;  // ^4: a wide, faint glow
    float inner = halo * halo;
    inner *= inner;  // ^16
    vec3 glow = u_glow * (0.35 * halo + 0.65 * inner);
    out_color = encode_output(mix(sky + glow, u_fog_linear, sky_fog(dir.y)), 1.0);
}
