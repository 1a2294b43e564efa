// toon_material.cpp - a material shader in C++ that loops over lights with mental ray 3.5's
// light iterator (mi_shader_if.h), giving cartoon-like banded shading.
//
// mi::shader::LightIterator walks a list of light instances; for each light, it->sample() is
// called until it returns false (one call per light sample, like mi_sample_light's loop) and
// it->get_dot_nl() / it->get_contribution() describe the current sample. Built with no lights
// (NULL, 0), as here, it covers the lights the host chooses: the instance light list of the
// object being shaded if it has one, else every light of the scene.
//
// Per light sample with colour c and cosine k = N.L:
//     k >= threshold       c               (the lit band)
//     0 < k < threshold    c * shade       (the shaded band)
//     k <= 0               nothing
// averaged over the light's samples; result = ambient + diffuse * SUM over the lights.
//
// The entry points are C functions (extern "C") exported with DLLEXPORT; the C++ inside is
// free, but no exception may leave a shader (the host is called from C).
#include <shader.h>
#include <mi_shader_if.h>

namespace {

struct toon_material_params {
    miColor ambient;     // color "ambient"
    miColor diffuse;     // color "diffuse"
    miScalar threshold;  // scalar "threshold": the cosine where the lit band starts
    miScalar shade;      // scalar "shade": the shaded band's fraction of the light
};

miScalar band(miScalar dot_nl, miScalar threshold, miScalar shade)
{
    if (dot_nl <= 0.0f) return 0.0f;
    return dot_nl >= threshold ? 1.0f : shade;
}

}  // namespace

extern "C" {

DLLEXPORT int toon_material_version(void) { return 1; }

DLLEXPORT miBoolean toon_material(miColor* result, miState* state, toon_material_params* params)
{
    const miColor ambient = *mi_eval_color(&params->ambient);
    const miColor diffuse = *mi_eval_color(&params->diffuse);
    const miScalar threshold = *mi_eval_scalar(&params->threshold);
    const miScalar shade = *mi_eval_scalar(&params->shade);

    miColor sum = {0, 0, 0, 0};
    for (mi::shader::LightIterator it(state); !it.at_end(); ++it) {
        miColor light = {0, 0, 0, 0};
        while (it->sample()) {
            miColor c;
            it->get_contribution(&c);
            const miScalar k = band(it->get_dot_nl(), threshold, shade);
            light.r += k * c.r;
            light.g += k * c.g;
            light.b += k * c.b;
        }
        const int samples = it->get_number_of_samples();
        if (samples > 1) {
            light.r /= static_cast<miScalar>(samples);
            light.g /= static_cast<miScalar>(samples);
            light.b /= static_cast<miScalar>(samples);
        }
        sum.r += light.r;
        sum.g += light.g;
        sum.b += light.b;
    }
    result->r = ambient.r + diffuse.r * sum.r;
    result->g = ambient.g + diffuse.g * sum.g;
    result->b = ambient.b + diffuse.b * sum.b;
    result->a = 1.0f;
    return miTRUE;
}

}  // extern "C"
