#include "vtkRadiositySmoothShading.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkUnsignedCharArray.h"

vtkStandardNewMacro(vtkRadiositySmoothShading);

namespace {

using Vec = std::array<double, 3>;

/// The polygons and strips of a mesh: each cell's points, normal, area and surface.
struct Patches {
  std::vector<vtkIdType> first{0};  ///< cell c's points: ids[first[c] .. first[c + 1])
  std::vector<vtkIdType> ids;
  std::vector<char> strip;   ///< a triangle strip (else a polygon); verts and lines: no points
  std::vector<Vec> normal;   ///< unit, or 0 for a cell of no area
  std::vector<double> area;  ///< the weight of its values
  std::vector<double> surface;
};

Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

Vec minus(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }

/// Area and unit normal of cell c: the Newell normal of a polygon, the sum
/// of its triangles' (alternating) normals for a strip.
void measure(vtkPoints* points, Patches& m, vtkIdType c) {
  const vtkIdType* p = m.ids.data() + m.first[c];
  const vtkIdType n = m.first[c + 1] - m.first[c];
  auto at = [&](vtkIdType i) {
    Vec v;
    points->GetPoint(p[i], v.data());
    return v;
  };
  Vec sum{0, 0, 0};
  double area = 0.0;
  const Vec origin = at(0);  // Newell's sum about a vertex: no cancellation far from 0
  for (vtkIdType i = 0; m.strip[c] ? i + 2 < n : i < n; ++i) {
    Vec t = m.strip[c] ? cross(minus(at(i + 1), at(i)), minus(at(i + 2), at(i)))
                       : cross(minus(at(i), origin), minus(at((i + 1) % n), origin));
    const double sign = (m.strip[c] && i % 2) ? -1.0 : 1.0;
    for (int k = 0; k < 3; ++k) sum[k] += sign * t[k];
    if (m.strip[c]) area += 0.5 * std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  }
  const double len = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]);
  m.area[c] = m.strip[c] ? area : 0.5 * len;
  m.normal[c] = len > 0 ? Vec{sum[0] / len, sum[1] / len, sum[2] / len} : Vec{0, 0, 0};
}

Patches readPatches(vtkPolyData* mesh, vtkDataArray* surface) {
  Patches m;
  const vtkIdType cells = mesh->GetNumberOfCells();
  m.strip.assign(cells, 0);
  m.normal.resize(cells);
  m.area.assign(cells, 0.0);
  m.surface.assign(cells, 0.0);
  for (vtkIdType c = 0; c < cells; ++c) {
    const int type = mesh->GetCellType(c);
    const bool face = type == VTK_POLYGON || type == VTK_TRIANGLE || type == VTK_QUAD ||
                      type == VTK_TRIANGLE_STRIP;
    vtkIdType n = 0;
    const vtkIdType* pts = nullptr;
    if (face) mesh->GetCellPoints(c, n, pts);
    m.ids.insert(m.ids.end(), pts, pts + n);
    m.first.push_back(static_cast<vtkIdType>(m.ids.size()));
    m.strip[c] = type == VTK_TRIANGLE_STRIP;
    if (surface) m.surface[c] = surface->GetTuple1(c);
    if (n > 0) measure(mesh->GetPoints(), m, c);
  }
  return m;
}

/// The cells at each point: cellsAt[start[p] .. start[p + 1]), in cell order, each once.
struct Incidence {
  std::vector<vtkIdType> start, cellsAt;
};

Incidence incidence(const Patches& m, vtkIdType points) {
  Incidence inc;
  std::vector<std::vector<vtkIdType>> at(points);
  const vtkIdType cells = static_cast<vtkIdType>(m.strip.size());
  for (vtkIdType c = 0; c < cells; ++c)
    for (vtkIdType i = m.first[c]; i < m.first[c + 1]; ++i)
      if (at[m.ids[i]].empty() || at[m.ids[i]].back() != c) at[m.ids[i]].push_back(c);
  inc.start.assign(1, 0);
  for (auto& list : at) {
    inc.cellsAt.insert(inc.cellsAt.end(), list.begin(), list.end());
    inc.start.push_back(static_cast<vtkIdType>(inc.cellsAt.size()));
  }
  return inc;
}

/// The points joined to p by an edge of cell c.
std::vector<vtkIdType> neighbours(const Patches& m, vtkIdType c, vtkIdType p) {
  std::vector<vtkIdType> out;
  const vtkIdType* ids = m.ids.data() + m.first[c];
  const vtkIdType n = m.first[c + 1] - m.first[c];
  for (vtkIdType i = 0; i < n; ++i) {
    if (ids[i] != p) continue;
    if (m.strip[c]) {
      for (vtkIdType d : {-2, -1, 1, 2})
        if (i + d >= 0 && i + d < n) out.push_back(ids[i + d]);
    } else {
      out.push_back(ids[(i + n - 1) % n]);
      out.push_back(ids[(i + 1) % n]);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Whether cells a and b share their values at p: one surface, an edge at
/// p, normals at most the crease apart.
bool joined(const Patches& m, vtkIdType a, vtkIdType b, vtkIdType p, double cosCrease) {
  if (m.surface[a] != m.surface[b]) return false;
  const Vec &na = m.normal[a], &nb = m.normal[b];
  if (na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2] < cosCrease - 1e-12) return false;
  const std::vector<vtkIdType> ea = neighbours(m, a, p), eb = neighbours(m, b, p);
  std::vector<vtkIdType> shared;
  std::set_intersection(ea.begin(), ea.end(), eb.begin(), eb.end(), std::back_inserter(shared));
  return std::any_of(shared.begin(), shared.end(), [p](vtkIdType q) { return q != p; });
}

/// The group (0, 1, ...) of each cell at p, groups numbered in cell order.
std::vector<int> groupsAt(const Patches& m, const Incidence& inc, vtkIdType p, double cosCrease) {
  const vtkIdType k = inc.start[p + 1] - inc.start[p];
  const vtkIdType* cells = inc.cellsAt.data() + inc.start[p];
  std::vector<int> root(k);
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](int i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  for (vtkIdType i = 0; i < k; ++i)
    for (vtkIdType j = i + 1; j < k; ++j)
      if (find(i) != find(j) && joined(m, cells[i], cells[j], p, cosCrease))
        root[std::max(find(i), find(j))] = std::min(find(i), find(j));
  std::vector<int> group(k), number(k, -1);
  int groups = 0;
  for (vtkIdType i = 0; i < k; ++i) {
    const int r = find(i);
    if (number[r] < 0) number[r] = groups++;
    group[i] = number[r];
  }
  return group;
}

/// Output point of each (point, incident cell): the point itself for its
/// first group, appended copies for the others; `original` gets each
/// output point's input id.
std::vector<vtkIdType> splitPoints(const Patches& m, const Incidence& inc, double cosCrease,
                                   std::vector<vtkIdType>& original) {
  const vtkIdType points = static_cast<vtkIdType>(inc.start.size()) - 1;
  original.resize(points);
  std::iota(original.begin(), original.end(), 0);
  std::vector<vtkIdType> outId(inc.cellsAt.size());
  for (vtkIdType p = 0; p < points; ++p) {
    const std::vector<int> group = groupsAt(m, inc, p, cosCrease);
    std::vector<vtkIdType> idOf;
    for (size_t i = 0; i < group.size(); ++i) {
      if (group[i] == static_cast<int>(idOf.size())) {
        idOf.push_back(idOf.empty() ? p : static_cast<vtkIdType>(original.size()));
        if (idOf.size() > 1) original.push_back(p);
      }
      outId[inc.start[p] + i] = idOf[group[i]];
    }
  }
  return outId;
}

/// The cells of one kind (polys or strips) with their points renumbered.
vtkNew<vtkCellArray> renumber(const Patches& m, const Incidence& inc,
                              const std::vector<vtkIdType>& outId, bool strips) {
  vtkNew<vtkCellArray> out;
  const vtkIdType cells = static_cast<vtkIdType>(m.strip.size());
  std::vector<vtkIdType> ids;
  for (vtkIdType c = 0; c < cells; ++c) {
    if (m.first[c + 1] == m.first[c] || bool(m.strip[c]) != strips) continue;
    ids.clear();
    for (vtkIdType i = m.first[c]; i < m.first[c + 1]; ++i) {
      const vtkIdType p = m.ids[i];
      const vtkIdType* at = inc.cellsAt.data() + inc.start[p];
      const vtkIdType j = std::find(at, inc.cellsAt.data() + inc.start[p + 1], c) - at;
      ids.push_back(outId[inc.start[p] + j]);
    }
    out->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  return out;
}

/// Point array `name` like the cell array: the area-weighted mean over the
/// cells of each output point (the plain mean where they have no area).
void averageArray(vtkDataArray* cellValues, const Patches& m, const Incidence& inc,
                  const std::vector<vtkIdType>& outId, vtkIdType outPoints, vtkPointData* pd) {
  const int nc = cellValues->GetNumberOfComponents();
  std::vector<double> sum(outPoints * nc, 0.0), weight(outPoints, 0.0), plain(outPoints * nc, 0.0);
  std::vector<double> count(outPoints, 0.0), v(nc);
  for (size_t i = 0; i < inc.cellsAt.size(); ++i) {
    const vtkIdType c = inc.cellsAt[i], q = outId[i];
    cellValues->GetTuple(c, v.data());
    for (int k = 0; k < nc; ++k) {
      sum[q * nc + k] += m.area[c] * v[k];
      plain[q * nc + k] += v[k];
    }
    weight[q] += m.area[c];
    count[q] += 1.0;
  }
  vtkDataArray* out = cellValues->NewInstance();
  out->SetName(cellValues->GetName());
  out->SetNumberOfComponents(nc);
  out->SetNumberOfTuples(outPoints);
  const bool bytes = cellValues->GetDataType() == VTK_UNSIGNED_CHAR;
  for (vtkIdType q = 0; q < outPoints; ++q)
    for (int k = 0; k < nc; ++k) {
      double x = weight[q] > 0 ? sum[q * nc + k] / weight[q]
                               : (count[q] > 0 ? plain[q * nc + k] / count[q] : 0.0);
      out->SetComponent(q, k, bytes ? std::round(x) : x);
    }
  pd->AddArray(out);
  out->Delete();
}

}  // namespace

void vtkRadiositySmoothShading::Smooth(vtkPolyData* input, double creaseAngle,
                                       vtkPolyData* output) {
  output->ShallowCopy(input);
  vtkDataArray* radiosity = input->GetCellData()->GetArray("Radiosity");
  if (!radiosity || !input->GetPoints()) return;
  const Patches m = readPatches(input, input->GetCellData()->GetArray("SurfaceId"));
  const Incidence inc = incidence(m, input->GetNumberOfPoints());
  const double pi = std::acos(-1.0);
  std::vector<vtkIdType> original;
  const std::vector<vtkIdType> outId =
      splitPoints(m, inc, std::cos(std::clamp(creaseAngle, 0.0, 180.0) * pi / 180.0), original);
  const vtkIdType n = static_cast<vtkIdType>(original.size());
  vtkNew<vtkPoints> points;
  points->SetDataType(input->GetPoints()->GetDataType());
  points->SetNumberOfPoints(n);
  vtkNew<vtkIdTypeArray> ids;
  ids->SetName("OriginalPointIds");
  ids->SetNumberOfTuples(n);
  vtkNew<vtkPointData> pd;
  pd->CopyAllocate(input->GetPointData(), n);
  for (vtkIdType q = 0; q < n; ++q) {
    points->SetPoint(q, input->GetPoint(original[q]));
    ids->SetValue(q, original[q]);
    pd->CopyData(input->GetPointData(), original[q], q);
  }
  output->SetPoints(points);
  output->GetPointData()->ShallowCopy(pd);
  output->GetPointData()->AddArray(ids);
  output->SetPolys(renumber(m, inc, outId, false));
  output->SetStrips(renumber(m, inc, outId, true));
  for (const char* name : {"Radiosity", "RadiosityColor"})
    if (vtkDataArray* a = input->GetCellData()->GetArray(name))
      averageArray(a, m, inc, outId, n, output->GetPointData());
  // What a viewer colours by unless told otherwise (ParaView: after Apply).
  output->GetPointData()->SetActiveScalars("RadiosityColor");
}

int vtkRadiositySmoothShading::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                           vtkInformationVector* outputVector) {
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  if (!input || !output) {
    vtkErrorMacro("The input and output must be vtkPolyData.");
    return 0;
  }
  Smooth(input, this->CreaseAngle, output);
  return 1;
}

void vtkRadiositySmoothShading::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CreaseAngle: " << this->CreaseAngle << "\n";
}
