#pragma once
// The track editor: the Tracks dock (tracks, ranked join suggestions, checks) and
// the keyboard edits of the project's 2D tracks. Every edit is one command on the project's
// undo stack (core/track/track_commands.h), so Ctrl+Z undoes it; after any project change
// the dock, the timeline's track lane and review items, and the video overlay's boxes are
// rebuilt from the project's tracks.
//
// Picking: a click in the video pane picks the track under the pixel, as does a row of the
// dock. Two picks make a pair: merge (M) moves the first pick into the second (without a
// pair it accepts the highlighted suggestion), reassign (Shift+R) gives the first pick the
// second's ID from the playhead on (Ctrl+Shift+R: on the playhead frame only). Frames are the
// video frame shown at the playhead; ranges are the timeline's loop (I / O).
//
// Boxes by hand: the selected track's box is edited with the mouse in the video pane (drag
// an edge, a corner or the inside; Shift+drag, or Alt+B then drag, draws a new box for the
// selected track, or for a new track when none is selected); each release is one command.
// The overlays draw the project's boxes only while it holds tracks (one owner: this
// controller hands them to the review panes' overlay worker), else the detection files'.
//
// Checks (dock and the timeline's review lane): an ID twice on a frame, position jumps, the
// performer's frames without a box (not marked outside / occluded), and frames where the
// LiDAR sees the performer but the performer's box misses the projected points.

#include <QObject>
#include <QString>
#include <memory>
#include <vector>

#include "core/track/join_hints.h"
#include "core/track/performer_coverage.h"
#include "core/track/project_tracks.h"

namespace s4d::ui {
class TrackPanel;
}

namespace s4d::track {
struct TrackCommand;
}

namespace s4d::app {

class MainWindow;

class TrackEditController : public QObject {
  Q_OBJECT
 public:
  explicit TrackEditController(MainWindow* window);
  ~TrackEditController() override;

  // Runs the tracker on the sequence's detections (a job) and imports the result as one
  // undoable command. False when there is no sequence, project or detections file.
  bool importFromDetections();

  // The edits; each returns whether a command was pushed (else the status says why).
  bool mergePicked();  // first pick into second, else the highlighted suggestion
  bool acceptSuggestion(int row);
  bool splitAtPlayhead();
  bool reassignFromPlayhead();
  bool reassignOnPlayheadFrame();  // the first pick's box on this frame only
  // A box drawn or adjusted by hand (trackId -1: a new track, then picked).
  bool setBoxByHand(int trackId, int videoFrame, const Box2d& box);
  void startDrawBox();    // the next drag in the video pane draws a box
  bool deleteSelected();  // in the loop range when there is one, else the whole track
  bool interpolateSelected();
  bool setPerformerToSelected();
  bool markLoopRange(bool outside);
  bool copyBoxFromNeighbour();  // adds the nearest box of the track on the playhead frame
  bool jumpToTrackEnd(int direction);

  void pickTrack(int id);  // as if clicked
  void pickAtPixel(double u, double v);
  int firstPick() const { return firstPick_; }
  int secondPick() const { return secondPick_; }
  int selectedTrack() const { return secondPick_ >= 0 ? secondPick_ : firstPick_; }
  int playheadVideoFrame() const;

  const track::ProjectTracks& tracks() const { return tracks_; }
  const std::vector<track::JoinHint>& suggestions() const { return hints_; }
  ui::TrackPanel* panel() const { return panel_; }

 signals:
  void tracksChanged();

 private:
  void onSequenceOpened();
  void refresh();
  void pushLanes();
  void pushOverlayBoxes();
  void updateVideoEditing();
  bool push(track::TrackCommand&& command);
  void setStatus(const QString& text);
  int lidarFrameOfVideoFrame(int videoFrame) const;
  bool loopVideoRange(int& first, int& last) const;

  MainWindow* window_;
  ui::TrackPanel* panel_;
  track::ProjectTracks tracks_;
  std::vector<track::JoinHint> hints_;
  std::vector<int> videoFrameOfLidar_;               // per LiDAR frame: the video frame at its time
  std::vector<std::pair<int, QString>> checkItems_;  // video frame, problem
  std::vector<track::CoverageFrame> coverage_;       // per LiDAR frame, once per sequence
  int firstPick_ = -1, secondPick_ = -1;
  int importJob_ = 0;
  QMetaObject::Connection projectConnection_;
};

}  // namespace s4d::app
