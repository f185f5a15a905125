# Planner benchmarks, one line each.
sextant_benchmark(pddl_bench SOURCES pddl_bench.cc DEPS sextant_pddl)
sextant_benchmark(pop_bench SOURCES pop_bench.cc DEPS sextant_pop sextant_pddl)
target_compile_definitions(pop_bench PRIVATE SEXTANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sextant_benchmark(replan_bench SOURCES replan_bench.cc DEPS sextant_replan sextant_pop sextant_pddl)
target_compile_definitions(replan_bench PRIVATE SEXTANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
