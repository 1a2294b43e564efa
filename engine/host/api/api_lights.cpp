// shader.h §8.3: light sampling and light lists.
//
// mi_sample_light(result, dir, dot_nl, state, light, &samples) is called in a loop that starts
// with samples = 0. Each call takes one sample of the light instance: it picks a point on the
// light (its origin; for area lights a stratified point of the nu x nv grid over the shape),
// sets up the light state (type miRAY_LIGHT, parent = the shading state, org = the light point,
// dir = from the light to the shaded point, dist = their distance, dot_nd = N.L) and calls the
// light's shader list, which usually calls mi_trace_shadow. It returns miTRUE with the sample's
// colour (black when the shader returns miFALSE: blocked, outside a cone), the unit direction
// to the light and N.L, and increments *samples; it returns miFALSE when the light's samples are
// used up, or at once when the light is behind the surface hit (N.L <= 0 with state->pri set),
// leaving *samples alone.
// Area shapes (world space, placed by the instance) [assumed: the reference gives no formulas]:
//   rectangle  origin + (s - 1/2) u + (t - 1/2) v       (u, v: the full edges)
//   disc       origin + r sqrt(s) (cos 2πt a + sin 2πt b), a, b ⟂ the normal
//   sphere     origin + r * (a uniform direction from s, t)
//   cylinder   origin + (s - 1/2) axis + r (cos 2πt a + sin 2πt b), a, b ⟂ the axis
//   object     the surface of the named object instance, uniform by area: the triangle whose
//              share of the area holds s, then (1 - √s') A + √s' (1 - t) B + √s' t C
// Sample positions are jittered within their grid cell by a hash of the pixel, the eye sample
// (qmc_instance), the light and the cell: deterministic for any thread count.
#include <algorithm>
#include <cmath>

#include "engine/host/host_log.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/state_data.h"
#include "engine/host/thread_context.h"
#include "shader.h"

using namespace mirage;

namespace {

uint32_t mix(uint32_t h) {
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

float unit(uint32_t h) { return static_cast<float>(mix(h) >> 8) * (1.0f / 16777216.0f); }

miVector add(miVector a, miVector b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
miVector scale(miVector a, float s) { return {a.x * s, a.y * s, a.z * s}; }
miVector cross(miVector a, miVector b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
float dot(miVector a, miVector b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
miVector unit_vector(miVector v) {
    const float l = std::sqrt(dot(v, v));
    return l > 0 ? scale(v, 1 / l) : v;
}

// Two unit vectors perpendicular to n (and to each other).
void basis(miVector n, miVector& a, miVector& b) {
    n = unit_vector(n);
    const miVector helper = std::fabs(n.x) < 0.9f ? miVector{1, 0, 0} : miVector{0, 1, 0};
    a = unit_vector(cross(n, helper));
    b = cross(n, a);
}

miVector area_point(const LightInstance& l, float s, float t) {
    constexpr float two_pi = 6.28318530717958647692f;
    switch (l.light->area) {
        case AreaShape::rectangle: return add(l.origin, add(scale(l.area_u, s - 0.5f), scale(l.area_v, t - 0.5f)));
        case AreaShape::disc: {
            miVector a, b;
            basis(l.area_u, a, b);
            const float r = l.area_radius * std::sqrt(s);
            return add(l.origin, add(scale(a, r * std::cos(two_pi * t)), scale(b, r * std::sin(two_pi * t))));
        }
        case AreaShape::sphere: {
            const float z = 1 - 2 * s, rxy = std::sqrt(std::max(0.0f, 1 - z * z));
            const miVector d{rxy * std::cos(two_pi * t), rxy * std::sin(two_pi * t), z};
            return add(l.origin, scale(d, l.area_radius));
        }
        case AreaShape::cylinder: {
            miVector a, b;
            basis(l.area_u, a, b);
            return add(add(l.origin, scale(l.area_u, s - 0.5f)),
                       add(scale(a, l.area_radius * std::cos(two_pi * t)), scale(b, l.area_radius * std::sin(two_pi * t))));
        }
        case AreaShape::object: {
            // The triangle whose share of the total area contains s, then a uniform point on it
            // from s rescaled within that share and t.
            const std::vector<float>& sum = l.object_area_sum;
            if (sum.empty()) return l.origin;
            const float target = s * sum.back();
            const size_t i = std::min(size_t(std::upper_bound(sum.begin(), sum.end(), target) - sum.begin()), sum.size() - 1);
            const float below = i ? sum[i - 1] : 0.0f, share = sum[i] - below;
            const float u = share > 0 ? std::clamp((target - below) / share, 0.0f, 1.0f) : 0.5f;
            const float su = std::sqrt(u);
            const miVector* c = &l.object_triangles[3 * i];
            return add(add(scale(c[0], 1 - su), scale(c[1], su * (1 - t))), scale(c[2], su * t));
        }
        default: return l.origin;  // user area lights: their light shader places the samples
    }
}

}  // namespace

extern "C" {

miBoolean mi_sample_light(miColor* result, miVector* dir, miScalar* dot_nl, miState* state, miTag light_inst,
                          int* samples) {
    const ShaderRuntime* rt = runtime_of(state);
    const LightInstance* l = rt ? rt->light(light_inst) : nullptr;
    if (!l || !samples) return miFALSE;
    const bool area = l->light->area != AreaShape::none;
    const int total = area ? l->samples_u * l->samples_v : 1;
    if (*samples >= total) return miFALSE;

    const int k = *samples;
    const miVector p = state->point;
    miVector to_light;  // from the point toward the light sample
    miVector origin = l->origin;
    double distance = 0;
    if (l->light->type() == LightType::directional && !area) {
        to_light = scale(l->direction, -1.0f);
        distance = miHUGE_SCALAR;
    } else {
        if (area) {
            const uint32_t seed = mix(uint32_t(int(std::floor(state->raster_x))) * 0x9e3779b1u ^
                                      mix(uint32_t(int(std::floor(state->raster_y))) + 0x632be5abu) ^
                                      mix(state->qmc_instance) ^ mix(light_inst * 0x85ebca6bu));
            const int cu = k % l->samples_u, cv = k / l->samples_u;
            const float s = (float(cu) + unit(seed ^ mix(uint32_t(k) * 2u + 1u))) / float(l->samples_u);
            const float t = (float(cv) + unit(seed ^ mix(uint32_t(k) * 2u + 2u))) / float(l->samples_v);
            origin = area_point(*l, std::min(s, 0.99999994f), std::min(t, 0.99999994f));
        }
        float len = 0;
        toward_light_point(p, origin, to_light, len);
        distance = len;
    }
    const float nl = dot(state->normal, to_light);
    // Behind the surface (only at a surface hit: volume shaders sample lights from any side).
    if (nl <= 0 && state->pri) return miFALSE;

    StateData* sd = state_data(state);
    ThreadContext* ctx = context_of(state);
    if (!sd || !ctx) return miFALSE;
    // The light state is a copy of the shading state made at its first light sample; later
    // samples refresh what a shader may have changed in between (point, normals, texture data).
    miState* ls = sd->light_state;
    if (!ls) {
        ls = sd->light_state = static_cast<miState*>(ctx->arena.allocate(sizeof(miState), alignof(miState)));
        *ls = *state;
        ls->parent = state;
    } else {
        ls->point = state->point;
        ls->normal = state->normal;
        ls->normal_geom = state->normal_geom;
        ls->tex_list = state->tex_list;
        ls->tex = state->tex;
        ls->instance = state->instance;
        ls->material = state->material;
    }
    ls->child = nullptr;
    ls->cache = nullptr;
    ls->type = miRAY_LIGHT;
    ls->org = origin;
    ls->dir = scale(to_light, -1.0f);
    ls->dist = distance;
    ls->light_instance = light_inst;
    ls->dot_nd = nl;
    ls->count = static_cast<miUshort>(k);

    miColor c{0, 0, 0, 0};
    const miBoolean lit = l->shader ? rt->call(l->shader, &c, ls, miSHADER_LIGHT) : miFALSE;
    *result = lit ? c : miColor{0, 0, 0, 0};
    if (dir) *dir = to_light;
    if (dot_nl) *dot_nl = nl;
    ++*samples;
    return miTRUE;
}

// mental ray 1.x: the whole light in one call, as the mean of mi_sample_light's samples.
miBoolean mi_trace_light(miColor* result, miVector* dir, miScalar* dot_nl, miState* state, miTag light) {
    miColor sum{0, 0, 0, 0}, c;
    miVector toward{0, 0, 0}, d;
    miScalar nl_sum = 0, nl;
    int samples = 0;
    while (mi_sample_light(&c, &d, &nl, state, light, &samples)) {
        sum = {sum.r + c.r, sum.g + c.g, sum.b + c.b, sum.a + c.a};
        toward = add(toward, d);
        nl_sum += nl;
    }
    const float inv = samples ? 1.0f / float(samples) : 0.0f;
    if (result) *result = miColor{sum.r * inv, sum.g * inv, sum.b * inv, sum.a * inv};
    if (dir) *dir = unit_vector(toward);
    if (dot_nl) *dot_nl = nl_sum * inv;
    return samples && (sum.r > 0 || sum.g > 0 || sum.b > 0) ? miTRUE : miFALSE;
}

// Light lists hand out an array in the thread's arena, valid while the current eye sample is
// shaded (a light or shadow shader's own list call cannot overwrite the caller's).
// [assumed] inclusive: the shader's list, restricted to the instance's light list if it has
// one; exclusive: every global light not in the shader's list (restricted the same way);
// instance: the instance's list, else every global light.
static miBoolean hand_out(int* n, miTag** lights, miState* state, bool exclusive, bool instance_only) {
    const ShaderRuntime* rt = runtime_of(state);
    ThreadContext* ctx = context_of(state);
    if (!rt || !ctx || !n || !lights) return miFALSE;
    const std::vector<miTag>* linked = rt->instance_lights(state->instance);
    std::vector<miTag> given;
    if (!instance_only && *lights)
        for (int i = 0; i < *n; ++i)
            if (const LightInstance* l = rt->light((*lights)[i])) given.push_back(l->tag);
    auto allowed = [&](miTag t) { return !linked || std::find(linked->begin(), linked->end(), t) != linked->end(); };
    std::vector<miTag>& out = ctx->light_list;  // scratch; copied to the arena below
    out.clear();
    if (instance_only) {
        out = linked ? *linked : rt->global_lights();
    } else if (exclusive) {
        for (miTag t : rt->global_lights())
            if (allowed(t) && std::find(given.begin(), given.end(), t) == given.end()) out.push_back(t);
    } else {
        for (miTag t : given)
            if (allowed(t)) out.push_back(t);
    }
    auto* array = static_cast<miTag*>(ctx->arena.allocate(sizeof(miTag) * std::max<size_t>(out.size(), 1), alignof(miTag)));
    std::copy(out.begin(), out.end(), array);
    *n = static_cast<int>(out.size());
    *lights = array;
    return miTRUE;
}

miBoolean mi_inclusive_lightlist(int* n, miTag** lights, miState* state) { return hand_out(n, lights, state, false, false); }
miBoolean mi_exclusive_lightlist(int* n, miTag** lights, miState* state) { return hand_out(n, lights, state, true, false); }
miBoolean mi_instance_lightlist(int* n, miTag** lights, miState* state) { return hand_out(n, lights, state, false, true); }

void mi_light_info(miTag light_inst, miVector* org, miVector* dir, void** paras) {
    const ShaderRuntime* rt = runtime_of(nullptr);
    const LightInstance* l = rt ? rt->light(light_inst) : nullptr;
    if (org) *org = l ? l->origin : miVector{0, 0, 0};
    if (dir) *dir = l ? l->direction : miVector{0, 0, 0};
    if (paras) *paras = l && l->shader ? l->shader->params() : nullptr;
}

int mi_global_lights_info(miTag** lights) {
    const ShaderRuntime* rt = runtime_of(nullptr);
    if (!rt) {
        if (lights) *lights = nullptr;
        return 0;
    }
    if (lights) *lights = const_cast<miTag*>(rt->global_lights().data());
    return static_cast<int>(rt->global_lights().size());
}

}  // extern "C"
