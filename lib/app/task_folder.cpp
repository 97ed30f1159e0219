#include "app/task_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "app/run_summary_file.h"

namespace screwdem {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// the first line where two texts differ, for the message
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream x(a), y(b);
  std::string l, m;
  for (int line = 1;; ++line) {
    const bool more_x = static_cast<bool>(std::getline(x, l));
    const bool more_y = static_cast<bool>(std::getline(y, m));
    if (!more_x && !more_y) return "";
    if (l != m || more_x != more_y)
      return "line " + std::to_string(line) + ": \"" + m + "\" there, \"" + l + "\" in this sweep";
  }
}

}  // namespace

std::string TaskStart::describe() const {
  switch (how) {
    case How::skip:
      return "finished before, skipped";
    case How::resume:
      return "resuming from its checkpoint";
    case How::from_bed:
      return "starting from " + settled;
    case How::fresh:
      break;
  }
  return "starting";
}

std::string task_dir(const SweepPlan& plan, int task, const std::string& out) {
  return (fs::path(out) / plan.tasks.at(static_cast<std::size_t>(task)).folder).string();
}

bool task_finished(const SweepPlan& plan, int task, const std::string& out) {
  const fs::path dir = task_dir(plan, task, out);
  const std::optional<RunSummaryFile> s = RunSummaryFile::read((dir / "summary.json").string());
  if (!s || !s->completed()) return false;
  if (plan.tasks[static_cast<std::size_t>(task)].is_bed()) return fs::exists(dir / "settled.h5");
  return true;
}

TaskStart prepare_task(const SweepPlan& plan, int task, const std::string& out) {
  const SweepTask& t = plan.tasks.at(static_cast<std::size_t>(task));
  TaskStart s;
  const fs::path dir = task_dir(plan, task, out);
  s.dir = dir.string();
  s.scene_file = (dir / "scene.toml").string();
  s.log = (dir / "run.log").string();
  s.progress = (dir / "progress").string();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(s.dir + ": cannot create the folder: " + ec.message());

  // the scene: written once; another sweep's scene is not overwritten
  if (fs::exists(s.scene_file)) {
    const std::string there = slurp(s.scene_file);
    if (there != t.scene_text)
      throw Error(s.scene_file + " is another scene than this sweep's " + t.name + " (" +
                  first_difference(t.scene_text, there) +
                  "): the output folder holds a different sweep; give another --out, or remove "
                  "the folder to run it again");
  } else {
    write_file_atomically(s.scene_file, t.scene_text);
  }

  if (task_finished(plan, task, out)) {
    s.how = TaskStart::How::skip;
  } else if (fs::exists(dir / "checkpoint.h5")) {
    s.how = TaskStart::How::resume;
  } else if (t.bed >= 0) {
    s.how = TaskStart::How::from_bed;
    s.settled = (fs::path(task_dir(plan, t.bed, out)) / "settled.h5").string();
    if (!task_finished(plan, t.bed, out))
      throw Error("case " + t.name + " starts from the bed " +
                  plan.tasks[static_cast<std::size_t>(t.bed)].name + ", which has not finished (" +
                  s.settled + ")");
  }
  return s;
}

std::vector<std::string> run_command(const std::string& screwdem, const TaskStart& start,
                                     int threads) {
  std::vector<std::string> argv = {
      screwdem,          "run",         start.scene_file,        "--out",
      start.dir,         "--threads",   std::to_string(threads), "--quiet",
      "--progress-file", start.progress};
  if (start.how == TaskStart::How::resume) argv.push_back("--resume");
  if (start.how == TaskStart::How::from_bed) argv.insert(argv.end(), {"--from", start.settled});
  return argv;
}

FileLock::FileLock(const std::string& path, bool exclusive, bool wait, const std::string& what) {
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(path + ": cannot open the lock file: " + std::strerror(errno));
  const int op = (exclusive ? LOCK_EX : LOCK_SH) | (wait ? 0 : LOCK_NB);
  int r;
  while ((r = flock(fd_, op)) < 0 && errno == EINTR) {
  }
  if (r < 0) {
    const int e = errno;
    close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK) throw Error(what);
    throw Error(path + ": cannot lock: " + std::strerror(e));
  }
}

FileLock::~FileLock() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace screwdem
