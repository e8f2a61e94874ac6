#include "millsim/study/design.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <sstream>

#include "millsim/config/schema.hpp"
#include "millsim/core/error.hpp"
#include "millsim/io/files.hpp"

namespace millsim::study {

namespace {

constexpr int kMaxThreads = 1024;
constexpr int kMaxJobs = 1024;
constexpr long long kMaxRangeCount = 1000;

// "key (study.toml:12)": where a value was given.
std::string where(const std::string& key, const toml::node& node,
                  const std::filesystem::path& file) {
  const auto& src = node.source();
  if (src.begin.line == 0) return key;
  return fmt::format("{} ({}:{})", key, file.filename().string(), src.begin.line);
}

// A number as TOML text that reads back to the same double and stays a float.
std::string float_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// A value as TOML text (the form --set reads).
std::string toml_text(const toml::node& node) {
  if (const auto* f = node.as_floating_point()) return float_text(f->get());
  // A basic (double-quoted) string: JSON's escapes are TOML's.
  if (const auto* str = node.as_string()) return nlohmann::json(str->get()).dump();
  if (const auto* a = node.as_array()) {
    std::vector<std::string> items;
    for (const auto& item : *a) items.push_back(toml_text(item));
    return fmt::format("[{}]", fmt::join(items, ", "));
  }
  std::ostringstream os;
  node.visit([&](auto&& v) {
    if constexpr (!toml::is_table<decltype(v)> && !toml::is_array<decltype(v)>) os << v;
  });
  return os.str();
}

std::string value_text(const toml::node& node) {
  if (node.is_table()) return fmt::format("{{table with {} keys}}", node.as_table()->size());
  return toml_text(node);
}

// Keeps a case id a plain file name: letters, digits and ._+-= stay, the rest becomes '_'.
std::string id_safe(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' ||
                    c == '+' || c == '-' || c == '=';
    out.push_back(ok ? c : '_');
  }
  return out;
}

std::string leaf(const std::string& key) {
  return key.substr(key.rfind('.') + 1);
}

// The keys of a table, each checked against the allowed ones.
void check_keys(const toml::table& t, const std::string& section,
                const std::vector<std::string>& allowed, const std::filesystem::path& file) {
  for (const auto& [k, node] : t) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw InputError(where(section + "." + key, node, file), value_text(node),
                       fmt::format("a known key of [{}]: {}; see docs/studies.md", section,
                                   fmt::join(allowed, ", ")));
  }
}

const toml::node* find(const toml::table& t, const std::string& key) {
  return t.get(key);
}

std::string get_string(const toml::table& t, const std::string& section, const std::string& key,
                       const std::filesystem::path& file, const std::vector<std::string>& choices,
                       const std::string& fallback) {
  const toml::node* n = find(t, key);
  if (!n) return fallback;
  const std::string name = where(section + "." + key, *n, file);
  const auto* s = n->as_string();
  if (!s) throw InputError(name, value_text(*n), "a string");
  const std::string v = s->get();
  if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end())
    throw InputError(name, value_text(*n),
                     fmt::format("one of \"{}\"", fmt::join(choices, "\", \"")));
  if (v.empty()) throw InputError(name, value_text(*n), "a non-empty string");
  return v;
}

long long get_integer(const toml::table& t, const std::string& section, const std::string& key,
                      const std::filesystem::path& file, long long min, long long max,
                      long long fallback) {
  const toml::node* n = find(t, key);
  if (!n) return fallback;
  const std::string name = where(section + "." + key, *n, file);
  const auto* i = n->as_integer();
  if (!i) throw InputError(name, value_text(*n), fmt::format("an integer in [{}, {}]", min, max));
  if (i->get() < min || i->get() > max)
    throw InputError(name, value_text(*n), fmt::format("an integer in [{}, {}]", min, max));
  return i->get();
}

double get_number(const toml::table& t, const std::string& section, const std::string& key,
                  const std::filesystem::path& file) {
  const toml::node* n = find(t, key);
  if (!n) throw InputError(section + "." + key, "(not set)", "a number: this key is required");
  const std::string name = where(section + "." + key, *n, file);
  const auto v = n->value<double>();
  if (!n->is_number() || !v || !std::isfinite(*v))
    throw InputError(name, value_text(*n), "a finite number");
  return *v;
}

// A scalar or list value of a varied key.
Level level_of(const toml::node& node, const std::string& name) {
  if (node.is_table())
    throw InputError(name, value_text(node), "a number, string, boolean or list");
  Level l;
  l.toml = toml_text(node);
  if (const auto* s = node.as_string())
    l.label = s->get();
  else
    l.label = l.toml;
  if (node.is_number()) l.number = node.value<double>();
  if (const auto* b = node.as_boolean()) l.number = b->get() ? 1.0 : 0.0;
  return l;
}

// A "base" level: a scenario file relative to the study file's folder.
Level base_level(const toml::node& node, const std::string& name,
                 const std::filesystem::path& study_dir) {
  const auto* s = node.as_string();
  if (!s) throw InputError(name, value_text(node), "a scenario file name (a string)");
  const std::filesystem::path p = (study_dir / s->get()).lexically_normal();
  if (!std::filesystem::is_regular_file(p))
    throw InputError(name, value_text(node),
                     "an existing scenario file (relative to the study file's folder): " +
                         p.string() + " is not one");
  Level l;
  l.toml = p.string();
  l.label = std::filesystem::path(s->get()).stem().string();
  return l;
}

void check_scenario_key(const std::string& key, const std::string& name, const std::string& value) {
  const auto& schema = config::scenario_schema();
  if (schema.find(key)) return;
  const std::string hint = schema.suggestion(key);
  throw InputError(name, value,
                   "a scenario key" +
                       (hint.empty() ? std::string() : " (did you mean " + hint + "?)") +
                       "; see `millsim keys`");
}

// [set]: every leaf, dotted through nested tables, as "key=value".
void flatten_set(const toml::table& t, const std::string& prefix, const std::filesystem::path& file,
                 std::vector<std::string>& out, std::vector<std::string>& keys) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + k.str().data();
    if (const auto* sub = node.as_table()) {
      flatten_set(*sub, key, file, out, keys);
      continue;
    }
    check_scenario_key(key, where("set." + key, node, file), value_text(node));
    out.push_back(key + "=" + toml_text(node));
    keys.push_back(key);
  }
}

std::string key_of(const std::string& assignment) {
  std::string key = assignment.substr(0, assignment.find('='));
  while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
  return key;
}

}  // namespace

const std::vector<std::string>& default_results() {
  // Those a run does not write (the pulp's share in a dry mill) are left out of the plots.
  static const std::vector<std::string> keys = {
      "power_net_W",        "torque_mean_Nm",       "torque_std_Nm",        "toe_angle_deg",
      "shoulder_angle_deg", "torque_pulp_share_Nm", "power_model_morrell_W"};
  return keys;
}

std::vector<double> range_values(double start, double stop, int count, bool log) {
  std::vector<double> v;
  if (count < 1) return v;
  if (count == 1) return {start};
  for (int i = 0; i < count; ++i) {
    const double f = static_cast<double>(i) / (count - 1);
    const double x = log ? std::exp(std::log(start) + f * (std::log(stop) - std::log(start)))
                         : start + f * (stop - start);
    // 12 significant digits: 0.3, not the 0.30000000000000004 of the arithmetic, in case ids,
    // scenarios and plots.
    v.push_back(std::stod(fmt::format("{:.12g}", x)));
  }
  v.back() = stop;  // exactly the end point the user wrote
  return v;
}

namespace {

// The levels of `range = {start, stop, count, scale}`.
std::vector<Level> range_levels(const toml::node& range, const std::string& section,
                                const std::string& key, const std::filesystem::path& file) {
  std::vector<Level> levels;
  const auto* rt = range.as_table();
  const std::string rs = section + ".range";
  if (!rt)
    throw InputError(where(rs, range, file), value_text(range),
                     "a table {start = , stop = , count = , scale = \"linear\"|\"log\"}");
  check_keys(*rt, rs, {"start", "stop", "count", "scale"}, file);
  const double start = get_number(*rt, rs, "start", file);
  const double stop = get_number(*rt, rs, "stop", file);
  if (!rt->get("count"))
    throw InputError(rs + ".count", "(not set)", "an integer >= 2: this key is required");
  const auto count = get_integer(*rt, rs, "count", file, 2, kMaxRangeCount, 2);
  const bool log = get_string(*rt, rs, "scale", file, {"linear", "log"}, "linear") == "log";
  if (log && !(start > 0 && stop > 0))
    throw InputError(where(rs, range, file), value_text(range),
                     "start > 0 and stop > 0 for scale = \"log\"");
  if (start == stop) throw InputError(where(rs, range, file), value_text(range), "start != stop");
  const auto* spec = config::scenario_schema().find(key);
  const bool integer = spec && spec->type == config::KeyType::integer;
  for (const double x : range_values(start, stop, static_cast<int>(count), log)) {
    Level l;
    l.number = integer ? std::round(x) : x;
    l.toml = integer ? fmt::format("{}", static_cast<long long>(*l.number)) : float_text(x);
    l.label = integer ? l.toml : fmt::format("{:.6g}", x);
    levels.push_back(l);
  }
  return levels;
}

// One [[vary]] entry.
Factor parse_factor(const toml::node& entry, const std::string& section, Design design,
                    const std::vector<std::string>& varied, const std::filesystem::path& file) {
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();
  const toml::table& vt = *entry.as_table();
  check_keys(vt, section, {"key", "values", "range", "baseline"}, file);
  Factor f;
  f.key = get_string(vt, section, "key", file, {}, "");
  if (f.key.empty())
    throw InputError(where(section, entry, file), "(no key)",
                     "`key = \"section.name\"`: the scenario key to vary, or \"base\"");
  const bool is_base = f.key == kBaseKey;
  if (!is_base)
    check_scenario_key(f.key, where(section + ".key", *vt.get("key"), file), '"' + f.key + '"');
  if (std::find(varied.begin(), varied.end(), f.key) != varied.end())
    throw InputError(where(section + ".key", *vt.get("key"), file), '"' + f.key + '"',
                     "a key not varied by another [[vary]] entry");
  const auto* values = vt.get("values");
  const auto* range = vt.get("range");
  if ((values != nullptr) == (range != nullptr))
    throw InputError(where(section, entry, file), f.key,
                     "exactly one of `values = [...]` and `range = {start, stop, count}`");
  if (values) {
    const std::string name = where(section + ".values", *values, file);
    const auto* list = values->as_array();
    if (!list || list->empty()) throw InputError(name, value_text(*values), "a non-empty list");
    for (const auto& item : *list)
      f.levels.push_back(is_base ? base_level(item, name, dir) : level_of(item, name));
  } else {
    if (is_base)
      throw InputError(where(section + ".range", *range, file), value_text(*range),
                       "`values = [\"file.toml\", ...]` for key \"base\"");
    f.levels = range_levels(*range, section, f.key, file);
  }
  for (std::size_t i = 0; i < f.levels.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (f.levels[i].toml == f.levels[j].toml ||
          id_safe(f.levels[i].label) == id_safe(f.levels[j].label))
        throw InputError(where(section, entry, file), f.levels[i].toml,
                         fmt::format("distinct values of {} (this one is given twice)", f.key));
  if (const auto* b = vt.get("baseline")) {
    const std::string name = where(section + ".baseline", *b, file);
    if (design != Design::one_at_a_time)
      throw InputError(name, value_text(*b), "no baseline: it is for design = \"one-at-a-time\"");
    f.baseline = is_base ? base_level(*b, name, dir) : level_of(*b, name);
  }
  return f;
}

// [set], then the command line's --set: the keys every case fixes.
void add_fixed_keys(const toml::table& root, const std::vector<std::string>& sets,
                    const std::vector<std::string>& varied, const std::filesystem::path& file,
                    Study& s) {
  std::vector<std::string> fixed_keys;
  if (const auto* set = root.get("set")) {
    if (!set->is_table())
      throw InputError(where("set", *set, file), value_text(*set),
                       "a table of scenario keys and values");
    flatten_set(*set->as_table(), "", file, s.fixed, fixed_keys);
  }
  for (const auto& a : sets) {
    if (a.find('=') == std::string::npos || a.find('=') == 0)
      throw InputError("--set", a, "key=value, e.g. --set analysis.settling_time_s=1");
    check_scenario_key(key_of(a), "--set " + key_of(a), a.substr(a.find('=') + 1));
    s.fixed.push_back(a);
    fixed_keys.push_back(key_of(a));
  }
  for (const auto& k : fixed_keys)
    if (std::find(varied.begin(), varied.end(), k) != varied.end())
      throw InputError("set." + k, "(fixed)",
                       "a key that is either fixed ([set], --set) or varied ([[vary]]), not both");
}

}  // namespace

Study parse_study(const std::string& toml_text_in, const std::filesystem::path& file,
                  const std::vector<std::string>& sets) {
  toml::table root;
  try {
    root = toml::parse(toml_text_in, file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}", file.filename().string(), e.source().begin.line),
                     "(TOML syntax)", std::string(e.description()));
  }
  check_keys(root, "(top level)", {"study", "set", "vary"}, file);
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();

  Study s;
  s.file = file;
  const auto* st = root.get("study");
  if (!st) throw InputError("study", "(not set)", "a [study] table with at least `base`");
  if (!st->is_table()) throw InputError(where("study", *st, file), value_text(*st), "a table");
  const toml::table& t = *st->as_table();
  check_keys(t, "study", {"name", "base", "design", "jobs", "threads_per_case", "results"}, file);
  s.name = get_string(t, "study", "name", file, {}, file.stem().string());
  if (!t.get("name")) s.name = id_safe(s.name);  // from the file name: made a folder name
  if (id_safe(s.name) != s.name)
    throw InputError(where("study.name", *t.get("name"), file), '"' + s.name + '"',
                     "a folder name: letters, digits and . _ + - = only");
  const std::string base = get_string(t, "study", "base", file, {}, "");
  const std::string design =
      get_string(t, "study", "design", file, {"full", "one-at-a-time"}, "full");
  s.design = design == "full" ? Design::full : Design::one_at_a_time;
  s.jobs = static_cast<int>(get_integer(t, "study", "jobs", file, 0, kMaxJobs, 0));
  s.threads_per_case =
      static_cast<int>(get_integer(t, "study", "threads_per_case", file, 1, kMaxThreads, 1));
  if (const auto* r = t.get("results")) {
    const std::string name = where("study.results", *r, file);
    const auto* arr = r->as_array();
    if (!arr || arr->empty())
      throw InputError(name, value_text(*r), "a non-empty list of summary.json key names");
    for (const auto& item : *arr) {
      if (!item.is_string())
        throw InputError(name, value_text(*r), "a list of summary.json key names (strings)");
      s.results.push_back(item.as_string()->get());
    }
  } else {
    s.results = default_results();
  }

  // [[vary]]
  std::vector<std::string> varied;
  if (const auto* v = root.get("vary")) {
    const auto* arr = v->as_array();
    if (!arr || !arr->is_array_of_tables())
      throw InputError(where("vary", *v, file), value_text(*v),
                       "[[vary]] tables, each with `key` and `values` or `range`");
    for (const auto& entry : *arr) {
      const std::string section = fmt::format("vary[{}]", s.factors.size());
      Factor f = parse_factor(entry, section, s.design, varied, file);
      varied.push_back(f.key);
      s.factors.push_back(std::move(f));
    }
  }
  if (s.factors.empty())
    throw InputError("vary", "(none)", "at least one [[vary]] entry with `key` and `values`");

  const bool base_varied = std::find(varied.begin(), varied.end(), kBaseKey) != varied.end();
  if (base.empty() && !(base_varied && s.design == Design::full))
    throw InputError("study.base", "(not set)",
                     "the base scenario file, relative to the study file (required unless a "
                     "[[vary]] entry with key = \"base\" gives the scenarios in a full design)");
  if (!base.empty()) {
    s.base = (dir / base).lexically_normal();
    if (!std::filesystem::is_regular_file(s.base))
      throw InputError(where("study.base", *t.get("base"), file), '"' + base + '"',
                       "an existing scenario file (relative to the study file's folder): " +
                           s.base.string() + " is not one");
  }

  add_fixed_keys(root, sets, varied, file, s);
  return s;
}

Study load_study(const std::filesystem::path& file, const std::vector<std::string>& sets) {
  if (!std::filesystem::is_regular_file(file))
    throw InputError("study", file.string(), "a readable study file (TOML)");
  return parse_study(io::read_file(file), file, sets);
}

std::vector<Case> expand(const Study& study) {
  // Each case as the level index of every factor (-1: not varied here, at its baseline).
  std::vector<std::vector<int>> combos;
  const std::size_t n = study.factors.size();
  if (study.design == Design::full) {
    std::size_t total = 1;
    for (const auto& f : study.factors) total *= f.levels.size();
    for (std::size_t c = 0; c < total; ++c) {
      std::vector<int> idx(n, 0);
      std::size_t rest = c;  // mixed-radix digits, the last factor the fastest
      for (std::size_t k = n; k-- > 0;) {
        idx[k] = static_cast<int>(rest % study.factors[k].levels.size());
        rest /= study.factors[k].levels.size();
      }
      combos.push_back(idx);
    }
  } else {
    for (std::size_t f = 0; f < n; ++f)
      for (std::size_t l = 0; l < study.factors[f].levels.size(); ++l) {
        std::vector<int> idx(n, -1);
        idx[f] = static_cast<int>(l);
        combos.push_back(idx);
      }
  }
  const int width = std::max<int>(3, static_cast<int>(std::to_string(combos.size() - 1).size()));
  std::vector<Case> cases;
  for (std::size_t c = 0; c < combos.size(); ++c) {
    Case cs;
    cs.level = combos[c];
    cs.base = study.base;
    cs.overrides = study.fixed;
    std::vector<std::string> parts;
    for (std::size_t f = 0; f < n; ++f) {
      const Factor& fac = study.factors[f];
      const Level* l =
          cs.level[f] >= 0 ? &fac.levels[cs.level[f]] : (fac.baseline ? &*fac.baseline : nullptr);
      if (cs.level[f] >= 0) parts.push_back(id_safe(leaf(fac.key) + "=" + l->label));
      if (!l) continue;
      if (fac.key == kBaseKey)
        cs.base = l->toml;
      else
        cs.overrides.push_back(fac.key + "=" + l->toml);
    }
    cs.id = fmt::format("{:0{}}-{}", c, width, fmt::join(parts, ","));
    cases.push_back(std::move(cs));
  }
  return cases;
}

nlohmann::json design_json(const Study& study, const std::vector<Case>& cases,
                           const std::vector<std::vector<std::string>>& resolved) {
  nlohmann::json j;
  j["name"] = study.name;
  j["study_file"] = study.file.string();
  j["base"] = study.base.string();
  j["design"] = study.design == Design::full ? "full" : "one-at-a-time";
  j["threads_per_case"] = study.threads_per_case;
  j["results"] = study.results;
  j["fixed"] = study.fixed;
  j["factors"] = nlohmann::json::array();
  for (const auto& f : study.factors) {
    nlohmann::json fj;
    fj["key"] = f.key;
    fj["labels"] = nlohmann::json::array();
    for (const auto& l : f.levels) fj["labels"].push_back(l.label);
    if (f.baseline) fj["baseline"] = f.baseline->label;
    j["factors"].push_back(fj);
  }
  j["cases"] = nlohmann::json::array();
  for (std::size_t c = 0; c < cases.size(); ++c) {
    nlohmann::json cj;
    cj["id"] = cases[c].id;
    cj["base"] = cases[c].base.string();
    cj["overrides"] = cases[c].overrides;
    cj["level"] = cases[c].level;
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t f = 0; f < study.factors.size(); ++f)
      values[study.factors[f].key] =
          c < resolved.size() && f < resolved[c].size() ? resolved[c][f] : std::string();
    cj["values"] = values;
    j["cases"].push_back(cj);
  }
  return j;
}

}  // namespace millsim::study
