#include "millsim/config/schema.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "millsim/core/error.hpp"

namespace millsim::config {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  return fmt::format("{:g}", v);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string type_text(KeyType t) {
  switch (t) {
    case KeyType::real:
      return "number";
    case KeyType::integer:
      return "integer";
    case KeyType::boolean:
      return "boolean";
    case KeyType::string:
      return "string";
    case KeyType::real_list:
      return "list of numbers";
    case KeyType::integer_list:
      return "list of integers";
  }
  return "?";
}

}  // namespace

Schema& Schema::add(KeySpec spec) {
  if (find(spec.key)) throw Error("internal: schema key defined twice: " + spec.key);
  keys_.push_back(std::move(spec));
  return *this;
}

const KeySpec* Schema::find(const std::string& key) const {
  for (const auto& k : keys_)
    if (k.key == key) return &k;
  return nullptr;
}

bool Schema::is_section(const std::string& prefix) const {
  const std::string p = prefix + ".";
  return std::any_of(keys_.begin(), keys_.end(),
                     [&](const KeySpec& k) { return k.key.compare(0, p.size(), p) == 0; });
}

std::vector<std::string> Schema::sections() const {
  std::vector<std::string> out;
  for (const auto& k : keys_) {
    const std::string s = k.key.substr(0, k.key.rfind('.'));
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  return out;
}

std::string Schema::range_text(const KeySpec& s) const {
  return fmt::format("{}{}, {}{}", s.min_exclusive ? "(" : "[", number_text(s.min),
                     number_text(s.max), s.max_exclusive ? ")" : "]");
}

std::string Schema::suggestion(const std::string& unknown) const {
  std::string best;
  std::size_t best_d = 4;  // only suggest close matches
  for (const auto& k : keys_) {
    std::size_t d = edit_distance(unknown, k.key);
    // Also compare the last component alone: a key put in the wrong section.
    const std::string leaf = k.key.substr(k.key.rfind('.') + 1);
    const std::string uleaf = unknown.substr(unknown.rfind('.') + 1);
    if (leaf == uleaf) d = std::min<std::size_t>(d, 1);
    if (d < best_d) {
      best_d = d;
      best = k.key;
    }
  }
  return best;
}

std::string Schema::markdown() const {
  std::ostringstream md;
  md << preamble_;
  for (const auto& section : sections()) {
    md << "\n## [" << section << "]\n\n| key | type | default | unit | allowed | meaning |\n"
       << "|---|---|---|---|---|---|\n";
    for (const auto& k : keys_) {
      if (k.key.substr(0, k.key.rfind('.')) != section) continue;
      std::string allowed;
      if (!k.choices.empty() && k.type == KeyType::real)
        allowed = fmt::format("{} or `\"{}\"`", range_text(k), fmt::join(k.choices, "\"`, `\""));
      else if (!k.choices.empty())
        allowed = fmt::format("`{}`", fmt::join(k.choices, "`, `"));
      else if (k.type == KeyType::real || k.type == KeyType::integer ||
               k.type == KeyType::real_list || k.type == KeyType::integer_list)
        allowed = range_text(k);
      md << "| `" << k.key.substr(k.key.rfind('.') + 1) << "` | " << type_text(k.type) << " | "
         << (k.default_text.empty() ? "*unset*" : "`" + k.default_text + "`") << " | "
         << (k.unit.empty() ? "-" : k.unit) << " | " << allowed << " | " << k.doc << " |\n";
    }
  }
  return md.str();
}

}  // namespace millsim::config
