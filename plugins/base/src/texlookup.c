/*
 * texlookup.c - mirage base library: texture lookups and environment lookups.
 *
 * mirage's own implementation, written from the public descriptions of the shaders'
 * behaviour; no vendor source was used. Declarations: plugins/base/base.mi. [assumed] marks
 * mirage's choices where the description is silent.
 *
 * Conventions: texture coordinates (u, v) have (0, 0) at the lower left of the image, v
 * growing upward [assumed, as in mental ray]; every lookup goes through
 * mi_lookup_color_texture, so "tex" may be an image or a texture shader. When tex is null or
 * the host's lookup fails, the result is (0, 0, 0, 0) and the shader returns miFALSE. World
 * space is taken to be y-up [assumed] for the spherical lookup.
 *
 * ---------------------------------------------------------------------------------------------
 * mib_texture_lookup (color texture tex, vector coord) -> color, version 1
 *   Looks tex up at coord. Only the half-open unit square is textured: when coord.x or coord.y
 *   is outside [0, 1) the result is (0, 0, 0, 0) and the shader returns miFALSE [assumed
 *   return value], without a lookup.
 *
 * mib_texture_lookup2 (color texture tex, scalar factor) -> color, version 1
 *   Looks tex up at texture space 0 (state->tex_list[0]) with x and y multiplied by factor
 *   (the repetition factor; 0 means 1 [assumed]); the host's lookup repeats images outside
 *   [0, 1). No texture space: (0, 0, 0, 0), miFALSE.
 *
 * mib_texture_filter_lookup (color texture tex, vector coord, scalar eccmax, scalar maxminor,
 *     scalar disc_r, boolean bilinear, integer space, shader remap) -> color, version 3
 *   Elliptical (pyramid) filtering, the host's way (shader.h 8.5): mi_texture_filter_project
 *   projects a disc of radius disc_r raster pixels (0 means 0.3 [assumed default]) at the hit
 *   into texture space `space`, giving the coordinates t[0..2] of the hit and of the disc's two
 *   radii; when remap is set it is called on each of them as a texture shader with state->tex
 *   set to the coordinate [assumed calling convention], its vector result replacing it;
 *   mi_texture_filter_transform makes the ellipse's matrix, re-centred on coord (which the
 *   caller has usually remapped the same way), and mi_lookup_filter_color_texture filters with
 *   eccmax (0 means 20 [assumed]), maxminor (0: no limit) and bilinear. When the footprint
 *   cannot be projected (no hit triangle, no such texture space) or tex is a shader texture,
 *   this is the plain mi_lookup_color_texture at coord.
 *
 * mib_texture_filter_lookup_2 (color texture tex, vector coord, transform transform,
 *     vector repeat, boolean alt_x, alt_y, torus_x, torus_y, vector min, max,
 *     boolean bicubic) -> color, version 2
 *   coord is remapped exactly like mib_texture_remap does it in x and y (transform when
 *   transform[15] != 0, then repeat, alternate, torus, min/max crop; no offset; z is only
 *   transformed). The footprint is texture space 0's projected disc (radius 0.3 pixels, as
 *   above) taken through the same transform (its 3x3 part) and repeat factors (0 means 1), so
 *   the ellipse is continuous across the repeats and seams; then an elliptical, bilinear lookup
 *   at the remapped coord (eccmax 20). bicubic is not supported [the host's filter is
 *   bilinear]. Without a footprint: the plain lookup at the remapped coord.
 *
 * mib_lookup_background (vector zoom, vector pan, boolean torus_u, boolean torus_v,
 *     color texture tex) -> color, version 1
 *   Screen position s = (raster_x / x_resolution, raster_y / y_resolution) in [0, 1)^2 (no
 *   camera or resolution: s = (0, 0)). With zoom components 0 meaning 1:
 *     u = (s.x - pan.x - 0.5) / zoom.x + 0.5,  v = (s.y - pan.y - 0.5) / zoom.y + 0.5
 *   (zoom enlarges about the image centre [assumed]; pan shifts by a fraction of the image, so
 *   pan.x = 0.1 leaves the left 10 % blank). torus_u / torus_v wrap u / v into [0, 1);
 *   otherwise a coordinate outside [0, 1) gives transparent black (0, 0, 0, 0) and miTRUE
 *   (the background is simply empty there). Inside, tex is looked up at (u, v, 0).
 *
 * mib_lookup_spherical (vector dir, scalar rotate, color texture tex) -> color, version 1
 *   d = dir (world space), or when dir is the null vector the ray direction state->dir
 *   converted to world space; normalised. Latitude-longitude lookup [assumed layout]:
 *     u = frac(atan2(-d.z, d.x) / 2pi + rotate / 2pi)   (rotate in radians [assumed])
 *     v = acos(-d.y) / pi                               (0 straight down, 1 straight up)
 *
 * mib_lookup_cube1 (vector point, vector dir, vector size, color texture tex) -> color,
 *     version 1
 * mib_lookup_cube6 (vector point, vector dir, vector size, color texture tex_mx, tex_px,
 *     tex_my, tex_py, tex_mz, tex_pz) -> color, version 1
 *   A ray from point along dir (null dir: state->dir converted to world space [assumed: world
 *   space, as for the spherical lookup]) leaves the axis-aligned box of extent size centred at
 *   the origin [assumed]; a size component <= 0 makes the box the unit cube seen from its
 *   centre, i.e. point is ignored and only the direction counts [assumed]. The exit face is
 *   the one with the nearest positive plane distance; with q the exit point divided by size,
 *   face coordinates (s, t) in [0, 1] are [assumed orientation: as seen from inside, y up for
 *   the side faces]:
 *     +x: ( q.z + .5, q.y + .5)   -x: (-q.z + .5, q.y + .5)
 *     +z: (-q.x + .5, q.y + .5)   -z: ( q.x + .5, q.y + .5)
 *     +y: ( q.x + .5, q.z + .5)   -y: ( q.x + .5, -q.z + .5)
 *   cube6 looks the face's own texture up at (s, t, 0) (mx = -x ... pz = +z). cube1 uses one
 *   texture holding the six faces stacked top to bottom in the order -x, +x, -y, +y, -z, +z:
 *   face k (0..5 in that order) is looked up at (s, (5 - k + t) / 6, 0), t clamped to
 *   [0, 1) first so a lookup never bleeds into the neighbouring face.
 *
 * mib_lookup_cylindrical (transform xform, scalar begin, scalar end, color texture tex)
 *     -> color, version 1
 *   The ray (state->org, state->dir converted to world space) is transformed by xform (world
 *   to canonical cylinder space; ignored when xform[15] == 0) and intersected with the
 *   uncapped cylinder x^2 + y^2 = 1, -1 <= z <= 1. The first intersection in front of the ray
 *   (t > 0) inside the z range and the angular range is used: angle a = atan2(y, x) in
 *   [0, 2pi); when begin and end are not both 0 the hit must satisfy (a - begin) mod 2pi <=
 *   (end - begin) mod 2pi, or end - begin >= 2pi (full cylinder) [assumed wrap handling]. u = a / 2pi (+x is 0, -x is 0.5), v =
 *   (z + 1) / 2. No hit: (0, 0, 0, 0), miFALSE.
 * ---------------------------------------------------------------------------------------------
 */
#include "shader.h"

#define LOOKUP_TWO_PI 6.28318530717958647692

/* Defined in texgen.c (hidden): mib_texture_remap's repeat/alternate/torus/crop steps. */
miScalar mirage_base_remap_component(miScalar x, miScalar repeat, miBoolean alt, miBoolean torus,
                                     miScalar lo, miScalar hi);

static const miColor lookup_black = {0.0f, 0.0f, 0.0f, 0.0f};

static miBoolean lookup_at(miColor *result, miState *state, miTag tex, miScalar u, miScalar v,
                           miScalar w)
{
    miVector c;
    c.x = u;
    c.y = v;
    c.z = w;
    if (tex != miNULLTAG && mi_lookup_color_texture(result, state, tex, &c)) return miTRUE;
    *result = lookup_black;
    return miFALSE;
}

static double lookup_frac(double x)
{
    double f = x - floor(x);
    return f >= 1.0 ? 0.0 : f;
}

/* ---- mib_texture_lookup ---------------------------------------------------------------- */

struct mib_texture_lookup_params {
    miTag tex;
    miVector coord;
};

DLLEXPORT int mib_texture_lookup_version(void) { return 1; }

DLLEXPORT miBoolean mib_texture_lookup(miColor *result, miState *state,
                                       struct mib_texture_lookup_params *paras)
{
    miTag tex = *mi_eval_tag(&paras->tex);
    miVector c = *mi_eval_vector(&paras->coord);
    if (c.x < 0.0f || c.x >= 1.0f || c.y < 0.0f || c.y >= 1.0f) {
        *result = lookup_black;
        return miFALSE;
    }
    return lookup_at(result, state, tex, c.x, c.y, c.z);
}

/* ---- mib_texture_lookup2 --------------------------------------------------------------- */

struct mib_texture_lookup2_params {
    miTag tex;
    miScalar factor;
};

DLLEXPORT int mib_texture_lookup2_version(void) { return 1; }

DLLEXPORT miBoolean mib_texture_lookup2(miColor *result, miState *state,
                                        struct mib_texture_lookup2_params *paras)
{
    miTag tex = *mi_eval_tag(&paras->tex);
    double factor = *mi_eval_scalar(&paras->factor);
    int n = 0;
    miVector c;

    if (!state->tex_list) {
        *result = lookup_black;
        return miFALSE;
    }
    if (mi_query(miQ_NUM_TEXTURES, state, miNULLTAG, &n) && n <= 0) {
        *result = lookup_black;
        return miFALSE;
    }
    if (factor == 0.0) factor = 1.0;
    c = state->tex_list[0];
    return lookup_at(result, state, tex, (miScalar)(c.x * factor), (miScalar)(c.y * factor),
                     c.z);
}

/* ---- mib_texture_filter_lookup --------------------------------------------------------- */

struct mib_texture_filter_lookup_params {
    miTag tex;
    miVector coord;
    miScalar eccmax;
    miScalar maxminor;
    miScalar disc_r;
    miBoolean bilinear;
    miInteger space;
    miTag remap;
};

DLLEXPORT int mib_texture_filter_lookup_version(void) { return 3; }

DLLEXPORT miBoolean mib_texture_filter_lookup(miColor *result, miState *state,
                                              struct mib_texture_filter_lookup_params *paras)
{
    miTag tex = *mi_eval_tag(&paras->tex);
    miVector c = *mi_eval_vector(&paras->coord);
    miScalar eccmax = *mi_eval_scalar(&paras->eccmax);
    miScalar maxminor = *mi_eval_scalar(&paras->maxminor);
    miScalar disc_r = *mi_eval_scalar(&paras->disc_r);
    miBoolean bilinear = *mi_eval_boolean(&paras->bilinear);
    miInteger space = *mi_eval_integer(&paras->space);
    miTag remap = *mi_eval_tag(&paras->remap);
    miVector p[3], t[3];
    miMatrix st;
    miTexfilter filter;
    int i;

    if (tex == miNULLTAG) {
        *result = lookup_black;
        return miFALSE;
    }
    if (disc_r <= 0.0f) disc_r = 0.3f;
    if (space < 0) space = 0;
    if (mi_texture_filter_project(p, t, state, disc_r, (miUint)space)) {
        if (remap != miNULLTAG) {
            miVector saved = state->tex;
            for (i = 0; i < 3; i++) {
                miColor out; /* large enough for the vector result */
                state->tex = t[i];
                if (mi_call_shader_x(&out, miSHADER_TEXTURE, state, remap, NULL)) {
                    t[i].x = out.r;
                    t[i].y = out.g;
                    t[i].z = out.b;
                }
            }
            state->tex = saved;
        }
        if (mi_texture_filter_transform(st, p, t)) {
            memset(&filter, 0, sizeof filter);
            filter.eccmax = eccmax > 0.0f ? eccmax : 20.0f;
            filter.max_minor = maxminor;
            filter.circle_radius = disc_r;
            filter.bilinear = bilinear;
            st[12] = c.x;
            st[13] = c.y;
            st[14] = c.z;
            if (mi_lookup_filter_color_texture(result, state, tex, &filter, st)) return miTRUE;
            *result = lookup_black;
            return miFALSE;
        }
    }
    return lookup_at(result, state, tex, c.x, c.y, c.z);
}

/* ---- mib_texture_filter_lookup_2 ------------------------------------------------------- */

struct mib_texture_filter_lookup_2_params {
    miTag tex;
    miVector coord;
    miMatrix transform;
    miVector repeat;
    miBoolean alt_x;
    miBoolean alt_y;
    miBoolean torus_x;
    miBoolean torus_y;
    miVector min;
    miVector max;
    miBoolean bicubic;
};

DLLEXPORT int mib_texture_filter_lookup_2_version(void) { return 2; }

DLLEXPORT miBoolean mib_texture_filter_lookup_2(miColor *result, miState *state,
                                                struct mib_texture_filter_lookup_2_params *paras)
{
    miTag tex = *mi_eval_tag(&paras->tex);
    miVector c = *mi_eval_vector(&paras->coord);
    miMatrix m;
    miVector repeat, lo, hi, p[3], t[3];
    miBoolean alt_x, alt_y, torus_x, torus_y;

    memcpy(m, mi_eval_transform(paras->transform), sizeof(miMatrix));
    repeat = *mi_eval_vector(&paras->repeat);
    alt_x = *mi_eval_boolean(&paras->alt_x);
    alt_y = *mi_eval_boolean(&paras->alt_y);
    torus_x = *mi_eval_boolean(&paras->torus_x);
    torus_y = *mi_eval_boolean(&paras->torus_y);
    lo = *mi_eval_vector(&paras->min);
    hi = *mi_eval_vector(&paras->max);

    if (m[15] != 0.0f) mi_point_transform(&c, &c, m);
    c.x = mirage_base_remap_component(c.x, repeat.x, alt_x, torus_x, lo.x, hi.x);
    c.y = mirage_base_remap_component(c.y, repeat.y, alt_y, torus_y, lo.y, hi.y);
    if (tex != miNULLTAG && mi_texture_filter_project(p, t, state, 0.3f, 0)) {
        miVector a, b;
        miTexfilter filter;
        miMatrix st;
        mi_vector_sub(&a, &t[1], &t[0]);
        mi_vector_sub(&b, &t[2], &t[0]);
        if (m[15] != 0.0f) {
            mi_vector_transform(&a, &a, m);
            mi_vector_transform(&b, &b, m);
        }
        a.x *= repeat.x != 0.0f ? repeat.x : 1.0f;
        b.x *= repeat.x != 0.0f ? repeat.x : 1.0f;
        a.y *= repeat.y != 0.0f ? repeat.y : 1.0f;
        b.y *= repeat.y != 0.0f ? repeat.y : 1.0f;
        t[0] = c;
        mi_vector_add(&t[1], &c, &a);
        mi_vector_add(&t[2], &c, &b);
        if (mi_texture_filter_transform(st, p, t)) {
            memset(&filter, 0, sizeof filter);
            filter.eccmax = 20.0f;
            filter.circle_radius = 0.3f;
            filter.bilinear = miTRUE;
            if (mi_lookup_filter_color_texture(result, state, tex, &filter, st)) return miTRUE;
            *result = lookup_black;
            return miFALSE;
        }
    }
    return lookup_at(result, state, tex, c.x, c.y, c.z);
}

/* ---- mib_lookup_background ------------------------------------------------------------- */

struct mib_lookup_background_params {
    miVector zoom;
    miVector pan;
    miBoolean torus_u;
    miBoolean torus_v;
    miTag tex;
};

DLLEXPORT int mib_lookup_background_version(void) { return 1; }

DLLEXPORT miBoolean mib_lookup_background(miColor *result, miState *state,
                                          struct mib_lookup_background_params *paras)
{
    miVector zoom = *mi_eval_vector(&paras->zoom);
    miVector pan = *mi_eval_vector(&paras->pan);
    miBoolean torus_u = *mi_eval_boolean(&paras->torus_u);
    miBoolean torus_v = *mi_eval_boolean(&paras->torus_v);
    miTag tex = *mi_eval_tag(&paras->tex);
    double sx = 0.0, sy = 0.0, u, v;

    if (state->camera && state->camera->x_resolution > 0 && state->camera->y_resolution > 0) {
        sx = state->raster_x / (double)state->camera->x_resolution;
        sy = state->raster_y / (double)state->camera->y_resolution;
    }
    if (zoom.x == 0.0f) zoom.x = 1.0f;
    if (zoom.y == 0.0f) zoom.y = 1.0f;
    u = (sx - pan.x - 0.5) / zoom.x + 0.5;
    v = (sy - pan.y - 0.5) / zoom.y + 0.5;
    if (torus_u) u = lookup_frac(u);
    if (torus_v) v = lookup_frac(v);
    if (u < 0.0 || u >= 1.0 || v < 0.0 || v >= 1.0) {
        *result = lookup_black;
        return miTRUE;
    }
    return lookup_at(result, state, tex, (miScalar)u, (miScalar)v, 0.0f);
}

/* ---- direction helper ------------------------------------------------------------------ */

/* dir, or the world-space ray direction when dir is the null vector; normalised. */
static miVector lookup_world_dir(miState *state, const miVector *dir)
{
    miVector d = *dir;
    if (d.x == 0.0f && d.y == 0.0f && d.z == 0.0f) mi_vector_to_world(state, &d, &state->dir);
    mi_vector_normalize(&d);
    return d;
}

/* ---- mib_lookup_spherical -------------------------------------------------------------- */

struct mib_lookup_spherical_params {
    miVector dir;
    miScalar rotate;
    miTag tex;
};

DLLEXPORT int mib_lookup_spherical_version(void) { return 1; }

DLLEXPORT miBoolean mib_lookup_spherical(miColor *result, miState *state,
                                         struct mib_lookup_spherical_params *paras)
{
    miVector dir = *mi_eval_vector(&paras->dir);
    double rotate = *mi_eval_scalar(&paras->rotate);
    miTag tex = *mi_eval_tag(&paras->tex);
    miVector d = lookup_world_dir(state, &dir);
    double u, v, y;

    if (d.x == 0.0f && d.y == 0.0f && d.z == 0.0f) {
        *result = lookup_black;
        return miFALSE;
    }
    u = (d.x == 0.0f && d.z == 0.0f) ? 0.0 : atan2(-(double)d.z, (double)d.x) / LOOKUP_TWO_PI;
    u = lookup_frac(u + rotate / LOOKUP_TWO_PI);
    y = d.y < -1.0f ? -1.0 : (d.y > 1.0f ? 1.0 : (double)d.y);
    v = acos(-y) / M_PI;
    return lookup_at(result, state, tex, (miScalar)u, (miScalar)v, 0.0f);
}

/* ---- mib_lookup_cube1 / mib_lookup_cube6 ----------------------------------------------- */

/* Face index in the order -x, +x, -y, +y, -z, +z and the face coordinates (s, t), or -1. */
static int lookup_cube_face(miState *state, const miVector *point, const miVector *dir,
                            const miVector *size, double *s, double *t)
{
    miVector d = lookup_world_dir(state, dir);
    double o[3], dd[3], h[3], q[3], best = -1.0;
    int axis = -1, i;

    dd[0] = d.x; dd[1] = d.y; dd[2] = d.z;
    if (size->x <= 0.0f || size->y <= 0.0f || size->z <= 0.0f) {
        o[0] = o[1] = o[2] = 0.0;
        h[0] = h[1] = h[2] = 0.5;
    } else {
        o[0] = point->x; o[1] = point->y; o[2] = point->z;
        h[0] = 0.5 * size->x; h[1] = 0.5 * size->y; h[2] = 0.5 * size->z;
    }
    for (i = 0; i < 3; i++) {
        double dist;
        if (dd[i] == 0.0) continue;
        dist = ((dd[i] > 0.0 ? h[i] : -h[i]) - o[i]) / dd[i];
        if (dist > 0.0 && (axis < 0 || dist < best)) {
            best = dist;
            axis = i;
        }
    }
    if (axis < 0) return -1;
    for (i = 0; i < 3; i++) q[i] = (o[i] + best * dd[i]) / (2.0 * h[i]);
    switch (axis) {
    case 0:
        *s = dd[0] > 0.0 ? q[2] + 0.5 : -q[2] + 0.5;
        *t = q[1] + 0.5;
        return dd[0] > 0.0 ? 1 : 0;
    case 1:
        *s = q[0] + 0.5;
        *t = dd[1] > 0.0 ? q[2] + 0.5 : -q[2] + 0.5;
        return dd[1] > 0.0 ? 3 : 2;
    default:
        *s = dd[2] > 0.0 ? -q[0] + 0.5 : q[0] + 0.5;
        *t = q[1] + 0.5;
        return dd[2] > 0.0 ? 5 : 4;
    }
}

struct mib_lookup_cube1_params {
    miVector point;
    miVector dir;
    miVector size;
    miTag tex;
};

DLLEXPORT int mib_lookup_cube1_version(void) { return 1; }

DLLEXPORT miBoolean mib_lookup_cube1(miColor *result, miState *state,
                                     struct mib_lookup_cube1_params *paras)
{
    miVector point = *mi_eval_vector(&paras->point);
    miVector dir = *mi_eval_vector(&paras->dir);
    miVector size = *mi_eval_vector(&paras->size);
    miTag tex = *mi_eval_tag(&paras->tex);
    double s, t;
    int face = lookup_cube_face(state, &point, &dir, &size, &s, &t);

    if (face < 0) {
        *result = lookup_black;
        return miFALSE;
    }
    if (t < 0.0) t = 0.0;
    if (t > 0.999999) t = 0.999999;
    return lookup_at(result, state, tex, (miScalar)s, (miScalar)((5 - face + t) / 6.0), 0.0f);
}

struct mib_lookup_cube6_params {
    miVector point;
    miVector dir;
    miVector size;
    miTag tex_mx;
    miTag tex_px;
    miTag tex_my;
    miTag tex_py;
    miTag tex_mz;
    miTag tex_pz;
};

DLLEXPORT int mib_lookup_cube6_version(void) { return 1; }

DLLEXPORT miBoolean mib_lookup_cube6(miColor *result, miState *state,
                                     struct mib_lookup_cube6_params *paras)
{
    miVector point = *mi_eval_vector(&paras->point);
    miVector dir = *mi_eval_vector(&paras->dir);
    miVector size = *mi_eval_vector(&paras->size);
    miTag *faces[6];
    double s, t;
    int face = lookup_cube_face(state, &point, &dir, &size, &s, &t);

    faces[0] = &paras->tex_mx;
    faces[1] = &paras->tex_px;
    faces[2] = &paras->tex_my;
    faces[3] = &paras->tex_py;
    faces[4] = &paras->tex_mz;
    faces[5] = &paras->tex_pz;
    if (face < 0) {
        *result = lookup_black;
        return miFALSE;
    }
    return lookup_at(result, state, *mi_eval_tag(faces[face]), (miScalar)s, (miScalar)t, 0.0f);
}

/* ---- mib_lookup_cylindrical ------------------------------------------------------------ */

struct mib_lookup_cylindrical_params {
    miMatrix xform;
    miScalar begin;
    miScalar end;
    miTag tex;
};

DLLEXPORT int mib_lookup_cylindrical_version(void) { return 1; }

static double lookup_angle(double a)
{
    a = fmod(a, LOOKUP_TWO_PI);
    if (a < 0.0) a += LOOKUP_TWO_PI;
    return a;
}

DLLEXPORT miBoolean mib_lookup_cylindrical(miColor *result, miState *state,
                                           struct mib_lookup_cylindrical_params *paras)
{
    miMatrix m;
    double begin = *mi_eval_scalar(&paras->begin);
    double end = *mi_eval_scalar(&paras->end);
    miTag tex = *mi_eval_tag(&paras->tex);
    miVector o, d;
    double a, b, c, disc, roots[2], span;
    int i;

    memcpy(m, mi_eval_transform(paras->xform), sizeof(miMatrix));
    mi_point_to_world(state, &o, &state->org);
    mi_vector_to_world(state, &d, &state->dir);
    if (m[15] != 0.0f) {
        mi_point_transform(&o, &o, m);
        mi_vector_transform(&d, &d, m);
    }
    a = (double)d.x * d.x + (double)d.y * d.y;
    b = 2.0 * ((double)o.x * d.x + (double)o.y * d.y);
    c = (double)o.x * o.x + (double)o.y * o.y - 1.0;
    disc = b * b - 4.0 * a * c;
    if (a == 0.0 || disc < 0.0) {
        *result = lookup_black;
        return miFALSE;
    }
    roots[0] = (-b - sqrt(disc)) / (2.0 * a);
    roots[1] = (-b + sqrt(disc)) / (2.0 * a);
    span = end - begin;
    if (span < LOOKUP_TWO_PI) span = lookup_angle(span);
    for (i = 0; i < 2; i++) {
        double t = roots[i], x, y, z, ang;
        if (t <= 0.0) continue;
        x = o.x + t * d.x;
        y = o.y + t * d.y;
        z = o.z + t * d.z;
        if (z < -1.0 || z > 1.0) continue;
        ang = lookup_angle(atan2(y, x));
        if ((begin != 0.0 || end != 0.0) && lookup_angle(ang - begin) > span) continue;
        return lookup_at(result, state, tex, (miScalar)(ang / LOOKUP_TWO_PI),
                         (miScalar)((z + 1.0) / 2.0), 0.0f);
    }
    *result = lookup_black;
    return miFALSE;
}
