#version 450
// `background = "environment"`: fullscreen.vert's triangle at depth 1 (a depth test EQUAL
// keeps the pixels no surface covers), and at each corner the point of the bound view's
// near plane it covers, in homogeneous world coordinates. Those are linear in screen space
// (the triangle's w is 1), so the fragment stage gets its own pixel's point exactly, with
// no convention of y: the view's own matrix (the backend's clip space, a mirror's
// reflection) is inverted on the CPU (GpuView::clip_to_world).
#include "scene.glsl"

layout(location = 0) out vec4 v_near_point;

// The depth test is EQUAL against the cleared 1.0: the same value every time.
invariant gl_Position;

void main() {
    vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
    gl_Position = vec4(p, 1.0, 1.0);
    v_near_point = view.clip_to_world * vec4(p, 0.0, 1.0);
}
