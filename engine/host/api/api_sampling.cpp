// shader.h 8.11: the quasi-Monte Carlo sample loop and the random number functions.
//
// mi_sample draws from an Owen-scrambled Sobol sequence. Dimensions 0..15 are the first 16
// Sobol dimensions (generator matrices built below from primitive polynomials and initial
// direction numbers); dimensions 16 and up are padded with pairs of the first two Sobol
// dimensions, each pair with its own scrambled index order, so every consecutive pair of
// padding dimensions is still a (0,2)-sequence. Every dimension of every loop gets its own
// scramble, keyed by a hash of the state:
//
//   pixel (floor(raster_x), floor(raster_y)), state->qmc_instance (the eye sample),
//   reflection_level + refraction_level, state->type, and the loop's qmc_component.
//
// mi_sample increments state->qmc_component when a loop starts (*instance == 0), so two loops
// run one after the other at the same state decorrelate. A loop's later calls read the
// component back as qmc_component - 1. LIMITATION: a loop nested inside another loop's body on
// the SAME state moves the counter, so the outer loop continues with another scramble after
// it (its points stay uniformly distributed but lose their stratification); nest loops on a
// child state. The numbers depend only on the state fields named above, never on the thread.
//
// None of these functions locks or allocates.
#include <atomic>
#include <array>
#include <cmath>
#include <cstdint>

#include "engine/core/sobol.h"
#include "engine/host/thread_context.h"
#include "shader.h"

namespace {

using mirage::qmc::kSobolDimensions;
using mirage::qmc::owen_scramble;
using mirage::qmc::sobol;

// ---- hashing -----------------------------------------------------------------------------

// 32-bit avalanche mix: the one the Sobol scrambling uses (engine/core/sobol.h).
using mirage::qmc::hash32;

// 64-bit finaliser (xorshift-multiply rounds, as in splitmix64's output function).
uint64_t mix64(uint64_t x) {
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return x;
}

uint32_t combine(uint32_t h, uint32_t value) { return hash32(h ^ (value + 0x9e3779b9U + (h << 6) + (h >> 2))); }

// floor(v) as a 32-bit pixel coordinate; NaN and values beyond int32 map to fixed codes
// (a float outside the int range must not reach the conversion, which would be undefined).
uint32_t pixel_coordinate(float v) {
    if (!(v > -2147483648.0f && v < 2147483648.0f)) return v > 0 ? 0x7fffffffU : 0x80000000U;
    return static_cast<uint32_t>(static_cast<int32_t>(std::floor(v)));
}

// The hash of everything that identifies "this sample of this ray tree" in the state.
uint32_t state_key(const miState* s, uint32_t component) {
    uint32_t h = hash32(pixel_coordinate(s->raster_x) + 0x6a09e667U);
    h = combine(h, pixel_coordinate(s->raster_y));
    h = combine(h, s->qmc_instance);
    h = combine(h, static_cast<uint32_t>(s->reflection_level + s->refraction_level));
    h = combine(h, static_cast<uint32_t>(s->type));
    h = combine(h, component);
    return h;
}

// Component `dim` of sample `index` of the loop keyed `seed`, as a 32-bit fraction.
uint32_t scrambled_component(uint32_t index, uint32_t dim, uint32_t seed) {
    const uint32_t dim_seed = combine(seed, dim);
    if (dim < static_cast<uint32_t>(kSobolDimensions))
        return owen_scramble(sobol(static_cast<int>(dim), index), dim_seed);
    // Padding: dimensions (16 + 2p, 17 + 2p) are Sobol dimensions (0, 1) over an index order
    // shuffled by pair p.
    const uint32_t pair = (dim - kSobolDimensions) / 2;
    const uint32_t shuffled = owen_scramble(index, combine(seed ^ 0x5bd1e995U, pair));
    return owen_scramble(sobol(static_cast<int>((dim - kSobolDimensions) % 2), shuffled), dim_seed);
}

// ---- random streams ------------------------------------------------------------------------

// PCG32 (O'Neill 2014): a 64-bit LCG whose state is output through a xorshift and a
// state-dependent rotation.
constexpr uint64_t kPcgMultiplier = 6364136223846793005ULL;
constexpr uint64_t kPcgIncrement = 1442695040888963407ULL;

uint32_t pcg32_next(uint64_t& state) {
    const uint64_t old = state;
    state = old * kPcgMultiplier + kPcgIncrement;
    const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18) ^ old) >> 27);
    const uint32_t rot = static_cast<uint32_t>(old >> 59);
    return (xorshifted >> rot) | (xorshifted << ((32U - rot) & 31U));
}

thread_local uint64_t tl_random_state = 0x853c49e6748fea9bULL;  // when no ThreadContext

uint64_t& random_stream() {
    mirage::ThreadContext* ctx = mirage::current_thread_context();
    return ctx ? ctx->random_state : tl_random_state;
}

std::atomic<uint64_t> g_par_random_counter{0};  // when no ThreadContext

}  // namespace

extern "C" {

miBoolean mi_sample(double* sample, int* instance, miState* state, const miUshort dimension,
                    miUint* n) {
    if (instance == nullptr || n == nullptr || *n == 0 || *instance < 0) return miFALSE;
    const uint32_t index = static_cast<uint32_t>(*instance);
    if (index >= *n) return miFALSE;
    uint32_t seed = 0;
    if (state) {
        miUchar component = state->qmc_component;
        if (index == 0)
            state->qmc_component = static_cast<miUchar>(component + 1);
        else
            component = static_cast<miUchar>(component - 1);
        seed = state_key(state, component);
    }
    if (sample)
        for (uint32_t d = 0; d < dimension; ++d)
            sample[d] = static_cast<double>(scrambled_component(index, d, seed)) * 0x1p-32;
    *instance = static_cast<int>(index + 1);
    return miTRUE;
}

// A hash of the state key (as mi_sample's, with the current qmc_component) and the position
// in the thread context's stream, which the renderer resets per eye sample. 53 bits, so the
// result is an exact double in [0, 1).
double mi_par_random(miState* state) {
    mirage::ThreadContext* ctx = mirage::context_of(state);
    const uint64_t position = ctx ? ctx->par_random_counter++
                                  : g_par_random_counter.fetch_add(1, std::memory_order_relaxed);
    const uint64_t key = state ? state_key(state, state->qmc_component) : 0;
    const uint64_t h = mix64((key << 32 | (key ^ 0x2545f491U)) + mix64(position + 0x9e3779b97f4a7c15ULL));
    return static_cast<double>(h >> 11) * 0x1p-53;
}

// The thread's PCG32 stream (ThreadContext::random_state, else a thread_local state); 24 bits,
// an exact float in [0, 1).
miScalar mi_random(void) {
    return static_cast<miScalar>(pcg32_next(random_stream()) >> 8) * 0x1p-24f;
}

// Seeds the calling thread's mi_random stream (PCG32's seeding: step, add the seed, step).
void mi_srandom(const long seed) {
    uint64_t& state = random_stream();
    state = 0;
    pcg32_next(state);
    state += static_cast<uint64_t>(seed);
    pcg32_next(state);
}

// drand48's generator on the caller's 48-bit state X = seed[0] + seed[1] 2^16 + seed[2] 2^32:
// X' = (0x5DEECE66D X + 0xB) mod 2^48, stored back, returning X' / 2^48 rounded to float; the
// values that would round up to 1.0 return the largest float below 1.
miScalar mi_erandom(unsigned short seed[3]) {
    constexpr uint64_t kMask = (uint64_t{1} << 48) - 1;
    uint64_t x = uint64_t{seed[0]} | uint64_t{seed[1]} << 16 | uint64_t{seed[2]} << 32;
    x = (0x5DEECE66DULL * x + 0xBULL) & kMask;
    seed[0] = static_cast<unsigned short>(x & 0xffffU);
    seed[1] = static_cast<unsigned short>((x >> 16) & 0xffffU);
    seed[2] = static_cast<unsigned short>((x >> 32) & 0xffffU);
    const float f = static_cast<float>(static_cast<double>(x) * 0x1p-48);
    return f < 1.0f ? f : 0x1.fffffep-1f;
}

}  // extern "C"
