#include "millsim/study/runner.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "millsim/config/schema.hpp"
#include "millsim/core/error.hpp"
#include "millsim/io/files.hpp"
#include "millsim/io/json_file.hpp"
#include "millsim/study/case_pool.hpp"
#include "millsim/study/collect.hpp"
#include "millsim/study/design.hpp"
#include "millsim/study/processes.hpp"

namespace millsim::study {

namespace {

namespace fs = std::filesystem;

constexpr const char* kCheckpointFile = "checkpoint.bin";  // what `millsim run` writes

std::string unquote(std::string s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') return s.substr(1, s.size() - 2);
  return s;
}

std::map<std::string, std::string> lines_by_key(const std::string& canonical) {
  std::map<std::string, std::string> out;
  std::istringstream in(canonical);
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find(" = ");
    if (eq != std::string::npos) out[line.substr(0, eq)] = line.substr(eq + 3);
  }
  return out;
}

// Whether a TOML value is the schema's default of the key (as text, or as the same number).
bool is_default_value(const std::string& key, const std::string& value) {
  const config::KeySpec* spec = config::scenario_schema().find(key);
  if (spec == nullptr || spec->default_text.empty()) return false;
  if (spec->default_text == value) return true;
  char* end_a = nullptr;
  char* end_b = nullptr;
  const double a = std::strtod(spec->default_text.c_str(), &end_a);
  const double b = std::strtod(value.c_str(), &end_b);
  return end_a != spec->default_text.c_str() && *end_a == '\0' && end_b != value.c_str() &&
         *end_b == '\0' && a == b;
}

// "key: was A, now B" for every key that differs between two scenarios. A key the case's
// scenario does not have (added to millsim after the case ran) at its default value is no
// difference: a new key's default keeps the behaviour of the version without it.
std::vector<std::string> scenario_diff(const std::string& was, const std::string& now) {
  const auto a = lines_by_key(was);
  const auto b = lines_by_key(now);
  std::vector<std::string> out;
  for (const auto& [k, v] : b) {
    const auto it = a.find(k);
    if (it == a.end()) {
      if (!is_default_value(k, v)) out.push_back(fmt::format("{}: new, {}", k, v));
    } else if (it->second != v)
      out.push_back(fmt::format("{}: was {}, now {}", k, it->second, v));
  }
  for (const auto& [k, v] : a)
    if (!b.count(k)) out.push_back(fmt::format("{}: was {}, now gone", k, v));
  return out;
}

int plot(const fs::path& study_dir, const fs::path& tools_dir) {
  const fs::path python = "/usr/bin/python3";
  const fs::path script = tools_dir / "plot_study.py";
  if (!fs::exists(python) || !fs::exists(script)) {
    fmt::print(stderr,
               "millsim: warning: plots skipped ({} or {} not found); study.csv is written\n",
               script.string(), python.string());
    return kExitOk;
  }
  std::fflush(stdout);
  const pid_t pid = spawn({python.string(), script.string(), study_dir.string()}, {});
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (exit_code_of(status) != 0)
    fmt::print(stderr, "millsim: warning: plotting failed (see above); study.csv is written\n");
  return kExitOk;
}

// Every case's scenario checked before any runs, and compared with what an existing case folder
// was run with.
std::vector<PreparedCase> prepare_cases(const Study& study, const std::vector<Case>& cases,
                                        const SweepOptions& opt, const fs::path& out) {
  const fs::path cases_dir = out / "cases";
  std::vector<PreparedCase> prepared;
  std::vector<std::string> conflicts;
  for (const Case& c : cases) {
    PreparedCase p;
    p.c = c;
    try {
      const config::Config cfg = config::load_config(c.base, c.overrides);
      if (opt.check_scenario) opt.check_scenario(cfg);
      p.scenario = cfg.canonical_text();
      for (std::size_t f = 0; f < study.factors.size(); ++f) {
        const Factor& fac = study.factors[f];
        const Level* l =
            c.level[f] >= 0 ? &fac.levels[c.level[f]] : (fac.baseline ? &*fac.baseline : nullptr);
        if (fac.key == kBaseKey)
          p.values.push_back(l ? l->label : c.base.stem().string());
        else
          p.values.push_back(unquote(cfg.text_of(fac.key)));
      }
    } catch (const InputError& e) {
      throw InputError(e.key(), e.value(),
                       e.expected() + fmt::format(" (study {}, case {}, scenario {})",
                                                  opt.study_file.string(), c.id, c.base.string()));
    }
    const fs::path case_json = cases_dir / c.id / kCaseFile;
    if (fs::exists(case_json)) {
      const auto saved = io::read_json(case_json);
      const auto diff = scenario_diff(saved.value("scenario", ""), p.scenario);
      if (!diff.empty())
        conflicts.push_back(
            fmt::format("{}: {}", (cases_dir / c.id).string(), fmt::join(diff, "; ")));
    }
    prepared.push_back(std::move(p));
  }
  if (!conflicts.empty())
    throw InputError(
        "study", opt.study_file.string(),
        fmt::format("a definition compatible with the case folders already in {}; these were run "
                    "with another scenario: {}. Remove those folders to run them again, or give "
                    "another --out",
                    out.string(), fmt::join(conflicts, " / ")));
  return prepared;
}

// `--dry-run`: the cases, which are done, and where the study goes.
void print_cases(const std::vector<PreparedCase>& prepared, const fs::path& out) {
  for (const auto& p : prepared) {
    const bool done = read_case_record(out / "cases" / p.c.id, p.c.id, {}).status == "completed";
    fmt::print("{}{}: {} {}\n", p.c.id, done ? " (done)" : "", p.c.base.string(),
               fmt::join(p.c.overrides, " "));
  }
  fmt::print("{} cases, each scenario valid; study folder {}\n", prepared.size(), out.string());
}

// The study folder: the expanded design, and a note of any folder that is not one of its cases.
void write_design(const Study& study, const std::vector<Case>& cases,
                  const std::vector<PreparedCase>& prepared, const fs::path& out) {
  const fs::path cases_dir = out / "cases";
  fs::create_directories(cases_dir);
  std::vector<std::vector<std::string>> resolved;
  for (const auto& p : prepared) resolved.push_back(p.values);
  io::write_json_atomic(out / kDesignFile, design_json(study, cases, resolved));
  for (const auto& entry : fs::directory_iterator(cases_dir)) {
    const std::string name = entry.path().filename().string();
    if (std::none_of(cases.begin(), cases.end(), [&](const Case& c) { return c.id == name; }))
      fmt::print(stderr, "millsim: note: {} is not a case of this study (left alone)\n",
                 entry.path().string());
  }
}

// What each case needs: nothing (done), a resume from its checkpoint, or a run.
struct Plan {
  std::vector<std::size_t> todo;
  std::vector<bool> resume;
  std::size_t done = 0;
};

Plan plan_cases(const std::vector<PreparedCase>& prepared, const fs::path& cases_dir) {
  Plan plan;
  plan.resume.assign(prepared.size(), false);
  for (std::size_t i = 0; i < prepared.size(); ++i) {
    const fs::path dir = cases_dir / prepared[i].c.id;
    const CaseRecord r = read_case_record(dir, prepared[i].c.id, prepared[i].values);
    if (r.status == "completed" && fs::exists(dir / kCaseFile)) {
      ++plan.done;
      continue;
    }
    plan.resume[i] =
        r.status != "failed" && fs::exists(dir / kCheckpointFile) && fs::exists(dir / kCaseFile);
    plan.todo.push_back(i);
  }
  return plan;
}

// study.csv, the failures, and the exit code of the sweep.
int finish(const SweepOptions& opt, const fs::path& out, int stop_signal, std::size_t failed) {
  const auto records = write_study_csv(out);
  fmt::print("{}: {} cases\n", (out / kCsvFile).string(), records.size());
  for (const auto& r : records)
    if (r.status == "failed")
      fmt::print(stderr, "millsim sweep: case {} failed (exit code {}): {}\n", r.id,
                 r.exit_code ? std::to_string(*r.exit_code) : "?", r.message);
  const std::string again =
      fmt::format("millsim sweep {}{}", opt.study_file.string(),
                  opt.out_dir.empty() ? std::string() : " --out " + opt.out_dir.string());
  if (stop_signal != 0) {
    fmt::print(stderr,
               "millsim sweep: interrupted; study.csv holds what is done. Continue with the same "
               "command: {}\n",
               again);
    return kExitInterrupted;
  }
  if (opt.plots) plot(out, opt.tools_dir);
  if (failed > 0) {
    fmt::print(stderr,
               "millsim sweep: {} case(s) failed (status \"failed\" in study.csv); the others are "
               "done. Fix the cause and run `{}` again: only the failed cases run\n",
               failed, again);
    return kExitRuntimeError;
  }
  return kExitOk;
}

}  // namespace

int replot(const fs::path& study_dir, const fs::path& tools_dir) {
  if (!fs::exists(study_dir / kDesignFile))
    throw InputError("--plot-only", study_dir.string(),
                     fmt::format("a study folder (with {} from `millsim sweep`)", kDesignFile));
  const auto records = write_study_csv(study_dir);
  const auto done = std::count_if(records.begin(), records.end(),
                                  [](const CaseRecord& r) { return r.status == "completed"; });
  fmt::print("{}: {} of {} cases completed\n", (study_dir / kCsvFile).string(), done,
             records.size());
  return plot(study_dir, tools_dir);
}

int run_sweep(const SweepOptions& opt) {
  const Study study = load_study(opt.study_file, opt.sets);
  const std::vector<Case> cases = expand(study);
  const int threads = opt.threads_per_case > 0 ? opt.threads_per_case : study.threads_per_case;
  int jobs = opt.jobs >= 0 ? opt.jobs : study.jobs;
  if (jobs == 0)
    jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / threads);
  const fs::path out =
      opt.out_dir.empty() ? fs::path("runs") / "studies" / study.name : opt.out_dir;
  const std::vector<PreparedCase> prepared = prepare_cases(study, cases, opt, out);
  if (opt.dry_run) {
    print_cases(prepared, out);
    return kExitOk;
  }
  write_design(study, cases, prepared, out);
  Plan plan = plan_cases(prepared, out / "cases");
  fmt::print(stderr,
             "millsim sweep: study {} ({}), {} cases: {} done, {} to run ({} to resume), {} at "
             "once with {} thread(s) each; results in {}\n",
             study.name, study.design == Design::full ? "full design" : "one at a time",
             prepared.size(), plan.done, plan.todo.size(),
             std::count(plan.resume.begin(), plan.resume.end(), true), jobs, threads, out.string());
  const fs::path exe = opt.executable.empty() ? self_executable() : opt.executable;
  CasePool pool(prepared, {out / "cases", exe, jobs, threads, plan.done});
  const int stop_signal = pool.run(std::move(plan.todo), std::move(plan.resume));
  return finish(opt, out, stop_signal, pool.failed());
}

}  // namespace millsim::study
