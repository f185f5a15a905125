# The oracle is independent of the library: Boost.Graph's Bellman-Ford on the same constraints.
sextant_test(stn_test
  SOURCES network_test.cc removal_test.cc execution_test.cc queries_test.cc oracle.cc
          property_test.cc
  DEPS sextant_stn Boost::graph)
