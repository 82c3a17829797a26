// Level-of-detail cross-fade, vertex side. An instance in a band where two levels of detail
// meet (a mesh and its stand-in, a stand-in and its impostor) is drawn by both, each
// dithering away the pixels the other draws, so it changes level without a pop.
// u_lod_edges: (lower edge, upper edge) in metres of bounds gap from the eye, and the bands'
// width as a fraction of their edge's distance; this level fades in across the lower edge
// and out across the upper one.
uniform vec3 u_lod_edges;

// (past the lower edge, past the upper edge), each 0..1 across its band: the dither keeps
// pixels whose threshold is below the first and not below the second.
vec2 lod_fade(vec3 centre, float radius, vec3 eye) {
    float gap = length(centre - eye) - radius;
    vec2 past = (vec2(gap) - u_lod_edges.xy) / (abs(u_lod_edges.xy) * u_lod_edges.z) + 0.5;
    return clamp(past, 0.0, 1.0);
}
