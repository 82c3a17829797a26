// Phong lighting shared by every lit shader. POINT_LIGHTS (0-4) is defined by the renderer
// for each variant, so the light loop has a constant bound and unrolls; SPECULAR 0 drops the
// highlights (a pow per light per pixel) for matte materials such as leaves and bark.
#ifndef POINT_LIGHTS
#define POINT_LIGHTS 0
#endif
#ifndef SPECULAR
#define SPECULAR 1
#endif
const int MAX_POINT_LIGHTS = 4;

uniform vec3 u_sun_direction;
uniform vec3 u_sun_color;
uniform float u_ambient;
uniform vec3 u_point_position[MAX_POINT_LIGHTS];
uniform vec3 u_point_color[MAX_POINT_LIGHTS];
uniform vec3 u_point_attenuation[MAX_POINT_LIGHTS];

// Diffuse and specular light reaching a surface; specular is kept apart so the caller can add
// it on top of the texture colour instead of tinting it.
// ``sun_light`` (0-1) scales the sun's share: the shadow term, 1 where nothing blocks it.
void phong_shadowed(vec3 normal, vec3 to_eye, vec3 world_pos, float shine_damper,
                    float reflectivity, float sun_light, out vec3 diffuse, out vec3 specular) {
    vec3 n = normalize(normal);
    vec3 to_sun = normalize(-u_sun_direction);
    // The shadow term scales scalars, not colours: a multiply a pixel, not three.
    diffuse = u_sun_color * (max(dot(n, to_sun), 0.0) * sun_light);
    specular = vec3(0.0);
#if SPECULAR
    float highlight = pow(max(dot(n, normalize(to_sun + to_eye)), 0.0), shine_damper * 4.0);
    specular = u_sun_color * (highlight * sun_light);
#endif
    for (int i = 0; i < POINT_LIGHTS; ++i) {
        vec3 to_light = u_point_position[i] - world_pos;
        float dist = length(to_light);
        vec3 l = to_light / max(dist, 1e-4);
        vec3 att = u_point_attenuation[i];
        float falloff = 1.0 / (att.x + att.y * dist + att.z * dist * dist);
        vec3 light = u_point_color[i] * falloff;
        diffuse += light * max(dot(n, l), 0.0);
#if SPECULAR
        specular += light * pow(max(dot(n, normalize(l + to_eye)), 0.0), shine_damper * 4.0);
#endif
    }
    diffuse = max(diffuse, vec3(u_ambient));
    specular *= reflectivity;
}

void phong(vec3 normal, vec3 to_eye, vec3 world_pos, float shine_damper, float reflectivity,
           out vec3 diffuse, out vec3 specular) {
    phong_shadowed(normal, to_eye, world_pos, shine_damper, reflectivity, 1.0, diffuse, specular);
}

// The point lights' diffuse light alone: for matte ground lit by the sun elsewhere (per
// vertex), where a highlight's pow per light per pixel would show as nothing.
vec3 point_diffuse(vec3 n, vec3 world_pos) {
    vec3 diffuse = vec3(0.0);
    for (int i = 0; i < POINT_LIGHTS; ++i) {
        vec3 to_light = u_point_position[i] - world_pos;
        float dist = length(to_light);
        vec3 att = u_point_attenuation[i];
        float falloff = 1.0 / (att.x + att.y * dist + att.z * dist * dist);
        diffuse += u_point_color[i] * (falloff * max(dot(n, to_light), 0.0) / max(dist, 1e-4));
    }
    return diffuse;
}
