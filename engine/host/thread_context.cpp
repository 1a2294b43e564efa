#include "engine/host/thread_context.h"

#include <algorithm>

#include "engine/host/fault_guard.h"

namespace mirage {

namespace {
thread_local ThreadContext* tls_context = nullptr;
}

ThreadContext* current_thread_context() { return tls_context; }

ThreadScope::ThreadScope(ThreadContext& ctx) : previous_(tls_context) {
    tls_context = &ctx;
    ctx.fault = &thread_fault_context();  // the thread that uses the context owns the reference
}
ThreadScope::~ThreadScope() { tls_context = previous_; }

void* Arena::allocate(size_t bytes, size_t align) {
    for (;;) {
        if (chunk_ < chunks_.size()) {
            Chunk& c = chunks_[chunk_];
            const size_t start = (used_ + align - 1) & ~(align - 1);
            if (start + bytes <= c.size) {
                used_ = start + bytes;
                return reinterpret_cast<std::byte*>(c.lines.get()) + start;
            }
            // Does not fit: go on with the next chunk (kept from earlier use, or new).
            ++chunk_;
            used_ = 0;
            continue;
        }
        // Chunks start on a cache line; larger alignments are not needed by the host.
        const size_t lines = (std::max(kChunkBytes, bytes + align) + sizeof(Line) - 1) / sizeof(Line);
        chunks_.push_back({std::make_unique<Line[]>(lines), lines * sizeof(Line)});
    }
}

}  // namespace mirage
