#include "millsim/config/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "millsim/core/error.hpp"

namespace millsim::config {

namespace {

std::string type_name(KeyType t) {
  switch (t) {
    case KeyType::real:
      return "a number";
    case KeyType::integer:
      return "an integer";
    case KeyType::boolean:
      return "true or false";
    case KeyType::string:
      return "a string";
    case KeyType::real_list:
      return "a list of numbers";
    case KeyType::integer_list:
      return "a list of integers";
  }
  return "?";
}

std::string node_text(const toml::node& node) {
  std::ostringstream os;
  if (const auto* s = node.as_string())
    os << '"' << s->get() << '"';
  else if (const auto* f = node.as_floating_point())
    os << fmt::format("{}", f->get());  // shortest text that reads back to the same number
  else if (const auto* arr = node.as_array())
    os << *arr;
  else if (const auto* t = node.as_table())
    os << "{table with " << t->size() << " keys}";
  else
    node.visit([&](auto&& v) {
      if constexpr (!toml::is_table<decltype(v)> && !toml::is_array<decltype(v)>) os << v;
    });
  return os.str();
}

std::string location(const toml::node& node, const std::filesystem::path& source) {
  const auto& src = node.source();
  if (src.begin.line == 0) return "";
  return fmt::format(" ({}:{})", source.filename().string(), src.begin.line);
}

bool number_of(const toml::node& node, double& out) {
  if (const auto* f = node.as_floating_point()) {
    out = f->get();
    return true;
  }
  if (const auto* i = node.as_integer()) {
    out = static_cast<double>(i->get());
    return true;
  }
  return false;
}

void check_range(const Schema& schema, const KeySpec& spec, double v, const std::string& text) {
  const bool below = spec.min_exclusive ? !(v > spec.min) : !(v >= spec.min);
  const bool above = spec.max_exclusive ? !(v < spec.max) : !(v <= spec.max);
  if (!std::isfinite(v) || below || above)
    throw InputError(spec.key, text,
                     fmt::format("a value in {}{}", schema.range_text(spec),
                                 spec.unit.empty() || spec.unit == "-" ? "" : " " + spec.unit));
}

// What a number key that also takes words expects: "a number in [0, 1e+06] s or \"auto\"".
std::string number_or_word(const Schema& schema, const KeySpec& spec) {
  return fmt::format("a number in {}{} or \"{}\"", schema.range_text(spec),
                     spec.unit.empty() || spec.unit == "-" ? "" : " " + spec.unit,
                     fmt::join(spec.choices, "\", \""));
}

// Inserts `key = value` into the table, creating sub-tables; the value is TOML text or a string.
void apply_override(toml::table& root, const std::string& assignment, const Schema& schema) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", assignment, "key=value, e.g. --set drive.fraction_of_critical=0.8");
  std::string key = assignment.substr(0, eq);
  std::string value = assignment.substr(eq + 1);
  while (!key.empty() && std::isspace(static_cast<unsigned char>(key.back()))) key.pop_back();
  const KeySpec* spec = schema.find(key);
  if (!spec) {
    const std::string hint = schema.suggestion(key);
    throw InputError(key, value,
                     "a known key" +
                         (hint.empty() ? std::string() : " (did you mean " + hint + "?)") +
                         "; see docs/input-reference.md");
  }
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("v", value);  // a bare word is a string
  }
  toml::table* t = &root;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    const std::string part = key.substr(start, dot - start);
    auto* child = t->get(part);
    if (!child) {
      t->insert(part, toml::table{});
      child = t->get(part);
    }
    if (!child->is_table()) throw InputError(key, value, "a key inside table " + part);
    t = child->as_table();
    start = dot + 1;
  }
  t->insert_or_assign(key.substr(start), *parsed.get("v"));
}

}  // namespace

const Config::Value& Config::get(const std::string& key, KeyType type) const {
  const auto it = values_.find(key);
  if (it == values_.end())
    throw InputError(key, "(not set)", "a value: this key has no default and must be given");
  if (it->second.type != type) throw Error("internal: key " + key + " read with the wrong type");
  return it->second;
}

double Config::real(const std::string& key) const {
  const Value& v = get(key, KeyType::real);
  if (!v.string.empty()) throw Error("internal: key " + key + " holds \"" + v.string + "\"");
  return v.real;
}
const std::string& Config::word(const std::string& key) const {
  return get(key, KeyType::real).string;
}
long long Config::integer(const std::string& key) const {
  return get(key, KeyType::integer).integer;
}
bool Config::boolean(const std::string& key) const {
  return get(key, KeyType::boolean).boolean;
}
const std::string& Config::string(const std::string& key) const {
  return get(key, KeyType::string).string;
}
std::vector<double> Config::reals(const std::string& key) const {
  return get(key, KeyType::real_list).reals;
}
std::vector<long long> Config::integers(const std::string& key) const {
  return get(key, KeyType::integer_list).integers;
}
bool Config::is_set(const std::string& key) const {
  const auto it = values_.find(key);
  return it != values_.end() && it->second.from_user;
}
bool Config::has_value(const std::string& key) const {
  return values_.count(key) > 0;
}
std::string Config::text_of(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? "" : it->second.text;
}

Config parse_config(const std::string& toml_text, const std::filesystem::path& source,
                    const std::vector<std::string>& overrides, const Schema& schema) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source.string());
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}", source.filename().string(), e.source().begin.line),
                     "(TOML syntax)", std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(root, o, schema);

  Config cfg;
  cfg.source_ = source;
  // Walk the document: every leaf must be a known key with the right type and range.
  std::function<void(const toml::table&, const std::string&)> walk =
      [&](const toml::table& t, const std::string& prefix) {
        for (const auto& [k, node] : t) {
          const std::string key =
              prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
          const KeySpec* spec = schema.find(key);
          if (node.is_table()) {
            if (spec || !schema.is_section(key)) {
              const std::string hint = schema.suggestion(key);
              throw InputError(
                  key + location(node, source), node_text(node),
                  spec ? type_name(spec->type)
                       : "a known section" +
                             (hint.empty() ? std::string() : " (did you mean " + hint + "?)") +
                             "; see docs/input-reference.md");
            }
            walk(*node.as_table(), key);
            continue;
          }
          if (!spec) {
            const std::string hint = schema.suggestion(key);
            throw InputError(key + location(node, source), node_text(node),
                             "a known key" +
                                 (hint.empty() ? std::string() : " (did you mean " + hint + "?)") +
                                 "; see docs/input-reference.md");
          }
          Config::Value v;
          v.type = spec->type;
          v.from_user = true;
          v.text = node_text(node);
          const std::string where = key + location(node, source);
          switch (spec->type) {
            case KeyType::real:
              // A number key with choices also takes those words (e.g. "auto").
              if (const auto* s = node.as_string(); s && !spec->choices.empty()) {
                if (std::find(spec->choices.begin(), spec->choices.end(), s->get()) ==
                    spec->choices.end())
                  throw InputError(where, v.text, number_or_word(schema, *spec));
                v.string = s->get();
                break;
              }
              if (!number_of(node, v.real))
                throw InputError(
                    where, v.text,
                    spec->choices.empty() ? type_name(spec->type) : number_or_word(schema, *spec));
              check_range(schema, *spec, v.real, v.text);
              break;
            case KeyType::integer: {
              const auto* i = node.as_integer();
              if (!i) throw InputError(where, v.text, type_name(spec->type));
              v.integer = i->get();
              check_range(schema, *spec, static_cast<double>(v.integer), v.text);
              break;
            }
            case KeyType::boolean: {
              const auto* b = node.as_boolean();
              if (!b) throw InputError(where, v.text, type_name(spec->type));
              v.boolean = b->get();
              break;
            }
            case KeyType::string: {
              const auto* s = node.as_string();
              if (!s) throw InputError(where, v.text, type_name(spec->type));
              v.string = s->get();
              if (!spec->choices.empty() && std::find(spec->choices.begin(), spec->choices.end(),
                                                      v.string) == spec->choices.end())
                throw InputError(
                    where, v.text,
                    "one of " + fmt::format("\"{}\"", fmt::join(spec->choices, "\", \"")));
              break;
            }
            case KeyType::real_list:
            case KeyType::integer_list: {
              const auto* arr = node.as_array();
              if (!arr) throw InputError(where, v.text, type_name(spec->type));
              for (const auto& item : *arr) {
                if (spec->type == KeyType::real_list) {
                  double x = 0;
                  if (!number_of(item, x)) throw InputError(where, v.text, type_name(spec->type));
                  check_range(schema, *spec, x, node_text(item));
                  v.reals.push_back(x);
                } else {
                  const auto* i = item.as_integer();
                  if (!i) throw InputError(where, v.text, type_name(spec->type));
                  check_range(schema, *spec, static_cast<double>(i->get()), node_text(item));
                  v.integers.push_back(i->get());
                }
              }
              break;
            }
          }
          cfg.values_[key] = std::move(v);
        }
      };
  walk(root, "");

  // Defaults for everything not given.
  for (const auto& spec : schema.keys()) {
    if (cfg.values_.count(spec.key) || spec.default_text.empty()) continue;
    Config inner =
        parse_config(spec.key + " = " + spec.default_text, "(default)", {}, Schema().add(spec));
    Config::Value v = inner.values_.at(spec.key);
    v.from_user = false;
    cfg.values_[spec.key] = std::move(v);
  }
  std::ostringstream canon;
  for (const auto& [k, v] : cfg.values_) canon << k << " = " << v.text << "\n";
  cfg.canonical_ = canon.str();
  return cfg;
}

Config load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                   const Schema& schema) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("scenario", file.string(), "a readable TOML file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), file, overrides, schema);
}

}  // namespace millsim::config
