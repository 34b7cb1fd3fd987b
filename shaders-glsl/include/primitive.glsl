// The triangle a fragment belongs to, for flat and Gouraud shading, which fetch its polygon or its
// corners. Shaders that read it are built twice (`// build variants: TRIANGLES`): llvmpipe
// sets gl_PrimitiveID up for every primitive of a shader that declares it, read or not
// (about 30 ms for the 200k-triangle dragon), so Phong-only pipelines use the build
// without it.

uint draw_primitive() {
#ifdef TRIANGLES
    return mesh_triangle(uint(gl_PrimitiveID));
#else
    return 0u;
#endif
}
