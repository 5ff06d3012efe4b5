#include "pqHemiRadCamera.h"

#include <cstring>

#include "pqApplicationCore.h"
#include "pqDataRepresentation.h"
#include "pqOutputPort.h"
#include "pqPipelineSource.h"
#include "pqRenderView.h"
#include "pqServerManagerModel.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxy.h"

namespace {
bool isNamed(vtkSMProxy* proxy, const char* name) {
  return proxy && proxy->GetXMLName() && std::strcmp(proxy->GetXMLName(), name) == 0;
}
}  // namespace

pqHemiRadCamera::pqHemiRadCamera(QObject* parent) : QObject(parent) {}

void pqHemiRadCamera::startup() {
  // A view's representationAdded comes once the display has its input and
  // view (the server manager model's comes before either is set).
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(model, &pqServerManagerModel::viewAdded, this, &pqHemiRadCamera::watch);
  for (pqView* view : model->findItems<pqView*>()) this->watch(view);
}

void pqHemiRadCamera::watch(pqView* view) {
  QObject::connect(view, &pqView::representationAdded, this,
                   &pqHemiRadCamera::onRepresentationAdded, Qt::UniqueConnection);
}

void pqHemiRadCamera::onRepresentationAdded(pqRepresentation* representation) {
  auto* display = qobject_cast<pqDataRepresentation*>(representation);
  auto* view = display ? qobject_cast<pqRenderView*>(display->getView()) : nullptr;
  pqPipelineSource* filter = display ? display->getInput() : nullptr;
  if (!view || !filter || !isNamed(filter->getProxy(), "HemisphereRadiosity") ||
      display->getOutputPortFromInput()->getPortNumber() != 0)
    return;
  vtkSMProxy* input = vtkSMPropertyHelper(filter->getProxy(), "Input").GetAsProxy();
  if (!isNamed(input, "CornellBox")) return;
  // The Cornell data set's camera (render.CORNELL_CAMERA): from the open
  // front (z < 0) towards +z, y up, 39.3 degrees.
  const double position[3] = {0.278, 0.273, -0.8}, focal[3] = {0.278, 0.273, 0.0};
  const double up[3] = {0.0, 1.0, 0.0};
  vtkSMProxy* camera = view->getProxy();
  vtkSMPropertyHelper(camera, "CameraPosition").Set(position, 3);
  vtkSMPropertyHelper(camera, "CameraFocalPoint").Set(focal, 3);
  vtkSMPropertyHelper(camera, "CameraViewUp").Set(up, 3);
  vtkSMPropertyHelper(camera, "CameraViewAngle").Set(39.3);
  camera->UpdateVTKObjects();
}
