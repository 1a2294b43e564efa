// libmirage_testkit: the C API of mirage_testkit.h over ShaderBench (engine/host/shader_bench.h).
// The library holds mirage's shader host and exports its mi_* functions (the same list as the
// mirage program, engine/host/api/exported_symbols.list) and the mtk_* functions, nothing else.
#include "mirage_testkit.h"

#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <new>
#include <string>

#include "engine/host/shader_bench.h"
#include "engine/host/state_data.h"

struct mtk_kit {
    mirage::ShaderBenchOptions options;
    std::unique_ptr<mirage::ShaderBench> bench;
    std::string diagnostics;
    bool loaded = false;
};

namespace {

// <folder of libmirage_testkit.so>: <prefix>/lib, so that mirage's shaders are in
// lib/mirage/shaders and their declarations in share/mirage/include (build tree and install).
std::filesystem::path own_dir() {
    Dl_info info{};
    if (!dladdr(reinterpret_cast<void*>(&mtk_version), &info) || !info.dli_fname) return {};
    std::error_code ec;
    const std::filesystem::path p = std::filesystem::canonical(info.dli_fname, ec);
    return ec ? std::filesystem::path() : p.parent_path();
}

mirage::ShaderBench* bench_of(mtk_kit* kit) { return kit && kit->loaded ? kit->bench.get() : nullptr; }

}  // namespace

extern "C" {

int mtk_version(void) { return MTK_VERSION; }

mtk_kit* mtk_new(void) {
    mtk_kit* kit = new (std::nothrow) mtk_kit;
    if (!kit) std::abort();
    return kit;
}

void mtk_free(mtk_kit* kit) { delete kit; }

void mtk_add_library_dir(mtk_kit* kit, const char* dir) {
    if (kit && dir) kit->options.library_dirs.emplace_back(dir);
}
void mtk_add_include_dir(mtk_kit* kit, const char* dir) {
    if (kit && dir) kit->options.include_dirs.emplace_back(dir);
}
void mtk_add_texture_dir(mtk_kit* kit, const char* dir) {
    if (kit && dir) kit->options.texture_dirs.emplace_back(dir);
}

miBoolean mtk_load(mtk_kit* kit, const char* mi_text) {
    if (!kit || kit->bench || !mi_text) return miFALSE;
    // After the caller's folders: mirage's own, beside this library (the program's default is
    // beside the executable, which for a test program is anywhere).
    const std::filesystem::path dir = own_dir();
    mirage::ShaderBenchOptions options = kit->options;
    if (!dir.empty()) {
        options.library_dirs.push_back((dir / "mirage" / "shaders").string());
        options.include_dirs.push_back((dir.parent_path() / "share" / "mirage" / "include").string());
    }
    kit->bench = std::make_unique<mirage::ShaderBench>(std::move(options));
    kit->loaded = kit->bench->load(mi_text, "testkit.mi");
    return kit->loaded ? miTRUE : miFALSE;
}

const char* mtk_diagnostics(mtk_kit* kit) {
    if (!kit) return "";
    kit->diagnostics = kit->bench ? kit->bench->diagnostics() : std::string();
    // A failing init names the shader in the log, not in the diagnostics.
    if (kit->bench && !kit->loaded && kit->diagnostics.empty())
        for (const std::string& line : kit->bench->log()) kit->diagnostics += line + "\n";
    return kit->diagnostics.c_str();
}

void mtk_finish(mtk_kit* kit) {
    if (kit && kit->bench) kit->bench->finish();
}

miState* mtk_hit(mtk_kit* kit, miVector point, miVector normal, miVector org) {
    mirage::ShaderBench* b = bench_of(kit);
    return b ? &b->hit(point, normal, org) : nullptr;
}

miState* mtk_state(mtk_kit* kit) {
    mirage::ShaderBench* b = bench_of(kit);
    return b ? &b->state() : nullptr;
}

void mtk_set_texture(mtk_kit* kit, int index, miVector uvw) {
    miState* s = mtk_state(kit);
    if (!s || index < 0 || index >= MAX_TEX || !s->tex_list) return;
    s->tex_list[index] = uvw;
    if (mirage::StateData* d = mirage::state_data(s))
        if (d->num_textures < index + 1) d->num_textures = index + 1;
}

void mtk_set_ray_type(mtk_kit* kit, miRay_type type) {
    if (miState* s = mtk_state(kit)) s->type = type;
}

miTag mtk_tag(mtk_kit* kit, const char* name) {
    mirage::ShaderBench* b = bench_of(kit);
    return b && name ? b->tag(name) : 0;
}

miBoolean mtk_call(mtk_kit* kit, const char* name, void* result, miShader_type type) {
    mirage::ShaderBench* b = bench_of(kit);
    if (!b || !name || !result) return miFALSE;
    const miTag tag = b->tag(name);
    return tag ? b->call_shader(tag, result, type) : miFALSE;
}

miBoolean mtk_call_color(mtk_kit* kit, const char* name, miColor* result) {
    if (result) *result = miColor{0, 0, 0, 0};
    return mtk_call(kit, name, result, miSHADER_TEXTURE);
}

miBoolean mtk_call_scalar(mtk_kit* kit, const char* name, miScalar* result) {
    if (result) *result = 0;
    return mtk_call(kit, name, result, miSHADER_TEXTURE);
}

miBoolean mtk_call_vector(mtk_kit* kit, const char* name, miVector* result) {
    if (result) *result = miVector{0, 0, 0};
    return mtk_call(kit, name, result, miSHADER_TEXTURE);
}

miBoolean mtk_call_light(mtk_kit* kit, const char* name, miColor* result) {
    if (result) *result = miColor{0, 0, 0, 0};
    return mtk_call(kit, name, result, miSHADER_LIGHT);
}

miBoolean mtk_call_material(mtk_kit* kit, const char* name, miColor* result) {
    mirage::ShaderBench* b = bench_of(kit);
    if (result) *result = miColor{0, 0, 0, 0};
    if (!b || !name || !result) return miFALSE;
    const miTag tag = b->tag(name);
    return tag ? b->call_material(tag, result) : miFALSE;
}

int mtk_log_count(mtk_kit* kit) {
    return kit && kit->bench ? int(kit->bench->log().size()) : 0;
}

const char* mtk_log_line(mtk_kit* kit, int index) {
    if (!kit || !kit->bench || index < 0 || index >= int(kit->bench->log().size())) return nullptr;
    return kit->bench->log()[size_t(index)].c_str();
}

}  // extern "C"
