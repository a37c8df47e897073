# Tests: tests/<module>/ beside the behaviour they pin. Fast by default; long checks carry the
# CTest label "long" (ctest -L long).
include(GoogleTest)
