#include "tests/server/journal/client.h"

namespace sextant::server::journal_test {
namespace {

void Prepare(grpc::ClientContext& ctx, const std::string& request_id) {
  ctx.set_deadline(std::chrono::system_clock::now() + kRpcDeadline);
  if (!request_id.empty()) ctx.AddMetadata("sextant-request-id", request_id);
}

}  // namespace

grpc::Status Send(v1::Sextant::Stub& stub, const Input& in, const std::string& request_id) {
  grpc::ClientContext ctx;
  Prepare(ctx, request_id);
  const google::protobuf::Message& r = *in.request;
  if (in.method == "AddGoal") {
    v1::AddGoalResponse resp;
    return stub.AddGoal(&ctx, static_cast<const v1::AddGoalRequest&>(r), &resp);
  }
  if (in.method == "ChangeGoal") {
    v1::ChangeGoalResponse resp;
    return stub.ChangeGoal(&ctx, static_cast<const v1::ChangeGoalRequest&>(r), &resp);
  }
  if (in.method == "CancelGoal") {
    v1::CancelGoalResponse resp;
    return stub.CancelGoal(&ctx, static_cast<const v1::CancelGoalRequest&>(r), &resp);
  }
  if (in.method == "ReportObservation") {
    v1::ReportObservationResponse resp;
    return stub.ReportObservation(&ctx, static_cast<const v1::ReportObservationRequest&>(r),
                                  &resp);
  }
  if (in.method == "AdvanceClock") {
    v1::AdvanceClockResponse resp;
    return stub.AdvanceClock(&ctx, static_cast<const v1::AdvanceClockRequest&>(r), &resp);
  }
  if (in.method == "EndMission") {
    v1::EndMissionResponse resp;
    return stub.EndMission(&ctx, static_cast<const v1::EndMissionRequest&>(r), &resp);
  }
  return grpc::Status(grpc::StatusCode::INTERNAL, "unknown method " + in.method);
}

grpc::Status SendCreate(v1::Sextant::Stub& stub, const v1::CreateMissionRequest& request) {
  grpc::ClientContext ctx;
  Prepare(ctx, "");
  v1::CreateMissionResponse resp;
  return stub.CreateMission(&ctx, request, &resp);
}

grpc::Status ReadState(v1::Sextant::Stub& stub, const std::string& id, State* state) {
  {
    grpc::ClientContext ctx;
    Prepare(ctx, "");
    v1::GetMissionRequest r;
    r.set_mission_id(id);
    v1::GetMissionResponse resp;
    grpc::Status st = stub.GetMission(&ctx, r, &resp);
    if (!st.ok()) return st;
    state->mission = resp.mission();
  }
  {
    grpc::ClientContext ctx;
    Prepare(ctx, "");
    v1::GetPlanRequest r;
    r.set_mission_id(id);
    v1::GetPlanResponse resp;
    grpc::Status st = stub.GetPlan(&ctx, r, &resp);
    if (!st.ok()) return st;
    state->plan = resp.plan();
  }
  grpc::ClientContext ctx;
  Prepare(ctx, "");
  v1::ListGoalsRequest r;
  r.set_mission_id(id);
  return stub.ListGoals(&ctx, r, &state->goals);
}

grpc::Status ReadEvents(v1::Sextant::Stub& stub, const std::string& id, int64_t from,
                        int64_t last, std::vector<std::string>* events) {
  events->clear();
  if (last < from) return grpc::Status::OK;
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + kRpcDeadline);
  v1::WatchRequest r;
  r.set_mission_id(id);
  r.set_from_sequence(from);
  auto reader = stub.Watch(&ctx, r);
  v1::MissionEvent e;
  while (static_cast<int64_t>(events->size()) < last - from + 1 && reader->Read(&e)) {
    events->push_back(e.SerializeAsString());
  }
  const bool complete = static_cast<int64_t>(events->size()) == last - from + 1;
  if (complete) ctx.TryCancel();
  while (reader->Read(&e)) {
  }
  grpc::Status st = reader->Finish();
  if (complete) return grpc::Status::OK;
  return st.ok() ? grpc::Status(grpc::StatusCode::DATA_LOSS, "the stream ended early") : st;
}

}  // namespace sextant::server::journal_test
