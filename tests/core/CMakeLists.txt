tendril_add_test(core_math_test SOURCES vec_test.cpp dh_test.cpp)
tendril_add_test(worm3dof_kinematics_test SOURCES worm3dof_fk_test.cpp worm3dof_ik_test.cpp)
tendril_add_test(worm3dof_jacobian_test SOURCES worm3dof_jacobian_test.cpp
                 LIBS rapidcheck rapidcheck_gtest)
tendril_add_test(worm3dof_drive_test SOURCES worm3dof_drive_test.cpp)
tendril_add_test(worm3dof_trajectory_test SOURCES worm3dof_trajectory_test.cpp)
tendril_add_test(lingxtend_kinematics_test SOURCES lingxtend_fk_test.cpp lingxtend_jacobian_test.cpp)
tendril_add_test(lingxtend_ik_test SOURCES lingxtend_ik_test.cpp lingxtend_ik_sweep_test.cpp)
tendril_add_test(lingxtend_motions_test SOURCES lingxtend_motions_test.cpp)
