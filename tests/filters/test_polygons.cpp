// Polygon cells become triangles that cover them exactly once: the scene
// builder's triangles of concave, weakly simple (a hole through a bridge
// edge, a zero-width spike or slit) and degenerate-cornered polygons have
// the polygon's shoelace area, turn like its normal and lie inside it, in
// any plane; a non-planar quad keeps its split; self-intersecting polygons
// are an error naming the cell; and the filter emits E times the true area.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <string>
#include <vector>

#include "HemiRadSceneBuilder.h"
#include "filter_run.h"
#include "hemirad/scene.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

namespace {

using Outline = std::vector<glm::dvec2>;

const Outline kKeyhole = {{0, 0},       {1, 0},       {1, 1},       {0, 1},
                          {0, 0.5},     {0.25, 0.5},  {0.25, 0.75}, {0.75, 0.75},
                          {0.75, 0.25}, {0.25, 0.25}, {0.25, 0.5},  {0, 0.5}};
const Outline kSpike = {{0, 0}, {1, 0}, {1, 1}, {0.5, 1}, {0.5, 2}, {0.5, 1}, {0, 1}};
const Outline kBowtie = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};

Outline comb() {  // ten teeth 0.05 wide and 0.9 deep: area 0.595
  Outline c = {{0, 0}, {1, 0}};
  for (int k = 0; k < 10; ++k) {
    c.push_back({1 - 0.1 * k, 1});
    if (k < 9) c.push_back({1 - 0.1 * k - 0.05, 0.1});
  }
  c.push_back({0, 1});
  return c;
}

double shoelace(const Outline& o) {
  double twice = 0.0;
  for (size_t i = 0; i < o.size(); ++i) {
    const glm::dvec2 a = o[i], b = o[(i + 1) % o.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return 0.5 * twice;
}

// How often the outline winds around x.
int winding(const Outline& o, glm::dvec2 x) {
  int w = 0;
  for (size_t i = 0; i < o.size(); ++i) {
    const glm::dvec2 p = o[i], r = o[(i + 1) % o.size()];
    const double side = (r.x - p.x) * (x.y - p.y) - (r.y - p.y) * (x.x - p.x);
    if (p.y <= x.y && r.y > x.y && side > 0) ++w;
    if (p.y > x.y && r.y <= x.y && side < 0) --w;
  }
  return w;
}

// The outline placed in a tilted plane far from the origin, x along u, y along v.
const glm::dvec3 kOrigin(3.0, -2.0, 7.0);
const glm::dvec3 kU = glm::normalize(glm::dvec3(1, 2, 2)),
                 kV = glm::normalize(glm::cross(glm::dvec3(0.3, -1, 0.8), kU));

vtkSmartPointer<vtkPolyData> polygon(const std::vector<glm::dvec3>& corners, double emission) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  std::vector<vtkIdType> ids;
  for (const auto& c : corners) ids.push_back(pts->InsertNextPoint(c.x, c.y, c.z));
  vtkNew<vtkCellArray> polys;
  polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  pd->SetPoints(pts);
  pd->SetPolys(polys);
  vtkNew<vtkDoubleArray> e;
  e->SetName("Emission");
  e->InsertNextValue(emission);
  pd->GetCellData()->AddArray(e);
  return pd;
}

std::vector<glm::dvec3> placed(const Outline& o) {
  std::vector<glm::dvec3> c;
  for (const auto& p : o) c.push_back(kOrigin + p.x * kU + p.y * kV);
  return c;
}

struct Triangulated {
  double area = 0.0;     ///< sum of the triangles' areas, as the scene takes them
  double against = 0.0;  ///< area of triangles turning against the outline's normal
  double outside = 0.0;  ///< area of triangles whose centroid the outline does not wind around once
};

Triangulated triangulate(const Outline& o) {
  const auto built = hemirad::adapter::buildScene(polygon(placed(o), 0.0), {});
  const auto& d = built.description;
  const glm::dvec3 normal = glm::cross(kU, kV) * (shoelace(o) < 0 ? -1.0 : 1.0);
  Triangulated t;
  for (const auto& tri : d.triangles) {
    const glm::dvec3 a = d.points[tri[0]], b = d.points[tri[1]], c = d.points[tri[2]];
    const glm::dvec3 cr = glm::cross(b - a, c - a);
    const double area = 0.5 * glm::length(cr);
    t.area += area;
    if (glm::dot(cr, normal) < 0) t.against += area;
    const glm::dvec3 m = (a + b + c) / 3.0 - kOrigin;
    if (std::abs(winding(o, {glm::dot(m, kU), glm::dot(m, kV)})) != 1) t.outside += area;
  }
  return t;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(Polygons, WeaklySimpleConcaveAndDegenerateCornersGetTheirShoelaceArea) {
  Outline ngon;
  for (int k = 0; k < 1000; ++k)
    ngon.push_back({std::cos(2 * M_PI * k / 1000), std::sin(2 * M_PI * k / 1000)});
  struct Case {
    const char* name;
    Outline outline;
    double area;
  };
  const std::vector<Case> cases = {
      {"keyhole", kKeyhole, 0.75},
      {"spike", kSpike, 1},
      {"slit", {{0, 0}, {1, 0}, {1, 1}, {0.5, 1}, {0.5, 0.3}, {0.5, 1}, {0, 1}}, 1},
      {"L", {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 3},
      {"comb", comb(), 0.595},
      {"collinear corners", {{0, 0}, {0.5, 0}, {1, 0}, {1, 0.5}, {1, 1}, {0, 1}}, 1},
      {"repeated corners", {{0, 0}, {1, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 1}}, 1},
      {"first corner repeated last", {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}}, 1},
      {"two squares pinched at a corner", {{0, 0}, {1, 1}, {2, 0}, {2, 2}, {1, 1}, {0, 2}}, 2},
      {"clockwise keyhole", Outline(kKeyhole.rbegin(), kKeyhole.rend()), 0.75},
      {"a tree of zero-width slits", {{0, 0}, {2, 0}, {1, 0}, {1, 1}, {1, 0}}, 0},
      {"1000-gon", ngon, 500 * std::sin(2 * M_PI / 1000)}};
  for (const Case& c : cases) {
    ASSERT_NEAR(std::abs(shoelace(c.outline)), c.area, 1e-12) << c.name;
    const Triangulated t = triangulate(c.outline);
    EXPECT_NEAR(t.area, c.area, 1e-12) << c.name;
    EXPECT_EQ(t.against, 0.0) << c.name;
    EXPECT_EQ(t.outside, 0.0) << c.name;
  }
}

TEST(Polygons, ANonPlanarQuadIsSplitAlongItsShorterDiagonal) {
  // Corner 2 lifted by 0.5: diagonal 1-3 (1.41) is shorter than 0-2 (1.5).
  const std::vector<glm::dvec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.5}, {0, 1, 0}};
  const auto built = hemirad::adapter::buildScene(polygon(quad, 0.0), {});
  const auto& d = built.description;
  double area = 0.0;
  for (const auto& tri : d.triangles)
    area += 0.5 * glm::length(glm::cross(d.points[tri[1]] - d.points[tri[0]],
                                         d.points[tri[2]] - d.points[tri[0]]));
  ASSERT_EQ(d.triangles.size(), 2u);
  EXPECT_NEAR(area, 0.5 + 0.5 * std::sqrt(1.5), 1e-15);  // not 2 x sqrt(1.25) / 2 = 1.118
}

TEST(Polygons, SelfIntersectingPolygonsAreAnErrorNamingTheCell) {
  Outline pentagram;
  for (int k = 0; k < 5; ++k)
    pentagram.push_back({std::cos(4 * M_PI * k / 5), std::sin(4 * M_PI * k / 5)});
  const std::vector<std::pair<Outline, std::string>> cases = {
      {kBowtie, "its edge between corners 0-1 crosses its edge 2-3"},
      {{{0, 0}, {2, 2}, {2, 0}, {0, 1}}, "its edge between corners 0-1 crosses its edge 2-3"},
      {{{0, 0}, {2, 0}, {2, 2}, {0.5, 2}, {1.5, -1}, {0, 2}},
       "its edge between corners 0-1 crosses its edge 4-5"},
      {pentagram, "its edge between corners 0-1 crosses its edge 2-3"}};
  for (const auto& [outline, part] : cases) {
    try {
      hemirad::adapter::buildScene(polygon(placed(outline), 0.0), {});
      ADD_FAILURE() << part << ": no error";
    } catch (const hemirad::InputError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(contains(m, "cell 0 is a self-intersecting polygon") && contains(m, part) &&
                  contains(m, "split it into simple polygons") && !contains(m, "\n"))
          << m;
    }
  }
  // Two triangles crossing at a shared corner, turning opposite ways: no
  // edges cross, but the second loop cannot be cut into ears.
  try {
    hemirad::adapter::buildScene(
        polygon(placed({{0, 0}, {1, 1}, {2, 2}, {2, 1}, {1, 1}, {0, 2}}), 0.0), {});
    ADD_FAILURE() << "a figure 8 through a corner: no error";
  } catch (const hemirad::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cell 0 could not be triangulated: 3 of its 6 corners are left with no ear to "
              "cut, so it overlaps itself or turns against its own normal (a loop the wrong way "
              "round); split it into simple polygons");
  }
}

TEST(Polygons, TheFilterEmitsFromTheTrueAreaAndRefusesABowtie) {
  for (const auto& [outline, area] : {std::pair{kKeyhole, 0.75}, std::pair{kSpike, 1.0}}) {
    const auto pd = polygon(placed(outline), 5.0);
    hemirad::test::FilterRun run(pd);
    run.filter->SetRays(2000);
    ASSERT_EQ(run.update(), 1) << run.messages.all(run.messages.errors);
    vtkDataArray* emitted = run.output()->GetFieldData()->GetArray("TotalEmittedPower");
    ASSERT_NE(emitted, nullptr);
    EXPECT_NEAR(emitted->GetComponent(0, 0), 5.0 * area, 1e-12);
  }
  hemirad::test::FilterRun bowtie(polygon(placed(kBowtie), 5.0));
  EXPECT_EQ(bowtie.update(), 0);
  ASSERT_EQ(bowtie.messages.errors.size(), 1u) << bowtie.messages.all(bowtie.messages.errors);
  EXPECT_TRUE(
      contains(bowtie.messages.errors[0], "Invalid input: cell 0 is a self-intersecting polygon"))
      << bowtie.messages.errors[0];
  EXPECT_EQ(bowtie.output()->GetNumberOfCells(), 0);
}
