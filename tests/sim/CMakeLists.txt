# Tests of sim: the worm arm's drive-train plant (sim/plant).
tendril_add_test(plant_test
  SOURCES gearmotor_test.cpp l298n_test.cpp hall_encoder_test.cpp worm_lock_test.cpp
          drive_train_test.cpp
  LIBS tendril::plant)
