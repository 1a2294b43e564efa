// shader.h §8.4 and §8.5: texture lookups, texture information and the filter helpers.
//
// A texture tag names a texture element or a shader. Shader textures (`color texture "t"
// "shader" (...)`, or a shader tag) are called with state->tex set to the coordinate, as
// texture shaders. File and inline-pixel textures were prepared by the texture system
// (engine/texture/texture_store.h) when the runtime was built; a lookup uses their
// TextureSystem handle and the thread's Perthread data (ThreadContext::texture_thread), so it
// makes no file-name lookups and allocates nothing.
//
// Coordinates (mental ray's conventions, stated in shader.h too):
//   - (coord.x, coord.y) = (u, v): u to the right, v UP, (0, 0) the LOWER-left corner of the
//     image (OpenImageIO's origin is the upper left; texture_store.cpp turns t = 1 - v);
//   - the image repeats: a coordinate outside [0, 1) drops its integer part (also negative
//     ones: u = -0.25 reads u = 0.75); coord.z is ignored by 2-D images;
//   - texel i of a row covers [i / width, (i + 1) / width); bilinear lookups blend between
//     texel centres (i + 0.5) / width, wrapping across the edges.
//
// Footprints [mirage]. mirage carries no ray differentials. A lookup's footprint is the pixel's
// footprint at the hit, mapped into texture space:
//   1. raster_unit(): the two world-space vectors spanning one raster pixel at the hit, on the
//      surface's tangent plane. For an eye ray they are exact: the camera-space offset of one
//      pixel at the hit's depth (aperture / (focal · xres) per unit depth; aperture / xres for
//      an orthographic camera; y divided by the aspect), projected along the ray onto the
//      plane. For a secondary ray mirage widens a cone: the offsets are taken perpendicular to
//      the ray at the distance travelled from the eye (the sum of the segments), then projected.
//   2. The hit triangle's texture space (TraceHooks::triangle_texture) gives the Jacobian
//      d(u, v) / dP; the footprint is the Jacobian applied to the two vectors.
//   3. Which texture space: the first whose coordinate at the hit equals coord (x and y); else
//      space 0 scaled by k when coord = k · tex_list[0] in x and y alike (mib_texture_lookup2's
//      factor, an even repeat); else space 0 as it is (a generator that remaps the coordinate
//      otherwise is then filtered as if it did not).
// Without a hit triangle (no renderer, the shader test bench) the footprint is empty and the
// lookup reads the finest level.
//
// Filtering: a texture with `filter [scale]` is MIP-mapped (OpenImageIO's anisotropic
// trilinear lookup, the footprint times scale); without `filter` a lookup is bilinear at the
// finest level, as in mental ray where only `filter` textures use the pyramid.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "engine/host/host_log.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/state_data.h"
#include "engine/host/thread_context.h"
#include "shader.h"

using namespace mirage;

namespace {

// ---- small vector helpers (internal space = world space)
inline miVector v3(double x, double y, double z) { return {miScalar(x), miScalar(y), miScalar(z)}; }
inline double dot3(const miVector& a, const miVector& b) { return double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z; }
inline miVector sub3(const miVector& a, const miVector& b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
inline miVector scale3(const miVector& a, double k) { return v3(a.x * k, a.y * k, a.z * k); }
inline miVector add3(const miVector& a, const miVector& b) { return v3(a.x + b.x, a.y + b.y, a.z + b.z); }
inline double len3(const miVector& a) { return std::sqrt(dot3(a, a)); }
// Row-vector convention: p' = p · M (translation in the last row).
inline miVector mul_dir(const miVector& d, const miScalar* m) {
    return v3(d.x * m[0] + d.y * m[4] + d.z * m[8], d.x * m[1] + d.y * m[5] + d.z * m[9], d.x * m[2] + d.y * m[6] + d.z * m[10]);
}
inline miVector mul_point(const miVector& p, const miScalar* m) { return add3(mul_dir(p, m), v3(m[12], m[13], m[14])); }

const miFunction* texture_shader(const ShaderRuntime* rt, miTag tex) {
    if (!rt) return nullptr;
    if (const miFunction* f = rt->function(tex)) return f;
    if (const TextureEntry* t = rt->texture(tex)) return t->shader;
    return nullptr;
}

// The thread's texture-system data for `store` (made on the thread's first image lookup).
void* texture_thread(miState* state, TextureStore& store) {
    ThreadContext* ctx = context_of(state);
    if (!ctx) return nullptr;
    if (ctx->texture_owner != &store) {
        ctx->texture_thread = store.create_thread_data();
        ctx->texture_owner = &store;
    }
    return ctx->texture_thread;
}

// World-space vectors spanning one raster pixel at the hit of `state`, on its tangent plane
// (see the head comment). False without a hit or a camera.
bool raster_unit(const ShaderRuntime& rt, const miState* state, miVector& dx, miVector& dy) {
    if (!state || !state->pri) return false;
    const miCamera& cam = const_cast<ShaderRuntime&>(rt).camera();
    if (cam.x_resolution <= 0 || cam.y_resolution <= 0 || cam.aperture <= 0) return false;
    const miScalar* c2w = rt.camera_to_world();
    miVector ex = mul_dir(v3(1, 0, 0), c2w), ey = mul_dir(v3(0, 1, 0), c2w);
    const double aspect = cam.aspect > 0 ? cam.aspect : double(cam.x_resolution) / cam.y_resolution;
    double px = double(cam.aperture) / cam.x_resolution, py = double(cam.aperture) / aspect / cam.y_resolution;
    miVector d = state->dir;
    const double dl = len3(d);
    if (dl <= 0) return false;
    d = scale3(d, 1 / dl);
    const bool primary = state->type == miRAY_EYE;  // lens shaders' eye rays too
    if (!cam.orthographic) {
        double depth;
        if (primary) {
            const miVector pc = mul_point(state->point, rt.world_to_camera());
            depth = -pc.z;
        } else {
            depth = 0;
            for (const miState* s = state; s; s = s->parent) depth += s->dist;
            // The offsets are perpendicular to this ray (a cone around it).
            ex = sub3(ex, scale3(d, dot3(ex, d)));
            ey = sub3(ey, scale3(d, dot3(ey, d)));
            const double lx = len3(ex), ly = len3(ey);
            if (lx > 0) ex = scale3(ex, 1 / lx);
            if (ly > 0) ey = scale3(ey, 1 / ly);
        }
        if (!(depth > 0) || cam.focal <= 0) return false;
        px *= depth / cam.focal;
        py *= depth / cam.focal;
    }
    ex = scale3(ex, px);
    ey = scale3(ey, py);
    // Along the ray onto the tangent plane of the geometric normal.
    const miVector& n = state->normal_geom;
    double dn = dot3(d, n);
    if (std::fabs(dn) < 1e-3) dn = dn < 0 ? -1e-3 : 1e-3;
    dx = sub3(ex, scale3(d, dot3(ex, n) / dn));
    dy = sub3(ey, scale3(d, dot3(ey, n) / dn));
    return true;
}

// d(u, v) for a world-space vector `w` on the hit triangle's plane, in texture space `space`.
struct TexJacobian {
    miVector e1, e2, t1, t2;  // object-space edges and their texture deltas
    double g11, g12, g22, det;
    const miScalar* w2l;
    bool ok = false;
    void init(const ShaderRuntime& rt, const miState* state, int space) {
        const TraceHooks& h = rt.trace_hooks();
        miVector p[3], t[3];
        if (!h.triangle_texture || !h.triangle_texture(h.self, state, space, p, t)) return;
        w2l = rt.instance_world_to_local(state->instance);
        e1 = sub3(p[1], p[0]);
        e2 = sub3(p[2], p[0]);
        t1 = sub3(t[1], t[0]);
        t2 = sub3(t[2], t[0]);
        g11 = dot3(e1, e1);
        g12 = dot3(e1, e2);
        g22 = dot3(e2, e2);
        det = g11 * g22 - g12 * g12;
        ok = det > 0;
    }
    void apply(const miVector& world, double& du, double& dv) const {
        const miVector o = w2l ? mul_dir(world, w2l) : world;
        const double r1 = dot3(e1, o), r2 = dot3(e2, o);
        const double a = (g22 * r1 - g12 * r2) / det, b = (g11 * r2 - g12 * r1) / det;
        du = a * t1.x + b * t2.x;
        dv = a * t1.y + b * t2.y;
    }
};

// The texture space whose coordinate the lookup uses, and the scale k (see the head comment).
int pick_space(const miState* state, const miVector& c, double& k) {
    k = 1;
    const StateData* sd = state->cache ? static_cast<const StateData*>(state->cache) : nullptr;
    const int n = sd ? sd->num_textures : 0;
    if (!state->tex_list || n <= 0) return -1;
    auto near = [](double a, double b) { return std::fabs(a - b) <= 1e-6 * std::max(1.0, std::fabs(b)); };
    for (int i = 0; i < n; ++i)
        if (near(c.x, state->tex_list[i].x) && near(c.y, state->tex_list[i].y)) return i;
    const miVector& t0 = state->tex_list[0];
    if (std::fabs(t0.x) > 1e-6 && std::fabs(t0.y) > 1e-6) {
        const double kx = c.x / t0.x, ky = c.y / t0.y;
        if (near(kx, ky) && kx != 0) k = kx;
    }
    return 0;
}

// The footprint of a lookup at `c` (empty when it cannot be derived).
TextureFootprint footprint(const ShaderRuntime& rt, const miState* state, const miVector& c) {
    TextureFootprint fp;
    miVector dx, dy;
    if (!raster_unit(rt, state, dx, dy)) return fp;
    double k = 1;
    const int space = pick_space(state, c, k);
    if (space < 0) return fp;
    TexJacobian j;
    j.init(rt, state, space);
    if (!j.ok) return fp;
    double du, dv;
    j.apply(dx, du, dv);
    fp.dudx = float(k * du);
    fp.dvdx = float(k * dv);
    j.apply(dy, du, dv);
    fp.dudy = float(k * du);
    fp.dvdy = float(k * dv);
    return fp;
}

// An image lookup into `rgba`. False: the texture could not be read.
// `filter` < 0: the texture's own `filter` flag and scale; 0: unfiltered; > 0: MIP-mapped with
// the footprint times `filter` (the _x variants).
bool image_lookup(miState* state, const ShaderRuntime& rt, const ImageTexture& img, const miVector& c, float rgba[4],
                  float filter) {
    TextureStore* store = rt.textures();
    if (!store) return false;
    const bool mip = filter < 0 ? img.filter : filter > 0;
    const bool filtered = mip && img.kind == ImageTexture::Kind::file;
    const TextureFootprint fp = filtered ? footprint(rt, state, c) : TextureFootprint{};
    const TextureFilterMode mode = filter < 0 ? TextureFilterMode::automatic
                                   : mip      ? TextureFilterMode::mipmap
                                              : TextureFilterMode::bilinear;
    return store->lookup(img, texture_thread(state, *store), c.x, c.y, fp, mode, rgba, filter > 0 ? filter : 0);
}

miBoolean lookup(void* result, size_t size, int kind, miState* state, miTag tex, miVector* coord, float filter = -1) {
    const ShaderRuntime* rt = runtime_of(state);
    alignas(16) unsigned char buffer[64] = {};
    if (rt) {
        if (const TextureEntry* t = rt->texture(tex); t && !t->shader) {
            if (!t->image) {
                report_unsupported("image texture lookup without the texture system (mi_lookup_*_texture on a file or pixel texture)");
                std::memcpy(result, buffer, size);
                return miFALSE;
            }
            float rgba[4];
            const miVector c = coord ? *coord : state->tex;
            const bool ok = image_lookup(state, *rt, *t->image, c, rgba, filter);
            // Colour: RGBA. Scalar: the first channel (R, or the grey). Vector: R G B.
            if (kind == 0) std::memcpy(result, rgba, sizeof(miColor));
            else if (kind == 1) *static_cast<miScalar*>(result) = rgba[0];
            else *static_cast<miVector*>(result) = miVector{rgba[0], rgba[1], rgba[2]};
            return ok ? miTRUE : miFALSE;
        }
    }
    const miFunction* f = texture_shader(rt, tex);
    if (!f) {
        std::memcpy(result, buffer, size);
        return miFALSE;
    }
    const miVector saved = state->tex;
    if (coord) state->tex = *coord;
    miBoolean ok;
    {
        // A lookup at an explicit coordinate evaluates the texture's inputs anew: a bump shader
        // looks the same texture up at three coordinates of one shading point.
        FreshEvalCache fresh(state);
        ok = rt->call(f, buffer, state, miSHADER_TEXTURE);
    }
    state->tex = saved;
    std::memcpy(result, buffer, size);
    return ok;
}

}  // namespace

extern "C" {

miBoolean mi_lookup_color_texture(miColor* result, miState* state, miTag tex, miVector* coord) {
    return lookup(result, sizeof *result, 0, state, tex, coord);
}
miBoolean mi_lookup_scalar_texture(miScalar* result, miState* state, miTag tex, miVector* coord) {
    return lookup(result, sizeof *result, 1, state, tex, coord);
}
miBoolean mi_lookup_vector_texture(miVector* result, miState* state, miTag tex, miVector* coord) {
    return lookup(result, sizeof *result, 2, state, tex, coord);
}

miBoolean mi_lookup_color_texture_x(miColor* result, miState* state, miTag tex, miVector* coord, miScalar filter) {
    return lookup(result, sizeof *result, 0, state, tex, coord, filter > 0 ? filter : 0);
}
miBoolean mi_lookup_scalar_texture_x(miScalar* result, miState* state, miTag tex, miVector* coord, miScalar filter) {
    return lookup(result, sizeof *result, 1, state, tex, coord, filter > 0 ? filter : 0);
}
miBoolean mi_lookup_vector_texture_x(miVector* result, miState* state, miTag tex, miVector* coord, miScalar filter) {
    return lookup(result, sizeof *result, 2, state, tex, coord, filter > 0 ? filter : 0);
}

// Image textures: their width and height in texels (the file's finest level; inline: as
// written) and no parameters. Shader textures: 0 x 0 and their parameter block.
void mi_texture_info(miTag tex, int* xres, int* yres, void** paras) {
    const ShaderRuntime* rt = runtime_of(nullptr);
    const miFunction* f = rt ? rt->function(tex) : nullptr;
    const ImageTexture* img = nullptr;
    if (!f && rt)
        if (const TextureEntry* t = rt->texture(tex)) {
            f = t->shader;
            img = t->image;
        }
    if (xres) *xres = img ? img->width : 0;
    if (yres) *yres = img ? img->height : 0;
    if (paras) *paras = f ? f->params() : nullptr;
}

// One raster pixel at the hit as two internal-space vectors on the tangent plane (see
// raster_unit above). False (zero vectors) without a hit or a camera.
// The three vectors live in the thread's arena until the shading point is done (the header
// promises them until the next mi_eval or trace call).
miBoolean mi_tri_vectors(miState* state, int which, int ntex, miVector** a, miVector** b, miVector** c) {
    if (a) *a = nullptr;
    if (b) *b = nullptr;
    if (c) *c = nullptr;
    const ShaderRuntime* rt = runtime_of(state);
    ThreadContext* ctx = context_of(state);
    if (!rt || !ctx || !rt->trace_hooks().triangle_vectors) return miFALSE;
    miVector v[3];
    if (!rt->trace_hooks().triangle_vectors(rt->trace_hooks().self, state, which, ntex, v)) return miFALSE;
    auto* out = static_cast<miVector*>(ctx->arena.allocate(3 * sizeof(miVector), alignof(miVector)));
    for (int i = 0; i < 3; ++i) out[i] = v[i];
    if (a) *a = &out[0];
    if (b) *b = &out[1];
    if (c) *c = &out[2];
    return miTRUE;
}

// The texture coordinates of space `space` at the hit, as the renderer interpolated them into
// tex_list: three scalars [assumed: mental ray's own semantics are not in our sources].
miBoolean mi_texture_interpolate(miState* state, miUint space, miScalar* result) {
    const StateData* sd = state && state->cache ? static_cast<const StateData*>(state->cache) : nullptr;
    if (!result) return miFALSE;
    if (!sd || int(space) >= sd->num_textures || !state->tex_list) {
        result[0] = result[1] = result[2] = 0;
        return miFALSE;
    }
    const miVector& t = state->tex_list[space];
    result[0] = t.x, result[1] = t.y, result[2] = t.z;
    return miTRUE;
}

miBoolean mi_raster_unit(miState* state, miVector* x, miVector* y) {
    const ShaderRuntime* rt = runtime_of(state);
    miVector dx{0, 0, 0}, dy{0, 0, 0};
    const bool ok = rt && raster_unit(*rt, state, dx, dy);
    if (x) *x = dx;
    if (y) *y = dy;
    return ok ? miTRUE : miFALSE;
}

// p[0] = the hit point, p[1] and p[2] = the hit point moved disc_r raster pixels in x and in y
// on the tangent plane; t[i] = texture space `space`'s coordinates there (the hit triangle's
// linear interpolation, t[0] = tex_list[space]). False (outputs zeroed) when the footprint
// cannot be derived (no hit triangle, no such space, no camera).
miBoolean mi_texture_filter_project(miVector p[3], miVector t[3], miState* state, miScalar disc_r, miUint space) {
    for (int i = 0; i < 3; ++i) {
        if (p) p[i] = miVector{0, 0, 0};
        if (t) t[i] = miVector{0, 0, 0};
    }
    const ShaderRuntime* rt = runtime_of(state);
    const StateData* sd = state && state->cache ? static_cast<const StateData*>(state->cache) : nullptr;
    if (!rt || !p || !t || !sd || int(space) >= sd->num_textures || !state->tex_list) return miFALSE;
    miVector dx, dy;
    if (!raster_unit(*rt, state, dx, dy)) return miFALSE;
    TexJacobian j;
    j.init(*rt, state, int(space));
    if (!j.ok) return miFALSE;
    const double r = disc_r > 0 ? disc_r : 0.3;
    p[0] = state->point;
    p[1] = add3(state->point, scale3(dx, r));
    p[2] = add3(state->point, scale3(dy, r));
    const miVector t0 = state->tex_list[space];
    t[0] = t0;
    double du, dv;
    j.apply(scale3(dx, r), du, dv);
    t[1] = v3(t0.x + du, t0.y + dv, t0.z);
    j.apply(scale3(dy, r), du, dv);
    t[2] = v3(t0.x + du, t0.y + dv, t0.z);
    return miTRUE;
}

// st (row-vector convention): row 0 = t[1] - t[0] and row 1 = t[2] - t[0], the texture-space
// images of the filter disc's two radii (the ellipse's conjugate semi-axes); row 2 = (0 0 1 0);
// row 3 = (t[0], 1), the centre. p is not needed beyond t (it is what t was projected from).
miBoolean mi_texture_filter_transform(miMatrix st, miVector p[3], miVector t[3]) {
    (void)p;
    if (!st) return miFALSE;
    std::memset(st, 0, sizeof(miMatrix));
    if (!t) return miFALSE;
    const miVector a = sub3(t[1], t[0]), b = sub3(t[2], t[0]);
    st[0] = a.x;
    st[1] = a.y;
    st[4] = b.x;
    st[5] = b.y;
    st[10] = 1;
    st[12] = t[0].x;
    st[13] = t[0].y;
    st[14] = t[0].z;
    st[15] = 1;
    const double area = double(a.x) * b.y - double(a.y) * b.x;
    return area != 0 ? miTRUE : miFALSE;
}

// Elliptical lookup of a file texture: the centre is st's row 3, the ellipse's semi-axes rows 0
// and 1 (mi_texture_filter_transform). filter->eccmax limits the ratio of the axes (the minor
// one grows; 0: 20), filter->max_minor the minor axis in texels (both shrink; 0: no limit),
// filter->bilinear interpolates within a MIP level (else the closest texel).
// filter->circle_radius is already in st (mi_texture_filter_project's disc_r). Shader
// textures are called at the centre; inline textures are looked up bilinearly there.
miBoolean mi_lookup_filter_color_texture(miColor* result, miState* state, miTag tex, const miTexfilter* filter,
                                         miMatrix st) {
    const ShaderRuntime* rt = runtime_of(state);
    miVector c = st ? miVector{st[12], st[13], st[14]} : state->tex;
    const TextureEntry* t = rt ? rt->texture(tex) : nullptr;
    if (!t || !t->image || !rt->textures()) return mi_lookup_color_texture(result, state, tex, &c);
    TextureFootprint axes;
    if (st) axes = {st[0], st[1], st[4], st[5]};
    float ecc = filter && filter->eccmax > 0 ? filter->eccmax : 20.0f;
    if (filter && filter->max_minor > 0 && t->image->width > 0) {
        const double la = std::hypot(double(axes.dudx) * t->image->width, double(axes.dvdx) * t->image->height);
        const double lb = std::hypot(double(axes.dudy) * t->image->width, double(axes.dvdy) * t->image->height);
        const double minor = std::min(la, lb);
        if (minor > filter->max_minor) {
            const float s = float(filter->max_minor / minor);
            axes = {axes.dudx * s, axes.dvdx * s, axes.dudy * s, axes.dvdy * s};
        }
    }
    TextureStore& store = *rt->textures();
    float rgba[4];
    const bool ok = store.lookup_elliptical(*t->image, texture_thread(state, store), c.x, c.y, axes, ecc,
                                            !filter || filter->bilinear, rgba);
    std::memcpy(result, rgba, sizeof(miColor));
    return ok ? miTRUE : miFALSE;
}

}  // extern "C"
