// Tests of shader.h 8.12 and 8.19 (api_memory.cpp, api_locks.cpp) and of the "nothing"
// results of the unsupported functions (api_unsupported.cpp).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

#include "engine/host/render_control.h"
#include "shader.h"

namespace {

// ---- memory --------------------------------------------------------------------------------

bool all_zero(const void* p, size_t size) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < size; ++i)
        if (b[i]) return false;
    return true;
}

TEST(Memory, AllocateIsZeroed) {
    // Dirty the heap first so that a non-zeroing allocator would likely hand back garbage.
    for (int i = 0; i < 8; ++i) {
        void* p = mi_mem_allocate(1 << 16);
        std::memset(p, 0xab, 1 << 16);
        mi_mem_release(p);
    }
    for (int i = 0; i < 8; ++i) {
        void* p = mi_mem_allocate(1 << 16);
        ASSERT_NE(p, nullptr);
        EXPECT_TRUE(all_zero(p, 1 << 16));
        mi_mem_release(p);
    }
    void* empty = mi_mem_allocate(0);  // never NULL
    EXPECT_NE(empty, nullptr);
    mi_mem_release(empty);
}

TEST(Memory, TestAllocateZeroedOrNull) {
    void* p = mi_mem_test_allocate(4096);
    ASSERT_NE(p, nullptr);
    EXPECT_TRUE(all_zero(p, 4096));
    mi_mem_release(p);
    EXPECT_EQ(mi_mem_test_allocate(SIZE_MAX / 2), nullptr);
}

TEST(Memory, ReallocateKeepsContents) {
    char* p = static_cast<char*>(mi_mem_allocate(8));
    std::memcpy(p, "mirage!", 8);
    p = static_cast<char*>(mi_mem_reallocate(p, 1 << 20));
    ASSERT_NE(p, nullptr);
    EXPECT_STREQ(p, "mirage!");
    p = static_cast<char*>(mi_mem_reallocate(p, 4));
    EXPECT_EQ(std::memcmp(p, "mira", 4), 0);
    mi_mem_release(p);
    void* fresh = mi_mem_reallocate(nullptr, 64);  // NULL: a new zeroed block
    ASSERT_NE(fresh, nullptr);
    EXPECT_TRUE(all_zero(fresh, 64));
    mi_mem_release(fresh);
}

TEST(Memory, StrdupAndReleaseNull) {
    const char* text = "base.mi";
    char* copy = mi_mem_strdup(text);
    ASSERT_NE(copy, nullptr);
    EXPECT_NE(copy, text);
    EXPECT_STREQ(copy, text);
    mi_mem_release(copy);
    EXPECT_EQ(mi_mem_strdup(nullptr), nullptr);
    mi_mem_release(nullptr);  // does nothing
}

TEST(MemoryDeathTest, ExhaustionIsFatalAndNamesTheCaller) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    EXPECT_DEATH(mi_mem_int_allocate("oom_shader.c", 77, SIZE_MAX), "oom_shader\\.c:77");
}

// ---- locks ---------------------------------------------------------------------------------

TEST(Locks, InitDeleteAndTrylock) {
    miLock lock;
    std::memset(&lock, 0, sizeof lock);
    ASSERT_TRUE(mi_init_lock(&lock));
    ASSERT_NE(lock.lock, nullptr);
    EXPECT_TRUE(mi_trylock(lock));
    // Held: another thread cannot take it.
    miBoolean other = miTRUE;
    std::thread([&] { other = mi_trylock(lock); }).join();
    EXPECT_FALSE(other);
    mi_unlock(lock);
    std::thread([&] {
        other = mi_trylock(lock);
        if (other) mi_unlock(lock);
    }).join();
    EXPECT_TRUE(other);
    mi_delete_lock(&lock);
    EXPECT_EQ(lock.lock, nullptr);
    // A never-initialised lock is ignored.
    EXPECT_FALSE(mi_trylock(lock));
    mi_lock(lock);
    mi_unlock(lock);
}

TEST(Locks, LockBlocksUntilUnlocked) {
    miLock lock;
    ASSERT_TRUE(mi_init_lock(&lock));
    mi_lock(lock);
    std::atomic<bool> acquired{false};
    std::thread t([&] {
        mi_lock(lock);  // a copy of the handle: the same mutex
        acquired = true;
        mi_unlock(lock);
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_FALSE(acquired.load());
    mi_unlock(lock);
    t.join();
    EXPECT_TRUE(acquired.load());
    mi_delete_lock(&lock);
}

TEST(Locks, MutualExclusion) {
    miLock lock;
    ASSERT_TRUE(mi_init_lock(&lock));
    long counter = 0;  // deliberately non-atomic: only the lock protects it
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&] {
            for (int i = 0; i < 20000; ++i) {
                mi_lock(lock);
                long v = counter;
                counter = v + 1;
                mi_unlock(lock);
            }
        });
    for (auto& t : threads) t.join();
    EXPECT_EQ(counter, 80000);
    mi_delete_lock(&lock);
}

TEST(Threads, NthreadsAndAbort) {
    EXPECT_EQ(mi_par_nthreads(), 65);
    mirage::clear_render_abort();
    EXPECT_FALSE(mi_par_aborted());
    mi_abort();
    EXPECT_TRUE(mi_par_aborted());
    EXPECT_TRUE(mirage::render_abort_requested());
    bool seen = false;
    std::thread([&] { seen = mi_par_aborted(); }).join();
    EXPECT_TRUE(seen);
    mirage::clear_render_abort();
    EXPECT_FALSE(mi_par_aborted());
    mirage::request_render_abort();
    EXPECT_TRUE(mi_par_aborted());
    mirage::clear_render_abort();
}

// ---- unsupported functions -----------------------------------------------------------------

TEST(Unsupported, ReturnNothingAndBlack) {
    miState s{};
    miColor c{1, 1, 1, 1};
    EXPECT_FALSE(mi_compute_irradiance(&c, &s));
    EXPECT_EQ(c.r, 0.0f);
    EXPECT_EQ(c.a, 0.0f);
    c = {1, 1, 1, 1};
    EXPECT_FALSE(mi_call_photon_material(&c, &s));
    EXPECT_EQ(c.g, 0.0f);
    // Shadow segments are the renderer's now: outside a render nothing occludes.
    c = {1, 1, 1, 1};
    EXPECT_TRUE(mi_trace_shadow_seg(&c, &s));
    EXPECT_EQ(c.g, 1.0f);
    c = {1, 1, 1, 1};
    EXPECT_FALSE(mi_lookup_filter_color_texture(&c, &s, 1, nullptr, nullptr));
    EXPECT_EQ(c.b, 0.0f);
    miColor d{0.2f, 0.3f, 0.4f, 0}, g = d, sp = d;
    EXPECT_EQ(mi_choose_scatter_type(&s, 0.5f, &d, &g, &sp), miRAY_NONE);
    EXPECT_EQ(mi_db_type(5), 0);
    EXPECT_EQ(mi_db_size(5), 0);
    int type = 9;
    EXPECT_EQ(mi_db_access_type(&type, 5), nullptr);
    EXPECT_EQ(type, 0);
    EXPECT_EQ(mi_shader_info(&s), nullptr);
    EXPECT_EQ(mi_phen_clone(&s, 3), miNULLTAG);
    miVector dummy{1, 1, 1};
    miVector *a = &dummy, *b = &dummy, *cc = &dummy;
    EXPECT_FALSE(mi_tri_vectors(&s, 0, 0, &a, &b, &cc));
    EXPECT_EQ(a, nullptr);
    EXPECT_EQ(cc, nullptr);
    double start = 1, stop = 2;
    EXPECT_FALSE(mi_ray_falloff(&s, &start, &stop));
    EXPECT_EQ(start, 0.0);
    EXPECT_EQ(stop, 0.0);
    EXPECT_EQ(mi_output_image_open(&s, 0), nullptr);
    c = {1, 1, 1, 1};
    mi_img_get_color(nullptr, &c, 0, 0);
    EXPECT_EQ(c.r, 0.0f);
    miColor energy{1, 2, 3, 4};
    EXPECT_FALSE(mi_store_photon(&energy, &s));
    EXPECT_EQ(energy.g, 2.0f);  // inputs are left alone
}

}  // namespace
