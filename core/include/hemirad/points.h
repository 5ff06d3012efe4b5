// Point sets: where a ray's numbers come from.
//
// The solver and the samplers never draw random numbers themselves: they ask
// a PointSet for the coordinates of a ray's point, dimension by dimension
// (RayDimension). A point is a pure function of (stream, patch, ray index),
// so results do not depend on threads or on the order rays are traced in.
// PhiloxPoints is the counter-based pseudo-random set; SobolPoints the
// randomised quasi-random one, in the same interface, so no sampler knows
// which it is given. The samplers map each coordinate with a direct,
// monotone map (no rejection), so stratification of the points survives
// into the directions.
#pragma once

#include <array>
#include <cstdint>
#include <iterator>
#include <memory>

#include "hemirad/rng.h"
#include "hemirad/table.h"

namespace hemirad {

/// The coordinates of a transport ray's point, each uniform on [0, 1).
enum RayDimension : uint32_t {
  kOriginTriangle = 0,  ///< which triangle of the patch (area-proportional)
  kOriginU = 1,         ///< barycentric point on it (square-root map)
  kOriginV = 2,
  kSide = 3,        ///< two-sided patches: which face the ray leaves (< 1/2: the back)
  kDirectionU = 4,  ///< the direction: a stratum's leaf and the point in it (or the cosine map)
  kDirectionV = 5,
  kRayDimensions = 6
};

/// Where a point sits: the iteration's stream, the shooting patch and the
/// ray's index among that patch's rays of the iteration. The index's high
/// word names a separate sequence (for Sobol, independently scrambled):
/// next-event rays and hemisphere strata take their points from their own.
struct PointKey {
  uint32_t stream = 0;  ///< batch and iteration (see the solver), or a purpose tag
  uint32_t patch = 0;
  uint64_t index = 0;
};

class PointSet {
 public:
  virtual ~PointSet() = default;
  /// Coordinates [first, first + count) of the point at `key` into out.
  /// Pure and thread-safe.
  virtual void get(const PointKey& key, uint32_t first, uint32_t count, double* out) const = 0;
  /// The same for the n consecutive points key.index, key.index + 1, ...:
  /// out[i * count + (d - first)] is coordinate d of point key.index + i.
  /// Equal to n calls of get(); a point set may compute a run faster.
  virtual void getRun(const PointKey& key, uint64_t n, uint32_t first, uint32_t count,
                      double* out) const {
    for (uint64_t i = 0; i < n; ++i)
      get({key.stream, key.patch, key.index + i}, first, count, out + i * count);
  }
  /// One uniform number per (stream, patch) for systematic placements (the
  /// iteration's ray counts with patch kNoPatch, a sampler's strata with the
  /// patch's index). Pure and thread-safe.
  virtual double offset(uint32_t stream, uint32_t patch) const = 0;
};

/// Philox4x32-10 numbers (rng.h) keyed by the seed: coordinate d of a point
/// is word d % 4 of block d / 4 of the ray's counter (RayRandom).
class PhiloxPoints final : public PointSet {
 public:
  explicit PhiloxPoints(uint64_t seed) : gen_(seed) {}
  void get(const PointKey& key, uint32_t first, uint32_t count, double* out) const override;
  double offset(uint32_t stream, uint32_t patch) const override;

 private:
  Philox4x32 gen_;
};

std::unique_ptr<PointSet> makePhiloxPoints(uint64_t seed);

/// Randomised quasi-Monte Carlo: the first kRayDimensions dimensions of the
/// Sobol' sequence (Joe and Kuo's direction numbers), each Owen-scrambled
/// (nested uniform scrambling by a hash, Burley 2020) with a scramble drawn
/// from (seed, stream, patch, dimension). A patch's n rays of an iteration
/// are the sequence's points 0..n-1: every point is uniform on [0, 1)^6 (so
/// every estimate stays unbiased), while together they fill the unit cube
/// far more evenly than independent points. Streams (batches, iterations)
/// and patches have independent scrambles, so batches stay independent
/// replicates and RadiosityStdError an honest error bar. The direction
/// takes Sobol' dimensions 0 and 1 (a (0,2)-sequence: every power-of-two
/// prefix stratifies the hemisphere's square), the origin 2 and 3.
class SobolPoints final : public PointSet {
 public:
  explicit SobolPoints(uint64_t seed);
  void get(const PointKey& key, uint32_t first, uint32_t count, double* out) const override;
  /// Walks the run by one XOR a coordinate a point (the bits that change from
  /// i to i + 1 are the trailing ones of i and the zero above them).
  void getRun(const PointKey& key, uint64_t n, uint32_t first, uint32_t count,
              double* out) const override;
  double offset(uint32_t stream, uint32_t patch) const override;
  /// Sobol' dimension `dim` (< kRayDimensions) of point `index`, unscrambled,
  /// as a 32-bit fraction (for the tests of the net properties).
  static uint32_t sobol(uint32_t dim, uint32_t index);
  /// Owen scrambling of a 32-bit fraction by a 32-bit scramble (bijective;
  /// digit k of the result depends on digits 1..k of x only).
  static uint32_t owenScramble(uint32_t x, uint32_t scramble);

 private:
  /// The scramble of each coordinate for the sequence of `key` (its stream,
  /// patch and the high word of its index).
  std::array<uint32_t, kRayDimensions> scrambles(const PointKey& key) const;

  uint64_t seed_;
  PhiloxPoints offsets_;
};

std::unique_ptr<PointSet> makeSobolPoints(uint64_t seed);

/// Values are stable (SolverOptions::points).
enum class PointSetKind : uint8_t { PseudoRandom = 0, Sobol = 1 };

struct PointSetSpec {
  PointSetKind id;
  const char* name;
  std::unique_ptr<PointSet> (*make)(uint64_t seed);
  const char* doc;
};

/// The point-set table, in the order of the PointSetKind values.
inline constexpr PointSetSpec kPointSets[] = {
    {PointSetKind::PseudoRandom, "PseudoRandom", &makePhiloxPoints,
     "Philox4x32-10 counter-based pseudo-random numbers"},
    {PointSetKind::Sobol, "Sobol", &makeSobolPoints,
     "Owen-scrambled Sobol' points (randomised quasi-Monte Carlo), a fresh scramble per batch, "
     "iteration and patch"},
};

static_assert(detail::rowsInOrder(kPointSets), "kPointSets rows follow the PointSetKind values");
/// The names, by PointSetKind value.
inline constexpr auto kPointSetNames = detail::tableNames(kPointSets);

/// The point set of a kind for a seed (throws std::invalid_argument for an unknown kind).
std::unique_ptr<PointSet> makePointSet(PointSetKind kind, uint64_t seed);

}  // namespace hemirad
