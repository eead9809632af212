# cablelash::report (being built)
