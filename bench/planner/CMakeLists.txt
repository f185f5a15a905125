# Planner benchmarks, one line each.
sextant_benchmark(pddl_bench SOURCES pddl_bench.cc DEPS sextant_pddl)
