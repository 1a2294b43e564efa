#include "engine/core/sobol.h"

#include <array>

namespace mirage::qmc {

uint32_t hash32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x21f0aaadU;
    x ^= x >> 15;
    x *= 0x735a2d97U;
    x ^= x >> 15;
    return x;
}

namespace {

// ---- Sobol generator matrices --------------------------------------------------------------

constexpr int kBits = 32;

// Primitive polynomial x^s + a_1 x^(s-1) + ... + a_(s-1) x + 1 over GF(2), with a holding
// a_1..a_(s-1) as bits (a_1 most significant), and the initial direction numbers m_1..m_s
// (odd, m_k < 2^k). These are the well-tested choices of Joe and Kuo (2008) for dimensions
// 2..16; dimension 1 is the van der Corput sequence.
struct SobolPolynomial {
    int s;
    uint32_t a;
    uint32_t m[6];
};
constexpr SobolPolynomial kPolynomials[kSobolDimensions - 1] = {
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
};

using SobolMatrices = std::array<std::array<uint32_t, kBits>, kSobolDimensions>;

// Column k of dimension d's generator matrix, as a 32-bit binary fraction v_k = m_k / 2^k,
// extended by the recurrence
//   v_k = a_1 v_(k-1) ^ ... ^ a_(s-1) v_(k-s+1) ^ v_(k-s) ^ (v_(k-s) >> s).
constexpr SobolMatrices make_sobol_matrices() {
    SobolMatrices v{};
    for (int k = 0; k < kBits; ++k) v[0][k] = 1U << (kBits - 1 - k);
    for (int d = 1; d < kSobolDimensions; ++d) {
        const SobolPolynomial& p = kPolynomials[d - 1];
        for (int k = 0; k < kBits; ++k) {
            if (k < p.s) {
                v[d][k] = p.m[k] << (kBits - 1 - k);
                continue;
            }
            uint32_t x = v[d][k - p.s] ^ (v[d][k - p.s] >> p.s);
            for (int j = 1; j < p.s; ++j)
                if ((p.a >> (p.s - 1 - j)) & 1U) x ^= v[d][k - j];
            v[d][k] = x;
        }
    }
    return v;
}
constexpr SobolMatrices kSobol = make_sobol_matrices();

}  // namespace

// The XOR of the matrix columns selected by the set bits of index.
uint32_t sobol(int d, uint32_t index) {
    uint32_t x = 0;
    for (int k = 0; index != 0; ++k, index >>= 1)
        if (index & 1U) x ^= kSobol[d][k];
    return x;
}

// ---- Owen scrambling -----------------------------------------------------------------------

uint32_t reverse_bits(uint32_t x) {
    x = ((x >> 1) & 0x55555555U) | ((x & 0x55555555U) << 1);
    x = ((x >> 2) & 0x33333333U) | ((x & 0x33333333U) << 2);
    x = ((x >> 4) & 0x0f0f0f0fU) | ((x & 0x0f0f0f0fU) << 4);
    x = ((x >> 8) & 0x00ff00ffU) | ((x & 0x00ff00ffU) << 8);
    return (x >> 16) | (x << 16);
}

// A seeded bijection in which output bit k depends only on input bits 0..k, and flips bit k by
// a function of bits 0..k-1. Every step has that property (adding, multiplying by an odd
// number and x ^= x * even all carry information only upward), so their composition has it.
namespace {

uint32_t upward_permutation(uint32_t x, uint32_t seed) {
    const uint32_t seed2 = hash32(seed);
    x += seed;
    x ^= x * 0x9b9b1324U;
    x *= seed2 | 1U;
    x ^= x * 0xd1a6e55eU;
    x += seed2;
    x ^= x * 0xc55a45f8U;
    x ^= x * 0x566bf9d6U;
    return x;
}

}  // namespace

// Nested uniform (Owen) scrambling of a 32-bit fraction, hash-based: with the bits reversed,
// "depends on less significant bits" becomes "depends on more significant bits", i.e. each
// digit is permuted by a function of the digits before it. Such a scramble maps every
// elementary interval onto an elementary interval of the same shape, so (t,m,s)-nets stay
// nets. Applied to a sample index it permutes the index within aligned power-of-two blocks.
uint32_t owen_scramble(uint32_t x, uint32_t seed) {
    return reverse_bits(upward_permutation(reverse_bits(x), seed));
}


}  // namespace mirage::qmc
