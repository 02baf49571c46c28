# The worm arm's drive-train plant model: L298N bridges, worm gearmotors with Hall encoders,
# timing belts, the links' dynamics and loads, obstacles and the RC-servo gripper, behind the
# controller's HAL (docs/simulation.md).
add_library(tendril_plant STATIC
  src/arm_dynamics.cpp
  src/gearmotor.cpp
  src/gripper.cpp
  src/hall_encoder.cpp
  src/l298n.cpp
  src/obstacle.cpp
  src/plant.cpp
  src/plant_hal.cpp
  src/plant_params.cpp)
target_include_directories(tendril_plant PUBLIC include)
target_link_libraries(tendril_plant PUBLIC tendril::core)
add_library(tendril::plant ALIAS tendril_plant)
