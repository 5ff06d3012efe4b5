// What VTK's output window (where ParaView's Output Messages and a terminal
// get them) is given when vtkHemisphereRadiosity fails: its own message
// alone, without the executive's "returned failure for request" dump after
// it, under the default executive and one set later (as ParaView does); the
// executive's report kept when a request fails with no message of the
// filter's own, and the executive's other errors shown.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "scenes.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCompositeDataPipeline.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkHemisphereRadiosity.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

namespace {

/// An output window that keeps the error texts it is given.
class ErrorLog : public vtkOutputWindow {
 public:
  static ErrorLog* New();
  vtkTypeMacro(ErrorLog, vtkOutputWindow);
  void DisplayErrorText(const char* text) override { this->Errors.emplace_back(text); }
  std::vector<std::string> Errors;
};
vtkStandardNewMacro(ErrorLog);

/// VTK's output window is an ErrorLog for the scope.
class CapturedErrors {
 public:
  CapturedErrors() : previous_(vtkOutputWindow::GetInstance()) {
    vtkOutputWindow::SetInstance(log_);
  }
  ~CapturedErrors() { vtkOutputWindow::SetInstance(previous_); }
  const std::vector<std::string>& errors() const { return log_->Errors; }
  std::string all() const {
    std::string s;
    for (const auto& e : log_->Errors) s += e + "----\n";
    return s;
  }

 private:
  vtkNew<ErrorLog> log_;
  vtkSmartPointer<vtkOutputWindow> previous_;
};

/// A vtkHemisphereRadiosity whose requests for data fail with no message.
class SilentFailure : public vtkHemisphereRadiosity {
 public:
  static SilentFailure* New();
  vtkTypeMacro(SilentFailure, vtkHemisphereRadiosity);

 protected:
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override {
    return 0;
  }
};
vtkStandardNewMacro(SilentFailure);

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

constexpr const char* kReport = "returned failure for request";

}  // namespace

TEST(ErrorReport, ARejectedInputIsItsOwnMessageWithoutTheExecutivesDump) {
  for (const bool setLater : {false, true}) {
    CapturedErrors captured;
    vtkNew<vtkHemisphereRadiosity> filter;
    if (setLater) {
      filter->GetExecutive();  // the default one, replaced as ParaView replaces it
      vtkNew<vtkCompositeDataPipeline> executive;
      filter->SetExecutive(executive);
    }
    filter->SetInputDataObject(hemirad::test::facingSquares(0.5, 1.0));
    filter->SetRays(20000);
    EXPECT_EQ(filter->GetExecutive()->Update(), 0);
    ASSERT_EQ(captured.errors().size(), 1u) << captured.all();
    const std::string& e = captured.errors()[0];
    EXPECT_TRUE(contains(e, "vtkHemisphereRadiosity") &&
                contains(e,
                         "Invalid input: cell 1: Reflectance array 'Reflectance' channel 0 "
                         "is 1; it must be in [0, 1)"))
        << e;
    EXPECT_FALSE(contains(e, kReport)) << e;
    // The next failure again: one message each time.
    filter->SetSeed(7);
    EXPECT_EQ(filter->GetExecutive()->Update(), 0);
    EXPECT_EQ(captured.errors().size(), 2u) << captured.all();
    EXPECT_FALSE(contains(captured.all(), kReport)) << captured.all();
  }
}

TEST(ErrorReport, AFailureWithNoMessageOfItsOwnKeepsTheExecutivesReport) {
  CapturedErrors captured;
  vtkNew<SilentFailure> filter;
  filter->SetInputDataObject(hemirad::test::facingSquares(0.5, 1.0));
  EXPECT_EQ(filter->GetExecutive()->Update(), 0);
  ASSERT_EQ(captured.errors().size(), 1u) << captured.all();
  EXPECT_TRUE(contains(captured.errors()[0], "Algorithm SilentFailure") &&
              contains(captured.errors()[0], kReport))
      << captured.all();
}

TEST(ErrorReport, TheExecutivesOtherErrorsAreShown) {
  CapturedErrors captured;
  vtkNew<vtkHemisphereRadiosity> filter;  // no input
  EXPECT_EQ(filter->GetExecutive()->Update(), 0);
  ASSERT_FALSE(captured.errors().empty());
  EXPECT_TRUE(contains(captured.all(), "Input port 0 of algorithm vtkHemisphereRadiosity"))
      << captured.all();
}
