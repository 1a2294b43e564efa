/*
 * example_shader.c - a material shader written the way mental ray shader sources are written,
 * built by CTest with exactly
 *     cc -shared -fPIC -I shaderapi/include example_shader.c -o x.so
 * and no link library: the mi_* functions are left undefined and resolved by the host at load
 * time. Declaration it implements:
 *
 *   declare shader color "my_shader" (
 *       color  "ambient",
 *       color  "diffuse",
 *       scalar "reflect",
 *       color  texture "map",
 *       integer "mode",
 *       array light "lights"
 *   ) version 2 apply material end declare
 */
#include <shader.h>

struct my_params {
    miColor ambient;
    miColor diffuse;
    miScalar reflect;
    miTag map;
    miInteger mode;
    int i_light;
    int n_light;
    miTag light[1];
};

DLLEXPORT int my_shader_version(void) { return 2; }

/* Declared void like most real shaders; the host ignores init/exit results. */
DLLEXPORT void my_shader_init(miState *state, struct my_params *p, miBoolean *inst_req)
{
    if (!p) {
        *inst_req = miTRUE; /* ask for a per-instance init */
    } else {
        void **user;
        mi_query(miQ_FUNC_USERPTR, state, miNULLTAG, &user);
        *user = mi_mem_allocate(sizeof(int));
        *(int *)*user = 0;
    }
}

DLLEXPORT void my_shader_exit(miState *state, struct my_params *p)
{
    if (p) {
        void **user;
        mi_query(miQ_FUNC_USERPTR, state, miNULLTAG, &user);
        mi_mem_release(*user);
    }
}

DLLEXPORT miBoolean my_shader(miColor *result, miState *state, struct my_params *p)
{
    miColor ambient, diffuse, light_col, refl;
    miVector dir;
    miScalar dot_nl, reflect;
    miTag *light, map;
    int i, n, samples, mode;

    if (state->type == miRAY_SHADOW || state->type == miRAY_DISPLACE)
        return miFALSE;

    ambient = *mi_eval_color(&p->ambient);
    diffuse = *mi_eval_color(&p->diffuse);
    reflect = *mi_eval_scalar(&p->reflect);
    map = *mi_eval_tag(&p->map);
    mode = *mi_eval_integer(&p->mode);
    n = *mi_eval_integer(&p->n_light);
    i = *mi_eval_integer(&p->i_light);
    light = mi_eval_tag(p->light) + i;

    if (map) {
        miColor tex;
        if (mi_lookup_color_texture(&tex, state, map, &state->tex_list[0])) {
            diffuse.r *= tex.r;
            diffuse.g *= tex.g;
            diffuse.b *= tex.b;
        }
    }
    if (mode == 1)
        mi_inclusive_lightlist(&n, &light, state);
    else if (mode == 2)
        mi_exclusive_lightlist(&n, &light, state);

    *result = ambient;
    for (; n--; light++) {
        miColor sum = {0.0f, 0.0f, 0.0f, 0.0f};
        samples = 0;
        while (mi_sample_light(&light_col, &dir, &dot_nl, state, *light, &samples)) {
            sum.r += dot_nl * diffuse.r * light_col.r;
            sum.g += dot_nl * diffuse.g * light_col.g;
            sum.b += dot_nl * diffuse.b * light_col.b;
        }
        if (samples) {
            result->r += sum.r / samples;
            result->g += sum.g / samples;
            result->b += sum.b / samples;
        }
    }

    if (reflect > 0.0f) {
        mi_reflection_dir(&dir, state);
        mi_vector_normalize(&dir);
        if (!mi_trace_reflection(&refl, state, &dir))
            mi_trace_environment(&refl, state, &dir);
        result->r = result->r * (1.0f - reflect) + refl.r * reflect;
        result->g = result->g * (1.0f - reflect) + refl.g * reflect;
        result->b = result->b * (1.0f - reflect) + refl.b * reflect;
    }
    result->a = 1.0f;
    if (mi_vector_dot(&state->normal, &state->dir) > 0.0f)
        mi_info("my_shader: normal faces away at (%g, %g)", state->raster_x, state->raster_y);
    return miTRUE;
}
