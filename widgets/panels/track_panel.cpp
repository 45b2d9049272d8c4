#include "widgets/panels/track_panel.h"

#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>

namespace s4d::ui {
namespace {

QTableWidget* makeTable(const QStringList& headers, QWidget* parent) {
  auto* t = new QTableWidget(0, static_cast<int>(headers.size()), parent);
  t->setHorizontalHeaderLabels(headers);
  t->setSelectionBehavior(QAbstractItemView::SelectRows);
  t->setSelectionMode(QAbstractItemView::SingleSelection);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->verticalHeader()->setVisible(false);
  t->verticalHeader()->setDefaultSectionSize(20);
  t->horizontalHeader()->setStretchLastSection(true);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  return t;
}

QTableWidgetItem* cell(const QString& text, int sortKey = 0) {
  auto* item = new QTableWidgetItem(text);
  item->setData(Qt::UserRole, sortKey);
  return item;
}

}  // namespace

TrackPanel::TrackPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  status_ = new QLabel(tr("No tracks in the project yet."), this);
  status_->setWordWrap(true);
  status_->setObjectName("trackStatus");
  tracks_ = makeTable({tr("ID"), tr("Frames"), tr("Boxes"), tr("Performer")}, this);
  tracks_->setObjectName("trackTable");
  suggestions_ = makeTable({tr("#"), tr("Join"), tr("Gap"), tr("Score")}, this);
  suggestions_->setObjectName("suggestionTable");
  checks_ = makeTable({tr("Frame"), tr("Track"), tr("Check")}, this);
  checks_->setObjectName("checkTable");
  layout->addWidget(status_);
  layout->addWidget(new QLabel(tr("Tracks"), this));
  layout->addWidget(tracks_, 3);
  layout->addWidget(new QLabel(tr("Join suggestions (Enter or A accepts)"), this));
  layout->addWidget(suggestions_, 2);
  layout->addWidget(new QLabel(tr("Checks"), this));
  layout->addWidget(checks_, 2);
  suggestions_->installEventFilter(this);

  connect(tracks_, &QTableWidget::itemSelectionChanged, this, [this] {
    if (!filling_) emit trackSelected(selectedTrack());
  });
  connect(suggestions_, &QTableWidget::cellDoubleClicked, this,
          [this](int row, int) { emit suggestionActivated(row); });
  connect(checks_, &QTableWidget::cellDoubleClicked, this, [this](int row, int) {
    if (row >= 0 && row < static_cast<int>(checkRows_.size()))
      emit checkActivated(checkRows_[static_cast<std::size_t>(row)].videoFrame,
                          checkRows_[static_cast<std::size_t>(row)].trackId);
  });
}

bool TrackPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == suggestions_ && event->type() == QEvent::KeyPress) {
    const int key = static_cast<QKeyEvent*>(event)->key();
    if ((key == Qt::Key_Return || key == Qt::Key_Enter) && selectedSuggestion() >= 0) {
      emit suggestionActivated(selectedSuggestion());
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

void TrackPanel::setTracks(const std::vector<TrackRow>& rows) {
  const int keep = selectedTrack();
  filling_ = true;
  tracks_->setRowCount(static_cast<int>(rows.size()));
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const TrackRow& t = rows[static_cast<std::size_t>(r)];
    tracks_->setItem(r, 0, cell(QString::number(t.id), t.id));
    tracks_->setItem(r, 1, cell(QString("%1-%2").arg(t.firstFrame).arg(t.lastFrame)));
    tracks_->setItem(r, 2, cell(QString::number(t.boxes)));
    tracks_->setItem(r, 3, cell(t.performer ? tr("performer") : QString()));
  }
  filling_ = false;
  setSelectedTrack(keep);
}

void TrackPanel::setSuggestions(const std::vector<SuggestionRow>& rows) {
  suggestions_->setRowCount(static_cast<int>(rows.size()));
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const SuggestionRow& s = rows[static_cast<std::size_t>(r)];
    suggestions_->setItem(r, 0, cell(QString::number(r + 1)));
    suggestions_->setItem(r, 1, cell(QString("%1 \u2190 %2").arg(s.endingId).arg(s.startingId)));
    suggestions_->setItem(r, 2, cell(QString::number(s.gap)));
    suggestions_->setItem(r, 3, cell(QString::number(s.score, 'f', 3)));
  }
}

void TrackPanel::setChecks(const std::vector<CheckRow>& rows) {
  checkRows_ = rows;
  checks_->setRowCount(static_cast<int>(rows.size()));
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const CheckRow& c = rows[static_cast<std::size_t>(r)];
    checks_->setItem(r, 0, cell(QString::number(c.videoFrame)));
    checks_->setItem(r, 1, cell(c.trackId >= 0 ? QString::number(c.trackId) : QString()));
    checks_->setItem(r, 2, cell(c.problem));
  }
}

void TrackPanel::setStatus(const QString& text) {
  status_->setText(text);
}
QString TrackPanel::status() const {
  return status_->text();
}

void TrackPanel::setSelectedTrack(int id) {
  filling_ = true;
  tracks_->clearSelection();
  for (int r = 0; r < tracks_->rowCount(); ++r) {
    if (tracks_->item(r, 0)->data(Qt::UserRole).toInt() == id) {
      tracks_->selectRow(r);
      tracks_->scrollToItem(tracks_->item(r, 0));
      break;
    }
  }
  filling_ = false;
}

int TrackPanel::selectedTrack() const {
  const auto rows = tracks_->selectionModel()->selectedRows();
  if (rows.isEmpty()) return -1;
  return tracks_->item(rows.first().row(), 0)->data(Qt::UserRole).toInt();
}

int TrackPanel::selectedSuggestion() const {
  if (suggestions_->rowCount() == 0) return -1;
  const auto rows = suggestions_->selectionModel()->selectedRows();
  return rows.isEmpty() ? 0 : rows.first().row();
}

int TrackPanel::trackCount() const {
  return tracks_->rowCount();
}
int TrackPanel::suggestionCount() const {
  return suggestions_->rowCount();
}
int TrackPanel::checkCount() const {
  return checks_->rowCount();
}

}  // namespace s4d::ui
