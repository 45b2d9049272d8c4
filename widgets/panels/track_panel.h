#pragma once
// The Tracks dock: the 2D tracks (ID, frames, boxes, performer mark), the ranked join
// suggestions (score, gap) and the review checks. A thin view: rows come from the owner,
// selections and activations go back as signals (the controller edits the project).

#include <QString>
#include <QWidget>
#include <vector>

class QLabel;
class QTableWidget;

namespace s4d::ui {

struct TrackRow {
  int id = -1;
  int firstFrame = 0, lastFrame = 0, boxes = 0;
  bool performer = false;
};

struct SuggestionRow {
  int endingId = -1, startingId = -1;
  int gap = 0;
  double score = 0;
};

struct CheckRow {
  int videoFrame = 0;
  int trackId = -1;
  QString problem;
};

class TrackPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TrackPanel(QWidget* parent = nullptr);

  void setTracks(const std::vector<TrackRow>& rows);
  void setSuggestions(const std::vector<SuggestionRow>& rows);
  void setChecks(const std::vector<CheckRow>& rows);
  void setStatus(const QString& text);
  QString status() const;

  // The highlighted track (-1: none); setting it does not emit trackSelected.
  void setSelectedTrack(int id);
  int selectedTrack() const;
  // Row of the highlighted suggestion (0 when none is highlighted and there are some, -1 when
  // the list is empty).
  int selectedSuggestion() const;
  int trackCount() const;
  int suggestionCount() const;
  int checkCount() const;
  QTableWidget* trackTable() const { return tracks_; }
  QTableWidget* suggestionTable() const { return suggestions_; }

 signals:
  void trackSelected(int id);
  void suggestionActivated(int row);  // Enter or double-click on a suggestion
  void checkActivated(int videoFrame, int trackId);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QLabel* status_;
  QTableWidget* tracks_;
  QTableWidget* suggestions_;
  QTableWidget* checks_;
  std::vector<CheckRow> checkRows_;
  bool filling_ = false;
};

}  // namespace s4d::ui
