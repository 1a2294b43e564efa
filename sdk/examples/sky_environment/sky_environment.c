/* sky_environment.c - an environment shader: the colour of rays that leave the scene.
 *
 * The host calls the environment shader in effect (the camera's `environment`, or a material's
 * environment slot for rays leaving from its surface) for every ray that hits nothing, and for
 * mi_trace_environment calls (reflection maps). state->dir is the ray's unit direction in
 * internal (world) space; there is no hit point. This one is a sky that blends linearly from
 * "nadir" straight down to "zenith" straight up:
 *
 *     t = (dir.y + 1) / 2,   result = nadir + t * (zenith - nadir)
 *
 * ("up" is +y, the convention of the scenes this renderer reads). */
#include <shader.h>

struct sky_environment_params {
    miColor zenith;  /* color "zenith" */
    miColor nadir;   /* color "nadir" */
};

DLLEXPORT int sky_environment_version(void) { return 1; }

DLLEXPORT miBoolean sky_environment(miColor *result, miState *state,
                                    struct sky_environment_params *params)
{
    const miColor *up = mi_eval_color(&params->zenith);
    const miColor *down = mi_eval_color(&params->nadir);
    miScalar t = 0.5f * (state->dir.y + 1.0f);

    if (t < 0.0f) t = 0.0f;
    if (t > 1.0f) t = 1.0f;
    result->r = down->r + t * (up->r - down->r);
    result->g = down->g + t * (up->g - down->g);
    result->b = down->b + t * (up->b - down->b);
    result->a = down->a + t * (up->a - down->a);
    return miTRUE;
}
