#pragma once
// The 3D view's layer list: per layer a visibility toggle and a colour swatch (a click opens
// a colour dialog), and the LiDAR frame's colour-by choice. The panel only shows and reports;
// the scene layers controller owns the state and calls back the setters.

#include <QColor>
#include <QString>
#include <QWidget>
#include <map>

class QCheckBox;
class QComboBox;
class QFormLayout;
class QToolButton;
class QVBoxLayout;

namespace s4d::ui {

class LayerPanel : public QWidget {
  Q_OBJECT
 public:
  explicit LayerPanel(QWidget* parent = nullptr);

  // Adds a row; an invalid colour means the layer has no single colour (no swatch).
  void addLayer(const QString& id, const QString& name, const QColor& colour, bool visible);
  // Setters do not emit the signals (they mirror state changed elsewhere).
  void setLayerVisible(const QString& id, bool visible);
  void setLayerColour(const QString& id, const QColor& colour);
  // The row's text, e.g. when the performer trajectory is coloured by error, not speed.
  void setLayerName(const QString& id, const QString& name);
  QString layerName(const QString& id) const;
  // Greys a layer out with a reason as tooltip (e.g. "no ground truth in this sequence").
  void setLayerAvailable(const QString& id, bool available, const QString& reason = {});
  void setColourByChoices(const QStringList& names, int current);
  void setColourBy(int index);

  bool layerVisible(const QString& id) const;
  QCheckBox* checkBox(const QString& id) const;
  QComboBox* colourByBox() const { return colourBy_; }

 signals:
  void visibilityToggled(const QString& id, bool visible);
  void colourChosen(const QString& id, const QColor& colour);
  void colourByChosen(int index);

 private:
  struct Row {
    QCheckBox* check = nullptr;
    QToolButton* swatch = nullptr;
    QColor colour;
  };
  void paintSwatch(Row& row);

  QVBoxLayout* rows_ = nullptr;
  QComboBox* colourBy_ = nullptr;
  std::map<QString, Row> layers_;
};

}  // namespace s4d::ui
