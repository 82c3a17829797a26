#version 330 core
#include "color.glsl"
// Two of the four time-of-day cube maps blended by u_blend (BLEND 0: just the first, one tap),
// the sun and moon discs where the light comes from, a halo round the sun, and a band above
// the horizon that fades into the fog colour so distant terrain melts into the sky.
#ifndef BLEND
#define BLEND 1
#endif

in vec3 v_dir;
flat in vec3 v_fog;

uniform samplerCube u_sky_a;
uniform samplerCube u_sky_b;
uniform float u_blend;
uniform vec3 u_to_sun;   // in the sky's frame, like v_dir
uniform vec3 u_to_moon;
uniform vec3 u_sun_disc; // linear colours; zero hides them
uniform vec3 u_moon_disc;
uniform vec3 u_glow;

const float SUN_INNER = 0.99985; // cos of the disc radius (about 1 degree)
const float SUN_OUTER = 0.99955;
const float MOON_INNER = 0.99988;
const float MOON_OUTER = 0.99970;
const float FOG_TOP = 0.12;     // sin of the elevation where the fog band ends (about 7 degrees)

out vec4 out_color;

void main() {
    vec3 d = normalize(v_dir);
#if BLEND
    vec3 sky = mix(texture(u_sky_a, v_dir).rgb, texture(u_sky_b, v_dir).rgb, u_blend);
#else
    vec3 sky = texture(u_sky_a, v_dir).rgb;
#endif
    float to_sun = dot(d, u_to_sun);
    float halo = max(to_sun, 0.0);
    halo *= halo;  // ^2
    halo *= halo;  // ^4
    float core = halo * halo;  // ^8
    core *= core;  // ^16
    core *= core;  // ^32
    sky += u_glow * (0.35 * halo + core);
    sky += u_sun_disc * smoothstep(SUN_OUTER, SUN_INNER, to_sun);
    sky = mix(sky, u_moon_disc, smoothstep(MOON_OUTER, MOON_INNER, dot(d, u_to_moon)));
    float fog = 1.0 - smoothstep(0.0, FOG_TOP, d.y);
    out_color = encode_output(mix(sky, v_fog, fog), 1.0);
}
