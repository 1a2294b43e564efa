// Low-discrepancy building blocks shared by mi_sample (engine/host/api/api_sampling.cpp) and
// the renderer's pixel sample positions (engine/render/pixel_sampler.cpp): the first 16
// dimensions of the Sobol sequence and hash-based nested uniform (Owen) scrambling.
//
// Dimensions 0 and 1 together are a (0,2)-sequence: the first 4^k points (and, Owen-scrambled,
// still) put exactly one point in each cell of a 2^k x 2^k grid, so every power-of-four prefix is
// a stratified pattern and a pixel refined from 4^k to 4^(k+1) samples keeps the ones it has.
#pragma once
#include <cstdint>

namespace mirage::qmc {

constexpr int kSobolDimensions = 16;

// 32-bit avalanche hash (xorshift-multiply rounds).
uint32_t hash32(uint32_t x);

// The index-th point of Sobol dimension d (0 <= d < 16) as a 32-bit binary fraction.
uint32_t sobol(int d, uint32_t index);

uint32_t reverse_bits(uint32_t x);

// Nested uniform scrambling of a 32-bit fraction keyed by `seed`: maps every elementary
// interval onto one of the same shape, so (t,m,s)-nets stay nets. Applied to a sample index it
// permutes the index within aligned power-of-two blocks.
uint32_t owen_scramble(uint32_t x, uint32_t seed);

// A 32-bit fraction as a float in [0, 1) (rounded down, never 1).
inline float to_unit_float(uint32_t x) { return float(x >> 8) * (1.0f / 16777216.0f); }

}  // namespace mirage::qmc
