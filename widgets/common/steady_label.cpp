#include "widgets/common/steady_label.h"

namespace s4d::ui {

SteadyLabel::SteadyLabel(QWidget* parent) : QLabel(parent) {
  // Fixed from the start: an empty label's size, grown by the first text.
  setFixedSize(sizeHint());
}

void SteadyLabel::setSteadyText(const QString& text) {
  if (text == this->text()) return;
  // While the size is fixed, setText() repaints without a layout request.
  setText(text);
  const QSize need = sizeHint();    // from the text alone, whatever the fixed size
  const QSize now = minimumSize();  // the fixed size
  if (need.width() > now.width() || need.height() > now.height())
    setFixedSize(need.expandedTo(now));
}

}  // namespace s4d::ui
