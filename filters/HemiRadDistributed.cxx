#include "HemiRadDistributed.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <glm/geometric.hpp>
#include <numeric>
#include <stdexcept>

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkMultiProcessController.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

namespace hemirad {
namespace adapter {
namespace {

constexpr int kKeyWords = 14;  // count, vertex mean 3, Newell normal 3, rho 3, E 3, SurfaceId
constexpr int kPatchDoubles = kKeyWords + 6;  // + reflectance 3, emission 3
constexpr int kPatchInts = 4;                 // surface id, label, global id, has global id
constexpr int kHeader = 6;  // points, triangles, patches, surfaces?, reflectance?, emission?

int processCount(vtkMultiProcessController* c) { return c ? c->GetNumberOfProcesses() : 1; }

// A total order on doubles (NaN included) that sorts like the numbers.
uint64_t orderedBits(double x) {
  uint64_t u;
  std::memcpy(&u, &x, sizeof u);
  return (u >> 63) ? ~u : (u | (uint64_t{1} << 63));
}

int compareKeys(const double* a, const double* b) {
  for (int k = 0; k < kKeyWords; ++k) {
    const uint64_t x = orderedBits(a[k]), y = orderedBits(b[k]);
    if (x != y) return x < y ? -1 : 1;
  }
  return 0;
}

// The cell's key (see the header): it depends only on the cell's own point
// coordinates, in its own order, and its materials.
void cellKey(vtkPolyData* input, vtkIdType cell, const glm::dvec3& rho, const glm::dvec3& e,
             int64_t surface, double* key) {
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  input->GetCellPoints(cell, n, ids);
  const bool strip = input->GetCellType(cell) == VTK_TRIANGLE_STRIP;
  std::vector<glm::dvec3> p(static_cast<size_t>(n));
  for (vtkIdType k = 0; k < n; ++k) {
    double x[3];
    input->GetPoint(ids[k], x);
    p[k] = {x[0], x[1], x[2]};
  }
  size_t start = 0;  // a polygon's first vertex is arbitrary: start at the smallest
  if (!strip)
    for (size_t k = 1; k < p.size(); ++k)
      if (std::tie(p[k].x, p[k].y, p[k].z) < std::tie(p[start].x, p[start].y, p[start].z))
        start = k;
  glm::dvec3 mean(0.0), normal(0.0);
  for (size_t k = 0; k < p.size(); ++k) {
    const glm::dvec3& a = p[(start + k) % p.size()];
    const glm::dvec3& b = p[(start + k + 1) % p.size()];
    mean += a;
    normal += glm::cross(a - p[start], b - p[start]);
  }
  if (!p.empty()) mean /= static_cast<double>(p.size());
  const double v[kKeyWords] = {strip ? -static_cast<double>(n) : static_cast<double>(n),
                               mean.x,
                               mean.y,
                               mean.z,
                               normal.x,
                               normal.y,
                               normal.z,
                               rho.x,
                               rho.y,
                               rho.z,
                               e.x,
                               e.y,
                               e.z,
                               static_cast<double>(surface)};
  std::copy(v, v + kKeyWords, key);
}

vtkDataArray* globalIds(vtkPolyData* input) {
  vtkDataArray* ids = input->GetCellData()->GetGlobalIds();
  if (!ids)
    ids = vtkDataArray::SafeDownCast(input->GetCellData()->GetAbstractArray("GlobalCellIds"));
  return ids && ids->GetNumberOfComponents() == 1 &&
                 ids->GetNumberOfTuples() >= input->GetNumberOfCells()
             ? ids
             : nullptr;
}

// All processes' vectors, concatenated in rank order; `lengths` gets each one's size.
template <class T>
std::vector<T> allGatherV(vtkMultiProcessController* c, const std::vector<T>& mine,
                          std::vector<vtkIdType>& lengths) {
  const int procs = processCount(c);
  lengths.assign(procs, static_cast<vtkIdType>(mine.size()));
  if (procs == 1) return mine;
  vtkIdType size = static_cast<vtkIdType>(mine.size());
  c->AllGather(&size, lengths.data(), 1);
  std::vector<vtkIdType> offsets(procs, 0);
  for (int r = 1; r < procs; ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
  std::vector<T> all(static_cast<size_t>(offsets.back() + lengths.back()));
  c->AllGatherV(mine.data(), all.data(), size, lengths.data(), offsets.data());
  return all;
}

// This process's piece as the message every process receives: its points,
// the triangles of its own (non-ghost) patches and those patches (key,
// materials, surface id, label, global id).
struct Piece {
  std::vector<char> ghost;        // per local patch: a copy of another process's cell
  std::vector<double> keys;       // per local patch, kKeyWords each (ghosts too)
  std::vector<uint32_t> sent;     // per local patch: its index among the sent ones
  std::vector<vtkIdType> header;  // kHeader words
  std::vector<double> dbl;
  std::vector<vtkIdType> ints;
};

Piece packPiece(vtkMultiProcessController* controller, vtkPolyData* input, const BuiltScene& local,
                const PieceArrays& arrays) {
  const SceneDescription& d = local.description;
  const size_t nLocal = local.patchCell.size();
  Piece piece;
  vtkUnsignedCharArray* ghostArray =
      processCount(controller) > 1 ? input->GetCellGhostArray() : nullptr;
  piece.ghost.assign(nLocal, 0);
  if (ghostArray)
    for (size_t j = 0; j < nLocal; ++j)
      piece.ghost[j] =
          (ghostArray->GetValue(local.patchCell[j]) & vtkDataSetAttributes::DUPLICATECELL) != 0;
  vtkDataArray* ids = globalIds(input);
  piece.keys.resize(nLocal * kKeyWords);
  piece.sent.assign(nLocal, kNoPatch);
  std::vector<double>& dbl = piece.dbl;
  std::vector<vtkIdType>& ints = piece.ints;
  dbl.reserve(3 * d.points.size());
  for (const auto& p : d.points) dbl.insert(dbl.end(), {p.x, p.y, p.z});
  uint32_t nSent = 0;
  for (size_t j = 0; j < nLocal; ++j) {
    const int64_t surface = local.hasSurfaceIds ? d.surfaceId[j] : 0;
    cellKey(input, local.patchCell[j], d.reflectance[j], d.emission[j], surface,
            &piece.keys[j * kKeyWords]);
    if (!piece.ghost[j]) piece.sent[j] = nSent++;
  }
  vtkIdType nTriangles = 0;
  for (size_t t = 0; t < d.triangles.size(); ++t) {
    const uint32_t j = d.trianglePatch[t];
    if (piece.ghost[j]) continue;
    ints.insert(
        ints.end(),
        {static_cast<vtkIdType>(d.triangles[t][0]), static_cast<vtkIdType>(d.triangles[t][1]),
         static_cast<vtkIdType>(d.triangles[t][2]), static_cast<vtkIdType>(piece.sent[j])});
    ++nTriangles;
  }
  for (size_t j = 0; j < nLocal; ++j) {
    if (piece.ghost[j]) continue;
    const auto key = piece.keys.begin() + j * kKeyWords;
    dbl.insert(dbl.end(), key, key + kKeyWords);
    dbl.insert(dbl.end(), {d.reflectance[j].x, d.reflectance[j].y, d.reflectance[j].z,
                           d.emission[j].x, d.emission[j].y, d.emission[j].z});
    const vtkIdType cell = local.patchCell[j];
    ints.insert(ints.end(),
                {static_cast<vtkIdType>(local.hasSurfaceIds ? d.surfaceId[j] : 0), cell,
                 ids ? static_cast<vtkIdType>(ids->GetComponent(cell, 0)) : 0, ids ? 1 : 0});
  }
  piece.header = {static_cast<vtkIdType>(d.points.size()),
                  nTriangles,
                  nSent,
                  local.hasSurfaceIds ? 1 : 0,
                  arrays.reflectance ? 1 : 0,
                  arrays.emission ? 1 : 0};
  return piece;
}

// Every process's message, in rank order.
struct Messages {
  std::vector<vtkIdType> heads;  // kHeader words per process
  std::vector<double> dbl;
  std::vector<vtkIdType> ints;
};

// The optional arrays must agree between the pieces that have patches;
// returns whether they carry surface ids.
bool checkPieceArrays(const std::vector<vtkIdType>& heads, int procs) {
  const char* names[3] = {"SurfaceId", "Reflectance", "Emission"};
  int first = -1;
  for (int r = 0; r < procs; ++r)
    if (heads[r * kHeader + 2] > 0) {
      if (first < 0) first = r;
      for (int a = 0; a < 3; ++a)
        if (heads[r * kHeader + 3 + a] != heads[first * kHeader + 3 + a]) {
          const int with = heads[r * kHeader + 3 + a] ? r : first;
          const int without = with == r ? first : r;
          throw InputError(std::string("the ") + names[a] +
                           " cell array is on the piece of process " + std::to_string(with) +
                           " but not on that of process " + std::to_string(without) +
                           "; every piece with cells must have the same material arrays");
        }
    }
  return first >= 0 && heads[first * kHeader + 3];
}

// One gathered patch (in rank order) and what orders it.
struct Gathered {
  const double* key;
  vtkIdType globalId;
  bool hasId;
  int rank;
  uint32_t position;
  glm::dvec3 rho, emission;
  int64_t surfaceId, label;
};

// Every process's patches, in rank order, with their triangles (points go
// straight into `g`; trianglePatch indexes `patches`).
struct Unpacked {
  std::vector<Gathered> patches;
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<uint32_t> trianglePatch;
};

Unpacked unpack(const Messages& m, int procs, SceneDescription& g) {
  Unpacked u;
  size_t dOff = 0, iOff = 0;
  for (int r = 0; r < procs; ++r) {
    const vtkIdType* h = &m.heads[r * kHeader];
    const uint32_t pointBase = static_cast<uint32_t>(g.points.size());
    const uint32_t patchBase = static_cast<uint32_t>(u.patches.size());
    for (vtkIdType k = 0; k < h[0]; ++k, dOff += 3)
      g.points.push_back({m.dbl[dOff], m.dbl[dOff + 1], m.dbl[dOff + 2]});
    for (vtkIdType t = 0; t < h[1]; ++t, iOff += 4) {
      u.triangles.push_back({pointBase + static_cast<uint32_t>(m.ints[iOff]),
                             pointBase + static_cast<uint32_t>(m.ints[iOff + 1]),
                             pointBase + static_cast<uint32_t>(m.ints[iOff + 2])});
      u.trianglePatch.push_back(patchBase + static_cast<uint32_t>(m.ints[iOff + 3]));
    }
    for (vtkIdType j = 0; j < h[2]; ++j, dOff += kPatchDoubles, iOff += kPatchInts) {
      const double* p = &m.dbl[dOff];
      const vtkIdType* q = &m.ints[iOff];
      // Messages and glyph ids name a cell by its global id in a parallel run
      // (when there is one), by its input cell id otherwise.
      const int64_t label = procs > 1 && q[3] ? q[2] : q[1];
      u.patches.push_back({p, q[2], q[3] != 0, r, static_cast<uint32_t>(j),
                           glm::dvec3(p[kKeyWords], p[kKeyWords + 1], p[kKeyWords + 2]),
                           glm::dvec3(p[kKeyWords + 3], p[kKeyWords + 4], p[kKeyWords + 5]), q[0],
                           label});
    }
  }
  return u;
}

// Canonical order: key, then global id, then process and position.
std::vector<uint32_t> canonicalOrder(const std::vector<Gathered>& patches) {
  std::vector<uint32_t> order(patches.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const Gathered &x = patches[a], &y = patches[b];
    const int c = compareKeys(x.key, y.key);
    if (c != 0) return c < 0;
    if (x.hasId && y.hasId && x.globalId != y.globalId) return x.globalId < y.globalId;
    return std::tie(x.rank, x.position) < std::tie(y.rank, y.position);
  });
  return order;
}

// The patches and their triangles into `out` in canonical order; returns
// the canonical index of every patch of `u` and fills the sorted keys.
std::vector<uint32_t> arrange(const Unpacked& u, const std::vector<uint32_t>& order, bool surfaces,
                              int me, GatheredScene& out, std::vector<double>& sortedKeys) {
  const size_t n = order.size();
  SceneDescription& g = out.scene.description;
  std::vector<uint32_t> canonical(n);
  for (uint32_t i = 0; i < n; ++i) canonical[order[i]] = i;
  out.owned.assign(n, 0);
  sortedKeys.assign(n * kKeyWords, 0.0);
  for (uint32_t i = 0; i < n; ++i) {
    const Gathered& p = u.patches[order[i]];
    g.reflectance.push_back(p.rho);
    g.emission.push_back(p.emission);
    if (surfaces) g.surfaceId.push_back(p.surfaceId);
    g.patchLabel.push_back(p.label);
    out.scene.patchCell.push_back(static_cast<vtkIdType>(p.label));
    out.owned[i] = p.rank == me ? 1 : 0;
    std::copy(p.key, p.key + kKeyWords, &sortedKeys[i * kKeyWords]);
  }
  // Triangles by canonical patch; a patch's triangles keep their order.
  std::vector<uint32_t> tri(u.triangles.size());
  std::iota(tri.begin(), tri.end(), 0u);
  std::stable_sort(tri.begin(), tri.end(), [&](uint32_t a, uint32_t b) {
    return canonical[u.trianglePatch[a]] < canonical[u.trianglePatch[b]];
  });
  for (uint32_t t : tri) {
    g.triangles.push_back(u.triangles[t]);
    g.trianglePatch.push_back(canonical[u.trianglePatch[t]]);
  }
  return canonical;
}

// This process's output cells: its own patches, and ghosts found by key.
void mapOutputCells(const Piece& piece, const std::vector<vtkIdType>& heads, int me,
                    const std::vector<uint32_t>& canonical, const std::vector<double>& sortedKeys,
                    GatheredScene& out) {
  const size_t nLocal = piece.ghost.size();
  const uint32_t n = static_cast<uint32_t>(canonical.size());
  uint32_t myBase = 0;
  for (int r = 0; r < me; ++r) myBase += static_cast<uint32_t>(heads[r * kHeader + 2]);
  out.outputPatch.assign(nLocal, kNoPatch);
  for (size_t j = 0; j < nLocal; ++j) {
    if (!piece.ghost[j]) {
      out.outputPatch[j] = canonical[myBase + piece.sent[j]];
      continue;
    }
    const double* key = &piece.keys[j * kKeyWords];
    uint32_t lo = 0, hi = n;
    while (lo < hi) {
      const uint32_t mid = lo + (hi - lo) / 2;
      if (compareKeys(&sortedKeys[mid * kKeyWords], key) < 0)
        lo = mid + 1;
      else
        hi = mid;
    }
    if (lo < n && compareKeys(&sortedKeys[lo * kKeyWords], key) == 0)
      out.outputPatch[j] = lo;
    else
      ++out.unmatchedGhosts;
  }
}

}  // namespace

GatheredScene gatherScene(vtkMultiProcessController* controller, vtkPolyData* input,
                          const BuiltScene& local, const PieceArrays& arrays) {
  const int procs = processCount(controller);
  const int me = controller ? controller->GetLocalProcessId() : 0;
  const Piece piece = packPiece(controller, input, local, arrays);
  Messages all;
  std::vector<vtkIdType> lengths;
  all.heads = allGatherV(controller, piece.header, lengths);
  all.dbl = allGatherV(controller, piece.dbl, lengths);
  all.ints = allGatherV(controller, piece.ints, lengths);
  const bool surfaces = checkPieceArrays(all.heads, procs);

  GatheredScene out;
  SceneDescription& g = out.scene.description;
  g.reflectanceName = local.description.reflectanceName;
  g.emissionName = local.description.emissionName;
  const Unpacked u = unpack(all, procs, g);
  std::vector<double> sortedKeys;
  const std::vector<uint32_t> canonical =
      arrange(u, canonicalOrder(u.patches), surfaces, me, out, sortedKeys);
  out.scene.hasSurfaceIds = surfaces;
  out.scene.droppedCells = local.droppedCells;
  mapOutputCells(piece, all.heads, me, canonical, sortedKeys, out);
  return out;
}

std::function<void(double*, size_t)> sumOverProcesses(vtkMultiProcessController* controller) {
  return [controller](double* values, size_t count) {
    const int procs = controller->GetNumberOfProcesses();
    const bool root = controller->GetLocalProcessId() == 0;
    std::vector<double> all(root ? count * procs : 0);
    if (!controller->Gather(values, root ? all.data() : nullptr, static_cast<vtkIdType>(count), 0))
      throw std::runtime_error("gathering the per-iteration sums over processes failed");
    if (root)
      for (size_t k = 0; k < count; ++k) {
        double s = all[k];
        for (int r = 1; r < procs; ++r) s += all[r * count + k];
        values[k] = s;
      }
    if (!controller->Broadcast(values, static_cast<vtkIdType>(count), 0))
      throw std::runtime_error("broadcasting the per-iteration sums over processes failed");
  };
}

std::function<std::vector<double>(const std::vector<double>&)> concatenateOverProcesses(
    vtkMultiProcessController* controller) {
  return [controller](const std::vector<double>& values) {
    std::vector<vtkIdType> lengths;
    return allGatherV(controller, values, lengths);
  };
}

std::string firstError(vtkMultiProcessController* controller, const std::string& localError) {
  if (processCount(controller) == 1) return localError;
  std::vector<char> mine(localError.begin(), localError.end());
  std::vector<vtkIdType> lengths;
  const std::vector<char> all = allGatherV(controller, mine, lengths);
  size_t offset = 0;
  for (size_t r = 0; r < lengths.size(); offset += lengths[r], ++r)
    if (lengths[r] > 0)
      return "process " + std::to_string(r) + ": " +
             std::string(all.begin() + offset, all.begin() + offset + lengths[r]);
  return {};
}

}  // namespace adapter
}  // namespace hemirad
