// The executive's report of a failed request, dropped when the filter has
// said what is wrong. Private to HemiRad::Filters.
//
// When an algorithm's request returns failure, vtkExecutive::CallAlgorithm
// reports "Algorithm X returned failure for request: vtkInformation (...)"
// with a ten-line dump of the request. After the filter's own error ("cell
// 25: Reflectance ... is 1; it must be in [0, 1) ...") it tells a user
// nothing more, and in ParaView's Output Messages it is a second entry as
// long as the first. FailureReport observes the executive's ErrorEvent: that
// report is dropped when the filter noted an error of its own in the same
// request, and shown otherwise (a failure with no message of its own keeps
// it), as is every other error of the executive.
#ifndef HemiRadFailureReport_h
#define HemiRadFailureReport_h

#include "vtkWeakPointer.h"

class vtkExecutive;
class vtkObject;

namespace hemirad {
namespace adapter {

class FailureReport {
 public:
  FailureReport() = default;
  ~FailureReport();
  FailureReport(const FailureReport&) = delete;
  FailureReport& operator=(const FailureReport&) = delete;

  /// Observes `executive` (nullptr: none) instead of the one observed so far.
  void watch(vtkExecutive* executive);
  /// A request starts: no error of the filter's own yet.
  void startRequest() { ownError_ = false; }
  /// The filter reported an error: the executive's failure report after it is dropped.
  void noteError() { ownError_ = true; }

 private:
  /// The executive's error `message` (formatted: "ERROR: In file, line n\n..."):
  /// dropped if it is the failure report after an error of the filter's own,
  /// else shown as VTK shows an error nobody observes.
  void onError(vtkObject* executive, unsigned long event, void* message);

  vtkWeakPointer<vtkExecutive> executive_;
  unsigned long tag_ = 0;
  bool ownError_ = false;
};

}  // namespace adapter
}  // namespace hemirad

#endif
