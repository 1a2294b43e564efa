/* banded_ramp.c - per-instance data: a material that precomputes a table in its init function
 * and keeps it with the shader instance, behind miQ_FUNC_USERPTR.
 *
 * The material shows a ramp in "bands" flat steps from "low" (band 0) to "high" (the last
 * band) across the object's x in [-extent, extent]:
 *
 *     band k = floor((x + extent) / (2 extent) * bands), clamped to [0, bands - 1]
 *     result = table[k] = low + (high - low) * k / (bands - 1)          (low when bands is 1)
 *
 * Life cycle (shader.h, "WRITING A SHADER"):
 *   banded_ramp_init(state, NULL, &req)   once per library use: sets *req = miTRUE to ask for
 *                                          one more call per shader instance;
 *   banded_ramp_init(state, params, &req) once per shader instance (each material using it,
 *                                          with its own parameters): builds the table and
 *                                          stores it in the instance's user slot;
 *   banded_ramp(result, state, params)    per sample, on any thread: only reads the table;
 *   banded_ramp_exit(state, params)       once per instance: frees the table;
 *   banded_ramp_exit(state, NULL)         once at the end.
 * mi_query(miQ_FUNC_USERPTR, state, 0, &slot) gives the current shader instance's slot (a
 * void **): two materials with different parameters each get their own. The table is
 * written in init only, before rendering starts, so the render threads need no lock. */
#include <shader.h>

struct banded_ramp_params {
    miColor low;       /* color "low" */
    miColor high;      /* color "high" */
    miInteger bands;   /* integer "bands" */
    miScalar extent;   /* scalar "extent" */
};

struct banded_table {
    int bands;
    miScalar extent;
    miColor color[1]; /* bands entries */
};

DLLEXPORT int banded_ramp_version(void) { return 1; }

DLLEXPORT miBoolean banded_ramp_init(miState *state, struct banded_ramp_params *params,
                                     miBoolean *instance_init_required)
{
    struct banded_table *table;
    void **slot = 0;
    int bands, k;
    const miColor *low, *high;

    if (!params) {                       /* the global call */
        *instance_init_required = miTRUE;
        return miTRUE;
    }
    bands = *mi_eval_integer(&params->bands);
    if (bands < 1) {
        mi_warning("banded_ramp: bands %d is less than 1; using 1", bands);
        bands = 1;
    }
    low = mi_eval_color(&params->low);
    high = mi_eval_color(&params->high);
    table = (struct banded_table *)mi_mem_allocate(sizeof(struct banded_table) +
                                                   (size_t)(bands - 1) * sizeof(miColor));
    table->bands = bands;
    table->extent = *mi_eval_scalar(&params->extent);
    for (k = 0; k < bands; ++k) {
        miScalar f = bands > 1 ? (miScalar)k / (miScalar)(bands - 1) : 0.0f;
        table->color[k].r = low->r + f * (high->r - low->r);
        table->color[k].g = low->g + f * (high->g - low->g);
        table->color[k].b = low->b + f * (high->b - low->b);
        table->color[k].a = low->a + f * (high->a - low->a);
    }
    mi_query(miQ_FUNC_USERPTR, state, 0, &slot);
    *slot = table;
    return miTRUE;
}

DLLEXPORT miBoolean banded_ramp_exit(miState *state, struct banded_ramp_params *params)
{
    void **slot = 0;
    if (!params)
        return miTRUE;
    mi_query(miQ_FUNC_USERPTR, state, 0, &slot);
    if (slot && *slot) {
        mi_mem_release(*slot);
        *slot = 0;
    }
    return miTRUE;
}

DLLEXPORT miBoolean banded_ramp(miColor *result, miState *state, struct banded_ramp_params *params)
{
    const struct banded_table *table;
    void **slot = 0;
    miVector p;
    int k;

    (void)params; /* everything the shader needs was computed from them in init */
    if (!mi_query(miQ_FUNC_USERPTR, state, 0, &slot) || !slot || !*slot)
        return miFALSE;
    table = (const struct banded_table *)*slot;
    mi_point_to_object(state, &p, &state->point);
    if (table->extent > 0.0f)
        k = (int)((p.x + table->extent) / (2.0f * table->extent) * (miScalar)table->bands);
    else
        k = 0;
    if (k < 0) k = 0;
    if (k >= table->bands) k = table->bands - 1;
    *result = table->color[k];
    return miTRUE;
}
