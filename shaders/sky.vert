#version 330 core
#include "color.glsl"
// The skybox: a unit cube around the camera, drawn at infinity (depth 1.0 by writing w into
// z), so it only fills the pixels nothing else drew. u_sky_view_projection has no camera
// translation and includes the sky's rotation; v_dir is the direction in the sky's own frame.
in vec3 in_position;

uniform mat4 u_sky_view_projection;
uniform vec3 u_fog_color;

out vec3 v_dir;
flat out vec3 v_fog;

void main() {
    v_dir = in_position;
    v_fog = srgb_to_linear(u_fog_color);
    // The sky is infinitely far: a water clip plane never cuts it (its reflection is the sky).
    gl_ClipDistance[0] = 1.0;
    gl_Position = (u_sky_view_projection * vec4(in_position, 1.0)).xyww;
}
