// The lecture's lighting equations, line for line as src/lighting/{light,brdf}.rs
// (docs/interface.md "Lighting, exactly"); constants come from src/config.rs and codes from
// src/codes.rs as macros, the variant (which BRDFs, which light kinds) from variant.glsl.

const float PI = 3.14159265358979;

// ---- light sources (src/lighting/light.rs) ----

// L6 / L7: f_att at distance d; the light's coefficients (L6 as 0 + 0 d + 1 d^2) and mode.
float attenuation(Light light, float d) {
    uint mode = light.info.z;
    if (mode == ATTENUATION_NONE) return 1.0;
    vec4 a = light.attenuation;
    float f = 1.0 / (a.x + a.y * d + a.z * d * d);
    return mode == ATTENUATION_HEURISTIC ? min(f, 1.0) : f; // L7: the clamp keeps f_att <= 1 near the light
}

// 1 inside the cone, 0 beyond the cut-off, smoothstep between inner and cut-off.
float spot_factor(float cos_angle, float cos_cutoff, float cos_inner) {
    if (cos_angle < cos_cutoff) return 0.0;
    if (cos_inner > cos_cutoff) return smoothstep(cos_cutoff, cos_inner, cos_angle);
    return 1.0;
}

// L (unit, toward the light) and f_att * spot at p; factor 0 where the light adds nothing.
float incidence(Light light, vec3 p, out vec3 l) {
    uint kind = light.info.x;
    if (variant_has_kind(LIGHT_DIRECTIONAL) && kind == LIGHT_DIRECTIONAL) {
        l = -light.direction_cos_cutoff.xyz;
        return 1.0; // a directional light never attenuates
    }
    // One inverse square root gives both L and d: llvmpipe divides slowly, per lane.
    vec3 to_light = light.position_range.xyz - p;
    float d2 = dot(to_light, to_light);
    float inv_d = inversesqrt(d2);
    float d = d2 * inv_d;
    l = to_light * inv_d;
    float spot = 1.0;
    if (variant_has_kind(LIGHT_SPOT) && kind == LIGHT_SPOT) {
        spot = spot_factor(dot(light.direction_cos_cutoff.xyz, -l), light.direction_cos_cutoff.w, light.intensity_cos_inner.w);
    }
    // Beyond the range (or at the light itself) the light adds nothing.
    bool reaches = (!VARIANT_RANGE || d <= light.position_range.w) && d2 > 0.0;
    float f_att = VARIANT_ATTENUATION ? attenuation(light, d) : 1.0;
    return reaches ? f_att * spot : 0.0;
}

// ---- reflection models (src/lighting/brdf.rs, src/lighting/microfacet.rs) ----

float microfacet_alpha(float roughness) {
    float r = max(roughness, MICROFACET_MIN_ROUGHNESS);
    return r * r;
}

// sin2_h = |N x H|^2, not 1 - (N.H)^2, whose f32 cancellation moves the smoothest lobe's
// peak (src/lighting/microfacet.rs).
float ggx_d(float n_dot_h, float sin2_h, float alpha) {
    float a2 = alpha * alpha;
    float t = sin2_h + a2 * n_dot_h * n_dot_h;
    return a2 / (PI * t * t);
}

float beckmann_d(float n_dot_h, float sin2_h, float alpha) {
    float c2 = n_dot_h * n_dot_h;
    if (c2 <= 0.0) return 0.0;
    float a2 = alpha * alpha;
    float tan2 = sin2_h / c2;
    float e = exp(-tan2 / a2);
    if (e == 0.0) return 0.0; // far down the tail c2 * c2 underflows too: no 0 / 0
    return e / (PI * a2 * c2 * c2);
}

float smith_schlick_ggx_g(float n_dot_l, float n_dot_v, float alpha) {
    float k = alpha * 0.5;
    return (n_dot_l / (n_dot_l * (1.0 - k) + k)) * (n_dot_v / (n_dot_v * (1.0 - k) + k));
}

float v_cavity_g(float n_dot_h, float n_dot_l, float n_dot_v, float v_dot_h) {
    if (v_dot_h <= 0.0) return 0.0;
    return min(min(1.0, 2.0 * n_dot_h * n_dot_v / v_dot_h), 2.0 * n_dot_h * n_dot_l / v_dot_h);
}

float schlick_weight(float v_dot_h) {
    return pow(clamp(1.0 - v_dot_h, 0.0, 1.0), 5.0);
}

vec3 schlick_f(vec3 f0, float v_dot_h) {
    return f0 + (vec3(1.0) - f0) * schlick_weight(v_dot_h);
}

// D G F / (4 (N.L)(N.V)); 0 where N.L <= 0 or N.V <= 0.
vec3 microfacet_lobe(Material m, vec3 n, vec3 l, vec3 v, bool ggx) {
    float n_dot_l = dot(n, l);
    float n_dot_v = dot(n, v);
    if (n_dot_l <= 0.0 || n_dot_v <= 0.0) return vec3(0.0);
    vec3 h = normalize(l + v);
    float n_dot_h = max(dot(n, h), 0.0);
    float v_dot_h = max(dot(v, h), 0.0);
    float alpha = microfacet_alpha(m.ks_roughness.w);
    vec3 n_cross_h = cross(n, h);
    float sin2_h = dot(n_cross_h, n_cross_h);
    float d = ggx ? ggx_d(n_dot_h, sin2_h, alpha) : beckmann_d(n_dot_h, sin2_h, alpha);
    float g = ggx ? smith_schlick_ggx_g(n_dot_l, n_dot_v, alpha) : v_cavity_g(n_dot_h, n_dot_l, n_dot_v, v_dot_h);
    float denominator = 4.0 * n_dot_l * n_dot_v;
    if (denominator < 1.17549435e-38) return vec3(0.0); // grazing on both sides: underflow
    return schlick_f(m.f0_transmission.xyz, v_dot_h) * (d * g / denominator);
}

// ---- energy conservation of the microfacet models (src/lighting/energy.rs) ----

// [A, C] of material `index` at N.V = mu: its energy row (interpolated to its roughness at
// scene upload) read by hand, linear in sqrt(mu) between nodes with a + (b - a) t, never
// through a sampler, so the values are the reference's.
vec2 energy_directional(uint index, float mu) {
    float t = sqrt(clamp(mu, 0.0, 1.0)) * float(ENERGY_MU_NODES - 1); // nodes uniform in sqrt(mu)
    uint j = min(uint(t), uint(ENERGY_MU_NODES - 2));
    float u = t - float(j);
    vec2 a = material_records[index].energy[j];
    vec2 b = material_records[index].energy[j + 1u];
    return a + (b - a) * u;
}

// f_r of a microfacet model: the coupled diffuse part, the single lobe and Kulla-Conty's
// multiple-scattering lobe (docs/interface.md section 6), each formed without a difference
// of nearly equal numbers; N.L > 0 here. The row holds [A, C]: the lobe's albedo f0 A + B
// with B = 1 - A - C, C the white lobe's loss.
vec3 microfacet_f_r(Material m, vec3 n, vec3 l, vec3 v, bool ggx) {
    float n_dot_v = dot(n, v);
    vec3 f0 = m.f0_transmission.xyz;
    uint index = m.info.z;
    vec2 ac_i = energy_directional(index, dot(n, l));
    vec2 ac_o = energy_directional(index, n_dot_v);
    vec2 ac_avg = material_records[index].energy[ENERGY_MU_NODES];
    vec3 dielectric = vec3(1.0) - f0;
    vec3 f_avg = f0 + dielectric / 21.0; // Schlick's F over the cosine-weighted hemisphere
    vec3 denominator = vec3(1.0) - f_avg * ac_avg.y;
    vec3 f_ms = f_avg * f_avg * (1.0 - ac_avg.y) / denominator;
    vec3 not_f_ms = dielectric * (20.0 / 21.0) * (vec3(1.0) + f_avg * (1.0 - ac_avg.y)) / denominator;
    vec3 share_i = dielectric * ac_i.x + not_f_ms * ac_i.y; // 1 - E_s(mu_i)
    vec3 share_o = dielectric * ac_o.x + not_f_ms * ac_o.y;
    vec3 share_avg = dielectric * ac_avg.x + not_f_ms * ac_avg.y;
    vec3 ratio = share_i * share_o / (PI * share_avg);
    vec3 diffuse = m.kd_shininess.xyz * mix(vec3(0.0), ratio, greaterThan(share_avg, vec3(0.0)));
    vec3 multiple = vec3(0.0);
    if (n_dot_v > 0.0 && ac_avg.y > 0.0) multiple = f_ms * (ac_i.y * ac_o.y / (PI * ac_avg.y));
    return diffuse + microfacet_lobe(m, n, l, v, ggx) + multiple;
}

float oren_nayar_factor(float sigma, vec3 n, vec3 l, vec3 v) {
    float s2 = sigma * sigma;
    float a = 1.0 - 0.5 * s2 / (s2 + OREN_NAYAR_A_DENOM);
    float b = OREN_NAYAR_B_SCALE * s2 / (s2 + OREN_NAYAR_B_DENOM);
    float n_dot_l = clamp(dot(n, l), 0.0, 1.0);
    float n_dot_v = clamp(dot(n, v), 0.0, 1.0);
    float theta_i = acos(n_dot_l);
    float theta_o = acos(n_dot_v);
    vec3 lt = l - n * n_dot_l;
    vec3 vt = v - n * n_dot_v;
    float cos_phi = 0.0; // cos(phi_i - phi_o) of L and V projected onto the tangent plane
    if (dot(lt, lt) > 0.0 && dot(vt, vt) > 0.0) cos_phi = max(dot(normalize(lt), normalize(vt)), 0.0);
    return a + b * cos_phi * sin(max(theta_i, theta_o)) * tan(min(theta_i, theta_o));
}

// The "term" of docs/interface.md: the lecture's models without 1/pi (L2, L9, L10), the
// physically based ones as pi * f_r * (N.L) (L11).
// The lecture's models are written without early returns: llvmpipe executes both sides of
// a branch anyway, and a select is cheaper than the masks a return needs.
vec3 reflectance_term(Material m, vec3 n, vec3 l, vec3 v) {
    float n_dot_l = dot(n, l);
    bool lit = n_dot_l > 0.0;
    vec3 kd = m.kd_shininess.xyz;
    vec3 ks = m.ks_roughness.xyz;
    float s = m.kd_shininess.w;
    uint brdf = m.info.x;
    if (is_brdf(BRDF_LAMBERT, brdf)) return lit ? kd * n_dot_l : vec3(0.0); // L2
    if (is_brdf(BRDF_PHONG, brdf)) { // L9 with R = 2 (N.L) N - L (L1), so R.V = 2 (N.L)(N.V) - L.V
        float r_dot_v = 2.0 * n_dot_l * dot(n, v) - dot(l, v); // N.V is the same for every light
        return lit ? kd * n_dot_l + ks * pow(max(r_dot_v, 0.0), s) : vec3(0.0);
    }
    if (is_brdf(BRDF_BLINN_PHONG, brdf)) { // L10
        vec3 h = l + v;
        h = dot(h, h) > 0.0 ? normalize(h) : vec3(0.0);
        return lit ? kd * n_dot_l + ks * pow(max(dot(n, h), 0.0), s) : vec3(0.0);
    }
    if (!lit) return vec3(0.0);
    if (is_brdf(BRDF_COOK_TORRANCE, brdf)) return PI * microfacet_f_r(m, n, l, v, true) * n_dot_l;
    if (is_brdf(BRDF_TORRANCE_SPARROW, brdf)) return PI * microfacet_f_r(m, n, l, v, false) * n_dot_l;
    if (is_brdf(BRDF_OREN_NAYAR, brdf)) return PI * (kd / PI * oren_nayar_factor(m.ks_roughness.w, n, l, v)) * n_dot_l;
    return vec3(0.0); // a BRDF outside the variant: never drawn with it
}

// f_att * spot * I_p * term: one light at a surface point, before visibility. Where the
// light adds nothing (factor 0) the term may be NaN (at the light itself): selected away.
// Without attenuation, spots or ranges the factor is 1 but at the light itself, where
// N.L is NaN and the term already 0: no product, no select.
vec3 unshadowed(Light light, Material m, vec3 p, vec3 n, vec3 v) {
    vec3 l;
    float factor = incidence(light, p, l);
    vec3 value = light.intensity_cos_inner.xyz * reflectance_term(m, n, l, v);
    if (!(VARIANT_ATTENUATION || VARIANT_RANGE || variant_has_kind(LIGHT_SPOT))) return value;
    return factor == 0.0 ? vec3(0.0) : factor * value;
}
