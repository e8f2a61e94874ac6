// The registry of verification cases: it holds the case of every scenario file in
// cases/verification/, refuses unknown names with the allowed ones, and the schema and
// docs/verification-reference.md take their names from it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "millsim/config/config.hpp"
#include "millsim/core/error.hpp"
#include "millsim/verification/registry.hpp"
#include "millsim/verification/schema.hpp"

namespace millsim::verification {
namespace {

// The verification schema with verification.case left open, to read any name from a file and
// hand it to run() unchecked.
const config::Schema& open_schema() {
  static const config::Schema open = [] {
    config::Schema s;
    for (config::KeySpec k : schema().keys()) {
      if (k.key == "verification.case") k.choices.clear();
      s.add(k);
    }
    return s;
  }();
  return open;
}

std::vector<std::filesystem::path> scenario_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(MILLSIM_SOURCE_DIR) + "/cases/verification"))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  return files;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Registry, NamesAreUniqueAndDescribed) {
  std::set<std::string> seen;
  for (const Case& c : cases()) {
    EXPECT_TRUE(seen.insert(std::string(c.name)).second) << c.name << " registered twice";
    EXPECT_FALSE(c.description.empty()) << c.name;
    EXPECT_NE(c.run, nullptr) << c.name;
    EXPECT_EQ(find_case(c.name), &c);
  }
  EXPECT_EQ(find_case("no_such_case"), nullptr);
}

// Every scenario file names a registered case, and every registered case has a file to run.
TEST(Registry, HoldsTheCaseOfEveryScenarioFile) {
  std::set<std::string> used;
  const auto files = scenario_files();
  ASSERT_FALSE(files.empty());
  for (const auto& file : files) {
    const auto cfg = config::load_config(file, {}, open_schema());
    ASSERT_TRUE(cfg.is_set("verification.case")) << file;
    const std::string& name = cfg.string("verification.case");
    EXPECT_NE(find_case(name), nullptr) << file << " names " << name << ", not registered";
    used.insert(name);
    // And the real schema accepts it.
    EXPECT_NO_THROW(config::load_config(file, {}, schema())) << file;
  }
  for (const Case& c : cases())
    EXPECT_TRUE(used.count(std::string(c.name))) << c.name << ": no file in cases/verification/";
}

void expect_names_key_value_and_cases(const InputError& e, const std::string& value) {
  // The key, with the file and line when the schema refuses it.
  EXPECT_EQ(e.key().rfind("verification.case", 0), 0u) << e.what();
  EXPECT_NE(e.value().find(value), std::string::npos) << e.what();
  for (const std::string& name : case_names())
    EXPECT_NE(e.expected().find("\"" + name + "\""), std::string::npos)
        << name << " missing from: " << e.what();
}

TEST(Registry, UnknownNameIsAnInputErrorWithTheAllowedNames) {
  const std::string text = "[verification]\ncase = \"sph_nonsense\"\n";
  // From run(), whatever the schema let through ...
  const auto cfg = config::parse_config(text, "case.toml", {}, open_schema());
  try {
    (void)run(cfg);
    FAIL() << "no error for an unknown case";
  } catch (const InputError& e) {
    expect_names_key_value_and_cases(e, "sph_nonsense");
  }
  // ... and from the schema when the file is read.
  try {
    (void)config::parse_config(text, "case.toml", {}, schema());
    FAIL() << "the schema accepted an unknown case";
  } catch (const InputError& e) {
    expect_names_key_value_and_cases(e, "sph_nonsense");
  }
}

TEST(Registry, MissingCaseIsAnInputErrorWithTheAllowedNames) {
  const auto cfg = config::parse_config("[verification]\nrefine = 1\n", "case.toml", {}, schema());
  try {
    (void)run(cfg);
    FAIL() << "no error without verification.case";
  } catch (const InputError& e) {
    expect_names_key_value_and_cases(e, "missing");
  }
}

TEST(Schema, CaseChoicesAreTheRegistry) {
  const config::KeySpec* spec = schema().find("verification.case");
  ASSERT_NE(spec, nullptr);
  EXPECT_EQ(spec->choices, case_names());
}

// Case names the other keys' documentation mentions ("sph_dam_break and ...", "sph_dem_*") are
// registered names or prefixes of some.
TEST(Schema, KeyDocsNameOnlyRegisteredCases) {
  const std::regex token(R"(sph_[a-z_]+\*?)");
  for (const config::KeySpec& k : schema().keys()) {
    for (std::sregex_iterator it(k.doc.begin(), k.doc.end(), token), end; it != end; ++it) {
      std::string name = it->str();
      const bool prefix = name.back() == '*';
      if (prefix) name.pop_back();
      bool found = false;
      for (const Case& c : cases())
        found = found || (prefix ? c.name.substr(0, name.size()) == name : c.name == name);
      EXPECT_TRUE(found) << k.key << " mentions " << it->str() << ", not a registered case";
    }
  }
}

TEST(Docs, VerificationReferenceIsUpToDate) {
  const std::string path = std::string(MILLSIM_SOURCE_DIR) + "/docs/verification-reference.md";
  ASSERT_TRUE(std::filesystem::exists(path))
      << "docs/verification-reference.md missing: run `millsim keys --verification > "
         "docs/verification-reference.md`";
  EXPECT_EQ(read_file(path), schema().markdown())
      << "docs/verification-reference.md is stale: regenerate it with `millsim keys "
         "--verification > docs/verification-reference.md`";
}

// The table of cases in docs/verification-reference.md lists the registry's names, in order.
TEST(Docs, VerificationReferenceListsTheRegisteredCases) {
  std::istringstream md(
      read_file(std::string(MILLSIM_SOURCE_DIR) + "/docs/verification-reference.md"));
  const std::regex row(R"(^\| `([a-z_0-9]+)` \| )");
  std::vector<std::string> listed;
  bool in_cases = false;
  for (std::string line; std::getline(md, line);) {
    if (line.rfind("## ", 0) == 0) in_cases = line == "## Cases";
    std::smatch m;
    if (in_cases && std::regex_search(line, m, row)) listed.push_back(m[1]);
  }
  EXPECT_EQ(listed, case_names());
}

}  // namespace
}  // namespace millsim::verification
