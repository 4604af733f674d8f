# The refined fitness of the colonies (colony.fitness = refined, issue 12 item 6): the lattice
# fitness unchanged, the refined one deterministic, cached, bounded and what the request delivers.
iaco3d_add_test(iaco3d_test_fitness SOURCES test_fitness.cpp)
