#include "vtkCornellBoxSource.h"

#include <array>

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

vtkStandardNewMacro(vtkCornellBoxSource);

namespace {

using Vec = std::array<double, 3>;
struct Face {
  std::array<Vec, 4> corners;  // millimetres, as in the data set
  int material;                // 0 white, 1 red, 2 green, 3 light
};

const double kReflectance[4][3] = {
    {0.725, 0.71, 0.68}, {0.63, 0.065, 0.05}, {0.14, 0.45, 0.091}, {0.78, 0.78, 0.78}};

// Cornell Program of Computer Graphics, "Cornell Box Data". The ceiling is
// cut around the light (213..343 x 227..332) so the two do not overlap.
const Face kFaces[] = {
    {{{{552.8, 0, 0}, {0, 0, 0}, {0, 0, 559.2}, {549.6, 0, 559.2}}}, 0},  // floor
    {{{{556, 548.8, 0}, {556, 548.8, 559.2}, {343, 548.8, 559.2}, {343, 548.8, 0}}}, 0},
    {{{{213, 548.8, 0}, {213, 548.8, 559.2}, {0, 548.8, 559.2}, {0, 548.8, 0}}}, 0},
    {{{{343, 548.8, 0}, {343, 548.8, 227}, {213, 548.8, 227}, {213, 548.8, 0}}}, 0},
    {{{{343, 548.8, 332}, {343, 548.8, 559.2}, {213, 548.8, 559.2}, {213, 548.8, 332}}}, 0},
    {{{{549.6, 0, 559.2}, {0, 0, 559.2}, {0, 548.8, 559.2}, {556, 548.8, 559.2}}}, 0},  // back
    {{{{0, 0, 559.2}, {0, 0, 0}, {0, 548.8, 0}, {0, 548.8, 559.2}}}, 2},  // right (green)
    {{{{552.8, 0, 0}, {549.6, 0, 559.2}, {556, 548.8, 559.2}, {556, 548.8, 0}}}, 1},  // left (red)
    {{{{343, 548.8, 227}, {343, 548.8, 332}, {213, 548.8, 332}, {213, 548.8, 227}}}, 3},  // light
    // short block
    {{{{130, 165, 65}, {82, 165, 225}, {240, 165, 272}, {290, 165, 114}}}, 0},
    {{{{290, 0, 114}, {290, 165, 114}, {240, 165, 272}, {240, 0, 272}}}, 0},
    {{{{130, 0, 65}, {130, 165, 65}, {290, 165, 114}, {290, 0, 114}}}, 0},
    {{{{82, 0, 225}, {82, 165, 225}, {130, 165, 65}, {130, 0, 65}}}, 0},
    {{{{240, 0, 272}, {240, 165, 272}, {82, 165, 225}, {82, 0, 225}}}, 0},
    // tall block
    {{{{423, 330, 247}, {265, 330, 296}, {314, 330, 456}, {472, 330, 406}}}, 0},
    {{{{423, 0, 247}, {423, 330, 247}, {472, 330, 406}, {472, 0, 406}}}, 0},
    {{{{472, 0, 406}, {472, 330, 406}, {314, 330, 456}, {314, 0, 456}}}, 0},
    {{{{314, 0, 456}, {314, 330, 456}, {265, 330, 296}, {265, 0, 296}}}, 0},
    {{{{265, 0, 296}, {265, 330, 296}, {423, 330, 247}, {423, 0, 247}}}, 0},
};
constexpr int kRoomFaces = 9;  // floor, 4 ceiling pieces, back, right, left, light
const Vec kRoomCentre{278, 274.4, 279.6};
const Vec kShortCentre{186, 82.5, 169};
const Vec kTallCentre{368.5, 165, 351.25};

Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// True when the face's right-hand normal points towards `target`.
bool facesTowards(const Face& f, const Vec& target) {
  const Vec n = cross(sub(f.corners[1], f.corners[0]), sub(f.corners[3], f.corners[0]));
  const Vec c{(f.corners[0][0] + f.corners[2][0]) / 2, (f.corners[0][1] + f.corners[2][1]) / 2,
              (f.corners[0][2] + f.corners[2][2]) / 2};
  return dot(n, sub(target, c)) > 0;
}

}  // namespace

vtkCornellBoxSource::vtkCornellBoxSource() { this->SetNumberOfInputPorts(0); }

int vtkCornellBoxSource::RequestData(vtkInformation*, vtkInformationVector**,
                                     vtkInformationVector* outputVector) {
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  const int m = this->Resolution;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkDoubleArray> reflectance, emission;
  vtkNew<vtkIntArray> surface;
  reflectance->SetName("Reflectance");
  reflectance->SetNumberOfComponents(3);
  emission->SetName("Emission");
  emission->SetNumberOfComponents(3);
  surface->SetName("SurfaceId");

  const int nFaces = static_cast<int>(sizeof(kFaces) / sizeof(kFaces[0]));
  for (int f = 0; f < nFaces; ++f) {
    Face face = kFaces[f];
    // Room faces look inwards (the light downwards); block faces outwards.
    const bool room = f < kRoomFaces;
    const Vec& centre = room ? kRoomCentre : (f < kRoomFaces + 5 ? kShortCentre : kTallCentre);
    if (facesTowards(face, centre) != room) std::swap(face.corners[1], face.corners[3]);
    const vtkIdType base = points->GetNumberOfPoints();
    for (int j = 0; j <= m; ++j)
      for (int i = 0; i <= m; ++i) {
        const double s = double(i) / m, t = double(j) / m;
        double p[3];
        for (int c = 0; c < 3; ++c)
          p[c] = 1e-3 * ((1 - s) * (1 - t) * face.corners[0][c] + s * (1 - t) * face.corners[1][c] +
                         s * t * face.corners[2][c] + (1 - s) * t * face.corners[3][c]);
        points->InsertNextPoint(p);
      }
    const double* rho = kReflectance[face.material];
    const double zero[3] = {0, 0, 0};
    const double* e = face.material == 3 ? this->LightEmission : zero;
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        const vtkIdType a = base + j * (m + 1) + i;
        const vtkIdType quad[4] = {a, a + 1, a + m + 2, a + m + 1};
        polys->InsertNextCell(4, quad);
        reflectance->InsertNextTuple(rho);
        emission->InsertNextTuple(e);
        surface->InsertNextValue(f);
      }
  }
  output->SetPoints(points);
  output->SetPolys(polys);
  output->GetCellData()->AddArray(reflectance);
  output->GetCellData()->AddArray(emission);
  output->GetCellData()->AddArray(surface);
  return 1;
}

void vtkCornellBoxSource::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Resolution: " << this->Resolution << "\n"
     << indent << "LightEmission: " << this->LightEmission[0] << " " << this->LightEmission[1]
     << " " << this->LightEmission[2] << "\n";
}
