# Independent oracles for the core: Orocos KDL (Debian liborocos-kdl-dev) for the worm-drive
# arm's poses and Jacobians. The package exports variables, not targets.
find_package(orocos_kdl REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)

tendril_add_test(worm3dof_kdl_oracle_test SOURCES worm3dof_kdl_test.cpp
                 LIBS ${orocos_kdl_LIBRARIES} Eigen3::Eigen)
target_include_directories(worm3dof_kdl_oracle_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
