// S1-S3: where and with which normal the unshadowed term is evaluated. Visibility is the
// caller's and always per pixel.
//   flat (S1):    once per triangle, at its centroid, with its face normal;
//   Gouraud (S2): at each vertex with its vertex normal, the three colours interpolated
//                 with the fragment's perspective-correct barycentrics: the same numbers a
//                 per-vertex evaluation with interpolated colour gives, while visibility
//                 stays per pixel for any number of lights (no per-light varyings);
//   Phong (S3):   per pixel with the interpolated normal, renormalised.
// Flat and Gouraud fetch their triangle's corners by gl_PrimitiveID from the mesh buffers.

struct Corner {
    vec3 position; // world
    vec3 normal;   // world, unit
};

Corner fetch_corner(Object o, uint primitive, uint k) {
    uint v = index_data[o.info.z + 3u * primitive + k] + o.info.w;
    vec3 p = vec3(vertex_data[6u * v], vertex_data[6u * v + 1u], vertex_data[6u * v + 2u]);
    vec3 n = vec3(vertex_data[6u * v + 3u], vertex_data[6u * v + 4u], vertex_data[6u * v + 5u]);
    return Corner(object_to_world(o.model, p).xyz, normalize(mat3(o.normal_matrix) * n));
}

// Face normal by winding, in the world (a mirroring model flips the winding back).
vec3 face_normal(Object o, Corner c0, Corner c1, Corner c2) {
    vec3 n = normalize(cross(c1.position - c0.position, c2.position - c0.position));
    return o.flags.x != 0u ? -n : n;
}

// Perspective-correct barycentrics of world point p in the triangle: the weights the
// rasterizer interpolated p itself with.
vec3 barycentrics(vec3 p, Corner c0, Corner c1, Corner c2) {
    vec3 e1 = c1.position - c0.position;
    vec3 e2 = c2.position - c0.position;
    vec3 n = cross(e1, e2);
    float inv = 1.0 / dot(n, n);
    float b1 = dot(cross(p - c0.position, e2), n) * inv;
    float b2 = dot(cross(e1, p - c0.position), n) * inv;
    return vec3(1.0 - b1 - b2, b1, b2);
}

// A surface as one lighting pass sees it.
struct Surface {
    uint shading;
    Material material;
    vec3 position;        // the fragment's world position (where visibility is taken)
    vec3 normal;          // Phong: interpolated normal; flat: face normal; Gouraud: interpolated
    Corner corners[3];    // flat, Gouraud: the triangle (normals flipped like `normal`)
    vec3 weights;         // Gouraud: barycentrics of `position`
    bool casts_shadows;   // the object's own flag
};

// `front` is gl_FrontFacing: two-sided surfaces seen from behind are lit on that side,
// their normals flipped toward the viewer.
// `o` and `m` are the object and its material: a draw's uniform record in forward steps
// (loaded once for all lanes), the storage buffers in deferred ones (a surface per pixel).
Surface make_surface(Object o, Material m, uint primitive, vec3 world, vec3 normal, bool front) {
    Surface s;
    s.material = m;
    s.shading = o.info.y;
    s.casts_shadows = o.flags.y != 0u;
    s.position = world;
    float side = front ? 1.0 : -1.0;
    s.normal = side * normalize(normal);
    if (!is_shading(SHADING_PHONG, s.shading)) {
        for (uint k = 0u; k < 3u; ++k) {
            s.corners[k] = fetch_corner(o, primitive, k);
            s.corners[k].normal *= side;
        }
        if (is_shading(SHADING_FLAT, s.shading)) {
            s.normal = side * face_normal(o, s.corners[0], s.corners[1], s.corners[2]);
        } else {
            s.weights = barycentrics(world, s.corners[0], s.corners[1], s.corners[2]);
        }
    }
    return s;
}

// The unit direction from p to the eye of the view being drawn.
vec3 toward_eye(vec3 p) {
    return normalize(view.eye.xyz - p);
}

// f_att * spot * I_p * term of one light for the surface's shading model. `v` is the unit
// direction to the eye from s.position (the same for every light: computed once).
vec3 shade(Surface s, Light light, vec3 v) {
    if (is_shading(SHADING_PHONG, s.shading)) {
        return unshadowed(light, s.material, s.position, s.normal, v);
    }
    if (is_shading(SHADING_FLAT, s.shading)) {
        vec3 c = (s.corners[0].position + s.corners[1].position + s.corners[2].position) / 3.0;
        return unshadowed(light, s.material, c, s.normal, toward_eye(c));
    }
    vec3 sum = vec3(0.0);
    if (is_shading(SHADING_GOURAUD, s.shading)) {
        for (uint k = 0u; k < 3u; ++k) {
            Corner c = s.corners[k];
            sum += s.weights[k] * unshadowed(light, s.material, c.position, c.normal, toward_eye(c.position));
        }
    }
    return sum;
}
