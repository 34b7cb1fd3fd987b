// The one position function of every pass that writes or tests scene depth. Together
// with `invariant gl_Position` in each of those shaders it makes the depth of a vertex
// bit-identical across passes, so depth EQUAL in forward lighting never speckles and
// shadow-volume caps tie exactly with the surfaces they start on.

vec4 object_to_world(mat4 model, vec3 p) {
    return model * vec4(p, 1.0);
}

vec4 world_to_clip(vec4 world) {
    return view.view_proj * world;
}

vec4 scene_clip_position(mat4 model, vec3 p) {
    return world_to_clip(object_to_world(model, p));
}
