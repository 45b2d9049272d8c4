#pragma once
// Which decoded video frame the video pane shows while the playhead moves. Decoding lags a
// scrub, so the frame asked for is often no longer the playhead's when it arrives; showing it
// anyway (it is the newest decoded one) lets the video follow the scrub. The playhead's own
// frame always wins: once it is shown, nothing older replaces it.

namespace s4d::app {

// `decoded`: the frame that just arrived (`failed`: its decode failed); `wanted`: the
// playhead's frame; `shown`: the pane's frame now (-1: none).
inline bool showDecodedVideoFrame(int decoded, int wanted, int shown, bool failed) {
  if (decoded == wanted) return true;  // the exact frame (or its error)
  return !failed && shown != wanted;   // a stale error would hide a good frame: skip it
}

}  // namespace s4d::app
