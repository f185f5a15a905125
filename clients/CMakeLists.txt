# Command-line clients. The offline commands (validate, ground, solve) link the planner
# libraries directly; commands that talk to sextantd use the generated API.
add_subdirectory(common)
add_subdirectory(cli)
add_subdirectory(vehicle_sim)
add_subdirectory(web)
add_subdirectory(python)
