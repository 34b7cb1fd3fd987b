// S1-S3: where and with which normal the unshadowed term is evaluated. Visibility is the
// caller's and always per pixel.
//   flat (S1):    once per polygon (the mesh's face before triangulation), at its centroid
//                 (the average of its vertices), with its plane's (Newell's) normal;
//   Gouraud (S2): at each vertex with its vertex normal, the three colours interpolated
//                 with the fragment's perspective-correct barycentrics: the same numbers a
//                 per-vertex evaluation with interpolated colour gives, while visibility
//                 stays per pixel for any number of lights (no per-light varyings);
//   Phong (S3):   per pixel with the interpolated normal, renormalised.
// Gouraud fetches its triangle's corners by gl_PrimitiveID from the mesh buffers, flat its
// triangle's polygon (fetch_flat_plane).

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

// The polygon of the draw's triangle `primitive` in the world: its centroid placed like a
// vertex, its Newell normal (a vector area) by the inverse transpose, which also keeps it on
// the front side under a mirroring model. The object's triangles start at its first index / 3.
Corner fetch_flat_plane(Object o, uint primitive) {
    uint t = 6u * (o.info.z / 3u + primitive);
    vec3 c = vec3(flat_plane_data[t], flat_plane_data[t + 1u], flat_plane_data[t + 2u]);
    vec3 n = vec3(flat_plane_data[t + 3u], flat_plane_data[t + 4u], flat_plane_data[t + 5u]);
    return Corner(object_to_world(o.model, c).xyz, normalize(mat3(o.normal_matrix) * n));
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
    uint material_index;  // into `materials` (and the environment's rows)
    vec3 position;        // the fragment's world position (where visibility is taken)
    vec3 normal;          // Phong: interpolated normal; flat: the polygon's; Gouraud: interpolated
    vec3 flat_point;      // flat: the polygon's centroid
    Corner corners[3];    // Gouraud: the triangle (normals flipped like `normal`)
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
    s.material_index = o.info.x;
    s.shading = o.info.y;
    s.casts_shadows = o.flags.y != 0u;
    s.position = world;
    float side = front ? 1.0 : -1.0;
    s.normal = side * normalize(normal);
    if (is_shading(SHADING_FLAT, s.shading)) {
        Corner plane = fetch_flat_plane(o, primitive);
        s.flat_point = plane.position;
        s.normal = side * plane.normal;
    } else if (is_shading(SHADING_GOURAUD, s.shading)) {
        for (uint k = 0u; k < 3u; ++k) {
            s.corners[k] = fetch_corner(o, primitive, k);
            s.corners[k].normal *= side;
        }
        s.weights = barycentrics(world, s.corners[0], s.corners[1], s.corners[2]);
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
        return unshadowed(light, s.material, s.flat_point, s.normal, toward_eye(s.flat_point));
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
