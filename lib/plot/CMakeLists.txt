# cablelash::plot — figures from plain series on OpenCV (being built: issue 9).
