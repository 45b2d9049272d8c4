// Issue 10, crash safety: a child process (s4d_crash_session) runs a scripted editing session
// (annotations, track edits, undo/redo, accepting a fit as one big macro, an atomic export)
// and acknowledges each committed step; we kill it with SIGKILL at random moments, many of
// them while a fit is being accepted or an export is being written, reopen the project and
// require that it is intact and holds exactly the acknowledged steps (plus at most the one
// in flight, which may have committed before its acknowledgement was written), and that every
// export file is complete. The same steps run here on a reference project that is never
// killed, so "exactly" means byte-equal dumps of data and history.
//
// S4D_CRASH_ROUNDS (default 60) and S4D_CRASH_SEED (default fixed) change the run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/base/log.h"
#include "core/project/project_store.h"
#include "core/project/undo_stack.h"
#include "editing_script.h"
#include "test_support.h"

namespace s4d {
namespace {

namespace fs = std::filesystem;
namespace cs = crash_script;

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

// Reads the child's lines from a pipe.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  std::optional<std::string> next() {
    for (;;) {
      const auto nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      char chunk[4096];
      const ssize_t got = ::read(fd_, chunk, sizeof(chunk));
      if (got <= 0) return std::nullopt;
      buffer_.append(chunk, static_cast<std::size_t>(got));
    }
  }

 private:
  int fd_;
  std::string buffer_;
};

struct ChildLine {
  std::string what, kind;
  long long n = -1;
};
ChildLine parseLine(const std::string& line) {
  ChildLine out;
  std::istringstream in(line);
  in >> out.what >> out.n >> out.kind;
  return out;
}

struct Child {
  pid_t pid = -1;
  int out = -1;
};
Child startChild(const fs::path& project, const fs::path& exportDir, long long first) {
  int fds[2];
  if (::pipe(fds) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::close(fds[0]);
    ::close(fds[1]);
    const std::string firstText = std::to_string(first);
    ::execl(S4D_CRASH_CHILD, S4D_CRASH_CHILD, project.c_str(), exportDir.c_str(), firstText.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  return {pid, fds[0]};
}

// The reference: the same steps on a project nobody kills.
class Reference {
 public:
  explicit Reference(const fs::path& dir)
      : exportDir_(dir / "export"), store_(dir / "reference.s4dproj"), stack_(store_, options()) {}
  long long next() const { return next_; }
  std::string kindOfNext() const { return cs::stepKindName(cs::planStep(next_, stack_)); }
  void step() {
    const auto start = std::chrono::steady_clock::now();
    const auto kind = cs::runStep(next_++, store_, stack_, exportDir_);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    auto& [sum, count] = durations_[kind];
    sum += us, ++count;
  }
  std::string dump() { return cs::dumpProject(store_); }
  // Mean duration of a step kind here (the child runs at about the same speed).
  double meanMicroseconds(cs::StepKind kind) const {
    const auto it = durations_.find(kind);
    return it == durations_.end() ? 5000.0 : it->second.first / it->second.second;
  }

 private:
  static UndoStackOptions options() {
    UndoStackOptions o;
    o.limit = cs::kUndoLimit;
    return o;
  }
  fs::path exportDir_;
  ProjectStore store_;
  UndoStack stack_;
  long long next_ = 0;
  std::map<cs::StepKind, std::pair<double, int>> durations_;
};

// In RAM when /dev/shm exists: what survives SIGKILL is the kernel's page cache, which a
// tmpfs has too, and the ~1000 fsyncs of a run would cost minutes on a busy shared disk.
// (Power loss is another matter: ProjectStore's synchronous=FULL covers it.)
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    const fs::path base =
        fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    path = base / ("s4d-sigkill-" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string firstDifference(const std::string& a, const std::string& b) {
  std::istringstream ia(a), ib(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ga = static_cast<bool>(std::getline(ia, la));
    const bool gb = static_cast<bool>(std::getline(ib, lb));
    if (!ga && !gb) return "equal";
    if (la != lb || ga != gb)
      return "line " + std::to_string(line) + ":\n  crashed:   " + la.substr(0, 160) +
             "\n  reference: " + lb.substr(0, 160);
  }
}

TEST(SigkillSession, AcknowledgedStepsSurviveAndNothingIsHalfApplied) {
  log::setLevel(log::Level::Warning);
  const int rounds = std::max(1, envInt("S4D_CRASH_ROUNDS", 60));
  const unsigned seed = static_cast<unsigned>(envInt("S4D_CRASH_SEED", 20261213));
  SCOPED_TRACE("S4D_CRASH_SEED=" + std::to_string(seed));
  std::mt19937 rng(seed);
  const ScratchDir dir;
  const fs::path project = dir.path / "crashed.s4dproj";
  const fs::path exportDir = dir.path / "export";
  fs::create_directories(dir.path / "ref");
  Reference reference(dir.path / "ref");

  int duringFit = 0, duringExport = 0, inFlightCommitted = 0, staleTemps = 0;
  long long acknowledged = 0;
  const auto started = std::chrono::steady_clock::now();
  for (int round = 0; round < rounds && !HasFailure(); ++round) {
    SCOPED_TRACE("round " + std::to_string(round) + ", first step " +
                 std::to_string(reference.next()));
    // What the child said, in order: acknowledged steps and the one it had begun.
    std::vector<ChildLine> acked;
    std::optional<ChildLine> inFlight;
    const auto note = [&](const ChildLine& l) {
      const long long expected = reference.next() + static_cast<long long>(acked.size());
      if (l.what == "begin") {
        EXPECT_EQ(l.n, expected);
        inFlight = l;
      } else if (l.what == "ack") {
        EXPECT_TRUE(inFlight && inFlight->n == l.n) << "ack without begin: " << l.n;
        acked.push_back(l);
        inFlight.reset();
      }
    };
    // A third of the rounds kill at a random moment, a third while a fit is being accepted,
    // a third while an export is being written.
    const int mode = round % 3;
    const char* target = mode == 1 ? "accept-fit" : mode == 2 ? "export" : nullptr;
    const std::size_t acksBefore = std::uniform_int_distribution<std::size_t>(0, 4)(rng);
    Child child = startChild(project, exportDir, reference.next());
    ASSERT_GT(child.pid, 0);
    LineReader reader(child.out);
    int lines = 0;
    double delayUs = std::uniform_real_distribution<double>(0, 3000)(rng);
    while (auto line = reader.next()) {
      const ChildLine l = parseLine(*line);
      note(l);
      if (++lines > 400) break;  // the target kind did not come: kill anyway
      if (acked.size() < acksBefore) continue;
      if (!target) break;
      if (l.what == "begin" && l.kind == target) {
        const auto kind = mode == 1 ? cs::StepKind::AcceptFit : cs::StepKind::Export;
        delayUs =
            std::uniform_real_distribution<double>(0, 1.2)(rng) * reference.meanMicroseconds(kind);
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(delayUs)));
    ::kill(child.pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(child.pid, &status, 0), child.pid);
    while (auto line = reader.next()) note(parseLine(*line));  // written before the kill
    ::close(child.out);
    ASSERT_TRUE(WIFSIGNALED(status))
        << "the child stopped by itself, exit " << (WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    // The reference takes the acknowledged steps, which must be the ones it plans.
    for (const auto& a : acked) {
      ASSERT_EQ(reference.kindOfNext(), a.kind) << "step " << a.n;
      reference.step();
    }
    acknowledged += static_cast<long long>(acked.size());
    if (inFlight && inFlight->kind == std::string("accept-fit")) ++duringFit;
    if (inFlight && inFlight->kind == std::string("export")) ++duringExport;
    if (!fs::exists(project)) {  // killed before the project was created
      ASSERT_EQ(reference.next(), 0);
      continue;
    }
    {
      ProjectStore store(project);
      ASSERT_EQ(store.integrityCheck(), "ok");
      const std::string crashed = cs::dumpProject(store);
      std::string expected = reference.dump();
      if (crashed != expected && inFlight) {
        // The step in flight committed before its acknowledgement was written.
        ASSERT_EQ(reference.kindOfNext(), inFlight->kind);
        reference.step();
        expected = reference.dump();
        ++inFlightCommitted;
      }
      ASSERT_EQ(crashed, expected)
          << "the reopened project is not the acknowledged state ("
          << (inFlight ? "in flight: " + inFlight->kind : "idle") << "), first difference at "
          << firstDifference(crashed, expected);
      UndoStackOptions options;
      options.limit = cs::kUndoLimit;
      UndoStack reloaded(store, options);  // the history rebuilds
    }
    // Exports are complete or absent; a crash may leave only a temporary beside them.
    if (fs::exists(exportDir)) {
      for (const auto& entry : fs::directory_iterator(exportDir)) {
        const std::string name = entry.path().filename().string();
        if (name.find(".tmp-") != std::string::npos) {
          ++staleTemps;
          fs::remove(entry.path());
          continue;
        }
        std::string why;
        EXPECT_TRUE(cs::exportFileComplete(entry.path(), &why)) << name << ": " << why;
      }
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cout << rounds << " SIGKILL rounds in " << seconds << " s: " << acknowledged
            << " acknowledged steps, " << duringFit << " kills while accepting a fit, "
            << duringExport << " while exporting, " << inFlightCommitted
            << " in-flight steps had committed, " << staleTemps << " export temporaries left\n";
  EXPECT_GT(acknowledged, rounds);  // the children did real work
  if (rounds >= 30) {
    EXPECT_GE(duringFit, 3);
    EXPECT_GE(duringExport, 3);
  }
}

}  // namespace
}  // namespace s4d
