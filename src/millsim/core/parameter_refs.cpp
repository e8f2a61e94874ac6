#include "millsim/core/parameter_refs.hpp"

#include <array>
#include <utility>

namespace millsim {

namespace {

// The systems a reference may name, and how a message in the module's terms writes them.
struct SystemLabel {
  std::string_view system, label;
};
constexpr std::array<SystemLabel, 3> kSystems{{{"dem", "DEM"}, {"sph", "SPH"}, {"fem", "FE"}}};

bool is_system_char(char c) {
  return c >= 'a' && c <= 'z';
}
bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

std::string_view label_of(std::string_view system) {
  for (const SystemLabel& s : kSystems)
    if (s.system == system) return s.label;
  return {};
}

// The reference that starts at text[at] (a '{') and its length; length 0 where none does.
std::pair<ParameterRef, std::size_t> ref_at(std::string_view text, std::size_t at) {
  std::size_t i = at + 1;
  while (i < text.size() && is_system_char(text[i])) ++i;
  const std::string_view system = text.substr(at + 1, i - at - 1);
  if (label_of(system).empty() || i >= text.size() || text[i] != '.') return {{}, 0};
  const std::size_t name_start = ++i;
  while (i < text.size() && is_name_char(text[i])) ++i;
  if (i == name_start || i >= text.size() || text[i] != '}') return {{}, 0};
  return {{system, text.substr(name_start, i - name_start)}, i + 1 - at};
}

}  // namespace

std::string module_parameter_text(const ParameterRef& p) {
  return "the " + std::string(label_of(p.system)) + " " + std::string(p.name);
}

std::vector<ParameterRef> parameter_refs(std::string_view text) {
  std::vector<ParameterRef> refs;
  for (std::size_t at = text.find('{'); at != std::string_view::npos; at = text.find('{', at + 1))
    if (const auto [ref, length] = ref_at(text, at); length > 0) refs.push_back(ref);
  return refs;
}

std::string resolve_parameters(std::string_view text, const ParameterNamer& name_of) {
  std::string out;
  std::size_t done = 0;
  for (std::size_t at = text.find('{'); at != std::string_view::npos; at = text.find('{', at + 1)) {
    const auto [ref, length] = ref_at(text, at);
    if (length == 0) continue;
    out.append(text.substr(done, at - done));
    const std::string key = name_of(ref);
    out += key.empty() ? module_parameter_text(ref) : key;
    done = at + length;
  }
  out.append(text.substr(done));
  return out;
}

void rethrow_resolved(const Error& e, const ParameterNamer& name_of) {
  const std::string_view what = e.what();
  if (parameter_refs(what).empty()) throw;
  if (const auto* input = dynamic_cast<const InputError*>(&e))
    throw InputError(input->key(), input->value(), resolve_parameters(input->expected(), name_of));
  if (dynamic_cast<const InstabilityError*>(&e))
    throw InstabilityError(resolve_parameters(what, name_of));
  throw Error(resolve_parameters(what, name_of));
}

}  // namespace millsim
