// clients/common/server_set.h: several sextantd addresses, calls to the one that serves. Against
// real servers on loopback: in-process sextantd, a port with no server, and "standbys" of the
// test's own (a gRPC server with the health service and a generic service that refuses every
// other call UNAVAILABLE with the `sextant-leader` trailing metadata, as a standby does).

#include "clients/common/server_set.h"

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "clients/common/retry.h"
#include "gmock/gmock.h"
#include "grpcpp/generic/async_generic_service.h"
#include "grpcpp/grpcpp.h"
#include "grpcpp/health_check_service_interface.h"
#include "gtest/gtest.h"
#include "server/server.h"
#include "sextant/v1/sextant.grpc.pb.h"
#include "tests/support/loopback.h"

namespace sextant::clients {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// A standby of the test's own: health answers `serving` for sextant.v1.Sextant, and every
// Sextant call is refused UNAVAILABLE naming `leader` (trailing metadata, when not empty).
class Standby {
 public:
  Standby(bool serving, std::string leader) : service_(this), leader_(std::move(leader)) {
    grpc::EnableDefaultHealthCheckService(true);
    grpc::ServerBuilder builder;
    builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
    builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    builder.RegisterCallbackGenericService(&service_);
    server_ = builder.BuildAndStart();
    server_->GetHealthCheckService()->SetServingStatus(kSextantServiceName, serving);
  }
  ~Standby() { server_->Shutdown(); }

  std::string address() const { return test_support::LoopbackAddress(port_); }
  // A standby taking over (health only: its calls are still refused).
  void SetServing(bool serving) {
    server_->GetHealthCheckService()->SetServingStatus(kSextantServiceName, serving);
  }
  int calls() const { return calls_; }
  std::vector<std::string> request_ids() {
    std::lock_guard<std::mutex> lock(mu_);
    return request_ids_;
  }

 private:
  class Refusal final : public grpc::ServerGenericBidiReactor {
   public:
    Refusal(Standby* standby, grpc::GenericCallbackServerContext* ctx) {
      ++standby->calls_;
      const auto& metadata = ctx->client_metadata();
      if (auto it = metadata.find(kRequestIdKey); it != metadata.end()) {
        std::lock_guard<std::mutex> lock(standby->mu_);
        standby->request_ids_.emplace_back(it->second.data(), it->second.size());
      }
      std::string message = "this sextantd is a standby";
      if (!standby->leader_.empty()) {
        ctx->AddTrailingMetadata(kLeaderKey, standby->leader_);
        message += "; the leader is at " + standby->leader_;
      }
      Finish(grpc::Status(grpc::StatusCode::UNAVAILABLE, message));
    }
    void OnDone() override { delete this; }
  };
  class Service final : public grpc::CallbackGenericService {
   public:
    explicit Service(Standby* standby) : standby_(standby) {}
    grpc::ServerGenericBidiReactor* CreateReactor(
        grpc::GenericCallbackServerContext* ctx) override {
      return new Refusal(standby_, ctx);
    }

   private:
    Standby* standby_;
  };

  Service service_;
  std::string leader_;
  int port_ = 0;
  std::unique_ptr<grpc::Server> server_;
  std::atomic<int> calls_{0};
  std::mutex mu_;
  std::vector<std::string> request_ids_;
};

// A loopback port with nobody listening: a server started and stopped.
std::string DeadAddress() {
  auto server = server::SextantServer::Start(test_support::ListenOn());
  EXPECT_TRUE(server.ok());
  const int port = (*server)->port();
  (*server)->Shutdown();
  return test_support::LoopbackAddress(port);
}

std::unique_ptr<ServerSet> MakeSet(const std::vector<std::string>& addresses) {
  Connection c;
  c.server = absl::StrJoin(addresses, ",");
  absl::StatusOr<std::unique_ptr<ServerSet>> set = ServerSet::Make(c);
  EXPECT_TRUE(set.ok()) << set.status();
  return set.ok() ? *std::move(set) : nullptr;
}

RetryPolicy FastPolicy() {
  RetryPolicy p;
  p.attempts = 3;
  p.first_backoff = std::chrono::milliseconds(50);
  p.timeout = std::chrono::seconds(10);
  return p;
}

// ListMissions through the set, with `id` as the request id; the missions' ids.
CallResult List(ServerSet& set, const std::string& id, std::vector<std::string>* missions) {
  return CallWithRetry(set, FastPolicy(), id,
                       [&](grpc::ClientContext* ctx, const std::shared_ptr<grpc::Channel>& ch) {
                         v1::ListMissionsResponse resp;
                         grpc::Status st =
                             v1::Sextant::NewStub(ch)->ListMissions(ctx, {}, &resp);
                         missions->clear();
                         for (const v1::MissionInfo& m : resp.missions()) missions->push_back(m.id());
                         return st;
                       });
}

class ServerSetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto server = server::SextantServer::Start(test_support::ListenOn());
    ASSERT_TRUE(server.ok()) << server.status();
    leader_ = std::move(*server);
    leader_address_ = test_support::LoopbackAddress(leader_->port());
    auto request = test_support::SimulatedMission("experiment-200.textproto", "m1");
    ASSERT_TRUE(request.ok()) << request.status();
    auto stub = test_support::NewStub(leader_address_);
    grpc::ClientContext ctx;
    v1::CreateMissionResponse resp;
    ASSERT_TRUE(stub->CreateMission(&ctx, *request, &resp).ok());
  }
  void TearDown() override { leader_->Shutdown(); }

  std::unique_ptr<server::SextantServer> leader_;
  std::string leader_address_;
};

TEST(ParseServerListTest, SplitsAtCommasAndNamesTheBadEntry) {
  auto list = ParseServerList(" a:1, b:2 ,[::1]:3");
  ASSERT_TRUE(list.ok()) << list.status();
  EXPECT_THAT(*list, ElementsAre("a:1", "b:2", "[::1]:3"));
  EXPECT_THAT(std::string(ParseServerList("a:1,,b:2").status().message()),
              HasSubstr("--server 'a:1,,b:2': address 2 is empty"));
  EXPECT_THAT(std::string(ParseServerList("a:1,b", "SEXTANT_SERVER").status().message()),
              HasSubstr("SEXTANT_SERVER 'a:1,b': address 2 ('b') has no port"));
  EXPECT_THAT(std::string(ParseServerList("a:1,a:1").status().message()),
              HasSubstr("address 2 ('a:1') is given twice"));
  EXPECT_FALSE(ParseServerList("").ok());
}

TEST(MakeChannelTest, RefusesAListWithAClearMessage) {
  Connection c;
  c.server = "a:1,b:2";
  EXPECT_THAT(std::string(MakeChannel(c).status().message()),
              HasSubstr("lists several addresses"));
}

TEST_F(ServerSetTest, AFirstAddressWithNoServerIsPassedOver) {
  std::unique_ptr<ServerSet> set = MakeSet({DeadAddress(), leader_address_});
  ASSERT_NE(set, nullptr);
  std::vector<std::string> missions;
  const CallResult r = List(*set, "", &missions);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  EXPECT_EQ(r.attempts, 1);  // chosen by the health probe before the call
  EXPECT_THAT(missions, ElementsAre("m1"));
  EXPECT_EQ(set->Address(), leader_address_);
}

TEST_F(ServerSetTest, AServerAnsweringNotServingIsNeverCalled) {
  Standby standby(/*serving=*/false, leader_address_);
  std::unique_ptr<ServerSet> set = MakeSet({standby.address(), leader_address_});
  std::vector<std::string> missions;
  const CallResult r = List(*set, "", &missions);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  EXPECT_THAT(missions, ElementsAre("m1"));
  EXPECT_EQ(standby.calls(), 0);
}

// A server that still answers SERVING (a leader that has just lost its lease) but refuses the
// call naming the leader: the client goes to the one named, not to the next in the list.
TEST_F(ServerSetTest, TheLeaderHintIsFollowedBeforeTheListOrder) {
  Standby deposed(/*serving=*/true, leader_address_);
  Standby other(/*serving=*/true, "");
  std::unique_ptr<ServerSet> set = MakeSet({deposed.address(), other.address(), leader_address_});
  std::vector<std::string> missions;
  const CallResult r = List(*set, "", &missions);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  EXPECT_THAT(missions, ElementsAre("m1"));
  EXPECT_EQ(r.attempts, 2);
  EXPECT_EQ(deposed.calls(), 1);
  EXPECT_EQ(other.calls(), 0);
  EXPECT_EQ(set->Address(), leader_address_);
}

// A hint naming an address the user did not give is not followed (the token would go there).
TEST_F(ServerSetTest, AHintOutsideTheListIsNotFollowed) {
  Standby deposed(/*serving=*/true, leader_address_);
  std::unique_ptr<ServerSet> set = MakeSet({deposed.address(), DeadAddress()});
  std::vector<std::string> missions;
  const CallResult r = List(*set, "", &missions);
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_THAT(r.status.error_message(), HasSubstr("standby"));
  EXPECT_EQ(r.attempts, 3);  // every round on the standby (the other address has no server)
}

// An input refused by a standby is resent to the leader with the same request id, so that a
// server that had taken it (the journal they share) answers "already applied".
TEST_F(ServerSetTest, AnInputMovesWithItsRequestId) {
  Standby deposed(/*serving=*/true, leader_address_);
  std::unique_ptr<ServerSet> set = MakeSet({deposed.address(), leader_address_});
  v1::AdvanceClockRequest req;
  req.set_mission_id("m1");
  req.mutable_duration()->set_seconds(5);
  auto advance = [&](grpc::ClientContext* ctx, const std::shared_ptr<grpc::Channel>& ch) {
    v1::AdvanceClockResponse resp;
    return v1::Sextant::NewStub(ch)->AdvanceClock(ctx, req, &resp);
  };
  const CallResult first = CallWithRetry(*set, FastPolicy(), "advance-1", advance);
  ASSERT_TRUE(first.status.ok()) << first.status.error_message();
  EXPECT_THAT(deposed.request_ids(), ElementsAre("advance-1"));
  const CallResult again = CallWithRetry(*set, FastPolicy(), "advance-1", advance);
  EXPECT_TRUE(again.already_applied) << again.status.error_message();
}

// A retry's wait ends as soon as a server serves, not a whole backoff later.
TEST_F(ServerSetTest, AwaitServingEndsWhenAServerTakesOver) {
  Standby standby(/*serving=*/false, "");
  std::unique_ptr<ServerSet> set = MakeSet({DeadAddress(), standby.address()});
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(set->AwaitServing(std::chrono::milliseconds(300)));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(300));
  std::thread takeover([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    standby.SetServing(true);
  });
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_TRUE(set->AwaitServing(std::chrono::seconds(10)));
  EXPECT_LT(std::chrono::steady_clock::now() - t1, std::chrono::seconds(3));
  EXPECT_EQ(set->Address(), standby.address());
  takeover.join();
}

// One address: used as it is, no probe, never moved (the behaviour before server lists).
TEST_F(ServerSetTest, OneAddressIsCalledAsItIs) {
  Standby standby(/*serving=*/false, leader_address_);
  std::unique_ptr<ServerSet> set = MakeSet({standby.address()});
  std::vector<std::string> missions;
  const CallResult r = List(*set, "", &missions);
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(r.attempts, 3);
  EXPECT_EQ(standby.calls(), 3);
  EXPECT_EQ(set->Address(), standby.address());
}

// No server serves: the calls go to the first address, one per round, and the retries run out.
TEST_F(ServerSetTest, WhenNoServerServesTheRetriesRunOut) {
  Standby standby(/*serving=*/false, "");
  std::unique_ptr<ServerSet> set = MakeSet({standby.address(), DeadAddress()});
  std::vector<std::string> missions;
  const CallResult r = List(*set, "", &missions);
  EXPECT_EQ(r.status.error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(r.attempts, 3);
  EXPECT_EQ(standby.calls(), 3);
}

}  // namespace
}  // namespace sextant::clients
