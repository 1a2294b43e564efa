#include "engine/host/shader_bench.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "engine/core/diagnostics.h"
#include "engine/core/install_layout.h"
#include "engine/core/source.h"
#include "engine/host/host_log.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/state_data.h"
#include "engine/host/thread_context.h"
#include "engine/scene/database.h"
#include "engine/scene/flatten.h"
#include "parser/reader.h"

namespace mirage {

namespace fs = std::filesystem;

namespace {

// A render job for a text that has none: camera, options and a root group of the text's
// ungrouped instances.
std::string synthetic_render(const Database& db) {
    std::vector<std::string> grouped;
    for (const Element* e : db.elements())
        if (e->kind == ElementKind::instgroup)
            for (const std::string& m : static_cast<const InstGroup&>(*e).members) grouped.push_back(m);
    std::string members;
    for (const Element* e : db.elements())
        if (e->kind == ElementKind::instance && std::find(grouped.begin(), grouped.end(), e->name) == grouped.end())
            members += " \"" + e->name + "\"";
    return "camera \"bench_camera_item\" resolution 64 64 aperture 1 focal 1 end camera\n"
           "instance \"bench_camera\" \"bench_camera_item\" end instance\n"
           "options \"bench_options\" end options\n"
           "instgroup \"bench_root\" \"bench_camera\"" +
           members +
           " end instgroup\n"
           "render \"bench_root\" \"bench_camera\" \"bench_options\"\n";
}

}  // namespace

struct ShaderBench::Impl {
    ShaderBenchOptions options;
    SourceFiles files;
    Diagnostics diags{files};
    Database db;
    FlatScene scene;
    ShaderLibraries libraries;
    std::unique_ptr<TextureStore> textures;  // outlives the runtime
    std::unique_ptr<ShaderRuntime> runtime;
    ThreadContext ctx;
    std::unique_ptr<ThreadScope> scope;
    Arena::Mark base_mark;
    miState state{};
    miVector tex[MAX_TEX]{};
    miVector bump_x[MAX_TEX]{}, bump_y[MAX_TEX]{};
    miVector derivs[NO_DERIVS]{};
    std::vector<std::string> log;
    std::mutex log_mutex;
    bool finished = false;
    int hit_marker = 0;  // state.pri points here: "there is a hit"
};

ShaderBench::ShaderBench(ShaderBenchOptions options) : impl_(std::make_unique<Impl>()) {
    impl_->options = std::move(options);
    if (impl_->options.capture_log) {
        Impl* impl = impl_.get();
        set_log_sink([impl](LogLevel, std::string_view line) {
            std::lock_guard<std::mutex> lock(impl->log_mutex);
            impl->log.emplace_back(line);
        });
    }
}

ShaderBench::~ShaderBench() {
    finish();
    impl_->runtime.reset();
    if (impl_->options.capture_log) set_log_sink({});
}

void ShaderBench::finish() {
    if (impl_->finished || !impl_->runtime) return;
    impl_->finished = true;
    impl_->runtime->exit_shaders(impl_->ctx);
}

bool ShaderBench::load(std::string_view mi_text, std::string_view virtual_path) {
    Impl& m = *impl_;
    ReaderOptions ro;
    ro.include_dirs = m.options.include_dirs;
    ro.builtin_include_dir = builtin_include_dir();
    ro.undeclared_shader_is_error = !m.options.fallback_shaders;
    Reader reader(m.db, m.files, m.diags, ro);
    const std::string path(virtual_path);
    bool ok = reader.read_string(path, std::string(mi_text));
    if (ok && m.db.jobs.empty()) ok = reader.read_string(path + " (bench render)", synthetic_render(m.db));
    if (!ok || m.db.jobs.empty()) return false;

    FlattenPolicy policy;
    if (!flatten(m.db, m.db.jobs.front(), policy, m.diags, m.scene)) return false;

    RuntimeOptions opt;
    opt.search.scene_dir = fs::absolute(fs::path(path)).parent_path().string();
    opt.search.dirs = m.options.library_dirs;
    opt.fallback_shaders = m.options.fallback_shaders;
    opt.threads = std::max(1, m.options.threads);
    TextureSettings ts;
    ts.dirs = m.options.texture_dirs;
    ts.fallback = m.options.texture_fallback;
    ts.log = [&m](TextureMessage, const std::string& text) {
        std::lock_guard<std::mutex> lock(m.log_mutex);
        m.log.push_back("texture: " + text);
    };
    m.textures = std::make_unique<TextureStore>(ts, m.diags);
    opt.textures = m.textures.get();
    for (const BuiltinShader& b : m.options.builtins) m.libraries.add_builtin(b);
    m.runtime = std::make_unique<ShaderRuntime>(m.db, m.scene, m.libraries, opt, m.diags);
    if (!m.runtime->build()) return false;
    m.ctx.runtime = m.runtime.get();
    m.ctx.thread = 0;
    m.scope = std::make_unique<ThreadScope>(m.ctx);
    if (!m.runtime->init_shaders(m.ctx)) return false;  // the log says which shader and why
    m.base_mark = m.ctx.arena.mark();
    hit({0, 0, 0}, {0, 0, 1}, {0, 0, 1});
    return true;
}

std::string ShaderBench::diagnostics() const {
    std::string out;
    for (const Diagnostic& d : impl_->diags.all()) out += impl_->diags.format_head(d) + "\n";
    return out;
}

const std::vector<std::string>& ShaderBench::log() const { return impl_->log; }

ShaderRuntime& ShaderBench::runtime() { return *impl_->runtime; }

miTag ShaderBench::tag(std::string_view name) const {
    if (!impl_->runtime) return 0;
    return impl_->runtime->tag_of(name);
}

miState& ShaderBench::hit(const miVector& point, const miVector& normal, const miVector& org) {
    Impl& m = *impl_;
    m.ctx.arena.release(m.base_mark);
    m.ctx.par_random_counter = 0;
    m.ctx.shader_state.clear();
    miState& s = m.state;
    if (m.runtime) m.runtime->prepare_state(s, m.ctx);
    else s = miState{};
    s.type = miRAY_EYE;
    s.org = org;
    miVector d{point.x - org.x, point.y - org.y, point.z - org.z};
    const double len = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
    if (len > 0) d = {float(d.x / len), float(d.y / len), float(d.z / len)};
    s.dir = d;
    s.dist = len;
    s.point = point;
    miVector n = normal;
    const double nl = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
    if (nl > 0) n = {float(n.x / nl), float(n.y / nl), float(n.z / nl)};
    float dn = n.x * d.x + n.y * d.y + n.z * d.z;
    if (dn > 0) {  // make the normal face the ray, as the renderer does
        n = {-n.x, -n.y, -n.z};
        dn = -dn;
        s.inv_normal = 1;
    }
    s.normal = s.normal_geom = n;
    s.dot_nd = dn;
    s.raster_x = s.raster_y = 0.5f;
    for (auto& v : m.tex) v = {0, 0, 0};
    for (auto& v : m.bump_x) v = {0, 0, 0};
    for (auto& v : m.bump_y) v = {0, 0, 0};
    for (auto& v : m.derivs) v = {0, 0, 0};
    s.tex_list = m.tex;
    s.bump_x_list = m.bump_x;
    s.bump_y_list = m.bump_y;
    s.derivs = m.derivs;
    s.pri = &m.hit_marker;
    if (StateData* sd = state_data(&s)) {
        sd->num_textures = 1;
        sd->num_bumps = 1;
        sd->has_derivs = true;
    }
    return s;
}

miState& ShaderBench::state() { return impl_->state; }

miBoolean ShaderBench::call_shader(miTag shader, void* result, miShader_type type) {
    if (!impl_->runtime) return miFALSE;
    const miFunction* f = impl_->runtime->function(shader);
    if (!f) {
        if (const TextureEntry* t = impl_->runtime->texture(shader)) f = t->shader;
        if (const LightInstance* l = impl_->runtime->light(shader)) f = l->shader;
    }
    if (!f) return miFALSE;
    return impl_->runtime->call(f, result, &impl_->state, type);
}

miBoolean ShaderBench::call_material(miTag material, miColor* result) {
    if (!impl_->runtime) return miFALSE;
    const MaterialShaders* m = impl_->runtime->material(material);
    if (!m || !m->slot(MaterialSlot::material)) return miFALSE;
    impl_->state.material = material;
    return impl_->runtime->call(m->slot(MaterialSlot::material), result, &impl_->state, miSHADER_MATERIAL);
}

}  // namespace mirage
