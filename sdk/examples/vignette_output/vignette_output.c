/* vignette_output.c - an output shader: it post-processes the finished frame, here darkening
 * it toward the corners like a lens vignette.
 *
 * Output shaders run once per frame, after every pixel is rendered, in the order the camera's
 * `output` statements list them (file outputs before one see the frame unchanged, those after
 * it see its work). state->type is miRAY_OUTPUT; nothing is traced. The shader opens the frame
 * buffers it needs with mi_output_image_open, reads and writes pixels with mi_img_get_color /
 * mi_img_put_color (x from the left, y from the bottom row, both from 0), and closes them.
 * It runs on one thread: no locks are needed.
 *
 * With u, v the pixel centre's position relative to the frame's centre, in units of the
 * frame's width and height (so the corners are at |u| = |v| = 0.5), and r2 = (u^2 + v^2) / 0.5
 * (0 at the centre, 1 at the corners):
 *
 *     rgb *= 1 - strength * r2            (alpha unchanged)
 */
#include <shader.h>

struct vignette_output_params {
    miScalar strength;  /* scalar "strength": 0 none, 1 black corners */
};

DLLEXPORT int vignette_output_version(void) { return 1; }

DLLEXPORT miBoolean vignette_output(void *result, miState *state,
                                    struct vignette_output_params *params)
{
    miScalar strength = *mi_eval_scalar(&params->strength);
    int xres = state->camera->x_resolution;
    int yres = state->camera->y_resolution;
    miImg_image *rgba;
    int x, y;

    (void)result;
    if (state->type != miRAY_OUTPUT)
        return miFALSE;
    rgba = mi_output_image_open(state, miRC_IMAGE_RGBA);
    if (!rgba)
        return miFALSE;
    for (y = 0; y < yres; ++y) {
        for (x = 0; x < xres; ++x) {
            miScalar u = ((miScalar)x + 0.5f) / (miScalar)xres - 0.5f;
            miScalar v = ((miScalar)y + 0.5f) / (miScalar)yres - 0.5f;
            miScalar k = 1.0f - strength * (u * u + v * v) / 0.5f;
            miColor c;
            if (k < 0.0f) k = 0.0f;
            mi_img_get_color(rgba, &c, x, y);
            c.r *= k;
            c.g *= k;
            c.b *= k;
            mi_img_put_color(rgba, &c, x, y);
        }
    }
    mi_output_image_close(state, miRC_IMAGE_RGBA);
    return miTRUE;
}
