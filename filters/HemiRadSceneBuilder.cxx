#include "HemiRadSceneBuilder.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <sstream>

#include "HemiRadPolygon.h"
#include "hemirad/grey_body.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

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
  /// The arrays' names in the scene's messages.
  void nameArrays(SceneDescription& d) const {
    if (reflectance) d.reflectanceName = "Reflectance array '" + names.reflectance + "'";
    if (emission) d.emissionName = "Emission array '" + names.emission + "'";
    if (greyBody()) {
      d.emissionName = "Emission (from Temperature array '" + names.temperature + "')";
      d.reflectanceName = "Reflectance (1 - Emissivity)";
    }
  }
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

  // Adds the triangles of polygon `ids` (cell `cell`) to patch `patch`, all
  // turning like the polygon's Newell normal (HemiRadPolygon.h).
  void polygon(vtkIdType cell, vtkIdType n, const vtkIdType* ids, uint32_t patch) {
    if (n < 3) return;
    if (n == 3) return add(ids[0], ids[1], ids[2], patch);
    if (n > static_cast<vtkIdType>(UINT32_MAX))
      throw InputError("cell " + std::to_string(cell) + " has " + std::to_string(n) +
                       " points; a polygon takes at most 2^32-1");
    corners_.resize(static_cast<size_t>(n));
    for (vtkIdType k = 0; k < n; ++k) corners_[k] = point(pts_, ids[k]);
    for (const auto& t : polygons_.triangulate(corners_.data(), static_cast<uint32_t>(n), cell))
      add(ids[t[0]], ids[t[1]], ids[t[2]], patch);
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

  vtkPoints* pts_;
  SceneDescription& d_;
  PolygonTriangulator polygons_;
  std::vector<glm::dvec3> corners_;
};

// The cell arrays' names, for a message: "(its cell arrays: 'A', 'B')".
std::string cellArrayList(vtkPolyData* input) {
  vtkCellData* cd = input->GetCellData();
  const int n = cd->GetNumberOfArrays();
  if (n == 0) return "(it has no cell arrays)";
  std::string list = "(its cell arrays: ";
  for (int i = 0; i < n && i < 20; ++i) {
    const char* name = cd->GetArrayName(i);
    list += (i ? ", '" : "'") + std::string(name ? name : "") + "'";
  }
  return list + (n > 20 ? ", and " + std::to_string(n - 20) + " more)" : ")");
}

// A material array that is not a cell array. A name of the user's own is an
// error (a misspelt name would be ignored without a word); the table's
// default name may be absent (the materials' "when absent"), but a point
// array of that name is worth a warning: it is not used. `absent` says what
// happens without it.
void checkArrayName(vtkPolyData* input, const std::string& name, Setting setting,
                    const std::string& absent, std::vector<std::string>& warnings) {
  if (name.empty() || input->GetNumberOfCells() == 0 ||
      input->GetCellData()->GetAbstractArray(name.c_str()))
    return;
  const bool onPoints = input->GetPointData()->GetAbstractArray(name.c_str()) != nullptr;
  const SettingSpec& spec = settingSpec(setting);
  const std::string convert = "convert it with Point Data to Cell Data (vtkPointDataToCellData)";
  if (name == spec.defaultText) {
    if (onPoints && !absent.empty())
      warnings.push_back("'" + name + "' is a point array, not a cell array, so it is not used (" +
                         absent + "); " + convert + " to use it");
    return;
  }
  throw InputError(std::string(spec.name) + " is '" + name +
                   "' but the input has no cell array of that name " + cellArrayList(input) +
                   (onPoints ? "; '" + name + "' is a point array: " + convert
                             : "; correct the name, or clear it to use no array"));
}

// checkArrayName for every material array; grey-body mode (a Temperature
// cell array) decides which absences matter.
std::vector<std::string> checkArrayNames(vtkPolyData* input, const MaterialArrays& n) {
  std::vector<std::string> warnings;
  const bool grey =
      !n.temperature.empty() && input->GetCellData()->GetAbstractArray(n.temperature.c_str());
  checkArrayName(
      input, n.reflectance, Setting::ReflectanceArrayName,
      grey ? "" : "every patch reflects DefaultReflectance, " + formatNumber(n.defaultReflectance),
      warnings);
  checkArrayName(input, n.emission, Setting::EmissionArrayName, grey ? "" : "no patch emits",
                 warnings);
  checkArrayName(input, n.temperature, Setting::TemperatureArrayName,
                 "the materials are not a grey body", warnings);
  checkArrayName(input, n.emissivity, Setting::EmissivityArrayName,
                 grey ? "every patch is black, Emissivity 1" : "", warnings);
  checkArrayName(input, n.surfaceId, Setting::SurfaceIdArrayName,
                 "the surfaces are derived from the mesh", warnings);
  return warnings;
}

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

// float32 resolves a coordinate of magnitude m only to the spacing of floats
// there (2^-24 m to 2^-23 m), so a mesh far from the origin was rounded when
// it was stored: by up to half that spacing. Worth a warning when this
// passes 1e-3 of the median triangle edge (cell areas off by some 0.1% and
// more, while a solve's noise is about 1%): a float32 mesh at the origin
// reaches it only when its median edge is under 1/17,000 of its largest
// coordinate (some 1e9 triangles); one in UTM coordinates (northings of
// millions of metres: rounded by 0.25 m) whenever its cells are under 250 m.
constexpr double kFloatRoundingPerEdge = 1e-3;

// The median edge of at most 65536 evenly spread triangles, zero-length
// edges included (rounding may have collapsed them).
double medianEdge(const SceneDescription& d) {
  std::vector<double> edges;
  const size_t stride = std::max<size_t>(1, d.triangles.size() / 65536);
  for (size_t t = 0; t < d.triangles.size(); t += stride)
    for (int k = 0; k < 3; ++k) {
      const auto& tri = d.triangles[t];
      const double e = glm::length(d.points[tri[(k + 1) % 3]] - d.points[tri[k]]);
      if (std::isfinite(e)) edges.push_back(e);
    }
  if (edges.empty()) return NAN;
  std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
  return edges[edges.size() / 2];
}

std::string floatPrecisionWarning(const SceneDescription& d) {
  double far = 0.0;  // the largest |coordinate| of a point of a triangle
  for (const auto& t : d.triangles)
    for (const uint32_t v : t)
      for (int k = 0; k < 3; ++k)
        if (std::isfinite(d.points[v][k])) far = std::max(far, std::abs(d.points[v][k]));
  const double median = medianEdge(d);
  if (!(far > 0.0) || far > 3e38 || std::isnan(median)) return {};
  const float f = static_cast<float>(far);
  const double spacing = static_cast<double>(std::nextafter(f, INFINITY)) - f;
  if (!(spacing / 2 > kFloatRoundingPerEdge * median)) return {};
  const std::string share = median > 0.0 ? formatNumber(100.0 * spacing / 2 / median) +
                                               "% of the median edge " + formatNumber(median)
                                         : "and the median edge is 0 (the cells collapsed)";
  return "The points are single precision (float32) and reach " + formatNumber(far) +
         " from the origin, where float32 resolves only " + formatNumber(spacing) +
         ": coordinates were rounded by up to " + formatNumber(spacing / 2) + ", " + share +
         ", which distorts areas and shapes; store the points in double "
         "precision, or translate the mesh near the origin before saving it (STL and PLY "
         "readers give float32)";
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

  out.warnings = checkArrayNames(input, names);
  const Materials materials(input, names);
  vtkDataArray* surface = surfaceArray(input, names.surfaceId);
  out.hasSurfaceIds = surface != nullptr;
  out.greyBody = materials.greyBody();
  materials.nameArrays(d);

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
    tri.polygon(cell, n, ids, addPatch(cell));
  }
  auto strips = ::vtk::TakeSmartPointer(input->GetStrips()->NewIterator());
  for (strips->GoToFirstCell(); !strips->IsDoneWithTraversal(); strips->GoToNextCell(), ++cell) {
    strips->GetCurrentCell(n, ids);
    checkPointIds(cell, n, ids, nPoints);
    tri.strip(n, ids, addPatch(cell));
  }
  if (!surface) d.surfaceId.clear();
  if (pts && pts->GetDataType() == VTK_FLOAT) {
    const std::string w = floatPrecisionWarning(d);
    if (!w.empty()) out.warnings.push_back(w);
  }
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
