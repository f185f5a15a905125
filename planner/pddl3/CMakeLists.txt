# PDDL3 preferences and trajectory constraints, compiled into the ground Task (README.md).
sextant_library(sextant_pddl3
  SOURCES compile.cc evaluate.cc soft_solve.cc
  DEPS sextant_pddl sextant_pop sextant_plan_io sextant_task absl::status absl::statusor absl::strings
       absl::str_format)
