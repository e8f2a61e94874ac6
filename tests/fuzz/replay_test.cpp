// Hostile input in CI: every seed file of tests/fuzz/corpus/<target>/ and thousands of
// deterministic mutations of them go through each parser in-process. Only millsim::Error may
// come out; every input must finish within a time bound (a watchdog aborts on a hang) and, in an
// unsanitized build, within an address-space limit (unbounded allocation shows as bad_alloc).
// A failing input is written to fuzz-findings/ in the working folder to be replayed or added to
// the corpus. MILLSIM_FUZZ_MUTATIONS (mutations per target) and MILLSIM_FUZZ_SEED change the run.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <typeinfo>
#include <vector>

#include "fuzz_targets.hpp"
#include "millsim/core/error.hpp"
#include "mutator.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define MILLSIM_FUZZ_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define MILLSIM_FUZZ_SANITIZED 1
#endif

namespace {

namespace fs = std::filesystem;
using millsim::fuzz::Target;

constexpr std::size_t kDefaultMutations = 20000;
// Seconds one input may take. Parsing a few kilobytes takes milliseconds, so anything near this
// is a hang; it is generous because sanitized builds run an order of magnitude slower.
constexpr double kDefaultInputTimeout_s = 10.0;

double env_number(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtod(v, nullptr) : fallback;
}

fs::path save_finding(const Target& target, const std::string& input) {
  const fs::path dir = "fuzz-findings";
  std::error_code ec;
  fs::create_directories(dir, ec);
  const fs::path file =
      dir / (std::string(target.name) + "-" + std::to_string(std::hash<std::string>{}(input)));
  std::ofstream(file, std::ios::binary)
      .write(input.data(), static_cast<std::streamsize>(input.size()));
  return fs::absolute(file);
}

// Aborts the process when one input runs longer than the bound, after saving it.
class Watchdog {
 public:
  explicit Watchdog(double timeout_s)
      : timeout_(
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s))),
        thread_([this] { watch(); }) {}
  ~Watchdog() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void arm(const Target& target, const std::string& input) {
    std::lock_guard lock(mutex_);
    target_ = &target;
    input_ = &input;
    deadline_ = Clock::now() + timeout_;
    wake_.notify_all();
  }
  void disarm() {
    std::lock_guard lock(mutex_);
    input_ = nullptr;
  }

 private:
  using Clock = std::chrono::steady_clock;
  void watch() {
    std::unique_lock lock(mutex_);
    while (!stop_) {
      if (!input_) {
        wake_.wait(lock);
        continue;
      }
      const auto deadline = deadline_;
      if (wake_.wait_until(lock, deadline) == std::cv_status::timeout && input_ &&
          deadline_ == deadline) {
        const fs::path file = save_finding(*target_, *input_);
        std::fprintf(
            stderr,
            "FUZZ FINDING: target %s: an input ran longer than %.1f s (hang); saved to %s\n",
            std::string(target_->name).c_str(), std::chrono::duration<double>(timeout_).count(),
            file.c_str());
        std::fflush(stderr);
        std::_Exit(EXIT_FAILURE);
      }
    }
  }
  Clock::duration timeout_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  const Target* target_ = nullptr;
  const std::string* input_ = nullptr;
  Clock::time_point deadline_;
  std::thread thread_;
};

// Address space for the whole test process in unsanitized builds (sanitizers reserve terabytes of
// shadow memory): a parser that allocates from a count it read, instead of from the input's
// size, fails here with std::bad_alloc, which the test reports.
void limit_address_space() {
#ifndef MILLSIM_FUZZ_SANITIZED
  constexpr rlim_t kAddressSpaceLimitBytes = rlim_t{4} << 30;
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) == 0 &&
      (limit.rlim_cur == RLIM_INFINITY || limit.rlim_cur > kAddressSpaceLimitBytes)) {
    limit.rlim_cur = kAddressSpaceLimitBytes;
    setrlimit(RLIMIT_AS, &limit);
  }
#endif
}

std::vector<std::string> load_corpus(const Target& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(MILLSIM_FUZZ_CORPUS_DIR) / std::string(target.name);
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());  // a fixed order: the mutations depend on it
  std::vector<std::string> corpus;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    corpus.push_back(s.str());
  }
  return corpus;
}

class FuzzReplay : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    millsim::fuzz::quiet_logging();
    limit_address_space();
    target_ = &millsim::fuzz::target(GetParam());
    corpus_ = load_corpus(*target_);
    ASSERT_FALSE(corpus_.empty()) << "no seed files in tests/fuzz/corpus/" << GetParam();
  }

  // Runs one input; records a failure (and saves the input) if anything but millsim::Error
  // escapes. Returns false after a finding.
  bool check(const std::string& input, Watchdog& watchdog, const std::string& label) {
    std::string escaped;
    const auto start = std::chrono::steady_clock::now();
    watchdog.arm(*target_, input);
    try {
      target_->run(input);
      ++accepted_;
    } catch (const millsim::Error&) {
      ++refused_;  // the expected outcome for a bad input: a clear error
    } catch (const std::exception& e) {
      escaped = std::string(typeid(e).name()) + ": " + e.what();
    } catch (...) {
      escaped = "an exception not derived from std::exception";
    }
    watchdog.disarm();
    slowest_s_ =
        std::max(slowest_s_,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (escaped.empty()) return true;
    const fs::path file = save_finding(*target_, input);
    ADD_FAILURE() << "target " << target_->name << ", " << label << ": " << escaped
                  << " escaped (only millsim::Error may); input saved to " << file;
    return false;
  }

  const Target* target_ = nullptr;
  std::vector<std::string> corpus_;
  double slowest_s_ = 0.0;
  std::size_t accepted_ = 0, refused_ = 0;
};

TEST_P(FuzzReplay, SeedCorpus) {
  Watchdog watchdog(env_number("MILLSIM_FUZZ_INPUT_TIMEOUT_S", kDefaultInputTimeout_s));
  for (std::size_t i = 0; i < corpus_.size(); ++i)
    check(corpus_[i], watchdog, "seed " + std::to_string(i));
  // The valid seeds must parse: a harness that refuses everything would test nothing.
  EXPECT_GT(accepted_, 0U) << "no seed of " << GetParam() << " was accepted";
  std::printf("%s: %zu seeds, %zu accepted, %zu refused, slowest %.3f s\n", GetParam().c_str(),
              corpus_.size(), accepted_, refused_, slowest_s_);
}

TEST_P(FuzzReplay, Mutations) {
  const auto count =
      static_cast<std::size_t>(env_number("MILLSIM_FUZZ_MUTATIONS", kDefaultMutations));
  const auto seed = static_cast<std::uint64_t>(env_number("MILLSIM_FUZZ_SEED", 1));
  Watchdog watchdog(env_number("MILLSIM_FUZZ_INPUT_TIMEOUT_S", kDefaultInputTimeout_s));
  millsim::fuzz::Mutator mutator(seed ^ std::hash<std::string>{}(GetParam()), target_->dictionary(),
                                 corpus_);
  std::size_t findings = 0;
  for (std::size_t i = 0; i < count && findings < 10; ++i) {
    const std::string input = mutator.mutate(corpus_[i % corpus_.size()]);
    if (!check(input, watchdog, "mutation " + std::to_string(i))) ++findings;
  }
  std::printf("%s: %zu mutations, %zu accepted, %zu refused, slowest input %.3f s\n",
              GetParam().c_str(), count, accepted_, refused_, slowest_s_);
}

// Every target has seeds and every seed folder a target (a new parser cannot be forgotten).
TEST(FuzzCorpus, FoldersMatchTargets) {
  std::vector<std::string> names, folders;
  for (const auto& t : millsim::fuzz::targets()) names.emplace_back(t.name);
  for (const auto& entry : fs::directory_iterator(MILLSIM_FUZZ_CORPUS_DIR))
    if (entry.is_directory()) folders.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  std::sort(folders.begin(), folders.end());
  EXPECT_EQ(names, folders);
}

std::vector<std::string> target_names() {
  std::vector<std::string> names;
  for (const auto& t : millsim::fuzz::targets()) names.emplace_back(t.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Parsers, FuzzReplay, ::testing::ValuesIn(target_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
