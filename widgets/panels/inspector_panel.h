#pragma once
// A dock that lists properties of what is loaded and selected, in named sections
// ("Sequence", "Frame", ...). Panels fill their own sections; the inspector only shows.

#include <QString>
#include <QWidget>
#include <utility>
#include <vector>

class QTreeWidget;

namespace s4d::ui {

class InspectorPanel : public QWidget {
  Q_OBJECT
 public:
  using Rows = std::vector<std::pair<QString, QString>>;
  explicit InspectorPanel(QWidget* parent = nullptr);

  void setSection(const QString& section, const Rows& rows);
  void clearSection(const QString& section);
  QString value(const QString& section, const QString& key) const;

 private:
  QTreeWidget* tree_;
};

}  // namespace s4d::ui
