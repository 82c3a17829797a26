// The world's wind (engine/wind.py, Wind.at): a steady wind whose strength gusts travel
// downwind as a pattern of sines. The same formula as the numpy one, from the same uniforms,
// so particles on the CPU and vegetation here lean alike at one place and time.
uniform vec2 u_wind_direction;  // unit (x, z): where it blows to
uniform vec3 u_wind;  // strength (m/s), gustiness [0, 1], gust scale (m)
uniform float u_wind_time;  // seconds

float wind_gust(vec2 xz) {
    vec2 d = u_wind_direction;
    float along = (dot(xz, d) - u_wind.x * u_wind_time) / u_wind.z;
    float across = (xz.y * d.x - xz.x * d.y) / u_wind.z;
    float wave = 0.6 * sin(along + 0.7 * across);
    wave += 0.4 * sin(2.3 * along - 1.9 * across);
    return 1.0 + u_wind.y * wave;
}

// The wind's velocity (x, z) in m/s at ``xz``.
vec2 wind_at(vec2 xz) {
    return u_wind_direction * (u_wind.x * wind_gust(xz));
}

// A vertex of swaying vegetation moved by the wind: ``bend`` (0 at the root, 1 at the
// reference height; squared so a trunk curves) leans it downwind by ``reach`` metres per m/s of wind, and a
// flutter of ``flutter`` metres per m/s shakes it with the instance's ``phase``. The bend
// keeps the vertex's height above the root roughly (it drops as it leans), so a tree does
// not stretch.
vec3 sway(vec3 world, vec3 root, float bend, float reach, float flutter, float phase) {
    vec2 wind = wind_at(root.xz);
    float speed = length(wind);
    float lean = bend * bend * reach;
    float shake = flutter * bend * speed
        * sin(u_wind_time * (2.1 + 0.35 * speed) + phase + dot(world.xz, vec2(1.7, 2.3)));
    vec2 side = vec2(-u_wind_direction.y, u_wind_direction.x);
    vec2 offset = wind * lean + (u_wind_direction * 0.6 + side) * shake;
    float height = max(world.y - root.y, 0.0);
    float drop = height - sqrt(max(height * height - dot(offset, offset), 0.0));
    return world + vec3(offset.x, -drop, offset.y);
}
