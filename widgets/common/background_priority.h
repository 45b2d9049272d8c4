#pragma once
// Background threads (frame loaders, the video decoder, jobs) yield the CPU to the GUI
// thread: on a loaded machine a worker competing with the GUI thread and the software GL
// rasterizer at equal priority stretched each window composite from ~20 ms of GUI CPU to
// ~150 ms of wall time (the event loop stalled while a scrub decoded video frames).

namespace s4d::ui {

// How much nicer than the main thread a background thread runs (Linux thread nice). The
// environment variable S4D_BACKGROUND_NICE overrides it (0: equal priority, to measure).
inline constexpr int kBackgroundNiceOffset = 10;

// Lowers the calling thread's priority to the main thread's nice + the offset (at most 19);
// never raises it. Threads the caller creates afterwards inherit it. A no-op
// where per-thread nice does not exist.
void lowerThisThreadToBackground();

}  // namespace s4d::ui
