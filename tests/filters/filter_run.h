// A vtkHemisphereRadiosity run with its messages watched, shared by the VTK
// layer's tests.
#pragma once

#include <string>
#include <vector>

#include "hemirad/criteria.h"
#include "vtkCallbackCommand.h"
#include "vtkCommand.h"
#include "vtkExecutive.h"
#include "vtkHemisphereRadiosity.h"
#include "vtkNew.h"
#include "vtkPolyData.h"

namespace hemirad::test {

/// The error and warning messages of a filter.
struct Messages {
  std::vector<std::string> errors, warnings;
  std::string all(const std::vector<std::string>& v) const {
    std::string s;
    for (const auto& m : v) s += m + "\n";
    return s;
  }
  void watch(vtkObject* o) {
    for (const unsigned long event : {vtkCommand::ErrorEvent, vtkCommand::WarningEvent}) {
      vtkNew<vtkCallbackCommand> cb;
      cb->SetClientData(this);
      cb->SetCallback([](vtkObject*, unsigned long e, void* self, void* text) {
        auto* m = static_cast<Messages*>(self);
        (e == vtkCommand::ErrorEvent ? m->errors : m->warnings)
            .emplace_back(static_cast<const char*>(text));
      });
      o->AddObserver(event, cb);
    }
  }
};

/// A filter on `input` with few rays and a fixed seed, its messages watched.
struct FilterRun {
  vtkNew<vtkHemisphereRadiosity> filter;
  Messages messages;
  explicit FilterRun(vtkDataObject* input,
                     hemirad::Strategy strategy = hemirad::Strategy::Uniform) {
    filter->SetInputDataObject(input);
    filter->SetStrategy(static_cast<int>(strategy));
    filter->SetRays(60000);
    filter->SetSeed(2024);
    messages.watch(filter);
  }
  /// RequestData's return value, through the pipeline.
  int update() { return filter->GetExecutive()->Update(); }
  vtkPolyData* output(int port = 0) { return filter->GetOutput(port); }
};

}  // namespace hemirad::test
