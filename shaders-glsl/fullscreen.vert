#version 450
// One triangle covering the viewport: (-1,-1), (3,-1), (-1,3), at depth 1, so a depth test
// GREATER passes exactly where a surface was drawn (the background keeps its cleared 1.0).
void main() {
    vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2));
    gl_Position = vec4(p * 2.0 - 1.0, 1.0, 1.0);
}
