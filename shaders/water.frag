#version 330 core
// The water surface: five texture taps a pixel. Two of the wave map (DuDv in .rg, the
// matching normal's x and z in .ba; the second tap is bent by the first so the waves swirl
// rather than slide), one of the refraction depth, one each of the refraction and (variant
// REFLECTION 1) reflection colour.
//  - The scene under the surface comes from the refraction texture (the main pass's colour
//    before the water), bent by the waves; its depth gives the water's depth under each
//    pixel, which fades the water into the shore, calms the waves in the shallows and
//    tints deep water.
//  - The reflection is the scene from the camera mirrored under the surface, sampled with
//    the screen's y flipped. The Fresnel factor (per vertex, rippled by the waves) mixes the two: clear looking
//    straight down, a mirror at grazing angles. The normal map gives the sun's highlights.
// Variant PROBE: no shading at all, for the occlusion query of water hidden last frame.
// Colours are mixed in near-linear light: decoded with c*c and encoded with sqrt, an exact
// inverse pair (what shows through the shallows comes out unchanged) at a fraction of the
// cost of pow(). Uniform colours arrive already in that space (see passes/water.py).

#ifndef REFLECTION
#define REFLECTION 1
#endif

in vec2 v_uv;
in vec2 v_world_xz;
in vec3 v_half;
in float v_fresnel;
in vec2 v_fresnel_slope;
in float v_visibility;
in float v_view_depth;

uniform sampler2D u_waves;
uniform sampler2D u_refraction;
uniform sampler2D u_depth;
uniform sampler2D u_reflection;
uniform vec2 u_screen_inverse;   // 1 / the main target's size in pixels
uniform vec2 u_depth_params;     // (n f / (f - n), f / (f - n)): depth -> view distance
uniform vec4 u_reflection_rect;  // the part of the reflection texture drawn this frame
uniform float u_height_above;    // camera height over the surface (negative under it)
uniform float u_wave_offset;
uniform float u_wave_strength;
uniform vec3 u_deep_color;       // the tint as lit by the sun and sky
uniform vec3 u_highlight_color;  // sun colour times the tile's reflectivity
uniform vec3 u_fog;              // fog colour
uniform float u_murk_depth;
uniform float u_edge_softness;
uniform float u_shine;
uniform float u_rain;  // 0-1: how hard it rains (engine.weather); 0 skips the ripples
uniform float u_time;  // seconds, for the ripples

const float CALM_DEPTH = 1.2;        // metres of water under which waves bend light fully
const float NORMAL_FLATNESS = 2.0;   // > 1 tames the map's slopes for the highlights

out vec4 out_color;

vec3 decode(vec3 c) {
    return c * c;
}

// Rain on the surface: a grid of RIPPLE_CELL metre cells, each with a drop landing at a
// random point and time once a RIPPLE_PERIOD; its ring spreads to under half a cell and
// fades, so one cell lookup is enough. Two grids, offset, make the drops look random.
// Returns a slope (like the wave map's) added to the waves'; u_rain thins the drops out.
const float RIPPLE_CELL = 0.6;
const float RIPPLE_PERIOD = 0.9;

vec2 hash2(vec2 p) {
    p = vec2(dot(p, vec2(127.1, 311.7)), dot(p, vec2(269.5, 183.3)));
    return fract(sin(p) * 43758.5453);
}

vec2 ripple(vec2 xz, vec2 offset) {
    vec2 p = xz / RIPPLE_CELL + offset;
    vec2 cell = floor(p);
    vec2 r = hash2(cell);
    float t = fract(u_time / RIPPLE_PERIOD + r.x);
    float live = step(r.y, u_rain);  // a lighter rain lands in fewer cells
    vec2 to = p - cell - (0.25 + 0.5 * r);
    float d = length(to);
    float front = d - 0.4 * t;
    float ring = exp(-front * front * 900.0) * (1.0 - t) * live;
    return to / max(d, 1e-3) * (ring * 1.2);
}

#ifdef PROBE
// Depth-tested occlusion probe (colour and depth writes off): samples nothing.
void main() {
    out_color = vec4(0.0);
}
#else
void main() {
    vec2 screen = gl_FragCoord.xy * u_screen_inverse;
    float floor_z = u_depth_params.x / (u_depth_params.y - texture(u_depth, screen).r);
    // The floor lies on the same view ray, floor_z / surface_z times as far from the eye.
    float depth = max(u_height_above * (floor_z / v_view_depth - 1.0), 0.0);
    float calm = clamp(depth * (1.0 / CALM_DEPTH), 0.0, 1.0);

    vec2 drift = texture(u_waves, vec2(v_uv.x + u_wave_offset, v_uv.y)).rg * 0.1;
    vec4 waves = texture(u_waves, v_uv + vec2(drift.x, drift.y + u_wave_offset));
    vec2 rain = vec2(0.0);
    if (u_rain > 0.0) {
        rain = ripple(v_world_xz, vec2(0.0)) + ripple(v_world_xz, vec2(0.5, 0.37));
    }
    vec2 distortion = (waves.rg * 2.0 - 1.0 + rain * 0.5) * (u_wave_strength * calm);

    vec3 refraction = decode(texture(u_refraction, screen + distortion).rgb);
    vec3 color = mix(refraction, u_deep_color, depth / (depth + u_murk_depth));
#if REFLECTION
    vec2 reflect_uv = clamp(vec2(screen.x, 1.0 - screen.y) + distortion,
                            u_reflection_rect.xy, u_reflection_rect.zw);
    vec2 slope = waves.ba * 2.0 - 1.0 + rain;
    float fresnel = clamp(v_fresnel + dot(v_fresnel_slope, slope), 0.0, 1.0);
    color = mix(color, decode(texture(u_reflection, reflect_uv).rgb), fresnel);
#else
    vec2 slope = waves.ba * 2.0 - 1.0 + rain;
#endif
    vec3 normal = normalize(vec3(slope.x, NORMAL_FLATNESS, slope.y));
    float highlight = pow(max(dot(normal, normalize(v_half)), 0.0), u_shine);
    color += u_highlight_color * (highlight * calm);
    color = mix(u_fog, color, v_visibility);
    // At the shore the water thins to nothing: fade into the ground beneath.
    color = mix(refraction, color, clamp(depth / u_edge_softness, 0.0, 1.0));
    out_color = vec4(sqrt(max(color, vec3(0.0))), 1.0);
}
#endif
