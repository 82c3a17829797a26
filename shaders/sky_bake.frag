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
uniform float u_overcast;  // 0-1: cloud cover greying the sky towards the fog (weather)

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
    // Overcast: the sky's own brightness pattern (its clouds) kept, its colour and glow
    // washed into the fog's, and the whole dome darker towards the zenith under thick cloud.
    float brightness = dot(sky, vec3(0.2126, 0.7152, 0.0722));
    vec3 cover = u_fog_linear * (0.55 + 0.6 * brightness) * (1.0 - 0.25 * dir.y * u_overcast);
    sky = mix(sky + glow, cover, u_overcast);
    out_color = encode_output(mix(sky, u_fog_linear, sky_fog(dir.y)), 1.0);
}
