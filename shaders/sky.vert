#version 330 core
// The sky dome: the half of a unit sphere above the horizon, around the camera and drawn at
// infinity (w written into z, so depth 1.0): it only fills pixels nothing else drew. Below
// the horizon the sky is the fog colour the scene was cleared to, so nothing is drawn there.
// u_sky_view_projection has no camera translation and includes the sky's rotation. Each
// vertex carries its place on the baked hemisphere map, the same place sky_bake.vert drew
// it at, so the map matches the dome triangle by triangle.
in vec3 in_position;

uniform mat4 u_sky_view_projection;

out vec2 v_uv;

void main() {
    v_uv = in_position.xz / (1.0 + in_position.y) * 0.5 + 0.5;
    // The sky is infinitely far: a water clip plane never cuts it (its reflection is the sky).
    gl_ClipDistance[0] = 1.0;
    gl_Position = (u_sky_view_projection * vec4(in_position, 1.0)).xyww;
}
