#include "millsim/dem/contact_law_registry.hpp"

#include <fmt/format.h>

#include "millsim/core/error.hpp"

namespace millsim::dem {

// The registered laws, each defined in its own file in dem/laws/. Registration order is the order
// of the schema's choices and of the input reference.
namespace laws {
extern const NormalLawSpec kNormalHertz, kNormalLinear, kNormalTsuji;
extern const TangentialLawSpec kTangentialMindlin;
extern const RollingLawSpec kRollingEpsd, kRollingNone;
}  // namespace laws

const std::vector<const NormalLawSpec*>& normal_laws() {
  static const std::vector<const NormalLawSpec*> all = {
      &laws::kNormalHertz,
      &laws::kNormalLinear,
      &laws::kNormalTsuji,
  };
  return all;
}

const std::vector<const TangentialLawSpec*>& tangential_laws() {
  static const std::vector<const TangentialLawSpec*> all = {
      &laws::kTangentialMindlin,
  };
  return all;
}

const std::vector<const RollingLawSpec*>& rolling_laws() {
  static const std::vector<const RollingLawSpec*> all = {
      &laws::kRollingEpsd,
      &laws::kRollingNone,
  };
  return all;
}

namespace {

template <class Spec>
std::vector<std::string> names_of(const std::vector<const Spec*>& all) {
  std::vector<std::string> names;
  for (const Spec* s : all) names.emplace_back(s->name);
  return names;
}

template <class Spec>
std::string docs_of(const std::vector<const Spec*>& all) {
  std::string text;
  for (const Spec* s : all)
    text += fmt::format("{}`{}`: {}", text.empty() ? "" : "; ", s->name, s->description);
  return text;
}

template <class Spec, class Id>
const Spec& by_id(const std::vector<const Spec*>& all, Id id) {
  for (const Spec* s : all)
    if (s->id == id) return *s;
  throw Error("contact law registry: a law without a registry entry");
}

template <class Spec>
const Spec& by_name(const std::vector<const Spec*>& all, std::string_view name,
                    const std::string& key) {
  for (const Spec* s : all)
    if (name == s->name) return *s;
  std::string allowed;
  const std::vector<std::string> names = names_of(all);
  for (std::size_t i = 0; i < names.size(); ++i)
    allowed +=
        fmt::format("{}\"{}\"", i == 0 ? "" : (i + 1 == names.size() ? " or " : ", "), names[i]);
  throw InputError(key, std::string(name), allowed);
}

}  // namespace

const NormalLawSpec& normal_law(NormalLaw id) {
  return by_id(normal_laws(), id);
}
const TangentialLawSpec& tangential_law(TangentialLaw id) {
  return by_id(tangential_laws(), id);
}
const RollingLawSpec& rolling_law(RollingLaw id) {
  return by_id(rolling_laws(), id);
}

const NormalLawSpec& normal_law(std::string_view name, const std::string& key) {
  return by_name(normal_laws(), name, key);
}
const TangentialLawSpec& tangential_law(std::string_view name, const std::string& key) {
  return by_name(tangential_laws(), name, key);
}
const RollingLawSpec& rolling_law(std::string_view name, const std::string& key) {
  return by_name(rolling_laws(), name, key);
}

std::vector<std::string> normal_law_names() {
  return names_of(normal_laws());
}
std::vector<std::string> tangential_law_names() {
  return names_of(tangential_laws());
}
std::vector<std::string> rolling_law_names() {
  return names_of(rolling_laws());
}

std::string normal_law_docs() {
  return docs_of(normal_laws());
}
std::string rolling_law_docs() {
  return docs_of(rolling_laws());
}

}  // namespace millsim::dem
