/*
 * footprint_probe.c - a material shader that reports mirage's texture footprint at the hit
 * (tests/render/render_texture_test.cpp), built with the plain shader author's command:
 * cc -shared -fPIC -I shaderapi/include.
 *
 *   footprint_probe ()                                                 material
 *       R = |x| and G = |y| of mi_raster_unit (the world-space extent of one raster pixel at
 *       the hit); B = (t[1].x - t[0].x) / disc_r of mi_texture_filter_project with disc_r 0.5
 *       on texture space 0 (du per raster pixel in x); A = 1 if both calls succeeded, else 0.
 * (texture_x_lookup below: mi_lookup_color_texture_x.)
 */
#include "shader.h"

DLLEXPORT int footprint_probe_version(void) { return 1; }
DLLEXPORT miBoolean footprint_probe(miColor *result, miState *state, void *p)
{
    miVector x, y, pts[3], tex[3];
    miBoolean a = mi_raster_unit(state, &x, &y);
    miBoolean b = mi_texture_filter_project(pts, tex, state, 0.5f, 0);
    (void)p;
    result->r = mi_vector_norm(&x);
    result->g = mi_vector_norm(&y);
    result->b = (tex[1].x - tex[0].x) / 0.5f;
    result->a = a && b ? 1.0f : 0.0f;
    return miTRUE;
}

/*   texture_x_lookup (color texture tex, scalar filter)                texture, material
 *       mi_lookup_color_texture_x of tex at texture space 0 with the filter width `filter`
 *       (ABI 1.2). */
struct texture_x_lookup_params { miTag tex; miScalar filter; };

DLLEXPORT int texture_x_lookup_version(void) { return 1; }
DLLEXPORT miBoolean texture_x_lookup(miColor *result, miState *state, struct texture_x_lookup_params *p)
{
    miTag tex = *mi_eval_tag(&p->tex);
    miScalar filter = *mi_eval_scalar(&p->filter);
    miVector c = state->tex_list[0];
    return mi_lookup_color_texture_x(result, state, tex, &c, filter);
}
