#include "HemiRadFailureReport.h"

#include <cstring>

#include "vtkCommand.h"
#include "vtkExecutive.h"
#include "vtkSetGet.h"

namespace hemirad {
namespace adapter {

namespace {
// What vtkExecutive::CallAlgorithm says after a request that returned failure.
constexpr const char* kFailureReport = "returned failure for request";
}  // namespace

FailureReport::~FailureReport() { this->watch(nullptr); }

void FailureReport::watch(vtkExecutive* executive) {
  if (executive_.Get() == executive) return;
  if (executive_) executive_->RemoveObserver(tag_);
  executive_ = executive;
  tag_ =
      executive ? executive->AddObserver(vtkCommand::ErrorEvent, this, &FailureReport::onError) : 0;
}

void FailureReport::onError(vtkObject*, unsigned long, void* message) {
  const char* text = static_cast<const char*>(message);
  if (!text) return;
  if (ownError_ && std::strstr(text, kFailureReport)) {
    ownError_ = false;  // one report per failed request
    return;
  }
  // An observer on the executive takes its errors from the output window:
  // give them back (the text is already formatted, file and line included).
  vtkOutputWindowDisplayErrorText(text);
}

}  // namespace adapter
}  // namespace hemirad
