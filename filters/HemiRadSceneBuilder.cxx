#include "HemiRadSceneBuilder.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <sstream>

#include "hemirad/grey_body.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolygon.h"

namespace hemirad {
namespace adapter {
namespace {

// A cell array with 1 or 3 components, or nullptr when absent.
void checkTuples(vtkDataArray* a, vtkPolyData* input, const char* role) {
  if (a->GetNumberOfTuples() < input->GetNumberOfCells())
    throw InputError(std::string(role) + " cell array '" + a->GetName() + "' has " +
                     std::to_string(a->GetNumberOfTuples()) + " tuples for " +
                     std::to_string(input->GetNumberOfCells()) + " cells; it needs one per cell");
}

// A true Newell normal (sum over edges of the cross products about the
// origin): right for concave and star-shaped polygons, where the sum of corner
// cross products can point the wrong way.
glm::dvec3 newellNormal(vtkPoints* pts, vtkIdType n, const vtkIdType* ids) {
  glm::dvec3 sum(0.0);
  double p0[3];
  pts->GetPoint(ids[0], p0);
  const glm::dvec3 origin(p0[0], p0[1], p0[2]);
  for (vtkIdType i = 0; i < n; ++i) {
    double a[3], b[3];
    pts->GetPoint(ids[i], a);
    pts->GetPoint(ids[(i + 1) % n], b);
    sum += glm::cross(glm::dvec3(a[0], a[1], a[2]) - origin, glm::dvec3(b[0], b[1], b[2]) - origin);
  }
  return sum;
}

vtkDataArray* materialArray(vtkPolyData* input, const std::string& name, const char* role) {
  if (name.empty()) return nullptr;
  vtkCellData* cd = input->GetCellData();
  vtkAbstractArray* abstract = cd->GetAbstractArray(name.c_str());
  if (!abstract) return nullptr;
  vtkDataArray* a = vtkDataArray::SafeDownCast(abstract);
  if (!a)
    throw InputError(std::string(role) + " cell array '" + name +
                     "' is not numeric; it must hold 1 (grey) or 3 (RGB) numbers per cell");
  if (a->GetNumberOfComponents() != 1 && a->GetNumberOfComponents() != 3)
    throw InputError(std::string(role) + " cell array '" + name + "' has " +
                     std::to_string(a->GetNumberOfComponents()) +
                     " components; 1 (grey) or 3 (RGB) are accepted");
  checkTuples(a, input, role);
  return a;
}

// A grey-body cell array (Temperature, Emissivity): 1 component, or nullptr.
vtkDataArray* greyArray(vtkPolyData* input, const std::string& name, const char* role) {
  vtkDataArray* a = materialArray(input, name, role);
  if (a && a->GetNumberOfComponents() != 1)
    throw InputError(std::string(role) + " cell array '" + name + "' has " +
                     std::to_string(a->GetNumberOfComponents()) +
                     " components; a grey body takes 1 number per cell");
  return a;
}

glm::dvec3 rgb(vtkDataArray* a, vtkIdType cell, double fallback) {
  if (!a) return glm::dvec3(fallback);
  if (a->GetNumberOfComponents() == 1) return glm::dvec3(a->GetComponent(cell, 0));
  return {a->GetComponent(cell, 0), a->GetComponent(cell, 1), a->GetComponent(cell, 2)};
}

// Every point id of a cell must exist before anything reads the points (a
// quad's triangulation does): an id past the end would read out of bounds, and
// one of 2^32 or more would wrap around when narrowed to the engine's ids.
void checkPointIds(vtkIdType cell, vtkIdType n, const vtkIdType* ids, vtkIdType nPoints) {
  for (vtkIdType k = 0; k < n; ++k)
    if (ids[k] < 0 || ids[k] >= nPoints)
      throw InputError("cell " + std::to_string(cell) + " refers to point " +
                       std::to_string(ids[k]) + " but the input has " + std::to_string(nPoints) +
                       " points; point ids must be in [0, " + std::to_string(nPoints) + ")");
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

/// The materials of a scene: emission and reflectance arrays, or grey-body
/// temperatures and emissivities (never both kinds).
struct Materials {
  vtkDataArray* reflectance = nullptr;
  vtkDataArray* emission = nullptr;
  vtkDataArray* temperature = nullptr;
  vtkDataArray* emissivity = nullptr;
  const MaterialArrays& names;

  Materials(vtkPolyData* input, const MaterialArrays& n) : names(n) {
    reflectance = materialArray(input, n.reflectance, "Reflectance");
    emission = materialArray(input, n.emission, "Emission");
    temperature = greyArray(input, n.temperature, "Temperature");
    emissivity = greyArray(input, n.emissivity, "Emissivity");
    if (emissivity && !temperature)
      throw InputError("Emissivity cell array '" + n.emissivity +
                       "' without a temperature array ('" + n.temperature +
                       "'): a grey body takes a Temperature (K) per cell");
    if (temperature && (reflectance || emission)) {
      const std::string other = emission ? "Emission array '" + n.emission + "'"
                                         : "Reflectance array '" + n.reflectance + "'";
      throw InputError("cell 0 has both a Temperature array ('" + n.temperature + "') and an " +
                       other +
                       ": a cell takes either Temperature and Emissivity (grey body) or Emission "
                       "and Reflectance; remove one kind, or clear its array name");
    }
  }
  bool greyBody() const { return temperature != nullptr; }
  /// The cell's emission and reflectance (checked for a grey body).
  void of(vtkIdType cell, glm::dvec3& e, glm::dvec3& rho) const {
    if (!temperature) {
      rho = rgb(reflectance, cell, names.defaultReflectance);
      e = rgb(emission, cell, 0.0);
      return;
    }
    const double t = temperature->GetComponent(cell, 0);
    const double eps = emissivity ? emissivity->GetComponent(cell, 0) : 1.0;
    std::string why = temperatureError(t);
    if (!why.empty())
      throw InputError("cell " + std::to_string(cell) + ": Temperature array '" +
                       names.temperature + "' is " + formatNumber(t) + "; it " + why);
    why = emissivityError(eps);
    if (!why.empty())
      throw InputError("cell " + std::to_string(cell) + ": Emissivity array '" + names.emissivity +
                       "' is " + formatNumber(eps) + "; it " + why);
    e = glm::dvec3(greyBodyEmission(t, eps));
    rho = glm::dvec3(greyBodyReflectance(eps));
  }
};

glm::dvec3 point(vtkPoints* pts, vtkIdType id) {
  double p[3];
  pts->GetPoint(id, p);
  return {p[0], p[1], p[2]};
}

class Triangulator {
 public:
  Triangulator(vtkPoints* pts, SceneDescription& d) : pts_(pts), d_(d) {}

  // Adds the triangles of polygon `ids` to patch `patch`, all oriented like
  // the polygon's Newell normal (ear cutting does not promise an orientation).
  void polygon(vtkIdType n, const vtkIdType* ids, uint32_t patch) {
    if (n < 3) return;
    if (n == 3) return add(ids[0], ids[1], ids[2], patch);
    const glm::dvec3 nrm = newellNormal(pts_, n, ids);
    if (n == 4) {
      // Split along the diagonal whose two triangles agree with the normal
      // (the only valid one for a concave quad), the shorter one otherwise.
      const glm::dvec3 p0 = point(pts_, ids[0]), p1 = point(pts_, ids[1]), p2 = point(pts_, ids[2]),
                       p3 = point(pts_, ids[3]);
      auto agrees = [&](glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
        return glm::dot(glm::cross(b - a, c - a), nrm) > 0.0;
      };
      const bool d02 = agrees(p0, p1, p2) && agrees(p0, p2, p3);
      const bool d13 = agrees(p1, p2, p3) && agrees(p1, p3, p0);
      const bool use02 = d02 && (!d13 || glm::length(p2 - p0) <= glm::length(p3 - p1));
      if (use02 || !d13) {
        add(ids[0], ids[1], ids[2], patch);
        add(ids[0], ids[2], ids[3], patch);
      } else {
        add(ids[1], ids[2], ids[3], patch);
        add(ids[1], ids[3], ids[0], patch);
      }
      return;
    }
    poly_->Initialize(static_cast<int>(n), ids, pts_);
    tris_->Reset();
    if (!poly_->Triangulate(tris_)) {
      // Ear cutting failed (self-intersecting or degenerate): fall back to a fan.
      for (vtkIdType k = 1; k + 1 < n; ++k) addOriented(ids[0], ids[k], ids[k + 1], nrm, patch);
      return;
    }
    for (vtkIdType t = 0; t + 2 < tris_->GetNumberOfIds(); t += 3)
      addOriented(ids[tris_->GetId(t)], ids[tris_->GetId(t + 1)], ids[tris_->GetId(t + 2)], nrm,
                  patch);
  }

  void strip(vtkIdType n, const vtkIdType* ids, uint32_t patch) {
    for (vtkIdType k = 0; k + 2 < n; ++k) {
      if (k % 2 == 0)
        add(ids[k], ids[k + 1], ids[k + 2], patch);
      else
        add(ids[k + 1], ids[k], ids[k + 2], patch);
    }
  }

 private:
  void add(vtkIdType a, vtkIdType b, vtkIdType c, uint32_t patch) {
    d_.triangles.push_back(
        {static_cast<uint32_t>(a), static_cast<uint32_t>(b), static_cast<uint32_t>(c)});
    d_.trianglePatch.push_back(patch);
  }
  void addOriented(vtkIdType a, vtkIdType b, vtkIdType c, const glm::dvec3& nrm, uint32_t patch) {
    const glm::dvec3 pa = point(pts_, a), pb = point(pts_, b), pc = point(pts_, c);
    if (glm::dot(glm::cross(pb - pa, pc - pa), nrm) < 0.0) std::swap(b, c);
    add(a, b, c, patch);
  }

  vtkPoints* pts_;
  SceneDescription& d_;
  vtkNew<vtkPolygon> poly_;
  vtkNew<vtkIdList> tris_;
};

// The SurfaceId cell array (numeric, 1 component), or nullptr when absent.
vtkDataArray* surfaceArray(vtkPolyData* input, const std::string& name) {
  if (name.empty()) return nullptr;
  vtkAbstractArray* s = input->GetCellData()->GetAbstractArray(name.c_str());
  if (!s) return nullptr;
  vtkDataArray* surface = vtkDataArray::SafeDownCast(s);
  if (!surface || surface->GetNumberOfComponents() != 1)
    throw InputError("SurfaceId cell array '" + name +
                     "' must be numeric with 1 component (an integer per cell)");
  checkTuples(surface, input, "SurfaceId");
  return surface;
}

}  // namespace

BuiltScene buildScene(vtkPolyData* input, const MaterialArrays& names) {
  BuiltScene out;
  SceneDescription& d = out.description;
  vtkPoints* pts = input->GetPoints();
  const vtkIdType nPoints = pts ? pts->GetNumberOfPoints() : 0;
  if (nPoints >= static_cast<vtkIdType>(kNoPatch))
    throw InputError("the input has " + std::to_string(nPoints) + " points; at most 2^32-1 fit");
  d.points.resize(nPoints);
  for (vtkIdType i = 0; i < nPoints; ++i) d.points[i] = point(pts, i);

  const Materials materials(input, names);
  vtkDataArray* surface = surfaceArray(input, names.surfaceId);
  out.hasSurfaceIds = surface != nullptr;
  out.greyBody = materials.greyBody();
  if (materials.reflectance) d.reflectanceName = "Reflectance array '" + names.reflectance + "'";
  if (materials.emission) d.emissionName = "Emission array '" + names.emission + "'";
  if (out.greyBody) {
    d.emissionName = "Emission (from Temperature array '" + names.temperature + "')";
    d.reflectanceName = "Reflectance (1 - Emissivity)";
  }

  const vtkIdType nVerts = input->GetNumberOfVerts(), nLines = input->GetNumberOfLines();
  out.droppedCells = nVerts + nLines;
  out.vertexCells = nVerts;
  out.lineCells = nLines;
  Triangulator tri(pts, d);
  auto addPatch = [&](vtkIdType cell) {
    const uint32_t patch = static_cast<uint32_t>(out.patchCell.size());
    out.patchCell.push_back(cell);
    glm::dvec3 e, rho;
    materials.of(cell, e, rho);
    d.reflectance.push_back(rho);
    d.emission.push_back(e);
    d.patchLabel.push_back(cell);
    if (surface) {
      const double s = surface->GetComponent(cell, 0);
      if (!std::isfinite(s) || s != std::floor(s) || std::abs(s) > 9.0e18)
        throw InputError("cell " + std::to_string(cell) + ": SurfaceId array '" + names.surfaceId +
                         "' is " + formatNumber(s) +
                         "; it must be an integer of at most 9e18 in magnitude");
      d.surfaceId.push_back(static_cast<int64_t>(s));
    }
    return patch;
  };
  vtkIdType cell = nVerts + nLines;
  vtkIdType n;
  const vtkIdType* ids;
  auto polys = ::vtk::TakeSmartPointer(input->GetPolys()->NewIterator());
  for (polys->GoToFirstCell(); !polys->IsDoneWithTraversal(); polys->GoToNextCell(), ++cell) {
    polys->GetCurrentCell(n, ids);
    checkPointIds(cell, n, ids, nPoints);
    tri.polygon(n, ids, addPatch(cell));
  }
  auto strips = ::vtk::TakeSmartPointer(input->GetStrips()->NewIterator());
  for (strips->GoToFirstCell(); !strips->IsDoneWithTraversal(); strips->GoToNextCell(), ++cell) {
    strips->GetCurrentCell(n, ids);
    checkPointIds(cell, n, ids, nPoints);
    tri.strip(n, ids, addPatch(cell));
  }
  if (!surface) d.surfaceId.clear();
  return out;
}

std::string ignoredCellsMessage(vtkIdType vertexCells, vtkIdType lineCells) {
  auto count = [](vtkIdType n, const char* kind) {
    return std::to_string(n) + " " + kind + (n == 1 ? " cell" : " cells");
  };
  std::string what;
  if (vertexCells > 0) what = count(vertexCells, "vertex");
  if (lineCells > 0) what += (what.empty() ? "" : " and ") + count(lineCells, "line");
  if (what.empty()) return what;
  return "Ignored " + what +
         ": only polygons and triangle strips take part in radiosity; the output has no such "
         "cells";
}

}  // namespace adapter
}  // namespace hemirad
