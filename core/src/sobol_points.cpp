// Owen-scrambled Sobol' points (points.h).
//
// Sobol' dimension d of point i is the XOR of the direction numbers V_d[k]
// of the set bits k of i. Dimension 0 is van der Corput's sequence; the
// others come from primitive polynomials and initial numbers m_k of Joe and
// Kuo's table (new-joe-kuo-6.21201, dimensions 2..6), extended by the
// recurrence V_k = V_{k-s} ^ (V_{k-s} >> s) ^ sum_l a_l V_{k-l}.
//
// The scramble is Burley's hash-based nested uniform scrambling ("Practical
// hash-based Owen scrambling", JCGT 2020): reverse the bits, apply a
// Laine-Karras permutation (adding the seed, then x ^= x * c with even c:
// each step is a bijection in which bit k depends on bits <= k only),
// reverse back. Adding a uniform seed makes every scrambled value uniform on
// the 2^32 grid, whatever the point: the estimate of every ray stays
// unbiased, and digits keep their nesting, so nets stay nets.
#include <algorithm>
#include <array>

#include "hemirad/points.h"

namespace hemirad {
namespace {

struct Polynomial {
  uint32_t degree, coefficients;
  std::array<uint32_t, 4> initial;
};
// Joe and Kuo, dimensions 2..6 (d, s, a, m_i): 2 1 0 1; 3 2 1 1 3;
// 4 3 1 1 3 1; 5 3 2 1 1 1; 6 4 1 1 1 3 3.
constexpr Polynomial kPolynomials[kRayDimensions - 1] = {
    {1, 0, {1, 0, 0, 0}}, {2, 1, {1, 3, 0, 0}}, {3, 1, {1, 3, 1, 0}},
    {3, 2, {1, 1, 1, 0}}, {4, 1, {1, 1, 3, 3}},
};

using Matrix = std::array<uint32_t, 32>;

constexpr Matrix directionNumbers(uint32_t dim) {
  Matrix v{};
  if (dim == 0) {
    for (uint32_t k = 0; k < 32; ++k) v[k] = 1u << (31 - k);
    return v;
  }
  const Polynomial& p = kPolynomials[dim - 1];
  for (uint32_t k = 0; k < 32; ++k) {
    if (k < p.degree) {
      v[k] = p.initial[k] << (31 - k);
      continue;
    }
    uint32_t x = v[k - p.degree] ^ (v[k - p.degree] >> p.degree);
    for (uint32_t l = 1; l < p.degree; ++l)
      if ((p.coefficients >> (p.degree - 1 - l)) & 1u) x ^= v[k - l];
    v[k] = x;
  }
  return v;
}

constexpr uint32_t reverseBits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

// The direction numbers with their bits reversed: the scramble works on
// reversed values, so the point is built reversed and turned round once.
constexpr std::array<Matrix, kRayDimensions> makeReversedMatrices() {
  std::array<Matrix, kRayDimensions> m{};
  for (uint32_t d = 0; d < kRayDimensions; ++d) {
    const Matrix v = directionNumbers(d);
    for (uint32_t k = 0; k < 32; ++k) m[d][k] = reverseBits(v[k]);
  }
  return m;
}
constexpr std::array<Matrix, kRayDimensions> kReversed = makeReversedMatrices();

// Sobol' dimension `dim` of point `index`, bits reversed.
uint32_t reversedSobol(uint32_t dim, uint32_t index) {
  const Matrix& v = kReversed[dim];
  uint32_t x = 0;
  for (uint32_t k = 0; index != 0; ++k, index >>= 1) x ^= v[k] & (0u - (index & 1u));
  return x;
}

// Laine and Karras's permutation of a reversed value: bit k of the result
// depends on bits 0..k only.
uint32_t laineKarras(uint32_t x, uint32_t scramble) {
  x += scramble;
  x ^= x * 0x6C50B47Cu;
  x ^= x * 0xB82F1E52u;
  x ^= x * 0xC7AFE638u;
  x ^= x * 0x8D22F6E6u;
  return x;
}

// Which Sobol' dimension each RayDimension reads: the direction the best
// pair (0, 1), the origin the next (2, 3).
constexpr uint32_t kSobolDimension[kRayDimensions] = {
    4,  // kOriginTriangle
    2,  // kOriginU
    3,  // kOriginV
    5,  // kSide
    0,  // kDirectionU
    1,  // kDirectionV
};

// Constants that tell the dimensions' scrambles apart (splitmix64 of 1..6).
constexpr uint64_t kDimensionKey[kRayDimensions] = {0x910A2DEC89025CC1ull, 0xBEEB8DA1658EEC67ull,
                                                    0xF893A2EEFB32555Eull, 0x71C18690EE42C90Bull,
                                                    0x71BB54D8D101B5B9ull, 0xC34D0BFF90150280ull};

// kReversed by RayDimension, four index bits at a time: entry [p][v][d] is
// the XOR of the columns of bits 4p..4p+3 set in v. A point is then at most
// eight loads and XORs a coordinate (three below 4096 rays) instead of a
// loop over its bits.
using NibbleTable = std::array<std::array<std::array<uint32_t, kRayDimensions>, 16>, 8>;
constexpr NibbleTable makeNibbles() {
  NibbleTable t{};
  for (uint32_t p = 0; p < 8; ++p)
    for (uint32_t v = 0; v < 16; ++v)
      for (uint32_t d = 0; d < kRayDimensions; ++d)
        for (uint32_t b = 0; b < 4; ++b)
          if ((v >> b) & 1u) t[p][v][d] ^= kReversed[kSobolDimension[d]][4 * p + b];
  return t;
}
constexpr NibbleTable kNibbles = makeNibbles();

// kRunSteps[t][d]: the XOR of the reversed columns 0..t of RayDimension d,
// what changes from point i to i + 1 when i ends in t ones.
constexpr std::array<std::array<uint32_t, kRayDimensions>, 32> makeRunSteps() {
  std::array<std::array<uint32_t, kRayDimensions>, 32> t{};
  for (uint32_t d = 0; d < kRayDimensions; ++d) {
    uint32_t x = 0;
    for (uint32_t k = 0; k < 32; ++k) t[k][d] = x ^= kReversed[kSobolDimension[d]][k];
  }
  return t;
}
constexpr auto kRunSteps = makeRunSteps();

constexpr uint64_t kChunk = 64;  // points a run scrambles at once

// Owen-scrambles kChunk reversed values in place. Integer arithmetic only, so
// the AVX2 clone (picked at load time where the processor has it) gives the
// same bits as the portable one, several points at once.
__attribute__((target_clones("avx2", "default"))) void scrambleChunk(uint32_t* x,
                                                                     uint32_t scramble) {
  for (uint64_t k = 0; k < kChunk; ++k) x[k] = reverseBits(laineKarras(x[k], scramble));
}

uint64_t mix64(uint64_t x) {  // splitmix64's finaliser
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

SobolPoints::SobolPoints(uint64_t seed)
    : seed_(mix64(seed ^ 0x536F626F6C000000ull)), offsets_(seed) {}

uint32_t SobolPoints::sobol(uint32_t dim, uint32_t index) {
  return reverseBits(reversedSobol(dim, index));
}

uint32_t SobolPoints::owenScramble(uint32_t x, uint32_t scramble) {
  return reverseBits(laineKarras(reverseBits(x), scramble));
}

std::array<uint32_t, kRayDimensions> SobolPoints::scrambles(const PointKey& key) const {
  // Indices beyond 2^32 (more rays from one patch in one iteration than the
  // 32-bit sequence has) start an independently scrambled copy.
  const uint64_t cell = mix64(seed_ ^ mix64((uint64_t{key.stream} << 32 | key.patch) +
                                            0x9E3779B97F4A7C15ull * (key.index >> 32)));
  std::array<uint32_t, kRayDimensions> s{};
  // One multiply a dimension draws its scramble from the mixed cell.
  for (uint32_t d = 0; d < kRayDimensions; ++d)
    s[d] = static_cast<uint32_t>(((cell ^ kDimensionKey[d]) * 0xD6E8FEB86659FD93ull) >> 32);
  return s;
}

void SobolPoints::get(const PointKey& key, uint32_t first, uint32_t count, double* out) const {
  const auto scramble = scrambles(key);
  const auto index = static_cast<uint32_t>(key.index);
  for (uint32_t d = first; d < first + count; ++d) {
    uint32_t x = 0;
    for (uint32_t p = 0, i = index; i != 0; ++p, i >>= 4) x ^= kNibbles[p][i & 15u][d];
    out[d - first] = toUnit(reverseBits(laineKarras(x, scramble[d])));
  }
}

void SobolPoints::getRun(const PointKey& key, uint64_t n, uint32_t first, uint32_t count,
                         double* out) const {
  const uint64_t low = key.index & 0xFFFFFFFFull;
  if (n == 0) return;
  if (low + n > (uint64_t{1} << 32)) {  // the run crosses into the next sequence
    const uint64_t head = (uint64_t{1} << 32) - low;
    getRun(key, head, first, count, out);
    getRun({key.stream, key.patch, key.index + head}, n - head, first, count, out + head * count);
    return;
  }
  const auto scramble = scrambles(key);
  // Per dimension: the raw points by the XOR walk (a chain), then their
  // scrambles in a loop without one, which the compiler vectorises.
  uint32_t raw[kChunk] = {};
  for (uint64_t c = 0; c < n; c += kChunk) {
    const uint64_t m = std::min(kChunk, n - c);
    const auto start = static_cast<uint32_t>(low + c);
    for (uint32_t d = first; d < first + count; ++d) {
      uint32_t x = 0;
      for (uint32_t p = 0, i = start; i != 0; ++p, i >>= 4) x ^= kNibbles[p][i & 15u][d];
      raw[0] = x;
      for (uint32_t k = 1; k < m; ++k) raw[k] = x ^= kRunSteps[__builtin_ctz(~(start + k - 1))][d];
      const uint32_t s = scramble[d];
      scrambleChunk(raw, s);
      double* o = out + c * count + (d - first);
      for (uint32_t k = 0; k < m; ++k) o[k * count] = toUnit(raw[k]);
    }
  }
}

double SobolPoints::offset(uint32_t stream, uint32_t patch) const {
  return offsets_.offset(stream, patch);
}

std::unique_ptr<PointSet> makeSobolPoints(uint64_t seed) {
  return std::make_unique<SobolPoints>(seed);
}

}  // namespace hemirad
