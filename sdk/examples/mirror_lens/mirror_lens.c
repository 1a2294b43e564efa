/* mirror_lens.c - a lens shader: it changes the eye ray before it is traced, and the colour
 * that comes back.
 *
 * A lens shader is called once per eye sample, before anything is traced (state->type
 * miRAY_EYE, no hit yet): state->org and state->dir hold the camera's ray. It traces the ray
 * it wants with mi_trace_eye; when the camera lists several lens shaders, mi_trace_eye calls
 * the next one, and the last one's call traces into the scene. This one
 *   1. mirrors the ray left to right: the direction is taken to camera space (where x is the
 *      picture's horizontal), its x negated, and taken back to internal space;
 *   2. scales the colour that comes back by "gain" (alpha is kept), as an exposure control.
 */
#include <shader.h>

struct mirror_lens_params {
    miScalar gain;  /* scalar "gain" */
};

DLLEXPORT int mirror_lens_version(void) { return 1; }

DLLEXPORT miBoolean mirror_lens(miColor *result, miState *state, struct mirror_lens_params *params)
{
    miScalar gain = *mi_eval_scalar(&params->gain);
    miVector camera_dir, dir;
    miBoolean hit;

    mi_vector_to_camera(state, &camera_dir, &state->dir);
    camera_dir.x = -camera_dir.x;
    mi_vector_from_camera(state, &dir, &camera_dir);
    hit = mi_trace_eye(result, state, &state->org, &dir);
    result->r *= gain;
    result->g *= gain;
    result->b *= gain;
    return hit;
}
