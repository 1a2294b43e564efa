/* An output shader as a mental ray user writes it, built with plain
 *     cc -shared -fPIC -I shaderapi/include output_invert.c -o output_invert.so
 * It inverts the colour of the finished frame (r, g, b -> 1 - r, 1 - g, 1 - b; alpha kept) and
 * writes a gradient into user frame buffer 0: ((x + 0.5) / xres, (y + 0.5) / yres, depth, 1),
 * with y the raster row (0 at the bottom) and depth the z buffer's value. */
#include "shader.h"

DLLEXPORT int output_invert_version(void) { return 1; }

DLLEXPORT miBoolean output_invert(void *result, miState *state, void *paras) {
    miImg_image *rgba, *depth, *user;
    int x, y, xres, yres;
    (void)result;
    (void)paras;
    if (state->type != miRAY_OUTPUT) return miFALSE;
    rgba = mi_output_image_open(state, miRC_IMAGE_RGBA);
    depth = mi_output_image_open(state, miRC_IMAGE_Z);
    user = mi_output_image_open(state, miRC_IMAGE_USER + 0);
    if (!rgba || !depth) return miFALSE;
    xres = state->camera->x_resolution;
    yres = state->camera->y_resolution;
    for (y = 0; y < yres; y++) {
        for (x = 0; x < xres; x++) {
            miColor c;
            float z;
            mi_img_get_color(rgba, &c, x, y);
            c.r = 1.0f - c.r;
            c.g = 1.0f - c.g;
            c.b = 1.0f - c.b;
            mi_img_put_color(rgba, &c, x, y);
            if (user) {
                miColor g;
                mi_img_get_depth(depth, &z, x, y);
                g.r = ((float)x + 0.5f) / (float)xres;
                g.g = ((float)y + 0.5f) / (float)yres;
                g.b = z;
                g.a = 1.0f;
                mi_img_put_color(user, &g, x, y);
            }
        }
    }
    mi_output_image_close(state, miRC_IMAGE_RGBA);
    mi_output_image_close(state, miRC_IMAGE_Z);
    mi_output_image_close(state, miRC_IMAGE_USER + 0);
    return miTRUE;
}
