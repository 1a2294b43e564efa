// Per-thread host data: what the host knows about the shader call in progress on this thread.
//
// Every render thread (and the thread that runs init/exit) owns one ThreadContext. The host
// points state->ts at it when it creates a state, and also keeps it in a thread_local so that
// functions without a state argument (mi_info, mi_random, ...) find it. Shaders never see it
// (miTs is opaque in shader.h).
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "shader.h"

struct miFunction;  // the host's shader instance (engine/host/shader_function.h)

namespace mirage {

class ShaderRuntime;
struct FaultContext;
class FramebufferStore;
struct ShaderTrace;

// A bump allocator with stack discipline: mark() / release(mark). Chunks are kept after
// release, so a warmed-up thread allocates nothing on the shading path.
class Arena {
public:
    struct Mark {
        size_t chunk = 0, used = 0;
    };
    Arena() = default;
    Arena(const Arena&) = delete;
    Arena& operator=(const Arena&) = delete;

    void* allocate(size_t bytes, size_t align = 16);
    Mark mark() const { return {chunk_, used_}; }
    void release(Mark m) {
        chunk_ = m.chunk;
        used_ = m.used;
    }

private:
    static constexpr size_t kChunkBytes = 64 * 1024;
    // Chunks are whole cache lines: another thread's data never shares a line with the start
    // of a chunk, which every eye sample reuses.
    struct alignas(64) Line {
        std::byte bytes[64];
    };
    struct Chunk {
        std::unique_ptr<Line[]> lines;
        size_t size = 0;  // bytes
    };
    std::vector<Chunk> chunks_;
    size_t chunk_ = 0, used_ = 0;
};

// One cached upstream result of the current shading point (see shader_eval.cpp).
struct EvalCacheEntry {
    const miFunction* function = nullptr;
    void* result = nullptr;
    miBoolean ok = miFALSE;
};

// The host's data about one state, in the thread's arena; state->cache points here. Made on
// first need and released with the arena when the state's ray is done.
struct StateData {
    EvalCacheEntry* entries = nullptr;  // connection results of this shading point
    uint32_t count = 0, capacity = 0;
    miState* child = nullptr;        // reused by every mi_trace_* call made from this state
    miState* light_state = nullptr;  // reused by mi_sample_light
    miColor opacity{0, 0, 0, 0};     // mi_opacity_set
    bool opacity_set = false;
    int num_textures = 0;            // texture spaces at the hit (miQ_NUM_TEXTURES), set by the renderer
    int num_bumps = 0;               // bump bases at the hit (miQ_NUM_BUMPS)
    bool has_derivs = false, has_derivs2 = false;
};

// One mi_shaderstate_set entry.
struct ShaderStateEntry {
    std::string key;
    std::vector<std::byte> value;
    int lifetime = 1;  // miSS_LIFETIME_*
};

struct ThreadContext {
    int thread = 0;                        // 0 .. threads-1; state->thread
    const ShaderRuntime* runtime = nullptr;
    const miFunction* current = nullptr;   // innermost shader running on this thread
    miShader_type call_type = miSHADER_OTHER;  // how `current` was called (miQ_FUNC_CALLTYPE)
    const miState* current_state = nullptr;    // its state (for messages and faults)
    void** global_user_slot = nullptr;  // during a global init: the declaration's USERPTR slot
    std::vector<ShaderStateEntry> shader_state;  // mi_shaderstate_*: cleared by the renderer per eye ray / tile
    void* renderer_data = nullptr;  // the renderer's per-thread data (engine/render)
    FramebufferStore* framebuffers = nullptr;  // mi_fb_*, mi_output_image_* (framebuffer_store.h); null: none
    // --debug-pixel: every shader call is appended here (shader_trace.h); null, the normal case,
    // costs one test per call. The renderer sets it for the traced pixel's samples only.
    ShaderTrace* trace = nullptr;
    FaultContext* fault = nullptr;  // this thread's fault context, set by ThreadScope (saves a TLS lookup per call)
    // The texture system's per-thread data (OpenImageIO Perthread) and the store it belongs to;
    // made on this thread's first image lookup (engine/host/api/api_textures.cpp).
    void* texture_thread = nullptr;
    const void* texture_owner = nullptr;
    std::vector<miTag> light_list;               // scratch of mi_*_lightlist (their results live in the arena)
    Arena arena;                           // eval caches and host-made child states
    // mi_par_random's position in its stream. The renderer resets it at the start of each eye
    // sample so that results do not depend on which thread shades which sample.
    uint64_t par_random_counter = 0;
    // mi_random's stream (not reproducible across threads, as in mental ray).
    uint64_t random_state = 0x853c49e6748fea9bull;
};

// The calling thread's context; set by ThreadScope. Null outside the host's threads.
ThreadContext* current_thread_context();

// Makes `ctx` the calling thread's context for the scope's lifetime (restores the previous one).
class ThreadScope {
public:
    explicit ThreadScope(ThreadContext& ctx);
    ~ThreadScope();
    ThreadScope(const ThreadScope&) = delete;
    ThreadScope& operator=(const ThreadScope&) = delete;

private:
    ThreadContext* previous_;
};

// The context of `state` (state->ts), else the thread's.
inline ThreadContext* context_of(const miState* state) {
    if (state && state->ts) return reinterpret_cast<ThreadContext*>(state->ts);
    return current_thread_context();
}

}  // namespace mirage
