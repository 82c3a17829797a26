// Distance fog for vertex shaders: computed per vertex and interpolated, as the seed does;
// per-fragment exp/pow would cost a full-screen pass's worth of time on a CPU rasteriser.
uniform float u_fog_density;
uniform float u_fog_gradient;

// 1 near the camera, 0 where the fog hides everything (exponential fog with a gradient).
float fog_visibility(float view_distance) {
    return clamp(exp(-pow(view_distance * u_fog_density, u_fog_gradient)), 0.0, 1.0);
}
