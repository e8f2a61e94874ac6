#include "millsim/study/case_pool.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <sstream>

#include "millsim/core/error.hpp"
#include "millsim/io/files.hpp"
#include "millsim/io/json_file.hpp"
#include "millsim/study/collect.hpp"
#include "millsim/study/processes.hpp"

namespace millsim::study {

namespace {

using Clock = CasePool::Clock;
namespace fs = std::filesystem;

constexpr int kExitInterruptedChild = kExitInterrupted;
constexpr std::size_t kLogTailLines = 4;
constexpr double kHeartbeatS = 60.0;                   // a progress line at least this often
constexpr const char* kLogHeader = "millsim sweep: ";  // the line before each run in run.log

// The last non-empty lines of a log, joined with " | ".
std::string log_tail(const fs::path& log) {
  std::string text;
  try {
    text = io::read_file(log);
  } catch (const Error&) {
    return "(no log)";
  }
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    // A progress bar redraws with '\r': keep what was last drawn.
    const auto cr = line.find_last_of('\r', line.size() >= 2 ? line.size() - 2 : 0);
    if (cr != std::string::npos && cr + 1 < line.size()) line = line.substr(cr + 1);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.rfind(kLogHeader, 0) == 0)
      lines.clear();  // only the last run of the case
    else if (!line.empty())
      lines.push_back(line);
  }
  const std::size_t from = lines.size() > kLogTailLines ? lines.size() - kLogTailLines : 0;
  std::string out;
  for (std::size_t i = from; i < lines.size(); ++i) out += (i > from ? " | " : "") + lines[i];
  return out;
}

std::string duration_text(double s) {
  if (s < 90) return fmt::format("{:.0f} s", s);
  if (s < 5400) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

}  // namespace

CasePool::CasePool(const std::vector<PreparedCase>& cases, PoolSettings settings)
    : cases_(cases), settings_(std::move(settings)) {}

int CasePool::run(std::vector<std::size_t> todo, std::vector<bool> resume) {
  todo_ = std::move(todo);
  resume_ = std::move(resume);
  const SignalScope signals;
  auto last_line = Clock::now();
  for (;;) {
    while (stop_signal_ == 0 && next_ < todo_.size() &&
           static_cast<int>(running_.size()) < settings_.jobs)
      launch(todo_[next_++]);
    if (running_.empty()) break;
    const int sig = signals.wait(1.0);
    if (sig == SIGINT || sig == SIGTERM) {
      if (stop_signal_ == 0)
        fmt::print(stderr,
                   "millsim sweep: {} received: stopping the {} running case(s) (each writes a "
                   "checkpoint); no new case starts\n",
                   sig == SIGINT ? "SIGINT" : "SIGTERM", running_.size());
      stop_signal_ = sig;
      for (const auto& r : running_) ::kill(r.pid, sig);
    }
    int status = 0;
    pid_t pid = 0;
    while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
      const auto it = std::find_if(running_.begin(), running_.end(),
                                   [&](const Running& x) { return x.pid == pid; });
      if (it != running_.end()) finished(Running(*it), status);
    }
    if (std::chrono::duration<double>(Clock::now() - last_line).count() > kHeartbeatS) {
      std::vector<std::string> ids;
      for (const auto& r : running_) ids.push_back(cases_[r.index].c.id);
      progress(fmt::format("running {}", fmt::join(ids, ", ")));
      last_line = Clock::now();
    }
  }
  return stop_signal_;
}

void CasePool::progress(const std::string& what) const {
  std::string eta;
  if (!durations_.empty()) {
    double mean = 0;
    for (const double d : durations_) mean += d;
    mean /= static_cast<double>(durations_.size());
    double work = mean * static_cast<double>(todo_.size() - next_);
    for (const auto& r : running_)
      work += std::max(0.0, mean - std::chrono::duration<double>(Clock::now() - r.start).count());
    eta = fmt::format(", ETA {}", duration_text(work / settings_.jobs));
  }
  fmt::print(stderr, "[{}/{} done, {} running, {} failed{}] {}\n", settings_.already_done + done_,
             cases_.size(), running_.size(), failed_, eta, what);
}

void CasePool::launch(std::size_t i) {
  const PreparedCase& p = cases_[i];
  const fs::path dir = settings_.cases_dir / p.c.id;
  if (!resume_[i]) {
    fs::remove_all(dir);  // a failed or never finished run: start it again from nothing
    fs::create_directories(dir);
  }
  nlohmann::json cj;
  cj["id"] = p.c.id;
  cj["base"] = fs::absolute(p.c.base).lexically_normal().string();
  cj["overrides"] = p.c.overrides;
  cj["scenario"] = p.scenario;
  io::write_json_atomic(dir / kCaseFile, cj);
  io::write_json_atomic(dir / kStatusFile, {{"status", "running"}});
  std::vector<std::string> args = {settings_.executable.string(), "run"};
  if (resume_[i]) {
    args.insert(args.end(), {"--resume", dir.string()});
  } else {
    args.insert(args.end(), {p.c.base.string(), "--out", dir.string()});
    for (const auto& o : p.c.overrides) args.insert(args.end(), {"--set", o});
  }
  args.insert(args.end(), {"--threads", std::to_string(settings_.threads), "--quiet"});
  {
    std::string cmd;
    for (const auto& a : args) cmd += (cmd.empty() ? "" : " ") + a;
    const std::string header = fmt::format("{}{}\n", kLogHeader, cmd);
    const int fd = ::open((dir / kLogFile).c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      [[maybe_unused]] const auto n = ::write(fd, header.data(), header.size());
      ::close(fd);
    }
  }
  running_.push_back({i, spawn(args, dir / kLogFile), Clock::now()});
  progress(fmt::format("{} {}", resume_[i] ? "resumed" : "started", p.c.id));
}

void CasePool::finished(const Running& r, int status) {
  const PreparedCase& p = cases_[r.index];
  const fs::path dir = settings_.cases_dir / p.c.id;
  const double wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
  const int code = exit_code_of(status);
  const CaseRecord rec = read_case_record(dir, p.c.id, p.values);
  nlohmann::json sj;
  sj["exit_code"] = code;
  sj["wall_s"] = wall_s;
  std::string what;
  if (code == kExitOk && rec.status == "completed") {
    sj["status"] = "completed";
    ++done_;
    durations_.push_back(wall_s);
    what = fmt::format("completed {} in {}", p.c.id, duration_text(wall_s));
  } else if (code == kExitInterruptedChild) {
    sj["status"] = "interrupted";
    what = fmt::format("interrupted {} (checkpoint written)", p.c.id);
  } else {
    sj["status"] = "failed";
    sj["message"] = code == kExitOk ? "exit code 0 but summary.json is not marked completed"
                                    : log_tail(dir / kLogFile);
    ++failed_;
    what =
        fmt::format("FAILED {} (exit code {}): {}", p.c.id, code, sj["message"].get<std::string>());
  }
  io::write_json_atomic(dir / kStatusFile, sj);
  running_.erase(std::find_if(running_.begin(), running_.end(),
                              [&](const Running& x) { return x.pid == r.pid; }));
  progress(what);
}

}  // namespace millsim::study
