/* mirage_testkit.h -- unit tests for shaders: call a shader on a state you build, with no scene.
 *
 * Plain C99 (also valid C++). Link with libmirage_testkit (CMake: mirage::testkit; pkg-config:
 * mirage-testkit), which contains mirage's shader host: it loads your library exactly as mirage
 * does and answers every mi_* function your shader calls. Include it with shader.h:
 *
 *     #include <shader.h>
 *     #include <mirage_testkit.h>
 *
 *     mtk_kit *kit = mtk_new();
 *     if (!mtk_load(kit,
 *             "link \"base.so\"\n"
 *             "$include <base.mi>\n"
 *             "light \"l\" \"mib_light_point\" (\"color\" 1 1 1) origin 0 0 0 end light\n"
 *             "instance \"li\" \"l\" end instance\n"
 *             "material \"m\" \"mib_illum_lambert\" (\"diffuse\" .5 .5 .5, \"lights\" [\"li\"]) end material\n")) {
 *         fprintf(stderr, "%s", mtk_diagnostics(kit));
 *         return 1;
 *     }
 *     miVector p = {0, 0, -5}, n = {0, 0, 1}, eye = {0, 0, -1};
 *     mtk_hit(kit, p, n, eye);            -- an eye ray from `eye` hits `p`, normal `n`
 *     miColor c;
 *     mtk_call_material(kit, "m", &c);    -- c is 0.5 * (n . l) = 0.5 * 1 here
 *     mtk_free(kit);
 *
 * The text.  mtk_load() reads .mi text as a scene file named "testkit.mi" in the current folder:
 * `link` and `$include` statements, declarations, and the shaders, materials, textures, lights
 * and instances to call. A text without a `render` statement gets one (a camera instance
 * "bench_camera" at the origin looking down -z, options "bench_options", a root group of every
 * instance outside a group), so lights placed by instances work. Libraries are found in the
 * current folder, the folders of mtk_add_library_dir(), MI_LIBRARY_PATH and mirage's shader
 * folder beside this library (<prefix>/lib/mirage/shaders); `$include <x.mi>` searches the
 * folders of mtk_add_include_dir(), MI_RAY_INCPATH and <prefix>/share/mirage/include. Init
 * shaders run in mtk_load(), exit shaders in mtk_finish() or mtk_free().
 *
 * The world.  There is no geometry: rays a shader traces leave the scene (the environment shader
 * of the material or camera answers, else black), shadow rays are unoccluded, probes miss.
 *
 * The state.  mtk_hit() resets the kit's one state to an eye-ray hit; change any field of the
 * returned miState afterwards (type, tex_list through mtk_set_texture(), reflection_level, ...).
 * Results of connected shaders are cached per state, as in a render: call mtk_hit() again before
 * a call that must see changed inputs.
 *
 * Messages.  mi_info/mi_warning/mi_error lines of shaders (and of the host) are captured, not
 * printed: mtk_log_count() and mtk_log_line() read them.
 *
 * Threads.  A kit is used from one thread. Kits may be created one after another in a process;
 * two alive at once share the message capture (the later one receives it).
 */
#ifndef MIRAGE_TESTKIT_H
#define MIRAGE_TESTKIT_H

#include "shader.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MTK_VERSION 1 /* of this header; mtk_version() returns the library's */

typedef struct mtk_kit mtk_kit; /* opaque */

int mtk_version(void);

/* ---- creating a kit */
mtk_kit *mtk_new(void);                /* never NULL (aborts on out of memory) */
void mtk_free(mtk_kit *kit);           /* runs exit shaders if mtk_finish() has not; NULL is fine */
/* Search folders, before mtk_load() (later calls have no effect on a loaded kit). */
void mtk_add_library_dir(mtk_kit *kit, const char *dir);  /* like mirage -L */
void mtk_add_include_dir(mtk_kit *kit, const char *dir);  /* like mirage -I */
void mtk_add_texture_dir(mtk_kit *kit, const char *dir);  /* like mirage -T */
/* Reads the text, loads its libraries, builds its shaders and runs their init shaders. Returns
 * miTRUE, or miFALSE with mtk_diagnostics() saying why. Once per kit. */
miBoolean mtk_load(mtk_kit *kit, const char *mi_text);
/* Every diagnostic so far, one "path:line:col: error: message [id]" line each ("" if none).
 * The string lives until the next call on the kit. */
const char *mtk_diagnostics(mtk_kit *kit);
/* Runs exit shaders now (mtk_free() does otherwise). */
void mtk_finish(mtk_kit *kit);

/* ---- the state */
/* Resets the state to an eye ray from `org` hitting `point`, whose shading and geometric normal
 * is `normal` (flipped to face the ray if it does not; then inv_normal is set). dist is
 * |point - org|, dot_nd = normal . dir, texture space 0 is (0, 0, 0), raster position
 * (0.5, 0.5), no instance, thread 0. Returns the state (NULL before a successful mtk_load()). */
miState *mtk_hit(mtk_kit *kit, miVector point, miVector normal, miVector org);
/* The state of the last mtk_hit(). */
miState *mtk_state(mtk_kit *kit);
/* Texture space `index` (0 .. 63) of the state: state->tex_list[index]; the state reports
 * index + 1 texture spaces (miQ_NUM_TEXTURES) if that is more than it had. */
void mtk_set_texture(mtk_kit *kit, int index, miVector uvw);
/* The ray type of the state (state->type), e.g. miRAY_REFLECT for a reflected hit. */
void mtk_set_ray_type(mtk_kit *kit, miRay_type type);

/* ---- calling shaders; `name` is a named shader, texture, light or material of the text */
/* The tag of a named element, 0 if the text has none of that name. */
miTag mtk_tag(mtk_kit *kit, const char *name);
/* Calls the shader `name` on the state as a shader of `type` (miSHADER_TEXTURE, miSHADER_LIGHT,
 * ...). `result` must hold the declared result type. Returns what the shader returned, miFALSE
 * if there is no such shader. */
miBoolean mtk_call(mtk_kit *kit, const char *name, void *result, miShader_type type);
/* Typed forms: the result is zeroed before the call. */
miBoolean mtk_call_color(mtk_kit *kit, const char *name, miColor *result);   /* miSHADER_TEXTURE */
miBoolean mtk_call_scalar(mtk_kit *kit, const char *name, miScalar *result); /* miSHADER_TEXTURE */
miBoolean mtk_call_vector(mtk_kit *kit, const char *name, miVector *result); /* miSHADER_TEXTURE */
miBoolean mtk_call_light(mtk_kit *kit, const char *name, miColor *result);   /* miSHADER_LIGHT */
/* The material shader of material `name` (state->material is set to it), as for an eye hit. */
miBoolean mtk_call_material(mtk_kit *kit, const char *name, miColor *result);

/* ---- messages shaders printed since mtk_new() */
int mtk_log_count(mtk_kit *kit);
const char *mtk_log_line(mtk_kit *kit, int index); /* NULL outside 0 .. count-1 */

#ifdef __cplusplus
}
#endif

#endif /* MIRAGE_TESTKIT_H */
