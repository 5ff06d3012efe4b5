// The properties panel's widget for the filter's vtkIdType properties
// (IdTypeVectorProperty with panel_widget="hemirad_ids" in HemiRad.xml):
// ParaView 5.11's pqProxyWidget draws nothing for an IdTypeVectorProperty
// (it makes widgets for Int, Double, String and Proxy properties only), so
// without it Rays, Seed, MemoryLimit, ViewFactorRaysPerPatch, GlyphPatchIds
// and ViewFactorPatchIds could not be set in the GUI.
//
// One line edit: a whole number for a one-element property (Rays), or a list
// of ids separated by spaces or commas, possibly empty, for a repeatable one
// (GlyphPatchIds). It holds any 64-bit integer, so the GUI offers each
// setting's whole range (Rays up to 2^62, Seed up to 2^63-1): keystrokes that
// would make something else (letters, a number beyond 2^63-1) are refused. A
// value outside the settings table's range is marked (red, the table's
// message as the tooltip) and passed on as typed: the filter clamps it and
// names it in a warning, as from pvpython. Text that is no number at Apply
// (empty, a lone sign) leaves the property as it was, says so in a warning
// and shows the property's value again.
#ifndef pqHemiRadIdsWidget_h
#define pqHemiRadIdsWidget_h

#include <vector>

#include "pqPropertyWidget.h"
#include "vtkSMIdTypeVectorProperty.h"
#include "vtkType.h"
#include "vtkWeakPointer.h"

class pqLineEdit;

class pqHemiRadIdsWidget : public pqPropertyWidget {
  Q_OBJECT
  typedef pqPropertyWidget Superclass;

 public:
  pqHemiRadIdsWidget(vtkSMProxy* proxy, vtkSMProperty* property, QWidget* parent = nullptr);
  ~pqHemiRadIdsWidget() override;

  /// The line's ids into the property (unless they are no numbers), then
  /// the proxy's VTK object.
  void apply() override;
  /// The property's value back into the line.
  void reset() override;

 private Q_SLOTS:
  /// The property's elements as the line's text.
  void showProperty();
  void onTextChanged();

 private:
  /// The line's ids; false when it holds something else.
  bool parse(std::vector<vtkIdType>& ids) const;
  /// Colour and tooltip: the first id outside the table's range, or not a number.
  void mark();

  /// Weak: the panel may outlive its proxy for a moment (null: nothing to do).
  vtkWeakPointer<vtkSMIdTypeVectorProperty> Ids;
  bool List;  ///< repeatable: any number of ids
  pqLineEdit* Edit;
  unsigned long Observer = 0;
  bool Showing = false;  ///< the text is being set from the property
};

#endif
