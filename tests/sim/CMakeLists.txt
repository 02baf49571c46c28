# Tests of sim: the worm arm's drive-train plant (sim/plant).
tendril_add_test(plant_test
  SOURCES gearmotor_test.cpp l298n_test.cpp hall_encoder_test.cpp worm_lock_test.cpp
          drive_train_test.cpp loads_test.cpp gripper_test.cpp determinism_test.cpp
          plant_hal_test.cpp
  LIBS tendril::plant)

# The virtual LingXtend drives (sim/lingxtend).
add_subdirectory(lingxtend)
