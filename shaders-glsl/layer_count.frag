#version 450
// T4 `exact`, before the first layer is peeled: every transparent fragment nearer than the
// opaque scene (the pipeline culls and tests depth as peel_depth.frag's does) adds one code
// to its pixel's 8-bit count (additive blending), so the count says how many fragments the
// peeling can find there: how many layers the view needs (src/plan/peel.rs).
layout(location = 0) out float out_count;

void main() {
    out_count = 1.0 / 255.0;
}
