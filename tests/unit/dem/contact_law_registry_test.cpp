// Unit tests of the contact-law registries: every registered law builds a pair law with a finite
// stable step, unknown names are refused naming the key, the value and the registered names, and
// the Tsuji fit of the `tsuji` law against the exact restitution of its collision.
#include "millsim/dem/contact_law_registry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "millsim/config/schema.hpp"
#include "millsim/core/error.hpp"
#include "millsim/dem/contact_law.hpp"

namespace {

using namespace millsim::dem;

Material steel() {
  Material m;
  m.name = "steel";
  return m;
}

constexpr double kLinearStiffness_N_m = 1e7;

template <class Lookup>
void expect_refused(Lookup lookup, const std::string& key, const std::vector<std::string>& names) {
  try {
    lookup("hooke");
    FAIL() << key << ": no error for an unknown name";
  } catch (const millsim::InputError& e) {
    EXPECT_EQ(e.key(), key);
    EXPECT_EQ(e.value(), "hooke");
    for (const std::string& n : names)
      EXPECT_NE(e.expected().find("\"" + n + "\""), std::string::npos) << e.what();
  }
}

TEST(ContactLawRegistry, EveryNormalAndRollingLawBuildsAStablePairLaw) {
  ASSERT_FALSE(normal_laws().empty());
  for (const NormalLawSpec* n : normal_laws()) {
    EXPECT_EQ(&normal_law(n->name), n);
    EXPECT_EQ(&normal_law(n->id), n);
    EXPECT_EQ(to_string(n->id), n->name);
    EXPECT_FALSE(std::string(n->description).empty()) << n->name;
    for (const RollingLawSpec* r : rolling_laws()) {
      EXPECT_EQ(&rolling_law(r->name), r);
      const PairLaw law = make_pair_law(n->id, r->id, steel(), steel(),
                                        PairProperties{0.5, 0.3, 0.05, 0.3}, kLinearStiffness_N_m);
      EXPECT_EQ(law.normal, n->id);
      EXPECT_EQ(law.spring, n->spring);
      EXPECT_EQ(law.rolling, r->id);
      EXPECT_GT(law.damping_alpha, 0.0) << n->name;
      const double f = stable_dt_fraction(law);
      EXPECT_TRUE(std::isfinite(f) && f > 0.0) << n->name << " " << r->name;
    }
  }
  for (const TangentialLawSpec* t : tangential_laws()) {
    EXPECT_EQ(&tangential_law(t->name), t);
    EXPECT_EQ(&tangential_law(t->id), t);
  }
}

TEST(ContactLawRegistry, UnknownNamesNameTheKeyTheValueAndTheLaws) {
  expect_refused([](const std::string& s) { normal_law(s); }, "contact.normal_law",
                 normal_law_names());
  expect_refused([](const std::string& s) { tangential_law(s); }, "contact.tangential_law",
                 tangential_law_names());
  expect_refused([](const std::string& s) { rolling_law(s); }, "contact.rolling_law",
                 rolling_law_names());
  expect_refused([](const std::string& s) { normal_law_from_name(s); }, "contact.normal_law",
                 normal_law_names());
}

TEST(ContactLawRegistry, NamesAreTheSchemaChoicesInRegistrationOrder) {
  const millsim::config::Schema& schema = millsim::config::scenario_schema();
  EXPECT_EQ(schema.find("contact.normal_law")->choices, normal_law_names());
  EXPECT_EQ(schema.find("contact.rolling_law")->choices, rolling_law_names());
  EXPECT_EQ(normal_law_names(), (std::vector<std::string>{"hertz", "linear", "tsuji"}));
  EXPECT_EQ(tangential_law_names(), (std::vector<std::string>{"mindlin"}));
  EXPECT_EQ(rolling_law_names(), (std::vector<std::string>{"epsd", "none"}));
}

// The Tsuji polynomial against the exact e(α) of the same collision (Hertz spring, force not
// clipped). The fit (Marshall 2009 eq. 53, with LAMMPS' √2) is within 0.2 % of the exact
// restitution from 0.2 to 0.99 and 0.6 % at 0.1 (measured); 0.75 % bounds it.
constexpr double kTsujiFitTolerance = 0.0075;

TEST(TsujiNormalLaw, FitRealisesTheRestitutionOfTheUnclippedHertzCollision) {
  for (double e : {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99}) {
    const double alpha = damping_for_restitution(NormalLaw::tsuji, e);
    EXPECT_GT(alpha, 0.0);
    const double realised = restitution_for_damping(NormalLaw::tsuji, alpha);
    EXPECT_NEAR(realised / e, 1.0, kTsujiFitTolerance) << "e = " << e;
  }
  EXPECT_EQ(damping_for_restitution(NormalLaw::tsuji, 1.0), 0.0);
}

TEST(TsujiNormalLaw, SharesTheHertzSpringAndRefusesRestitutionsBelowTheFit) {
  const PairLaw law = make_pair_law(NormalLaw::tsuji, RollingLaw::none, steel(), steel(),
                                    PairProperties{0.5, 0.3, 0.0, 0.0});
  EXPECT_EQ(law.spring, NormalSpring::hertz);
  EXPECT_TRUE(law.attractive_damping);
  for (double e : {0.05, 0.0, 1.1})
    EXPECT_THROW(damping_for_restitution(NormalLaw::tsuji, e), millsim::InputError) << e;
}

TEST(TsujiNormalLaw, NormalForceTurnsAttractiveAtTheEndOfAContact) {
  const PairLaw law = make_pair_law(NormalLaw::tsuji, RollingLaw::none, steel(), steel(),
                                    PairProperties{0.3, 0.3, 0.0, 0.0});
  const PairLaw hertz = make_pair_law(NormalLaw::hertz, RollingLaw::none, steel(), steel(),
                                      PairProperties{0.3, 0.3, 0.0, 0.0});
  // A small overlap separating fast: the damping outweighs the spring.
  const ContactKinematics kin{millsim::Vec3(1.0, 0.0, 0.0), 1e-9,  millsim::Vec3(1.0, 0.0, 0.0),
                              millsim::Vec3::Zero(),        0.005, 0.016};
  ContactHistory h1, h2;
  const ContactResult r = evaluate_contact(law, kin, h1, 1e-7);
  EXPECT_LT(r.normal_force_N, 0.0);
  EXPECT_LT(r.force_N.x(), 0.0);
  EXPECT_EQ(evaluate_contact(hertz, kin, h2, 1e-7).normal_force_N, 0.0);
}

}  // namespace
