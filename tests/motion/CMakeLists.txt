tendril_add_test(scurve_test SOURCES velocity_change_test.cpp scurve_test.cpp otg_test.cpp
                                     roots_test.cpp)
# The fast solver against a slow, independent one that samples every piece finely.
tendril_add_test(scurve_reference_test SOURCES scurve_reference_test.cpp)
tendril_add_test(path_test SOURCES path_test.cpp point_mode_test.cpp)

# Minimality against an independent oracle: a linear program (GLPK) over piecewise-constant
# jerk decides whether any motion reaches the target in a given time.
find_library(GLPK_LIBRARY glpk REQUIRED)
find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
tendril_add_test(scurve_minimality_test SOURCES scurve_minimality_test.cpp LIBS ${GLPK_LIBRARY})
target_include_directories(scurve_minimality_test PRIVATE ${GLPK_INCLUDE_DIR})
