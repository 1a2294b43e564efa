/*
 * shader.h - the mirage shader interface (C ABI). THIS HEADER IS THE SPECIFICATION.
 *
 * mirage renders mental ray .mi scenes and runs shaders written for mental ray's shader model.
 * A shader library is a plain shared object (.so/.dll/.dylib) that includes this header and
 * exports unmangled C functions; the renderer (the "host") loads it, finds shaders by name and
 * exports the mi_* functions declared here. This file was written from scratch for mirage. It
 * follows mental ray's *interface* (names, types, field order, enum values, macro semantics) so
 * that existing shader sources compile unchanged; it is not a copy of any vendor header, and the
 * binary layout is mirage's own (pinned by shaderapi/tests/abi_layout_test.cpp).
 *
 * Language: C99, also valid C++ (all declarations have C linkage). Depends only on the C standard
 * headers <stddef.h>, <stdarg.h>, <string.h> and <math.h>. Versioning: see mirage_abi.h.
 *
 * ---------------------------------------------------------------------------------------------
 * WRITING A SHADER
 * ---------------------------------------------------------------------------------------------
 * For a .mi declaration `declare shader color "foo" (color "diffuse", scalar "k") version 1 ...`
 * the library exports (C++ sources: inside extern "C"):
 *
 *   struct foo_params { miColor diffuse; miScalar k; };   parameters in declaration order, plain
 *                                                         C layout (see "Parameter blocks")
 *   DLLEXPORT int foo_version(void) { return 1; }        must equal the declared `version N`;
 *                                                         called once, before anything else
 *   DLLEXPORT miBoolean foo_init(miState *state, struct foo_params *p, miBoolean *inst_req);
 *                                optional. Called once with p == NULL (global init); if it sets
 *                                *inst_req = miTRUE it is called again once per shader instance
 *                                with p set. Must not trace rays, call shaders or read sample
 *                                state (point, normal, ...). The host ignores the return value:
 *                                declaring it `void` is accepted, as most real shaders do.
 *   DLLEXPORT miBoolean foo_exit(miState *state, struct foo_params *p);
 *                                optional; mirrors init (once per instance, then with p == NULL).
 *                                Return value ignored, `void` accepted.
 *   DLLEXPORT miBoolean foo(miColor *result, miState *state, struct foo_params *p);
 *                                the shader. The type of `result` follows the declared return
 *                                type: color -> miColor*, scalar -> miScalar*, vector ->
 *                                miVector*, integer -> miInteger*, boolean -> miBoolean*,
 *                                transform -> miScalar* (16), geometry -> miTag*, struct {...} ->
 *                                pointer to a C struct with those members. Returns miFALSE when
 *                                the shader produced nothing (e.g. a light that does not reach
 *                                the point, a shadow ray fully blocked).
 *
 * Shaders never write into their parameter block, and read every parameter through mi_eval*()
 * (a parameter may be connected to another shader; see "Parameter evaluation").
 *
 * Thread safety: shaders run concurrently on several threads. No writes to parameters or shared
 * statics while rendering; per-instance data behind miQ_FUNC_USERPTR, per-thread data behind
 * miQ_FUNC_TLS_*; locks via mi_init_lock/mi_lock/mi_unlock or state->global_lock; random numbers
 * via mi_sample / mi_par_random, never rand().
 *
 * ---------------------------------------------------------------------------------------------
 * HOST SUPPORT STATUS (kept honest; update it with the host)
 * ---------------------------------------------------------------------------------------------
 * The host (engine/host, engine/host/api) exports every function declared here. Each group of
 * declarations is tagged:
 *
 *   [supported]    implemented by the host with the documented meaning: mirage_abi_version;
 *                  mi_eval and mi_eval_* (mi_phen_eval); mi_query for the codes its comment list
 *                  marks; memory; messages; matrix, vector and space conversions; reflection,
 *                  refraction and the BRDF helpers; the diffuse/glossy/anisotropic direction
 *                  samplers; noise; mi_sample and the random-number functions; light sampling
 *                  and light lists; mi_call_shader(_x), mi_call_material and
 *                  mi_call_{shadow,environment,volume}_material; opacity; shader
 *                  state; locks, mi_par_aborted, mi_abort, mi_par_nthreads; mi_db_access and
 *                  mi_db_unpin for string parameters; frame buffers (mi_fb_put/get) and output
 *                  images (mi_output_image_open, mi_img_get/put_*) for output shaders.
 *   [renderer]     implemented by the host and answered by the renderer's scene: tracing (eye,
 *                  transparent, reflection, refraction, environment, probe, continue, shadow,
 *                  shadow segments),
 *                  with the trace depth limits applied by the host. Until a renderer installs
 *                  its scene (and in the shader test bench) the world is empty: rays leave the
 *                  scene and get the environment, shadow rays are unoccluded, probes miss.
 *   [textures]     colour/scalar/vector texture lookups, mi_texture_info, the elliptical
 *                  filter (mi_lookup_filter_color_texture, mi_texture_filter_project,
 *                  mi_texture_filter_transform) and mi_raster_unit: shader textures are
 *                  called; image files (every format OpenImageIO reads, tiled .tx preferred) and
 *                  inline-pixel textures are read by the host's texture system (OpenImageIO's
 *                  TextureSystem; see section 8.4 for the coordinate conventions).
 *   [unsupported]  declared only so that existing sources compile and link. The host exports
 *                  them, returns miFALSE / zero / NULL results (black colours) and reports "not
 *                  supported" (a warning, once per function): photons and photon storage,
 *                  irradiance and final gathering, mi_call_{photon,photonvol}_material,
 *                  mi_choose_scatter_type, phenomenon cloning and cache flushing,
 *                  mi_ray_falloff, mi_ray_offset,
 *                  mi_db_access_type/mi_db_type/mi_db_size, mi_shader_info.
 *
 * Deliberately NOT declared (sources using them fail to compile, which is better than a silent
 * wrong answer): the geometry-shader scene API (mi_api_*, mi_geoshader_add_result), contour
 * shaders, lightmaps, the rest of the mental ray C++ interface (Interface::getOptions, the
 * framebuffer classes Access_fb/Edit_fb, the 3.6+ map, BSDF and output interfaces),
 * mi_eval_spectrum and the 3.11 connection predicates (mi_is_connected, mi_is_set, ...), the
 * block allocator, mi_db_create/mi_db_delete, mi_instance_info, mi_matrix_solve, noise gradient
 * variants, miIRRAD_DEFAULT, render-pass functions, miOutstate
 * (version-less output shaders) and the internal miFunction layout (state->shader is opaque).
 *
 * The C++ companion: mi_shader_if.h (C++ only, included by the shader source itself, NOT by
 * this header) provides the documented subset of mental ray 3.5's C++ interface: the light
 * iterator mi::shader::LightIterator, the Interface and LightList classes behind it, and the host
 * function mi_get_shader_interface.
 *
 * ---------------------------------------------------------------------------------------------
 * NOTATION
 * ---------------------------------------------------------------------------------------------
 * "Internal space" is the space state->point, ->normal, ->org, ->dir are expressed in; the
 * mi_*_to_* / mi_*_from_* functions convert from / to it. Comments marked [assumed] describe a
 * detail the research reference does not confirm (mirage's own choice where noted).
 */
#ifndef MIRAGE_SHADER_H
#define MIRAGE_SHADER_H

#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <math.h>

#include "mirage_abi.h"

/* Source-compatibility guards for `#ifdef RAYnn` in shader sources: this header offers the C
 * interface of the mental ray 2.x/3.0-3.4 generations. RAY35 and later are NOT defined here,
 * because sources test RAY35 to switch to the C++ light iterator. That needs mi_shader_if.h,
 * which this header does not include: mi_shader_if.h defines RAY35 itself (C++ only), so a
 * source that includes it gets the 3.5 path, and one that does not keeps its working 3.4 path
 * instead of failing on an undeclared LightIterator. C never gets RAY35: the iterator is C++. */
#define RAY2
#define RAY3
#define RAY31
#define RAY32
#define RAY33
#define RAY34

/* Provided when <math.h> does not define them (strict C99 does not). */
#ifndef M_PI
#  define M_PI 3.14159265358979323846
#endif
#ifndef M_PI_2
#  define M_PI_2 1.57079632679489661923
#endif
#ifndef M_SQRT1_2
#  define M_SQRT1_2 0.70710678118654752440
#endif

/* printf-style checking of the message functions' format strings (GCC/Clang only). */
#if defined(__GNUC__)
#  define MI_PRINTF_LIKE(fmt, first) __attribute__((format(printf, fmt, first)))
#else
#  define MI_PRINTF_LIKE(fmt, first)
#endif

MI_BEGIN_C_DECLS

/* =============================================================================================
 * 1. SCALAR AND AGGREGATE TYPES
 * ============================================================================================= */

/* Boolean: a plain int (so `miBoolean b = (x > y);` compiles in C++). Any non-zero is true. */
typedef int miBoolean;
#define miFALSE 0
#define miTRUE 1
typedef unsigned char miCBoolean; /* one-byte boolean, for packed structs */

typedef signed char miSint1;
typedef short miSint2;
typedef int miSint4;
typedef unsigned char miUint1;
typedef unsigned short miUint2;
typedef unsigned int miUint4;
typedef unsigned int miUint;
typedef unsigned char miUchar;
typedef unsigned short miUshort;
typedef signed char miSchar;
#if defined(_WIN64)
typedef unsigned long long miUlong; /* 64-bit on Win64, as `unsigned long` is elsewhere */
typedef long long miSlong;
#else
typedef unsigned long miUlong;
typedef long miSlong;
#endif

typedef int miInteger;      /* .mi `integer` parameter */
typedef float miScalar;     /* .mi `scalar` parameter; all shading math is single precision */
typedef double miGeoScalar; /* double-precision geometry scalar */
typedef unsigned short miIndex;  /* small index; miNULL_INDEX is "none" */
typedef unsigned int miGeoIndex; /* geometry index; miNULL_GEOINDEX is "none" */

/* Handle of a scene database element (shader, texture, light instance, string, user data...).
 * 32 bits. miNULLTAG means "none". */
typedef miUint miTag;
#define miNULLTAG ((miTag)0)
#define miNOLIGHTS ((miTag)~0u)  /* light-list terminator/marker value */
#define miGHOSTTAG ((miTag)~0u)  /* ghost (connection) marker value */
#define miPARAMTAG ((miTag)~1u)  /* marks a parameter that was set directly (not connected) */

typedef miSint4 miThreadID; /* thread number */
typedef miSint4 miHostID;   /* host number (always 0: mirage renders on one machine) */

/* Three-component vector: points, directions, normals, texture coordinates. 12 bytes. */
typedef struct miVector {
    miScalar x, y, z;
} miVector;

/* Two-component vector (texture space). */
typedef struct miVector2d {
    miScalar u, v;
} miVector2d;

/* Double-precision vectors. */
typedef struct miGeoVector {
    miGeoScalar x, y, z;
} miGeoVector;
typedef struct miGeoVector2d {
    miGeoScalar u, v;
} miGeoVector2d;

/* Quaternion (x, y, z) imaginary part, w real part [assumed]. */
typedef struct miQuaternion {
    miScalar x, y, z, w;
} miQuaternion;

/* RGBA colour, linear, unclamped. 16 bytes. A .mi colour given with three components gets
 * alpha 1 (mental ray's parser rule); an omitted colour parameter is all zero. */
typedef struct miColor {
    float r, g, b, a;
} miColor;

/* Closed interval [min, max]. */
typedef struct miRange {
    miScalar min, max;
} miRange;
typedef struct miGeoRange {
    miGeoScalar min, max;
} miGeoRange;

/* 4x4 matrix, 16 floats, row-vector convention: a point p transforms as p' = p * M, so
 * m[0..3] is the first row and the translation sits in the last row, m[12], m[13], m[14];
 * m[15] is 1 for an affine matrix. Shaders conventionally treat a matrix with m[15] == 0 as
 * "no matrix given". As a function parameter, miMatrix decays to miScalar*. */
typedef miScalar miMatrix[16];

/* A pointer kept 8 bytes wide on every platform (for structs shared with the database). */
typedef union miPointer {
    void *p;
    miUint1 padding[8];
} miPointer;

/* A lock; initialise with mi_init_lock, release with mi_delete_lock. The host owns the
 * pointed-to object. 8 bytes on every platform. Passed BY VALUE to mi_lock / mi_unlock. */
struct miLock_impl; /* host-defined */
typedef union miLock {
    struct miLock_impl *lock;
    int padding[2];
} miLock;

typedef miBoolean (*miFunction_ptr)(void); /* generic function pointer */

/* Opaque host-owned types: shaders only pass pointers to them around. */
struct miTs;               /* per-thread host data (state->ts) */
struct miFunction;         /* a shader instance (state->shader); its layout is not public */
struct miIrrad_options;    /* options of mi_compute_avg_radiance */
typedef struct miImg_image miImg_image; /* an image (frame buffer, texture) */

/* Numeric constants. */
#define miSCALAR_EPSILON 1e-5f
#define miGEO_SCALAR_EPSILON 1e-9
#define miHUGE_SCALAR 1e36f
#define miHUGE_INT 2147483647
#define miNULL_INDEX 0xffff
#define miNULL_GEOINDEX 0xffffffffu

#define MAX_TEX 64  /* maximum number of texture spaces */
#define NO_DERIVS 5 /* number of entries of state->derivs */

/* =============================================================================================
 * 2. RAY AND SHADER TYPES
 * ============================================================================================= */

/* Type of the ray that caused the current shader call (state->type). DO NOT RENUMBER: the
 * values are ABI constants, appended to only. */
typedef enum miRay_type {
    miRAY_EYE = 0,                   /* primary ray from the camera */
    miRAY_TRANSPARENT = 1,           /* continuation through a transparent surface */
    miRAY_REFLECT = 2,               /* reflection ray */
    miRAY_REFRACT = 3,               /* refraction ray */
    miRAY_LIGHT = 4,                 /* light ray: a light shader is being evaluated */
    miRAY_SHADOW = 5,                /* shadow ray: a shadow shader is being evaluated */
    miRAY_ENVIRONMENT = 6,           /* environment lookup */
    miRAY_NONE = 7,                  /* no ray (e.g. a shader called outside tracing) */
    miPHOTON_ABSORB = 8,             /* photon absorbed */
    miPHOTON_LIGHT = 9,              /* photon emitted from a light */
    miPHOTON_REFLECT_SPECULAR = 10,
    miPHOTON_REFLECT_GLOSSY = 11,
    miPHOTON_REFLECT_DIFFUSE = 12,
    miPHOTON_TRANSMIT_SPECULAR = 13,
    miPHOTON_TRANSMIT_GLOSSY = 14,
    miPHOTON_TRANSMIT_DIFFUSE = 15,
    miRAY_DISPLACE = 16,             /* displacement shader call */
    miRAY_OUTPUT = 17,               /* output shader call */
    miPHOTON_SCATTER_VOLUME = 18,    /* photon scattered in a volume */
    miPHOTON_TRANSPARENT = 19,       /* photon passing a transparent surface */
    miRAY_FINALGATHER = 20,          /* final-gather ray */
    miRAY_LM_VERTEX = 21,            /* light-map vertex call */
    miRAY_LM_MESH = 22,              /* light-map mesh call */
    miPHOTON_EMIT_GLOBILLUM = 23,    /* photon emission for global illumination */
    miPHOTON_EMIT_CAUSTIC = 24,      /* photon emission for caustics */
    miRAY_PROBE = 25,                /* probe ray (mi_trace_probe): intersection only */
    miRAY_HULL = 26,                 /* ray passing a hull (volume boundary) */
    miPHOTON_HULL = 27,              /* photon passing a hull */
    miRAY_NO_TYPES = 28              /* number of ray types; not a ray type */
} miRay_type;

/* True for a primary (eye) ray. */
#define miRAY_PRIMARY(r) ((r) == miRAY_EYE)
/* True for a secondary ray: transparent, reflect, refract, light, shadow, environment or none
 * (EYE < r < PHOTON_ABSORB), final gather or hull. */
#define miRAY_SECONDARY(r) \
    (((r) > miRAY_EYE && (r) < miPHOTON_ABSORB) || (r) == miRAY_FINALGATHER || (r) == miRAY_HULL)
/* True for any photon type (every miPHOTON_* value). */
#define miRAY_PHOTON(r)                                                                     \
    (((r) >= miPHOTON_ABSORB && (r) <= miPHOTON_TRANSMIT_DIFFUSE) ||                        \
     (r) == miPHOTON_SCATTER_VOLUME || (r) == miPHOTON_TRANSPARENT ||                       \
     (r) == miPHOTON_EMIT_GLOBILLUM || (r) == miPHOTON_EMIT_CAUSTIC || (r) == miPHOTON_HULL)

/* Kind of shader, as passed to mi_call_shader. ABI constants; DO NOT RENUMBER. */
typedef enum miShader_type {
    miSHADER_LENS = 0,
    miSHADER_MATERIAL = 1,
    miSHADER_LIGHT = 2,
    miSHADER_SHADOW = 3,
    miSHADER_ENVIRONMENT = 4,
    miSHADER_VOLUME = 5,
    miSHADER_TEXTURE = 6,
    miSHADER_PHOTON = 7,
    miSHADER_GEOMETRY = 8,
    miSHADER_DISPLACE = 9,
    miSHADER_PHOTON_EMITTER = 10,
    miSHADER_OUTPUT = 11,
    miSHADER_OTHER = 12,
    miSHADER_LIGHTMAP = 13,
    miSHADER_PHOTONVOL = 14,
    miSHADER_STATE = 15,
    miSHADER_CONTOUR = 16,
    miSHADER_NO_TYPES = 17 /* number of shader types; not a shader type */
} miShader_type;

/* =============================================================================================
 * 3. CAMERA AND OPTIONS (read-only views for shaders)
 * =============================================================================================
 * These carry only the fields shaders are documented to read. They are mirage's own layout
 * (append-only, see mirage_abi.h); field types marked [assumed] are mirage's choice. */

/* Image window in pixels: only pixels with xl <= x < xh, yl <= y < yh are rendered [assumed:
 * half-open]. */
typedef struct miCamera_window {
    int xl, yl, xh, yh;
} miCamera_window;

typedef struct miCamera {
    miBoolean orthographic;   /* orthographic instead of perspective projection */
    miScalar focal;           /* focal distance (distance of the image plane) */
    miScalar aperture;        /* width of the image plane, same units as focal */
    miScalar aspect;          /* aspect ratio: x_resolution / y_resolution for square pixels */
    miRange clip;             /* near and far clipping distances */
    int x_resolution;         /* image width in pixels */
    int y_resolution;         /* image height in pixels */
    miCamera_window window;   /* rendered sub-window */
    miTag volume;             /* camera volume shader, or miNULLTAG */
    miTag environment;        /* camera environment shader, or miNULLTAG */
    miTag lens;               /* lens shader (list), or miNULLTAG */
    miTag output;             /* output shader / file list, or miNULLTAG */
    int frame;                /* frame number */
    miScalar frame_time;      /* frame time (seconds) */
    int frame_field;          /* 0: whole frame, 1: odd field, 2: even field [assumed] */
    miScalar x_offset;        /* image-plane shift in pixels, x */
    miScalar y_offset;        /* image-plane shift in pixels, y */
    miTag userdata;           /* camera user data, or miNULLTAG */
    miTag pass;               /* render-pass list, or miNULLTAG [assumed type] */
    miScalar focus;           /* depth-of-field focus distance */
    miScalar radius;          /* depth-of-field lens radius (0: pinhole) */
} miCamera;

typedef struct miOptions {
    int reflection_depth;          /* maximum reflection depth */
    int refraction_depth;          /* maximum refraction depth */
    int trace_depth;               /* maximum sum of reflection and refraction depth */
    int shadow;                    /* shadow mode: 0 off, 1 on, 'l' sorted, 's' segments
                                      (mental ray's encoding) */
    miBoolean finalgather;         /* final gathering enabled [assumed: non-zero = on] */
    int finalgather_rays;          /* final-gather rays per point */
    miScalar finalgather_maxradius; /* final-gather maximum radius */
    miScalar finalgather_minradius; /* final-gather minimum radius */
    int globillum_accuracy;        /* photons used per global-illumination estimate */
    miScalar globillum_radius;     /* global-illumination lookup radius */
    int caustic_accuracy;          /* photons used per caustic estimate */
    miScalar caustic_radius;       /* caustic lookup radius */
    int render_space;              /* internal space: 'c' camera, 'o' object, 'w' world...
                                      [assumed encoding: the character code] */
    miColor luminance_weight;      /* weights of r, g, b in mi_luminance */
    miScalar gamma;                /* output gamma */
} miOptions;

/* =============================================================================================
 * 4. THE SHADING STATE
 * =============================================================================================
 * One miState exists per ray being shaded; the host owns it and passes it to every shader. A
 * shader reads it freely and may change the fields that describe the current hit (point,
 * normal, tex, ...) only for calls it makes itself; it never frees it. Fields appear in
 * mental ray's documented order. Notes on the 3.11 generation are informational: mirage keeps
 * the 3.5/3.6 field set.
 *
 * Layout notes (x86-64): pointers are 8-aligned, `double` is 8-aligned; implicit padding
 * holes exist after dot_nd, motion, tex, count and user_size (see the layout test). */

#define MI_STATE_VERSION 2 /* value of state->version */

typedef struct miState {
    int version;                   /* state/interface version: MI_STATE_VERSION */
    miTag camera_inst;             /* camera instance */
    miCamera *camera;              /* camera (read-only for shaders; 3.11 makes it const) */
    miOptions *options;            /* render options (read-only; 3.11 makes it const) */
    miLock global_lock;            /* one lock shared by all shaders */
    miUint qmc_instance;           /* QMC sequence instance of this ray tree (for mi_sample) */
    miUint pad;                    /* padding, ALWAYS present in mirage (mental ray had it
                                      only under BIT64, a classic ABI hazard); unused */
    struct miTs *ts;               /* thread-local host data; internal, do not touch */
    float raster_x;                /* raster (pixel) x position of the sample */
    float raster_y;                /* raster (pixel) y position of the sample */
    struct miState *parent;        /* parent state: NULL for the first eye ray; for a shadow
                                      ray, the state of the light ray */
    miRay_type type;               /* type of the ray being shaded (miRAY_*) */
    miUchar qmc_component;         /* next QMC component */
    miUint1 scanline;              /* non-zero if the ray was intersected by the scanline
                                      renderer (always 0 in mirage) */
    miCBoolean inv_normal;         /* normals were flipped because the back side was hit */
    char face;                     /* faces considered: 'f' front, 'b' back, 'a' all */
    void *spare0;                  /* unused (3.11: msl_state) */
    void *cache;                   /* host cache pointer; internal (3.11: spare) */
    int reflection_level;          /* current reflection depth */
    int refraction_level;          /* current refraction depth */
    miVector org;                  /* ray origin; for light and shadow rays the light position */
    miVector dir;                  /* ray direction (unit length); for light and shadow rays it
                                      points from the light toward the intersection */
    double dist;                   /* ray length (distance from org to the hit, 0 if none) */
    float time;                    /* shutter time of the sample */
    miScalar ior;                  /* index of refraction of the outgoing (refracted) ray */
    miScalar ior_in;               /* index of refraction of the incoming ray's medium */
    miTag material;                /* material of the hit primitive (miNULLTAG if no hit) */
    miTag volume;                  /* volume shader in effect */
    miTag environment;             /* environment shader in effect */
    miTag refraction_volume;       /* volume shader for refracted rays */
    miUint label;                  /* label of the hit object */
    miTag instance;                /* instance of the hit object */
    miTag light_instance;          /* light instance (in light and shadow shaders) */
    void *pri;                     /* hit primitive, internal; pri != NULL means "there is a
                                      hit" (3.11: struct miRc_intersection *) */
    int pri_idx;                   /* index of the hit primitive (3.11: replaced by the
                                      float `importance`) */
    float bary[4];                 /* barycentric coordinates of the hit */
    miVector point;                /* hit point, internal space */
    miVector normal;               /* interpolated shading normal, facing the ray, unit length */
    miVector normal_geom;          /* geometric normal, facing the ray, unit length */
    miScalar dot_nd;               /* dot(normal, dir); for light rays the dot product of the
                                      parent's normal with the light direction */
    double shadow_tol;             /* self-shadowing tolerance */
    miVector *tex_list;            /* texture coordinates, one per texture space (MAX_TEX) */
    miVector *bump_x_list;         /* bump basis u vector, one per texture space */
    miVector *bump_y_list;         /* bump basis v vector, one per texture space */
    miVector motion;               /* motion vector of the hit point */
    miVector *derivs;              /* NO_DERIVS surface derivatives: dP/du, dP/dv, d2P/du2,
                                      d2P/dv2, d2P/dudv */
    miVector tex;                  /* coordinate for a texture shader's lookup */
    const struct miFunction *shader; /* the shader currently running; opaque in mirage */
    struct miState *child;         /* child state after a trace call or mi_trace_probe: e.g.
                                      child->dist, child->point, child->instance */
    short thread;                  /* number of the current thread */
    miUshort count;                /* area-light sample counter */
    void *user;                    /* user data attached to the state by a shader */
    int user_size;                 /* size of *user in bytes */
} miState;

/* =============================================================================================
 * 5. SHADER ENTRY-POINT TYPES
 * ============================================================================================= */

/* Shader: see "WRITING A SHADER" for the real type of `result` and `paras`. */
typedef miBoolean (*miShader)(miColor *result, miState *state, void *paras);
/* Shader called through mi_call_shader_x: one extra argument. */
typedef miBoolean (*miShaderx)(miColor *result, miState *state, void *paras, void *arg);
/* foo_init / foo_exit / foo_version. The host ignores init/exit return values. */
typedef miBoolean (*miShader_init)(miState *state, void *paras, miBoolean *inst_init_req);
typedef miBoolean (*miShader_exit)(miState *state, void *paras);
typedef int (*miShader_version)(void);

/* =============================================================================================
 * 6. PARAMETER BLOCKS AND PARAMETER EVALUATION
 * =============================================================================================
 * Parameter blocks. A declaration's parameters become C struct members in declaration order
 * with ordinary C layout: boolean -> miBoolean, integer -> miInteger, scalar -> miScalar,
 * vector -> miVector, color -> miColor, transform -> miMatrix, and every kind of reference
 * (shader, color/scalar/vector texture, light, material, geometry, lightprofile, data, string)
 * -> miTag. `struct {...}` nests a C struct. `array T "x"` becomes three members
 * `int i_x; int n_x; T x[1];`: the n_x elements start at x[i_x] (they live after the fixed
 * block). A `string` is a tag of a database string: (char *)mi_db_access(tag), then
 * mi_db_unpin(tag).
 *
 * Parameter evaluation. A parameter may hold a literal, be connected to another shader's result
 * (or one member of a struct result), or be bound to a phenomenon interface parameter. Shaders
 * therefore read parameters only through mi_eval (or the typed macros below), passing the
 * ADDRESS of the member inside their parameter block. The host evaluates connections LAZILY: an
 * upstream shader runs only when one of its consumers calls mi_eval on the connected
 * parameter, and the host caches that result for the current shading point (each upstream
 * shader runs at most once per point; a texture lookup at an explicit coordinate,
 * mi_lookup_*_texture, evaluates the texture's own inputs anew). The returned pointer is
 * valid until the shader returns or calls anything that may run other shaders (mi_eval on
 * another parameter, tracing, mi_call_*): copy the value out, as in
 *     miColor diffuse = *mi_eval_color(&paras->diffuse);
 * For an unconnected parameter mi_eval returns `param` itself. */

/* [supported] Address of the current value of the parameter whose address in the current
 * shader's parameter block is `param`. Never NULL for a valid param. */
void *mi_eval(miState *state, void *param);
/* [supported] The phenomenon/connection evaluation step; in mirage identical to mi_eval. */
void *mi_phen_eval(miState *state, void *param);

/* Typed wrappers. ALL OF THEM USE A VARIABLE NAMED `state` (miState *) FROM THE CALLER'S
 * SCOPE, take the address of a parameter-block member and return a POINTER to its value. */
#define mi_eval_boolean(p) ((miBoolean *)mi_eval(state, (void *)(p)))
#define mi_eval_integer(p) ((miInteger *)mi_eval(state, (void *)(p)))
#define mi_eval_scalar(p) ((miScalar *)mi_eval(state, (void *)(p)))
#define mi_eval_vector(p) ((miVector *)mi_eval(state, (void *)(p)))
#define mi_eval_transform(p) ((miScalar *)mi_eval(state, (void *)(p))) /* 16 miScalars */
#define mi_eval_color(p) ((miColor *)mi_eval(state, (void *)(p)))
#define mi_eval_tag(p) ((miTag *)mi_eval(state, (void *)(p)))

/* =============================================================================================
 * 7. VECTOR AND MATRIX MACROS
 * =============================================================================================
 * All arguments are POINTERS (mi_vector_normalize(&v)), except the scalars f and d. Macros may
 * evaluate their arguments more than once: pass no expressions with side effects. Results are
 * miScalar unless the name ends in _d (double). The statement macros are expressions of type
 * void. Where the reference does not spell out an operation, the obvious meaning is [assumed]
 * and noted. */

#define MI_SQRT(x) sqrt((double)(x)) /* square root used by the norm macros (double result) */

/* r = -r */
#define mi_vector_neg(r) ((void)((r)->x = -(r)->x, (r)->y = -(r)->y, (r)->z = -(r)->z))
/* r = a + b (r may alias a or b) */
#define mi_vector_add(r, a, b) \
    ((void)((r)->x = (a)->x + (b)->x, (r)->y = (a)->y + (b)->y, (r)->z = (a)->z + (b)->z))
/* r = a - b (r may alias a or b) */
#define mi_vector_sub(r, a, b) \
    ((void)((r)->x = (a)->x - (b)->x, (r)->y = (a)->y - (b)->y, (r)->z = (a)->z - (b)->z))
/* r = r * f, f any arithmetic scalar (the product is formed in double and rounded, which for a
 * float f equals the float product) */
#define mi_vector_mul(r, f)                                                              \
    ((void)((r)->x = (miScalar)((double)(r)->x * (f)),                                   \
            (r)->y = (miScalar)((double)(r)->y * (f)),                                   \
            (r)->z = (miScalar)((double)(r)->z * (f))))
/* r = r / d, d any arithmetic scalar; does nothing when d == 0 */
#define mi_vector_div(r, d)                                                              \
    ((d) != 0 ? (void)((r)->x = (miScalar)((double)(r)->x / (d)),                        \
                       (r)->y = (miScalar)((double)(r)->y / (d)),                        \
                       (r)->z = (miScalar)((double)(r)->z / (d)))                        \
              : (void)0)
/* same as mi_vector_div (which already divides in double); kept for source compatibility */
#define mi_vector_div_d(r, d)                                                            \
    ((d) != 0 ? (void)((r)->x = (miScalar)((double)(r)->x / (double)(d)),                \
                       (r)->y = (miScalar)((double)(r)->y / (double)(d)),                \
                       (r)->z = (miScalar)((double)(r)->z / (double)(d)))                \
              : (void)0)
/* r = a x b (cross product). r must NOT alias a or b. */
#define mi_vector_prod(r, a, b)                                 \
    ((void)((r)->x = (a)->y * (b)->z - (a)->z * (b)->y,         \
            (r)->y = (a)->z * (b)->x - (a)->x * (b)->z,         \
            (r)->z = (a)->x * (b)->y - (a)->y * (b)->x))
/* dot product a . b (miScalar) */
#define mi_vector_dot(a, b) ((a)->x * (b)->x + (a)->y * (b)->y + (a)->z * (b)->z)
/* dot product a . b computed in double (double) */
#define mi_vector_dot_d(a, b) \
    ((double)(a)->x * (b)->x + (double)(a)->y * (b)->y + (double)(a)->z * (b)->z)
/* length |r| (miScalar) */
#define mi_vector_norm(r) ((miScalar)MI_SQRT(mi_vector_dot(r, r)))
/* length |r| computed in double (double) */
#define mi_vector_norm_d(r) sqrt(mi_vector_dot_d(r, r))
/* r = r / |r|; a zero-length vector is left unchanged. Implemented by a function so that r is
 * evaluated once. */
#define mi_vector_normalize(r) mirage_vector_normalize_inline(r)
/* as mi_vector_normalize, with the length computed in double */
#define mi_vector_normalize_d(r) mirage_vector_normalize_d_inline(r)
/* r = component-wise minimum of a and b [assumed meaning] */
#define mi_vector_min(r, a, b)                                  \
    ((void)((r)->x = (a)->x < (b)->x ? (a)->x : (b)->x,         \
            (r)->y = (a)->y < (b)->y ? (a)->y : (b)->y,         \
            (r)->z = (a)->z < (b)->z ? (a)->z : (b)->z))
/* r = component-wise maximum of a and b [assumed meaning] */
#define mi_vector_max(r, a, b)                                  \
    ((void)((r)->x = (a)->x > (b)->x ? (a)->x : (b)->x,         \
            (r)->y = (a)->y > (b)->y ? (a)->y : (b)->y,         \
            (r)->z = (a)->z > (b)->z ? (a)->z : (b)->z))
/* determinant of the 3x3 matrix with rows a, b, c, i.e. a . (b x c) (miScalar) [assumed
 * meaning] */
#define mi_vector_det(a, b, c)                                  \
    ((a)->x * ((b)->y * (c)->z - (b)->z * (c)->y) +             \
     (a)->y * ((b)->z * (c)->x - (b)->x * (c)->z) +             \
     (a)->z * ((b)->x * (c)->y - (b)->y * (c)->x))
/* distance |a - b| (miScalar) [assumed meaning] */
#define mi_vector_dist(a, b)                                                            \
    ((miScalar)MI_SQRT(((a)->x - (b)->x) * ((a)->x - (b)->x) +                           \
                       ((a)->y - (b)->y) * ((a)->y - (b)->y) +                           \
                       ((a)->z - (b)->z) * ((a)->z - (b)->z)))

/* a = b (copy 16 elements; destination first, like memcpy) [assumed argument order] */
#define mi_matrix_copy(a, b) ((void)memcpy((a), (b), sizeof(miMatrix)))
/* a = all zeros (note: m[15] == 0 then reads as "no matrix") */
#define mi_matrix_null(a) ((void)memset((a), 0, sizeof(miMatrix)))

/* Helpers behind mi_vector_normalize(_d); not part of the mental ray interface. */
static inline void mirage_vector_normalize_inline(miVector *v)
{
    double len = sqrt((double)v->x * v->x + (double)v->y * v->y + (double)v->z * v->z);
    if (len > 0.0) {
        miScalar inv = (miScalar)(1.0 / len);
        v->x *= inv;
        v->y *= inv;
        v->z *= inv;
    }
}
static inline void mirage_vector_normalize_d_inline(miVector *v)
{
    double len = sqrt((double)v->x * v->x + (double)v->y * v->y + (double)v->z * v->z);
    if (len > 0.0) {
        v->x = (miScalar)(v->x / len);
        v->y = (miScalar)(v->y / len);
        v->z = (miScalar)(v->z / len);
    }
}

/* =============================================================================================
 * 8. HOST FUNCTIONS
 * =============================================================================================
 * Exported by the host. Unless stated otherwise, miBoolean results mean success (miTRUE) or
 * failure / nothing (miFALSE). Argument lists follow mental ray; those the reference does not
 * spell out are marked [assumed]. */

/* ---- 8.1 Tracing [renderer] ------------------------------------------------------------- */

/* Lens shaders: trace a primary ray from org along dir; result receives its colour. */
miBoolean mi_trace_eye(miColor *result, miState *state, miVector *org, miVector *dir);
/* Continue the current ray through the hit surface (transparency). */
miBoolean mi_trace_transparent(miColor *result, miState *state);
/* Trace a reflection ray from state->point along dir. A ray that hits nothing gets the
 * environment shader's colour (miTRUE); miFALSE: depth exceeded (result untouched), or nothing
 * hit and no environment (result black). The same holds for refraction, transparent, continue,
 * eye and environment rays. */
miBoolean mi_trace_reflection(miColor *result, miState *state, miVector *dir);
/* Trace a refraction ray from state->point along dir (uses state->ior / ior_in). */
miBoolean mi_trace_refraction(miColor *result, miState *state, miVector *dir);
/* Look up the environment in direction dir, no intersection. */
miBoolean mi_trace_environment(miColor *result, miState *state, miVector *dir);
/* Intersect only, no shading: fills state->child (dist, point, instance, ...). NOTE THE
 * ARGUMENT ORDER: dir before org. miFALSE: nothing hit. */
miBoolean mi_trace_probe(miState *state, const miVector *dir, const miVector *org);
/* Continue the current ray beyond the current hit as if the surface were absent. */
miBoolean mi_trace_continue(miColor *result, miState *state);
/* Light shaders: attenuate result by the shadows between the light and the point. miFALSE:
 * fully shadowed. */
miBoolean mi_trace_shadow(miColor *result, miState *state);
/* Run the material (and, for the variants, its shadow, environment, volume, photon or photon
 * volume shader) of the hit described by state, e.g. mi_call_material(&c, state->child) after
 * mi_trace_probe. */
miBoolean mi_call_material(miColor *result, miState *state);
/* Set / get the opacity the current material reports for the hit (default: opaque). */
void mi_opacity_set(miState *state, const miColor *opacity);
miBoolean mi_opacity_get(miState *state, miColor *opacity);

/* ---- 8.2 Tracing [renderer: shadow segments; supported: mi_call_{shadow,environment,volume}_
 * material; unsupported: the photon variants, mi_ray_falloff, mi_ray_offset] --------------- */

miBoolean mi_trace_shadow_seg(miColor *result, miState *state);
miBoolean mi_continue_shadow_seg(miColor *result, miState *state);
miBoolean mi_call_shadow_material(miColor *result, miState *state);
miBoolean mi_call_environment_material(miColor *result, miState *state);
miBoolean mi_call_volume_material(miColor *result, miState *state);
miBoolean mi_call_photon_material(miColor *result, miState *state);
miBoolean mi_call_photonvol_material(miColor *result, miState *state);
/* Ray falloff distances (start, stop) and ray offset in effect for the ray. */
miBoolean mi_ray_falloff(const miState *state, double *start, double *stop);
miBoolean mi_ray_offset(const miState *state, double *offset);

/* ---- 8.3 Lights [supported] ------------------------------------------------------------- */

/* Sample light instance light_inst from state->point. Loop idiom:
 *     int samples = 0; miColor sum = {0,0,0,0}, c; miVector dir; miScalar dot_nl;
 *     while (mi_sample_light(&c, &dir, &dot_nl, state, light, &samples)) { ...accumulate... }
 *     if (samples) ...divide the sum by samples...
 * result: light colour arriving (shadows applied), dir: unit direction toward the light,
 * dot_nl: dot(normal, dir). Returns miFALSE when sampling is finished. */
miBoolean mi_sample_light(miColor *result, miVector *dir, miScalar *dot_nl, miState *state,
                          miTag light_inst, int *samples);
/* mental ray 1.x's light call, for shaders of that era (since ABI 1.1): every sample of light
 * instance `light` as mi_sample_light's loop takes them, averaged into *result; *dir is the unit
 * mean direction toward the samples and *dot_nl their mean N.L. Returns miFALSE (black result)
 * when the light is behind the surface or delivers no light. New shaders use mi_sample_light,
 * whose loop lets them weigh each sample. */
miBoolean mi_trace_light(miColor *result, miVector *dir, miScalar *dot_nl, miState *state, miTag light);
/* Turn a shader's light array into the effective light list: inclusive adds the instance light
 * list (mode 1), exclusive removes the given lights from the global list (mode 2). *lights and
 * *n are updated in place; the list is owned by the host. */
miBoolean mi_inclusive_lightlist(int *n, miTag **lights, miState *state);
miBoolean mi_exclusive_lightlist(int *n, miTag **lights, miState *state);
/* The instance light list of the current object (mode 4). */
miBoolean mi_instance_lightlist(int *n, miTag **lights, miState *state);
/* Origin, direction and parameter block of a light instance (any output may be NULL). */
void mi_light_info(miTag light_inst, miVector *org, miVector *dir, void **paras);
/* All global light instances; returns their number. The array is owned by the host. */
int mi_global_lights_info(miTag **lights);

/* ---- 8.4 Textures [textures] ------------------------------------------------------------ */

/* Look up texture `tex` (a colour/scalar/vector texture tag: an image or a texture shader) at
 * coord (NULL: state->tex). A texture shader is called with state->tex = *coord. An image:
 *   - coord->x, coord->y = (u, v): u to the right, v UP; (0, 0) is the LOWER-left corner of the
 *     image, (1, 1) the upper right (mental ray's convention; image files store their top row
 *     first, the host turns them over). coord->z is ignored by 2-D images;
 *   - the image repeats: a coordinate outside [0, 1) drops its integer part (-0.25 reads 0.75);
 *   - texel i of a row covers [i / width, (i + 1) / width). A texture without `filter` is read
 *     bilinearly between texel centres ((i + 0.5) / width, wrapping across the edges) at its
 *     finest level; a `filter [scale]` texture is MIP-mapped, its footprint the raster pixel at
 *     the hit (mi_raster_unit) taken into texture space through the hit triangle's texture
 *     coordinates [mirage: there are no ray differentials], times scale;
 *   - results: colour = R G B A (grey images replicate into R, G and B; no alpha: 1); scalar =
 *     the first channel; vector = R G B. Colour textures stored as 8-bit integers are
 *     sRGB-encoded and returned linear; other storage is returned as stored; scalar and vector
 *     textures are data and never converted;
 *   - inline textures `[w h [depth]]`: depth = bytes per component (1, or 2 = 16-bit big-endian),
 *     components per pixel = bytes / (w h depth) (1 to 4), the FIRST row is the BOTTOM one.
 * miFALSE: no such texture (result black), or a file that failed to read mid-render (result
 * the flagged fallback colour (1, 0, 0.8, 1), also what --texture-fallback stand-ins return,
 * with miTRUE). */
miBoolean mi_lookup_color_texture(miColor *result, miState *state, miTag tex, miVector *coord);
miBoolean mi_lookup_scalar_texture(miScalar *result, miState *state, miTag tex, miVector *coord);
miBoolean mi_lookup_vector_texture(miVector *result, miState *state, miTag tex, miVector *coord);
/* mental ray 3.11's variants with a filter width (since ABI 1.2) [assumed meaning]: for an
 * image, filter > 0 MIP-maps with the footprint times filter whatever the texture's `filter`
 * flag says; filter <= 0 reads the finest level bilinearly. Shader textures: as above. */
miBoolean mi_lookup_color_texture_x(miColor *result, miState *state, miTag tex, miVector *coord,
                                    miScalar filter);
miBoolean mi_lookup_scalar_texture_x(miScalar *result, miState *state, miTag tex, miVector *coord,
                                     miScalar filter);
miBoolean mi_lookup_vector_texture_x(miVector *result, miState *state, miTag tex, miVector *coord,
                                     miScalar filter);
/* Resolution and parameter block of a texture (any output may be NULL): an image's width and
 * height in texels (finest level) and NULL; a shader texture's 0 x 0 and its parameters. */
void mi_texture_info(miTag tex, int *xres, int *yres, void **paras);

/* ---- 8.5 Filtered texture lookups and the hit triangle [textures] ------------------------ */

/* Elliptical filter settings of mi_lookup_filter_color_texture. Field types [assumed]. */
typedef struct miTexfilter {
    miScalar eccmax;        /* maximum eccentricity of the filter ellipse */
    miScalar max_minor;     /* maximum minor-axis length in texels */
    miScalar circle_radius; /* radius of the projected circle */
    miBoolean bilinear;     /* bilinear interpolation within a mip level */
    int spare[10];          /* reserved, zero */
} miTexfilter;

/* Elliptical lookup of image texture `tex`, coordinates as in 8.4. st (from
 * mi_texture_filter_transform): row 3 = the centre (u, v), rows 0 and 1 = the ellipse's two
 * conjugate semi-axes in (u, v). eccmax limits the ratio of the axes (the minor one grows; 0:
 * 20), max_minor the minor axis in texels (0: no limit), bilinear interpolates within a MIP
 * level (else the closest texel); circle_radius is informational (already in st). A shader
 * texture is called at the centre. */
miBoolean mi_lookup_filter_color_texture(miColor *result, miState *state, miTag tex,
                                         const miTexfilter *filter, miMatrix st);
/* p[0] = state->point; p[1], p[2] = the point moved disc_r raster pixels in raster x and y on
 * the tangent plane (internal space); t[i] = texture space `space`'s coordinate at p[i], by the
 * hit triangle's linear interpolation (t[0] = state->tex_list[space]). miFALSE (all zero) when
 * the state has no hit triangle or no such texture space. */
miBoolean mi_texture_filter_project(miVector p[3], miVector t[3], miState *state,
                                    miScalar disc_r, miUint space);
/* st from three projected points: row 0 = t[1] - t[0], row 1 = t[2] - t[0], row 2 = (0 0 1 0),
 * row 3 = (t[0], 1); p is not used. miFALSE when the two rows are parallel (st still set). */
miBoolean mi_texture_filter_transform(miMatrix st, miVector p[3], miVector t[3]);
/* The texture coordinates of texture space `space` at the hit, as interpolated into
 * state->tex_list: result[0..2] (three scalars) [assumed]. miFALSE (zeros) without that space. */
miBoolean mi_texture_interpolate(miState *state, miUint space, miScalar *result);
/* Per-vertex data of the hit triangle, in object space, one vector per corner in a, b, c
 * (bary[0..2] weight them): which = 'p' positions, 'n' normals, 't' texture space ntex, 'u' and
 * 'v' its bump basis vectors, 'm' the first motion vectors [assumed codes]. miFALSE (NULL
 * pointers) without a hit triangle or that data. The vectors are valid only until the next
 * mi_eval or trace call. */
miBoolean mi_tri_vectors(miState *state, int which, int ntex, miVector **a, miVector **b,
                         miVector **c);
/* Internal-space vectors spanning one raster pixel (in raster x and y) at the hit, on the
 * tangent plane of the geometric normal [mirage]: for an eye ray exact (the camera's pixel at the
 * hit's depth, projected along the ray); for other rays a cone widened along the distance
 * travelled from the eye. miFALSE (zero vectors) without a hit or a camera. */
miBoolean mi_raster_unit(miState *state, miVector *x, miVector *y);

/* ---- 8.6 Matrix and vector functions [supported] ---------------------------------------- */

void mi_matrix_ident(miMatrix m);                                  /* m = identity */
void mi_matrix_prod(miMatrix r, const miMatrix a, const miMatrix b); /* r = a * b (r may
                                                                        alias a or b) */
miBoolean mi_matrix_isident(const miMatrix m);                     /* m == identity? */
miBoolean mi_matrix_isnull(const miMatrix m);                      /* all zero? */
miScalar mi_matrix_rot_det(const miMatrix m);                      /* det of the 3x3 part */
miBoolean mi_matrix_invert(miMatrix r, const miMatrix m); /* r = m^-1; miFALSE if singular */
/* m = rotation by angles x, y, z (radians) about the x, y, z axes [assumed order: x first] */
void mi_matrix_rotate(miMatrix m, miScalar x, miScalar y, miScalar z);
/* m = rotation by angle (radians) about axis */
void mi_matrix_rotate_axis(miMatrix m, const miVector *axis, miScalar angle);
/* r = v * m with translation (points); r may alias v */
void mi_point_transform(miVector *r, const miVector *v, const miMatrix m);
/* r = v * m without translation (directions); r may alias v */
void mi_vector_transform(miVector *r, const miVector *v, const miMatrix m);
/* r = v * transpose(m's 3x3 part) (normals: pass the inverse matrix); r may alias v */
void mi_vector_transform_T(miVector *r, const miVector *v, const miMatrix m);

/* ---- 8.7 Space conversions [supported] -------------------------------------------------- */
/* out = in converted from internal space to the named space (*_to_*) or from the named space
 * to internal space (*_from_*). Points get the full transform, vectors no translation, normals
 * the inverse transpose. "object" is the current instance's object space; "light" the space of
 * state->light_instance; mi_point_to_raster gives pixel coordinates in x, y. out may alias in. */
void mi_point_to_world(miState *state, miVector *out, miVector *in);
void mi_point_to_camera(miState *state, miVector *out, miVector *in);
void mi_point_to_object(miState *state, miVector *out, miVector *in);
void mi_point_to_raster(miState *state, miVector *out, miVector *in);
void mi_point_to_light(miState *state, miVector *out, miVector *in);
void mi_point_from_world(miState *state, miVector *out, miVector *in);
void mi_point_from_camera(miState *state, miVector *out, miVector *in);
void mi_point_from_object(miState *state, miVector *out, miVector *in);
void mi_point_from_light(miState *state, miVector *out, miVector *in);
void mi_vector_to_world(miState *state, miVector *out, miVector *in);
void mi_vector_to_camera(miState *state, miVector *out, miVector *in);
void mi_vector_to_object(miState *state, miVector *out, miVector *in);
void mi_vector_to_light(miState *state, miVector *out, miVector *in);
void mi_vector_from_world(miState *state, miVector *out, miVector *in);
void mi_vector_from_camera(miState *state, miVector *out, miVector *in);
void mi_vector_from_object(miState *state, miVector *out, miVector *in);
void mi_vector_from_light(miState *state, miVector *out, miVector *in);
void mi_normal_to_world(miState *state, miVector *out, miVector *in);
void mi_normal_to_camera(miState *state, miVector *out, miVector *in);
void mi_normal_to_object(miState *state, miVector *out, miVector *in);
void mi_normal_to_light(miState *state, miVector *out, miVector *in);
void mi_normal_from_world(miState *state, miVector *out, miVector *in);
void mi_normal_from_camera(miState *state, miVector *out, miVector *in);
void mi_normal_from_object(miState *state, miVector *out, miVector *in);
void mi_normal_from_light(miState *state, miVector *out, miVector *in);

/* ---- 8.8 Directions and BRDF helpers [supported] ---------------------------------------- */

/* dir = mirror direction of state->dir about state->normal. */
void mi_reflection_dir(miVector *dir, miState *state);
/* dir = refraction of state->dir going from ior_in into ior_out; miFALSE on total internal
 * reflection (dir then undefined). */
miBoolean mi_refraction_dir(miVector *dir, miState *state, miScalar ior_in, miScalar ior_out);
/* Phong / Blinn-Phong-style specular factor for light direction dir and exponent exp. */
miScalar mi_phong_specular(miScalar exp, miState *state, miVector *dir);
miScalar mi_blong_specular(miScalar exp, miState *state, miVector *dir);
/* Blinn (Torrance-Sparrow) specular factor: di incoming, dr outgoing, n normal. */
miScalar mi_blinn_specular(miVector *di, miVector *dr, miVector *n, miScalar roughness,
                           miScalar ior);
/* Cook-Torrance specular colour (per-channel ior); miFALSE if no contribution. */
miBoolean mi_cooktorr_specular(miColor *result, miVector *di, miVector *dr, miVector *n,
                               miScalar roughness, miColor *ior);
/* Fresnel-weighted specular: *ns normalisation and *ks factor for light direction dir. */
void mi_fresnel_specular(miScalar *ns, miScalar *ks, miScalar exp, miState *state,
                         miVector *dir, miScalar ior_in, miScalar ior_out);
/* Ward isotropic and anisotropic glossy factors (u, v: anisotropy directions). */
miScalar mi_ward_glossy(miVector *di, miVector *dr, miVector *n, miScalar shiny);
miScalar mi_ward_anisglossy(miVector *di, miVector *dr, miVector *n, miVector *u, miVector *v,
                            miScalar shiny_u, miScalar shiny_v);
/* Fresnel reflectance for indices n1, n2 and cosines t1, t2 of the two angles. */
miScalar mi_fresnel(miScalar n1, miScalar n2, miScalar t1, miScalar t2);
/* Fresnel reflectance at the current hit going from ior_in into ior_out. */
miScalar mi_fresnel_reflection(miState *state, miScalar ior_in, miScalar ior_out);
/* Schlick phase function for directions di, dr [assumed: di, dr are unit vectors]. */
miScalar mi_schlick_scatter(miVector *di, miVector *dr, miScalar directionality);
/* Luminance of c, weighted by options->luminance_weight. */
miScalar mi_luminance(miState *state, miColor *c);

/* ---- 8.9 Directions [supported; mi_choose_scatter_type unsupported] --------------------- */
/* Sampled directions for glossy, path and photon shaders. Argument lists beyond (dir, state)
 * are [assumed]. The _x variants take the two sample numbers explicitly; the others draw them
 * with mi_par_random. */
void mi_reflection_dir_specular(miVector *dir, miState *state);
void mi_reflection_dir_glossy(miVector *dir, miState *state, miScalar shiny);
void mi_reflection_dir_anisglossy(miVector *dir, miState *state, miVector *u, miVector *v,
                                  miScalar shiny_u, miScalar shiny_v);
void mi_reflection_dir_diffuse(miVector *dir, miState *state);
void mi_reflection_dir_glossy_x(miVector *dir, miState *state, miScalar shiny,
                                const double sample[2]);
void mi_reflection_dir_anisglossy_x(miVector *dir, miState *state, miVector *u, miVector *v,
                                    miScalar shiny_u, miScalar shiny_v, const double sample[2]);
void mi_reflection_dir_diffuse_x(miVector *dir, miState *state, const double sample[2]);
miBoolean mi_transmission_dir_specular(miVector *dir, miState *state, miScalar ior_in,
                                       miScalar ior_out);
miBoolean mi_transmission_dir_glossy(miVector *dir, miState *state, miScalar ior_in,
                                     miScalar ior_out, miScalar shiny);
miBoolean mi_transmission_dir_anisglossy(miVector *dir, miState *state, miScalar ior_in,
                                         miScalar ior_out, miVector *u, miVector *v,
                                         miScalar shiny_u, miScalar shiny_v);
void mi_transmission_dir_diffuse(miVector *dir, miState *state);
miBoolean mi_transmission_dir_glossy_x(miVector *dir, miState *state, miScalar ior_in,
                                       miScalar ior_out, miScalar shiny,
                                       const double sample[2]);
miBoolean mi_transmission_dir_anisglossy_x(miVector *dir, miState *state, miScalar ior_in,
                                           miScalar ior_out, miVector *u, miVector *v,
                                           miScalar shiny_u, miScalar shiny_v,
                                           const double sample[2]);
void mi_transmission_dir_diffuse_x(miVector *dir, miState *state, const double sample[2]);
/* Choose how a photon scatters given transparency and the three reflectance colours; returns
 * the miPHOTON_* type (miPHOTON_ABSORB: absorbed). */
miRay_type mi_choose_scatter_type(miState *state, miScalar transp, miColor *diffuse,
                                  miColor *glossy, miColor *specular);

/* ---- 8.10 Noise [supported] ------------------------------------------------------------- */
/* Smooth noise: mi_noise_* signed, mi_unoise_* in [0, 1] [assumed ranges]. */
miScalar mi_noise_1d(miScalar p);
miScalar mi_noise_2d(miScalar u, miScalar v);
miScalar mi_noise_3d(miVector *p);
miScalar mi_unoise_1d(miScalar p);
miScalar mi_unoise_2d(miScalar u, miScalar v);
miScalar mi_unoise_3d(miVector *p);
/* Cardinal spline through n knots, evaluated at t in [0, 1]. */
miScalar mi_spline(miScalar t, int n, miScalar *knots);

/* ---- 8.11 Sampling and random numbers [supported] --------------------------------------- */

/* Quasi-Monte Carlo sample loop. dimension: components per sample written to sample[];
 * *n: requested number of samples (the host may change it); *instance: 0 before the loop, then
 * managed by the host. Returns miTRUE while there is another sample:
 *     double s[2]; int inst = 0; miUint n = 16;
 *     while (mi_sample(s, &inst, state, 2, &n)) { ...use s[0], s[1] in [0,1)... }
 * Deterministic and thread safe. */
miBoolean mi_sample(double *sample, int *instance, miState *state, miUshort dimension,
                    miUint *n);
/* Uniform random number in [0, 1). Not reproducible across threads: prefer mi_par_random. */
miScalar mi_random(void);
/* Uniform random number in [0, 1), thread safe and reproducible for the state. */
double mi_par_random(miState *state);
/* Uniform random number in [0, 1) from a caller-held 48-bit seed. */
miScalar mi_erandom(unsigned short seed[3]);
/* Seed mi_random. */
void mi_srandom(long seed);

/* ---- 8.12 Memory [supported] ------------------------------------------------------------ */
/* Shaders use the mi_mem_* MACROS; the exported symbols are mi_mem_int_*, which receive the
 * caller's file and line for leak reports. mi_mem_allocate never returns NULL (the host aborts
 * the render on exhaustion) and returns zeroed memory [assumed: zeroed];
 * mi_mem_test_allocate returns NULL on failure. mi_mem_release(NULL) does nothing. */
#define mi_mem_allocate(size) mi_mem_int_allocate(__FILE__, __LINE__, (size))
#define mi_mem_test_allocate(size) mi_mem_int_test_allocate(__FILE__, __LINE__, (size))
#define mi_mem_reallocate(ptr, size) mi_mem_int_reallocate(__FILE__, __LINE__, (ptr), (size))
#define mi_mem_release(ptr) mi_mem_int_release(__FILE__, __LINE__, (ptr))
#define mi_mem_strdup(str) mi_mem_int_strdup(__FILE__, __LINE__, (str))

void *mi_mem_int_allocate(const char *file, int line, size_t size);
void *mi_mem_int_test_allocate(const char *file, int line, size_t size);
void *mi_mem_int_reallocate(const char *file, int line, void *ptr, size_t size);
void mi_mem_int_release(const char *file, int line, void *ptr);
char *mi_mem_int_strdup(const char *file, int line, const char *str);

/* ---- 8.13 Messages [supported] ---------------------------------------------------------- */
/* printf-style; the host prefixes the severity and appends a newline. mi_fatal reports an
 * unrecoverable error and aborts the render (whether it returns is [assumed]: do not rely on
 * either). mi_n* variants carry a message number. */
void mi_info(const char *fmt, ...) MI_PRINTF_LIKE(1, 2);
void mi_progress(const char *fmt, ...) MI_PRINTF_LIKE(1, 2);
void mi_warning(const char *fmt, ...) MI_PRINTF_LIKE(1, 2);
void mi_error(const char *fmt, ...) MI_PRINTF_LIKE(1, 2);
void mi_fatal(const char *fmt, ...) MI_PRINTF_LIKE(1, 2);
void mi_debug(const char *fmt, ...) MI_PRINTF_LIKE(1, 2);
void mi_vdebug(const char *fmt, va_list args);
void mi_nwarning(int number, const char *fmt, ...) MI_PRINTF_LIKE(2, 3);
void mi_nerror(int number, const char *fmt, ...) MI_PRINTF_LIKE(2, 3);
void mi_nfatal(int number, const char *fmt, ...) MI_PRINTF_LIKE(2, 3);

/* ---- 8.14 Database [supported: access/unpin; unsupported: the rest] --------------------- */
/* Pin a database element and return its data (for a string parameter: the char array); every
 * access must be released with mi_db_unpin. */
void *mi_db_access(miTag tag);
void mi_db_unpin(miTag tag);
/* Typed access (*type receives a miSCENE_* code), element type and size [assumed results]. */
void *mi_db_access_type(int *type, miTag tag);
int mi_db_type(miTag tag);
int mi_db_size(miTag tag);
/* Pointer to the current shader instance's user slot (as miQ_FUNC_USERPTR) [assumed]. */
void **mi_shader_info(miState *state);

/* ---- 8.15 Queries [supported for the codes listed in api_query.cpp] --------------------- */

/* Query codes. ABI constants with fixed, non-sequential values; new codes take unused numbers.
 * `result` points to storage of the type named per code (a matrix code stores a miScalar *
 * pointing to 16 host-owned values). tag == miNULLTAG refers to the current shader/state; for
 * database-item queries state may be NULL. */
typedef enum miQ_type {
    miQ_VERSION = 1,                 /* const char *: host version string */
    miQ_DATE = 2,                    /* const char *: host build date */
    miQ_INST_GLOBAL_TO_LOCAL = 4,    /* miScalar *: instance world->local matrix */
    miQ_INST_LOCAL_TO_GLOBAL = 5,    /* miScalar *: instance local->world matrix */
    miQ_INST_ITEM = 7,               /* miTag: the instanced item */
    miQ_INST_PARENT = 8,             /* miTag: parent instance [assumed] */
    miQ_OBJ_TYPE = 16,               /* int: object type */
    miQ_OBJ_LABEL = 22,              /* miUint: object label */
    miQ_LIGHT_TYPE = 23,             /* int: light type */
    miQ_LIGHT_AREA = 24,             /* int: area-light kind (0: none) */
    miQ_LIGHT_EXPONENT = 25,         /* miScalar: light falloff exponent */
    miQ_LIGHT_ENERGY = 28,           /* miColor: photon energy */
    miQ_LIGHT_SHADER = 29,           /* miTag: light shader */
    miQ_LIGHT_ORIGIN = 31,           /* miVector: light origin. For a light INSTANCE tag (what
                                        state->light_instance holds): internal space, as placed;
                                        for the light element's own tag: light space, as written */
    miQ_LIGHT_DIRECTION = 32,        /* miVector: light direction (unit; spaces as for ORIGIN) */
    /* 33-39, 96 and 97 are miQ_LIGHT_AREA_* codes; their names are not in the reference and
     * are deliberately left undefined (do not reuse these numbers). */
    miQ_LIGHT_SPREAD = 40,           /* miScalar: spot spread */
    miQ_MTL_OPAQUE = 42,             /* miBoolean: material is opaque */
    miQ_MTL_SHADER = 43,             /* miTag: material shader */
    miQ_MTL_DISPLACE = 44,           /* miTag: displacement shader */
    miQ_MTL_SHADOW = 45,             /* miTag: shadow shader */
    miQ_MTL_VOLUME = 46,             /* miTag: volume shader */
    miQ_MTL_ENVIRONMENT = 47,        /* miTag: environment shader */
    miQ_MTL_PHOTON = 49,             /* miTag: photon shader */
    miQ_FUNC_USERPTR = 51,           /* void **: per-shader-instance user slot (result is
                                        void ***); set in init, free in exit */
    miQ_FUNC_TYPE = 53,              /* int: function type */
    miQ_FUNC_DECL = 54,              /* miTag: the shader's declaration */
    miQ_FUNC_PARAM = 59,             /* void *: the shader's parameter block */
    miQ_DECL_NAME = 63,              /* const char *: declared shader name */
    miQ_DECL_PARAM = 64,             /* const char *: declared parameter string */
    miQ_IMAGE_WIDTH = 65,            /* int */
    miQ_IMAGE_HEIGHT = 66,           /* int */
    miQ_IMAGE_BITS = 67,             /* int: bits per component */
    miQ_IMAGE_COMP = 68,             /* int: components per pixel */
    miQ_NUM_GLOBAL_LIGHTS = 70,      /* int: number of global lights */
    miQ_GLOBAL_LIGHTS = 71,          /* miTag *: array of global light instances */
    miQ_TRANS_INTERNAL_TO_WORLD = 72,  /* miScalar *: matrix */
    miQ_TRANS_INTERNAL_TO_CAMERA = 73, /* miScalar *: matrix */
    miQ_TRANS_INTERNAL_TO_OBJECT = 74, /* miScalar *: matrix */
    miQ_TRANS_WORLD_TO_INTERNAL = 75,  /* miScalar *: matrix */
    miQ_TRANS_CAMERA_TO_INTERNAL = 76, /* miScalar *: matrix */
    miQ_TRANS_OBJECT_TO_INTERNAL = 77, /* miScalar *: matrix */
    miQ_TRANS_WORLD_TO_CAMERA = 78,    /* miScalar *: matrix */
    miQ_TRANS_WORLD_TO_OBJECT = 79,    /* miScalar *: matrix */
    miQ_TRANS_CAMERA_TO_WORLD = 80,    /* miScalar *: matrix */
    miQ_TRANS_OBJECT_TO_WORLD = 81,    /* miScalar *: matrix */
    miQ_NUM_TEXTURES = 82,           /* int: number of texture spaces at the hit */
    miQ_INST_MATERIAL = 83,          /* miTag: instance material */
    miQ_GEO_LABEL = 84,              /* miUint: geometry label */
    miQ_IMAGE_GAMMA = 88,            /* miScalar: image gamma */
    miQ_DECL_VERSION = 89,           /* int: declared `version N` of the shader */
    miQ_PRI_BBOX_MIN = 94,           /* miVector: hit primitive bounding box minimum */
    miQ_PRI_BBOX_MAX = 95,           /* miVector: hit primitive bounding box maximum */
    miQ_OBJ_DATA = 100,              /* miTag: object user data */
    miQ_INST_LABEL = 101,            /* miUint: instance label */
    miQ_INST_DATA = 102,             /* miTag: instance user data */
    miQ_GEO_DATA = 114,              /* miTag: geometry user data */
    miQ_TILE_PIXELS = 116,           /* int[4]: current tile in pixels [assumed] */
    miQ_TILE_SAMPLES = 117,          /* int[4]: current tile in samples [assumed] */
    miQ_SCENE_BBOX_ALL = 118,        /* miVector[2]: scene bounding box [assumed] */
    miQ_FUNC_TLS_GET = 124,          /* void *: this thread's slot of the shader instance */
    miQ_FUNC_TLS_SET = 126,          /* sets this thread's slot to the void * at result */
    miQ_FUNC_TLS_GETALL = 127,       /* void **: all threads' slots; an extra int * vararg
                                        receives their count */
    miQ_NUM_BUMPS = 137,             /* int: number of bump basis vectors */
    miQ_GEO_HAS_DERIVS = 138,        /* miBoolean: first derivatives available */
    miQ_GEO_HAS_DERIVS2 = 139,       /* miBoolean: second derivatives available (name
                                        [assumed] from "...2") */
    miQ_FUNC_CALLTYPE = 140,         /* int: miShader_type the shader was called as */
    miQ_FUNC_TAG = 141,              /* miTag: the current shader instance */
    miQ_FINALGATHER_STATE = 142,     /* int: final-gather phase [assumed] */
    miQ_PIXEL_SAMPLE = 143,          /* pixel sample information [assumed] */
    miQ_SCENE_ROOT_GROUP = 148,      /* miTag: root group of the scene */
    miQ_TEXTURE_DIM = 152,           /* int: dimension of a texture */
    miQ_INST_PLACEHOLDER_ITEM = 153, /* miTag: placeholder item of an instance */
    miNQ = 154                       /* one more than the highest code; not a query */
} miQ_type;

/* Answer query `code` about `tag` (or, for miNULLTAG, the current shader/state) into *result.
 * Some codes take extra arguments after result. miFALSE: unknown code or not applicable (e.g.
 * miQ_FUNC_USERPTR outside a shader). Idiom for per-instance data:
 *     void **up; mi_query(miQ_FUNC_USERPTR, state, miNULLTAG, &up); *up = ...; */
miBoolean mi_query(miQ_type code, miState *state, miTag tag, void *result, ...);

/* ---- 8.16 Shader calls [supported except the phenomenon helpers] ----------------------- */

/* Call the shader `shader` as a shader of `type`; result as that shader's result type. */
miBoolean mi_call_shader(miColor *result, miShader_type type, miState *state, miTag shader);
/* As mi_call_shader, passing arg as the 4th argument (miShaderx). */
miBoolean mi_call_shader_x(miColor *result, miShader_type type, miState *state, miTag shader,
                           void *arg);
/* [unsupported] Clone / release a phenomenon; drop cached connection results of the state. */
miTag mi_phen_clone(miState *state, miTag phen);
void mi_phen_unclone(miTag phen);
void mi_flush_cache(miState *state);

/* ---- 8.17 Global illumination and photons [unsupported] --------------------------------- */
/* Current mirage plan: these report "not supported", set result to black and return miFALSE. */
miBoolean mi_compute_irradiance(miColor *result, miState *state);
miBoolean mi_compute_irradiance_backside(miColor *result, miState *state);
miBoolean mi_compute_directional_irradiance(miColor *result, miState *state, miScalar r,
                                            miScalar g1, miScalar g2);
miBoolean mi_compute_volume_irradiance(miColor *result, miState *state);
/* face: 'f' front, 'b' back, 'a' all. */
miBoolean mi_compute_avg_radiance(miColor *result, miState *state, miUchar face,
                                  struct miIrrad_options *options);
miBoolean mi_finalgather_store(miColor *result, miState *state, int mode);
miBoolean mi_store_photon(miColor *energy, miState *state);
miBoolean mi_store_volume_photon(miColor *energy, miState *state);
miBoolean mi_photon_reflection_specular(miColor *energy, miState *state, miVector *dir);
miBoolean mi_photon_reflection_glossy(miColor *energy, miState *state, miVector *dir);
miBoolean mi_photon_reflection_diffuse(miColor *energy, miState *state, miVector *dir);
miBoolean mi_photon_transmission_specular(miColor *energy, miState *state, miVector *dir);
miBoolean mi_photon_transmission_glossy(miColor *energy, miState *state, miVector *dir);
miBoolean mi_photon_transmission_diffuse(miColor *energy, miState *state, miVector *dir);
miBoolean mi_photon_volume_scattering(miColor *energy, miState *state, miVector *dir);
miBoolean mi_photon_transparent(miColor *energy, miState *state);

/* ---- 8.18 Shader state [supported] ------------------------------------------------------ */
/* Key/value storage shared by all shaders along one eye ray (or one rectangle/tile). */
#define miSS_LIFETIME_EYERAY 1 /* value lives until the eye ray's tree is done */
#define miSS_LIFETIME_RECT 2   /* value lives until the current tile is done */

/* Store valsize bytes at value under key (the host copies them); miFALSE on failure. */
miBoolean mi_shaderstate_set(miState *state, const char *key, void *value, int valsize,
                             int lifetime);
/* The stored value for key, or NULL; *valsize (if not NULL) receives its size. */
void *mi_shaderstate_get(miState *state, const char *key, int *valsize);
/* Call cb for every stored entry until it returns miFALSE. Callback signature [assumed]. */
typedef miBoolean (*miShaderstate_cb)(void *arg, const char *key, void *value, int valsize,
                                      int lifetime);
miBoolean mi_shaderstate_enumerate(miState *state, miShaderstate_cb cb, void *arg);

/* Argument a state shader (miSHADER_STATE) receives as its `paras`-side input [assumed
 * placement]. The op values are mirage's numbering [assumed]. */
typedef enum miShader_state_op {
    miSHADERSTATE_STATE_INIT = 0,  /* a state is being created (eye ray start) */
    miSHADERSTATE_STATE_EXIT = 1,  /* a state is being destroyed */
    miSHADERSTATE_SAMPLE_INIT = 2, /* a sample is about to be shaded */
    miSHADERSTATE_SAMPLE_EXIT = 3  /* a sample is done */
} miShader_state_op;
typedef struct miShader_state_arg {
    miShader_state_op op;    /* which event */
    miBoolean shader_return; /* for *_EXIT: the return value of the shaders run [assumed] */
} miShader_state_arg;

/* ---- 8.19 Locks and threads [supported] ------------------------------------------------- */
miBoolean mi_init_lock(miLock *lock);   /* create; miFALSE on failure */
void mi_delete_lock(miLock *lock);      /* destroy */
void mi_lock(miLock lock);              /* acquire (by value) */
void mi_unlock(miLock lock);            /* release (by value) */
miBoolean mi_trylock(miLock lock);      /* acquire without waiting; miTRUE if acquired */
miBoolean mi_par_aborted(void);         /* miTRUE once the render is being cancelled */
void mi_abort(void);                    /* request cancellation of the render */
/* Deprecated; always returns 65 (mental ray 3.x behaviour). Do not size arrays with it. */
int mi_par_nthreads(void);

/* ---- 8.20 Frame buffers and output [supported] ------------------------------------------ */
/* Indices of mi_output_image_open: the standard buffers, then user buffer n at USER + n. */
#define miRC_IMAGE_RGBA 0
#define miRC_IMAGE_Z 1
#define miRC_IMAGE_N 2
#define miRC_IMAGE_M 3
#define miRC_IMAGE_TAG 4
#define miRC_IMAGE_COVERAGE 5
#define miRC_IMAGE_USER 12
miBoolean mi_fb_put(miState *state, int fb, void *data); /* write this sample's value */
miBoolean mi_fb_get(miState *state, int fb, void *data); /* read it back */
miImg_image *mi_output_image_open(miState *state, miUint idx); /* output shaders */
void mi_output_image_close(miState *state, miUint idx);
/* Pixel access of an open image [assumed argument order: image, value, x, y]. */
void mi_img_get_color(miImg_image *image, miColor *color, int x, int y);
void mi_img_put_color(miImg_image *image, const miColor *color, int x, int y);
void mi_img_get_scalar(miImg_image *image, float *value, int x, int y);
void mi_img_put_scalar(miImg_image *image, float value, int x, int y);
void mi_img_get_depth(miImg_image *image, float *depth, int x, int y);
void mi_img_put_depth(miImg_image *image, float depth, int x, int y);
void mi_img_get_normal(miImg_image *image, miVector *normal, int x, int y);
void mi_img_put_normal(miImg_image *image, const miVector *normal, int x, int y);
void mi_img_get_label(miImg_image *image, miUint *label, int x, int y);
void mi_img_put_label(miImg_image *image, miUint label, int x, int y);

MI_END_C_DECLS

#endif /* MIRAGE_SHADER_H */
