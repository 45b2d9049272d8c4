#include "app/window/export_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

namespace s4d::app {

ExportDialog::ExportDialog(QWidget* parent) : QDialog(parent) {
  setObjectName("exportDialog");
  setWindowTitle(tr("Export sequence"));
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  folder_ = new QLineEdit(this);
  folder_->setObjectName("exportFolder");
  folder_->setPlaceholderText(tr("an empty or new folder"));
  auto* browse = new QPushButton(tr("Browse..."), this);
  auto* row = new QHBoxLayout;
  row->addWidget(folder_, 1);
  row->addWidget(browse);
  form->addRow(tr("Folder:"), row);
  auto box = [this](const QString& text, const char* name) {
    auto* b = new QCheckBox(text, this);
    b->setObjectName(name);
    b->setChecked(true);
    return b;
  };
  labels_ = box(tr("Labels (<seq>_labels.pkl, SLOPER4D layout)"), "exportLabels");
  tracks_ = box(tr("Tracks (MOTChallenge text)"), "exportTracks");
  trajectories_ = box(tr("Trajectories (TUM: sensor, performer, scanner)"), "exportTrajectories");
  video_ = box(tr("Overlay video (MP4, drawn on the CPU)"), "exportVideo");
  report_ = box(tr("Report (JSON + HTML with the metrics)"), "exportReport");
  auto* parts = new QVBoxLayout;
  for (QCheckBox* b : {labels_, tracks_, trajectories_, video_, report_}) parts->addWidget(b);
  form->addRow(tr("Write:"), parts);
  layout->addLayout(form);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  ok_ = buttons->button(QDialogButtonBox::Ok);
  ok_->setText(tr("Export"));
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Export into folder"), folder());
    if (!dir.isEmpty()) setFolder(dir);
  });
  connect(folder_, &QLineEdit::textChanged, this, &ExportDialog::updateOk);
  for (QCheckBox* b : {labels_, tracks_, trajectories_, video_, report_})
    connect(b, &QCheckBox::toggled, this, &ExportDialog::updateOk);
  updateOk();
}

void ExportDialog::setFolder(const QString& folder) {
  folder_->setText(folder);
}

QString ExportDialog::folder() const {
  return folder_->text().trimmed();
}

void ExportDialog::setParts(const ExportParts& p) {
  labels_->setChecked(p.labels);
  tracks_->setChecked(p.tracks);
  trajectories_->setChecked(p.trajectories);
  video_->setChecked(p.video);
  report_->setChecked(p.report);
}

ExportParts ExportDialog::parts() const {
  return {labels_->isChecked(), tracks_->isChecked(), trajectories_->isChecked(),
          video_->isChecked(), report_->isChecked()};
}

void ExportDialog::updateOk() {
  const ExportParts p = parts();
  ok_->setEnabled(!folder().isEmpty() &&
                  (p.labels || p.tracks || p.trajectories || p.video || p.report));
}

}  // namespace s4d::app
