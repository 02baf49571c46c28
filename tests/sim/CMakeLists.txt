# Tests of sim: the worm arm's drive-train plant (sim/plant).
tendril_add_test(plant_test
  SOURCES gearmotor_test.cpp
  LIBS tendril::plant)
