# A preset by name, in any case: the layout of ROS 2, WPILib and Modern Robotics is preset 2.
robot: {configuration: WPILib}
trajectory: {type: circle, radius: 2.0, speed: 0.2}
simulation: {duration: 10, dt: 0.01}
