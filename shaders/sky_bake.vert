#version 330 core
// The sky bake: one triangle over the whole hemisphere map (see sky_bake.frag).
const vec2 CORNERS[3] = vec2[3](vec2(-1.0, -1.0), vec2(3.0, -1.0), vec2(-1.0, 3.0));

out vec2 v_disk;  // -1..1 across the map: the stereographic plane of the upper hemisphere

void main() {
    v_disk = CORNERS[gl_VertexID];
    gl_ClipDistance[0] = 1.0;  // baked inside scene passes, which clip at water planes
    gl_Position = vec4(CORNERS[gl_VertexID], 0.0, 1.0);
}
