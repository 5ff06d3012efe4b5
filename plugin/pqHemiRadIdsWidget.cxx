#include "pqHemiRadIdsWidget.h"

#include <QHBoxLayout>
#include <QRegularExpression>
#include <QStringList>
#include <QValidator>

#include "pqCoreUtilities.h"
#include "pqLineEdit.h"
#include "pqPropertiesPanel.h"
#include "vtkCommand.h"
#include "vtkHemisphereRadiosity.h"
#include "vtkOutputWindow.h"
#include "vtkSMProxy.h"

namespace {

// A list's words are separated by spaces or commas; a single number is the
// whole text (no separator, no space).
QStringList tokens(const QString& text, bool list) {
  static const QRegularExpression separators("[\\s,;]+");
  if (!list) return text.isEmpty() ? QStringList() : QStringList(text);
  return text.split(separators, Qt::SkipEmptyParts);
}

// A token as a 64-bit integer: digits with an optional sign.
bool toId(const QString& token, vtkIdType& id) {
  static const QRegularExpression digits("^[+-]?[0-9]+$");
  if (!digits.match(token).hasMatch()) return false;
  bool ok = false;
  id = static_cast<vtkIdType>(token.toLongLong(&ok));
  return ok;
}

// Refuses keystrokes that would make the line anything but whole numbers
// that fit in 64 bits (one, or a list); a lone sign or an empty one-number
// line is a step on the way (Intermediate).
class IdsValidator : public QValidator {
 public:
  IdsValidator(bool list, QObject* parent) : QValidator(parent), List(list) {}
  State validate(QString& input, int&) const override {
    const QStringList words = tokens(input, this->List);
    State state = words.isEmpty() && !this->List ? Intermediate : Acceptable;
    for (const QString& word : words) {
      vtkIdType id;
      if (word == "+" || word == "-")
        state = Intermediate;
      else if (!toId(word, id))
        return Invalid;
    }
    return state;
  }

 private:
  bool List;
};

}  // namespace

pqHemiRadIdsWidget::pqHemiRadIdsWidget(vtkSMProxy* proxy, vtkSMProperty* property, QWidget* parent)
    : Superclass(proxy, parent),
      Ids(vtkSMIdTypeVectorProperty::SafeDownCast(property)),
      List(this->Ids && this->Ids->GetRepeatCommand()),
      Edit(new pqLineEdit(this)) {
  this->setProperty(property);
  this->Edit->setObjectName("LineEdit");
  this->Edit->setValidator(new IdsValidator(this->List, this->Edit));
  if (this->List) this->Edit->setPlaceholderText("none (cell ids, separated by spaces)");
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(pqPropertiesPanel::suggestedMargins());
  layout->setSpacing(pqPropertiesPanel::suggestedHorizontalSpacing());
  layout->addWidget(this->Edit);
  if (!this->Ids) {
    this->Edit->setEnabled(false);
    this->Edit->setText("(not an IdTypeVectorProperty)");
    return;
  }
  this->showProperty();
  QObject::connect(this->Edit, &QLineEdit::textChanged, this, &pqHemiRadIdsWidget::onTextChanged);
  // Python, undo or a loaded state may change the property too.
  this->Observer =
      pqCoreUtilities::connect(this->Ids, vtkCommand::ModifiedEvent, this, SLOT(showProperty()));
}

pqHemiRadIdsWidget::~pqHemiRadIdsWidget() {
  if (this->Ids && this->Observer) this->Ids->RemoveObserver(this->Observer);
}

bool pqHemiRadIdsWidget::parse(std::vector<vtkIdType>& ids) const {
  ids.clear();
  for (const QString& word : tokens(this->Edit->text(), this->List)) {
    vtkIdType id;
    if (!toId(word, id)) return false;
    ids.push_back(id);
  }
  return this->List || ids.size() == 1;
}

void pqHemiRadIdsWidget::showProperty() {
  if (!this->Ids) return;
  QStringList words;
  for (const vtkIdType id : this->Ids->GetElements()) words << QString::number(id);
  this->Showing = true;
  this->Edit->setTextAndResetCursor(words.join(' '));
  this->Showing = false;
  this->mark();
}

void pqHemiRadIdsWidget::onTextChanged() {
  this->mark();
  if (!this->Showing) Q_EMIT this->changeAvailable();
}

void pqHemiRadIdsWidget::mark() {
  if (!this->Ids) return;
  std::vector<vtkIdType> ids;
  QString problem;
  if (!this->parse(ids))
    problem = this->List ? "not a list of whole numbers" : "not a whole number";
  for (const vtkIdType id : ids) {
    const std::string error =
        vtkHemisphereRadiosity::GetSettingRangeError(this->Ids->GetXMLName(), id);
    if (error.empty()) continue;
    problem = QString::fromStdString(error);
    if (!this->List) problem += ": the filter will clamp it, with a warning";
    break;
  }
  this->Edit->setStyleSheet(problem.isEmpty() ? "" : "QLineEdit { background-color: #ffc8c8; }");
  this->Edit->setToolTip(problem);
}

void pqHemiRadIdsWidget::apply() {
  std::vector<vtkIdType> ids;
  if (this->Ids && this->parse(ids)) {
    const vtkIdType none = 0;
    this->Ids->SetElements(ids.empty() ? &none : ids.data(), static_cast<unsigned int>(ids.size()));
    this->proxy()->UpdateVTKObjects();
  } else if (this->Ids) {
    const std::string message =
        std::string(this->Ids->GetXMLName()) + ": \"" + this->Edit->text().toStdString() +
        "\" is " + (this->List ? "not a list of whole numbers" : "not a whole number") +
        "; it stays as it was.";
    vtkOutputWindowDisplayWarningText(message.c_str());
    this->showProperty();
  }
  this->Superclass::apply();
}

void pqHemiRadIdsWidget::reset() {
  this->showProperty();
  this->Superclass::reset();
}
