"""GLSL programs of the renderer: lit scene (colour + metric depth + mask), sky, shadow depth."""

SCENE_VERTEX = """
#version 330
uniform mat4 clip_from_world;
uniform mat4 camera_from_world;
in vec3 in_position;
in vec3 in_normal;
in vec3 in_color;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_color;
out float v_depth;
void main() {
    vec4 world = vec4(in_position, 1.0);
    v_world = in_position;
    v_normal = in_normal;
    v_color = in_color;
    // Optical z is affine over a triangle, so its perspective-correct interpolation is the exact depth
    // of the triangle's plane at the pixel centre: no depth-buffer linearisation error.
    v_depth = (camera_from_world * world).z;
    gl_Position = clip_from_world * world;
}
"""

SCENE_FRAGMENT = """
#version 330
uniform vec3 camera_position;
uniform vec3 to_sun;
uniform vec3 sun_color;
uniform vec3 ambient_color;
uniform bool checker;
uniform vec3 checker_a;
uniform vec3 checker_b;
uniform float checker_size;
// Two shadow maps: the static scene's (rendered once) and the dynamic meshes' (every frame, fitted
// tightly around them, so the person's shadow is sharp and cheap).
uniform bool static_shadows;
uniform sampler2DShadow static_shadow_map;
uniform mat4 static_sun_clip_from_world;
uniform float static_normal_offset;
uniform bool dynamic_shadows;
uniform sampler2DShadow dynamic_shadow_map;
uniform mat4 dynamic_sun_clip_from_world;
uniform float dynamic_normal_offset;
uniform float mask_id;
in vec3 v_world;
in vec3 v_normal;
in vec3 v_color;
in float v_depth;
layout(location = 0) out vec4 out_color;   // RGB, and the mask id / 255 in alpha (exact in 8 bits)
layout(location = 1) out float out_depth;

vec3 ground_albedo() {
    ivec2 square = ivec2(floor(v_world.xy / checker_size));
    vec3 albedo = ((square.x + square.y) & 1) == 0 ? checker_a : checker_b;
    // Fade distant squares to their mean instead of aliasing them into moire.
    vec2 footprint = fwidth(v_world.xy) / checker_size;
    float blur = clamp(2.0 * max(footprint.x, footprint.y) - 0.5, 0.0, 1.0);
    return mix(albedo, 0.5 * (checker_a + checker_b), blur);
}

float sun_visibility(sampler2DShadow map, mat4 sun_clip_from_world, float normal_offset, vec3 normal) {
    // Offsetting the lookup along the normal removes shadow acne without peter-panning.
    vec4 clip = sun_clip_from_world * vec4(v_world + normal_offset * normal, 1.0);
    vec3 p = clip.xyz * 0.5 + 0.5;
    if (any(lessThan(p, vec3(0.0))) || any(greaterThan(p, vec3(1.0)))) return 1.0;
    // One bilinearly filtered comparison (hardware 2x2 PCF): more taps cost a fifth of the frame on
    // a CPU rasteriser for a slightly softer edge.
    return texture(map, p);
}

void main() {
    vec3 normal = normalize(v_normal);
    if (dot(normal, camera_position - v_world) < 0.0) normal = -normal;   // two-sided surfaces
    vec3 albedo = checker ? ground_albedo() : v_color;
    float direct = max(dot(normal, to_sun), 0.0);
    if (static_shadows && direct > 0.0)
        direct *= sun_visibility(static_shadow_map, static_sun_clip_from_world, static_normal_offset, normal);
    if (dynamic_shadows && direct > 0.0)
        direct *= sun_visibility(dynamic_shadow_map, dynamic_sun_clip_from_world, dynamic_normal_offset, normal);
    out_color = vec4(clamp(albedo * (ambient_color + sun_color * direct), 0.0, 1.0), mask_id / 255.0);
    out_depth = v_depth;
}
"""

SKY_VERTEX = """
#version 330
in vec2 in_corner;
// At the far end of the depth range: drawn last, it only fills the pixels nothing else covered.
void main() { gl_Position = vec4(in_corner, 1.0, 1.0); }
"""

SKY_FRAGMENT = """
#version 330
uniform mat3 world_from_camera_rotation;
uniform vec4 intrinsics;          // fx, fy, cx, cy
uniform vec3 zenith_color;
uniform vec3 horizon_color;
uniform vec3 haze_color;          // below the horizon, beyond the drawn ground
layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth;
void main() {
    vec2 pixel = gl_FragCoord.xy - 0.5;   // framebuffer rows are image rows (see projection.py)
    vec3 ray = world_from_camera_rotation * vec3((pixel - intrinsics.zw) / intrinsics.xy, 1.0);
    float elevation = normalize(ray).z;
    vec3 color = elevation >= 0.0 ? mix(horizon_color, zenith_color, sqrt(elevation)) : haze_color;
    out_color = vec4(color, 0.0);
    out_depth = 0.0;
}
"""

SHADOW_VERTEX = """
#version 330
uniform mat4 sun_clip_from_world;
in vec3 in_position;
void main() { gl_Position = sun_clip_from_world * vec4(in_position, 1.0); }
"""

SHADOW_FRAGMENT = """
#version 330
void main() {}
"""
