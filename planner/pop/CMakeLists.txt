# The temporal partial-order causal-link planner: forward snap-action search, lifted into a
# partial-order plan (planner/plan.h) over the STN.
sextant_library(sextant_pop
  SOURCES
    compiled_task.cc
    continuous.cc
    eliminate.cc
    envelope.cc
    goal_order.cc
    lift.cc
    mutex.cc
    numeric_lift.cc
    numeric_ops.cc
    numeric_relaxation.cc
    path_context.cc
    path_stn.cc
    plan_builder.cc
    planner.cc
    refine.cc
    relaxed_plan.cc
    schedule.cc
    search.cc
    timed_reach.cc
    token_groups.cc
  DEPS sextant_task sextant_stn sextant_plan_io absl::status absl::statusor absl::strings)
