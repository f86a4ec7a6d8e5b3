// makeEnergyTerm: the public way to the built-in terms (their classes are private).
#include <gtest/gtest.h>
#include <hotrack/energy.h>

#include <string>

#include "energy/terms.h"

using namespace hotrack;

TEST(MakeEnergyTerm, EveryKindByName) {
  const std::pair<EnergyTermKind, const char*> kinds[] = {
      {EnergyTermKind::kAlignment, "alignment"},
      {EnergyTermKind::kSemantic, "semantic"},
      {EnergyTermKind::kJointLimits, "joint_limits"},
      {EnergyTermKind::kTemporal, "temporal"},
      {EnergyTermKind::kContact, "contact"},
      {EnergyTermKind::kOcclusion, "occlusion"},
      {EnergyTermKind::kSilhouette, "silhouette"},
      {EnergyTermKind::kHandSilhouette, "hand_silhouette"},
      {EnergyTermKind::kCoverage, "coverage"},
  };
  for (const auto& [kind, name] : kinds) {
    auto term = makeEnergyTerm(kind);
    ASSERT_TRUE(term.ok()) << name << ": " << term.status().toString();
    EXPECT_STREQ((*term)->name(), name);
    EXPECT_TRUE((*term)->lastStatus().ok()) << name;
  }
  // The made term is the library's own class, with the options given.
  EnergyOptions options;
  options.self_overlap_weight = 0.7;
  auto alignment = makeEnergyTerm(EnergyTermKind::kAlignment, options);
  ASSERT_TRUE(alignment.ok());
  EXPECT_NE(dynamic_cast<AlignmentTerm*>(alignment->get()), nullptr);
}

TEST(MakeEnergyTerm, BadArgumentsAreErrors) {
  auto unknown = makeEnergyTerm(static_cast<EnergyTermKind>(99));
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(unknown.status().message().find("unknown kind 99"), std::string::npos)
      << unknown.status().message();
  EnergyOptions bad;
  bad.self_overlap_weight = -1;
  auto invalid = makeEnergyTerm(EnergyTermKind::kAlignment, bad);
  ASSERT_FALSE(invalid.ok());
  EXPECT_NE(invalid.status().message().find("self_overlap_weight"), std::string::npos)
      << invalid.status().message();
}
