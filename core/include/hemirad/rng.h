// Counter-based random numbers: Philox4x32-10 (Salmon et al., "Parallel random
// numbers: as easy as 1, 2, 3", SC'11).
//
// A random number is a pure function of (key, counter). HemiRad keys the
// generator with the user's seed and builds the counter from (batch, iteration,
// patch, ray index, draw), so the numbers a ray sees do not depend on which
// thread traces it or in which order: results are bitwise identical for any
// number of threads.
#pragma once

#include <array>
#include <cstdint>

namespace hemirad {

class Philox4x32 {
 public:
  using Block = std::array<uint32_t, 4>;

  explicit Philox4x32(uint64_t seed)
      : key_{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32)} {}

  /// Four independent 32-bit words for one 128-bit counter.
  Block operator()(Block counter) const {
    std::array<uint32_t, 2> key = key_;
    for (int round = 0; round < 10; ++round) {
      if (round > 0) {
        key[0] += kWeyl0;
        key[1] += kWeyl1;
      }
      const uint64_t p0 = uint64_t{kMul0} * counter[0];
      const uint64_t p1 = uint64_t{kMul1} * counter[2];
      counter = {static_cast<uint32_t>(p1 >> 32) ^ counter[1] ^ key[0], static_cast<uint32_t>(p1),
                 static_cast<uint32_t>(p0 >> 32) ^ counter[3] ^ key[1], static_cast<uint32_t>(p0)};
    }
    return counter;
  }

 private:
  static constexpr uint32_t kMul0 = 0xD2511F53u;
  static constexpr uint32_t kMul1 = 0xCD9E8D57u;
  static constexpr uint32_t kWeyl0 = 0x9E3779B9u;
  static constexpr uint32_t kWeyl1 = 0xBB67AE85u;
  std::array<uint32_t, 2> key_;
};

/// A uniform double in [0, 1) from one 32-bit word (resolution 2^-32).
inline double toUnit(uint32_t word) { return word * (1.0 / 4294967296.0); }

/// The random stream of one ray: a Philox counter fixed by where the ray is in
/// the solve. `draw` selects successive blocks of four numbers.
struct RayKey {
  uint32_t stream = 0;  ///< batch and iteration (see Solver), or a purpose tag
  uint32_t patch = 0;
  uint64_t ray = 0;
};

class RayRandom {
 public:
  RayRandom(const Philox4x32& gen, RayKey key) : gen_(gen), key_(key) {}
  /// Four uniforms in [0,1) of block `draw` (< 256; the high word of a ray
  /// index beyond 2^32 shares the draw's counter word).
  std::array<double, 4> uniforms(uint32_t draw) const {
    const uint32_t hi = static_cast<uint32_t>(key_.ray >> 32);
    const auto w =
        gen_({static_cast<uint32_t>(key_.ray), key_.patch, key_.stream, draw | (hi << 8)});
    return {toUnit(w[0]), toUnit(w[1]), toUnit(w[2]), toUnit(w[3])};
  }

 private:
  const Philox4x32& gen_;
  RayKey key_;
};

}  // namespace hemirad
