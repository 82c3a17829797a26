#version 330 core
#include "fog.glsl"
// Camera-facing quads, one instance a particle: the corner is turned by the particle's
// rotation in the view plane and scaled by its size; the atlas frame and the next one are
// both looked up, for the fragment shader to blend.
in vec2 in_corner;  // (+-0.5, +-0.5)
in vec3 in_centre;
in float in_size;
in float in_rotation;
in vec4 in_color;  // sRGB multipliers, alpha
in vec2 in_frame;  // atlas frame, blend towards the next

uniform mat4 u_view_projection;
uniform mat4 u_view;
uniform vec4 u_clip_plane;
uniform vec2 u_atlas;  // rows, columns
uniform vec3 u_light;  // what lights the particles (linear): the sun and sky, or 1 if unlit

out vec2 v_uv0;
out vec2 v_uv1;
out float v_blend;
out vec4 v_color;
out float v_visibility;

vec2 atlas_cell(float index, vec2 uv) {
    float column = mod(index, u_atlas.y);
    float row = floor(index / u_atlas.y);  // row 0 is the image's top row
    return vec2((column + uv.x) / u_atlas.y, (u_atlas.x - row - 1.0 + uv.y) / u_atlas.x);
}

void main() {
    vec3 right = vec3(u_view[0][0], u_view[1][0], u_view[2][0]);
    vec3 up = vec3(u_view[0][1], u_view[1][1], u_view[2][1]);
    float c = cos(in_rotation);
    float s = sin(in_rotation);
    vec2 corner = vec2(c * in_corner.x - s * in_corner.y, s * in_corner.x + c * in_corner.y);
    vec4 world = vec4(in_centre + (right * corner.x + up * corner.y) * in_size, 1.0);
    gl_ClipDistance[0] = dot(world, u_clip_plane);
    vec2 uv = in_corner + 0.5;
    float last = u_atlas.x * u_atlas.y - 1.0;
    v_uv0 = atlas_cell(in_frame.x, uv);
    v_uv1 = atlas_cell(min(in_frame.x + 1.0, last), uv);
    v_blend = in_frame.y;
    v_color = vec4(pow(in_color.rgb, vec3(2.2)) * u_light, in_color.a);
    v_visibility = fog_visibility(length((u_view * world).xyz));
    gl_Position = u_view_projection * world;
}
