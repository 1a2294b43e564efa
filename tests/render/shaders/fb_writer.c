/*
 * fb_writer.c - a material shader that writes user frame buffer 0 (tests/render/render_framebuffer_test.cpp),
 * built with the plain shader author's command: cc -shared -fPIC -I shaderapi/include.
 *
 *   fb_writer (color color)                                            material
 *       Returns `color`, and stores (point.x, point.y, 1, 1) of the hit in frame buffer 0 with
 *       mi_fb_put; the result colour's green channel says whether mi_fb_put succeeded (1) or
 *       not (0), so a test can tell a missing buffer from a wrong value.
 */
#include "shader.h"

struct fb_writer_params { miColor color; };

DLLEXPORT int fb_writer_version(void) { return 1; }
DLLEXPORT miBoolean fb_writer(miColor *result, miState *state, struct fb_writer_params *p)
{
    miColor *c = mi_eval_color(&p->color);
    miColor value;
    value.r = state->point.x;
    value.g = state->point.y;
    value.b = 1;
    value.a = 1;
    *result = *c;
    result->g = mi_fb_put(state, 0, &value) ? 1.0f : 0.0f;
    return miTRUE;
}
