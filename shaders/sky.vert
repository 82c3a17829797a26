#version 330 core
#include "color.glsl"
#include "sky.glsl"
// The sky dome: the half of a unit sphere above the horizon, around the camera and drawn at
// infinity (w written into z, so depth 1.0): it only fills pixels nothing else drew. Below
// the horizon the sky is the fog colour the scene was cleared to, so nothing is drawn there.
// u_sky_view_projection has no camera translation and includes the sky's rotation; v_dir
// and u_to_sun are in the sky's own frame. The smooth terms (the halo round the sun and the
// fog band) are worked out per vertex: the dome's rings are close enough for that, and every
// instruction saved per pixel counts on a CPU rasteriser.
in vec3 in_position;

uniform mat4 u_sky_view_projection;
uniform vec3 u_fog_color;
uniform vec3 u_to_sun;
uniform vec3 u_glow;

out vec3 v_dir;
out vec4 v_glow_fog;  // rgb: the sun's halo (linear), a: how much the fog covers the sky
flat out vec3 v_fog;

void main() {
    v_dir = in_position;
    v_fog = srgb_to_linear(u_fog_color);
    float halo = max(dot(in_position, u_to_sun), 0.0);
    halo *= halo;
    halo *= halo;  // ^4: a wide, faint glow
    float inner = halo * halo;
    inner *= inner;  // ^16
    v_glow_fog = vec4(u_glow * (0.35 * halo + 0.65 * inner), sky_fog(in_position.y));
    // The sky is infinitely far: a water clip plane never cuts it (its reflection is the sky).
    gl_ClipDistance[0] = 1.0;
    gl_Position = (u_sky_view_projection * vec4(in_position, 1.0)).xyww;
}
