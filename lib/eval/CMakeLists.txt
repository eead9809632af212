# cablelash::eval — identify + plant: closed-loop evaluation of an inverse.
cablelash_module(eval
  SOURCES src/closed_loop.cpp
  DEPENDS cablelash::identify cablelash::plant
  PRIVATE_DEPENDS TBB::tbb)
