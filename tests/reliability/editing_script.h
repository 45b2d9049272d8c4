#pragma once
// A deterministic editing session over a project, shared by the crash child (which runs it
// until it is killed) and the SIGKILL test (which runs the same steps on a reference project
// that is never killed). Step n depends only on n and on the state the previous steps left,
// so two projects that went through the same steps must hold exactly the same data.

#include <cstdint>
#include <filesystem>
#include <string>

namespace s4d {

class ProjectStore;
class UndoStack;

namespace crash_script {

enum class StepKind { Annotation, FrameItems, Undo, Redo, AcceptFit, Export };
const char* stepKindName(StepKind kind);

// What step n will do given the stack's current state (undo/redo only when possible).
StepKind planStep(std::int64_t n, const UndoStack& stack);
// Runs step n; when it returns, the edit is committed (and the export file renamed in place).
StepKind runStep(std::int64_t n, ProjectStore& store, UndoStack& stack,
                 const std::filesystem::path& exportDir);

// Every annotation and frame item of the kinds the script writes, the history rows and the
// history state, as text: equal dumps = equal projects (update times are left out).
std::string dumpProject(ProjectStore& store);

// Whether an export file is complete: its trailer names the size and checksum of the body.
bool exportFileComplete(const std::filesystem::path& file, std::string* why);

// The undo limit both sides use (trimming must happen identically).
inline constexpr std::size_t kUndoLimit = 60;

}  // namespace crash_script
}  // namespace s4d
