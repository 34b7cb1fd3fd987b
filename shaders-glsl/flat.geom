#version 450
// Flat shading (S1) in a forward step: between scene.vert and the fragment stage, the
// step's lights evaluated once per triangle at its polygon's centre with the polygon's
// normal (include/vertex_terms.glsl), the same terms for the triangle's three corners. Every
// triangle of a polygon computes the same numbers: the polygon's one colour. Positions pass
// through untouched, so depth EQUAL still matches the depth step bit for bit.
#include "scene.glsl"
#include "position.glsl"
#include "variant.glsl"
#include "lighting.glsl"
#include "shading.glsl"
#include "vertex_terms.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

layout(location = 0) in vec3 g_world[];
layout(location = 1) in vec3 g_normal[];

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec3 terms_front[TERM_SLOTS];
layout(location = 2 + TERM_SLOTS) out vec3 terms_back[TERM_SLOTS];
invariant gl_Position;
out float gl_ClipDistance[1];

void main() {
    Corner plane = fetch_flat_plane(draw.object, mesh_triangle(uint(gl_PrimitiveIDIn)));
    vec3 front[TERM_SLOTS];
    vec3 back[TERM_SLOTS];
    vertex_terms_both_sides(plane.position, plane.normal, front, back);
    for (int k = 0; k < 3; ++k) {
        gl_Position = gl_in[k].gl_Position;
        gl_ClipDistance[0] = gl_in[k].gl_ClipDistance[0];
        v_world = g_world[k];
        v_normal = g_normal[k];
        terms_front = front;
        terms_back = back;
        gl_PrimitiveID = gl_PrimitiveIDIn;
        EmitVertex();
    }
    EndPrimitive();
}
