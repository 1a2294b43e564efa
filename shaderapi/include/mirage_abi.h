/*
 * mirage_abi.h - version numbers and export macros of the mirage shader ABI.
 *
 * Part of mirage's shader SDK. Written for mirage; C99, and valid C++ too. Included by shader.h;
 * a shader source never needs to include it by itself.
 *
 * ---------------------------------------------------------------------------------------------
 * VERSIONING POLICY
 * ---------------------------------------------------------------------------------------------
 * The ABI is the set of types, struct layouts, enum values, macros and host function prototypes
 * declared by shader.h and this file. It carries two numbers:
 *
 *   MI_ABI_VERSION_MAJOR  bumped for any change that can break a shader compiled against an
 *                         older header: a field removed, moved, retyped or renamed; an enum value
 *                         or query code renumbered; a function removed or its signature changed;
 *                         a macro changing meaning. A shader library built for another major
 *                         version must be rebuilt; it is not expected to work.
 *   MI_ABI_VERSION_MINOR  bumped for purely additive changes, which are the only changes allowed
 *                         within one major version:
 *                           - new struct fields are appended at the END of a struct, never
 *                             inserted (so every existing offset stays valid);
 *                           - new enum values and query codes take numbers not used before;
 *                           - new host functions and macros are added; existing ones are kept
 *                             with unchanged signatures and meanings.
 *                         A shader built against minor version N runs on any host of the same
 *                         major version whose minor version is >= N.
 *
 * Because fields may be appended, a shader must never depend on sizeof() of a host-owned struct
 * (miState, miCamera, miOptions): the host allocates them, the shader only reads them through a
 * pointer. The exact layouts for x86-64 Linux are pinned by shaderapi/tests/abi_layout_test.cpp;
 * a failure there means the ABI changed and the version numbers above must be revisited.
 *
 * The version of the shader-facing miState (MI_STATE_VERSION in shader.h, the value of
 * state->version) is 2, the mental ray value, and is independent of the numbers here.
 */
#ifndef MIRAGE_ABI_H
#define MIRAGE_ABI_H

/* Major version of the shader ABI; see the policy above. */
#define MI_ABI_VERSION_MAJOR 1
/* Minor version of the shader ABI; see the policy above. */
#define MI_ABI_VERSION_MINOR 2

/* Packs a (major, minor) pair into one int: major * 1000 + minor. Minor stays below 1000. */
#define MI_ABI_VERSION_ENCODE(major, minor) ((major) * 1000 + (minor))
/* The ABI version this header describes, packed by MI_ABI_VERSION_ENCODE (1.0 -> 1000). */
#define MI_ABI_VERSION MI_ABI_VERSION_ENCODE(MI_ABI_VERSION_MAJOR, MI_ABI_VERSION_MINOR)
/* Unpack a value produced by MI_ABI_VERSION_ENCODE. */
#define MI_ABI_VERSION_MAJOR_OF(v) ((v) / 1000)
#define MI_ABI_VERSION_MINOR_OF(v) ((v) % 1000)

/*
 * DLLEXPORT marks a function the host must find by name in a shader library (a shader, and its
 * _version, _init and _exit functions). On Windows it is __declspec(dllexport); with GCC 4 or
 * later and compatible compilers it sets default visibility, so shaders built with
 * -fvisibility=hidden still export their entry points; elsewhere it is empty. DLLIMPORT is the
 * matching import marker (empty outside Windows).
 */
#if defined(_WIN32)
#  define DLLEXPORT __declspec(dllexport)
#  define DLLIMPORT __declspec(dllimport)
#elif defined(__GNUC__) && __GNUC__ >= 4
#  define DLLEXPORT __attribute__((visibility("default")))
#  define DLLIMPORT
#else
#  define DLLEXPORT
#  define DLLIMPORT
#endif

/* C linkage for the declarations between these two markers when compiled as C++. */
#ifdef __cplusplus
#  define MI_BEGIN_C_DECLS extern "C" {
#  define MI_END_C_DECLS }
#else
#  define MI_BEGIN_C_DECLS
#  define MI_END_C_DECLS
#endif

MI_BEGIN_C_DECLS

/*
 * Exported by the HOST (the mirage renderer), not by shaders. Returns the ABI version the running
 * host implements, packed as MI_ABI_VERSION_ENCODE(major, minor). A shader may check it in its
 * init function, for example
 *     if (MI_ABI_VERSION_MAJOR_OF(mirage_abi_version()) != MI_ABI_VERSION_MAJOR) ... refuse ...
 *     if (mirage_abi_version() < MI_ABI_VERSION) ... the host is older than this header ...
 */
int mirage_abi_version(void);

MI_END_C_DECLS

#endif /* MIRAGE_ABI_H */
