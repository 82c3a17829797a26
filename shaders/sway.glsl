// Swaying instanced vegetation (the SWAY variant of entity.vert and shadow_depth.vert): a
// mesh vertex bent by the wind (wind.glsl), by its height over the mesh's.
#include "wind.glsl"
uniform vec2 u_sway_span;  // the y bending starts from and the height it is measured over
uniform vec2 u_sway;  // the material's sway and flutter: metres at the top per m/s

// A per-instance phase in [0, 2 pi) from where the instance stands.
float instance_phase(vec3 root) {
    return fract(dot(root.xz, vec2(0.7548, 0.5698))) * 6.28318530718;
}

vec3 sway_vertex(vec3 world, mat4 model, float mesh_y) {
    vec3 root = model[3].xyz;
    float scale = length(model[1].xyz);
    float bend = clamp((mesh_y - u_sway_span.x) / u_sway_span.y, 0.0, 1.5);
    return sway(world, root, bend, u_sway.x * scale, u_sway.y * scale, instance_phase(root));
}
