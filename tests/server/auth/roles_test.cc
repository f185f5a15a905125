// The role table: every method of the proto's service is in it, and the roles are the
// documented ones (docs/security.md).

#include "server/auth/roles.h"

#include <set>
#include <string>

#include "gmock/gmock.h"
#include "google/protobuf/descriptor.h"
#include "gtest/gtest.h"
#include "sextant/v1/sextant.pb.h"

namespace sextant::server {
namespace {

constexpr RoleSet kOp = static_cast<RoleSet>(Role::kOperator);
constexpr RoleSet kVeh = static_cast<RoleSet>(Role::kVehicle);
constexpr RoleSet kView = static_cast<RoleSet>(Role::kViewer);

TEST(AuthRolesTest, TheTableCoversExactlyTheServiceMethods) {
  const google::protobuf::ServiceDescriptor* service =
      v1::Observation::descriptor()->file()->FindServiceByName("Sextant");
  ASSERT_NE(service, nullptr);
  std::set<std::string> proto, table;
  for (int i = 0; i < service->method_count(); ++i) proto.insert(service->method(i)->name());
  for (const MethodRoles& m : MethodTable()) {
    table.insert(std::string(m.method));
    EXPECT_NE(m.roles, 0) << m.method;
  }
  EXPECT_EQ(proto, table);
}

TEST(AuthRolesTest, DocumentedRoles) {
  EXPECT_EQ(RolesAllowed("CreateMission"), kOp);
  EXPECT_EQ(RolesAllowed("EndMission"), kOp);
  EXPECT_EQ(RolesAllowed("AddGoal"), kOp);
  EXPECT_EQ(RolesAllowed("ChangeGoal"), kOp);
  EXPECT_EQ(RolesAllowed("CancelGoal"), kOp);
  EXPECT_EQ(RolesAllowed("AdvanceClock"), kOp);
  EXPECT_EQ(RolesAllowed("ReportObservation"), kVeh);
  for (const char* read : {"ListMissions", "GetMission", "ListGoals", "GetPlan", "ExportPlan",
                           "Watch"}) {
    EXPECT_EQ(RolesAllowed(read), kOp | kVeh | kView) << read;
  }
  EXPECT_EQ(RolesAllowed("Shutdown"), 0);  // not a method: nobody
}

TEST(AuthRolesTest, NamesAndDescriptions) {
  EXPECT_EQ(ParseRole("operator"), Role::kOperator);
  EXPECT_EQ(ParseRole("vehicle"), Role::kVehicle);
  EXPECT_EQ(ParseRole("viewer"), Role::kViewer);
  EXPECT_EQ(ParseRole("admin"), std::nullopt);
  EXPECT_EQ(ParseRole("Viewer"), std::nullopt);
  EXPECT_EQ(DescribeRoles(kOp), "operator");
  EXPECT_EQ(DescribeRoles(kOp | kView), "operator or viewer");
  EXPECT_EQ(DescribeRoles(kOp | kVeh | kView), "operator, vehicle or viewer");
  EXPECT_EQ(DescribeRoles(0), "no role");
}

}  // namespace
}  // namespace sextant::server
