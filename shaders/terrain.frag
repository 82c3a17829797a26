#version 330 core
// Blend-map texturing: the map's red, green and blue choose three layers, what they leave
// (black) the background layer; each layer tiles in world units. At most five texture taps a
// pixel (the map and four layers), and only the background one without a blend map; chunks
// within the shadow distance add the shadow map's taps.
// Variants by define: BLEND_MAP (0/1), FAR (0/1: the coloured layers in their average
// colour, for distant chunks), PIXEL_LIGHTING (0/1: point lights per pixel, diffuse only, on
// the sun's per-vertex light; see terrain.vert), POINT_LIGHTS,
// SHADOW_CASCADES and SHADOW_TAPS (see shadows.glsl).
#ifndef BLEND_MAP
#define BLEND_MAP 1
#endif
#ifndef FAR
#define FAR 0
#endif
#ifndef PIXEL_LIGHTING
#define PIXEL_LIGHTING 0
#endif
#include "color.glsl"
#include "shadows.glsl"
#if PIXEL_LIGHTING
#include "lighting.glsl"
#endif

in vec3 v_world_pos;
in vec2 v_blend_uv;
in float v_visibility;
#if PIXEL_LIGHTING
in vec3 v_normal;
#else
uniform float u_ambient;  // lighting.glsl declares it in the PIXEL_LIGHTING variant
#endif
in vec3 v_diffuse;
in vec3 v_specular;

uniform sampler2D u_blend_map;
uniform sampler2D u_background;
uniform sampler2D u_red;
uniform sampler2D u_green;
uniform sampler2D u_blue;
uniform vec4 u_tile_inverse;  // repeats per world unit: background, red, green, blue
uniform vec3 u_layer_mean[3];  // average linear colour of the red, green and blue layers
uniform vec3 u_fog_linear;     // the fog colour, already decoded to linear light

out vec4 out_color;

// Layers a little sharper than their mip level (QualitySettings.ground_sharpness, -0.75 by
// default): with no anisotropic filtering (a CPU rasteriser's cost), ground seen at a
// grazing angle takes the mip its long axis needs and blurs across; three quarters of a
// level back keeps it crisp, the noisy textures hiding what aliasing that lets in.
uniform float u_layer_bias;
// Weather (engine.weather): wet ground is darker and glossier (water fills the pores and
// films the surface), settled snow whitens it. Both 0 in dry, clear weather.
uniform float u_wetness;
uniform float u_snow_cover;
const vec3 SNOW_ALBEDO = vec3(0.8, 0.82, 0.86);

vec3 albedo_at(vec2 xz) {
#if BLEND_MAP
    vec3 weights = texture(u_blend_map, v_blend_uv).rgb;
    float background = clamp(1.0 - weights.r - weights.g - weights.b, 0.0, 1.0);
    vec3 albedo = texture(u_background, xz * u_tile_inverse.x, u_layer_bias).rgb * background;
#if FAR
    albedo += mat3(u_layer_mean[0], u_layer_mean[1], u_layer_mean[2]) * weights;
#else
    albedo += texture(u_red, xz * u_tile_inverse.y, u_layer_bias).rgb * weights.r
            + texture(u_green, xz * u_tile_inverse.z, u_layer_bias).rgb * weights.g
            + texture(u_blue, xz * u_tile_inverse.w, u_layer_bias).rgb * weights.b;
#endif
    return albedo;
#else
    return texture(u_background, xz * u_tile_inverse.x, u_layer_bias).rgb;
#endif
}

void main() {
    vec3 albedo = albedo_at(v_world_pos.xz);
    // Snow keeps a trace of the ground's pattern (thin over dark patches), so it is not flat.
    vec3 snow = SNOW_ALBEDO * (0.7 + 1.2 * dot(albedo, vec3(0.333)));
    albedo = mix(albedo * (1.0 - 0.45 * u_wetness), snow, u_snow_cover * 0.8);
    float gloss = 1.0 + 2.5 * u_wetness * (1.0 - u_snow_cover);
    float sun = sun_visibility();
#if SHADOW_CASCADES > 0
    // The sun lit per vertex; v_diffuse is its light over ambient (terrain.vert), which is
    // all that shadow takes away.
    vec3 light = u_ambient + v_diffuse * sun;
    vec3 specular = v_specular * sun;
#else
    vec3 light = v_diffuse;
    vec3 specular = v_specular;
#endif
#if PIXEL_LIGHTING
    light += point_diffuse(normalize(v_normal), v_world_pos);
#endif
    vec3 lit = albedo * light + specular * gloss;
    vec3 color = mix(u_fog_linear, lit, v_visibility);
    out_color = encode_output(color, 1.0);
}
